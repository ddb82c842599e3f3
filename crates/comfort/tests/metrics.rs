//! Metrics against analytic results and brute force; streaming against whole arrays.

use envsim_comfort::{
    Comfort, Error, Exposure, Filter, Metrics, SEAT_FACTORS, Weighting, check_finite, comfort,
    comfort_reaction, daily_exposure, vector_sum, weight,
};
use proptest::prelude::*;
use std::f64::consts::PI;

fn sine(a: f64, f: f64, fs: f64, t: f64) -> Vec<f64> {
    (0..(t * fs).round() as usize)
        .map(|i| a * (2.0 * PI * f * i as f64 / fs).sin())
        .collect()
}

#[test]
fn the_fourth_power_mean_of_a_sine_is_three_eighths() {
    // sin⁴x = 3/8 − cos 2x / 2 + cos 4x / 8: over whole periods only 3/8 is left,
    // so ∫ (A sin)⁴ dt = A⁴ 3T/8 and VDV = A (3T/8)^¼. Checked on a sample grid.
    let n = 10_000;
    let mean: f64 = (0..n)
        .map(|i| (2.0 * PI * 7.0 * i as f64 / n as f64).sin().powi(4))
        .sum::<f64>()
        / n as f64;
    assert!((mean - 3.0 / 8.0).abs() < 1e-12);
    for x in [0.1f64, 0.7, 2.3] {
        let identity = 3.0 / 8.0 - (2.0 * x).cos() / 2.0 + (4.0 * x).cos() / 8.0;
        assert!((x.sin().powi(4) - identity).abs() < 1e-15);
    }
}

#[test]
fn a_long_sine_gives_the_analytic_metrics() {
    let (fs, t) = (1000.0, 120.0);
    for (w, a, f) in [
        (Weighting::Wk, 1.3, 5.0),
        (Weighting::Wk, 0.4, 1.0),
        (Weighting::Wd, 2.0, 2.0),
        (Weighting::Wb, 1.0, 12.5),
    ] {
        let x = sine(a, f, fs, t);
        let r = comfort(&x, fs, w, 1.0).unwrap();
        let g = w.response(f).norm();
        let s = r.summary;
        let a_w = a * g / 2f64.sqrt();
        assert!(
            (s.a_w / a_w - 1.0).abs() < 0.006,
            "{w} {f} Hz: a_w {} vs {a_w}",
            s.a_w
        );
        let vdv = a * g * (3.0 * t / 8.0).powf(0.25);
        assert!(
            (s.vdv / vdv - 1.0).abs() < 0.006,
            "{w} {f} Hz: vdv {} vs {vdv}",
            s.vdv
        );
        // MTVV = a_w for a steady sine: the filter's switch-on transient is
        // discarded (20 s), the ripple of the exponential mean of sin² is
        // (1 + (4πfτ)²)^(-1/2) in a², half that in the r.m.s.
        let mut filt = Filter::new(w, fs).unwrap();
        let y = filt.apply(&x);
        let mut m = Metrics::new(fs, 1.0).unwrap();
        y[(20.0 * fs) as usize..].iter().for_each(|&v| {
            m.push(v);
        });
        let steady = m.summary().unwrap();
        assert!(
            (steady.mtvv_linear / a_w - 1.0).abs() < 0.01,
            "{w} {f} Hz: mtvv {} vs {a_w}",
            steady.mtvv_linear
        );
        let ripple = 0.5 / (1.0 + (4.0 * PI * f).powi(2)).sqrt();
        assert!(
            steady.mtvv_exponential / a_w - 1.0 < ripple + 0.01,
            "{w} {f}: {}",
            steady.mtvv_exponential
        );
        assert!(
            steady.mtvv_exponential / a_w - 1.0 > -0.01,
            "{w} {f}: {}",
            steady.mtvv_exponential
        );
        // Crest factor: brute force on the weighted signal (the switch-on
        // transient may hold the peak, so not √2 exactly).
        let y = weight(&x, fs, w).unwrap();
        let peak = y.iter().fold(0.0f64, |p, v| p.max(v.abs()));
        let rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
        assert!((s.crest_factor.unwrap() - peak / rms).abs() < 1e-9);
        assert!(s.crest_factor.unwrap() >= 2f64.sqrt() * 0.99);
        assert!((s.duration - t).abs() < 1e-9);
        assert!((s.vdv_ratio.unwrap() - (3.0f64 / 8.0).powf(0.25) * 2f64.sqrt()).abs() < 0.02);
    }
}

