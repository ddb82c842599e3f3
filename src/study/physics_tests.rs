//! The tyre deflection and the bottoming count of the study's runs come
//! from the model and its law, not from a second computation.

use envsim_ringmodel::{Model as RingModel, SimOptions};

use super::drive_rows;
use crate::study::config::StudyConfig;
use crate::study::tir_runs::{read_tir_of, with_tir_tyre};

/// The study's vehicle with the shipped bottoming `.tir` tyre, and a road
/// with a 16 cm high, 1 m long block that drives it deep into bottoming.
fn bottoming_run() -> (envsim_ringmodel::TyreParams, Vec<(f64, f64, bool)>) {
    let cfg = StudyConfig::default();
    let vehicle = with_tir_tyre(&cfg.vehicle, &read_tir_of(&cfg).unwrap()).unwrap();
    let dx = 0.005;
    let w: Vec<f64> = (0..1200)
        .map(|i| {
            let x = i as f64 * dx;
            if (2.0..3.0).contains(&x) { 0.16 } else { 0.0 }
        })
        .collect();
    let beta = vec![0.0; w.len()];
    let opts = SimOptions::new(dx, 15.0);
    let mut rows = Vec::new();
    drive_rows(&vehicle, &w, &beta, &opts, |row, d, on| {
        rows.push((row.fz, d, on))
    })
    .unwrap();
    (vehicle, rows)
}

#[test]
fn the_deflection_is_the_models_own() {
    let (vehicle, rows) = bottoming_run();
    let model = RingModel::new(&vehicle).unwrap();
    // At rest on the flat start the deflection is the model's static one
    // (the study once summed its own, 0.04 mm off).
    let d0 = model.static_tyre_deflection();
    assert!(d0 > 0.0);
    for (i, &(_, d, _)) in rows[..300].iter().enumerate() {
        assert!((d - d0).abs() <= 1e-12, "row {i}: {d:?} against {d0:?}");
    }
}

#[test]
fn bottoming_is_counted_where_the_law_adds_force() {
    let (vehicle, rows) = bottoming_run();
    let law = vehicle.vertical.as_ref().unwrap();
    assert_eq!(law.bottoming, envsim_ringmodel::BottomingForm::Mf62);
    let onset = law.bottom_deflection().unwrap();
    let k = law.bottom_stiff;
    let engaged: Vec<_> = rows.iter().filter(|r| r.2).collect();
    assert!(!engaged.is_empty(), "the block must make the tyre bottom");
    // MF 6.2: where the element acts, the road force is the spring's own
    // force k (rho - rho_btm), from the deflection alone.
    for &&(fz, d, _) in &engaged {
        let spring = k * (d - onset);
        assert!(
            (fz - spring).abs() <= 1e-6 * fz,
            "fz {fz:?}, spring {spring:?}"
        );
    }
    // Past the spring's onset but below the tyre's force it does not act,
    // so counting from the onset deflection would count too many samples.
    let compressed_only = rows.iter().filter(|r| r.1 > onset && !r.2).count();
    assert!(compressed_only > 0);
    for &(fz, d, _) in rows.iter().filter(|r| r.1 > onset && !r.2) {
        assert!(fz > k * (d - onset), "fz {fz:?} at {d:?}");
    }
    let deepest_off = engaged.iter().map(|r| r.1).fold(f64::INFINITY, f64::min);
    assert!(
        deepest_off > onset + 1e-3,
        "{deepest_off:?} against {onset:?}"
    );
}
