//! Welch, CSD, coherence, FRF and periodogram against a brute-force reference
//! (direct DFT of every segment, written from the textbook definition), plus
//! invariants: Parseval, the sine amplitude (streaming == slice, in any
//! blocks, is `welch::stream`'s unit test against the direct loop).

use std::f64::consts::PI;

use approx::assert_relative_eq;
use envsim_spectral::{
    Complex64, Detrend, Error, PeriodogramConfig, Scaling, Welch, WelchConfig, Window, coherence,
    csd, frf_h1, periodogram, welch,
};
use proptest::prelude::*;

/// Deterministic pseudo-random test signal (LCG), no dependency on the crate.
fn signal(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (0..n)
        .map(|i| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            u + 0.3 * (0.05 * i as f64).sin() + 1e-3 * i as f64
        })
        .collect()
}

fn window_ref(w: &Window, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = 2.0 * PI * i as f64 / n as f64;
            match w {
                Window::Hann => 0.5 - 0.5 * t.cos(),
                Window::Hamming => 0.54 - 0.46 * t.cos(),
                Window::Blackman => 0.42 - 0.5 * t.cos() + 0.08 * (2.0 * t).cos(),
                _ => 1.0,
            }
        })
        .collect()
}

fn detrend_ref(seg: &[f64], d: Detrend) -> Vec<f64> {
    let n = seg.len() as f64;
    match d {
        Detrend::None => seg.to_vec(),
        Detrend::Constant => {
            let m = seg.iter().sum::<f64>() / n;
            seg.iter().map(|v| v - m).collect()
        }
        _ => {
            // Normal equations of z = a + b t, t = 0..n-1.
            let (mut st, mut stt, mut sz, mut stz) = (0.0, 0.0, 0.0, 0.0);
            for (i, &z) in seg.iter().enumerate() {
                let t = i as f64;
                st += t;
                stt += t * t;
                sz += z;
                stz += t * z;
            }
            let b = (n * stz - st * sz) / (n * stt - st * st);
            let a = (sz - b * st) / n;
            seg.iter()
                .enumerate()
                .map(|(i, z)| z - a - b * i as f64)
                .collect()
        }
    }
}

fn dft(y: &[f64], nfft: usize) -> Vec<Complex64> {
    (0..=nfft / 2)
        .map(|k| {
            let mut acc = Complex64::new(0.0, 0.0);
            for (i, &v) in y.iter().enumerate() {
                let ang = -2.0 * PI * ((i * k) % nfft) as f64 / nfft as f64;
                acc += Complex64::new(v * ang.cos(), v * ang.sin());
            }
            acc
        })
        .collect()
}

/// Brute-force Welch cross-spectrum from the definitions.
fn csd_ref(x: &[f64], y: &[f64], fs: f64, cfg: &WelchConfig) -> Vec<Complex64> {
    let nper = cfg.nperseg;
    let nover = cfg.noverlap.unwrap_or(nper / 2);
    let nfft = cfg.nfft.unwrap_or(nper);
    let w = window_ref(&cfg.window, nper);
    let step = nper - nover;
    let scale = match cfg.scaling {
        Scaling::Density => 1.0 / (fs * w.iter().map(|v| v * v).sum::<f64>()),
        _ => 1.0 / w.iter().sum::<f64>().powi(2),
    };
    let mut acc = vec![Complex64::new(0.0, 0.0); nfft / 2 + 1];
    let mut nseg = 0;
    let mut start = 0;
    while start + nper <= x.len() {
        let tx: Vec<f64> = detrend_ref(&x[start..start + nper], cfg.detrend)
            .iter()
            .zip(&w)
            .map(|(a, b)| a * b)
            .collect();
        let ty: Vec<f64> = detrend_ref(&y[start..start + nper], cfg.detrend)
            .iter()
            .zip(&w)
            .map(|(a, b)| a * b)
            .collect();
        let (fx, fy) = (dft(&tx, nfft), dft(&ty, nfft));
        for k in 0..acc.len() {
            acc[k] += fx[k].conj() * fy[k];
        }
        nseg += 1;
        start += step;
    }
    let last = acc.len() - 1;
    acc.iter()
        .enumerate()
        .map(|(k, a)| {
            let one_sided = if k == 0 || (nfft.is_multiple_of(2) && k == last) {
                1.0
            } else {
                2.0
            };
            a * (scale * one_sided / nseg as f64)
        })
        .collect()
}

fn configs() -> Vec<WelchConfig> {
    let mut v = Vec::new();
    for (nperseg, noverlap, nfft) in [
        (64, None, None),
        (63, Some(10), None),
        (50, Some(0), Some(64)),
        (32, Some(31), Some(45)),
    ] {
        for window in [
            Window::Hann,
            Window::Hamming,
            Window::Blackman,
            Window::Boxcar,
        ] {
            for detrend in [Detrend::None, Detrend::Constant, Detrend::Linear] {
                for scaling in [Scaling::Density, Scaling::Spectrum] {
                    v.push(WelchConfig {
                        nperseg,
                        noverlap,
                        nfft,
                        window: window.clone(),
                        detrend,
                        scaling,
                        average: Default::default(),
                    });
                }
            }
        }
    }
    v
}

