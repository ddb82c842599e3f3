//! Oracle tests of the car with the in-plane ring on every corner.
#![allow(clippy::needless_range_loop)]

use envsim_ringmodel::{
    CornerRoad, CornerTop, InPlaneModel, InPlaneParams, MAX_MASSES, N_LONG, RoadSample, SimOptions,
    idx, long, simulate_in_plane,
};
use envsim_vehicle::{Error, Vehicle, VehicleParams, VehicleSim, corner_dof};
use nalgebra::DMatrix;

mod common;

use common::{DT, DX, SPEED, axle_bumps, bump, sample};

fn ring() -> InPlaneParams {
    InPlaneParams::tno_205_60_r15()
}

fn car(full: bool) -> Vehicle {
    let p = VehicleParams::sedan();
    let v = if full {
        Vehicle::full(&p)
    } else {
        Vehicle::half(&p)
    };
    v.unwrap().with_in_plane(&ring(), SPEED).unwrap()
}

#[test]
fn corner_with_the_body_held_is_the_in_plane_fixed_axle_run_bit_for_bit() {
    // the front-left corner's ring (unsprung mass on the suspension, belt,
    // contact, in-plane ring) with its top point at rest: ringmodel's
    // in-plane run of the same chain vs RK4 written here on corner_accel
    let v = car(true);
    let m: &InPlaneModel = v.corners()[0].ring.as_ref().unwrap();
    let n = m.chain().n_masses();
    let road: Vec<RoadSample> = (0..3000)
        .map(|i| sample(bump(i as f64 * DX, 0.5)))
        .collect();
    let opts = SimOptions::new(DX, SPEED).with_dt(Some(DT));
    let out = simulate_in_plane(m.params(), &road, &opts, false).unwrap();
    let fx = out.column("fx").unwrap();
    let zb = out.column("z_belt").unwrap();
    let (mut z, mut u) = ([0.0; MAX_MASSES], [0.0; MAX_MASSES]);
    let mut l = m.long_state(&m.rest());
    let acc = |z: &[f64; MAX_MASSES], u: &[f64; MAX_MASSES], l: &[f64; N_LONG], w, wdot| {
        let (mut a, mut dl) = ([0.0; MAX_MASSES], [0.0; N_LONG]);
        let road = CornerRoad { w, wdot, beta: 0.0 };
        let f = m.corner_accel(CornerTop::default(), z, u, l, road, &mut a, &mut dl);
        (a, dl, f)
    };
    let mut prev = 0.0;
    let mut peak = 0.0f64;
    for (i, s) in road.iter().enumerate() {
        let w = s.w;
        if i > 0 {
            let h = DT;
            let wdot = (w - prev) / h;
            let wm = 0.5 * (prev + w);
            let (z0, u0, l0) = (z, u, l);
            // One stage's state: the start plus `c h` times the slopes.
            let stage =
                |c: f64, us: &[f64; MAX_MASSES], a: &[f64; MAX_MASSES], d: &[f64; N_LONG]| {
                    let (mut zt, mut ut, mut lt) = (z0, u0, l0);
                    for j in 0..n {
                        zt[j] = z0[j] + c * h * us[j];
                        ut[j] = u0[j] + c * h * a[j];
                    }
                    for j in 0..N_LONG {
                        lt[j] = l0[j] + c * h * d[j];
                    }
                    (zt, ut, lt)
                };
            let (a1, d1, _) = acc(&z0, &u0, &l0, prev, wdot);
            let (zt, u2, lt) = stage(0.5, &u0, &a1, &d1);
            let (a2, d2, _) = acc(&zt, &u2, &lt, wm, wdot);
            let (zt, u3, lt) = stage(0.5, &u2, &a2, &d2);
            let (a3, d3, _) = acc(&zt, &u3, &lt, wm, wdot);
            let (zt, u4, lt) = stage(1.0, &u3, &a3, &d3);
            let (a4, d4, _) = acc(&zt, &u4, &lt, w, wdot);
            for j in 0..n {
                z[j] = z0[j] + h / 6.0 * (u0[j] + 2.0 * u2[j] + 2.0 * u3[j] + u4[j]);
                u[j] = u0[j] + h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
            }
            for j in 0..N_LONG {
                l[j] = l0[j] + h / 6.0 * (d1[j] + 2.0 * d2[j] + 2.0 * d3[j] + d4[j]);
            }
        }
        let wdot = if i > 0 { (w - prev) / DT } else { 0.0 };
        prev = w;
        let f = acc(&z, &u, &l, w, wdot).2;
        assert_eq!(z[n - 1].to_bits(), zb[i].to_bits(), "z_belt row {i}");
        assert_eq!(f.fx.to_bits(), fx[i].to_bits(), "fx row {i}");
        peak = peak.max(f.fx.abs());
    }
    assert!(peak > 100.0, "the bump loads the tyre fore-aft: {peak}");
}

