//! Linear interpolation of a measured profile onto a uniform grid.
//!
//! Measured roads often come with an irregular `x` (a GPS or odometer trace).
//! The models need a uniform spacing, so the profile is resampled onto the grid
//! `x_k = x_0 + k dx` (`k = 0, 1, …` while `x_k ≤ x_last`) by linear
//! interpolation between the two input points around each grid point — the same
//! values as `numpy.interp(x_k, x, z)`.
//!
//! Two forms give the same numbers bit for bit:
//! * [`Resampler`]: a stream, one input point at a time, for unbounded input
//!   (memory does not grow with the input);
//! * [`resample`]: whole arrays in, whole arrays out.
//!
//! # Bounds
//! The output can be far larger than the input (one gap of `1e308` m at 1 mm
//! would ask for more points than any machine holds). Every gap is therefore
//! checked before a single point is made: a gap that would give more than
//! [`MAX_POINTS_PER_GAP`] grid points is refused with an error naming both `x`
//! values, and [`resample`] refuses a whole output above [`crate::MAX_SAMPLES`].

use crate::Error;

/// The most grid points one gap between two input points may produce.
pub const MAX_POINTS_PER_GAP: u64 = 10_000_000;

/// A streaming resampler of profiles with `width` value columns.
///
/// ```
/// use envsim_road::resample::Resampler;
/// let mut r = Resampler::new(0.5, 1).unwrap();
/// let mut out = Vec::new();
/// for (x, z) in [(0.0, 0.0), (1.0, 1.0), (3.0, 5.0)] {
///     r.push(x, &[z], |x, v| out.push((x, v[0]))).unwrap();
/// }
/// assert_eq!(out.len(), 7);
/// assert_eq!(out[3], (1.5, 2.0));
/// ```
#[derive(Debug, Clone)]
pub struct Resampler {
    dx: f64,
    width: usize,
    x0: f64,
    k: u64,
    prev_x: Option<f64>,
    prev_v: Vec<f64>,
    scratch: Vec<f64>,
}

impl Resampler {
    /// A resampler onto spacing `dx` (finite, > 0) for `width` values per point.
    pub fn new(dx: f64, width: usize) -> Result<Resampler, Error> {
        if !(dx.is_finite() && dx > 0.0) {
            return Err(Error::InvalidParameter {
                name: "dx",
                value: dx,
                reason: "the resampling step must be finite and positive",
            });
        }
        Ok(Resampler {
            dx,
            width,
            x0: 0.0,
            k: 0,
            prev_x: None,
            prev_v: vec![0.0; width],
            scratch: vec![0.0; width],
        })
    }

    /// The resampling step.
    pub fn dx(&self) -> f64 {
        self.dx
    }

    /// The first grid point (the first input `x`), once a point was pushed.
    pub fn x0(&self) -> Option<f64> {
        self.prev_x.map(|_| self.x0)
    }

