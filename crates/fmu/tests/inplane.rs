//! The FMU's in-plane ring and implicit integrator against the project's
//! fixed-axle runs (`SimulationSpec::simulate`, what `envsim simulate
//! [--in-plane] [--integrator implicit]` runs) and against the library's
//! prescribed-axle steppers below a moving wheel centre.

use std::path::PathBuf;

use envsim::envelope::{EnvelopeSpec, ModelKind};
use envsim::setup::{InPlaneSpec, SimulationSpec, TyreSource};
use envsim_fmu::Instance;
use envsim_fmu::vars::Value;
use envsim_ringmodel::{InPlaneParams, Integrator};

mod common;
use common::{V, real, rel, road_z, vr};

/// The TNO in-plane parameters with a rim too heavy to change its spin
/// (1e30 kg m²: `Ω̇_r h` is below the last bit of `Ω_r`), so the free-rolling
/// fixed-axle run has the rim the FMU is driven with: the free-rolling spin.
fn heavy_rim(dir: &tempfile::TempDir) -> PathBuf {
    let mut p = InPlaneParams::tno_205_60_r15();
    p.rim_iyy = 1e30;
    let path = dir.path().join("heavy-rim.toml");
    std::fs::write(&path, p.to_toml_string()).unwrap();
    path
}

/// The instance at rest, the rim at its free-rolling spin.
fn instance(tyre: &str, in_plane: bool, integrator: &str) -> Instance {
    common::rolling(
        &[
            ("tyre", Value::String(tyre.into())),
            ("in_plane", Value::Boolean(in_plane)),
            ("integrator", Value::String(integrator.into())),
            ("vx", Value::Real(V)),
        ],
        1.0,
    )
}

/// Drives `f` along the road at `V` (x = V t, step dx/V) and returns the
/// worst relative difference of `fz, fx, my` from the columns given.
fn worst(f: &mut Instance, dx: f64, cols: &[(&str, Vec<f64>)]) -> f64 {
    let h = dx / V;
    let n = cols[0].1.len();
    let mut worst = 0.0f64;
    for i in 0..n {
        if i > 0 {
            f.set(vr("x"), Value::Real((i - 1) as f64 * dx)).unwrap();
            f.do_step((i - 1) as f64 * h, h).unwrap();
        }
        for (name, col) in cols {
            worst = worst.max(rel(real(f, name), col[i]));
        }
    }
    worst
}

#[test]
fn in_plane_fixed_axle_equals_the_in_plane_run() {
    let dir = tempfile::tempdir().unwrap();
    let tyre = heavy_rim(&dir);
    let (dx, z) = road_z();
    let (kt, ct) = InPlaneParams::tno_205_60_r15().windup();
    for (name, integrator) in [("rk4", Integrator::Rk4), ("implicit", Integrator::Implicit)] {
        let spec = SimulationSpec {
            tyre: TyreSource::Toml(tyre.clone()),
            speed: V,
            envelope: Some(EnvelopeSpec::new(ModelKind::Dec)),
            in_plane: Some(InPlaneSpec::default()),
            integrator,
            ..SimulationSpec::default()
        };
        let out = spec.resolve().unwrap().simulate(&z, None, dx).unwrap();
        let col = |n: &str| out.column(n).unwrap().to_vec();
        let mut f = instance(tyre.to_str().unwrap(), true, name);
        let omega_r = real(&mut f, "omega_free");
        let my: Vec<f64> = col("theta_b")
            .iter()
            .zip(col("omega"))
            .map(|(phi, ob)| kt * phi + ct * (ob - omega_r))
            .collect();
        let fx = col("f_axle_x");
        assert!(
            fx.iter().any(|v| v.abs() > 10.0),
            "the road makes a fore-aft force"
        );
        let w = worst(&mut f, dx, &[("fz", col("f_axle")), ("fx", fx), ("my", my)]);
        assert!(w <= 1e-9, "{name}: worst relative difference {w:e}");
    }
}

#[test]
fn implicit_fixed_axle_equals_the_implicit_run() {
    let (dx, z) = road_z();
    let spec = SimulationSpec {
        speed: V,
        envelope: Some(EnvelopeSpec::new(ModelKind::Dec)),
        integrator: Integrator::Implicit,
        ..SimulationSpec::default()
    };
    let out = spec.resolve().unwrap().simulate(&z, None, dx).unwrap();
    let mut f = instance("tno-205-60-r15", false, "implicit");
    let w = worst(
        &mut f,
        dx,
        &[("fz", out.column("f_axle").unwrap().to_vec())],
    );
    assert!(w <= 1e-9, "worst relative difference {w:e}");
}

/// A wheel centre bouncing, the rim braked and the speed changing, through
/// the FMU and through the library's prescribed-axle stepper on the road
/// the FMU reports (`w`, `beta` at the ends of each step).
#[test]
fn in_plane_moving_axle_equals_the_library_stepper() {
    use envsim_ringmodel::{AxleInPlane, AxleMotion, InPlaneModel, RoadSample, idx, shift_speed};
    let p = InPlaneParams::tno_205_60_r15();
    let h = 1e-3;
    let mut f = instance("tno-205-60-r15", true, "rk4");
    let z0 = real(&mut f, "z_static");
    let omega0 = real(&mut f, "omega_free");
    let mut model = InPlaneModel::new(&p, V).unwrap().driven();
    let w_ref = real(&mut f, "w");
    let mut from = RoadSample {
        w: 0.0,
        beta: real(&mut f, "beta"),
    };
    let mut y = model.equilibrium(from.beta).unwrap();
    assert_eq!(y[idx::OR], omega0);
    let (mut speed, mut x) = (V, 0.0);
    let (mut worst, mut most_fx) = (0.0f64, 0.0f64);
    for k in 0..400 {
        let t = k as f64 * h;
        let vx = if k < 200 { V } else { V - 2.0 };
        let (zt, vz) = (0.004 * (30.0 * t).sin(), 0.12 * (30.0 * t).cos());
        let omega = omega0 * (1.0 - 0.03 * (t / 0.4));
        for (n, v) in [
            ("x", x),
            ("vx", vx),
            ("z", z0 + zt),
            ("vz", vz),
            ("omega", omega),
        ] {
            f.set(vr(n), Value::Real(v)).unwrap();
        }
        f.do_step(t, h).unwrap();
        let to = RoadSample {
            w: real(&mut f, "w") - w_ref,
            beta: real(&mut f, "beta"),
        };
        if vx != speed {
            model.set_motion(vx, 0.0).unwrap();
            shift_speed(&model, &mut y, vx - speed);
            speed = vx;
        }
        let limit = model.rk4_step_limit().unwrap();
        assert!(h <= limit, "one step per communication step ({limit:e})");
        let mut ring = AxleInPlane::new(&model, Integrator::Rk4, h, limit).unwrap();
        ring.step(&mut y, AxleMotion { z: zt, v: vz }, omega, from, to)
            .unwrap();
        let end = AxleMotion {
            z: zt + vz * h,
            v: vz,
        };
        let lib = ring.forces(&y, end, to, (to.w - from.w) / h);
        for (name, v) in [("fz", lib.fz), ("fx", lib.fx), ("my", lib.my)] {
            worst = worst.max(rel(real(&mut f, name), v));
        }
        most_fx = most_fx.max(lib.fx.abs());
        from = to;
        x += vx * h;
    }
    assert!(worst <= 1e-9, "worst relative difference {worst:e}");
    assert!(
        most_fx > 100.0,
        "the braked rim makes a longitudinal force: {most_fx}"
    );
}
