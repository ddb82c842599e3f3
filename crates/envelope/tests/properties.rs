//! Analytic solutions and invariants of the envelope filters.

use approx::assert_abs_diff_eq;
use envsim_envelope::{CamParams, Envelope, Error, Kernel, Model, R0, TyreGeometry, brute};
use proptest::prelude::*;

fn step(n: usize, s: usize, h: f64) -> Vec<f64> {
    (0..n).map(|i| if i < s { 0.0 } else { h }).collect()
}

#[test]
fn circle_over_a_step_is_the_analytic_arc() {
    let (dx, r, h) = (0.001, R0, 0.02);
    let (n, s) = (2000, 1000);
    let z = step(n, s, h);
    let w = Envelope::new(Model::Rwf { radius: r }, dx)
        .unwrap()
        .apply(&z)
        .unwrap()
        .w;
    // The wheel touches the edge while its distance to it is below
    // d* = sqrt(2 R H - H^2); there w = H - R + sqrt(R^2 - d^2).
    let d_star = (2.0 * r * h - h * h).sqrt();
    for (i, &wi) in w.iter().enumerate() {
        if i >= s {
            assert_eq!(wi, h, "on top of the step at {i}");
            continue;
        }
        let d = (s - i) as f64 * dx;
        let arc = if d <= r {
            h - r + (r * r - d * d).sqrt()
        } else {
            f64::NEG_INFINITY
        };
        let want = arc.max(0.0);
        assert_abs_diff_eq!(wi, want, epsilon = 1e-15);
        if d < d_star - 1e-9 {
            assert!(wi > 0.0, "rides on the edge at d = {d}");
        }
        if d > d_star + 1e-9 {
            assert_eq!(wi, 0.0, "flat before contact at d = {d}");
        }
    }
    // Slope: positive while riding the edge, zero far away.
    let beta = Envelope::new(Model::Rwf { radius: r }, dx)
        .unwrap()
        .apply(&z)
        .unwrap()
        .beta;
    assert!(beta[s - 10] > 0.0);
    assert_eq!(beta[100], 0.0);
    // Steepest just before the edge: the arc's slope d / sqrt(R^2 - d^2) at d = dx.
    let d = 1.5 * dx;
    assert!((beta[s - 1] - d / (r * r - d * d).sqrt()).abs() < 0.01);
}

#[test]
fn circle_over_a_down_step_mirrors_the_up_step() {
    let (dx, n, s) = (0.002, 1000, 500);
    let up = step(n, s, 0.03);
    let down: Vec<f64> = up.iter().rev().copied().collect();
    let env = Envelope::new(Model::Rwf { radius: 0.3 }, dx).unwrap();
    let wu = env.apply(&up).unwrap();
    let wd = env.apply(&down).unwrap();
    for i in 0..n {
        assert_eq!(wu.w[i], wd.w[n - 1 - i]);
    }
}

#[test]
fn flat_road_stays_flat_for_every_model_including_ends() {
    for model in [
        Model::Scp,
        Model::Rwf { radius: R0 },
        Model::Dec(CamParams::tno(4000.0)),
        Model::Dec(CamParams::paper()),
        Model::Dec(CamParams {
            a_e: 0.2,
            b_e: 0.1,
            c_e: 1.0,
            l_s: 0.0,
        }),
    ] {
        for level in [0.0, -0.37, 12.5, 1e-9] {
            let z = vec![level; 1500];
            let out = Envelope::new(model.clone(), 0.001)
                .unwrap()
                .apply(&z)
                .unwrap();
            assert!(out.w.iter().all(|&w| w == level), "{model:?}");
            assert!(out.beta.iter().all(|&b| b == 0.0), "{model:?}");
        }
    }
}

