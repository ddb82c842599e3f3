//! ISO 8608 random road profiles: classes, the displacement PSD, synthesis.

use rand_chacha::ChaCha20Rng;
use rand_core::{Rng, SeedableRng};
use realfft::RealFftPlanner;
use realfft::num_complex::Complex64;
use serde::{Deserialize, Serialize};

use crate::{Error, Profile};

/// Reference spatial frequency `n0 = 0.1` cycles/m of ISO 8608.
pub const N0: f64 = 0.1;
/// Default lower band edge of the synthesis, cycles/m (wavelength 91 m).
pub const N_MIN_DEFAULT: f64 = 0.011;
/// Default upper band edge of the synthesis, cycles/m (wavelength 0.1 m).
pub const N_MAX_DEFAULT: f64 = 10.0;
/// Lower edge of the classification band, cycles/m (ISO 8608's 0.011).
pub const CLASSIFY_N_MIN: f64 = 0.011;
/// Upper edge of the classification band, cycles/m (ISO 8608's 2.83).
pub const CLASSIFY_N_MAX: f64 = 2.83;

/// An ISO 8608 road class, A (smoothest) to H.
///
/// Class `i` (A = 0) has the geometric-mean displacement PSD
/// `Gd(n0) = 16e-6 · 4^i` m³ and the range `[8e-6 · 4^i, 32e-6 · 4^i)`
/// (half to twice the mean): A 16 (below 32), B 64 (32–128), C 256, D 1024,
/// E 4096, F 16384, G 65536, H 262144 (from 131072, open above), in 1e-6 m³.
///
/// ```
/// use envsim_road::IsoClass;
/// assert_eq!(IsoClass::D.gd_n0(), 1024e-6);
/// assert_eq!(IsoClass::from_gd_n0(200e-6), IsoClass::C);
/// assert_eq!("b".parse::<IsoClass>().unwrap(), IsoClass::B);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[allow(missing_docs)]
pub enum IsoClass {
    A,
    B,
    C,
    D,
    E,
    F,
    G,
    H,
}

impl IsoClass {
    /// All classes, A to H.
    pub const ALL: [IsoClass; 8] = [
        IsoClass::A,
        IsoClass::B,
        IsoClass::C,
        IsoClass::D,
        IsoClass::E,
        IsoClass::F,
        IsoClass::G,
        IsoClass::H,
    ];

    /// Index 0 (A) to 7 (H).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The class letter.
    pub fn letter(self) -> char {
        (b'A' + self as u8) as char
    }

    /// Geometric mean `Gd(n0) = 16e-6 · 4^i` m³.
    pub fn gd_n0(self) -> f64 {
        16e-6 * 4f64.powi(self.index() as i32)
    }

    /// Lower class boundary in m³ (half the mean; 0 for A).
    pub fn lower_bound(self) -> f64 {
        if self == IsoClass::A {
            0.0
        } else {
            self.gd_n0() / 2.0
        }
    }

    /// Upper class boundary in m³ (twice the mean; +∞ for H).
    pub fn upper_bound(self) -> f64 {
        if self == IsoClass::H {
            f64::INFINITY
        } else {
            self.gd_n0() * 2.0
        }
    }

    /// The class whose range `[lower, upper)` holds `gd_n0` (m³).
    pub fn from_gd_n0(gd_n0: f64) -> IsoClass {
        IsoClass::ALL
            .into_iter()
            .find(|c| gd_n0 < c.upper_bound())
            .unwrap_or(IsoClass::H)
    }
}

impl std::fmt::Display for IsoClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.letter())
    }
}

impl std::str::FromStr for IsoClass {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self, Error> {
        let t = s.trim();
        let mut chars = t.chars();
        match (chars.next(), chars.next()) {
            (Some(c), None) if ('A'..='H').contains(&c.to_ascii_uppercase()) => {
                Ok(IsoClass::ALL[(c.to_ascii_uppercase() as u8 - b'A') as usize])
            }
            _ => Err(Error::UnknownClass {
                name: s.to_string(),
            }),
        }
    }
}

