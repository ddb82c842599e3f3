//! # envsim-fatigue
//!
//! Fatigue of a load signal, data in, data out (no model dependency): the
//! steps fatpack keeps apart, each a small function, with rfcnt's option names.
//!
//! 1. [`TurningPoints`]: reversals of the signal, with an optional hysteresis
//!    gate `H` and optional [`Classes`] (values classed first, then gated);
//!    sample indices kept.
//! 2. [`Counter`]: rainflow counting of those turning points, four-point
//!    ([`Method::FourPoint`]) or ASTM E1049-85 §5.4.4 three-point
//!    ([`Method::Astm`]), with the residue `none | half | repeated`
//!    ([`ResidueMethod`]). Streamed: memory is the residue, `O(residue)`.
//! 3. [`Cycle`]s (range, mean, count 1 or ½, start and end sample indices),
//!    then [`range_pair`], [`from_to`], [`range_mean`], [`level_crossings`],
//!    [`load_spectrum`].
//! 4. [`damage`] (Palmgren–Miner on a Basquin [`SnCurve`], three knees, mean
//!    stress corrections) and [`damage_equivalent_load`].
//! 5. Chunks that live apart (the blocks of a Dask array): [`chunk_points`]
//!    per chunk, [`chunk_carry`] from chunk to chunk (a few numbers),
//!    [`chunk_stack`] per chunk, [`merge_chunks`] once: the single pass's
//!    cycles bit for bit; [`rainflow_par`] runs the same stages on rayon.
//!
//! ## Conventions
//!
//! * **Turning points.** The first sample is a turning point; equal neighbours
//!   are one point (the first sample of a plateau keeps its index); a
//!   reversal is accepted once the signal has moved back from the running
//!   extremum by *more than* `H` (`H = 0`: every reversal); the last running
//!   extremum ends the sequence. With classes each value is first replaced by
//!   the midpoint of its class `floor((x - offset)/width)`; a value outside
//!   `[offset, offset + count·width)` is an error naming it.
//! * **Four-point rule.** The last four points `a, b, c, d` on the stack close
//!   the cycle `b, c` when `|c-b| <= |b-a|` and `|c-b| <= |d-c|`; what is
//!   never closed is the residue.
//! * **Cycle order.** [`rainflow`] returns the closed cycles in the order they
//!   close (the turning point that closes them arrives; several closed by one
//!   point: innermost first), then the residue's cycles in residue order. The
//!   streaming [`Counter`], [`rainflow`] and [`rainflow_par`] give the same
//!   list, bit for bit.
//! * **Merging.** [`Residue::merge`]: cycles(A ++ B) = cycles(A) ∪ cycles(B) ∪
//!   cycles(residue(A) ++ residue(B)) (docs/fatigue.md proves it).
//!
//! ```
//! use envsim_fatigue::{rainflow, Options};
//! // ASTM E1049-85, Fig. 6 / Table 4.
//! let x = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];
//! let cycles = rainflow(&x, &Options::default()).unwrap();
//! let full: Vec<f64> = cycles.iter().filter(|c| c.count == 1.0).map(|c| c.range()).collect();
//! assert_eq!(full, [4.0]);
//! let half: Vec<f64> = cycles.iter().filter(|c| c.count == 0.5).map(|c| c.range()).collect();
//! assert_eq!(half, [3.0, 4.0, 8.0, 9.0, 8.0, 6.0]);
//! ```
#![deny(missing_docs)]

mod astm;
mod chunked;
mod classed;
mod counter;
mod damage;
mod kernel;
mod options;
mod par;
mod par_stack;
mod residue;
mod signal;
mod skip;
mod spectra;
mod turning;

pub use chunked::{
    Carry, ChunkPoints, ChunkStack, chunk_carry, chunk_points, chunk_stack, merge_chunks,
};
pub use counter::{Counter, CounterState, rainflow};
pub use damage::{
    DamageModel, DelSum, Knee, MeanCorrection, SnCurve, damage, damage_equivalent_load,
    equivalent_amplitude, finite,
};
pub use options::{Classes, Method, Options, ResidueMethod};
pub use par::rainflow_par;
pub use residue::Residue;
pub use signal::{SignalDamage, signal_damage, signal_damage_checked};
pub use spectra::{
    LevelCrossings, Matrix, add_range_pair, from_to, level_crossings, load_spectrum, range_mean,
    range_pair,
};
pub use turning::{Point, TurningPoints, turning_points};

