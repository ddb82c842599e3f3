//! Oracle tests of the vehicle models: each against an independent result.

use envsim_ringmodel::{
    CornerRoad, CornerTop, MAX_MASSES, Model, SimOptions, Simulator, TopKind, TyreParams,
};
use envsim_vehicle::{
    Error, SEAT, SeatParams, TyreSpec, Vehicle, VehicleParams, VehicleSim, VehicleState, corner_dof,
};
use nalgebra::DMatrix;

mod common;

use common::{DT, DX, SPEED, axle_bumps, bump, sample};

#[test]
fn full_car_with_identical_tracks_is_the_half_car_bit_for_bit() {
    let p = VehicleParams::sedan();
    let full = Vehicle::full(&p).unwrap();
    let half = Vehicle::half(&p).unwrap();
    let mut sf = VehicleSim::new(full, DT).unwrap();
    let mut sh = VehicleSim::new(half, DT).unwrap();
    let l = p.body.a + p.body.b;
    let delay = (l / DX).round() as usize;
    let mut moved = 0.0f64;
    for i in 0..6000 {
        let (wf, wr) = axle_bumps(i, delay);
        let rf = sf
            .push(&[sample(wf), sample(wf), sample(wr), sample(wr)])
            .unwrap();
        let rh = sh.push(&[sample(wf), sample(wr)]).unwrap();
        let (a, b) = (sf.state(), sh.state());
        assert_eq!(a.q[0].to_bits(), b.q[0].to_bits(), "heave, row {i}");
        assert_eq!(a.q[1].to_bits(), b.q[1].to_bits(), "pitch, row {i}");
        assert_eq!(a.q[2], 0.0, "roll, row {i}");
        for (cf, ch) in [(0, 0), (1, 0), (2, 1), (3, 1)] {
            for j in 0..2 {
                let (x, y) = (a.q[corner_dof(cf, j)], b.q[corner_dof(ch, j)]);
                assert_eq!(x.to_bits(), y.to_bits(), "corner {cf} mass {j}, row {i}");
            }
            assert_eq!(rf.fz[cf].to_bits(), rh.fz[ch].to_bits());
        }
        assert_eq!(rf.a_body.to_bits(), rh.a_body.to_bits());
        moved = moved.max(a.q[0].abs());
    }
    assert!(moved > 1e-3, "the bump moves the body: {moved}");
}

/// Two quarter cars of `envsim-ringmodel` (free top: body, rim, belt) with
/// the given body masses, and the half car whose pitch inertia decouples them.
fn half_vs_quarter_cars(a: f64, b: f64) {
    let l = a + b;
    let (p, qc) = common::decoupled_half_car(a, b);
    let car = Vehicle::half(&p).unwrap();
    let mut sim = VehicleSim::new(car, DT).unwrap();
    // the quarter cars: body mass (m/2) b/L front, (m/2) a/L rear
    let quarter = |mass: f64| {
        let opts = SimOptions::new(DX, SPEED);
        let s = Simulator::new(common::quarter_model(&qc, mass), &opts).unwrap();
        assert_eq!(s.substeps(), 1);
        s
    };
    let mut qf = quarter(740.0 * b / l);
    let mut qr = quarter(740.0 * a / l);
    let delay = (l / DX).round() as usize;
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for i in 0..8000 {
        let wf = bump(i as f64 * DX, 0.5);
        let wr = if i >= delay {
            bump((i - delay) as f64 * DX, 0.5)
        } else {
            0.0
        };
        let row = sim.push(&[sample(wf), sample(wr)]).unwrap();
        let rf = qf.push(sample(wf)).unwrap();
        let rr = qr.push(sample(wr)).unwrap();
        let s = sim.state();
        for (corner, x, r) in [(0, a, &rf), (1, -b, &rr)] {
            let point = s.q[0] + x * s.q[1];
            let pairs = [
                (point, r.z[0]),
                (s.q[corner_dof(corner, 0)], r.z[1]),
                (s.q[corner_dof(corner, 1)], r.z[2]),
            ];
            for (u, v) in pairs {
                worst = worst.max((u - v).abs());
                scale = scale.max(v.abs());
            }
            assert!(
                (row.fz[corner] - r.fz).abs() <= 1e-9 * r.fz.abs().max(1.0),
                "fz corner {corner} row {i}: {} vs {}",
                row.fz[corner],
                r.fz
            );
        }
    }
    assert!(scale > 5e-3, "the bump moves the cars: {scale}");
    eprintln!("half vs quarter cars a={a} b={b}: worst {worst:e} of {scale:e}");
    assert!(
        worst <= 1e-10 * scale,
        "worst difference {worst:e} of {scale:e}"
    );
}