#[test]
fn the_running_rms_is_the_brute_force_window() {
    let fs = 50.0;
    let mut m = Metrics::new(fs, 0.4).unwrap(); // 20 samples
    let x: Vec<f64> = (0..500)
        .map(|i| ((i * 37 % 101) as f64 - 50.0) / 7.0)
        .collect();
    let mut e = 0.0f64;
    let d = (-1.0f64 / (0.4 * fs)).exp();
    let mut max_exp = 0.0f64;
    for (i, &v) in x.iter().enumerate() {
        let lin = m.push(v);
        let lo = i.saturating_sub(19);
        let brute = (x[lo..=i].iter().map(|v| v * v).sum::<f64>() / 20.0).sqrt();
        assert!((lin - brute).abs() < 1e-12 * (1.0 + brute), "{i}");
        e = d * e + (1.0 - d) * v * v;
        max_exp = max_exp.max(e.sqrt());
    }
    let s = m.summary().unwrap();
    assert!((s.mtvv_exponential - max_exp).abs() < 1e-12);
    let peak = x.iter().fold(0.0f64, |p, v| p.max(v.abs()));
    assert_eq!(s.peak, peak);
}

#[test]
fn the_exponential_running_rms_of_a_step_reaches_the_level() {
    let fs = 100.0;
    let mut m = Metrics::new(fs, 1.0).unwrap();
    for _ in 0..(20.0 * fs) as usize {
        m.push(3.0);
    }
    let s = m.summary().unwrap();
    assert!((s.mtvv_exponential - 3.0).abs() < 1e-6);
    assert!((s.mtvv_linear - 3.0).abs() < 1e-12);
    assert!((s.mtvv_ratio.unwrap() - 1.0).abs() < 1e-12);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    #[test]
    fn a_stream_in_pieces_equals_the_whole_array(
        cuts in proptest::collection::vec(1usize..3000, 1..8),
        seed in 0u64..1000,
    ) {
        let fs = 256.0;
        let n = 6000;
        let x: Vec<f64> = (0..n)
            .map(|i| ((i as u64 * 2654435761 + seed * 97) % 1000) as f64 / 500.0 - 1.0)
            .collect();
        let whole = comfort(&x, fs, Weighting::Wk, 1.0).unwrap();
        let wy = weight(&x, fs, Weighting::Wk).unwrap();
        let mut c = Comfort::new(Weighting::Wk, fs, 1.0).unwrap();
        let mut f = Filter::new(Weighting::Wk, fs).unwrap();
        let mut y = Vec::new();
        let mut start = 0;
        for cut in cuts.iter().chain(std::iter::once(&n)) {
            let end = (start + cut).min(n);
            c.push(&x[start..end]).unwrap();
            y.extend(f.apply(&x[start..end]));
            start = end;
        }
        c.push(&x[start..]).unwrap();
        y.extend(f.apply(&x[start..]));
        prop_assert_eq!(c.finish().unwrap(), whole);
        prop_assert_eq!(y, wy);
    }
}

#[test]
fn bad_input_is_an_error_naming_it() {
    let mut x = sine(1.0, 3.0, 200.0, 5.0);
    x[123] = f64::NAN;
    let e = comfort(&x, 200.0, Weighting::Wk, 1.0).unwrap_err();
    assert!(
        matches!(e, Error::NonFinite { index: 123, value } if value.is_nan()),
        "{e:?}"
    );
    let mut c = Comfort::new(Weighting::Wk, 200.0, 1.0).unwrap();
    c.push(&[0.0; 50]).unwrap();
    let e = c.push(&[0.0, f64::INFINITY]).unwrap_err();
    assert_eq!(
        e,
        Error::NonFinite {
            index: 51,
            value: f64::INFINITY
        }
    );
    assert!(e.to_string().contains("sample 51"));
    for fs in [0.0, -5.0] {
        assert!(matches!(
            comfort(&[0.0; 10], fs, Weighting::Wk, 1.0),
            Err(Error::InvalidParameter { name: "fs", .. })
        ));
    }
    let e = Weighting::from_name("Wq").unwrap_err();
    assert_eq!(
        e.to_string(),
        "unknown weighting \"Wq\"; valid weightings: Wk, Wd, Wf, Wc, We, Wj, Wb, Wm"
    );
    let e = comfort(&[0.1; 150], 200.0, Weighting::Wk, 1.0).unwrap_err();
    assert!(matches!(e, Error::TooShort { samples: 150, .. }), "{e}");
    assert!(
        e.to_string()
            .contains("shorter than the integration time tau = 1.0 s"),
        "{e}"
    );
    for tau in [0.0, -1.0, f64::NAN, 1e-9] {
        assert!(matches!(
            Metrics::new(100.0, tau),
            Err(Error::InvalidParameter { name: "tau", .. })
        ));
    }
    assert!(matches!(
        weight(&[1.0, f64::NAN], 256.0, Weighting::Wd),
        Err(Error::NonFinite { index: 1, .. })
    ));
}

