//! The digital realisation of a weighting: second-order sections for a sampling rate.
//!
//! # How
//!
//! * Every **analog section** keeps its poles exactly (`z = e^{p_i/fs}`,
//!   the matched-pole mapping; a section whose natural frequency is above
//!   `fs/4` takes the bilinear poles pre-warped at `fs/10` instead, which
//!   cannot alias) and gets a fourth-order numerator fitted by
//!   weighted linear least squares to the analog section's complex response,
//!   relative error, on 400 logarithmically spaced frequencies from the lower
//!   edge of the weighting's lowest one-third octave to `fs/10`. The
//!   numerator's four zeros are split into two real quadratics, so each analog
//!   section becomes two digital sections: one with the matched poles, one
//!   FIR. The band-limiting high-pass keeps its double zero at DC exactly
//!   (numerator `(1 - z⁻¹)²` times a fitted quadratic): a weighted constant is
//!   exactly zero. A plain biquad cannot do it: the acceleration–velocity transition
//!   falls as `1/f` above `f4`, and any second-order digital section
//!   approximating `1/f` has the trapezoidal integrator's magnitude error
//!   `θ²/12` (3.3 % at `fs/10`); the two extra zeros remove it.
//! * The fit is linear (no iteration, no starting guess) and the poles are
//!   the analog ones mapped exactly, so the design is stable for every `fs`.
//!   Each design is checked on 2 000 frequencies over the same range before it
//!   is returned ([`Error::DesignInaccurate`] otherwise; never seen).
//!
//! The sections are scipy's `sos` layout (`[b0, b1, b2, 1, a1, a2]`, transposed
//! direct form II, state `zi` of two values per section), so
//! `scipy.signal.sosfilt(sos, x)` computes exactly what [`crate::Filter`] does.

use crate::error::{Error, Result};
use crate::weighting::{AnalogSection, Weighting};
use nalgebra::{Complex, DMatrix, DVector, Matrix4};
use std::f64::consts::PI;

/// Magnitude tolerance of the digital realisation against the analog definition.
pub const MAGNITUDE_TOLERANCE: f64 = 0.005;
/// Phase tolerance of the digital realisation, degrees.
pub const PHASE_TOLERANCE_DEG: f64 = 1.0;

/// Points of the least-squares grid.
const FIT_POINTS: usize = 400;
/// Points of the self-check grid.
const CHECK_POINTS: usize = 2000;

/// One second-order section, scipy layout `[b0, b1, b2, 1, a1, a2]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// Numerator `b0 + b1 z⁻¹ + b2 z⁻²`.
    pub b: [f64; 3],
    /// Denominator `1 + a1 z⁻¹ + a2 z⁻²` (`a[0] = 1`).
    pub a: [f64; 3],
}

impl Section {
    /// The scipy row `[b0, b1, b2, a0, a1, a2]`.
    pub fn to_sos_row(&self) -> [f64; 6] {
        [
            self.b[0], self.b[1], self.b[2], self.a[0], self.a[1], self.a[2],
        ]
    }

    /// Response at `z⁻¹ = e^{-jθ}`.
    pub fn response(&self, theta: f64) -> Complex<f64> {
        let x = Complex::from_polar(1.0, -theta);
        let n = (Complex::new(self.b[2], 0.0) * x + self.b[1]) * x + self.b[0];
        let d = (Complex::new(self.a[2], 0.0) * x + self.a[1]) * x + self.a[0];
        n / d
    }
}

/// Log-spaced frequencies from `lo` to `hi`, `n ≥ 2` points.
pub(crate) fn log_grid(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    let (l, h) = (lo.ln(), hi.ln());
    (0..n).map(move |i| (l + (h - l) * i as f64 / (n - 1) as f64).exp())
}

/// Bilinear transform of an analog section, pre-warped at `fp` Hz.
fn bilinear(s: &AnalogSection, fs: f64, fp: f64) -> Section {
    let wp = 2.0 * PI * fp;
    let c = wp / (wp / (2.0 * fs)).tan();
    let map = |p: [f64; 3]| {
        let [p2, p1, p0] = p;
        [
            p2 * c * c + p1 * c + p0,
            2.0 * (p0 - p2 * c * c),
            p2 * c * c - p1 * c + p0,
        ]
    };
    let (b, a) = (map(s.num), map(s.den));
    Section {
        b: b.map(|v| v / a[0]),
        a: a.map(|v| v / a[0]),
    }
}