/// The roughness of an ISO 8608 road: a class, or any `Gd(n0)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Roughness {
    /// A class at its geometric mean.
    Class(IsoClass),
    /// `Gd(n0)` in m³.
    GdN0(f64),
}

impl Roughness {
    /// `Gd(n0)` in m³.
    pub fn gd_n0(self) -> f64 {
        match self {
            Roughness::Class(c) => c.gd_n0(),
            Roughness::GdN0(g) => g,
        }
    }
}

/// The ISO 8608 displacement PSD `Gd(n) = Gd(n0) (n/n0)^(−w)` in m³
/// (one-sided, `n` in cycles/m, `n0 = 0.1`).
///
/// ```
/// use envsim_road::iso8608::{gd, N0};
/// assert_eq!(gd(64e-6, 2.0, N0), 64e-6);
/// assert!((gd(64e-6, 2.0, 1.0) - 0.64e-6).abs() < 1e-18);
/// ```
pub fn gd(gd_n0: f64, waviness: f64, n: f64) -> f64 {
    gd_n0 * (n / N0).powf(-waviness)
}

/// The RMS height of an ISO road over `[n_min, n_max]`, `sqrt(∫ Gd(n) dn)`:
/// for `w = 2`, `sqrt(Gd(n0) n0² (1/n_min − 1/n_max))`; for other `w`,
/// `sqrt(Gd(n0) n0^w (n_max^(1−w) − n_min^(1−w)) / (1 − w))` (the log form at `w = 1`).
///
/// ```
/// use envsim_road::iso8608::analytic_rms;
/// let r = analytic_rms(1024e-6, 2.0, 0.011, 10.0);
/// assert!((r - (1024e-6_f64 * 0.01 * (1.0 / 0.011 - 0.1)).sqrt()).abs() < 1e-15);
/// ```
pub fn analytic_rms(gd_n0: f64, waviness: f64, n_min: f64, n_max: f64) -> f64 {
    let ms = if (waviness - 1.0).abs() < 1e-12 {
        gd_n0 * N0 * (n_max / n_min).ln()
    } else {
        gd_n0 * N0.powf(waviness) * (n_max.powf(1.0 - waviness) - n_min.powf(1.0 - waviness))
            / (1.0 - waviness)
    };
    ms.sqrt()
}

/// Parameters of an ISO 8608 road synthesis.
///
/// ```
/// use envsim_road::{Iso8608Params, IsoClass};
/// let p = Iso8608Params::class(IsoClass::D, 200.0, 0.005, 1);
/// assert_eq!(p.n_min, 0.011);
/// assert_eq!(p.waviness, 2.0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Iso8608Params {
    /// Class (at its geometric mean) or any `Gd(n0)` in m³.
    pub roughness: Roughness,
    /// Waviness `w` (ISO: 2).
    pub waviness: f64,
    /// Road length `L` in m (rounded to a whole number of `dx`).
    pub length: f64,
    /// Sample spacing in m.
    pub dx: f64,
    /// Seed of the ChaCha20 phase generator.
    pub seed: u64,
    /// Lowest spatial frequency in cycles/m (default 0.011).
    pub n_min: f64,
    /// Highest spatial frequency in cycles/m (default 10, capped below Nyquist).
    pub n_max: f64,
}

impl Iso8608Params {
    /// A class road with the ISO waviness 2 and the default band.
    pub fn class(class: IsoClass, length: f64, dx: f64, seed: u64) -> Self {
        Self {
            roughness: Roughness::Class(class),
            waviness: 2.0,
            length,
            dx,
            seed,
            n_min: N_MIN_DEFAULT,
            n_max: N_MAX_DEFAULT,
        }
    }

