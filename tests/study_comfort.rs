//! The study's ride-comfort section against an independent recomputation:
//! the streamed pipeline (raw road → envelope → tyre, `envsim::pipeline`)
//! instead of the study's whole-array envelope, then `envsim::comfort`.

use envsim::comfort::{Weighting, comfort};
use envsim::envelope::ModelKind;
use envsim::pipeline::RoadSimulation;
use envsim::ringmodel::SimOptions;
use envsim::road::IsoClass;
use envsim::road::iso8608::{Iso8608Params, generate};
use envsim::study::StudyConfig;
use envsim::study::comfort::{SPEEDS, compute, markdown, table};

#[test]
fn runs_match_the_streamed_pipeline_and_the_tables_hold_only_valid_runs() {
    let cfg = StudyConfig {
        classes: vec![IsoClass::B],
        length: 30.0,
        ..StudyConfig::reduced()
    };
    let f_static = cfg.vehicle.static_load();
    let rc = compute(&cfg, f_static).unwrap();
    assert_eq!(rc.runs.len(), cfg.realisations * 3 * SPEEDS.len());
    // One run by another path.
    let run = rc
        .runs
        .iter()
        .find(|r| r.seed == 3 && r.model == "rwf" && r.speed == 20.0)
        .unwrap();
    let z = generate(&Iso8608Params::class(IsoClass::B, rc.length, cfg.dx, 3))
        .unwrap()
        .z;
    let env = StudyConfig::envelope_spec(ModelKind::Rwf, cfg.cam, f_static)
        .resolve(cfg.dx)
        .unwrap();
    let opts = SimOptions::new(cfg.dx, 20.0);
    let mut sim = RoadSimulation::new(&env, &cfg.vehicle, &opts).unwrap();
    let mut a = Vec::new();
    for (i, &zi) in z.iter().enumerate() {
        if let Some(row) = sim.push(i as f64 * cfg.dx, zi).unwrap() {
            a.push(row.a[0]);
        }
    }
    a.extend(sim.finish().unwrap().iter().map(|r| r.a[0]));
    assert_eq!(a.len(), z.len());
    let first = (cfg.lead_in / cfg.dx).round() as usize;
    let r = comfort(&a[first..], 20.0 / cfg.dx, Weighting::Wk, 1.0).unwrap();
    assert!(
        (r.summary.a_w / run.a_w - 1.0).abs() < 1e-9,
        "{} vs {}",
        r.summary.a_w,
        run.a_w
    );
    assert!((r.summary.vdv / run.vdv - 1.0).abs() < 1e-9);
    let t = table(&rc);
    assert_eq!(t.rows.len(), 3 * SPEEDS.len());
    assert!(t.to_csv().is_ok());
    let md = markdown(&rc);
    assert!(
        md.contains("## Ride comfort") && md.contains("Finding 3 for the occupant"),
        "{md}"
    );
}
