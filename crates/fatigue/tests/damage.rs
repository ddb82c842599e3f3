//! Damage and DEL against analytic results: a constant-amplitude sine.

mod common;

use approx::assert_relative_eq;
use envsim_fatigue::{
    Classes, Cycle, DamageModel, Error, Knee, MeanCorrection, Options, ResidueMethod, SnCurve,
    damage, damage_equivalent_load, from_to, level_crossings, load_spectrum, rainflow, range_mean,
    range_pair, turning_points,
};

/// `n` periods of `mean + a·cos`, 40 samples a period, the extremes exact.
fn sine(n: usize, a: f64, mean: f64) -> Vec<f64> {
    (0..=40 * n)
        .map(|i| match i % 40 {
            0 => mean + a,
            20 => mean - a,
            j => mean + a * (2.0 * std::f64::consts::PI * j as f64 / 40.0).cos(),
        })
        .collect()
}

fn model(k: f64, sd: f64, nd: f64, knee: Knee) -> DamageModel {
    DamageModel {
        curve: SnCurve::new(k, sd, nd, knee).unwrap(),
        mean_correction: MeanCorrection::None,
    }
}

#[test]
fn sine_counts_n_cycles_of_range_2a() {
    let (n, a) = (50, 3.0);
    for residue in [ResidueMethod::Half, ResidueMethod::Repeated] {
        let c = rainflow(
            &sine(n, a, 1.0),
            &Options {
                residue,
                ..Default::default()
            },
        )
        .unwrap();
        assert!(c.iter().all(|c| c.range() == 2.0 * a && c.mean() == 1.0));
        assert_eq!(
            c.iter().map(|c| c.count).sum::<f64>(),
            n as f64,
            "{residue:?}"
        );
    }
}

#[test]
fn sine_damage_is_n_over_n_of_sa_with_the_knees() {
    let (n, a) = (50, 3.0);
    let c = rainflow(&sine(n, a, 0.0), &Options::default()).unwrap();
    // Above the knee (sd = 2 < a): all three forms give N / N(S_a).
    let (k, nd) = (5.0, 1e6);
    let expect = n as f64 / (nd * (a / 2.0f64).powf(-k));
    for knee in [Knee::Elementary, Knee::Original, Knee::Haibach] {
        assert_relative_eq!(
            damage(&c, &model(k, 2.0, nd, knee)).unwrap(),
            expect,
            max_relative = 1e-14
        );
    }
    // Below the knee (sd = 4 > a): elementary slope k, original none, Haibach 2k - 1.
    let q = a / 4.0;
    assert_relative_eq!(
        damage(&c, &model(k, 4.0, nd, Knee::Elementary)).unwrap(),
        n as f64 * q.powf(k) / nd,
        max_relative = 1e-14
    );
    assert_eq!(damage(&c, &model(k, 4.0, nd, Knee::Original)).unwrap(), 0.0);
    assert_relative_eq!(
        damage(&c, &model(k, 4.0, nd, Knee::Haibach)).unwrap(),
        n as f64 * q.powf(2.0 * k - 1.0) / nd,
        max_relative = 1e-14
    );
    // A non-integral slope takes the powf path.
    assert_relative_eq!(
        damage(&c, &model(3.7, 2.0, nd, Knee::Elementary)).unwrap(),
        n as f64 * (a / 2.0f64).powf(3.7) / nd,
        max_relative = 1e-13
    );
}

#[test]
fn del_of_a_constant_amplitude_signal_is_its_range() {
    let (n, a) = (50, 3.0);
    let c = rainflow(&sine(n, a, 5.0), &Options::default()).unwrap();
    for m in [3.0, 5.0, 8.0, 4.5] {
        assert_relative_eq!(
            damage_equivalent_load(&c, m, n as f64).unwrap(),
            2.0 * a,
            max_relative = 1e-14
        );
    }
    // Twice the reference cycles: the range over 2^(1/m).
    assert_relative_eq!(
        damage_equivalent_load(&c, 4.0, 2.0 * n as f64).unwrap(),
        2.0 * a / 2f64.powf(0.25),
        max_relative = 1e-14
    );
    assert_eq!(damage_equivalent_load(&[], 4.0, 1.0).unwrap(), 0.0);
}

#[test]
fn mean_stress_corrections() {
    let cy = Cycle {
        from: 100.0,
        to: 300.0,
        count: 1.0,
        start: 0,
        end: 1,
    }; // sa 100, sm 200
    let eq = |mc| envsim_fatigue::equivalent_amplitude(&cy, mc).unwrap();
    assert_eq!(eq(MeanCorrection::Goodman { su: 800.0 }), 100.0 / 0.75);
    assert_eq!(eq(MeanCorrection::Gerber { su: 400.0 }), 100.0 / 0.75);
    assert_eq!(eq(MeanCorrection::Swt), (300.0f64 * 100.0).sqrt());
    let neg = Cycle {
        from: -300.0,
        to: -100.0,
        count: 1.0,
        start: 3,
        end: 4,
    };
    assert_eq!(
        envsim_fatigue::equivalent_amplitude(&neg, MeanCorrection::Swt).unwrap(),
        0.0
    );
    match envsim_fatigue::equivalent_amplitude(&cy, MeanCorrection::Goodman { su: 200.0 }) {
        Err(Error::MeanAtSu {
            correction: "goodman",
            start: 0,
            end: 1,
            ..
        }) => {}
        other => panic!("{other:?}"),
    }
    assert_eq!(
        MeanCorrection::from_name(Some("goodman"), None),
        Err(Error::MissingSu {
            correction: "goodman"
        })
    );
    assert_eq!(
        MeanCorrection::from_name(Some("swt"), Some(3.0)),
        Err(Error::UnusedSu)
    );
    assert!(matches!(
        MeanCorrection::from_name(Some("x"), None),
        Err(Error::UnknownName {
            name: "mean_correction",
            ..
        })
    ));
    assert!(matches!(
        MeanCorrection::from_name(Some("gerber"), Some(-1.0)),
        Err(Error::Parameter { name: "su", .. })
    ));
}

