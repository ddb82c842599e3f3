//! The car on the road (facade `envsim::car`): reductions and the road
//! composition against references written here.

use envsim::car::{CarSource, Error, VehicleSpec, WHEELS};
use envsim::envelope::lanes::Grid;
use envsim::envelope::{EnvelopeSpec, ModelKind};
use envsim::formats::{CrgGrid, Encoding, read_crg, write_crg};
use envsim::ringmodel::{Integrator, RoadSample};
use envsim::setup::{SimulationSpec, TyreSource};
use envsim::vehicle::{Vehicle, VehicleParams, VehicleSim};

const BELGIAN: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/data/belgian_block.crg"
);
const TIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/data/tno_205_60r15.tir"
);
const TIR_BOTTOMING: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/data/tno_205_60r15_bottoming.tir"
);

fn spec(model: ModelKind, speed: f64) -> VehicleSpec {
    VehicleSpec {
        sim: SimulationSpec {
            speed,
            envelope: Some(EnvelopeSpec::new(model)),
            ..SimulationSpec::default()
        },
        ..VehicleSpec::new(CarSource::Preset("sedan".into()))
    }
}

fn col<'a>(out: &'a envsim::ringmodel::Output, name: &str) -> &'a [f64] {
    out.column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// A bumpy profile along u (deterministic).
fn bumps(n: usize, du: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let u = i as f64 * du;
            0.01 * (2.1 * u).sin()
                + 0.004 * (13.0 * u).sin()
                + if (4.0..4.3).contains(&u) { 0.015 } else { 0.0 }
        })
        .collect()
}

/// The rear wheel's effective road at front row k: `x_k − L` between its
/// samples (the rule of the run, written out).
fn delayed(w: &[f64], k: usize, d: f64) -> f64 {
    let m = d.floor();
    let frac = d - m;
    let j = k - m as usize;
    if frac == 0.0 {
        w[j]
    } else {
        w[j] - frac * (w[j] - w[j - 1])
    }
}

#[test]
fn identical_tracks_and_a_symmetric_car_are_the_half_car() {
    // A CRG grid whose cross sections are flat across v: identical tracks.
    let du = 0.01;
    let n = 1500;
    let v: Vec<f64> = (0..9).map(|k| -1.0 + 0.25 * k as f64).collect();
    let prof = bumps(n, du);
    let z: Vec<f64> = prof
        .iter()
        .flat_map(|&h| std::iter::repeat_n(h, v.len()))
        .collect();
    let path = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("car-flat-across.crg");
    write_crg(&path, &CrgGrid::new(0.0, du, v, z).unwrap(), Encoding::LDFI).unwrap();
    let road = read_crg(&path).unwrap();
    let car = spec(ModelKind::Dec, 15.0).resolve().unwrap();
    let out = car.run_crg(&road).unwrap();

    // The half car, driven by the envelope of the profile at each axle's
    // cam load, the rear delayed by the wheelbase.
    let params = VehicleParams::sedan();
    let half = Vehicle::half(&params).unwrap();
    let d = (params.body.a + params.body.b) / du;
    let eff: Vec<_> = [0, 2]
        .iter()
        .map(|&i| {
            car.wheel_envelope(i)
                .resolve(du)
                .unwrap()
                .apply(&road.profile(0.5).unwrap().1)
                .unwrap()
        })
        .collect();
    let mut sim = VehicleSim::new(half, du / 15.0).unwrap();
    let first = d.round() as usize;
    let x = col(&out, "x");
    assert_eq!(x.len(), n - first);
    for k in first..n {
        let f = RoadSample {
            w: eff[0].w[k],
            beta: eff[0].beta[k],
        };
        let r = RoadSample {
            w: delayed(&eff[1].w, k, d),
            beta: delayed(&eff[1].beta, k, d),
        };
        let row = sim.push(&[f, r]).unwrap();
        let o = k - first;
        assert_eq!(col(&out, "fz_fl")[o], row.fz[0], "fz_fl at row {o}");
        assert_eq!(col(&out, "fz_fr")[o], row.fz[0], "fz_fr at row {o}");
        assert_eq!(col(&out, "fz_rl")[o], row.fz[1], "fz_rl at row {o}");
        assert_eq!(col(&out, "z_body")[o], row.z_body);
        assert_eq!(col(&out, "theta")[o], row.theta);
        assert_eq!(col(&out, "phi")[o], 0.0);
    }
    assert!(
        col(&out, "fz_fl")
            .iter()
            .any(|f| (f - col(&out, "fz_fl")[0]).abs() > 100.0)
    );
}

