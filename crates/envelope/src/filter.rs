//! The validated batch filter [`Envelope`] and the post-processing shared with the stream.

use std::sync::Arc;

use crate::dilate::Dilator;
use crate::stream::Stream;
use crate::{Error, Filtered, Kernel, MAX_HALF_WIDTH, Model, kernel};

/// How the dilated road `h` becomes `(w, beta)`.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Post {
    /// `w = h`, `beta` the central difference of `h`.
    Central { dx: f64 },
    /// Two cams at `h(x +- s)`, `s = l_s / (2 dx) = m + f` samples.
    Tandem { m: usize, f: f64, l_s: f64 },
}

impl Post {
    /// Samples of `h` needed before (`back`) and after (`ahead`) sample i.
    pub(crate) fn reach(&self) -> (usize, usize) {
        match *self {
            Post::Central { .. } => (1, 1),
            Post::Tandem { m, f, .. } => {
                if f > 0.0 {
                    (m + 1, m + 1)
                } else {
                    (m, m)
                }
            }
        }
    }

    /// `(w, beta)` of sample `i`, given `h` up to index `last` (the profile
    /// end when `last` is the final sample; never touched beyond `last`).
    #[inline]
    pub(crate) fn combine(&self, i: usize, last: usize, h: impl Fn(usize) -> f64) -> (f64, f64) {
        match *self {
            Post::Central { dx } => {
                let w = h(i);
                let beta = if last == 0 {
                    0.0
                } else if i == 0 {
                    (h(1) - h(0)) / dx
                } else if i == last {
                    (h(last) - h(last - 1)) / dx
                } else {
                    (h(i + 1) - h(i - 1)) / (2.0 * dx)
                };
                (w, beta)
            }
            Post::Tandem { m, f, l_s } => {
                let (hp, hm) = if f > 0.0 {
                    let hp = if i + m >= last {
                        h(last)
                    } else {
                        let a = h(i + m);
                        a + f * (h(i + m + 1) - a)
                    };
                    let hm = if i <= m {
                        h(0)
                    } else {
                        let j = i - m - 1;
                        let a = h(j);
                        a + (1.0 - f) * (h(j + 1) - a)
                    };
                    (hp, hm)
                } else {
                    (h((i + m).min(last)), h(i.saturating_sub(m)))
                };
                ((hp + hm) * 0.5, (hp - hm) / l_s)
            }
        }
    }
}