#[test]
fn the_first_non_finite_sample_is_named_wherever_it_is() {
    // The check runs in blocks: bad samples at and around block edges, two
    // in one block, and the extreme finite values (which must pass).
    let n = 1000;
    let mut ok: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
    ok[7] = f64::MAX;
    ok[300] = -f64::MAX;
    ok[400] = f64::MIN_POSITIVE / 4.0;
    ok[401] = -0.0;
    assert_eq!(check_finite(&ok, 0), Ok(()));
    for bad in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for i in [0, 1, 254, 255, 256, 257, 511, 512, 700, n - 1] {
            let mut x = ok.clone();
            x[i] = bad;
            if i + 3 < n {
                x[i + 3] = f64::NAN;
            }
            let e = check_finite(&x, 40).unwrap_err();
            assert!(
                matches!(e, Error::NonFinite { index, value }
                    if index == 40 + i as u64 && value.to_bits() == bad.to_bits()),
                "{bad:?} at {i}: {e:?}"
            );
        }
    }
}

#[test]
fn a_zero_record_has_no_ratios() {
    let r = comfort(&[0.0; 1000], 256.0, Weighting::Wk, 1.0).unwrap();
    assert_eq!(r.summary.a_w, 0.0);
    assert_eq!(r.summary.crest_factor, None);
    assert_eq!(r.comfort, "not uncomfortable");
}

#[test]
fn annex_c_bands_exposure_and_vector_sum() {
    assert_eq!(comfort_reaction(0.0), "not uncomfortable");
    assert_eq!(comfort_reaction(0.315), "a little uncomfortable");
    assert_eq!(
        comfort_reaction(0.9),
        "fairly uncomfortable to uncomfortable"
    );
    assert_eq!(comfort_reaction(1.3), "uncomfortable to very uncomfortable");
    assert_eq!(
        comfort_reaction(2.2),
        "very uncomfortable to extremely uncomfortable"
    );
    assert_eq!(comfort_reaction(3.0), "extremely uncomfortable");
    // A(8): 1 m/s² for 2 h is 0.5 m/s² over 8 h, the action value exactly.
    assert!((daily_exposure(1.0, 7200.0) - 0.5).abs() < 1e-15);
    assert_eq!(Exposure::of(0.49), Exposure::BelowAction);
    assert_eq!(Exposure::of(0.5), Exposure::AboveAction);
    assert_eq!(Exposure::of(1.15), Exposure::AboveLimit);
    assert_eq!(vector_sum([0.0, 0.0, 0.7], SEAT_FACTORS), 0.7);
    assert!((vector_sum([0.5, 0.0, 0.0], SEAT_FACTORS) - 0.7).abs() < 1e-15);
}

#[test]
fn the_block_paths_equal_the_per_sample_paths_bit_for_bit() {
    let fs = 300.0;
    let x: Vec<f64> = (0..7919)
        .map(|i| ((i * 7 % 23) as f64 - 11.0) * 0.1 + (i as f64 * 0.05).sin())
        .collect();
    for w in [Weighting::Wk, Weighting::Wd, Weighting::Wj] {
        let mut per_sample = Filter::new(w, fs).unwrap();
        let stepped: Vec<f64> = x.iter().map(|&v| per_sample.step(v)).collect();
        assert_eq!(Filter::new(w, fs).unwrap().apply(&x), stepped, "{w}");
        let mut a = Comfort::new(w, fs, 0.7).unwrap();
        let mut b = a.clone();
        a.push(&x).unwrap();
        b.push_with(&x, |_| {}).unwrap();
        assert_eq!(a.finish().unwrap(), b.finish().unwrap(), "{w}");
    }
}