fn scale_of(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |a, b| a.max(b.abs()))
}

#[test]
fn window_coefficients_match_closed_form() {
    for w in [
        Window::Hann,
        Window::Hamming,
        Window::Blackman,
        Window::Boxcar,
    ] {
        for n in [1usize, 2, 7, 64, 255] {
            let got = w.coefficients(n);
            let want = if n == 1 { vec![1.0] } else { window_ref(&w, n) };
            for (g, e) in got.iter().zip(&want) {
                assert!((g - e).abs() < 1e-15, "{w:?} n={n}: {g} vs {e}");
            }
        }
    }
}

#[test]
fn psd_matches_brute_force_for_every_config() {
    let x = signal(517, 1);
    for cfg in configs() {
        let fs = 37.5;
        let got = welch(&x, fs, &cfg).unwrap();
        let want = csd_ref(&x, &x, fs, &cfg);
        let want_re: Vec<f64> = want.iter().map(|c| c.re).collect();
        let tol = 1e-11 * scale_of(&want_re);
        assert_eq!(got.values.len(), want.len());
        for (k, (g, e)) in got.values.iter().zip(&want_re).enumerate() {
            assert!(
                (g - e).abs() <= tol + 1e-10 * e.abs(),
                "{cfg:?} bin {k}: {g} vs {e}"
            );
        }
        let nfft = cfg.nfft.unwrap_or(cfg.nperseg);
        for (k, f) in got.freq.iter().enumerate() {
            assert_relative_eq!(*f, k as f64 * fs / nfft as f64, max_relative = 1e-15);
        }
    }
}

#[test]
fn csd_coherence_frf_match_brute_force() {
    let x = signal(700, 2);
    let y: Vec<f64> = signal(700, 3)
        .iter()
        .zip(&x)
        .enumerate()
        .map(|(i, (n, v))| 0.5 * n + v + 0.7 * x[i.saturating_sub(2)])
        .collect();
    for cfg in configs().into_iter().step_by(5) {
        let fs = 2.0;
        let pxy_ref = csd_ref(&x, &y, fs, &cfg);
        let pxx_ref = csd_ref(&x, &x, fs, &cfg);
        let pyy_ref = csd_ref(&y, &y, fs, &cfg);
        let pxy = csd(&x, &y, fs, &cfg).unwrap();
        let mag = pxy_ref.iter().fold(0.0f64, |a, c| a.max(c.norm()));
        for (g, e) in pxy.values.iter().zip(&pxy_ref) {
            assert!((g - e).norm() <= 1e-11 * mag, "{cfg:?}: {g} vs {e}");
        }
        let coh = coherence(&x, &y, fs, &cfg).unwrap();
        let frf = frf_h1(&x, &y, fs, &cfg).unwrap();
        for k in 1..pxy_ref.len() {
            let c = pxy_ref[k].norm_sqr() / (pxx_ref[k].re * pyy_ref[k].re);
            assert!((coh.values[k] - c).abs() < 1e-9, "{cfg:?} bin {k}");
            assert!((0.0..=1.0 + 1e-12).contains(&coh.values[k]));
            let h = pxy_ref[k] / pxx_ref[k].re;
            assert!((frf.h1[k] - h).norm() <= 1e-9 * h.norm().max(1e-3));
            assert_eq!(frf.coherence[k], coh.values[k]);
        }
    }
}

#[test]
fn parseval_boxcar_periodogram_is_the_mean_square() {
    for n in [64usize, 101] {
        let x = signal(n, 4);
        let p = periodogram(&x, 8.0, &PeriodogramConfig::default()).unwrap();
        let mean = x.iter().sum::<f64>() / n as f64;
        let ms = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        let df = 8.0 / n as f64;
        assert_relative_eq!(p.values.iter().sum::<f64>() * df, ms, max_relative = 1e-12);
    }
}

#[test]
fn sine_shows_half_its_amplitude_squared_in_spectrum_scaling() {
    // Bin-centred sine, boxcar: all power in one bin, A^2/2.
    let (n, k, a) = (256usize, 17usize, 1.7);
    let x: Vec<f64> = (0..n)
        .map(|i| a * (2.0 * PI * (k * i) as f64 / n as f64 + 0.3).cos())
        .collect();
    let cfg = PeriodogramConfig {
        scaling: Scaling::Spectrum,
        ..Default::default()
    };
    let p = periodogram(&x, 1.0, &cfg).unwrap();
    assert_relative_eq!(p.values[k], a * a / 2.0, max_relative = 1e-12);
    let rest: f64 = p
        .values
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != k)
        .map(|(_, v)| v)
        .sum();
    assert!(rest < 1e-20);
}