#[test]
fn a_bump_hits_the_rear_wheels_a_wheelbase_later() {
    // SCP: the effective road is the road, so the rear's is the front's
    // read L earlier, exactly; and the step reaches the rear L/V later.
    let speed = 20.0;
    for dx in [0.01, 0.007] {
        let n = 2000;
        let z: Vec<f64> = (0..n)
            .map(|i| if i as f64 * dx >= 8.0 { 0.02 } else { 0.0 })
            .collect();
        let car = spec(ModelKind::Scp, speed).resolve().unwrap();
        let out = car.run_tracks(0.0, dx, &z, &z).unwrap();
        let l = car.wheelbase();
        let d = l / dx;
        let first = n - col(&out, "x").len();
        for (o, w) in col(&out, "w_rl").iter().enumerate() {
            assert_eq!(*w, delayed(&z, o + first, d), "dx {dx}, row {o}");
        }
        let t = col(&out, "t");
        let hit = |c: &str| t[col(&out, c).iter().position(|w| *w > 0.0).unwrap()];
        let (tf, tr) = (hit("w_fl"), hit("w_rl"));
        // The first row with the rear on the step is the first sample at or
        // beyond 8 m + L: the lag is L/V up to one sample period.
        assert!(
            (tr - tf - l / speed).abs() <= dx / speed + 1e-12,
            "dx {dx}: {tr} - {tf}"
        );
    }
}

#[test]
fn each_wheel_sees_the_envelope_of_its_own_path() {
    let road = read_crg(BELGIAN).unwrap();
    let du = road.u()[1] - road.u()[0];
    let mut s = spec(ModelKind::Dec, 10.0);
    s.v = 0.3;
    let car = s.resolve().unwrap();
    let out = car.run_crg(&road).unwrap();
    let d = car.wheelbase() / du;
    let first = road.nu() - col(&out, "x").len();
    for (i, v) in car.wheel_v().into_iter().enumerate() {
        let w = car
            .wheel_envelope(i)
            .resolve(du)
            .unwrap()
            .apply(&road.profile(v).unwrap().1)
            .unwrap()
            .w;
        let got = col(&out, &format!("w_{}", WHEELS[i]));
        for (o, g) in got.iter().enumerate() {
            let want = if i < 2 {
                w[o + first]
            } else {
                delayed(&w, o + first, d)
            };
            assert_eq!(*g, want, "wheel {} row {o}", WHEELS[i]);
        }
    }
    // dec3d: the lanes of each tyre across its own width.
    let car3 = VehicleSpec {
        v: 0.3,
        ..spec(ModelKind::Dec3d, 10.0)
    }
    .resolve()
    .unwrap();
    let out3 = car3.run_crg(&road).unwrap();
    let filled = road.filled().unwrap();
    let mut rows = Vec::new();
    let mut buf = Vec::new();
    for i in 0..road.nu() {
        envsim::pipeline3d::crg_row(&road, filled, i, &mut buf);
        rows.extend_from_slice(&buf);
    }
    let grid = Grid::new(du, road.v(), &rows).unwrap();
    for (i, v) in car3.wheel_v().into_iter().enumerate() {
        let lanes = car3.wheel_envelope(i).resolve_lanes(du, v).unwrap();
        let w = lanes[0].1.apply(&grid).unwrap().w;
        let got = col(&out3, &format!("w_{}", WHEELS[i]));
        for (o, g) in got.iter().enumerate() {
            let want = if i < 2 {
                w[o + first]
            } else {
                delayed(&w, o + first, d)
            };
            assert!(
                (g - want).abs() < 1e-12,
                "dec3d wheel {} row {o}: {g} vs {want}",
                WHEELS[i]
            );
        }
    }
    // The two models differ on this road.
    assert_ne!(col(&out, "fz_fl"), col(&out3, "fz_fl"));
}