    /// Takes the next input point `(x, values)` and calls `emit(x_k, values_k)`
    /// for every grid point up to `x`. The first point is emitted as it is.
    ///
    /// Errors (nothing is emitted for the refused point): `x` not finite or not
    /// above the previous `x` ([`Error::NotIncreasing`]), a gap giving more than
    /// [`MAX_POINTS_PER_GAP`] points ([`Error::ResampleGap`]), a value count
    /// other than `width` ([`Error::InvalidParameter`]), a step between two
    /// values that overflows (`1.7e308 − (−1.7e308)`, [`Error::Overflow`]).
    pub fn push(
        &mut self,
        x: f64,
        values: &[f64],
        mut emit: impl FnMut(f64, &[f64]),
    ) -> Result<(), Error> {
        if values.len() != self.width {
            return Err(Error::InvalidParameter {
                name: "values",
                value: values.len() as f64,
                reason: "one value per column of the resampler is needed",
            });
        }
        let Some(px) = self.prev_x else {
            if !x.is_finite() {
                return Err(Error::NotIncreasing { prev: f64::NAN, x });
            }
            self.x0 = x;
            self.k = 1;
            emit(x, values);
            self.prev_x = Some(x);
            self.prev_v.copy_from_slice(values);
            return Ok(());
        };
        if !(x.is_finite() && x > px) {
            return Err(Error::NotIncreasing { prev: px, x });
        }
        // Grid points in (px, x]: k from self.k to floor((x - x0)/dx).
        let last = ((x - self.x0) / self.dx).floor();
        let count = last - self.k as f64 + 1.0;
        if count > MAX_POINTS_PER_GAP as f64 {
            return Err(Error::ResampleGap {
                from: px,
                to: x,
                dx: self.dx,
                points: count,
                limit: MAX_POINTS_PER_GAP,
                first: px == self.x0,
            });
        }
        // The crate's output check, before anything of this gap is emitted:
        // finite steps interpolate to finite values between their ends.
        self.scratch
            .iter_mut()
            .zip(&self.prev_v)
            .zip(values)
            .for_each(|((s, a), b)| *s = b - a);
        crate::check_output("z", &self.scratch)?;
        loop {
            let xg = self.x0 + self.k as f64 * self.dx;
            if xg > x {
                break;
            }
            let t = (xg - px) / (x - px);
            for ((s, a), b) in self.scratch.iter_mut().zip(&self.prev_v).zip(values) {
                *s = a + t * (b - a);
            }
            emit(xg, &self.scratch);
            self.k += 1;
        }
        self.prev_x = Some(x);
        self.prev_v.copy_from_slice(values);
        Ok(())
    }
}

/// Resamples `(x, z)` onto `x0 + k dx` up to the last `x` (the values of
/// `numpy.interp`). `x` must be finite and strictly increasing, `z` finite and
/// as long as `x`.
///
/// ```
/// let (x, z) = envsim_road::resample(&[0.0, 1.0, 3.0], &[0.0, 1.0, 5.0], 0.5).unwrap();
/// assert_eq!(x, [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]);
/// assert_eq!(z, [0.0, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0]);
/// ```
pub fn resample(x: &[f64], z: &[f64], dx: f64) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let mut r = Resampler::new(dx, 1)?;
    if x.len() != z.len() {
        return Err(Error::InvalidParameter {
            name: "z",
            value: z.len() as f64,
            reason: "x and z must have the same length",
        });
    }
    if x.is_empty() {
        return Ok((Vec::new(), Vec::new()));
    }
    if let Some((index, &value)) = z.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFinite { index, value });
    }
    let span = (x[x.len() - 1] - x[0]) / dx;
    if span.is_finite() && span + 1.0 > crate::MAX_SAMPLES as f64 {
        return Err(Error::TooManySamples {
            samples: span + 1.0,
            limit: crate::MAX_SAMPLES,
        });
    }
    let cap = if span.is_finite() && span >= 0.0 {
        span as usize + 1
    } else {
        0
    };
    let (mut xo, mut zo) = (Vec::with_capacity(cap), Vec::with_capacity(cap));
    for (&xi, &zi) in x.iter().zip(z) {
        r.push(xi, &[zi], |xg, v| {
            xo.push(xg);
            zo.push(v[0]);
        })?;
    }
    Ok((xo, zo))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_gap_is_refused_naming_both_x() {
        let mut r = Resampler::new(0.001, 1).unwrap();
        r.push(0.0, &[0.0], |_, _| {}).unwrap();
        let e = r
            .push(1e308, &[0.0], |_, _| panic!("no point"))
            .unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("from x = 0.0 to x = 1e308"), "{msg}");
    }

    #[test]
    fn not_increasing_and_whole_bound() {
        assert!(matches!(
            resample(&[0.0, 1.0, 1.0], &[0.0; 3], 0.1),
            Err(Error::NotIncreasing { .. })
        ));
        assert!(matches!(
            resample(&[0.0, 1e6], &[0.0; 2], 1e-6),
            Err(Error::TooManySamples { .. })
        ));
        assert!(Resampler::new(0.0, 1).is_err());
        assert!(resample(&[0.0, f64::NAN], &[0.0; 2], 0.1).is_err());
    }
}
