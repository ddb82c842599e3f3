//! The study's fatigue section, one run recomputed independently from the
//! road seed it reports: road → envelope → tyre → axle force → rainflow →
//! the damage and the DEL written out by hand.

use envsim::envelope::{Filtered, ModelKind};
use envsim::fatigue::{Options, rainflow};
use envsim::ringmodel::{Model, RoadSample, SimOptions, Simulator, TyreParams};
use envsim::road::{Iso8608Params, IsoClass, iso8608};
use envsim::study::StudyConfig;
use envsim::study::fatigue::{self, N_REF, SLOPES, SPEEDS};
use envsim::study::table::Cell;

#[test]
fn a_fatigue_run_recomputed_by_hand() {
    let cfg = StudyConfig {
        classes: vec![IsoClass::D],
        length: 25.0,
        lead_in: 5.0,
        stretch_start: 10.0,
        ..StudyConfig::reduced()
    };
    let f_static = cfg.vehicle.static_load();
    let f = fatigue::compute(&cfg, f_static).unwrap();
    assert_eq!(f.runs.len(), cfg.realisations * SPEEDS.len() * 3);
    assert_eq!(f.seeds[0].1.len(), cfg.realisations);
    let (s, speed) = (2u64, 20.0);
    let run = f
        .runs
        .iter()
        .find(|r| r.seed_index == s && r.speed == speed && r.model == "dec")
        .unwrap();
    let seed = f.seeds[0].1[s as usize];
    let z = iso8608::generate(&Iso8608Params::class(IsoClass::D, 25.0, cfg.dx, seed))
        .unwrap()
        .z;
    let env = StudyConfig::envelope_spec(ModelKind::Dec, cfg.cam, f_static)
        .resolve(cfg.dx)
        .unwrap();
    let eff = env.apply(&z).unwrap();
    let first = (cfg.lead_in / cfg.dx).round() as usize;
    let axle = axle_force(&cfg.vehicle, &eff, cfg.dx, speed, first);
    for (j, &k) in SLOPES.iter().enumerate() {
        let (d, del) = by_hand(&axle, k);
        assert!(
            (run.damage[j] - d).abs() <= 1e-12 * d,
            "k {k}: {} vs {d}",
            run.damage[j]
        );
        assert!(
            (run.del[j] - del).abs() <= 1e-12 * del,
            "k {k}: {} vs {del}",
            run.del[j]
        );
    }
    // The first realisation at 20 m/s keeps its load spectrum for the figure.
    assert!(
        f.runs
            .iter()
            .filter(|r| r.spectrum.is_some())
            .all(|r| r.seed_index == 0 && r.speed == 20.0)
    );
    assert_eq!(f.runs.iter().filter(|r| r.spectrum.is_some()).count(), 3);
}

/// The axle force `f_axle` of `vehicle` on the effective road `eff`
/// (spacing `dx`) at `speed`, stepped here by RK4 one sample at a time,
/// without its first `first` samples (the lead-in).
fn axle_force(vehicle: &TyreParams, eff: &Filtered, dx: f64, speed: f64, first: usize) -> Vec<f64> {
    let opts = SimOptions::new(dx, speed).with_integrator(envsim::ringmodel::Integrator::Rk4);
    let mut sim = Simulator::new(Model::new(vehicle).unwrap(), &opts).unwrap();
    eff.w
        .iter()
        .zip(&eff.beta)
        .map(|(&w, &beta)| sim.push(RoadSample { w, beta }).unwrap().f_axle)
        .skip(first)
        .collect()
}

/// `Σ n S_aᵏ` and the DEL of `x`, from the cycle list, written out by hand.
fn by_hand(x: &[f64], k: f64) -> (f64, f64) {
    let cycles = rainflow(x, &Options::default()).unwrap();
    let d: f64 = cycles
        .iter()
        .map(|c| c.count * (c.range() / 2.0).powi(k as i32))
        .sum();
    let del = (cycles
        .iter()
        .map(|c| c.count * c.range().powi(k as i32))
        .sum::<f64>()
        / N_REF)
        .powf(1.0 / k);
    (d, del)
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs()
}