#[test]
fn bad_curve_parameters_name_themselves() {
    for (k, sd, nd, name) in [
        (0.0, 1.0, 1.0, "k"),
        (-1.0, 1.0, 1.0, "k"),
        (5.0, 0.0, 1.0, "sd"),
        (5.0, -2.0, 1.0, "sd"),
        (5.0, 1.0, 0.0, "nd"),
        (5.0, 1.0, f64::INFINITY, "nd"),
    ] {
        match SnCurve::new(k, sd, nd, Knee::Elementary) {
            Err(e @ Error::Parameter { .. }) => assert!(e.to_string().starts_with(name), "{e}"),
            other => panic!("{other:?}"),
        }
    }
    for (m, n, name) in [(0.0, 1.0, "m"), (3.0, 0.0, "n_ref"), (3.0, -1.0, "n_ref")] {
        match damage_equivalent_load(&[], m, n) {
            Err(Error::Parameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn matrices_spectrum_and_crossings_by_hand() {
    // ASTM's example on unit classes from -5: every value a class midpoint - 0.5.
    let c = Classes::new(11, 1.0, -5.5).unwrap();
    let x = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
    let o = Options {
        classes: Some(c),
        ..Default::default()
    };
    let cy = rainflow(&x, &o).unwrap();
    assert!(
        cy.iter()
            .zip([(-1.0, 3.0)])
            .all(|(c, (f, t))| c.from == f && c.to == t)
    );
    let rp = range_pair(&cy, &c);
    let rp: Vec<(f64, f64)> = rp.into_iter().filter(|e| e.1 > 0.0).collect();
    assert_eq!(
        rp,
        [(3.0, 0.5), (4.0, 1.5), (6.0, 0.5), (8.0, 1.0), (9.0, 0.5)]
    );
    let ft = from_to(&cy, &c);
    // Class of value v is v + 5; the cycle -1 -> 3 and the halves.
    assert_eq!(ft.get(4, 8), 1.0);
    assert_eq!(ft.get(3, 6), 0.5); // -2 -> 1
    assert_eq!(ft.get(10, 1), 0.5); // 5 -> -4
    assert_eq!(ft.counts.iter().sum::<f64>(), 4.0);
    let rm = range_mean(&cy, &c);
    // range 4 (row 4), mean 1 (column: 2·(1 + 5.5) - 1 = 12).
    assert_eq!(rm.get(4, 12), 1.0);
    assert_eq!(rm.cols[12], 1.0);
    assert_eq!(
        load_spectrum(&cy),
        [(9.0, 0.5), (8.0, 1.5), (6.0, 2.0), (4.0, 3.5), (3.0, 4.0)]
    );
    let tp = turning_points(&x, &o).unwrap();
    let lc = level_crossings(&tp, &c);
    // Rising segments: -2->1, -3->5, -1->3, -4->4: boundary -0.5 (between -1 and 0) is crossed by 4.
    assert_eq!(lc.iter().find(|e| e.0 == -0.5).unwrap().1, 4);
    assert_eq!(lc.iter().find(|e| e.0 == 4.5).unwrap().1, 1); // only up to 5
    assert!(matches!(
        Classes::new(11, 1.0, -5.5).unwrap().class_of(5.6, 7),
        Err(Error::OutsideClasses { index: 7, .. })
    ));
}

proptest::proptest! {
    /// Level crossings against a brute force on the brute-force turning
    /// points (common::brute_turning), with and without the gate: for every
    /// boundary `b`, the rising pairs `p < b < q`.
    #[test]
    fn level_crossings_are_the_brute_force(
        x in proptest::collection::vec(-9.9f64..9.9, 0..200),
        h in proptest::prop_oneof![proptest::strategy::Just(0.0), 0.0f64..3.0],
    ) {
        let c = Classes::new(20, 1.0, -10.0).unwrap();
        let o = Options { hysteresis: h, classes: Some(c), ..Default::default() };
        let tp = common::brute_turning(&x, h, Some((20, 1.0, -10.0)));
        let lc = level_crossings(&turning_points(&x, &o).unwrap(), &c);
        proptest::prop_assert_eq!(lc.len(), 19);
        for (j, &(level, n)) in lc.iter().enumerate() {
            let b = -10.0 + (j + 1) as f64;
            proptest::prop_assert_eq!(level, b);
            let brute = tp.windows(2).filter(|w| w[0].0 < b && b < w[1].0).count() as u64;
            proptest::prop_assert_eq!(n, brute, "level {}", b);
        }
    }
}
