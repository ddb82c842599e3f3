//! The body's pitch and roll accelerations and the named body points of
//! the output rows, against a finite difference of the state's rates and
//! against the body's equations of motion written out here.

use envsim_ringmodel::RoadSample;
use envsim_vehicle::{
    Error, PointParams, SEAT, SeatParams, Vehicle, VehicleParams, VehicleRow, VehicleSim,
    VehicleState, corner_dof,
};

const DT: f64 = 1e-4;
const SPEED: f64 = 20.0;

/// A 20 mm cosine bump `len` m long from `x0` (C¹).
fn bump(x: f64, x0: f64, len: f64) -> f64 {
    if x < x0 || x > x0 + len {
        0.0
    } else {
        0.01 * (1.0 - (2.0 * std::f64::consts::PI * (x - x0) / len).cos())
    }
}

/// The sedan with a seat off the centre line (so that every body term
/// of the equations is exercised).
fn car() -> VehicleParams {
    let mut p = VehicleParams::sedan();
    p.seat = Some(SeatParams {
        x: -0.2,
        y: 0.37,
        mass: 75.0,
        stiffness: 47_000.0,
        damping: 1_100.0,
    });
    p
}

/// Runs the full car over a bump under the left wheels and another under
/// the right ones (the rear wheels a wheelbase later): every row, and the
/// state after it.
fn run(p: &VehicleParams, steps: usize) -> Vec<(VehicleRow, VehicleState)> {
    let mut sim = VehicleSim::new(Vehicle::full(p).unwrap(), DT).unwrap();
    let l = p.body.a + p.body.b;
    let mut out = Vec::with_capacity(steps);
    for i in 0..steps {
        let x = i as f64 * DT * SPEED;
        let left = |x: f64| bump(x, 1.0, 0.8);
        let right = |x: f64| bump(x, 1.6, 1.2);
        let s = |w| RoadSample { w, beta: 0.0 };
        let row = sim
            .push(&[s(left(x)), s(right(x)), s(left(x - l)), s(right(x - l))])
            .unwrap();
        out.push((row, *sim.state()));
    }
    out
}

#[test]
fn pitch_and_roll_accelerations_are_the_rates_derivatives() {
    let rows = run(&car(), 3000);
    let (mut worst, mut peak) = ([0.0f64; 3], [0.0f64; 3]);
    for k in 1..rows.len() - 1 {
        let (r, _) = &rows[k];
        for (d, got) in [(0, r.a_body), (1, r.theta_dd), (2, r.phi_dd)] {
            let fd = (rows[k + 1].1.u[d] - rows[k - 1].1.u[d]) / (2.0 * DT);
            worst[d] = worst[d].max((got - fd).abs());
            peak[d] = peak[d].max(fd.abs());
        }
    }
    eprintln!("central differences of the rates: worst {worst:?} of peaks {peak:?}");
    for d in 0..3 {
        assert!(peak[d] > 0.1, "the bumps move coordinate {d}: {peak:?}");
        assert!(
            worst[d] <= 1e-4 * peak[d],
            "coordinate {d}: {worst:?} of {peak:?}"
        );
    }
}

#[test]
fn pitch_and_roll_accelerations_obey_the_body_equations() {
    let p = car();
    let (b, s) = (&p.body, p.seat.as_ref().unwrap());
    let rows = run(&p, 2500);
    let corners = [
        (b.a, 0.5 * b.track_front, &p.front),
        (b.a, -0.5 * b.track_front, &p.front),
        (-b.b, 0.5 * b.track_rear, &p.rear),
        (-b.b, -0.5 * b.track_rear, &p.rear),
    ];
    let mut checked = 0;
    for (row, st) in rows.iter().step_by(50) {
        let (q, u) = (&st.q, &st.u);
        let point = |x: f64, y: f64| (q[0] + x * q[1] + y * q[2], u[0] + x * u[1] + y * u[2]);
        // suspension travel and rate (compression positive) per corner
        let mut travel = [(0.0, 0.0); 4];
        for (i, &(x, y, _)) in corners.iter().enumerate() {
            let (zp, vp) = point(x, y);
            travel[i] = (q[corner_dof(i, 0)] - zp, u[corner_dof(i, 0)] - vp);
        }
        let (mut fz, mut my, mut mx) = (0.0, 0.0, 0.0);
        for (i, &(x, y, ax)) in corners.iter().enumerate() {
            let (l, r) = if i < 2 { (0, 1) } else { (2, 3) };
            let bar = ax.anti_roll * (travel[l].0 - travel[r].0);
            let df = ax.spring * travel[i].0
                + ax.damper * travel[i].1
                + if y > 0.0 { bar } else { -bar };
            fz += df;
            my += x * df;
            mx += y * df;
        }
        let (zs, vs) = point(s.x, s.y);
        let f_seat = s.stiffness * (zs - q[SEAT]) + s.damping * (vs - u[SEAT]);
        let want = [
            (fz - f_seat) / b.mass,
            (my - s.x * f_seat) / b.i_pitch,
            (mx - s.y * f_seat) / b.i_roll,
        ];
        let got = [row.a_body, row.theta_dd, row.phi_dd];
        for d in 0..3 {
            assert!(
                (got[d] - want[d]).abs() <= 1e-9 * want[d].abs().max(1e-3),
                "coordinate {d} at t = {}: {} vs {}",
                st.t,
                got[d],
                want[d]
            );
        }
        checked += 1;
    }
    assert!(checked >= 50);
}

