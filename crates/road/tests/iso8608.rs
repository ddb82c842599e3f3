//! ISO 8608 synthesis and classification against the analytic ISO values and
//! a brute-force sum of the harmonics.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use envsim_road::iso8608::{self, N0, analytic_rms, gd, harmonics};
use envsim_road::{
    ClassifyConfig, Error, Iso8608Params, IsoClass, Roughness, classify, classify_with,
};
use envsim_spectral::{PeriodogramConfig, WelchConfig, Window, periodogram, welch};

fn rms(z: &[f64]) -> f64 {
    (z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64).sqrt()
}

#[test]
fn class_means_and_boundaries() {
    let means = [
        16.0, 64.0, 256.0, 1024.0, 4096.0, 16384.0, 65536.0, 262144.0,
    ];
    for (c, m) in IsoClass::ALL.iter().zip(means) {
        assert_relative_eq!(c.gd_n0(), m * 1e-6, max_relative = 1e-15);
        assert_eq!(IsoClass::from_gd_n0(c.gd_n0()), *c);
        assert_eq!(IsoClass::from_gd_n0(c.gd_n0() * 1.99), *c);
        assert_eq!(IsoClass::from_gd_n0(c.gd_n0() * 0.51), *c);
    }
    assert_eq!(IsoClass::from_gd_n0(31.999e-6), IsoClass::A);
    assert_eq!(IsoClass::from_gd_n0(32e-6), IsoClass::B);
    assert_eq!(IsoClass::from_gd_n0(1e-9), IsoClass::A);
    assert_eq!(IsoClass::from_gd_n0(1.0), IsoClass::H);
    assert_eq!("h".parse::<IsoClass>().unwrap(), IsoClass::H);
    assert!(matches!(
        "I".parse::<IsoClass>(),
        Err(Error::UnknownClass { .. })
    ));
    assert!("AB".parse::<IsoClass>().is_err());
}

/// The FFT synthesis equals the direct sum of its harmonics (brute force).
#[test]
fn fft_equals_direct_sum_of_harmonics() {
    let p = Iso8608Params {
        n_max: 4.0,
        ..Iso8608Params::class(IsoClass::E, 50.0, 0.05, 11)
    };
    let road = iso8608::generate(&p).unwrap();
    let h = harmonics(&p).unwrap();
    assert_eq!(road.z.len(), 1001);
    for j in [0usize, 1, 2, 333, 999, 1000] {
        let x = j as f64 * p.dx;
        let direct: f64 = h
            .iter()
            .map(|(n, a, phi)| a * (2.0 * PI * n * x + phi).cos())
            .sum();
        assert!(
            (road.z[j] - direct).abs() < 1e-12,
            "j={j}: {} vs {direct}",
            road.z[j]
        );
    }
    // Band: first harmonic >= n_min, last <= n_max.
    assert!(h[0].0 >= 0.011 && h[0].0 - 0.02 < 0.011);
    assert!(h.last().unwrap().0 <= 4.0 && h.last().unwrap().0 > 4.0 - 0.02);
}

/// Over one period the mean square is exactly Σ Gd(n_k) dn, and the boxcar
/// periodogram of one period returns Gd(n_k) itself at every in-band bin.
#[test]
fn periodogram_of_one_period_is_exactly_gd() {
    let p = Iso8608Params::class(IsoClass::C, 100.0, 0.05, 5);
    let road = iso8608::generate(&p).unwrap();
    let period = &road.z[..road.z.len() - 1];
    let cfg = PeriodogramConfig {
        window: Window::Boxcar,
        detrend: envsim_spectral::Detrend::None,
        ..Default::default()
    };
    let per = periodogram(period, 1.0 / p.dx, &cfg).unwrap();
    let peak = per.values.iter().cloned().fold(0.0, f64::max);
    for (n, v) in per.freq.iter().zip(&per.values) {
        if *n >= 0.011 && *n <= 10.0 && *n < 0.5 / p.dx {
            assert_relative_eq!(*v, gd(IsoClass::C.gd_n0(), 2.0, *n), max_relative = 1e-9);
        } else {
            assert!(*v < 1e-12 * peak, "n={n}: {v}");
        }
    }
}

