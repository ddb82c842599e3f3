//! # envsim-ringmodel
//!
//! A vertical rigid-ring tyre model: a chain of point masses joined by
//! parallel spring–damper links, top to bottom
//! `[top] – rim/wheel – belt (the rigid ring) – [tread] – road`, driven by an
//! effective road `w(x)` with slope `β = dw/dx` (from an envelope model).
//!
//! * [`TyreParams`]: plain serde parameters (TOML), with the presets
//!   [`TyreParams::tno_205_60_r15`] (default), [`TyreParams::quarter_car`] and
//!   [`TyreParams::seed`].
//! * [`Model`]: the validated model; [`Model::modes`] (eigen-analysis of the
//!   linearised in-contact system), [`Model::linear_system`] (`M`, `C`, `K`),
//!   [`Model::rk4_step_limit`].
//! * [`Method`]: the stepping trait, one fixed step with a [`StopReason`];
//!   one type per method: [`Rk4`], [`Implicit`] (trapezoidal / Newmark
//!   average acceleration with lift-off resolved inside the step) and
//!   [`Exact`] (matrix exponential, first-order hold); [`Stepper`] is the one
//!   an [`Integrator`] names.
//! * [`Model::corner_accel`]: the chain below a moving top point (a vehicle's
//!   corner, [`CornerTop`], [`CornerRoad`]); the fixed axle is its top at rest.
//! * [`Simulator`]: streaming, one [`Row`] per pushed [`RoadSample`]; and
//!   [`simulate`], the whole-run convenience.
//!
//! ## Conventions
//! * SI units; heights and displacements positive up; forces in links
//!   positive in compression.
//! * Displacements `z_<mass>` are measured from the static equilibrium on a
//!   flat road at the initial road height `w[0]`; the run starts there, at rest.
//! * Time base: sample `i` is at `t = i dx / V`; between samples the road is
//!   linear in time (`w` and `β` interpolated), its velocity `ẇ = V Δw/dx`
//!   drives the contact damper.
//! * The contact link pushes, never pulls: `f_z = max(0, k_eff s + c ṡ) cos α`
//!   while the compression `s > 0`, else 0 (see [`Model`]).
//!
//! ```
//! use envsim_ringmodel::{simulate, Integrator, RoadSample, SimOptions, TyreParams};
//! // a 10 mm step at 10 m/s, sampled every millimetre
//! let road: Vec<RoadSample> = (0..2000)
//!     .map(|i| RoadSample { w: if i < 1000 { 0.0 } else { 0.01 }, beta: 0.0 })
//!     .collect();
//! let opts = SimOptions::new(0.001, 10.0).with_integrator(Integrator::Implicit);
//! let out = simulate(&TyreParams::tno_205_60_r15(), &road, &opts).unwrap();
//! let fz = out.column("fz").unwrap();
//! assert_eq!(fz[0], 4000.0);
//! assert!(fz.iter().cloned().fold(0.0, f64::max) > 4000.0 + 1000.0);
//! ```
#![deny(missing_docs)]
// Index loops over the few masses of the chain read like the formulas.
#![allow(clippy::needless_range_loop)]

mod inplane;
mod law;
mod model;
mod params;
mod simulator;
mod step;

pub use inplane::{
    AxleCompliance, ContactForces, EPSILON_X, EffectiveRadius, InPlaneCornerForces, InPlaneModel,
    InPlaneModes, InPlaneOptions, InPlaneParams, InPlaneState, InPlaneStepper, LongState,
    MAX_STATES, MfFx, N_LONG, N_STATES, SlipModel, half_contact_length, idx, in_plane_column_names,
    long, modes_of, simulate_in_plane, tno_inplane,
};
pub use law::{BottomingForm, DEFAULT_LONGVL, VerticalLaw};
pub use model::{
    AxleForces, AxleInPlane, AxleMotion, AxleRk4, AxleStepper, CornerForces, CornerRoad, CornerTop,
    InPlaneAxleForces, LinearSystem, Model, Modes, State, shift_speed,
};
pub use params::{
    ContactParams, MAX_MASSES, MassParams, PRESETS, STANDARD_GRAVITY, TopKind, TopParams,
    TyreParams, read_parameter_file, tno,
};
pub use simulator::{
    Output, Row, SimOptions, Simulator, simulate, simulate_heights, simulate_heights_into,
};
pub use step::{Exact, Implicit, Integrator, Method, Rk4, RoadSample, Stepper, StopReason, Whole};

/// `|R(z)|` of classic RK4 at `z = re + i·im`, `R(z) = 1 + z + z²/2 + z³/6 + z⁴/24`
/// (the step's amplification factor on `y' = λy` with `z = λh`).
pub fn rk4_amplification(re: f64, im: f64) -> f64 {
    model::rk4_amplification(re, im)
}

