//! Two coherent tracks: the estimated coherence of a generated pair matches
//! the isotropic model within its statistical error.

use envsim_road::tracks::{coherence, generate_tracks};
use envsim_road::{Iso8608Params, IsoClass};
use realfft::RealFftPlanner;

#[test]
fn coherence_w2_is_x_k1() {
    // ρ = x K1(x) for w = 2; K1 from A&S 9.6.11:
    // K1(x) = 1/x + ln(x/2) I1(x) − (x/4) Σ [ψ(k+1) + ψ(k+2)] (x²/4)^k / (k!(k+1)!)
    for &x in &[0.05, 0.3, 1.0, 2.0, 4.0] {
        let mut i1 = 0.0;
        let mut s = 0.0;
        let mut t = 1.0; // (x²/4)^k / (k!(k+1)!)
        let euler = 0.577_215_664_901_532_9;
        let mut psi1 = -euler; // ψ(k+1)
        for k in 0..80 {
            let psi2 = psi1 + 1.0 / (k as f64 + 1.0); // ψ(k+2)
            i1 += (x / 2.0) * t;
            s += (psi1 + psi2) * t;
            psi1 = psi2;
            t *= x * x / 4.0 / ((k as f64 + 1.0) * (k as f64 + 2.0));
        }
        let k1 = 1.0 / x + (x / 2.0).ln() * i1 - x / 4.0 * s;
        let n = x / (2.0 * std::f64::consts::PI * 1.5);
        let got = coherence(n, 1.5, 2.0);
        assert!((got - x * k1).abs() < 1e-10, "x = {x}: {got} vs {}", x * k1);
    }
}

#[test]
fn estimated_coherence_matches_the_model() {
    let b = 1.5;
    let p = Iso8608Params::class(IsoClass::D, 4000.0, 0.05, 11);
    let (l, r) = generate_tracks(&p, b).unwrap();
    let n = l.z.len() - 1; // one period
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(n);
    let (mut a, mut c) = (l.z[..n].to_vec(), r.z[..n].to_vec());
    let mut xa = fft.make_output_vec();
    let mut xc = fft.make_output_vec();
    fft.process(&mut a, &mut xa).unwrap();
    fft.process(&mut c, &mut xc).unwrap();
    let dn = 1.0 / (n as f64 * p.dx);
    // Bands of 200 harmonics from n = 0.02 to 2 cycles/m.
    let band = 200;
    let mut checked = 0;
    let mut k0 = (0.02 / dn) as usize;
    while (k0 + band) as f64 * dn < 2.0 {
        let (mut sab, mut saa, mut scc) =
            (realfft::num_complex::Complex64::new(0.0, 0.0), 0.0, 0.0);
        let mut model = 0.0;
        for k in k0..k0 + band {
            sab += xa[k] * xc[k].conj();
            saa += xa[k].norm_sqr();
            scc += xc[k].norm_sqr();
            model += coherence(k as f64 * dn, b, 2.0).powi(2);
        }
        let est = sab.norm_sqr() / (saa * scc);
        let g2 = model / band as f64;
        // Standard error of a coherence estimate from K averages
        // (Bendat & Piersol): sqrt(2) (1 − γ²) |γ| / sqrt(K), with a floor
        // for the bias 1/K near γ² = 0.
        let se =
            (2.0f64).sqrt() * (1.0 - g2) * g2.sqrt() / (band as f64).sqrt() + 1.0 / band as f64;
        assert!(
            (est - g2).abs() < 5.0 * se,
            "band from n = {:.3}: estimated γ² {est:.4}, model {g2:.4}, 5σ {:.4}",
            k0 as f64 * dn,
            5.0 * se
        );
        checked += 1;
        k0 += band;
    }
    assert!(checked >= 30, "{checked} bands");
}

#[test]
fn right_track_has_the_iso_psd() {
    // Expected mean square of the right track = Σ Gd(n_k) dn (that of the left).
    let p = Iso8608Params::class(IsoClass::C, 2000.0, 0.05, 3);
    let (l, r) = generate_tracks(&p, 1.5).unwrap();
    let ms = |z: &[f64]| z[..z.len() - 1].iter().map(|v| v * v).sum::<f64>() / (z.len() - 1) as f64;
    let (ml, mr) = (ms(&l.z), ms(&r.z));
    // The right amplitudes are random (Rayleigh-like per harmonic around the
    // ISO amplitude): over ~20000 harmonics, dominated by the long waves, the
    // mean square agrees within 15 %.
    assert!((mr / ml - 1.0).abs() < 0.15, "{mr} vs {ml}");
}

#[test]
fn bad_inputs_are_named() {
    let p = Iso8608Params::class(IsoClass::C, 100.0, 0.01, 7);
    for b in [0.0, -1.0, f64::NAN] {
        let e = generate_tracks(&p, b).unwrap_err();
        assert!(e.to_string().contains("track_width"), "{e}");
    }
    let mut q = p.clone();
    q.waviness = 0.0;
    assert!(
        generate_tracks(&q, 1.5)
            .unwrap_err()
            .to_string()
            .contains("waviness")
    );
}