/// Every class: 1 km road, RMS within 10 % of the analytic ISO value, fitted
/// Gd(n0) within 30 %, and the right class for 3 seeds.
#[test]
fn every_class_rms_fit_and_classification() {
    for c in IsoClass::ALL {
        for seed in [1u64, 2, 3] {
            let p = Iso8608Params::class(c, 1000.0, 0.05, seed);
            let road = iso8608::generate(&p).unwrap();
            let expect = analytic_rms(c.gd_n0(), 2.0, 0.011, 10.0);
            assert_relative_eq!(expect, (c.gd_n0() * N0 * N0 * (1.0 / 0.011 - 0.1)).sqrt());
            let r = rms(&road.z);
            assert!(
                (r / expect - 1.0).abs() < 0.10,
                "{c} seed {seed}: rms {r} vs {expect}"
            );
            let fit = classify(&road.z, road.dx).unwrap();
            assert!(
                (fit.gd_n0 / c.gd_n0() - 1.0).abs() < 0.30,
                "{c} seed {seed}: Gd(n0) {} vs {}",
                fit.gd_n0,
                c.gd_n0()
            );
            assert_eq!(fit.class, c, "seed {seed}: {fit:?}");
            assert!((fit.free_waviness - 2.0).abs() < 0.15, "{fit:?}");
            assert!(fit.n_lo >= 0.011 && fit.n_hi <= 2.83 && fit.n_bins > 100);
        }
    }
}

/// The Welch PSD of a long road follows Gd(n) within 15 %, in one-third-octave
/// bands over the ISO band (mean of the bins in the band against the mean of
/// Gd at the same bins).
#[test]
fn welch_psd_follows_gd() {
    let p = Iso8608Params::class(IsoClass::D, 5000.0, 0.1, 9);
    let road = iso8608::generate(&p).unwrap();
    let psd = welch(
        &road.z,
        1.0 / p.dx,
        &WelchConfig {
            nperseg: 4096,
            ..Default::default()
        },
    )
    .unwrap();
    let mut checked = 0;
    let mut m = -16i32; // band centres 10^(m/10): 0.025 .. 2.5 cycles/m
    while m <= 4 {
        let centre = 10f64.powf(m as f64 / 10.0);
        let (lo, hi) = (centre * 10f64.powf(-0.05), centre * 10f64.powf(0.05));
        let bins: Vec<usize> = (1..psd.freq.len())
            .filter(|&k| psd.freq[k] >= lo && psd.freq[k] < hi)
            .collect();
        let est = bins.iter().map(|&k| psd.values[k]).sum::<f64>() / bins.len() as f64;
        let want = bins
            .iter()
            .map(|&k| gd(p.roughness.gd_n0(), 2.0, psd.freq[k]))
            .sum::<f64>()
            / bins.len() as f64;
        assert!(
            (est / want - 1.0).abs() < 0.15,
            "band {centre}: {est} vs {want}"
        );
        checked += 1;
        m += 1;
    }
    assert_eq!(checked, 21);
}

#[test]
fn any_gd_and_waviness() {
    let p = Iso8608Params {
        roughness: Roughness::GdN0(300e-6),
        waviness: 2.5,
        ..Iso8608Params::class(IsoClass::A, 1000.0, 0.05, 4)
    };
    let road = iso8608::generate(&p).unwrap();
    let expect = analytic_rms(300e-6, 2.5, 0.011, 10.0);
    assert!((rms(&road.z) / expect - 1.0).abs() < 0.1);
    let fit = classify(&road.z, road.dx).unwrap();
    assert!((fit.free_waviness - 2.5).abs() < 0.15, "{fit:?}");
    assert!((fit.free_gd_n0 / 300e-6 - 1.0).abs() < 0.3, "{fit:?}");
}

