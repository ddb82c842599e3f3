//! Two parallel ISO 8608 tracks (left and right wheel paths) with the
//! coherence of an isotropic road.
//!
//! ISO 8608 gives the PSD of one track only. For an **isotropic** road (a
//! surface whose 2-D PSD depends on the wavenumber's magnitude alone) whose
//! single-track PSD is `Gd(n) ∝ n^-w`, the 2-D PSD is `∝ |κ|^-(w+1)` and
//! integrating it across the lateral wavenumber gives the cross-spectral
//! density of two tracks a distance `B` apart as `ρ(n) Gd(n)` with the real
//! coherence function (Dodds & Robson 1973, J. Sound Vib. 31(2) 175–183;
//! Sussman 1974; Kropáč & Múčka 2007, Int. J. Vehicle Design 43)
//!
//! ```text
//! ρ(n) = 2^(1-ν) / Γ(ν) · x^ν K_ν(x),   x = 2π n B,   ν = w/2
//! ```
//!
//! (`K_ν` the modified Bessel function of the second kind): for `w = 2`,
//! `ρ = x K_1(x)`; for `w = 1`, `ρ = e^-x`; for `w = 3`, `ρ = e^-x (1 + x)`.
//! The magnitude-squared coherence is `γ²(n) = ρ(n)²`.
//!
//! Synthesis ([`generate_tracks`]): the left track is [`crate::iso8608::generate`]
//! with the same parameters (bit for bit); the right track takes, per
//! harmonic, `A_k [ρ_k cos(2π n_k x + φ_k) + √(1 − ρ_k²) cos(2π n_k x + ψ_k)]`
//! with `ψ_k` a second independent phase set (the same ChaCha20 seed, stream 1),
//! so that its expected PSD is `Gd(n)` and the expected cross-spectrum `ρ Gd`.

use rand_chacha::ChaCha20Rng;
use rand_core::SeedableRng;
use realfft::RealFftPlanner;
use realfft::num_complex::Complex64;

use crate::iso8608::{Iso8608Params, gd, phase};
use crate::{Error, Profile};

/// The real coherence `ρ(n)` of two tracks `track_width` (m) apart on an
/// isotropic road of waviness `w` (> 0) at the spatial frequency `n`
/// (cycles/m) (see the module docs). `ρ(0) = 1`, and `ρ → 0` as `n B → ∞`.
///
/// ```
/// use envsim_road::tracks::coherence;
/// let x = 2.0 * std::f64::consts::PI * 0.5 * 1.5;
/// assert!((coherence(0.5, 1.5, 1.0) - (-x).exp()).abs() < 1e-12);
/// assert!((coherence(0.5, 1.5, 3.0) - (-x).exp() * (1.0 + x)).abs() < 1e-12);
/// assert_eq!(coherence(0.0, 1.5, 2.0), 1.0);
/// ```
pub fn coherence(n: f64, track_width: f64, waviness: f64) -> f64 {
    let x = 2.0 * std::f64::consts::PI * n.abs() * track_width.abs();
    if x == 0.0 {
        return 1.0;
    }
    let nu = 0.5 * waviness;
    // x^ν K_ν(x) = x^ν ∫_0^∞ e^(-x cosh t) cosh(ν t) dt; the integrand
    // decays as a double exponential and is analytic in the strip
    // |Im t| < π/2, so the trapezoidal rule on a step h = 1/8 is exact to
    // rounding (its error falls like e^(-π²/h) ≈ 1e-34).
    let h: f64 = 1.0 / 8.0;
    let mut sum = 0.5 * (-x).exp();
    let mut t = h;
    loop {
        let e = -x * t.cosh() + nu * t;
        if e < -745.0 && t > 1.0 {
            break;
        }
        sum += (-x * t.cosh()).exp() * (nu * t).cosh();
        t += h;
    }
    let k = sum * h;
    // Normalised by the limit x → 0 of x^ν K_ν(x), Γ(ν) 2^(ν-1).
    let rho = (nu * x.ln() + k.ln() - ln_gamma(nu) - (nu - 1.0) * std::f64::consts::LN_2).exp();
    rho.clamp(0.0, 1.0)
}

/// `ln Γ(x)` for `x > 0` (Lanczos, g = 7, 9 terms; relative error ~1e-15).
fn ln_gamma(x: f64) -> f64 {
    const G: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection: Γ(x) Γ(1 − x) = π / sin(πx).
        let pi = std::f64::consts::PI;
        return (pi / (pi * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = G[0];
    let t = x + 7.5;
    for (i, g) in G.iter().enumerate().skip(1) {
        a += g / (x + i as f64);
    }
    0.5 * (2.0 * std::f64::consts::PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// The left and right tracks, `track_width` (m) apart, of an isotropic ISO
/// 8608 road (see the module docs): the left one is
/// [`crate::iso8608::generate`]`(p)`. The waviness must be > 0 (at `w = 0`
/// the tracks are uncorrelated white noise) and the track width finite and
/// > 0.
///
/// ```
/// use envsim_road::{iso8608, tracks, Iso8608Params, IsoClass};
/// let p = Iso8608Params::class(IsoClass::C, 100.0, 0.01, 7);
/// let (l, r) = tracks::generate_tracks(&p, 1.5).unwrap();
/// assert_eq!(l, iso8608::generate(&p).unwrap());
/// assert_eq!(r.z.len(), l.z.len());
/// assert_ne!(r.z, l.z);
/// ```
pub fn generate_tracks(p: &Iso8608Params, track_width: f64) -> Result<(Profile, Profile), Error> {
    if !(track_width.is_finite() && track_width > 0.0) {
        return Err(Error::InvalidParameter {
            name: "track_width",
            value: track_width,
            reason: "the track width must be finite and positive",
        });
    }
    let (n, k_lo, k_hi) = p.validate()?;
    if p.waviness <= 0.0 {
        return Err(Error::InvalidParameter {
            name: "waviness",
            value: p.waviness,
            reason: "two coherent tracks need a waviness > 0 (the isotropic coherence of w = 0 is 0)",
        });
    }
    let left = crate::iso8608::generate(p)?;
    let l = n as f64 * p.dx;
    let dn = 1.0 / l;
    let gd_n0 = p.roughness.gd_n0();
    let mut rng = ChaCha20Rng::seed_from_u64(p.seed);
    let mut rng2 = ChaCha20Rng::seed_from_u64(p.seed);
    rng2.set_stream(1);
    let mut planner = RealFftPlanner::<f64>::new();
    let c2r = planner.plan_fft_inverse(n);
    let mut spec = c2r.make_input_vec();
    for (k, s) in spec.iter_mut().enumerate().take(k_hi + 1).skip(1) {
        let phi = phase(&mut rng);
        let psi = phase(&mut rng2);
        if k >= k_lo {
            let nk = k as f64 * dn;
            let a = (2.0 * gd(gd_n0, p.waviness, nk) * dn).sqrt();
            let rho = coherence(nk, track_width, p.waviness);
            let c = Complex64::from_polar(rho, phi)
                + Complex64::from_polar((1.0 - rho * rho).max(0.0).sqrt(), psi);
            *s = 0.5 * a * c;
        }
    }
    let mut z = Vec::with_capacity(n + 1);
    z.resize(n, 0.0);
    let mut scratch = c2r.make_scratch_vec();
    c2r.process_with_scratch(&mut spec, &mut z, &mut scratch)
        .expect("DC and Nyquist bins are real, sizes come from the plan");
    z.push(z[0]);
    crate::check_output("z", &z)?;
    Ok((
        left,
        Profile {
            x0: 0.0,
            dx: p.dx,
            z,
        },
    ))
}