/// The matched-pole denominator `1 + a1 z⁻¹ + a2 z⁻²` of a monic analog denominator.
fn matched_poles(den: [f64; 3], fs: f64) -> [f64; 3] {
    let [d2, d1, d0] = den;
    let (b, c) = (d1 / d2, d0 / d2);
    let disc = b * b - 4.0 * c;
    if disc < 0.0 {
        let z = Complex::new(-b / 2.0, (-disc).sqrt() / 2.0)
            .scale(1.0 / fs)
            .exp();
        [1.0, -2.0 * z.re, z.norm_sqr()]
    } else {
        let r = disc.sqrt();
        let (z1, z2) = (((-b + r) / 2.0 / fs).exp(), ((-b - r) / 2.0 / fs).exp());
        [1.0, -(z1 + z2), z1 * z2]
    }
}

/// Real roots pairs of `c0 z⁴ + c1 z³ + c2 z² + c3 z + c4`, as two monic
/// quadratics in `z⁻¹`: `(1 + q1 z⁻¹ + q2 z⁻²)`.
fn split_quartic(c: &[f64; 5]) -> Option<[[f64; 3]; 2]> {
    let m = Matrix4::new(
        -c[1] / c[0],
        -c[2] / c[0],
        -c[3] / c[0],
        -c[4] / c[0],
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
        0.0,
        0.0,
        0.0,
        0.0,
        1.0,
        0.0,
    );
    let poly = |z: Complex<f64>| (((z * c[0] + c[1]) * z + c[2]) * z + c[3]) * z + c[4];
    let dpoly = |z: Complex<f64>| ((z * (4.0 * c[0]) + 3.0 * c[1]) * z + 2.0 * c[2]) * z + c[3];
    if !m.iter().all(|v| v.is_finite()) {
        return None;
    }
    // Bounded: the Schur iteration stops after MAX_ITER sweeps.
    let schur = nalgebra::Schur::try_new(m, f64::EPSILON, MAX_ITER)?;
    let mut roots: Vec<Complex<f64>> = schur
        .complex_eigenvalues()
        .iter()
        .map(|&z0| {
            // Two Newton steps polish the eigenvalue as a root.
            let mut z = z0;
            for _ in 0..2 {
                let d = dpoly(z);
                if d.norm() > 0.0 {
                    z -= poly(z) / d;
                }
            }
            z
        })
        .collect();
    // Complex roots in conjugate pairs (positive imaginary part first), then reals.
    roots.sort_by(|a, b| {
        b.im.abs()
            .total_cmp(&a.im.abs())
            .then(a.re.total_cmp(&b.re))
    });
    let quad = |r1: Complex<f64>, r2: Complex<f64>| {
        let (s, p) = (r1 + r2, r1 * r2);
        [1.0, -s.re, p.re]
    };
    let q = [quad(roots[0], roots[1]), quad(roots[2], roots[3])];
    q.iter().flatten().all(|v| v.is_finite()).then_some(q)
}

/// Iterations the SVD and the Schur decomposition may take (each converges
/// in a few dozen on a well-posed fit; a fit that does not is refused).
const MAX_ITER: usize = 1000;

/// The matched-pole section with a fitted fourth-order numerator, as two
/// sections. For the high-pass the numerator is `(1 - z⁻¹)² (c0 + c1 z⁻¹ + c2 z⁻²)`:
/// the double zero at DC stays exact and only the quadratic is fitted.
fn matched_fit(s: &AnalogSection, fs: f64, lo: f64, hi: f64) -> Option<[Section; 2]> {
    // Poles above fs/4 (a band-limiting corner near or past Nyquist at the
    // lowest rates) would alias if mapped by e^{p/fs}: the bilinear poles,
    // pre-warped at fs/10, stand in for them.
    let fn_ = (s.den[2] / s.den[0]).sqrt() / (2.0 * PI);
    let a = if fn_ < fs / 4.0 {
        matched_poles(s.den, fs)
    } else {
        bilinear(s, fs, hi).a
    };
    let unknowns = if s.high_pass { 3 } else { 5 };
    let mut m = DMatrix::<f64>::zeros(2 * FIT_POINTS, unknowns);
    let mut rhs = DVector::<f64>::zeros(2 * FIT_POINTS);
    for (i, f) in log_grid(lo, hi, FIT_POINTS).enumerate() {
        let theta = 2.0 * PI * f / fs;
        let h = s.response(Complex::new(0.0, 2.0 * PI * f));
        let x = Complex::from_polar(1.0, -theta);
        let den = (Complex::new(a[2], 0.0) * x + a[1]) * x + a[0];
        let target = h * den;
        let fixed = if s.high_pass {
            (1.0 - x) * (1.0 - x)
        } else {
            Complex::new(1.0, 0.0)
        };
        let wgt = 1.0 / target.norm();
        let mut xk = fixed;
        for k in 0..unknowns {
            m[(2 * i, k)] = xk.re * wgt;
            m[(2 * i + 1, k)] = xk.im * wgt;
            xk *= x;
        }
        rhs[2 * i] = target.re * wgt;
        rhs[2 * i + 1] = target.im * wgt;
    }
    if !(m.iter().chain(rhs.iter()).all(|v| v.is_finite())) {
        return None;
    }
    let c = m
        .try_svd(true, true, f64::EPSILON, MAX_ITER)?
        .solve(&rhs, 1e-14)
        .ok()?;
    if !c.iter().all(|v| v.is_finite()) {
        return None;
    }
    Some(if s.high_pass {
        [
            Section {
                b: [c[0], -2.0 * c[0], c[0]],
                a,
            },
            Section {
                b: [1.0, c[1] / c[0], c[2] / c[0]],
                a: [1.0, 0.0, 0.0],
            },
        ]
    } else {
        let c = [c[0], c[1], c[2], c[3], c[4]];
        let [q1, q2] = split_quartic(&c)?;
        [
            Section {
                b: q1.map(|v| v * c[0]),
                a,
            },
            Section {
                b: q2,
                a: [1.0, 0.0, 0.0],
            },
        ]
    })
}