#[test]
fn the_belgian_block_and_cleat_rows_are_the_counted_forces() {
    use envsim::envelope::{Envelope, Model as EnvModel};
    use envsim::formats::read_crg;
    use envsim::study::belgian::{self, LEAD_IN, ROAD};
    use envsim::study::{cleat, fatigue_measured};

    let cfg = StudyConfig::reduced();
    let f_static = cfg.vehicle.static_load();
    let b = belgian::compute(&cfg, f_static).unwrap();
    let c = cleat::compute().unwrap();
    let runs = fatigue_measured::compute(&b, &c).unwrap();
    assert_eq!(runs.len(), b.runs.len() + 2 * c.runs.len());

    // The Belgian block's centre-line DEC axle force, stepped here from the
    // road evaluated point by point, then counted.
    let road = read_crg(ROAD).unwrap();
    let z: Vec<f64> = (0..road.nu())
        .map(|i| road.eval(road.grid.u0 + i as f64 * b.du, 0.0).unwrap())
        .collect();
    let cam = StudyConfig::envelope_spec(ModelKind::Dec, cfg.cam, f_static)
        .cam()
        .unwrap();
    let eff = Envelope::new(EnvModel::Dec(cam), b.du)
        .unwrap()
        .apply(&z)
        .unwrap();
    let first = (LEAD_IN / b.du).round() as usize;
    for &speed in &belgian::SPEEDS {
        let axle = axle_force(&cfg.vehicle, &eff, b.du, speed, first);
        let run = runs
            .iter()
            .find(|r| r.road == "belgian_block" && r.model == "dec" && r.speed == speed)
            .unwrap();
        assert_eq!(run.samples, axle.len());
        for (j, &k) in SLOPES.iter().enumerate() {
            let (d, del) = by_hand(&axle, k);
            assert!(
                close(run.damage[j], d),
                "{speed} k {k}: {} vs {d}",
                run.damage[j]
            );
            assert!(
                close(run.del[j], del),
                "{speed} k {k}: {} vs {del}",
                run.del[j]
            );
        }
    }
    // Every Belgian run counts its own kept axle force; every cleat run its
    // fz and fx.
    for r in &b.runs {
        let m = runs
            .iter()
            .find(|m| m.road == "belgian_block" && m.model == r.model && m.speed == r.speed)
            .unwrap();
        for (j, &k) in SLOPES.iter().enumerate() {
            assert!(close(m.damage[j], by_hand(&r.f_axle, k).0));
        }
        assert_eq!(m.valid(), r.metrics.liftoff_fraction <= 0.05);
    }
    for r in &c.runs {
        for (signal, x) in [("fz", &r.fz), ("fx", &r.fx)] {
            let m = runs
                .iter()
                .find(|m| {
                    m.road.starts_with("cleat_")
                        && m.model == r.model
                        && m.speed == r.speed
                        && m.signal == signal
                        && m.road == format!("cleat_{:.0}x{:.0}mm", 1e3 * r.height, 1e3 * r.length)
                })
                .unwrap();
            assert_eq!(m.samples, x.len());
            for (j, &k) in SLOPES.iter().enumerate() {
                let (d, del) = by_hand(x, k);
                assert!(close(m.damage[j], d), "{} {signal} k {k}", m.road);
                assert!(close(m.del[j], del), "{} {signal} k {k}", m.road);
            }
        }
    }
    // The table's ratio column is the damage over DEC's on the same road,
    // speed and force.
    let t = fatigue_measured::table(&runs);
    assert_eq!(t.rows.len(), 2 * runs.len());
    let num = |c: &Cell| match c {
        Cell::Num(v) => *v,
        other => panic!("not a number: {other:?}"),
    };
    for (i, r) in runs.iter().enumerate() {
        let dec = runs
            .iter()
            .find(|d| {
                d.road == r.road && d.speed == r.speed && d.signal == r.signal && d.model == "dec"
            })
            .unwrap();
        for j in 0..SLOPES.len() {
            let row = &t.rows[2 * i + j];
            assert_eq!(num(&row[5]), r.damage[j]);
            assert_eq!(num(&row[7]), r.damage[j] / dec.damage[j]);
        }
    }
}
