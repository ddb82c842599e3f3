//! Set-ups shared by the vehicle's test files.
#![allow(dead_code)]

use envsim_ringmodel::{Model, RoadSample, TyreParams};
use envsim_vehicle::{TyreSpec, VehicleParams};

/// The half car whose pitch inertia decouples its axles (`I/2 = (m/2) a b`,
/// body mass m/2 = 740 kg) on the suspension of ringmodel's quarter-car
/// preset, and that preset (whose body mass the caller sets to the axle's
/// share: (m/2) b/L front, (m/2) a/L rear).
pub fn decoupled_half_car(a: f64, b: f64) -> (VehicleParams, TyreParams) {
    let qc = TyreParams::quarter_car();
    let mut p = VehicleParams::sedan();
    p.body.mass = 1480.0;
    p.body.i_pitch = 1480.0 * a * b;
    p.body.a = a;
    p.body.b = b;
    for ax in [&mut p.front, &mut p.rear] {
        ax.spring = qc.masses[1].k;
        ax.damper = qc.masses[1].c;
        ax.unsprung_mass = qc.masses[1].mass;
        ax.anti_roll = 0.0;
    }
    p.tyre = TyreSpec::Preset {
        preset: "tno-205-60-r15".into(),
    };
    (p, qc)
}

/// The quarter car of [`decoupled_half_car`] with body mass `mass`.
pub fn quarter_model(qc: &TyreParams, mass: f64) -> Model {
    let mut q = qc.clone();
    q.masses[0].mass = mass;
    Model::new(&q).unwrap()
}

/// The road's sample spacing of the bump tests (m).
pub const DX: f64 = 0.001;
/// Their speed (m/s).
pub const SPEED: f64 = 10.0;
/// Their time step: one sample per step (s).
pub const DT: f64 = DX / SPEED;

/// A 20 mm cosine bump 0.5 m long starting at `x0`.
pub fn bump(x: f64, x0: f64) -> f64 {
    let l = 0.5;
    if x < x0 || x > x0 + l {
        0.0
    } else {
        0.01 * (1.0 - (2.0 * std::f64::consts::PI * (x - x0) / l).cos())
    }
}

/// An effective road sample of height `w` and no slope.
pub fn sample(w: f64) -> RoadSample {
    RoadSample { w, beta: 0.0 }
}

/// Row `i` of [`bump`] at 0.5 m under the front axle and `delay` rows
/// later under the rear one: the heights `(front, rear)`.
pub fn axle_bumps(i: usize, delay: usize) -> (f64, f64) {
    let wf = bump(i as f64 * DX, 0.5);
    let wr = if i >= delay {
        bump((i - delay) as f64 * DX, 0.5)
    } else {
        0.0
    };
    (wf, wr)
}