impl Post {
    /// `(w, beta)` of samples `lo .. lo + beta.len()` of the profile whose
    /// dilated road is `h` (its ends are the profile's ends), exactly as
    /// [`Post::combine`] gives them: the samples away from the ends in one
    /// straight loop over slices (no per-sample end tests, vectorised), the
    /// few near the ends by `combine`. For [`Post::Central`], `w` is
    /// `h[lo..hi]`: written in the same pass when `w` has `beta`'s length, not
    /// written when it is empty (`h` already is `w`); for [`Post::Tandem`] it
    /// has `beta`'s length.
    ///
    /// Returns whether every `w` (for [`Post::Central`]: `h[lo..hi]`) and
    /// `beta` is finite, checked in the same pass.
    #[must_use]
    pub(crate) fn apply(&self, h: &[f64], lo: usize, w: &mut [f64], beta: &mut [f64]) -> bool {
        let last = h.len() - 1;
        let n = beta.len();
        let hi = lo + n;
        // Indices [a, b) of the profile have every sample they read inside.
        let (a, b) = match *self {
            Post::Central { .. } => (1, last),
            Post::Tandem { m, f, .. } => {
                if f > 0.0 {
                    (m + 1, last.saturating_sub(m))
                } else {
                    (m, (last + 1).saturating_sub(m))
                }
            }
        };
        let (a, b) = (a.clamp(lo, hi), b.clamp(lo, hi).max(a.clamp(lo, hi)));
        let edge = |i: usize, w: &mut [f64], beta: &mut [f64]| {
            let (wi, bi) = self.combine(i, last, |j| h[j]);
            if !w.is_empty() {
                w[i - lo] = wi;
            }
            beta[i - lo] = bi;
            wi.is_finite() & bi.is_finite()
        };
        let mut ok = true;
        for i in (lo..a).chain(b..hi) {
            ok &= edge(i, w, beta);
        }
        if a == b {
            return ok;
        }
        let beta_mid = &mut beta[a - lo..b - lo];
        match *self {
            Post::Central { dx } => {
                let two_dx = 2.0 * dx;
                let (left, right) = (&h[a - 1..b - 1], &h[a + 1..b + 1]);
                let mid = &h[a..b];
                if w.is_empty() {
                    for (((bo, l), r), m) in beta_mid.iter_mut().zip(left).zip(right).zip(mid) {
                        *bo = (r - l) / two_dx;
                        ok &= bo.is_finite() & m.is_finite();
                    }
                } else {
                    // One pass: the copy of `h` and the central difference.
                    let w_mid = &mut w[a - lo..b - lo];
                    for ((((wo, bo), l), r), m) in
                        w_mid.iter_mut().zip(beta_mid).zip(left).zip(right).zip(mid)
                    {
                        *wo = *m;
                        *bo = (r - l) / two_dx;
                        ok &= bo.is_finite() & m.is_finite();
                    }
                }
            }
            Post::Tandem { m, f, l_s } => {
                let w_mid = &mut w[a - lo..b - lo];
                if f > 0.0 {
                    let g = 1.0 - f;
                    let (p0, p1) = (&h[a + m..b + m], &h[a + m + 1..b + m + 1]);
                    let (m0, m1) = (&h[a - m - 1..b - m - 1], &h[a - m..b - m]);
                    let ahead = p0.iter().zip(p1).map(|(x, y)| x + f * (y - x));
                    let behind = m0.iter().zip(m1).map(|(x, y)| x + g * (y - x));
                    for (((wo, bo), hp), hm) in
                        w_mid.iter_mut().zip(beta_mid).zip(ahead).zip(behind)
                    {
                        *wo = (hp + hm) * 0.5;
                        *bo = (hp - hm) / l_s;
                        ok &= wo.is_finite() & bo.is_finite();
                    }
                } else {
                    let (ahead, behind) = (&h[a + m..b + m], &h[a - m..b - m]);
                    for (((wo, bo), hp), hm) in
                        w_mid.iter_mut().zip(beta_mid).zip(ahead).zip(behind)
                    {
                        *wo = (hp + hm) * 0.5;
                        *bo = (hp - hm) / l_s;
                        ok &= wo.is_finite() & bo.is_finite();
                    }
                }
            }
        }
        ok
    }
}

/// A validated envelope filter: a [`Model`] on a grid of spacing `dx` (m).
///
/// Build it once, then call [`Envelope::apply`] / [`Envelope::apply_into`] on
/// whole profiles or [`Envelope::stream`] for unbounded input. Cheap to clone
/// (the kernel table is shared).
#[derive(Clone, Debug)]
pub struct Envelope {
    pub(crate) model: Model,
    pub(crate) dx: f64,
    pub(crate) kernel: Option<Arc<Kernel>>,
    pub(crate) post: Post,
}