#[test]
fn full_car_with_identical_tracks_is_the_half_car_bit_for_bit() {
    let p = VehicleParams::sedan();
    let mut sf = VehicleSim::new(car(true), DT).unwrap();
    let mut sh = VehicleSim::new(car(false), DT).unwrap();
    let delay = ((p.body.a + p.body.b) / DX).round() as usize;
    let mut peak = 0.0f64;
    for i in 0..6000 {
        let (wf, wr) = axle_bumps(i, delay);
        let rf = sf
            .push(&[sample(wf), sample(wf), sample(wr), sample(wr)])
            .unwrap();
        let rh = sh.push(&[sample(wf), sample(wr)]).unwrap();
        let (a, b) = (sf.state(), sh.state());
        assert_eq!(a.q[0].to_bits(), b.q[0].to_bits(), "heave, row {i}");
        assert_eq!(a.q[1].to_bits(), b.q[1].to_bits(), "pitch, row {i}");
        for (cf, ch) in [(0, 0), (1, 0), (2, 1), (3, 1)] {
            for j in 0..2 {
                let (x, y) = (a.q[corner_dof(cf, j)], b.q[corner_dof(ch, j)]);
                assert_eq!(x.to_bits(), y.to_bits(), "corner {cf} mass {j}, row {i}");
            }
            for k in 0..N_LONG {
                let (x, y) = (a.l[N_LONG * cf + k], b.l[N_LONG * ch + k]);
                assert_eq!(x.to_bits(), y.to_bits(), "corner {cf} state {k}, row {i}");
            }
            assert_eq!(rf.fz[cf].to_bits(), rh.fz[ch].to_bits());
            assert_eq!(rf.fx[cf].to_bits(), rh.fx[ch].to_bits());
            assert_eq!(rf.omega[cf].to_bits(), rh.omega[ch].to_bits());
        }
        peak = peak.max(rf.fx[0].abs());
    }
    assert!(peak > 100.0, "the bump loads the tyres fore-aft: {peak}");
}

#[test]
fn flat_road_is_free_rolling_at_the_static_loads() {
    let p = VehicleParams::sedan();
    let v = car(true);
    let g = v.gravity();
    let l = p.body.a + p.body.b;
    let mut sim = VehicleSim::new(v, DT).unwrap();
    let m = sim.vehicle().corners()[0].ring.as_ref().unwrap().clone();
    let spins: Vec<f64> = (sim.vehicle().corners().iter())
        .map(|c| c.ring.as_ref().unwrap().rest()[idx::OR])
        .collect();
    for _ in 0..2000 {
        let r = sim.push(&[sample(0.0); 4]).unwrap();
        for i in 0..4 {
            let share = if i < 2 { p.body.b } else { p.body.a };
            let unsprung = if i < 2 {
                p.front.unsprung_mass
            } else {
                p.rear.unsprung_mass
            };
            let tyre: f64 = m.chain().params().masses[1..].iter().map(|m| m.mass).sum();
            let want = p.body.mass * g * share / (2.0 * l) + g * (unsprung + tyre);
            assert!(
                (r.fz[i] - want).abs() <= 1e-9 * want,
                "fz[{i}] {} vs {want}",
                r.fz[i]
            );
            assert!(r.fx[i].abs() < 1e-9, "fx[{i}] = {}", r.fx[i]);
            let spin = spins[i];
            assert!((r.omega[i] - spin).abs() <= 1e-12 * spin, "omega[{i}]");
            assert!(r.slip[i].abs() < 1e-15, "slip[{i}]");
        }
    }
}

