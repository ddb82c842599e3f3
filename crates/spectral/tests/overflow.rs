//! Every output of every function is checked in the library: finite samples
//! whose squares overflow (near ±1e308) end in `Error::Overflow` naming the
//! output, never in an inf or NaN spectrum (one check, `check_output`, as the
//! envelope, road, ring-model, fatigue and comfort crates do).

use envsim_spectral::{
    Average, Error, PeriodogramConfig, Welch, WelchConfig, band_rms, coherence, csd, frf_h1,
    periodogram, third_octave_bands, welch,
};

fn big(n: usize) -> Vec<f64> {
    (0..n).map(|i| 1e300 * (0.37 * i as f64).sin()).collect()
}

fn overflow<T: std::fmt::Debug>(r: Result<T, Error>, what: &str) {
    match r {
        Err(Error::Overflow { what: w, value, .. }) => {
            assert_eq!(w, what);
            assert!(!value.is_finite());
        }
        other => panic!("{what}: expected Overflow, got {other:?}"),
    }
}

#[test]
fn huge_samples_overflow_in_every_output() {
    let x = big(1024);
    let y: Vec<f64> = x.iter().map(|v| 0.5 * v).collect();
    for average in [Average::Mean, Average::Median] {
        let cfg = WelchConfig {
            nperseg: 128,
            average,
            ..Default::default()
        };
        overflow(welch(&x, 100.0, &cfg), "psd");
        overflow(csd(&x, &y, 100.0, &cfg), "pxy");
        let w = Welch::new(100.0, &cfg).unwrap();
        if average == Average::Mean {
            overflow(w.psd_par(&x), "psd");
            let mut s = w.stream();
            s.extend(&x).unwrap();
            overflow(s.finish(), "psd");
        }
    }
    let cfg = WelchConfig {
        nperseg: 128,
        ..Default::default()
    };
    // H1 and coherence are ratios: their sums overflow first.
    overflow(frf_h1(&x, &y, 100.0, &cfg), "h1");
    assert!(matches!(
        coherence(&x, &y, 100.0, &cfg),
        Err(Error::Overflow { .. })
    ));
    overflow(periodogram(&x, 100.0, &PeriodogramConfig::default()), "psd");
}

#[test]
fn band_integrals_that_overflow_are_refused() {
    let f: Vec<f64> = (0..=1000).map(|k| k as f64).collect();
    let p = vec![1.7e308; f.len()];
    overflow(band_rms(&f, &p, 1.0, 900.0), "band_rms");
    overflow(third_octave_bands(&f, &p), "mean_square");
}

#[test]
fn ordinary_signals_pass_unchanged() {
    let x: Vec<f64> = (0..4096).map(|i| (0.37 * i as f64).sin()).collect();
    let cfg = WelchConfig {
        nperseg: 256,
        ..Default::default()
    };
    let p = welch(&x, 100.0, &cfg).unwrap();
    assert!(p.values.iter().all(|v| v.is_finite() && *v >= 0.0));
    let c = coherence(&x, &x, 100.0, &cfg).unwrap();
    assert!(c.values.iter().all(|v| (0.0..=1.0 + 1e-12).contains(v)));
}
