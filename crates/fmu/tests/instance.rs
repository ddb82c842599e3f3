//! The FMU instance against the project's fixed-axle run and an
//! independent RK4 of the moving wheel centre; state save/restore, reset,
//! two instances, bad input.

use envsim::envelope::{EnvelopeSpec, ModelKind};
use envsim::setup::SimulationSpec;
use envsim_fmu::vars::{Kind, Value};
use envsim_fmu::{Error, Instance};
use envsim_ringmodel::{CornerRoad, CornerTop, MAX_MASSES, Model, TyreParams};

mod common;
use common::{ROAD, V, on_road, real, rel, road_z, vr};

const CRG: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/data/belgian_block.crg"
);

/// The instance of envelope `model` at speed `vx`, at rest on the road.
fn initialised(model: &str, vx: f64) -> Instance {
    on_road(
        ROAD,
        &[
            ("model", Value::String(model.into())),
            ("vx", Value::Real(vx)),
        ],
    )
}

#[test]
fn fixed_axle_equals_the_fixed_rim_run() {
    let (dx, z) = road_z();
    for model in [ModelKind::Dec, ModelKind::Scp, ModelKind::Rwf] {
        let spec = SimulationSpec {
            speed: V,
            envelope: Some(EnvelopeSpec::new(model)),
            ..SimulationSpec::default()
        };
        let out = spec.resolve().unwrap().simulate(&z, None, dx).unwrap();
        let col = |n: &str| out.column(n).unwrap();
        let (f_axle, w, beta) = (col("f_axle"), col("w"), col("beta"));
        let name = format!("{model:?}").to_lowercase();
        let mut f = initialised(&name, V);
        let h = dx / V;
        let mut worst = 0.0f64;
        for i in 0..z.len() {
            if i > 0 {
                f.set(vr("x"), Value::Real((i - 1) as f64 * dx)).unwrap();
                f.do_step((i - 1) as f64 * h, h).unwrap();
            }
            worst = worst
                .max(rel(real(&mut f, "fz"), f_axle[i]))
                .max(rel(real(&mut f, "w"), w[i]))
                .max(rel(real(&mut f, "beta"), beta[i]));
        }
        assert!(worst <= 1e-9, "{name}: worst relative difference {worst:e}");
    }
}