impl Envelope {
    /// Validates the parameters and samples the kernel.
    ///
    /// Errors: `dx`, `radius`, `a_e` or `b_e` not finite and positive;
    /// `c_e < 1`; `l_s < 0`; a window of more than [`MAX_HALF_WIDTH`] samples.
    ///
    /// ```
    /// use envsim_envelope::{Envelope, Error, Model, R0};
    /// let env = Envelope::new(Model::Rwf { radius: R0 }, 0.001)?;
    /// assert_eq!(env.half_width(), 313); // 627 taps
    /// assert!(matches!(
    ///     Envelope::new(Model::Rwf { radius: -1.0 }, 0.001),
    ///     Err(Error::InvalidParameter { name: "radius", .. })
    /// ));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn new(model: Model, dx: f64) -> Result<Envelope, Error> {
        kernel::check_positive("dx", dx)?;
        let (kernel, post) = match &model {
            Model::Scp => (None, Post::Central { dx }),
            Model::Rwf { radius } => (
                Some(Arc::new(Kernel::circle(*radius, dx)?)),
                Post::Central { dx },
            ),
            Model::Dec(cam) => {
                cam.validate()?;
                let k = Kernel::super_ellipse(cam.a_e, cam.b_e, cam.c_e, dx)?;
                let post = if cam.l_s == 0.0 {
                    Post::Central { dx }
                } else {
                    let s = cam.l_s / (2.0 * dx);
                    if !s.is_finite() || s > MAX_HALF_WIDTH as f64 {
                        return Err(Error::WindowTooLarge {
                            name: "l_s",
                            value: cam.l_s,
                            dx,
                            taps: s,
                            max: MAX_HALF_WIDTH,
                        });
                    }
                    let m = s.floor();
                    Post::Tandem {
                        m: m as usize,
                        f: s - m,
                        l_s: cam.l_s,
                    }
                };
                (Some(Arc::new(k)), post)
            }
        };
        Ok(Envelope {
            model,
            dx,
            kernel,
            post,
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Grid spacing (m).
    pub fn dx(&self) -> f64 {
        self.dx
    }

    /// The sampled kernel (`None` for SCP).
    pub fn kernel(&self) -> Option<&Kernel> {
        self.kernel.as_deref()
    }

    /// Kernel taps per side, W (0 for SCP).
    pub fn half_width(&self) -> usize {
        self.kernel.as_ref().map_or(0, |k| k.half_width())
    }

    /// Samples of look-ahead of the stream: after `n` pushes the outputs of
    /// samples `0..n - latency` are out. It is the kernel's half width plus
    /// what the slope needs (1 sample for SCP/RWF, the cam half shift rounded
    /// up for DEC).
    pub fn latency(&self) -> usize {
        self.half_width() + self.post.reach().1
    }

    /// Filters a whole profile. Errors: fewer than 2 samples, a non-finite
    /// height (the first one's index).
    ///
    /// ```
    /// use envsim_envelope::{Envelope, Error, Model};
    /// let env = Envelope::new(Model::Scp, 0.5)?;
    /// let out = env.apply(&[0.0, 1.0, 1.0])?;
    /// assert_eq!(out.w, [0.0, 1.0, 1.0]);
    /// assert_eq!(out.beta, [2.0, 1.0, 0.0]); // one-sided, central, one-sided
    /// assert!(matches!(env.apply(&[0.0, f64::NAN]), Err(Error::NonFinite { index: 1, .. })));
    /// assert_eq!(env.apply(&[1.0]), Err(Error::TooShort { len: 1, min: 2 }));
    /// # Ok::<(), Error>(())
    /// ```
    pub fn apply(&self, z: &[f64]) -> Result<Filtered, Error> {
        let mut w = vec![0.0; z.len()];
        let mut beta = vec![0.0; z.len()];
        self.apply_into(z, &mut w, &mut beta)?;
        Ok(Filtered { w, beta })
    }

    /// [`Envelope::apply`] on a profile it takes: for SCP the heights
    /// become `w` (`w = z`) without a copy; the numbers are the same.
    ///
    /// ```
    /// use envsim_envelope::{Envelope, Model};
    /// let env = Envelope::new(Model::Scp, 0.5)?;
    /// assert_eq!(env.apply_vec(vec![0.0, 1.0, 1.0])?, env.apply(&[0.0, 1.0, 1.0])?);
    /// # Ok::<(), envsim_envelope::Error>(())
    /// ```
    pub fn apply_vec(&self, z: Vec<f64>) -> Result<Filtered, Error> {
        if self.kernel.is_some() {
            return self.apply(&z);
        }
        check_len(&z)?;
        let mut beta = vec![0.0; z.len()];
        // The pass checks every `z` (it is `w`) as it goes: the scan for
        // the first non-finite height only runs when one is there.
        if !self.post.apply(&z, 0, &mut [], &mut beta) {
            check_input(&z)?;
            crate::error::check_output("w", &z)?;
            crate::error::check_output("beta", &beta)?;
        }
        Ok(Filtered { w: z, beta })
    }

    /// Filters a whole profile into caller buffers of the same length as `z`.
    ///
    /// ```
    /// use envsim_envelope::{CamParams, Envelope, Model};
    /// let env = Envelope::new(Model::Dec(CamParams::tno(4000.0)), 0.01)?;
    /// let z = [0.02; 100];
    /// let (mut w, mut beta) = ([0.0; 100], [0.0; 100]);
    /// env.apply_into(&z, &mut w, &mut beta)?;
    /// assert!(w.iter().all(|&v| v == 0.02) && beta.iter().all(|&b| b == 0.0));
    /// # Ok::<(), envsim_envelope::Error>(())
    /// ```
    pub fn apply_into(&self, z: &[f64], w: &mut [f64], beta: &mut [f64]) -> Result<(), Error> {
        // SCP checks the heights in its one pass (each is a `w`); the
        // kernels need them finite first (a NaN can lose in a maximum).
        let scp = self.kernel.is_none();
        if scp {
            check_len(z)?;
        } else {
            check_input(z)?;
        }
        if w.len() != z.len() {
            return Err(Error::LengthMismatch {
                what: "w",
                expected: z.len(),
                got: w.len(),
            });
        }
        if beta.len() != z.len() {
            return Err(Error::LengthMismatch {
                what: "beta",
                expected: z.len(),
                got: beta.len(),
            });
        }
        // The post-processing checks what it writes in the same pass; the
        // slow scans only run to name the first bad value.
        let ok = match (&self.post, &self.kernel) {
            // SCP: `w = z` and `beta` in one pass over `z`.
            (Post::Central { .. }, None) => self.post.apply(z, 0, w, beta),
            (Post::Central { .. }, Some(_)) => {
                self.dilate_into(z, w);
                self.post.apply(w, 0, &mut [], beta)
            }
            (Post::Tandem { .. }, _) => {
                let mut h = vec![0.0; z.len()];
                self.dilate_into(z, &mut h);
                self.post.apply(&h, 0, w, beta)
            }
        };
        if !ok {
            if scp {
                check_input(z)?;
            }
            crate::error::check_output("w", w)?;
            crate::error::check_output("beta", beta)?;
        }
        Ok(())
    }

    /// `h = z` dilated by the kernel (a copy for SCP).
    pub(crate) fn dilate_into(&self, z: &[f64], h: &mut [f64]) {
        match &self.kernel {
            None => h.copy_from_slice(z),
            Some(k) => crate::blocks::dilate(z, k, h),
        }
    }

    /// A streaming filter: push heights one at a time, get `(w, beta)` with a
    /// fixed latency of [`Envelope::latency`] samples, O(window) memory; the
    /// numbers are identical to [`Envelope::apply`].
    pub fn stream(&self) -> Stream {
        Stream::new(
            self.kernel.as_ref().map(|k| Dilator::new(k.clone())),
            self.post,
        )
    }
}

/// At least 2 samples ([`Error::TooShort`]).
fn check_len(z: &[f64]) -> Result<(), Error> {
    if z.len() < 2 {
        return Err(Error::TooShort {
            len: z.len(),
            min: 2,
        });
    }
    Ok(())
}

pub(crate) fn check_input(z: &[f64]) -> Result<(), Error> {
    check_len(z)?;
    if let Some((index, &value)) = z.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFinite { index, value });
    }
    Ok(())
}