    pub(crate) fn validate(&self) -> Result<(usize, usize, usize), Error> {
        let pos = |name, v: f64, what| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::InvalidParameter {
                    name,
                    value: v,
                    reason: what,
                })
            }
        };
        pos(
            "gd_n0",
            self.roughness.gd_n0(),
            "Gd(n0) must be finite and positive",
        )?;
        pos("dx", self.dx, "the spacing must be finite and positive")?;
        pos(
            "length",
            self.length,
            "the length must be finite and positive",
        )?;
        pos("n_min", self.n_min, "n_min must be finite and positive")?;
        pos("n_max", self.n_max, "n_max must be finite and positive")?;
        if !(self.waviness.is_finite() && self.waviness >= 0.0) {
            return Err(Error::InvalidParameter {
                name: "waviness",
                value: self.waviness,
                reason: "the waviness must be finite and non-negative",
            });
        }
        let intervals = (self.length / self.dx).round();
        if !(2.0..=crate::MAX_SAMPLES as f64 - 1.0).contains(&intervals) {
            return Err(Error::InvalidParameter {
                name: "length",
                value: self.length,
                reason: "length/dx must be between 2 and 2^27 - 1 samples (about 1 GiB per array)",
            });
        }
        let n = intervals as usize;
        let l = n as f64 * self.dx;
        let dn = 1.0 / l;
        // Harmonic k has n_k = k/L; keep n_min <= n_k <= n_max, strictly below Nyquist.
        let k_nyq_excl = n.div_ceil(2); // k < n/2
        let k_lo = (self.n_min / dn * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let k_hi_f = (self.n_max / dn * (1.0 + 1e-12)).floor();
        let k_hi = (k_hi_f.min((k_nyq_excl - 1) as f64)) as usize;
        if self.n_min > self.n_max || k_lo > k_hi {
            return Err(Error::EmptyBand {
                n_min: self.n_min,
                n_max: self.n_max,
                dn,
                nyquist: 0.5 / self.dx,
            });
        }
        Ok((n, k_lo, k_hi))
    }
}

/// Draws the phase of harmonic `k`: uniform in `[0, 2π)` from 53 random bits.
pub(crate) fn phase(rng: &mut ChaCha20Rng) -> f64 {
    let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    2.0 * std::f64::consts::PI * u
}

/// Synthesises an ISO 8608 road from random-phase harmonics by one inverse real FFT.
///
/// With `N = round(L/dx)` intervals, `L' = N dx`, `dn = 1/L'` and `n_k = k dn`,
///
/// ```text
/// z(x_j) = Σ_k A_k cos(2π n_k x_j + φ_k),   A_k = sqrt(2 Gd(n_k) dn),   x_j = j dx
/// ```
///
/// over the harmonics with `n_min ≤ n_k ≤ n_max` and `n_k < 1/(2dx)` (Nyquist
/// excluded: there a cosine cannot carry its full power). The sum is one inverse
/// real FFT of length `N`. The phases `φ_k` are drawn for `k = 1, 2, …, k_max`
/// in order (below `n_min` too), from `ChaCha20Rng::seed_from_u64(seed)`, each
/// `2π · (next_u64 >> 11) / 2^53`; so the phases are bit-identical on every
/// platform, and changing the band keeps the phases of the harmonics that remain.
/// (The heights themselves go through `cos`/`sin` and the FFT's twiddles, so
/// across platforms they agree to rounding, ~1e-15 relative, not necessarily bit
/// for bit.)
///
/// The profile has `N + 1` samples `x = 0, dx, …, L'`; the sum is `L'`-periodic
/// and the last sample equals the first. Its mean square over one period is
/// exactly `Σ A_k²/2 = Σ Gd(n_k) dn` ≈ `analytic_rms²`, and its mean is 0.
///
/// ```
/// use envsim_road::{iso8608, Iso8608Params, IsoClass};
/// let road = iso8608::generate(&Iso8608Params::class(IsoClass::C, 100.0, 0.01, 7)).unwrap();
/// assert_eq!(road.z.len(), 10_001);
/// assert_eq!(road.z[0], road.z[10_000]);
/// ```
pub fn generate(p: &Iso8608Params) -> Result<Profile, Error> {
    let (n, k_lo, k_hi) = p.validate()?;
    let l = n as f64 * p.dx;
    let dn = 1.0 / l;
    let gd_n0 = p.roughness.gd_n0();
    let mut rng = ChaCha20Rng::seed_from_u64(p.seed);
    let mut planner = RealFftPlanner::<f64>::new();
    let c2r = planner.plan_fft_inverse(n);
    let mut spec = c2r.make_input_vec();
    // c2r computes x_j = Σ_{k=0}^{n-1} X_k e^{2πi jk/n} with Hermitian symmetry,
    // i.e. X_0 + 2 Re Σ_{k≥1} X_k e^{...}: so X_k = A_k/2 e^{iφ_k}.
    for (k, s) in spec.iter_mut().enumerate().take(k_hi + 1).skip(1) {
        let phi = phase(&mut rng);
        if k >= k_lo {
            let a = (2.0 * gd(gd_n0, p.waviness, k as f64 * dn) * dn).sqrt();
            *s = Complex64::from_polar(0.5 * a, phi);
        }
    }
    // Room for the closing sample, so that the push below does not reallocate.
    let mut z = Vec::with_capacity(n + 1);
    z.resize(n, 0.0);
    let mut scratch = c2r.make_scratch_vec();
    c2r.process_with_scratch(&mut spec, &mut z, &mut scratch)
        .expect("DC and Nyquist bins are real, sizes come from the plan");
    z.push(z[0]);
    crate::check_output("z", &z)?;
    Ok(Profile {
        x0: 0.0,
        dx: p.dx,
        z,
    })
}

