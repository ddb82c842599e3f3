//! Band RMS and one-third-octave bands against analytic integrals.

use approx::assert_relative_eq;
use envsim_spectral::{Error, WelchConfig, band_rms, third_octave_bands, welch};
use proptest::prelude::*;

#[test]
fn band_rms_of_a_linear_psd_is_exact() {
    // P(f) = 3 + 2 f is linear, so the trapezoid integral is exact for any band.
    let f: Vec<f64> = (0..=100).map(|k| 0.5 * k as f64).collect();
    let p: Vec<f64> = f.iter().map(|f| 3.0 + 2.0 * f).collect();
    for (lo, hi) in [
        (0.0, 50.0),
        (1.3, 2.2),
        (7.25, 31.6),
        (49.9, 60.0),
        (-5.0, 0.2),
    ] {
        let (a, b) = (f64::max(lo, 0.0), f64::min(hi, 50.0));
        let exact = 3.0 * (b - a) + (b * b - a * a);
        assert_relative_eq!(
            band_rms(&f, &p, lo, hi).unwrap(),
            exact.sqrt(),
            max_relative = 1e-12
        );
    }
}

#[test]
fn band_rms_of_a_sine_is_its_rms() {
    let fs = 1000.0;
    let x: Vec<f64> = (0..100_000)
        .map(|i| 0.8 * (2.0 * std::f64::consts::PI * 40.0 * i as f64 / fs).sin())
        .collect();
    let p = welch(
        &x,
        fs,
        &WelchConfig {
            nperseg: 2000,
            ..Default::default()
        },
    )
    .unwrap();
    let rms = band_rms(&p.freq, &p.values, 35.0, 45.0).unwrap();
    assert_relative_eq!(rms, 0.8 / 2f64.sqrt(), max_relative = 1e-3);
}

#[test]
fn third_octave_bands_tile_the_range() {
    let f: Vec<f64> = (0..=4000).map(|k| 0.25 * k as f64).collect();
    let p: Vec<f64> = f.iter().map(|f| 1.0 / (1.0 + f)).collect();
    let bands = third_octave_bands(&f, &p).unwrap();
    // Contiguous, base-10 centres, inside [f1, fmax].
    for w in bands.windows(2) {
        assert_relative_eq!(w[0].upper, w[1].lower, max_relative = 1e-12);
        assert_relative_eq!(
            w[1].centre / w[0].centre,
            10f64.powf(0.1),
            max_relative = 1e-12
        );
    }
    assert!(bands[0].lower >= 0.25 && bands.last().unwrap().upper <= 1000.0);
    assert!(bands.iter().any(|b| (b.centre - 1.0).abs() < 1e-12));
    assert!(
        bands
            .iter()
            .any(|b| (b.centre - 1000.0 / 10f64.powf(0.1)).abs() < 1e-9)
    );
    // Their sum is the integral over the covered range; the analytic integral of
    // 1/(1+f) is ln(1+b) - ln(1+a) (trapezoids on a 0.25 grid: within 1e-3).
    let (a, b) = (bands[0].lower, bands.last().unwrap().upper);
    let total: f64 = bands.iter().map(|b| b.mean_square).sum();
    assert_relative_eq!(
        total,
        band_rms(&f, &p, a, b).unwrap().powi(2),
        max_relative = 1e-12
    );
    assert_relative_eq!(total, (1.0 + b).ln() - (1.0 + a).ln(), max_relative = 1e-3);
    let b0 = bands[5];
    assert_relative_eq!(b0.level_db(b0.rms()), 0.0, epsilon = 1e-12);
}

#[test]
fn band_errors() {
    let f = [0.0, 1.0, 2.0];
    let p = [1.0, 1.0, 1.0];
    assert_eq!(
        band_rms(&f, &p, 2.0, 1.0),
        Err(Error::InvalidBand { lo: 2.0, hi: 1.0 })
    );
    assert!(matches!(
        band_rms(&f, &p, 3.0, 4.0),
        Err(Error::BandOutside { .. })
    ));
    assert!(matches!(
        band_rms(&f, &p[..2], 0.0, 1.0),
        Err(Error::LengthMismatch { .. })
    ));
    assert!(matches!(
        band_rms(&[0.0, 2.0, 1.0], &p, 0.0, 1.0),
        Err(Error::NotIncreasing { index: 2, .. })
    ));
    assert!(matches!(
        band_rms(&f, &[1.0, -1.0, 1.0], 0.0, 1.0),
        Err(Error::InvalidParameter { name: "psd", .. })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Additivity: the band [a, c] splits into [a, b] and [b, c].
    #[test]
    fn band_mean_square_is_additive(
        vals in proptest::collection::vec(0.0f64..10.0, 3..40),
        a in 0.0f64..1.0, t in 0.0f64..1.0, u in 0.0f64..1.0,
    ) {
        let f: Vec<f64> = (0..vals.len()).map(|k| k as f64 * 0.7).collect();
        let fmax = *f.last().unwrap();
        let lo = a * fmax * 0.5;
        let hi = lo + (fmax - lo) * (0.1 + 0.9 * u);
        let mid = lo + (hi - lo) * (0.05 + 0.9 * t);
        let whole = band_rms(&f, &vals, lo, hi).unwrap().powi(2);
        let parts = band_rms(&f, &vals, lo, mid).unwrap().powi(2) + band_rms(&f, &vals, mid, hi).unwrap().powi(2);
        prop_assert!((whole - parts).abs() <= 1e-12 * (1.0 + whole));
    }
}