/// Pinned values: the same seed gives the same road (ChaCha20, seed_from_u64).
#[test]
fn determinism_pinned_values() {
    let p = Iso8608Params::class(IsoClass::D, 20.0, 0.01, 1);
    let a = iso8608::generate(&p).unwrap();
    let b = iso8608::generate(&p).unwrap();
    assert_eq!(a, b);
    let pinned = PINNED;
    for (i, v) in pinned.iter().enumerate() {
        assert!(
            (a.z[i] - v).abs() <= 1e-12 * v.abs().max(1e-3),
            "z[{i}] = {:e}, pinned {v:e}",
            a.z[i]
        );
    }
    // Phases are pinned exactly (they do not go through libm).
    let h = harmonics(&p).unwrap();
    assert_eq!(h[0].2.to_bits(), PINNED_PHASE0_BITS, "phase {:e}", h[0].2);
    let other = iso8608::generate(&Iso8608Params {
        seed: 2,
        ..p.clone()
    })
    .unwrap();
    assert!(a.z.iter().zip(&other.z).filter(|(x, y)| x != y).count() > 1900);
}

/// First heights of class D, 20 m, dx = 1 cm, seed 1 (recorded on x86_64 Linux).
const PINNED: [f64; 5] = [
    -0.029840607350170585,
    -0.030873374378105178,
    -0.03199523308889283,
    -0.033052027933167846,
    -0.03387563379775009,
];
/// Phase of the first harmonic of seed 1: 3.887430991974691 rad.
const PINNED_PHASE0_BITS: u64 = 0x400f19756b7fe7b4;

#[test]
fn band_is_capped_at_nyquist_and_validated() {
    let p = Iso8608Params::class(IsoClass::B, 100.0, 0.2, 1); // Nyquist 2.5 < 10
    let h = harmonics(&p).unwrap();
    assert!(h.last().unwrap().0 < 2.5);
    let bad = Iso8608Params {
        n_min: 3.0,
        ..p.clone()
    };
    assert!(matches!(
        iso8608::generate(&bad),
        Err(Error::EmptyBand { .. })
    ));
    for (dx, length) in [(0.0, 10.0), (-1.0, 10.0), (0.1, f64::NAN), (0.1, 0.1)] {
        let q = Iso8608Params {
            dx,
            length,
            ..p.clone()
        };
        assert!(
            matches!(iso8608::generate(&q), Err(Error::InvalidParameter { .. })),
            "{q:?}"
        );
    }
    let neg = Iso8608Params {
        roughness: Roughness::GdN0(-1.0),
        ..p
    };
    assert!(matches!(
        iso8608::generate(&neg),
        Err(Error::InvalidParameter { name: "gd_n0", .. })
    ));
}

#[test]
fn classify_errors() {
    assert!(matches!(
        classify(&[0.0; 100], 0.01),
        Err(Error::TooShortToClassify { samples: 100, .. })
    ));
    assert!(matches!(
        classify(&vec![0.25; 5000], 0.05),
        Err(Error::Flat { .. })
    ));
    let mut z: Vec<f64> = (0..5000).map(|i| (i as f64 * 0.37).sin()).collect();
    z[10] = f64::NAN;
    assert!(matches!(
        classify(&z, 0.05),
        Err(Error::NonFinite { index: 10, .. })
    ));
    // 2 m of road at 1 cm: segments of 0.16 m give bins at 6.25 c/m and above,
    // none in 0.011-2.83.
    let short: Vec<f64> = (0..200).map(|i| (i as f64 * 0.37).sin()).collect();
    match classify(&short, 0.01) {
        Err(Error::TooShortToClassify { needed, .. }) => assert!(needed > 200),
        other => panic!("{other:?}"),
    }
    let cfg = ClassifyConfig {
        nperseg: Some(10_000),
        ..Default::default()
    };
    assert!(matches!(
        classify_with(&z[11..], 0.05, &cfg),
        Err(Error::TooShortToClassify { .. })
    ));
}