#[test]
fn dec_slope_sign_on_steps() {
    let dx = 0.001;
    let env = Envelope::new(Model::Dec(CamParams::tno(4000.0)), dx).unwrap();
    let up = env.apply(&step(3000, 1500, 0.01)).unwrap();
    assert!(up.beta.iter().all(|&b| b >= 0.0));
    assert!(up.beta[1450] > 0.0 && up.beta[1550] > 0.0);
    let w_up = &up.w;
    assert!(
        w_up.windows(2).all(|p| p[1] >= p[0]),
        "monotone effective road"
    );
    let down = env.apply(&step(3000, 1500, -0.01)).unwrap();
    assert!(down.beta.iter().all(|&b| b <= 0.0));
    assert!(down.beta[1500] < 0.0);
    // The DEC spreads the step over the tandem shift plus the cam's reach
    // before it touches the edge, d* with g(d*) = -H; the SCP does not.
    let cam = CamParams::tno(4000.0);
    let d_star = cam.a_e * (1.0 - (1.0 - 0.01 / cam.b_e).powf(cam.c_e)).powf(1.0 / cam.c_e);
    let spread = up.w.iter().filter(|&&w| w > 0.0 && w < 0.01).count() as f64 * dx;
    assert!(
        spread > cam.l_s && spread < 2.0 * d_star + cam.l_s + 3.0 * dx,
        "{spread} {d_star}"
    );
}

#[test]
fn tno_parameterisation_values() {
    let t = TyreGeometry::tno_205_60_r15();
    let a = t.half_contact_length(4000.0);
    let rho: f64 = 4000.0 / 209651.5;
    assert_abs_diff_eq!(
        a,
        0.3135 * (0.7308 * rho / 0.3135 + 0.6715 * (rho / 0.3135).sqrt()),
        epsilon = 1e-15
    );
    assert_abs_diff_eq!(a, 0.065877, epsilon = 1e-5);
    let cam = CamParams::tno(4000.0);
    assert_abs_diff_eq!(cam.a_e, 1.4634 * 0.3135, epsilon = 1e-15);
    assert_abs_diff_eq!(cam.b_e, 0.9551 * 0.3135, epsilon = 1e-15);
    assert_eq!(cam.c_e, 1.5257);
    assert_abs_diff_eq!(cam.l_s, 0.8328 * 2.0 * a, epsilon = 1e-15);
    assert_eq!(CamParams::default(), cam);
    let p = CamParams::paper();
    let ap = -1.26e-11 * 2500.0f64.powi(2) + 2.98e-6 * 2500.0 + 0.0317;
    assert_abs_diff_eq!(p.a_e, 0.3135 - 0.7 * ap, epsilon = 1e-15);
    assert_abs_diff_eq!(p.l_s, 2.0 * ap * 0.7, epsilon = 1e-15);
    assert_eq!((p.b_e, p.c_e), (cam.b_e, cam.c_e));
}

#[test]
fn default_kernels_need_no_concavity_repair() {
    assert_eq!(Kernel::circle(R0, 0.001).unwrap().adjusted(), 0);
    assert_eq!(Kernel::circle(R0, 0.0001).unwrap().adjusted(), 0);
    let c = CamParams::tno(4000.0);
    assert_eq!(
        Kernel::super_ellipse(c.a_e, c.b_e, c.c_e, 0.001)
            .unwrap()
            .adjusted(),
        0
    );
    assert_eq!(Kernel::circle(R0, 0.001).unwrap().half_width(), 313);
}

/// `a + b <= 2c` exactly, for doubles (TwoSum).
fn exactly_concave(a: f64, b: f64, c: f64) -> bool {
    let s = a + b;
    let bb = s - a;
    let e = (a - (s - bb)) + (b - bb);
    s < 2.0 * c || (s == 2.0 * c && e <= 0.0)
}