#[test]
fn a_cleat_under_the_front_left_loads_it_as_the_single_corner_at_first() {
    // a 10 mm, 20 mm long cleat under the front left only: in the first
    // 20 ms the body has hardly moved, so fx_fl follows the single in-plane
    // corner (its top at rest); the other wheels see little fore-aft force
    let cleat = |x: f64| if (0.3..0.32).contains(&x) { 0.01 } else { 0.0 };
    let mut sim = VehicleSim::new(car(true), DT).unwrap();
    let m = sim.vehicle().corners()[0].ring.clone().unwrap();
    let road: Vec<RoadSample> = (0..600).map(|i| sample(cleat(i as f64 * DX))).collect();
    let opts = SimOptions::new(DX, SPEED).with_dt(Some(DT));
    let single = simulate_in_plane(m.params(), &road, &opts, false).unwrap();
    let fx1 = single.column("fx").unwrap();
    let (mut worst, mut peak, mut others) = (0.0f64, 0.0f64, 0.0f64);
    for (i, s) in road.iter().enumerate() {
        let r = sim
            .push(&[*s, sample(0.0), sample(0.0), sample(0.0)])
            .unwrap();
        if i * 10 < 5000 {
            // the first 50 ms
            worst = worst.max((r.fx[0] - fx1[i]).abs());
            peak = peak.max(fx1[i].abs());
            others = others.max(r.fx[1].abs().max(r.fx[2].abs()).max(r.fx[3].abs()));
        }
    }
    eprintln!("cleat: peak fx {peak:.1} N, worst difference {worst:.2} N, others {others:.2} N");
    assert!(peak > 50.0, "the cleat loads the tyre: {peak}");
    assert!(worst < 0.05 * peak, "{worst} of {peak}");
    assert!(others < 0.05 * peak, "{others} of {peak}");
}

