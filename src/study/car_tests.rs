//! Oracles of the car section: its numbers are `envsim::car`'s run read by
//! `envsim::fatigue` and `envsim::comfort` as they are, and the finding
//! counts valid runs only.

use envsim_comfort::{Comfort, Weighting};
use envsim_fatigue::{
    DamageModel, Knee, MeanCorrection, Options, SnCurve, damage, damage_equivalent_load, rainflow,
};
use envsim_road::{Iso8608Params, IsoClass, tracks::generate_tracks};

use super::*;
use crate::car::{CarSource, VehicleSpec};
use crate::setup::SimulationSpec;

/// A short study: 30 m roads, lead-in 5 m.
fn cfg() -> StudyConfig {
    StudyConfig {
        length: 30.0,
        lead_in: 5.0,
        ..StudyConfig::reduced()
    }
}

/// The run the section makes for (class D, first seed, 20 m/s, RWF), built
/// again here from the public API, and the section's metrics of it.
#[test]
fn metrics_are_fatigue_and_comfort_on_the_car_run() {
    let cfg = cfg();
    let (class, seed) = roads(&cfg)
        .into_iter()
        .find(|(c, _)| *c == IsoClass::D)
        .unwrap();
    let speed = 20.0;
    let tracks = iso_tracks(&cfg, class, seed).unwrap();
    let got = iso_run(&cfg, &tracks, speed, "rwf").unwrap();

    // The car run, from scratch.
    let car = VehicleSpec {
        sim: SimulationSpec {
            envelope: Some(envsim_envelope::EnvelopeSpec::new(
                envsim_envelope::ModelKind::Rwf,
            )),
            speed,
            ..SimulationSpec::default()
        },
        seat: true,
        ..VehicleSpec::new(CarSource::Preset("sedan".into()))
    }
    .resolve()
    .unwrap();
    let p = Iso8608Params::class(class, cfg.length, cfg.dx, seed);
    let (l, r) = generate_tracks(&p, 1.55).unwrap();
    assert_eq!((l.z.clone(), r.z.clone()), tracks);
    let out = car.run_tracks(0.0, cfg.dx, &l.z, &r.z).unwrap();
    let first = (cfg.lead_in / cfg.dx).round() as usize;

    // Wheel loads: peak and r.m.s. of fz − static, written out.
    // F_static of each wheel: the weight distribution (front heavier, the
    // seat on the left), the first row of the run starting from it.
    let st: Vec<f64> = car
        .vehicle
        .corners()
        .iter()
        .map(|c| c.model.static_load())
        .collect();
    assert!(st[0] > st[1] && st[1] > st[2] && st[2] > st[3], "{st:?}");
    for (i, name) in FZ.iter().enumerate() {
        let fz = &out.column(name).unwrap()[first..];
        let s = st[i];
        let mut peak = fz[0];
        let mut sum = 0.0;
        for &f in fz {
            if f > peak {
                peak = f;
            }
            sum += (f - s) * (f - s);
        }
        assert_eq!(got.peak[i], peak, "{name}");
        let rms = (sum / fz.len() as f64).sqrt();
        assert!((got.rms_dyn[i] - rms).abs() <= 1e-12 * rms, "{name}");
        assert!(rms > 10.0, "{name}: a rough road loads the wheel");
    }

    // The knuckle: envsim::fatigue on fz_fl, bit for bit.
    let fz_fl = &out.column("fz_fl").unwrap()[first..];
    let cycles = rainflow(fz_fl, &Options::default()).unwrap();
    for (j, k) in [5.0, 8.0].into_iter().enumerate() {
        let m = DamageModel {
            curve: SnCurve::new(k, 1.0, 1.0, Knee::Elementary).unwrap(),
            mean_correction: MeanCorrection::None,
        };
        assert_eq!(got.damage[j], damage(&cycles, &m).unwrap());
        assert_eq!(got.del[j], damage_equivalent_load(&cycles, k, 1e6).unwrap());
    }

    // The seat: envsim::comfort (Wk) on a_seat, bit for bit.
    let a = &out.column("a_seat").unwrap()[first..];
    let fs = speed / cfg.dx;
    let tau = f64::min(1.0, a.len() as f64 / fs);
    let mut c = Comfort::new(Weighting::Wk, fs, tau).unwrap();
    c.push(a).unwrap();
    assert_eq!(got.a_w, c.finish().unwrap().summary.a_w);
    assert!(got.a_w > 0.05, "the seat moves: {}", got.a_w);

    // Validity: the largest deflection and time in the air of the wheels.
    let defl = [
        "deflection_fl",
        "deflection_fr",
        "deflection_rl",
        "deflection_rr",
    ]
    .iter()
    .flat_map(|n| out.column(n).unwrap()[first..].to_vec())
    .fold(0.0, f64::max);
    assert_eq!(got.max_deflection, defl);
    let air = FZ
        .iter()
        .map(|n| {
            let fz = &out.column(n).unwrap()[first..];
            fz.iter().filter(|f| **f <= 0.0).count() as f64 / fz.len() as f64
        })
        .fold(0.0, f64::max);
    assert_eq!(got.airborne, air);
    assert_eq!(got.valid(), defl < 0.3135 - 0.1905 && air <= 0.05);
}

