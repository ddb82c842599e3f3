//! A weighting filter with carried state: streaming equals whole-array.

use crate::design::{Section, design, design_stages};
use crate::error::Result;
use crate::pipe::{self, DEPTH, IDENTITY, Lanes};
use crate::weighting::Weighting;
use nalgebra::Complex;
use std::f64::consts::PI;

/// The digital realisation of a [`Weighting`] at a sampling rate, with its
/// state (scipy's `zi`, two values per section) carried from one call to the next.
///
/// ```
/// use envsim_comfort::{Filter, Weighting};
/// let mut whole = Filter::new(Weighting::Wk, 256.0).unwrap();
/// let mut parts = whole.clone();
/// let x: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.3).sin()).collect();
/// let y = whole.apply(&x);
/// let mut z = parts.apply(&x[..333]);
/// z.extend(parts.apply(&x[333..]));
/// assert_eq!(y, z);
/// ```
#[derive(Debug, Clone)]
pub struct Filter {
    weighting: Weighting,
    fs: f64,
    sections: Vec<Section>,
    state: Vec<[f64; 2]>,
}

/// Samples per call of the pipeline in [`Filter::apply_in_place`].
const CHUNK: usize = 4096;

/// Four sections in series over `x`, in place, state in registers. An
/// identity section computes `1·v + 0` and `0·v − 0·y + 0`: `v` exactly.
#[inline(never)]
fn cascade4(c: &[Section; 4], z: &mut [[f64; 2]; 4], x: &mut [f64]) {
    let mut s = *z;
    for v in x.iter_mut() {
        let mut u = *v;
        for k in 0..4 {
            let y = c[k].b[0] * u + s[k][0];
            s[k][0] = c[k].b[1] * u - c[k].a[1] * y + s[k][1];
            s[k][1] = c[k].b[2] * u - c[k].a[2] * y;
            u = y;
        }
        *v = u;
    }
    *z = s;
}

impl Filter {
    /// Designs the sections of `weighting` for `fs` Hz (see [`crate::design`]);
    /// the state starts at rest.
    pub fn new(weighting: Weighting, fs: f64) -> Result<Self> {
        Ok(Self::at_rest(weighting, fs, design(weighting, fs)?))
    }

    /// A filter of `sections` at rest.
    fn at_rest(weighting: Weighting, fs: f64, sections: Vec<Section>) -> Self {
        let state = vec![[0.0; 2]; sections.len()];
        Self {
            weighting,
            fs,
            sections,
            state,
        }
    }

    /// The band-limiting stages `H_h·H_l` of `weighting` alone at `fs` Hz
    /// (ISO 8041-1 5.6.6 and the band-limiting rows of its Tables 7–9),
    /// realised as [`Filter::new`] realises the weighting and held to the same
    /// tolerance against [`Weighting::band_limiting_response`];
    /// [`Filter::weighting`] is then the weighting it belongs to.
    pub fn band_limiting(weighting: Weighting, fs: f64) -> Result<Self> {
        Ok(Self::at_rest(
            weighting,
            fs,
            design_stages(weighting, fs, true)?,
        ))
    }

    /// The weighting.
    pub fn weighting(&self) -> Weighting {
        self.weighting
    }

    /// The sampling rate, Hz.
    pub fn fs(&self) -> f64 {
        self.fs
    }

    /// The sections.
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    /// The sections as scipy's `sos` array rows `[b0, b1, b2, 1, a1, a2]`.
    pub fn sos(&self) -> Vec<[f64; 6]> {
        self.sections.iter().map(Section::to_sos_row).collect()
    }

    /// The digital response at `f` Hz.
    pub fn response(&self, f: f64) -> Complex<f64> {
        let theta = 2.0 * PI * f / self.fs;
        self.sections
            .iter()
            .fold(Complex::new(1.0, 0.0), |h, s| h * s.response(theta))
    }

    /// Returns the state to rest.
    pub fn reset(&mut self) {
        self.state.iter_mut().for_each(|s| *s = [0.0; 2]);
    }

    /// Weights one sample (transposed direct form II, as `sosfilt`).
    #[inline]
    pub fn step(&mut self, x: f64) -> f64 {
        let mut v = x;
        for (s, z) in self.sections.iter().zip(self.state.iter_mut()) {
            v = pipe::section(s, z, v);
        }
        v
    }

    /// The sections and state as a pipeline, if they fit one.
    pub(crate) fn lanes(&self) -> Option<Lanes> {
        (self.sections.len() <= DEPTH).then(|| Lanes::new(&self.sections, &self.state))
    }

    /// Takes the state back from a pipeline made by [`Filter::lanes`].
    pub(crate) fn store(&mut self, lanes: &Lanes) {
        lanes.store(&mut self.state);
    }

    /// Weights `x` in place, carrying the state: the same arithmetic as
    /// [`Filter::step`] sample by sample (bit for bit), computed as a skewed
    /// pipeline (section `k` on sample `t − k` at step `t`, four sections to a
    /// vector where the CPU has AVX) so that the sections' recurrences
    /// run side by side instead of one after the other.
    pub fn apply_in_place(&mut self, x: &mut [f64]) {
        let Some(lanes) = self.lanes() else {
            return self.cascade(x);
        };
        let mut lanes = [lanes];
        let mut buf = [0.0; CHUNK];
        for chunk in x.chunks_mut(CHUNK) {
            let input = &mut buf[..chunk.len()];
            input.copy_from_slice(chunk);
            let left = pipe::run(&mut lanes, input, chunk.iter_mut(), |mut out, [y]| {
                if let Some(o) = out.next() {
                    *o = y;
                }
                out
            });
            debug_assert_eq!(left.len(), 0);
        }
        self.store(&lanes[0]);
    }

    /// [`Filter::apply_in_place`] four sections at a time, one sample after
    /// the other (the path of a filter longer than the pipeline).
    pub(crate) fn cascade(&mut self, x: &mut [f64]) {
        for (secs, states) in self.sections.chunks(4).zip(self.state.chunks_mut(4)) {
            let mut c = [IDENTITY; 4];
            let mut z = [[0.0; 2]; 4];
            c[..secs.len()].copy_from_slice(secs);
            z[..states.len()].copy_from_slice(states);
            cascade4(&c, &mut z, x);
            states.copy_from_slice(&z[..states.len()]);
        }
    }

    /// Weights `x` into a new vector, carrying the state.
    pub fn apply(&mut self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        self.apply_in_place(&mut y);
        y
    }
}