#[test]
fn a_path_off_the_grid_names_the_wheel_v_and_u() {
    let road = read_crg(BELGIAN).unwrap();
    for model in [ModelKind::Dec, ModelKind::Dec3d] {
        let s = VehicleSpec {
            v: 1.2,
            ..spec(model, 10.0)
        };
        let e = s.resolve().unwrap().run_crg(&road).unwrap_err();
        let Error::OffGrid { wheel, v, u, .. } = &e else {
            panic!("{e}")
        };
        assert_eq!(*wheel, "fl");
        assert!(*v > 1.7, "{v}");
        assert_eq!(*u, road.u()[0]);
        let msg = e.to_string();
        assert!(
            msg.contains("wheel fl") && msg.contains("v = ") && msg.contains("u = "),
            "{msg}"
        );
    }
}

#[test]
fn bad_road_input_is_named() {
    let car = spec(ModelKind::Dec, 20.0).resolve().unwrap();
    let mut z = vec![0.0; 1000];
    z[700] = f64::NAN;
    let e = car.run_tracks(0.0, 0.01, &vec![0.0; 1000], &z).unwrap_err();
    assert!(
        matches!(
            e,
            Error::NonFiniteRoad {
                index: 700,
                what: "z_right",
                ..
            }
        ),
        "{e}"
    );
    let e = car
        .run_tracks(0.0, 0.01, &[0.0; 271], &[0.0; 271])
        .unwrap_err();
    assert!(
        matches!(
            e,
            Error::TooShort {
                samples: 271,
                needed: 272,
                ..
            }
        ),
        "{e}"
    );
    assert!(car.run_tracks(0.0, 0.01, &[0.0; 272], &[0.0; 272]).is_ok());
    let mut run = car.run(0.01, 0.0).unwrap();
    run.push_tracks(0.0, 0.0, 0.0).unwrap();
    let e = run.push_tracks(0.03, 0.0, 0.0).unwrap_err();
    assert!(matches!(e, Error::Spacing { index: 1, .. }), "{e}");
}

#[test]
fn fields_that_do_not_apply_to_a_car_are_refused() {
    let base = spec(ModelKind::Dec, 20.0);
    let cases: Vec<(VehicleSpec, &str)> = vec![
        (
            VehicleSpec {
                sim: SimulationSpec {
                    load: Some(4000.0),
                    ..base.sim.clone()
                },
                ..base.clone()
            },
            "sim.load",
        ),
        (
            VehicleSpec {
                sim: SimulationSpec {
                    dynamic_contact: true,
                    ..base.sim.clone()
                },
                ..base.clone()
            },
            "sim.dynamic_contact",
        ),
        (
            VehicleSpec {
                sim: SimulationSpec {
                    integrator: Integrator::Exact,
                    ..base.sim.clone()
                },
                ..base.clone()
            },
            "sim.integrator",
        ),
        (
            VehicleSpec {
                sim: SimulationSpec {
                    tyre: TyreSource::Preset("x".into()),
                    ..base.sim.clone()
                },
                ..base.clone()
            },
            "sim.tyre",
        ),
        (
            VehicleSpec {
                track_width: Some(-1.0),
                ..base.clone()
            },
            "track_width",
        ),
    ];
    for (s, name) in cases {
        let e = s.resolve().unwrap_err();
        assert!(e.is_usage(), "{name}: {e}");
        assert!(e.to_string().starts_with(name), "{name}: {e}");
    }
    // v on two tracks.
    let e = VehicleSpec {
        v: 0.5,
        ..base.clone()
    }
    .resolve()
    .unwrap()
    .run_tracks(0.0, 0.01, &[0.0; 900], &[0.0; 900])
    .unwrap_err();
    assert!(e.to_string().starts_with("v:"), "{e}");
    // A seat twice.
    let mut p = VehicleParams::sedan();
    p.seat = Some(envsim::car::default_seat(&p));
    let e = VehicleSpec {
        car: CarSource::Params(Box::new(p)),
        seat: true,
        ..base
    }
    .resolve()
    .unwrap_err();
    assert!(e.to_string().starts_with("seat:"), "{e}");
}