/// Errors of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is out of its valid range.
    #[error("invalid parameter {key} = {value:?}: {reason}")]
    InvalidParameter {
        /// The key, as in the TOML file (`mass[1].k`, `contact.c`, ...).
        key: String,
        /// Offending value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// A mass name is not a short lower-case identifier.
    #[error("invalid parameter {key} = {name:?}: a mass name is 1-32 characters of a-z, 0-9, _")]
    InvalidName {
        /// The key.
        key: String,
        /// The name given.
        name: String,
    },
    /// Two masses have the same name.
    #[error("invalid parameter {key} = {name:?}: the name is used twice")]
    DuplicateName {
        /// The key.
        key: String,
        /// The name given.
        name: String,
    },
    /// The TOML text could not be read (unknown key, missing key, wrong type);
    /// the message names the key; `line` and `column` (1-based) locate it.
    #[error("parameter file: line {line}, column {column}: {message}")]
    Toml {
        /// Line of the problem (1-based).
        line: usize,
        /// Column of the problem (1-based, in characters).
        column: usize,
        /// The parser's message, on one line.
        message: String,
    },
    /// No preset of that name.
    #[error("unknown preset {name:?} (presets: tno-205-60-r15, quarter-car, seed)")]
    UnknownPreset {
        /// The name asked for.
        name: String,
    },
    /// No slip model of that name (in-plane ring).
    #[error("unknown slip model {name:?} (slip models: linear, mf)")]
    UnknownSlipModel {
        /// The name asked for.
        name: String,
    },
    /// No bottoming form of that name (`vertical.bottoming`).
    #[error("unknown bottoming form {name:?} (forms: mf62, parallel)")]
    UnknownBottoming {
        /// The name asked for.
        name: String,
    },
    /// No integrator of that name.
    #[error("unknown integrator {name:?} (integrators: rk4, implicit, exact)")]
    UnknownIntegrator {
        /// The name asked for.
        name: String,
    },
    /// A run option (`dx`, `speed`, `dt`) is out of range.
    #[error("invalid {name} = {value:?}: {reason}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// Offending value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// RK4 asked to step beyond its stability limit.
    #[error(
        "RK4 step dt = {dt:e} s is beyond its stability limit {limit:e} s for this model \
         (set by its fastest mode); use a smaller step below the limit, \
         or the implicit integrator"
    )]
    Rk4Unstable {
        /// The step asked for, s.
        dt: f64,
        /// The largest stable step, s.
        limit: f64,
    },
    /// The exact integrator met a case that is not linear.
    #[error(
        "the exact integrator covers the linear in-contact case only, at t = {t:?} s {reason}; \
         use rk4 or implicit"
    )]
    ExactNotApplicable {
        /// Time, s.
        t: f64,
        /// What broke linearity.
        reason: &'static str,
    },
    /// The state became non-finite.
    #[error("the simulation produced a non-finite state at t = {t:?} s")]
    NonFinite {
        /// Time, s.
        t: f64,
    },
    /// An output value overflowed (finite input too large in magnitude).
    #[error(
        "{column}[{index}] overflowed to {value:?}: the input is too large in magnitude for \
         this computation (scale it down, e.g. to m)"
    )]
    Overflow {
        /// The output column.
        column: String,
        /// The row.
        index: usize,
        /// The value.
        value: f64,
    },
    /// An input sample is not finite.
    #[error("road sample {index}: {name} is not a finite number")]
    NonFiniteInput {
        /// Sample index (0-based).
        index: u64,
        /// Which input (`w` or `beta`).
        name: &'static str,
    },
    /// No static equilibrium in contact with the road at the start.
    #[error("no static equilibrium in contact with the road at the start (slope too steep?)")]
    NoEquilibrium,
    /// The eigen-analysis or the matrix exponential failed.
    #[error(
        "the eigen-analysis of the model failed: its matrices are not finite or did not \
         converge (a parameter, the load or the speed too large or too small in magnitude)"
    )]
    Eigen,
    /// A parameter file could not be read (missing, a directory, no permission, not UTF-8).
    #[error("cannot read parameter file {}: {message}", path.display())]
    ReadFile {
        /// The file.
        path: std::path::PathBuf,
        /// The kind of I/O error.
        kind: std::io::ErrorKind,
        /// The operating system's error code, when there is one (`errno`).
        os_code: Option<i32>,
        /// The I/O error's message.
        message: String,
    },
    /// A parameter file was read but its content is invalid; `error` says why.
    #[error("{}: {error}", path.display())]
    InFile {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong with its content ([`Error::Toml`] or a validation error).
        error: Box<Error>,
    },
}