/// A run past the model: ISO H at 30 m/s throws the wheels off the road.
#[test]
fn a_rough_fast_run_is_invalid() {
    let cfg = cfg();
    let tracks = iso_tracks(&cfg, IsoClass::H, 11).unwrap();
    let m = iso_run(&cfg, &tracks, 30.0, "scp").unwrap();
    assert!(
        m.airborne > physics::MAX_AIRBORNE || m.max_deflection >= physics::AVAILABLE_DEFLECTION,
        "{m:?}"
    );
    assert!(!m.valid());
}

/// The metrics of one run inside the model (the synthetic runs' base).
fn valid_metrics() -> CarMetrics {
    CarMetrics {
        peak: [5000.0; 4],
        rms_dyn: [300.0; 4],
        damage: [1e20, 1e30],
        del: [800.0; 2],
        a_w: 0.5,
        max_deflection: 0.03,
        airborne: 0.0,
    }
}

/// Synthetic runs: SCP within 1 % of DEC on seven realisations; on an
/// eighth, SCP twice DEC. The finding is "same" while that run is outside
/// the model and changes once it is counted.
#[test]
fn invalid_runs_are_out_of_the_finding() {
    let base = valid_metrics();
    let mut runs = Vec::new();
    for s in 0..8u64 {
        let f = if s == 7 { 2.0 } else { 1.0 + 0.001 * s as f64 };
        for (model, x) in [("scp", f), ("rwf", 1.0), ("dec", 1.0)] {
            let mut m = base.clone();
            m.a_w *= x * (1.0 + 0.1 * s as f64);
            if s == 7 {
                m.airborne = 0.2;
            }
            runs.push(CarRun {
                road: CarRoad::Iso(IsoClass::B),
                seed: Some(s),
                speed: 20.0,
                model,
                metrics: m,
            });
        }
    }
    let mut study = CarStudy {
        runs,
        iso_length: 80.0,
        belgian_length: 6.0,
        dx: 0.005,
        seeds: vec![(IsoClass::B, (0..8).collect())],
        realisations: 8,
    };
    let road = CarRoad::Iso(IsoClass::B);
    let c = compare(&study, road, 20.0, Metric::SeatAw, "scp");
    assert_eq!((c.n, c.ratios.len()), (8, 7));
    assert_eq!(c.verdict, Verdict::Holds);
    for r in study.runs.iter_mut().filter(|r| r.seed == Some(7)) {
        r.metrics.airborne = 0.0;
    }
    let c = compare(&study, road, 20.0, Metric::SeatAw, "scp");
    assert_eq!(c.ratios.len(), 8);
    assert_ne!(c.verdict, Verdict::Holds);
    // The seed-to-seed spread of DEC's a_w: sd/mean of 0.5 (1 + 0.1 s).
    let dec: Vec<f64> = (0..8).map(|s| 0.5 * (1.0 + 0.1 * s as f64)).collect();
    let (m, sd) = mean_sd(&dec);
    assert!((c.seed_cv - sd / m).abs() < 1e-12);
}

/// The tables of a study whose block run is outside the model and whose
/// ISO cell has one valid realisation: `n/a`, never a NaN, and every run
/// in `car_runs.csv`.
#[test]
fn tables_say_n_a_where_nothing_is_valid() {
    let m = valid_metrics();
    let bad = CarMetrics {
        airborne: 0.3,
        ..m.clone()
    };
    let run = |road, seed, model, metrics: &CarMetrics| CarRun {
        road,
        seed,
        speed: 10.0,
        model,
        metrics: metrics.clone(),
    };
    let mut runs: Vec<CarRun> = CRG_MODELS
        .iter()
        .map(|&md| run(CarRoad::Belgian, None, md, &bad))
        .collect();
    runs.extend(
        MODELS
            .iter()
            .map(|&md| run(CarRoad::Iso(IsoClass::B), Some(1), md, &m)),
    );
    let s = CarStudy {
        runs,
        iso_length: 80.0,
        belgian_length: 6.0,
        dx: 0.005,
        seeds: vec![(IsoClass::B, vec![1])],
        realisations: 1,
    };
    let t = crate::study::car_report::tables(&s);
    let csv: Vec<String> = t.iter().map(|t| t.to_csv().unwrap()).collect();
    let car: Vec<&str> = csv[0].lines().collect();
    // header, then Belgian 4 models × 3 speeds, then ISO B 3 × 3
    assert_eq!(car.len(), 1 + 12 + 9);
    assert!(
        car[1].starts_with("Belgian block,10,scp,1,0,n/a,n/a"),
        "{}",
        car[1]
    );
    let iso = car.iter().find(|l| l.starts_with("ISO B,10,scp")).unwrap();
    assert!(iso.starts_with("ISO B,10,scp,1,1,5000,n/a,"), "{iso}");
    assert_eq!(csv[1].lines().count(), 1 + 4 + 3);
    assert!(csv[1].contains("Belgian block,measured,10,dec3d,"));
    assert!(csv[1].lines().nth(1).unwrap().ends_with(",no"));
    let md = crate::study::car_report::markdown(&s);
    assert!(
        md.contains("| Belgian block | 10 | SCP | 0 of 1 | (5000) |"),
        "{md}"
    );
    assert!(!md.contains("NaN"));
}