#[test]
fn options_change_the_result() {
    let dx = 0.01;
    let z = bumps(1200, dx);
    let z2: Vec<f64> = z
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.003 * (i as f64 * 0.37).sin())
        .collect();
    let base = spec(ModelKind::Dec, 20.0);
    let run = |s: &VehicleSpec| s.resolve().unwrap().run_tracks(0.0, dx, &z, &z2).unwrap();
    let b = run(&base);
    let variants = [
        VehicleSpec {
            track_width: Some(1.2),
            ..base.clone()
        },
        VehicleSpec {
            seat: true,
            ..base.clone()
        },
        VehicleSpec {
            sim: SimulationSpec {
                tyre: TyreSource::Tir(TIR_BOTTOMING.into()),
                ..base.sim.clone()
            },
            ..base.clone()
        },
        VehicleSpec {
            sim: SimulationSpec {
                integrator: Integrator::Implicit,
                ..base.sim.clone()
            },
            ..base.clone()
        },
        VehicleSpec {
            sim: SimulationSpec {
                dt: Some(1e-4),
                ..base.sim.clone()
            },
            ..base.clone()
        },
        VehicleSpec {
            sim: SimulationSpec {
                slope: envsim::setup::Slope::None,
                ..base.sim.clone()
            },
            ..base.clone()
        },
        spec(ModelKind::Rwf, 20.0),
        spec(ModelKind::Scp, 20.0),
    ];
    for (k, s) in variants.iter().enumerate() {
        let o = run(s);
        let (a, c) = (col(&b, "fz_fl"), col(&o, "fz_fl"));
        let diff = a
            .iter()
            .zip(c)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(diff > 0.0, "variant {k} changes nothing");
        // the implicit rule and a finer step: the same solution within 50 N
        if (3..=4).contains(&k) {
            assert!(
                diff < 50.0,
                "variant {k}: integrators/steps differ by {diff} N"
            );
        }
    }
    let seat = run(&variants[1]);
    assert!(col(&seat, "a_seat").iter().any(|a| a.abs() > 0.01));
    assert!(col(&b, "a_seat").iter().all(|a| *a == 0.0));
}

#[test]
fn static_loads_are_the_weight_distribution() {
    let car = spec(ModelKind::Dec, 20.0).resolve().unwrap();
    let out = car
        .run_tracks(0.0, 0.01, &[0.0; 1000], &[0.0; 1000])
        .unwrap();
    let p = VehicleParams::sedan();
    let (m, a, b) = (p.body.mass, p.body.a, p.body.b);
    let l = a + b;
    let tyre = envsim::ringmodel::TyreParams::tno_205_60_r15();
    let tm: f64 = tyre.masses.iter().map(|x| x.mass).sum();
    let gg = tyre.gravity;
    let front = m * gg * b / (2.0 * l) + gg * (p.front.unsprung_mass + tm);
    let rear = m * gg * a / (2.0 * l) + gg * (p.rear.unsprung_mass + tm);
    for (c, want) in [
        ("fz_fl", front),
        ("fz_fr", front),
        ("fz_rl", rear),
        ("fz_rr", rear),
    ] {
        for f in col(&out, c) {
            assert!((f - want).abs() < 1e-6 * want, "{c}: {f} vs {want}");
        }
    }
}