#[test]
fn kernel_tables_are_exactly_concave_even_when_linear() {
    for k in [
        Kernel::super_ellipse(0.3, 0.2, 1.0, 0.001).unwrap(),
        Kernel::super_ellipse(0.3, 0.2, 1.0 + 1e-12, 0.0007).unwrap(),
        Kernel::super_ellipse(0.4588, 0.2994, 1.5257, 0.001).unwrap(),
        Kernel::super_ellipse(0.2, 0.2, 8.0, 0.0003).unwrap(),
        Kernel::circle(R0, 0.0005).unwrap(),
    ] {
        let g = k.table();
        assert_eq!(g[0], 0.0);
        assert!(g.len() < 2 || g[1] <= 0.0);
        for j in 1..g.len() - 1 {
            assert!(
                exactly_concave(g[j - 1], g[j + 1], g[j]),
                "{:?} at {j}",
                k.shape()
            );
        }
        // The repair only lowers entries by a few ulps.
        let dx = k.dx();
        for (j, &gj) in g.iter().enumerate() {
            let x = j as f64 * dx;
            let exact = match k.shape() {
                envsim_envelope::Shape::Circle { radius } => {
                    (radius * radius - x * x).sqrt() - radius
                }
                envsim_envelope::Shape::SuperEllipse { a_e, b_e, c_e } => {
                    b_e * (1.0 - (x / a_e).min(1.0).powf(c_e)).powf(1.0 / c_e) - b_e
                }
            };
            assert!(
                (gj - exact).abs() < 1e-12,
                "{:?} at {j}: {gj} vs {exact}",
                k.shape()
            );
        }
    }
}

#[test]
fn errors_are_structured() {
    let env = Envelope::new(Model::Rwf { radius: R0 }, 0.01).unwrap();
    assert_eq!(env.apply(&[1.0]), Err(Error::TooShort { len: 1, min: 2 }));
    assert_eq!(env.apply(&[]), Err(Error::TooShort { len: 0, min: 2 }));
    match env.apply(&[0.0, 1.0, f64::NAN, 2.0]) {
        Err(Error::NonFinite { index: 2, value }) => assert!(value.is_nan()),
        other => panic!("{other:?}"),
    }
    let mut w = vec![0.0; 3];
    let mut b = vec![0.0; 4];
    assert!(matches!(
        env.apply_into(&[0.0; 4], &mut w, &mut b),
        Err(Error::LengthMismatch {
            what: "w",
            expected: 4,
            got: 3
        })
    ));
    let bad = |m: Model, dx: f64| Envelope::new(m, dx).unwrap_err();
    assert!(matches!(
        bad(Model::Scp, 0.0),
        Error::InvalidParameter { name: "dx", .. }
    ));
    assert!(matches!(
        bad(Model::Scp, f64::NAN),
        Error::InvalidParameter { name: "dx", .. }
    ));
    assert!(matches!(
        bad(Model::Rwf { radius: -1.0 }, 0.01),
        Error::InvalidParameter { name: "radius", .. }
    ));
    let cam = CamParams::tno(4000.0);
    assert!(matches!(
        bad(Model::Dec(CamParams { a_e: 0.0, ..cam }), 0.01),
        Error::InvalidParameter { name: "a_e", .. }
    ));
    assert!(matches!(
        bad(
            Model::Dec(CamParams {
                b_e: f64::INFINITY,
                ..cam
            }),
            0.01
        ),
        Error::InvalidParameter { name: "b_e", .. }
    ));
    assert!(matches!(
        bad(Model::Dec(CamParams { c_e: 0.99, ..cam }), 0.01),
        Error::InvalidParameter { name: "c_e", .. }
    ));
    assert!(matches!(
        bad(Model::Dec(CamParams { l_s: -0.1, ..cam }), 0.01),
        Error::InvalidParameter { name: "l_s", .. }
    ));
    assert!(matches!(
        bad(Model::Dec(CamParams::tno(-1.0)), 0.01),
        Error::InvalidParameter { name: "l_s", .. }
    ));
    assert!(matches!(
        bad(Model::Rwf { radius: 1.0 }, 1e-9),
        Error::WindowTooLarge { .. }
    ));
    // The stream rejects a NaN with its index and carries on.
    let mut s = env.stream();
    s.push(0.0).unwrap();
    assert!(matches!(
        s.push(f64::INFINITY),
        Err(Error::NonFinite { index: 1, .. })
    ));
    s.push(0.0).unwrap();
    assert_eq!(s.pushed(), 2);
    assert_eq!(s.finish(), vec![(0.0, 0.0), (0.0, 0.0)]);
    assert!(s.push(0.0).is_err());
}

