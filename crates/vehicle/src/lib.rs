//! # envsim-vehicle
//!
//! A half car (body heave and pitch, front and rear corners) and a full car
//! (heave, pitch, roll, four corners, front and rear anti-roll bars), with an
//! optional seat, on the rigid-ring tyre of `envsim-ringmodel`: every corner
//! is that crate's chain (unsprung mass on the suspension, then the tyre's
//! masses and its contact law with lift-off and bottoming) hanging below its
//! body point ([`envsim_ringmodel::Model::corner_accel`]), integrated in the
//! same step as the body. Small body angles, constant speed (SPEC §14).
//!
//! * [`VehicleParams`]: TOML (`[body]`, `[front]`, `[rear]`, `[seat]`,
//!   `[tyre]`), presets [`VehicleParams::sedan`], [`VehicleParams::suv`].
//! * [`Vehicle`]: the validated model; [`Vehicle::linear_system`] (`M`, `C`,
//!   `K`), [`Vehicle::modes`] (labelled), [`Vehicle::damped_modes`] (the
//!   eigenvalues of [`Vehicle::state_matrix`], labelled), [`Vehicle::rk4_step_limit`].
//! * [`VehicleSim`]: RK4 or the trapezoidal rule ([`Trapezoidal`]), streaming, one [`VehicleRow`] per pushed set of
//!   corner road samples.
//!
//! ```
//! use envsim_vehicle::{Vehicle, VehicleParams};
//! let car = Vehicle::full(&VehicleParams::sedan()).unwrap();
//! let modes = car.modes().unwrap();
//! assert_eq!(modes[0].label, "bounce");
//! ```
#![deny(missing_docs)]
#![allow(clippy::needless_range_loop)]

mod damped;
mod implicit;
mod model;
mod modes;
mod params;
mod ring;
mod step;

pub use damped::DampedMode;
pub use implicit::Trapezoidal;
pub use model::{
    Corner, Layout, MAX_CORNERS, N_DOF, N_LONG_ALL, SEAT, Vehicle, VehicleState, corner_dof,
};
pub use modes::VehicleMode;
pub use params::{
    AxleParams, BodyParams, PRESETS, PointParams, SeatParams, TyreSpec, VehicleParams,
};
pub use step::{VehicleRow, VehicleSim};

/// Errors of this crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is out of its range.
    #[error("invalid parameter {key} = {value:?}: {reason}")]
    InvalidParameter {
        /// The key, as in the TOML file (`front.spring`, `seat.mass`, ...).
        key: String,
        /// The value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// A named body point (`[[points]]`) refused.
    #[error("point {name:?}: {reason}")]
    InvalidPoint {
        /// The name as given.
        name: String,
        /// Why.
        reason: &'static str,
    },
    /// The TOML text could not be read; the message names the key.
    #[error("vehicle parameter file: line {line}, column {column}: {message}")]
    Toml {
        /// Line (1-based; 0 unknown).
        line: usize,
        /// Column (1-based; 0 unknown).
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// No vehicle preset of that name.
    #[error("unknown vehicle preset {name:?} (presets: sedan, suv)")]
    UnknownPreset {
        /// The name.
        name: String,
    },
    /// A `.tir` tyre is resolved by the facade, not this crate.
    #[error(
        "[tyre] tir = {file:?}: a .tir file is mapped by the envsim facade, not by envsim-vehicle"
    )]
    TirHere {
        /// The file.
        file: String,
    },
    /// A corner's tyre chain was refused by `envsim-ringmodel`.
    #[error("wheel {wheel}: {source}")]
    Tyre {
        /// The wheel (`fl`, `fr`, `rl`, `rr`, `f`, `r`) or the key.
        wheel: String,
        /// The tyre model's error.
        source: envsim_ringmodel::Error,
    },
    /// A run option is out of range.
    #[error("invalid {name} = {value:?}: {reason}")]
    InvalidOption {
        /// The option.
        name: &'static str,
        /// The value.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// RK4 beyond its stability limit.
    #[error(
        "RK4 step dt = {dt:e} s is beyond its stability limit {limit:e} s for this vehicle \
         (its stiffest mode); use a smaller step"
    )]
    Rk4Unstable {
        /// The step, s.
        dt: f64,
        /// The limit, s.
        limit: f64,
    },
    /// A push did not carry one sample per wheel.
    #[error("expected one road sample per wheel ({expected}), got {got}")]
    WheelCount {
        /// Wheels.
        expected: usize,
        /// Samples given.
        got: usize,
    },
    /// A road sample is not finite.
    #[error("road sample {index} of wheel {wheel} is not a finite number")]
    NonFiniteInput {
        /// The wheel.
        wheel: &'static str,
        /// The sample (0-based).
        index: u64,
    },
    /// The state became non-finite.
    #[error("the vehicle simulation produced a non-finite state at t = {t:?} s")]
    NonFinite {
        /// Time, s.
        t: f64,
    },
    /// The implicit step's Newton iterations did not converge.
    #[error("the implicit step did not converge at t = {t:?} s; use a smaller step")]
    NotConverged {
        /// Time, s.
        t: f64,
    },
    /// The eigen-analysis failed.
    #[error("the eigen-analysis of the vehicle failed (non-finite matrices)")]
    Eigen,
}