/// RK4 of the chain below a wheel centre moving as `zt(k, tau)` (step k's
/// displacement and velocity `tau` into the step), written here on
/// `Model::corner_accel` (the vehicle crate's moving-top forces).
fn reference(
    model: &Model,
    w: &dyn Fn(f64) -> f64,
    zt: &dyn Fn(usize, f64) -> (f64, f64),
    h: f64,
    n: usize,
) -> Vec<f64> {
    let mut z = [0.0; MAX_MASSES];
    let mut v = [0.0; MAX_MASSES];
    let m = model.n_masses();
    let mut out = Vec::new();
    for k in 0..n {
        let top = |tau: f64| {
            let (z, v) = zt(k, tau);
            CornerTop { z, v, extra: 0.0 }
        };
        let t = k as f64 * h;
        let wdot = (w(t + h) - w(t)) / h;
        let road = |t: f64| CornerRoad {
            w: w(t),
            wdot,
            beta: 0.0,
        };
        let f = |tau: f64, z: &[f64; MAX_MASSES], v: &[f64; MAX_MASSES]| {
            let mut a = [0.0; MAX_MASSES];
            model.corner_accel(top(tau), z, v, road(t + tau), &mut a);
            a
        };
        let a1 = f(0.0, &z, &v);
        let (mut z2, mut v2) = (z, v);
        for j in 0..m {
            z2[j] = z[j] + 0.5 * h * v[j];
            v2[j] = v[j] + 0.5 * h * a1[j];
        }
        let a2 = f(0.5 * h, &z2, &v2);
        let (mut z3, mut v3) = (z, v);
        for j in 0..m {
            z3[j] = z[j] + 0.5 * h * v2[j];
            v3[j] = v[j] + 0.5 * h * a2[j];
        }
        let a3 = f(0.5 * h, &z3, &v3);
        let (mut z4, mut v4) = (z, v);
        for j in 0..m {
            z4[j] = z[j] + h * v3[j];
            v4[j] = v[j] + h * a3[j];
        }
        let a4 = f(h, &z4, &v4);
        for j in 0..m {
            z[j] += h / 6.0 * (v[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
            v[j] += h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
        }
        let mut a = [0.0; MAX_MASSES];
        let forces = model.corner_accel(top(h), &z, &v, road(t + h), &mut a);
        out.push(forces.top);
    }
    out
}

#[test]
fn a_moving_wheel_centre_follows_an_independent_rk4() {
    // A flat road: the wheel centre moves piecewise linearly (the FMU's
    // input held over each step: z at the step's start, vz its rate).
    let flat = std::env::temp_dir().join(format!("fmu-flat-{}.csv", std::process::id()));
    let mut text = String::from("x,z\n");
    for i in 0..2001 {
        text.push_str(&format!("{},0\n", i as f64 * 0.01));
    }
    std::fs::write(&flat, text).unwrap();
    // (at rest at z_static; each step below sets z)
    let mut f = on_road(&flat.to_string_lossy(), &[("vx", Value::Real(V))]);
    let z0 = real(&mut f, "z_static");
    let h = 1e-4;
    let (amp, freq) = (0.004, 15.0);
    let n = 1000;
    // the wheel centre at the step points: a sine; linear in between
    let at = |k: usize| amp * (2.0 * std::f64::consts::PI * freq * k as f64 * h).sin();
    let zt = |k: usize, tau: f64| {
        let vz = (at(k + 1) - at(k)) / h;
        (at(k) + vz * tau, vz)
    };
    let model = Model::new(&TyreParams::tno_205_60_r15())
        .unwrap()
        .at_speed(V);
    let want = reference(&model, &|_| 0.0, &zt, h, n);
    let mut worst = 0.0f64;
    for (k, want) in want.iter().enumerate() {
        f.set(vr("x"), Value::Real(k as f64 * h * V)).unwrap();
        f.set(vr("z"), Value::Real(z0 + at(k))).unwrap();
        f.set(vr("vz"), Value::Real((at(k + 1) - at(k)) / h))
            .unwrap();
        f.do_step(k as f64 * h, h).unwrap();
        worst = worst.max(rel(real(&mut f, "fz"), *want));
    }
    std::fs::remove_file(&flat).ok();
    assert!(worst <= 1e-9, "worst relative difference {worst:e}");
    // and the force really moved: the sidewall carries the motion
    assert!(want.iter().cloned().fold(0.0, f64::max) > 4500.0);
}

#[test]
fn save_restore_is_exact_and_reset_starts_over() {
    let (dx, _) = road_z();
    let h = dx / V;
    let mut f = initialised("dec", V);
    let run = |f: &mut Instance, from: usize, n: usize| -> Vec<u64> {
        (from..from + n)
            .map(|i| {
                f.set(vr("x"), Value::Real(i as f64 * dx)).unwrap();
                f.do_step(i as f64 * h, h).unwrap();
                real(f, "fz").to_bits()
            })
            .collect()
    };
    run(&mut f, 0, 2300);
    let saved = f.save();
    let first = run(&mut f, 2300, 200);
    f.restore(&saved).unwrap();
    assert_eq!(run(&mut f, 2300, 200), first);

    // a second instance, stepped in between, changes nothing
    let mut g = initialised("dec", V);
    f.restore(&saved).unwrap();
    run(&mut g, 0, 2400);
    assert_eq!(run(&mut f, 2300, 200), first);

    f.reset();
    assert_eq!(f.phase(), envsim_fmu::Phase::Instantiated);
    assert_eq!(
        f.get(vr("road"), Kind::String).unwrap(),
        &Value::String(String::new())
    );
    let mut again = initialised("dec", V);
    let fresh = run(&mut again, 0, 2500);
    let mut f = initialised("dec", V);
    assert_eq!(run(&mut f, 0, 2500), fresh);
}

#[test]
fn a_long_host_step_sub_steps_and_converges() {
    let (dx, _) = road_z();
    // 20 road samples per host step: far beyond RK4's stable step
    let run = |h: f64| {
        let mut f = initialised("dec", V);
        let steps = (0.1 / h).round() as usize;
        for i in 0..steps {
            f.set(vr("x"), Value::Real(i as f64 * h * V)).unwrap();
            f.do_step(i as f64 * h, h).unwrap();
        }
        real(&mut f, "fz")
    };
    let coarse = run(20.0 * dx / V);
    let fine = run(dx / V);
    assert!(
        coarse.is_finite() && (coarse - fine).abs() < 0.02 * fine.abs(),
        "{coarse} vs {fine}"
    );
}

fn init_err(set: &[(&str, Value)]) -> Error {
    let mut f = Instance::new(None);
    f.set(vr("road"), Value::String(ROAD.into())).unwrap();
    for (n, v) in set {
        f.set(vr(n), v.clone()).unwrap();
    }
    f.enter_initialization().unwrap();
    f.exit_initialization().unwrap_err()
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let e = init_err(&[("road", Value::String("/no/such/road.csv".into()))]).to_string();
    assert!(e.contains("/no/such/road.csv"), "{e}");
    let e = init_err(&[("tyre", Value::String("/no/such/tyre.tir".into()))]).to_string();
    assert!(e.contains("/no/such/tyre.tir"), "{e}");
    let e = init_err(&[("model", Value::String("dec9".into()))]).to_string();
    assert!(e.starts_with("model: "), "{e}");
    let e = init_err(&[("integrator", Value::String("euler".into()))]).to_string();
    assert!(e.starts_with("integrator: "), "{e}");
    let e = init_err(&[
        ("in_plane", Value::Boolean(true)),
        ("vx", Value::Real(-1.0)),
    ])
    .to_string();
    assert!(e.starts_with("vx: "), "{e}");
    let e = init_err(&[
        ("road", Value::String(CRG.into())),
        ("v_lateral", Value::Real(50.0)),
    ])
    .to_string();
    assert!(e.contains("50"), "{e}");
    let e = init_err(&[("x", Value::Real(-3.0))]).to_string();
    assert!(e.contains("off the road"), "{e}");

    let mut f = initialised("dec", V);
    let e = f
        .set(vr("vz"), Value::Real(f64::NAN))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("vz = NaN"), "{e}");
    let e = f.do_step(0.0, -1e-3).unwrap_err().to_string();
    assert!(e.contains("-0.001"), "{e}");
    assert!(f.set(vr("fz"), Value::Real(1.0)).is_err());
    assert!(f.set(vr("model"), Value::String("scp".into())).is_err());
    assert!(f.get(vr("model"), Kind::Real).is_err());
    // the wheel driven past the road's end
    f.set(vr("x"), Value::Real(19.99)).unwrap();
    let e = f.do_step(0.0, 1.0).unwrap_err().to_string();
    assert!(e.contains("off the road"), "{e}");
}

#[test]
fn the_crg_long_section_runs() {
    let x0 = 730.0;
    let mut f = on_road(CRG, &[("vx", Value::Real(10.0)), ("x", Value::Real(x0))]);
    f.set(vr("x"), Value::Real(x0)).unwrap();
    let h = 1e-3;
    let mut fmax = 0.0f64;
    for i in 0..500 {
        f.set(vr("x"), Value::Real(x0 + i as f64 * h * 10.0))
            .unwrap();
        f.do_step(i as f64 * h, h).unwrap();
        fmax = fmax.max(real(&mut f, "fz"));
    }
    assert!(fmax > 4000.0 && fmax.is_finite());
}

#[test]
fn dec3d_on_the_grid_equals_the_grid_run() {
    use envsim::setup::RoadKind;
    let road = envsim::formats::read_crg(CRG).unwrap();
    let (u0, du, v) = (road.grid.u0, road.grid.du, 0.3);
    let spec = SimulationSpec {
        speed: 10.0,
        road: RoadKind::Grid { v },
        envelope: Some(EnvelopeSpec::new(ModelKind::Dec3d)),
        ..SimulationSpec::default()
    };
    let mut run = spec
        .resolve()
        .unwrap()
        .grid_runner(du, u0, road.v())
        .unwrap();
    let col = run.columns().iter().position(|c| c == "f_axle").unwrap();
    let filled = road.filled().unwrap();
    let mut cells = Vec::new();
    let mut want = Vec::new();
    for i in 0..road.nu() {
        envsim::pipeline3d::crg_row(&road, filled, i, &mut cells);
        if let Some(r) = run.push(u0 + i as f64 * du, &cells).unwrap() {
            want.push(r[col]);
        }
    }
    want.extend(run.finish().unwrap().iter().map(|r| r[col]));
    assert_eq!(want.len(), road.nu());

    let mut f = on_road(
        CRG,
        &[
            ("model", Value::String("dec3d".into())),
            ("v_lateral", Value::Real(v)),
            ("vx", Value::Real(10.0)),
            ("x", Value::Real(u0)),
        ],
    );
    let h = du / 10.0;
    let mut worst = rel(real(&mut f, "fz"), want[0]);
    for (i, w) in want.iter().enumerate().skip(1) {
        f.set(vr("x"), Value::Real(u0 + (i - 1) as f64 * du))
            .unwrap();
        f.do_step((i - 1) as f64 * h, h).unwrap();
        worst = worst.max(rel(real(&mut f, "fz"), *w));
    }
    assert!(worst <= 1e-9, "worst relative difference {worst:e}");
    // dec3d on a profile is refused naming the model
    let e = init_err(&[("model", Value::String("dec3d".into()))]).to_string();
    assert!(e.starts_with("model: "), "{e}");
}

/// The vertical contact law keeps the speed `|vx|` of initialisation (its
/// static compression is the reference of the states and of `z_static`):
/// on a flat road a tyre whose stiffness grows with speed (`Q_V2`) stays in
/// its static equilibrium when the host then drives it faster, and a tyre
/// initialised at the higher speed rides at another height.
#[test]
fn the_contact_law_keeps_the_speed_of_initialisation() {
    let dir = tempfile::tempdir().unwrap();
    let tir = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/data/tno_205_60r15.tir"
    ))
    .unwrap();
    let at = tir.find("Q_V1").unwrap();
    let tir = format!("{}Q_V2 = 0.04\n{}", &tir[..at], &tir[at..]);
    let tir_path = dir.path().join("qv2.tir");
    std::fs::write(&tir_path, tir).unwrap();
    let road = dir.path().join("flat.csv");
    let rows: String = (0..=4000)
        .map(|i| format!("{:?},0.0\n", i as f64 * 0.01))
        .collect();
    std::fs::write(&road, format!("x,z\n{rows}")).unwrap();
    let start = |vx: f64| {
        let mut f = on_road(
            road.to_str().unwrap(),
            &[
                ("tyre", Value::String(tir_path.to_str().unwrap().into())),
                ("vx", Value::Real(vx)),
            ],
        );
        let z0 = real(&mut f, "z_static");
        (f, z0)
    };
    let (mut slow, z_slow) = start(5.0);
    let (_, z_fast) = start(30.0);
    assert!(
        (z_slow - z_fast).abs() > 1e-5,
        "Q_V2 acts: {z_slow} vs {z_fast}"
    );
    let f0 = real(&mut slow, "fz");
    let h = 1e-3;
    for k in 0..200 {
        slow.set(vr("x"), Value::Real(k as f64 * h * 30.0)).unwrap();
        slow.set(vr("vx"), Value::Real(30.0)).unwrap();
        slow.do_step(k as f64 * h, h).unwrap();
        let fz = real(&mut slow, "fz");
        assert!((fz - f0).abs() <= 1e-9 * f0, "step {k}: {fz} vs {f0}");
    }
}
