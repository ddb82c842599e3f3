//! Every vehicle preset the study accepts (`envsim study --preset`, the
//! ring model's [`envsim::ringmodel::PRESETS`]) runs the whole reduced study.
//! The `seed` preset's fixed axle once failed it: on some of the extra road
//! realisations it is in the air through every Welch segment of the force,
//! whose spectrum was then refused as too coarse.

use envsim::ringmodel::{PRESETS, TyreParams};
use envsim::study::{StudyConfig, compute};

#[test]
fn every_preset_runs_the_reduced_study() {
    assert!(PRESETS.len() >= 3, "{PRESETS:?}");
    for &name in PRESETS {
        let cfg = StudyConfig {
            vehicle: TyreParams::preset(name).unwrap(),
            ..StudyConfig::reduced()
        };
        let r = compute(&cfg, &mut |_| {}).unwrap_or_else(|e| panic!("--preset {name}: {e}"));
        // Runs without a tyre mode are exactly those out of the model's range.
        for run in &r.ensemble.runs {
            if run.metrics.mode_freq == 0.0 {
                assert!(!run.valid(), "--preset {name}: {run:?}");
            }
        }
    }
}
