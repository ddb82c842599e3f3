//! Set-ups shared by the vehicle's test files.
#![allow(dead_code)]

use envsim_ringmodel::{Model, TyreParams};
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
