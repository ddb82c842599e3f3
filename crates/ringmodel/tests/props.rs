//! Property tests: invariants of the chain model.

use envsim_ringmodel::{Integrator, RoadSample, SimOptions, TyreParams, simulate};
use proptest::prelude::*;

fn preset(i: usize) -> TyreParams {
    [
        TyreParams::tno_205_60_r15(),
        TyreParams::quarter_car(),
        TyreParams::seed(),
    ][i]
        .clone()
}

fn integrator(i: usize) -> Integrator {
    Integrator::ALL[i]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A constant road at any height, for any integrator and speed, keeps
    /// the static load.
    #[test]
    fn flat_any_height(p in 0usize..3, integ in 0usize..3, h in -100.0f64..100.0, v in 1.0f64..60.0) {
        let params = preset(p);
        let road = vec![RoadSample { w: h, beta: 0.0 }; 64];
        let out = simulate(&params, &road, &SimOptions::new(0.005, v).with_integrator(integrator(integ)).with_dt(Some(1e-4))).unwrap();
        let f0 = out.column("fz").unwrap()[0];
        for &f in out.column("fz").unwrap() {
            prop_assert!((f - f0).abs() <= 1e-9 * f0);
        }
    }

    /// Adding a constant to the road changes no force (the reference is w[0]).
    #[test]
    fn offset_invariance(p in 0usize..3, integ in 0usize..2, c in -5.0f64..5.0,
                         amps in proptest::collection::vec(-0.01f64..0.01, 40)) {
        let params = preset(p);
        let road: Vec<RoadSample> = amps.iter().map(|&a| RoadSample { w: a, beta: 0.0 }).collect();
        let moved: Vec<RoadSample> = amps.iter().map(|&a| RoadSample { w: a + c, beta: 0.0 }).collect();
        let opts = SimOptions::new(0.002, 10.0).with_integrator(integrator(integ));
        let a = simulate(&params, &road, &opts).unwrap();
        let b = simulate(&params, &moved, &opts).unwrap();
        let (fa, fb) = (a.column("fz").unwrap(), b.column("fz").unwrap());
        let scale = fa.iter().cloned().fold(1.0, f64::max);
        for (x, y) in fa.iter().zip(fb) {
            // round-off of w - w[0] with |c| up to 5 m
            prop_assert!((x - y).abs() <= 1e-6 * scale, "{} vs {}", x, y);
        }
    }

    /// In contact the model is linear: twice the road deviation, twice the
    /// force deviation (exact integrator), and the contact force never pulls.
    #[test]
    fn linear_in_contact(p in 0usize..3, amps in proptest::collection::vec(-1e-4f64..1e-4, 50)) {
        let params = preset(p);
        let f0 = envsim_ringmodel::Model::new(&params).unwrap().static_load();
        let mk = |s: f64| -> Vec<RoadSample> {
            std::iter::once(RoadSample::default())
                .chain(amps.iter().map(|&a| RoadSample { w: s * a, beta: 0.0 }))
                .collect()
        };
        let opts = SimOptions::new(0.002, 10.0).with_integrator(Integrator::Exact);
        let one = simulate(&params, &mk(1.0), &opts).unwrap();
        let two = simulate(&params, &mk(2.0), &opts).unwrap();
        for (x, y) in one.column("fz").unwrap().iter().zip(two.column("fz").unwrap()) {
            prop_assert!(*x > 0.0);
            prop_assert!(((y - f0) - 2.0 * (x - f0)).abs() <= 1e-7 * f0);
        }
    }
}
