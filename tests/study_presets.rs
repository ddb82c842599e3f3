//! Every vehicle preset the study accepts (`envsim study --preset`, the
//! ring model's [`envsim::ringmodel::PRESETS`]) runs the whole reduced study.
//! The `seed` preset's fixed axle once failed it: on some of the extra road
//! realisations it is in the air through every Welch segment of the force,
//! whose spectrum was then refused as too coarse.
//!
//! The reduced study as `envsim study --reduced` runs it, but for the
//! verification sine sweep: one amplitude and two wavelengths instead of
//! 2 × 8 (the sweep is the same code for every preset and is checked by the
//! study's own tests; the ensemble of road realisations, where the `seed`
//! preset failed, is the reduced study's, unchanged).

use envsim::ringmodel::{PRESETS, TyreParams};
use envsim::study::{StudyConfig, compute};

#[test]
fn every_preset_runs_the_reduced_study() {
    assert!(PRESETS.len() >= 3, "{PRESETS:?}");
    for &name in PRESETS {
        let reduced = StudyConfig::reduced();
        let cfg = StudyConfig {
            vehicle: TyreParams::preset(name).unwrap(),
            sine_amplitudes: vec![reduced.sine_amplitudes[1]],
            sine_wavelengths: vec![reduced.sine_wavelengths[0], reduced.sine_wavelengths[7]],
            ..reduced
        };
        assert_eq!(
            (cfg.realisations, cfg.classes.len(), cfg.length),
            (8, 3, 60.0),
            "the ensemble of the reduced study"
        );
        let r = compute(&cfg, &mut |_| {}).unwrap_or_else(|e| panic!("--preset {name}: {e}"));
        // Runs without a tyre mode are exactly those out of the model's range.
        for run in &r.ensemble.runs {
            if run.metrics.mode_freq == 0.0 {
                assert!(!run.valid(), "--preset {name}: {run:?}");
            }
        }
    }
}