fn free_run(h0: f64, t_end: f64, sub: usize, implicit: bool) -> Vec<f64> {
    let v = car(true);
    let h = h0 / sub as f64;
    let mut s0 = v.rest_state();
    s0.q[0] = 0.005;
    s0.q[1] = 0.002;
    s0.u[corner_dof(0, 0)] = 0.1;
    s0.l[long::VX] = 0.05;
    let sim = if implicit {
        VehicleSim::implicit(v, h).unwrap()
    } else {
        VehicleSim::new(v, h).unwrap()
    };
    let mut sim = sim.with_state(s0);
    for _ in 0..=((t_end / h0).round() as usize) * sub {
        sim.push(&[sample(0.0); 4]).unwrap();
    }
    let s = sim.state();
    s.q.iter().chain(s.l.iter()).copied().collect()
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn rk4_and_trapezoidal_agree_and_converge_at_their_orders() {
    let h0 = 2e-5;
    let t = 0.02;
    let rk = |sub| free_run(h0, t, sub, false);
    let (a, b, c) = (rk(1), rk(2), rk(4));
    let ratio = max_diff(&a, &c) / max_diff(&b, &c);
    eprintln!("rk4 error ratio {ratio}");
    // (1 - 1/16) / (1/4 - 1/16) = 5 for 2nd order, 17 for 4th
    assert!(ratio > 14.0 && ratio < 20.0, "rk4 ratio {ratio}");
    let tr = |sub| free_run(h0, t, sub, true);
    let (x, y, z) = (tr(1), tr(2), tr(4));
    let ratio = max_diff(&x, &z) / max_diff(&y, &z);
    eprintln!("trapezoidal error ratio {ratio}");
    assert!(ratio > 4.0 && ratio < 6.0, "trapezoidal ratio {ratio}");
    let agree = max_diff(&z, &c);
    let moved = max_diff(&c, &free_run(h0, 0.0, 1, false));
    eprintln!("rk4 vs trapezoidal {agree:e} of {moved:e}");
    assert!(agree < 1e-3 * moved, "{agree} of {moved}");
}

#[test]
fn rk4_guard_covers_the_in_plane_modes() {
    let v = car(true);
    let limit = v.rk4_step_limit().unwrap();
    let vertical = Vehicle::full(&VehicleParams::sedan())
        .unwrap()
        .rk4_step_limit()
        .unwrap();
    let own = v.corners()[0]
        .ring
        .as_ref()
        .unwrap()
        .rk4_step_limit()
        .unwrap();
    eprintln!("rk4 limits: in-plane car {limit:e}, vertical car {vertical:e}, ring {own:e}");
    assert!(limit <= own && limit <= vertical);
    match VehicleSim::new(v.clone(), 1.01 * limit) {
        Err(Error::Rk4Unstable { .. }) => {}
        other => panic!("{other:?}"),
    }
    // just below the limit a displaced car stays bounded
    let mut s0 = v.rest_state();
    s0.l[long::VX] = 0.05;
    let mut sim = VehicleSim::new(v, 0.99 * limit).unwrap().with_state(s0);
    for _ in 0..20000 {
        sim.push(&[sample(0.0); 4]).unwrap();
    }
    assert!(sim.state().l[long::X].abs() < 1e-3);
}

#[test]
fn modes_are_the_vertical_car_and_each_corner_ring_block() {
    // on a flat road at free rolling the longitudinal states do not move
    // the vertical ones (F_t = 0, sin α = 0): the linearised car is block
    // triangular, its eigenvalues the vertical car's and each corner's
    // longitudinal block of the ring's own Jacobian (written out here from
    // InPlaneModel::jacobian, not from the vehicle)
    let v = car(true);
    let modes = v.damped_modes().unwrap();
    let vertical = Vehicle::full(&VehicleParams::sedan())
        .unwrap()
        .damped_modes()
        .unwrap();
    let mut want: Vec<(f64, f64)> = vertical.iter().map(|m| (m.re, m.im)).collect();
    for c in v.corners() {
        let r = c.ring.as_ref().unwrap();
        let j = r.jacobian(&r.rest(), 0.0, 0.0);
        let ls = [idx::X, idx::VX, idx::PHI, idx::OB, idx::OR, idx::U];
        let block = DMatrix::from_fn(6, 6, |a, b| j[(ls[a], ls[b])]);
        for l in block.complex_eigenvalues().iter().filter(|l| l.im >= 0.0) {
            want.push((l.re, l.im));
        }
    }
    assert_eq!(modes.len(), want.len(), "{modes:?}");
    for m in &modes {
        let best = want
            .iter()
            .map(|(re, im)| ((m.re - re).powi(2) + (m.im - im).powi(2)).sqrt())
            .fold(f64::INFINITY, f64::min);
        let size = (m.re * m.re + m.im * m.im).sqrt().max(1.0);
        assert!(best < 1e-4 * size, "{m:?}: {best}");
    }
    for label in [
        "tyre belt fore-aft front",
        "tyre belt wind-up rear",
        "tyre rim spin front",
        "bounce",
    ] {
        assert!(
            modes.iter().any(|m| m.label == label),
            "{label}: {:?}",
            modes.iter().map(|m| &m.label).collect::<Vec<_>>()
        );
    }
}

#[test]
fn a_nan_road_sample_names_the_wheel_and_row() {
    let mut sim = VehicleSim::new(car(true), DT).unwrap();
    sim.push(&[sample(0.0); 4]).unwrap();
    let e = sim
        .push(&[sample(0.0), sample(0.0), sample(f64::NAN), sample(0.0)])
        .unwrap_err();
    assert_eq!(
        e,
        Error::NonFiniteInput {
            wheel: "rl",
            index: 1
        }
    );
}

#[test]
fn the_implicit_rule_covers_the_ring_beyond_the_rk4_limit() {
    let v = car(true);
    let limit = v.rk4_step_limit().unwrap();
    let mut sim = VehicleSim::implicit(v, 4.0 * limit).unwrap();
    let mut peak = 0.0f64;
    for i in 0..4000 {
        let x = i as f64 * 4.0 * limit * SPEED;
        let r = sim.push(&[sample(bump(x, 0.5)); 4]).unwrap();
        peak = peak.max(r.fx[0].abs());
        assert!(r.fx[0].abs() < 1e5);
    }
    assert!(peak > 10.0, "{peak}");
}