fn road() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-0.03f64..0.03, 60..300)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn rwf_is_above_the_road(z in road(), radius in 0.001f64..0.5, dx in 0.001f64..0.02) {
        let w = Envelope::new(Model::Rwf { radius }, dx).unwrap().apply(&z).unwrap().w;
        prop_assert!(w.iter().zip(&z).all(|(w, z)| w >= z));
    }

    #[test]
    fn monotone_in_the_road(z in road(), bump in prop::collection::vec(0.0f64..0.01, 300), radius in 0.01f64..0.4, a_e in 0.01f64..0.4, c_e in 1.0f64..4.0) {
        let z2: Vec<f64> = z.iter().zip(&bump).map(|(a, b)| a + b).collect();
        let dx = 0.005;
        let rwf = Envelope::new(Model::Rwf { radius }, dx).unwrap();
        let (w1, w2) = (rwf.apply(&z).unwrap().w, rwf.apply(&z2).unwrap().w);
        prop_assert!(w1.iter().zip(&w2).all(|(a, b)| a <= b));
        let cam = CamParams { a_e, b_e: 0.2, c_e, l_s: 0.07 };
        let dec = Envelope::new(Model::Dec(cam), dx).unwrap();
        let (w1, w2) = (dec.apply(&z).unwrap().w, dec.apply(&z2).unwrap().w);
        // The tandem interpolation a + f (b - a) rounds: allow an ulp or two.
        prop_assert!(w1.iter().zip(&w2).all(|(a, b)| *a <= *b + 1e-16));
    }

    #[test]
    fn offset_equivariance(z in road(), c in -1.0f64..1.0, radius in 0.01f64..0.4) {
        let zc: Vec<f64> = z.iter().map(|v| v + c).collect();
        for model in [Model::Rwf { radius }, Model::Dec(CamParams { a_e: radius, b_e: 0.15, c_e: 1.7, l_s: 0.05 })] {
            let env = Envelope::new(model, 0.004).unwrap();
            let (a, b) = (env.apply(&z).unwrap(), env.apply(&zc).unwrap());
            for i in 0..z.len() {
                prop_assert!((a.w[i] + c - b.w[i]).abs() < 1e-12);
                prop_assert!((a.beta[i] - b.beta[i]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn shift_equivariance_away_from_the_ends(z in road(), m in 1usize..40, radius in 0.004f64..0.1) {
        let dx = 0.002;
        for model in [Model::Rwf { radius }, Model::Dec(CamParams { a_e: radius, b_e: 0.1, c_e: 1.5257, l_s: 0.013 })] {
            let env = Envelope::new(model, dx).unwrap();
            let reach = env.latency() + 2;
            let a = env.apply(&z).unwrap();
            let b = env.apply(&z[m..]).unwrap();
            for i in reach..b.w.len().saturating_sub(reach) {
                // The very same sums: equal bit for bit.
                prop_assert_eq!(a.w[i + m].to_bits(), b.w[i].to_bits());
                prop_assert_eq!(a.beta[i + m].to_bits(), b.beta[i].to_bits());
            }
        }
    }

    #[test]
    fn cam_brute_is_the_dec_cam(z in road(), a_e in 0.005f64..0.3, c_e in 1.0f64..3.0) {
        let h = brute::cam_brute(&z, 0.003, a_e, 0.1, c_e).unwrap();
        let single = Envelope::new(Model::Dec(CamParams { a_e, b_e: 0.1, c_e, l_s: 0.0 }), 0.003).unwrap();
        prop_assert_eq!(h, single.apply(&z).unwrap().w);
    }
}