/// Highest sampling rate a weighting is realised at, Hz.
pub const MAX_FS: f64 = 1e7;

/// The sections realising `weighting` at `fs`, gain folded into the first.
pub(crate) fn design(weighting: Weighting, fs: f64) -> Result<Vec<Section>> {
    design_stages(weighting, fs, false)
}

/// The sections realising `weighting` at `fs` (`band_only`: its band-limiting
/// stages `H_h·H_l` alone, gain 1), gain folded into the first.
pub(crate) fn design_stages(
    weighting: Weighting,
    fs: f64,
    band_only: bool,
) -> Result<Vec<Section>> {
    if !(fs.is_finite() && fs > 0.0) {
        return Err(Error::InvalidParameter {
            name: "fs",
            value: fs,
            reason: "must be finite and > 0",
        });
    }
    let min_fs = weighting.min_fs();
    if fs < min_fs {
        return Err(Error::SampleRateTooLow {
            weighting: weighting.name(),
            fs,
            band: 10f64.powf(weighting.band_numbers().1 as f64 / 10.0),
            min_fs,
        });
    }
    if fs > MAX_FS {
        return Err(Error::InvalidParameter {
            name: "fs",
            value: fs,
            reason: "must be at most 1e7 Hz (MAX_FS: the weightings end at a few hundred Hz, and \
                     their sections lose their accuracy at far higher rates)",
        });
    }
    let (lo, hi) = (weighting.band_low_edge(), fs / 10.0);
    let mut out = Vec::new();
    let mut stages = weighting.sections();
    if band_only {
        stages.truncate(2);
    }
    for s in stages {
        match matched_fit(&s, fs, lo, hi) {
            Some(pair) => out.extend(pair),
            None => {
                return Err(Error::DesignInaccurate {
                    weighting: weighting.name(),
                    fs,
                    magnitude_percent: f64::INFINITY,
                    phase_deg: f64::INFINITY,
                });
            }
        }
    }
    let (mag, phase) = if band_only {
        deviation_from(
            |f| weighting.band_limiting_response(f),
            fs,
            &out,
            lo,
            hi,
            CHECK_POINTS,
        )
    } else {
        let k = weighting.params().k;
        out[0].b = out[0].b.map(|v| v * k);
        deviation(weighting, fs, &out, lo, hi, CHECK_POINTS)
    };
    if mag > MAGNITUDE_TOLERANCE || phase > PHASE_TOLERANCE_DEG {
        return Err(Error::DesignInaccurate {
            weighting: weighting.name(),
            fs,
            magnitude_percent: 100.0 * mag,
            phase_deg: phase,
        });
    }
    Ok(out)
}

/// Worst relative magnitude deviation and worst phase deviation (degrees) of
/// `sections` from the analog weighting on `n` log-spaced frequencies in `[lo, hi]`.
pub fn deviation(
    weighting: Weighting,
    fs: f64,
    sections: &[Section],
    lo: f64,
    hi: f64,
    n: usize,
) -> (f64, f64) {
    deviation_from(|f| weighting.response(f), fs, sections, lo, hi, n)
}

/// [`deviation`] from any analog response `target(f)`.
fn deviation_from(
    target: impl Fn(f64) -> Complex<f64>,
    fs: f64,
    sections: &[Section],
    lo: f64,
    hi: f64,
    n: usize,
) -> (f64, f64) {
    let mut worst = (0.0f64, 0.0f64);
    for f in log_grid(lo, hi, n) {
        let theta = 2.0 * PI * f / fs;
        let d = sections
            .iter()
            .fold(Complex::new(1.0, 0.0), |h, s| h * s.response(theta));
        let r = d / target(f);
        worst.0 = worst.0.max((r.norm() - 1.0).abs());
        worst.1 = worst.1.max(r.arg().to_degrees().abs());
    }
    worst
}