#[test]
fn half_car_with_decoupled_pitch_is_two_quarter_cars() {
    // a = b: both quarter cars are today's quarter-car preset (370 kg body)
    half_vs_quarter_cars(1.3, 1.3);
    // a != b: body masses 740 b/L and 740 a/L
    half_vs_quarter_cars(1.0, 1.6);
}

#[test]
fn corner_with_top_at_rest_is_the_fixed_axle_run_bit_for_bit() {
    // the chain of a vehicle corner (unsprung mass on the suspension, belt,
    // contact) on a fixed axle: ringmodel's own RK4 run vs RK4 written here
    // on `corner_accel` with the top at rest
    let mut p = TyreParams::quarter_car();
    p.masses.remove(0);
    p.top.kind = TopKind::Fixed;
    p.top.static_load = Some(4000.0);
    let model = Model::new(&p).unwrap();
    let mut sim = Simulator::new(model.clone(), &SimOptions::new(DX, SPEED)).unwrap();
    let n = model.n_masses();
    let (mut z, mut v) = ([0.0; MAX_MASSES], [0.0; MAX_MASSES]);
    let acc = |z: &[f64; MAX_MASSES], v: &[f64; MAX_MASSES], w: f64, wdot: f64| {
        let mut a = [0.0; MAX_MASSES];
        let road = CornerRoad { w, wdot, beta: 0.0 };
        model.corner_accel(CornerTop::default(), z, v, road, &mut a);
        a
    };
    let mut prev = 0.0;
    for i in 0..3000 {
        let w = bump(i as f64 * DX, 0.5);
        let row = sim.push(sample(w)).unwrap();
        if i > 0 {
            let h = DT;
            let wdot = (w - prev) / h;
            let wm = 0.5 * (prev + w);
            let (z0, v0) = (z, v);
            let a1 = acc(&z0, &v0, prev, wdot);
            let (mut zt, mut vt) = (z0, v0);
            for j in 0..n {
                zt[j] = z0[j] + 0.5 * h * v0[j];
                vt[j] = v0[j] + 0.5 * h * a1[j];
            }
            let v2 = vt;
            let a2 = acc(&zt, &v2, wm, wdot);
            for j in 0..n {
                zt[j] = z0[j] + 0.5 * h * v2[j];
                vt[j] = v0[j] + 0.5 * h * a2[j];
            }
            let v3 = vt;
            let a3 = acc(&zt, &v3, wm, wdot);
            for j in 0..n {
                zt[j] = z0[j] + h * v3[j];
                vt[j] = v0[j] + h * a3[j];
            }
            let v4 = vt;
            let a4 = acc(&zt, &v4, w, wdot);
            for j in 0..n {
                z[j] = z0[j] + h / 6.0 * (v0[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
                v[j] = v0[j] + h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
            }
        }
        prev = w;
        for j in 0..n {
            assert_eq!(z[j].to_bits(), row.z[j].to_bits(), "mass {j} row {i}");
            assert_eq!(v[j].to_bits(), row.v[j].to_bits(), "mass {j} row {i}");
        }
    }
}

#[test]
fn static_wheel_loads_are_m_g_b_over_l() {
    for p in [VehicleParams::sedan(), VehicleParams::suv()] {
        let g = 9.81;
        let (m, a, b) = (p.body.mass, p.body.a, p.body.b);
        let l = a + b;
        let belt = TyreParams::tno_205_60_r15().masses[0].mass;
        let car = Vehicle::full(&p).unwrap();
        let mut sim = VehicleSim::new(car.clone(), DT).unwrap();
        let row = sim.push(&[sample(0.0); 4]).unwrap();
        let front = m * g * b / (2.0 * l);
        let rear = m * g * a / (2.0 * l);
        for (i, (sprung, unsprung)) in [
            (front, p.front.unsprung_mass),
            (front, p.front.unsprung_mass),
            (rear, p.rear.unsprung_mass),
            (rear, p.rear.unsprung_mass),
        ]
        .into_iter()
        .enumerate()
        {
            let c = &car.corners()[i];
            assert!((c.model.static_top_force() - sprung).abs() <= 1e-9 * sprung);
            let fz = sprung + g * (unsprung + belt);
            assert!(
                (row.fz[i] - fz).abs() <= 1e-9 * fz,
                "{}: {} vs {fz}",
                c.name,
                row.fz[i]
            );
        }
        // at rest nothing moves
        for _ in 0..100 {
            sim.push(&[sample(0.0); 4]).unwrap();
        }
        assert!(sim.state().q.iter().all(|&q| q.abs() < 1e-15));
        // the half car: m/2 on one front and one rear corner
        let half = Vehicle::half(&p).unwrap();
        assert!((half.corners()[0].model.static_top_force() - front).abs() <= 1e-9 * front);
        assert!((half.corners()[1].model.static_top_force() - rear).abs() <= 1e-9 * rear);
    }
}

/// `M`, `K`, `C` of the full car with the TNO tyre, written out from the
/// springs: each a stiffness on a linear combination of the coordinates
/// `[heave, pitch, roll, (u, belt) fl, fr, rl, rr]`.
fn hand_full_car(p: &VehicleParams) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let t = TyreParams::tno_205_60_r15();
    let (mb, kb, cb) = (t.masses[0].mass, t.masses[0].k, t.masses[0].c);
    let (kc, cc) = (t.contact.k, t.contact.c);
    let b = &p.body;
    let n = 11;
    let mut m = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(n, n);
    let mut c = DMatrix::zeros(n, n);
    m[(0, 0)] = b.mass;
    m[(1, 1)] = b.i_pitch;
    m[(2, 2)] = b.i_roll;
    let corners = [
        (b.a, b.track_front / 2.0, &p.front),
        (b.a, -b.track_front / 2.0, &p.front),
        (-b.b, b.track_rear / 2.0, &p.rear),
        (-b.b, -b.track_rear / 2.0, &p.rear),
    ];
    let mut add = |j: &[f64], kk: f64, cc: f64| {
        for r in 0..n {
            for s in 0..n {
                k[(r, s)] += kk * j[r] * j[s];
                c[(r, s)] += cc * j[r] * j[s];
            }
        }
    };
    let mut travel = vec![vec![0.0; n]; 4];
    for (i, &(x, y, ax)) in corners.iter().enumerate() {
        let (u, bl) = (3 + 2 * i, 4 + 2 * i);
        m[(u, u)] = ax.unsprung_mass;
        m[(bl, bl)] = mb;
        // suspension: u - (z + x θ + y φ)
        let mut j = vec![0.0; n];
        j[u] = 1.0;
        j[0] = -1.0;
        j[1] = -x;
        j[2] = -y;
        add(&j, ax.spring, ax.damper);
        travel[i] = j;
        // sidewall: belt - u
        let mut j = vec![0.0; n];
        j[bl] = 1.0;
        j[u] = -1.0;
        add(&j, kb, cb);
        // contact: belt
        let mut j = vec![0.0; n];
        j[bl] = 1.0;
        add(&j, kc, cc);
    }
    for (l, r, kk) in [(0, 1, p.front.anti_roll), (2, 3, p.rear.anti_roll)] {
        let j: Vec<f64> = (0..n).map(|s| travel[l][s] - travel[r][s]).collect();
        add(&j, kk, 0.0);
    }
    (m, c, k)
}

/// Undamped natural frequencies from `M⁻¹K`, Hz, ascending.
fn freqs(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Vec<f64> {
    let a = m.clone().try_inverse().unwrap() * k;
    let mut f: Vec<f64> = a
        .complex_eigenvalues()
        .iter()
        .map(|l| {
            assert!(l.im.abs() < 1e-6 * l.re.abs());
            l.re.sqrt() / (2.0 * std::f64::consts::PI)
        })
        .collect();
    f.sort_by(f64::total_cmp);
    f
}

#[test]
fn modes_match_the_eigenvalues_of_m_c_k_written_out() {
    for p in [VehicleParams::sedan(), VehicleParams::suv()] {
        let car = Vehicle::full(&p).unwrap();
        let (m, c, k) = hand_full_car(&p);
        let (mv, cv, kv) = car.linear_system();
        assert_eq!(mv, m);
        for (x, y, what) in [(&kv, &k, "K"), (&cv, &c, "C")] {
            let scale = y.amax();
            assert!((x - y).amax() <= 1e-6 * scale, "{what}: {}", (x - y).amax());
        }
        let want = freqs(&m, &k);
        let modes = car.modes().unwrap();
        assert_eq!(modes.len(), 11);
        for (md, f) in modes.iter().zip(&want) {
            assert!(
                (md.freq_hz - f).abs() <= 1e-6 * f,
                "{}: {} vs {f}",
                md.label,
                md.freq_hz
            );
        }
        let labels: Vec<&str> = modes.iter().map(|m| m.label.as_str()).collect();
        for l in [
            "bounce",
            "pitch",
            "roll",
            "hop front in-phase",
            "hop front anti-phase",
            "hop rear in-phase",
            "hop rear anti-phase",
        ] {
            assert!(labels.contains(&l), "{l} in {labels:?}");
        }
        assert_eq!(&labels[..3], &["bounce", "pitch", "roll"][..]);
    }
}

#[test]
fn seat_mode_is_labelled_and_seat_moves() {
    let mut p = VehicleParams::sedan();
    p.seat = Some(SeatParams {
        x: 0.3,
        y: 0.35,
        mass: 80.0,
        stiffness: 80.0 * (2.0 * std::f64::consts::PI * 4.0f64).powi(2),
        damping: 600.0,
    });
    let car = Vehicle::full(&p).unwrap();
    let modes = car.modes().unwrap();
    let seat = modes
        .iter()
        .find(|m| m.label == "seat")
        .expect("a seat mode");
    assert!(seat.freq_hz > 3.0 && seat.freq_hz < 5.0, "{}", seat.freq_hz);
    // rests in equilibrium with the seat's weight at its point
    let mut sim = VehicleSim::new(car, DT).unwrap();
    for _ in 0..100 {
        sim.push(&[sample(0.0); 4]).unwrap();
    }
    assert!(sim.state().q.iter().all(|&q| q.abs() < 1e-14));
    let total: f64 = (0..4)
        .map(|i| sim.vehicle().corners()[i].model.static_top_force())
        .sum();
    assert!((total - 9.81 * (1300.0 + 80.0)).abs() < 1e-9 * total);
}

#[test]
fn energy_is_conserved_with_damping_off() {
    let mut p = VehicleParams::sedan();
    p.front.damper = 0.0;
    p.rear.damper = 0.0;
    let mut t = TyreParams::tno_205_60_r15();
    t.masses[0].c = 0.0;
    t.contact.c = 0.0;
    p.tyre = TyreSpec::Table(Box::new(t.clone()));
    let car = Vehicle::full(&p).unwrap();
    let (m, _, k) = hand_full_car(&p);
    let dofs = car.active_dofs();
    let energy = |s: &VehicleState| {
        let q = nalgebra::DVector::from_iterator(dofs.len(), dofs.iter().map(|&d| s.q[d]));
        let u = nalgebra::DVector::from_iterator(dofs.len(), dofs.iter().map(|&d| s.u[d]));
        0.5 * (u.dot(&(&m * &u)) + q.dot(&(&k * &q)))
    };
    let s0 = displaced();
    let e0 = energy(&s0);
    let mut sim = VehicleSim::new(car, 2e-5).unwrap().with_state(s0);
    let mut drift: f64 = 0.0;
    for _ in 0..25_000 {
        sim.push(&[sample(0.0); 4]).unwrap();
        drift = drift.max((energy(sim.state()) - e0).abs() / e0);
    }
    eprintln!("energy drift {drift:e}");
    assert!(drift < 1e-6, "energy drift {drift:e}");
}

/// Free vibration of the sedan from [`displaced`] on a flat road (a sampled
/// road would add its own O(h²) interpolation error) for `t_end` seconds at
/// step `h0 / sub`: the final displacements.
fn free_run(h0: f64, t_end: f64, sub: usize, implicit: bool) -> [f64; envsim_vehicle::N_DOF] {
    let car = Vehicle::full(&VehicleParams::sedan()).unwrap();
    let h = h0 / sub as f64;
    let sim = if implicit {
        VehicleSim::implicit(car, h).unwrap()
    } else {
        VehicleSim::new(car, h).unwrap()
    };
    let mut sim = sim.with_state(displaced());
    for _ in 0..=((t_end / h0).round() as usize) * sub {
        sim.push(&[sample(0.0); 4]).unwrap();
    }
    sim.state().q
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

#[test]
fn rk4_converges_at_fourth_order() {
    let run = |sub| free_run(2e-3, 0.5, sub, false);
    let (a, b, c) = (run(1), run(2), run(4));
    let (e1, e2) = (max_diff(&a, &c), max_diff(&b, &c));
    // e1 / e2 = (1 - 1/256) / (1/16 - 1/256) = 17 for 4th order
    let ratio = e1 / e2;
    eprintln!("rk4 error ratio {ratio} ({e1:e}, {e2:e})");
    assert!(
        ratio > 14.0 && ratio < 20.0,
        "ratio {ratio} ({e1:e}, {e2:e})"
    );
}

#[test]
fn rk4_is_refused_beyond_its_limit() {
    let car = Vehicle::full(&VehicleParams::sedan()).unwrap();
    let limit = car.rk4_step_limit().unwrap();
    assert!(limit > 1e-4 && limit < 1e-2, "{limit}");
    assert!(matches!(
        VehicleSim::new(car, 1.01 * limit),
        Err(Error::Rk4Unstable { .. })
    ));
}

#[test]
fn bad_input_names_the_key_or_wheel() {
    let mut p = VehicleParams::sedan();
    p.front.spring = -1.0;
    let e = Vehicle::full(&p).unwrap_err().to_string();
    assert!(e.contains("front.spring"), "{e}");
    let mut p = VehicleParams::sedan();
    p.seat = Some(SeatParams {
        x: 0.0,
        y: 0.0,
        mass: 0.0,
        stiffness: 1.0,
        damping: 0.0,
    });
    assert!(
        Vehicle::full(&p)
            .unwrap_err()
            .to_string()
            .contains("seat.mass")
    );
    let text = VehicleParams::sedan()
        .to_toml_string()
        .replace("anti_roll", "antiroll");
    let e = VehicleParams::from_toml_str(&text).unwrap_err();
    match &e {
        Error::Toml { line, message, .. } => {
            assert!(*line > 0 && message.contains("antiroll"), "{e}")
        }
        _ => panic!("{e}"),
    }
    // a key of a tyre table is named under `tyre`
    let mut p = VehicleParams::sedan();
    p.tyre = TyreSpec::Table(Box::new(TyreParams::tno_205_60_r15()));
    let text = p
        .to_toml_string()
        .replace("[tyre.contact]", "[tyre.contact]\nkk = 1.0");
    let e = VehicleParams::from_toml_str(&text).unwrap_err().to_string();
    assert!(e.contains("tyre") && e.contains("kk"), "{e}");
    let text = p.to_toml_string();
    assert_eq!(VehicleParams::from_toml_str(&text).unwrap(), p);
    let text = "[tyre]\npreset = \"tno-205-60-r15\"\nx = 1\n";
    let e = VehicleParams::from_toml_str(
        &VehicleParams::sedan()
            .to_toml_string()
            .replace("[tyre]\npreset = \"tno-205-60-r15\"\n", text),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("[tyre] with `preset`"), "{e}");
    let mut p = VehicleParams::sedan();
    p.tyre = TyreSpec::Table(Box::new(TyreParams::quarter_car()));
    assert!(
        Vehicle::full(&p)
            .unwrap_err()
            .to_string()
            .contains("tyre.top.kind")
    );
    let mut sim = VehicleSim::new(Vehicle::full(&VehicleParams::sedan()).unwrap(), DT).unwrap();
    sim.push(&[sample(0.0); 4]).unwrap();
    let e = sim
        .push(&[sample(0.0), sample(0.0), sample(f64::NAN), sample(0.0)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("wheel rl") && e.contains("sample 1"), "{e}");
    assert!(sim.push(&[sample(0.0); 2]).is_err());
    assert!(VehicleParams::preset("truck").is_err());
}

#[test]
fn params_round_trip_through_toml() {
    for name in envsim_vehicle::PRESETS {
        let p = VehicleParams::preset(name).unwrap();
        let back = VehicleParams::from_toml_str(&p.to_toml_string()).unwrap();
        assert_eq!(p, back);
    }
    let text = r#"
[body]
mass = 1300.0
i_pitch = 1800.0
i_roll = 450.0
a = 1.1
b = 1.6
track_front = 1.55
track_rear = 1.54

[front]
spring = 28000.0
damper = 2200.0
unsprung_mass = 35.0

[rear]
spring = 24000.0
damper = 2000.0
unsprung_mass = 32.0

[seat]
x = 0.2
mass = 80.0
stiffness = 50000.0
damping = 500.0

[tyre]
preset = "tno-205-60-r15"
"#;
    let p = VehicleParams::from_toml_str(text).unwrap();
    assert_eq!(p.seat.as_ref().unwrap().y, 0.0);
    let car = Vehicle::half(&p).unwrap();
    assert!(car.active_dofs().contains(&SEAT));
}

#[test]
fn wheelbase_filter_nulls_heave_at_odd_half_wavelengths() {
    // half car with decoupled pitch (I = m a b) and a = b: identical front and
    // rear quarter cars, the rear input the front's delayed by L/V, so the
    // centre-of-mass heave (z_f + z_r)/2 vanishes where the delay is half a
    // period: f = (2n+1) V / (2L); at f = V/L the two add.
    let (a, b) = (1.3, 1.3);
    let l = a + b;
    let mut p = VehicleParams::sedan();
    p.body.mass = 1480.0;
    p.body.i_pitch = 1480.0 * a * b;
    p.body.a = a;
    p.body.b = b;
    p.rear = p.front.clone();
    let car = Vehicle::half(&p).unwrap();
    let delay = (l / DX).round() as usize;
    let run = |f: f64| {
        let mut sim = VehicleSim::new(car.clone(), DT).unwrap();
        let k = 2.0 * std::f64::consts::PI * f / SPEED; // rad per m
        let road = |i: usize| 0.005 * (k * i as f64 * DX).sin();
        let n = 150_000;
        let (mut heave, mut front): (f64, f64) = (0.0, 0.0);
        for i in 0..n {
            let wr = if i >= delay { road(i - delay) } else { 0.0 };
            sim.push(&[sample(road(i)), sample(wr)]).unwrap();
            if i > n - 20_000 {
                let s = sim.state();
                heave = heave.max(s.q[0].abs());
                front = front.max((s.q[0] + a * s.q[1]).abs());
            }
        }
        (heave, front)
    };
    for n in 0..2 {
        let f = (2 * n + 1) as f64 * SPEED / (2.0 * l);
        let (heave, front) = run(f);
        assert!(front > 1e-4, "f = {f}: the body point moves ({front})");
        eprintln!("wheelbase null f = {f}: heave {heave:e} of {front:e}");
        assert!(
            heave < 1e-6 * front,
            "null at f = {f} Hz: heave {heave:e} of {front:e}"
        );
    }
    let (heave, front) = run(SPEED / l);
    assert!(
        (heave - front).abs() < 1e-6 * front,
        "f = V/L: {heave} vs {front}"
    );
}

fn displaced() -> VehicleState {
    let mut s0 = VehicleState::rest();
    s0.q[0] = 0.005;
    s0.q[1] = 0.002;
    s0.q[2] = -0.003;
    s0.u[corner_dof(0, 0)] = 0.1;
    s0
}

#[test]
fn implicit_converges_at_second_order_and_agrees_with_rk4() {
    let run = |sub| free_run(1e-3, 0.5, sub, true);
    let (a, b, c) = (run(1), run(2), run(4));
    let (e1, e2) = (max_diff(&a, &c), max_diff(&b, &c));
    // (1 - 1/16) / (1/4 - 1/16) = 5 for 2nd order
    let ratio = e1 / e2;
    eprintln!("trapezoidal error ratio {ratio} ({e1:e}, {e2:e})");
    assert!(ratio > 4.0 && ratio < 6.0, "ratio {ratio} ({e1:e}, {e2:e})");
    // agreement with RK4 at 0.25 ms within the trapezoidal error there
    let d = max_diff(&free_run(1e-3, 0.5, 4, false), &c);
    eprintln!("rk4 vs trapezoidal {d:e}");
    assert!(
        d < 1e-5 && d < 2.0 * e2,
        "rk4 vs implicit {d:e} (e2 {e2:e})"
    );
}

#[test]
fn implicit_is_stable_beyond_the_rk4_limit() {
    let car = Vehicle::full(&VehicleParams::sedan()).unwrap();
    let h = 4.0 * car.rk4_step_limit().unwrap();
    let mut sim = VehicleSim::implicit(car, h)
        .unwrap()
        .with_state(displaced());
    for _ in 0..500 {
        sim.push(&[sample(0.0); 4]).unwrap();
    }
    assert!(sim.state().q.iter().all(|q| q.abs() < 1e-4), "decays");
}

#[test]
fn both_integrators_run_through_lift_off() {
    // an 80 mm drop under the front wheels: the tyres leave the road
    let car = Vehicle::full(&VehicleParams::sedan()).unwrap();
    for implicit in [false, true] {
        let mut sim = if implicit {
            VehicleSim::implicit(car.clone(), DT).unwrap()
        } else {
            VehicleSim::new(car.clone(), DT).unwrap()
        };
        let mut lifted = false;
        let mut back = false;
        for i in 0..20_000 {
            let w = if i < 1000 { 0.0 } else { -0.08 };
            let row = sim
                .push(&[sample(w), sample(w), sample(0.0), sample(0.0)])
                .unwrap();
            lifted |= row.fz[0] == 0.0;
            back |= lifted && row.fz[0] > 0.0;
        }
        assert!(
            lifted && back,
            "implicit {implicit}: lifted {lifted}, back {back}"
        );
    }
}