#[test]
fn linear_detrend_removes_a_ramp() {
    let x: Vec<f64> = (0..512).map(|i| 3.0 + 0.25 * i as f64).collect();
    let cfg = WelchConfig {
        nperseg: 128,
        detrend: Detrend::Linear,
        ..Default::default()
    };
    let p = welch(&x, 1.0, &cfg).unwrap();
    assert!(p.values.iter().all(|v| *v < 1e-20), "{:?}", &p.values[..4]);
    let c = welch(
        &x,
        1.0,
        &WelchConfig {
            nperseg: 128,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(c.values[1] > 1.0);
}

#[test]
fn gain_gives_unit_coherence_and_exact_h1() {
    let x = signal(2000, 5);
    let y: Vec<f64> = x.iter().map(|v| -2.5 * v + 4.0).collect();
    let frf = frf_h1(&x, &y, 100.0, &WelchConfig::default()).unwrap();
    for k in 0..frf.h1.len() {
        assert!(
            (frf.h1[k] - Complex64::new(-2.5, 0.0)).norm() < 1e-9,
            "bin {k}"
        );
        assert!((frf.coherence[k] - 1.0).abs() < 1e-9);
    }
}

#[test]
fn fir_filter_h1_approaches_its_transfer_function() {
    // y[i] = x[i] + 0.5 x[i-1]: H(f) = 1 + 0.5 e^{-2 pi i f / fs}.
    let x = signal(20_000, 6);
    let y: Vec<f64> = (0..x.len())
        .map(|i| x[i] + if i > 0 { 0.5 * x[i - 1] } else { 0.0 })
        .collect();
    let frf = frf_h1(
        &x,
        &y,
        1.0,
        &WelchConfig {
            nperseg: 512,
            ..Default::default()
        },
    )
    .unwrap();
    for k in (4..257).step_by(16) {
        let f = frf.freq[k];
        let h = Complex64::new(1.0, 0.0) + Complex64::from_polar(0.5, -2.0 * PI * f);
        assert!(
            (frf.h1[k] - h).norm() < 0.02,
            "bin {k}: {} vs {h}",
            frf.h1[k]
        );
    }
}

#[test]
fn errors_are_structured() {
    let x = vec![1.0; 10];
    assert_eq!(
        welch(&x, 1.0, &WelchConfig::default()),
        Err(Error::TooShort {
            needed: 256,
            got: 10
        })
    );
    let bad = WelchConfig {
        nperseg: 8,
        noverlap: Some(8),
        ..Default::default()
    };
    assert!(matches!(
        Welch::new(1.0, &bad),
        Err(Error::InvalidParameter {
            name: "noverlap",
            ..
        })
    ));
    assert!(matches!(
        Welch::new(0.0, &WelchConfig::default()),
        Err(Error::InvalidParameter { name: "fs", .. })
    ));
    let small = WelchConfig {
        nperseg: 4,
        nfft: Some(3),
        ..Default::default()
    };
    assert!(matches!(
        Welch::new(1.0, &small),
        Err(Error::InvalidParameter { name: "nfft", .. })
    ));
    let mut y = vec![0.0; 300];
    y[7] = f64::NAN;
    assert!(matches!(
        welch(&y, 1.0, &WelchConfig::default()),
        Err(Error::NonFinite { index: 7, .. })
    ));
    assert_eq!(
        csd(&y[..299], &y, 1.0, &WelchConfig::default()),
        Err(Error::LengthMismatch { x: 299, y: 300 })
    );
    assert!("kaiser".parse::<Window>().is_err());
}

#[test]
fn stream_rejects_non_finite_and_short_input() {
    let w = Welch::new(
        1.0,
        &WelchConfig {
            nperseg: 8,
            ..Default::default()
        },
    )
    .unwrap();
    let mut s = w.stream();
    s.extend(&[1.0, 2.0, 3.0]).unwrap();
    assert_eq!(
        s.push(f64::INFINITY),
        Err(Error::NonFinite {
            signal: "x",
            index: 3,
            value: f64::INFINITY
        })
    );
    assert_eq!(s.finish(), Err(Error::TooShort { needed: 8, got: 3 }));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The PSD is non-negative, invariant under a constant offset (constant
    /// detrend), and scales with the square of the amplitude.
    #[test]
    fn psd_invariants(n in 64usize..400, seed in 0u64..1000, c in -1e3f64..1e3, g in 0.1f64..10.0) {
        let x = signal(n, seed);
        let cfg = WelchConfig { nperseg: 64, ..Default::default() };
        let p = welch(&x, 1.0, &cfg).unwrap();
        prop_assert!(p.values.iter().all(|v| *v >= 0.0));
        let shifted: Vec<f64> = x.iter().map(|v| v + c).collect();
        let ps = welch(&shifted, 1.0, &cfg).unwrap();
        let scaled: Vec<f64> = x.iter().map(|v| g * v).collect();
        let pg = welch(&scaled, 1.0, &cfg).unwrap();
        let m = scale_of(&p.values);
        for k in 0..p.values.len() {
            prop_assert!((ps.values[k] - p.values[k]).abs() <= 1e-9 * m * (1.0 + c.abs()));
            prop_assert!((pg.values[k] - g * g * p.values[k]).abs() <= 1e-12 * g * g * m);
        }
    }
}
