//! Damped modes of the vehicle against independent results: the quarter
//! cars of `envsim-ringmodel` (its analytic linear system) for a half car
//! whose pitch inertia decouples the axles, and the undamped labels.

use envsim_ringmodel::{Model, TyreParams};
use envsim_vehicle::{TyreSpec, Vehicle, VehicleParams};

mod common;

/// The decoupled half car and its two quarter cars (front, rear).
fn decoupled(a: f64, b: f64) -> (Vehicle, Vec<Model>) {
    let (p, qc) = common::decoupled_half_car(a, b);
    let l = a + b;
    (
        Vehicle::half(&p).unwrap(),
        vec![
            common::quarter_model(&qc, 740.0 * b / l),
            common::quarter_model(&qc, 740.0 * a / l),
        ],
    )
}

#[test]
fn decoupled_half_car_has_the_two_quarter_cars_damped_modes() {
    for (a, b) in [(1.3, 1.3), (1.0, 1.6)] {
        let (car, quarters) = decoupled(a, b);
        let modes = car.damped_modes().unwrap();
        let mut want: Vec<(f64, f64, f64)> = Vec::new();
        for q in &quarters {
            let m = q.modes().unwrap();
            for i in 0..m.freq_hz.len() {
                want.push((m.freq_hz[i], m.damped_freq_hz[i], m.damping_ratio[i]));
            }
        }
        want.sort_by(|x, y| x.0.total_cmp(&y.0));
        assert_eq!(modes.len(), want.len(), "a={a} b={b}");
        for (m, w) in modes.iter().zip(&want) {
            let tol = 1e-7 * w.0;
            assert!((m.freq_hz - w.0).abs() <= tol, "{m:?} vs {w:?}");
            assert!((m.damped_freq_hz - w.1).abs() <= tol, "{m:?} vs {w:?}");
            assert!((m.damping_ratio - w.2).abs() <= 1e-7, "{m:?} vs {w:?}");
            // λ = ω (−ζ ± i sqrt(1 − ζ²))
            let omega = 2.0 * std::f64::consts::PI * m.freq_hz;
            assert!((m.re + m.damping_ratio * omega).abs() <= 1e-9 * omega);
        }
    }
}

#[test]
fn damped_modes_carry_the_undamped_labels() {
    for name in envsim_vehicle::PRESETS {
        let p = VehicleParams::preset(name).unwrap();
        for car in [Vehicle::full(&p).unwrap(), Vehicle::half(&p).unwrap()] {
            let mut damped: Vec<String> = car
                .damped_modes()
                .unwrap()
                .into_iter()
                .map(|m| m.label)
                .collect();
            let mut undamped: Vec<String> =
                car.modes().unwrap().into_iter().map(|m| m.label).collect();
            // the body modes keep their order
            assert_eq!(damped[..2], undamped[..2], "{name}");
            damped.sort();
            undamped.sort();
            assert_eq!(damped, undamped, "{name} {:?}", car.layout());
        }
    }
}

#[test]
fn an_undamped_car_has_its_undamped_frequencies() {
    let mut p = VehicleParams::sedan();
    p.front.damper = 0.0;
    p.rear.damper = 0.0;
    let mut t = TyreParams::tno_205_60_r15();
    t.masses[0].c = 0.0;
    t.contact.c = 0.0;
    p.tyre = TyreSpec::Table(Box::new(t));
    let car = Vehicle::full(&p).unwrap();
    let damped = car.damped_modes().unwrap();
    let undamped = car.modes().unwrap();
    for (d, u) in damped.iter().zip(&undamped) {
        assert!(
            (d.freq_hz - u.freq_hz).abs() <= 1e-6 * u.freq_hz,
            "{d:?} {u:?}"
        );
        assert!(d.damping_ratio.abs() <= 1e-6, "{d:?}");
        assert_eq!(d.label, u.label);
    }
}
