//! A tyre whose rim is its wheel centre (`vertical.rim = "axle"`) on a
//! road that bottoms it: the corner chain below a moving top against
//! `envsim-ringmodel`'s moving-axle forces, and the decoupled half car
//! against the two quarter cars of `envsim-ringmodel`.

use envsim_ringmodel::{
    BottomingForm, CornerRoad, CornerTop, MAX_MASSES, Model, RoadSample, SimOptions, Simulator,
    TyreParams, VerticalLaw,
};
use envsim_vehicle::{TyreSpec, Vehicle, VehicleSim, corner_dof};

mod common;

/// A vertical law with bottoming 113 mm into the tyre (`R0 − RIM_RADIUS −
/// BOTTOM_OFFST`), rim at `rim`.
fn law(rim: Option<&str>, form: BottomingForm) -> VerticalLaw {
    VerticalLaw {
        unloaded_radius: Some(0.3135),
        rim_radius: Some(0.1905),
        bottom_offst: 0.01,
        bottom_stiff: 2e6,
        bottoming: form,
        rim: rim.map(str::to_string),
        ..VerticalLaw::default()
    }
}

#[test]
fn a_corner_whose_rim_is_its_top_bottoms_from_the_moving_top() {
    for form in [BottomingForm::Parallel, BottomingForm::Mf62] {
        let mut p = TyreParams::tno_205_60_r15();
        p.vertical = Some(law(Some("axle"), form));
        let m = Model::new(&p).unwrap();
        assert_eq!(m.rim_mass(), None);
        let (z, v) = ([0.0; MAX_MASSES], [0.0; MAX_MASSES]);
        let mut engaged = 0;
        for (zt, vt, w) in [(-0.12, 0.3, 0.0), (-0.05, -1.0, 0.08), (0.0, 0.0, 0.12)] {
            let mut a = [0.0; MAX_MASSES];
            let road = CornerRoad {
                w,
                wdot: 0.5,
                beta: 0.0,
            };
            let f = m.corner_accel(
                CornerTop {
                    z: zt,
                    v: vt,
                    extra: 0.0,
                },
                &z,
                &v,
                road,
                &mut a,
            );
            let want = m.axle_forces(zt, vt, &z, &v, w, 0.5, 0.0);
            assert_eq!(f.fz, want.road, "{form:?} zt {zt} w {w}");
            assert_eq!(f.top, want.axle, "{form:?} zt {zt} w {w}");
            if m.bottoming_force(&z, w - zt) > 0.0 {
                engaged += 1;
            }
        }
        // the first two bottom only because the top moved down towards the road
        assert_eq!(engaged, 3, "{form:?}");
    }
}

#[test]
fn half_car_with_the_rim_at_the_wheel_centre_is_two_bottoming_quarter_cars() {
    let (dx, speed) = (0.001, 10.0);
    let (a, b) = (1.1, 1.6);
    let l = a + b;
    let (mut p, mut qc) = common::decoupled_half_car(a, b);
    let mut tyre = TyreParams::tno_205_60_r15();
    tyre.vertical = Some(law(Some("axle"), BottomingForm::Parallel));
    p.tyre = TyreSpec::Table(Box::new(tyre));
    // the quarter car's rim is its mass named "rim" (the wheel centre)
    qc.vertical = Some(law(None, BottomingForm::Parallel));
    let mut sim = VehicleSim::new(Vehicle::half(&p).unwrap(), dx / speed).unwrap();
    let quarter = |mass: f64| {
        let s = Simulator::new(
            common::quarter_model(&qc, mass),
            &SimOptions::new(dx, speed),
        )
        .unwrap();
        assert_eq!(s.substeps(), 1);
        s
    };
    let (mut qf, mut qr) = (quarter(740.0 * b / l), quarter(740.0 * a / l));
    let models = [
        common::quarter_model(&qc, 740.0 * b / l),
        common::quarter_model(&qc, 740.0 * a / l),
    ];
    // a 120 mm cosine step up, 0.12 m long, at 0.5 m
    let road = |x: f64| {
        if x < 0.5 {
            0.0
        } else if x > 0.62 {
            0.12
        } else {
            0.06 * (1.0 - (std::f64::consts::PI * (x - 0.5) / 0.12).cos())
        }
    };
    let delay = (l / dx).round() as usize;
    let (mut worst, mut scale, mut bottomed) = (0.0f64, 0.0f64, 0);
    for i in 0..6000 {
        let wf = road(i as f64 * dx);
        let wr = if i >= delay {
            road((i - delay) as f64 * dx)
        } else {
            0.0
        };
        let s = |w| RoadSample { w, beta: 0.0 };
        let row = sim.push(&[s(wf), s(wr)]).unwrap();
        let rf = qf.push(s(wf)).unwrap();
        let rr = qr.push(s(wr)).unwrap();
        let st = sim.state();
        for (c, x, r, w) in [(0, a, &rf, wf), (1, -b, &rr, wr)] {
            let mut zq = [0.0; MAX_MASSES];
            zq[..r.z.len()].copy_from_slice(&r.z);
            if models[c].bottoming_force(&zq, w) > 0.0 {
                bottomed += 1;
            }
            for (u, v) in [
                (st.q[0] + x * st.q[1], r.z[0]),
                (st.q[corner_dof(c, 0)], r.z[1]),
                (st.q[corner_dof(c, 1)], r.z[2]),
            ] {
                worst = worst.max((u - v).abs());
                scale = scale.max(v.abs());
            }
            assert!(
                (row.fz[c] - r.fz).abs() <= 1e-8 * r.fz.abs().max(1.0),
                "fz corner {c} row {i}: {} vs {}",
                row.fz[c],
                r.fz
            );
        }
    }
    eprintln!("rim at the axle: worst {worst:e} of {scale:e}, {bottomed} bottomed rows");
    assert!(bottomed > 10, "the step bottoms the tyres: {bottomed}");
    assert!(worst <= 1e-9 * scale, "worst {worst:e} of {scale:e}");
}