/// Peak heap bytes of [`generate`] per profile sample: the half spectrum
/// (16 bytes per two samples), the heights (8), the FFT's scratch and twiddle
/// tables (about 12 more), rounded up; measured with `/usr/bin/time -v envsim
/// road iso8608 --class C --length 50000 --dx 0.001` (see the docs).
pub const BYTES_PER_SAMPLE: u64 = 32;

/// Memory [`generate`] needs for these parameters, in bytes: the synthesis
/// is one inverse FFT over the whole road, so it is O(N) in the number of
/// samples `N = round(length/dx) + 1` ([`BYTES_PER_SAMPLE`] each), plus a
/// fixed 16 MiB of working margin. Errors as [`generate`].
///
/// ```
/// use envsim_road::{iso8608, Iso8608Params, IsoClass};
/// let p = Iso8608Params::class(IsoClass::C, 50_000.0, 0.001, 1);
/// let bytes = iso8608::bytes_needed(&p).unwrap();
/// assert_eq!(bytes, 32 * 50_000_001 + (16 << 20)); // about 1.6 GB
/// ```
pub fn bytes_needed(p: &Iso8608Params) -> Result<u64, Error> {
    let (n, _, _) = p.validate()?;
    Ok(BYTES_PER_SAMPLE * (n as u64 + 1) + (16 << 20))
}

/// The harmonics of a synthesis without the FFT: `(n_k, A_k, φ_k)` for every
/// in-band harmonic, in increasing `k` (for checks and for evaluating the road
/// off the grid).
pub fn harmonics(p: &Iso8608Params) -> Result<Vec<(f64, f64, f64)>, Error> {
    let (n, k_lo, k_hi) = p.validate()?;
    let dn = 1.0 / (n as f64 * p.dx);
    let gd_n0 = p.roughness.gd_n0();
    let mut rng = ChaCha20Rng::seed_from_u64(p.seed);
    let mut out = Vec::with_capacity(k_hi + 1 - k_lo);
    for k in 1..=k_hi {
        let phi = phase(&mut rng);
        if k >= k_lo {
            let nk = k as f64 * dn;
            out.push((nk, (2.0 * gd(gd_n0, p.waviness, nk) * dn).sqrt(), phi));
        }
    }
    Ok(out)
}
