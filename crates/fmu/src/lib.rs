//! The tyre on an enveloped road as an FMI 2.0 co-simulation FMU (SPEC §15).
//!
//! * [`vars`]: the one table of variables and the `modelDescription.xml`
//!   generated from it;
//! * [`Instance`]: one instance as a safe type — the values, the FMI phase,
//!   the physics built from a [`envsim::setup::SimulationSpec`] (tyre,
//!   envelope, integrator) and the road file, the chain integrated below the
//!   prescribed wheel centre ([`envsim_ringmodel::AxleRk4`]);
//! * [`ffi`]: the `fmi2*` C functions, which only translate pointers and
//!   status codes, call [`Instance`], and catch every panic;
//! * [`pack`]: the `.fmu` archive (a zip of the description, the binary and
//!   the resources).
//!
//! Axes and conventions: x forward along the road (the road's own
//! coordinate), z up from the road's datum; `fz` is the force of the tyre on
//! the wheel centre (a fixed-axle run's `f_axle`), up. With the wheel centre
//! at `x = x0 + V t`, `z = z_static`, a step `dx/V` and `vx = V`, the outputs
//! equal `envsim simulate`'s at every road sample.
//!
//! ```
//! use envsim_fmu::{Instance, vars::{Kind, Value, index}};
//! let mut fmu = Instance::new(None);
//! let road = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/data/road.csv");
//! fmu.set(index("road") as u32, Value::String(road.into()))?;
//! fmu.set(index("vx") as u32, Value::Real(20.0))?;
//! fmu.enter_initialization()?;
//! fmu.exit_initialization()?;
//! let Value::Real(z0) = *fmu.get(index("z_static") as u32, Kind::Real)? else { unreachable!() };
//! fmu.set(index("z") as u32, Value::Real(z0))?;
//! fmu.do_step(0.0, 0.005 / 20.0)?;
//! let Value::Real(fz) = *fmu.get(index("fz") as u32, Kind::Real)? else { unreachable!() };
//! assert!((fz - 4000.0).abs() < 100.0);
//! # Ok::<(), envsim_fmu::Error>(())
//! ```

#![deny(missing_docs)]
// The FMI standard is a C API: the host calls exported `extern "C"`
// functions with raw pointers, so this crate (and only this one in the
// workspace) needs `unsafe` to read them. Every unsafe block is in `ffi`
// and says why it is sound.
#![allow(unsafe_code)]

use std::path::PathBuf;

pub mod ffi;
mod instance;
pub mod pack;
mod physics;
pub mod road;
mod serial;
pub mod vars;

pub use instance::{Instance, Phase, Snapshot};

/// Errors of an FMU instance; each becomes `fmi2Error` and a logged message.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter out of range or not available.
    #[error("{name}: {reason}")]
    Parameter {
        /// The parameter (a variable name of the table).
        name: &'static str,
        /// Why.
        reason: String,
    },
    /// A non-finite input or argument.
    #[error("{name} = {value:?}: must be a finite number")]
    Input {
        /// The input or argument.
        name: &'static str,
        /// The value given.
        value: f64,
    },
    /// A communication step that is not a finite number > 0 (or asks for
    /// more than 1e6 sub-steps).
    #[error(
        "communicationStepSize = {h:?}: must be a finite number > 0 (and at most 1e6 stable steps)"
    )]
    Step {
        /// The step, s.
        h: f64,
    },
    /// The wheel centre off the road.
    #[error("{}: x = {x:?} is off the road ({from:?} to {to:?} m)", path.display())]
    OffRoad {
        /// The road file.
        path: PathBuf,
        /// Where the wheel is, m.
        x: f64,
        /// The road's first x, m.
        from: f64,
        /// Its last x, m.
        to: f64,
    },
    /// A road file that cannot be used.
    #[error("{}:{line}: {reason}", path.display())]
    Road {
        /// The file.
        path: PathBuf,
        /// The line (1-based; 0: the file as a whole).
        line: usize,
        /// Why.
        reason: String,
    },
    /// A file that cannot be read.
    #[error("{}: {message}", path.display())]
    ReadFile {
        /// The file.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
    /// A call in a phase where it is not allowed.
    #[error("{call} is not allowed in the phase {phase:?}")]
    Phase {
        /// The call.
        call: &'static str,
        /// The instance's phase.
        phase: Phase,
    },
    /// A value reference that is not a variable of that type.
    #[error("value reference {vr} is not a {kind} variable")]
    Reference {
        /// The value reference.
        vr: u32,
        /// The type asked for.
        kind: &'static str,
    },
    /// An output or calculated parameter set by the host.
    #[error("{name} is computed by the FMU and cannot be set")]
    NotSettable {
        /// The variable.
        name: &'static str,
    },
    /// A serialised FMU state that is not one of this FMU's (or is
    /// truncated or garbled).
    #[error("serialized FMU state: {reason}")]
    SerializedState {
        /// What is wrong with it.
        reason: String,
    },
    /// A C argument that is not usable (a null pointer, a string not UTF-8).
    #[error("{0}")]
    Argument(String),
    /// From the set-up (tyre file, envelope options).
    #[error(transparent)]
    Setup(#[from] envsim::setup::Error),
    /// From reading a road file.
    #[error(transparent)]
    Formats(#[from] envsim_formats::Error),
    /// From the envelope.
    #[error(transparent)]
    Envelope(#[from] envsim_envelope::Error),
    /// From the tyre model.
    #[error(transparent)]
    Ring(#[from] envsim_ringmodel::Error),
}