/// One rainflow cycle (or half cycle) between two turning points.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Cycle {
    /// The value of the first turning point (as counted: a class midpoint with classes).
    pub from: f64,
    /// The value of the second turning point.
    pub to: f64,
    /// 1 for a closed cycle, 0.5 for a half cycle of the residue.
    pub count: f64,
    /// 0-based sample index of the first turning point.
    pub start: u64,
    /// 0-based sample index of the second turning point. For a cycle of the
    /// repeated residue it may be before `start` (the cycle wraps from the
    /// end of the residue to its beginning).
    pub end: u64,
}

impl Cycle {
    /// The range `|to - from|`.
    pub fn range(&self) -> f64 {
        (self.to - self.from).abs()
    }

    /// The mean `(from + to) / 2`.
    pub fn mean(&self) -> f64 {
        0.5 * (self.from + self.to)
    }

    fn between(a: Point, b: Point, count: f64) -> Cycle {
        Cycle {
            from: a.value,
            to: b.value,
            count,
            start: a.index,
            end: b.index,
        }
    }
}

/// Errors of the fatigue crate; each names the parameter or sample at fault.
#[non_exhaustive]
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A result is not a finite number (values or parameters so large or so
    /// small that it overflowed): `what` names it (`damage`, `del`).
    #[error(
        "the {what} is not a finite number: the values or the S-N parameters are too large or too small"
    )]
    Overflow {
        /// The result.
        what: &'static str,
    },
    /// A sample is NaN or infinite.
    #[error("sample {index} is not finite ({value:?})")]
    NotFinite {
        /// 0-based sample index.
        index: u64,
        /// The value.
        value: f64,
    },
    /// A sample is outside the classes.
    #[error("sample {index} = {value:?} is outside the classes [{lower:?}, {upper:?})")]
    OutsideClasses {
        /// 0-based sample index.
        index: u64,
        /// The value.
        value: f64,
        /// `offset`, the lower edge of the first class.
        lower: f64,
        /// `offset + count·width`, the upper edge of the last class (excluded).
        upper: f64,
    },
    /// A parameter out of its domain.
    #[error("{name} must be {expected}, got {value:?}")]
    Parameter {
        /// The parameter's name (`hysteresis`, `class_count`, `class_width`,
        /// `class_offset`, `k`, `sd`, `nd`, `su`, `m`, `n_ref`).
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        expected: &'static str,
    },
    /// A name that is not one of the choices.
    #[error("{name}: unknown '{value}' (expected {expected})")]
    UnknownName {
        /// The option (`residue`, `method`, `knee`, `mean_correction`).
        name: &'static str,
        /// What was given.
        value: String,
        /// The choices.
        expected: &'static str,
    },
    /// `repeated` residue with the ASTM method.
    #[error(
        "residue 'repeated' goes with method 'four-point' (ASTM E1049-85 counts its residue as half cycles)"
    )]
    RepeatedWithAstm,
    /// A Goodman or Gerber correction without the ultimate strength.
    #[error("mean_correction {correction} needs su (the ultimate strength)")]
    MissingSu {
        /// `goodman` or `gerber`.
        correction: &'static str,
    },
    /// `su` given without a correction that uses it.
    #[error("su is used only by mean_correction goodman or gerber")]
    UnusedSu,
    /// A cycle whose mean reaches the ultimate strength (Goodman, Gerber).
    #[error(
        "cycle at samples {start}..{end}: mean {mean:?} reaches su = {su:?} ({correction} is undefined there)"
    )]
    MeanAtSu {
        /// The correction.
        correction: &'static str,
        /// The cycle's mean.
        mean: f64,
        /// The ultimate strength.
        su: f64,
        /// Start index of the cycle.
        start: u64,
        /// End index of the cycle.
        end: u64,
    },
    /// A chunk record (`ChunkPoints`, `Carry`, `ChunkStack` from bytes)
    /// that is damaged or does not fit.
    #[error("not a rainflow chunk record: {what}")]
    Record {
        /// What is wrong.
        what: &'static str,
    },
    /// Matrices and crossings need classes.
    #[error("{what} needs classes (class_count, class_width, class_offset)")]
    NeedsClasses {
        /// The output asked for.
        what: &'static str,
    },
}