#[test]
fn a_tir_tyre_is_mapped_for_every_wheel() {
    // The TNO .tir maps onto the TNO preset's parameters, so the car on it
    // runs bit for bit as on the preset.
    let dx = 0.01;
    let z = bumps(1200, dx);
    let base = spec(ModelKind::Dec, 20.0);
    let tir = VehicleSpec {
        sim: SimulationSpec {
            tyre: TyreSource::Tir(TIR.into()),
            ..base.sim.clone()
        },
        ..base.clone()
    };
    let a = base.resolve().unwrap().run_tracks(0.0, dx, &z, &z).unwrap();
    let b = tir.resolve().unwrap().run_tracks(0.0, dx, &z, &z).unwrap();
    assert_eq!(a.columns, b.columns);
    let file = envsim::formats::read_tir(TIR).unwrap();
    let mapped = envsim::tir::ring_params(&file).unwrap().params.unwrap();
    let (car, _) = tir.vehicle().unwrap();
    let corner = &car.corners()[0];
    assert_eq!(corner.model.n_masses(), 1 + mapped.masses.len());
    // a [tyre] tir = "FILE" in the car's TOML, relative to the file
    let mut p = VehicleParams::sedan();
    p.tyre = envsim::vehicle::TyreSpec::Tir {
        tir: "tno_205_60r15_bottoming.tir".into(),
    };
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("car-tir");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(TIR_BOTTOMING, dir.join("tno_205_60r15_bottoming.tir")).unwrap();
    std::fs::write(dir.join("car.toml"), p.to_toml_string()).unwrap();
    let from_toml = VehicleSpec {
        car: CarSource::Toml(dir.join("car.toml")),
        ..base.clone()
    };
    let c = from_toml
        .resolve()
        .unwrap()
        .run_tracks(0.0, dx, &z, &z)
        .unwrap();
    let d = VehicleSpec {
        sim: SimulationSpec {
            tyre: TyreSource::Tir(TIR_BOTTOMING.into()),
            ..base.sim.clone()
        },
        ..base
    }
    .resolve()
    .unwrap()
    .run_tracks(0.0, dx, &z, &z)
    .unwrap();
    assert_eq!(c.columns, d.columns);
}

#[test]
fn the_speed_term_of_the_vertical_law_acts_in_the_car() {
    // With Q_V2 the tyre stiffens with speed (SPEC §10): the car's tyres
    // are resolved at the run's speed, as one wheel's are.
    let mut t = envsim::ringmodel::TyreParams::tno_205_60_r15();
    t.top.kind = envsim::ringmodel::TopKind::Fixed;
    t.vertical = Some(envsim::ringmodel::VerticalLaw {
        q_v2: 0.04,
        ..envsim::ringmodel::VerticalLaw::default()
    });
    let mut p = VehicleParams::sedan();
    p.tyre = envsim::vehicle::TyreSpec::Table(Box::new(t.clone()));
    let at = |speed: f64| {
        let s = VehicleSpec {
            car: CarSource::Params(Box::new(p.clone())),
            ..spec(ModelKind::Dec, speed)
        };
        let out = s
            .resolve()
            .unwrap()
            .run_tracks(0.0, 0.01, &[0.0; 400], &[0.0; 400])
            .unwrap();
        col(&out, "deflection_fl")[100]
    };
    let (slow, fast) = (at(5.0), at(30.0));
    assert!(fast < slow, "{fast} vs {slow}");
    // by the static compression of the corner's own model at each speed
    let s5 = VehicleSpec {
        car: CarSource::Params(Box::new(p.clone())),
        ..spec(ModelKind::Dec, 5.0)
    }
    .resolve()
    .unwrap();
    let m5 = &s5.vehicle.corners()[0].model;
    let m30 = m5.clone().at_speed(30.0);
    let want = m5.static_compression() - m30.static_compression();
    assert!(
        ((slow - fast) - want).abs() < 1e-12,
        "{} vs {want}",
        slow - fast
    );
}