#[test]
fn body_points_move_with_the_body() {
    let p = car();
    let b = &p.body;
    let rows = run(&p, 3000);
    let (x, y) = (b.a, 0.5 * b.track_front);
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for k in 0..rows.len() {
        let (r, st) = &rows[k];
        // the centre of mass is the body's heave, exactly
        assert_eq!(r.at_point(0.0, 0.0), (r.z_body, r.a_body), "row {k}");
        // the front-left body point, over the front axle line: the unsprung
        // mass minus the suspension travel
        let (z, a) = r.at_point(x, y);
        let want_z = st.q[corner_dof(0, 0)] - r.travel[0];
        assert!((z - want_z).abs() <= 1e-15, "row {k}: {z} vs {want_z}");
        if k > 0 && k + 1 < rows.len() {
            let v = |s: &VehicleState| s.u[0] + x * s.u[1] + y * s.u[2];
            let fd = (v(&rows[k + 1].1) - v(&rows[k - 1].1)) / (2.0 * DT);
            worst = worst.max((a - fd).abs());
            peak = peak.max(fd.abs());
        }
    }
    assert!(peak > 1.0, "the front-left point moves: {peak}");
    assert!(worst <= 1e-4 * peak, "{worst} of {peak}");
}

#[test]
fn named_points_are_checked_once_here() {
    let with = |points: Vec<PointParams>| {
        let mut p = VehicleParams::sedan();
        p.points = points;
        p.validate()
    };
    assert_eq!(
        with(vec![
            PointParams::new("driver_floor", -0.2, 0.37),
            PointParams::new("p2", 1.0, 0.0),
        ]),
        Ok(())
    );
    for (name, why) in [
        ("Driver", "lower-case"),
        ("2nd", "lower-case"),
        ("", "lower-case"),
        ("a-b", "lower-case"),
        ("body", "taken"),
        ("seat", "taken"),
        (&"x".repeat(33), "32 characters"),
    ] {
        let e = with(vec![PointParams::new(name, 0.0, 0.0)]).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidPoint { name: n, .. } if n == name)
                && e.to_string().contains(why),
            "{name:?}: {e}"
        );
    }
    let e = with(vec![
        PointParams::new("p", 0.0, 0.0),
        PointParams::new("p", 1.0, 0.0),
    ])
    .unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    for (x, y, key) in [
        (f64::NAN, 0.0, "points.p.x"),
        (0.0, f64::INFINITY, "points.p.y"),
    ] {
        let e = with(vec![PointParams::new("p", x, y)]).unwrap_err();
        assert!(
            matches!(&e, Error::InvalidParameter { key: k, .. } if k == key),
            "{e}"
        );
    }
    // TOML: [[points]], read back identically; unknown keys refused
    let text = format!(
        "{}\n[[points]]\nname = \"driver_floor\"\nx = -0.2\ny = 0.37\n",
        VehicleParams::sedan().to_toml_string()
    );
    let p = VehicleParams::from_toml_str(&text).unwrap();
    assert_eq!(p.points, vec![PointParams::new("driver_floor", -0.2, 0.37)]);
    assert_eq!(
        VehicleParams::from_toml_str(&p.to_toml_string()).unwrap(),
        p
    );
    let bad = text.replace("y = 0.37", "z = 0.37");
    assert!(matches!(
        VehicleParams::from_toml_str(&bad),
        Err(Error::Toml { .. })
    ));
    let dup = format!("{text}[[points]]\nname = \"driver_floor\"\nx = 0.0\n");
    let p = VehicleParams::from_toml_str(&dup).unwrap();
    assert!(matches!(Vehicle::full(&p), Err(Error::InvalidPoint { .. })));
}
