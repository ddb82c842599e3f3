//! Median averaging of the segments' periodograms (`average="median"` of
//! `scipy.signal.welch` / `csd`).
//!
//! The median of `K` exponentially distributed periodogram values sits below
//! their mean; scipy divides by the bias of the sample median,
//!
//! ```text
//! b(K) = 1 + Σ_{i=1}^{⌊(K-1)/2⌋} ( 1/(2i+1) − 1/(2i) )
//! ```
//!
//! (1 for one or two segments, ln 2 as K grows). For a cross spectrum the real
//! and imaginary parts take their medians separately, as scipy does.

use realfft::num_complex::Complex64;

use super::{CrossSpectrum, Spectrum, Welch};
use crate::Error;

/// scipy's `_median_bias(n)`.
pub(crate) fn median_bias(n: usize) -> f64 {
    let mut b = 1.0;
    for i in 1..=n.saturating_sub(1) / 2 {
        let ii = 2.0 * i as f64;
        b += 1.0 / (ii + 1.0) - 1.0 / ii;
    }
    b
}

/// The median of `v` (the mean of the two middle values for an even count,
/// as `numpy.median`); `v` is reordered.
fn median(v: &mut [f64]) -> f64 {
    let n = v.len();
    v.sort_unstable_by(f64::total_cmp);
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

impl Welch {
    /// Per frequency, the median over `segments` (each `n_freqs` values of
    /// one segment), one-sided and scaled, divided by the median bias.
    pub(super) fn finish_median(&self, segments: &[Vec<f64>]) -> Spectrum {
        let nseg = segments.len();
        // `finish_scale(1)`: the factor of one segment (no division by K).
        let f = self.finish_scale(1);
        let bias = median_bias(nseg);
        let mut col = vec![0.0; nseg];
        let values = (0..self.n_freqs())
            .map(|k| {
                for (c, s) in col.iter_mut().zip(segments) {
                    *c = s[k] * f(k);
                }
                median(&mut col) / bias
            })
            .collect();
        Spectrum {
            freq: self.frequencies(),
            values,
            n_segments: nseg,
        }
    }

    /// CSD by the medians of the real and imaginary parts of the segments'
    /// `conj(X) Y`.
    pub(super) fn csd_median(&self, x: &[f64], y: &[f64]) -> Result<CrossSpectrum, Error> {
        if x.len() != y.len() {
            return Err(Error::LengthMismatch {
                x: x.len(),
                y: y.len(),
            });
        }
        let nseg = self.check(x, "x")?;
        self.check(y, "y")?;
        let nf = self.n_freqs();
        let mut ws = self.workspace();
        let step = self.step();
        let (mut re, mut im) = (Vec::with_capacity(nseg), Vec::with_capacity(nseg));
        for s in 0..nseg {
            let r = s * step..s * step + self.nperseg;
            self.transform(&x[r.clone()], &mut ws.input, &mut ws.x, &mut ws.scratch);
            self.transform(&y[r], &mut ws.input, &mut ws.y, &mut ws.scratch);
            let p: Vec<Complex64> = (0..nf).map(|k| ws.x[k].conj() * ws.y[k]).collect();
            re.push(p.iter().map(|c| c.re).collect::<Vec<f64>>());
            im.push(p.iter().map(|c| c.im).collect::<Vec<f64>>());
        }
        let (re, im) = (self.finish_median(&re), self.finish_median(&im));
        Ok(CrossSpectrum {
            freq: re.freq,
            values: re
                .values
                .iter()
                .zip(&im.values)
                .map(|(&a, &b)| Complex64::new(a, b))
                .collect(),
            n_segments: nseg,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bias_matches_scipy_values() {
        // scipy.signal._spectral_py._median_bias(n) for n = 1, 2, 3, 4, 5.
        assert_eq!(median_bias(1), 1.0);
        assert_eq!(median_bias(2), 1.0);
        assert!((median_bias(3) - (1.0 + 1.0 / 3.0 - 0.5)).abs() < 1e-15);
        assert!((median_bias(5) - (1.0 + 1.0 / 3.0 - 0.5 + 0.2 - 0.25)).abs() < 1e-15);
        assert!((median_bias(100_001) - std::f64::consts::LN_2).abs() < 1e-5);
    }

    #[test]
    fn median_of_odd_and_even() {
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}
