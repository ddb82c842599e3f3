//! Fixed-step integration: one type per method ([`Rk4`], [`Implicit`],
//! [`Exact`]) behind the stepping trait [`Method`], and [`Stepper`], the
//! method chosen by [`Integrator`] at run time.

use std::fmt;
use std::str::FromStr;

use crate::Error;
use crate::model::Model;
pub use crate::model::State;
use crate::params::MAX_MASSES;

mod exact;
mod implicit;
mod rk4;
mod whole;

pub use exact::Exact;
pub use implicit::Implicit;
pub use rk4::Rk4;
pub use whole::Whole;
pub(crate) use whole::WholeRun;

const MAX_STATES: usize = 2 * MAX_MASSES;

/// A fixed-step integration method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Classic 4th-order Runge–Kutta (explicit; Butcher table `0 | ½ ½ | ½ 0 ½
    /// | 1 0 0 1`, weights `1/6 1/3 1/3 1/6`). Refused beyond its stability
    /// limit ([`Model::rk4_step_limit`]).
    #[default]
    Rk4,
    /// Trapezoidal rule (= Newmark average acceleration, `γ = ½`, `β = ¼`):
    /// A-stable, 2nd order. The contact state at the end of the step is
    /// resolved inside the step by an active-set iteration: the step is solved
    /// with the contact on and off and the consistent solution is kept.
    Implicit,
    /// Exact discretisation of the linear in-contact model at zero slope:
    /// matrix exponential with a first-order hold on `w` (the update of
    /// `scipy.signal.lsim`). Refuses a non-zero slope `beta` and stops with an
    /// error at lift-off, where the model is no longer linear.
    Exact,
}

impl Integrator {
    /// All integrators with their names.
    pub const ALL: [Integrator; 3] = [Integrator::Rk4, Integrator::Implicit, Integrator::Exact];

    /// The name used on the command line and in Python (`rk4`, `implicit`, `exact`).
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Rk4 => "rk4",
            Integrator::Implicit => "implicit",
            Integrator::Exact => "exact",
        }
    }
}

impl fmt::Display for Integrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Integrator {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.to_ascii_lowercase().as_str() {
            "rk4" => Ok(Integrator::Rk4),
            "implicit" | "trapezoidal" | "newmark" => Ok(Integrator::Implicit),
            "exact" | "lsim" => Ok(Integrator::Exact),
            _ => Err(Error::UnknownIntegrator {
                name: s.to_string(),
            }),
        }
    }
}

/// One sample of the effective road: height and slope.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadSample {
    /// Effective road height `w`, m.
    pub w: f64,
    /// Effective slope `beta = dw/dx` (dimensionless, positive uphill in +x);
    /// `α = atan(beta)` couples into the contact link.
    pub beta: f64,
}

/// Why [`Method::step`] returned (the step is always completed; the reason
/// tells whether the contact changed during it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The step reached its end time with the contact state unchanged.
    Completed,
    /// The step ended with the tyre lifted off the road.
    LiftOff,
    /// The step ended with the tyre back on the road.
    Touchdown,
}

/// One fixed-step integration method bound to a model and a step `h`
/// (diffsol's `OdeSolverMethod::step` is the model: one call, one step, a
/// stop reason).
///
/// The road is linear in time over a step, from `from` to `to`; `w` is
/// measured from the reference height at which [`State::rest`] is the static
/// equilibrium. Implementors provide [`Method::advance`]; [`Method::step`]
/// adds the clock, the finiteness check and the [`StopReason`].
pub trait Method {
    /// The model the method integrates.
    fn model(&self) -> &Model;

    /// The step `h`, s.
    fn dt(&self) -> f64;

    /// Moves displacements, velocities and the contact flag of `state` over
    /// one step (not its time).
    fn advance(&self, state: &mut State, from: RoadSample, to: RoadSample) -> Result<(), Error>;

    /// Advances `state` by one step `h`, the road going linearly from `from`
    /// to `to`. Returns whether the contact changed; errors on a non-finite
    /// state ([`Error::NonFinite`]) and whatever [`Method::advance`] refuses.
    fn step(
        &self,
        state: &mut State,
        from: RoadSample,
        to: RoadSample,
    ) -> Result<StopReason, Error> {
        let before = state.contact;
        self.advance(state, from, to)?;
        state.t += self.dt();
        let n = self.model().n;
        for j in 0..n {
            if !(state.z[j].is_finite() && state.v[j].is_finite()) {
                return Err(Error::NonFinite { t: state.t });
            }
        }
        Ok(match (before, state.contact) {
            (true, false) => StopReason::LiftOff,
            (false, true) => StopReason::Touchdown,
            _ => StopReason::Completed,
        })
    }
}

/// Checks a step `h`: finite and > 0.
pub(crate) fn check_dt(h: f64) -> Result<(), Error> {
    if !(h.is_finite() && h > 0.0) {
        return Err(Error::InvalidOption {
            name: "dt",
            value: h,
            reason: "must be a finite number > 0",
        });
    }
    Ok(())
}

#[derive(Debug, Clone)]
enum Chosen {
    Rk4(Rk4),
    Implicit(Implicit),
    Exact(Exact),
}

/// The method picked by an [`Integrator`] at run time (what [`crate::Simulator`]
/// steps with); a [`Method`] itself.
///
/// ```
/// use envsim_ringmodel::{Integrator, Method, Model, RoadSample, State, Stepper, StopReason, TyreParams};
/// let model = Model::new(&TyreParams::tno_205_60_r15()).unwrap();
/// let stepper = Stepper::new(&model, Integrator::Implicit, 1e-4).unwrap();
/// let mut s = State::rest();
/// let flat = RoadSample::default();
/// let why = stepper.step(&mut s, flat, flat).unwrap();
/// assert_eq!(why, StopReason::Completed);
/// assert_eq!(s.z[0], 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct Stepper {
    chosen: Chosen,
}

impl Stepper {
    /// Builds a stepper of step `h` (s). RK4 beyond [`Model::rk4_step_limit`]
    /// is refused with [`Error::Rk4Unstable`].
    pub fn new(model: &Model, integrator: Integrator, h: f64) -> Result<Self, Error> {
        let chosen = match integrator {
            Integrator::Rk4 => Chosen::Rk4(Rk4::new(model, h)?),
            Integrator::Implicit => Chosen::Implicit(Implicit::new(model, h)?),
            Integrator::Exact => Chosen::Exact(Exact::new(model, h)?),
        };
        Ok(Stepper { chosen })
    }

    /// The integrator.
    pub fn integrator(&self) -> Integrator {
        match self.chosen {
            Chosen::Rk4(_) => Integrator::Rk4,
            Chosen::Implicit(_) => Integrator::Implicit,
            Chosen::Exact(_) => Integrator::Exact,
        }
    }

    fn method(&self) -> &dyn Method {
        match &self.chosen {
            Chosen::Rk4(m) => m,
            Chosen::Implicit(m) => m,
            Chosen::Exact(m) => m,
        }
    }
}

impl Method for Stepper {
    fn model(&self) -> &Model {
        self.method().model()
    }

    fn dt(&self) -> f64 {
        self.method().dt()
    }

    fn advance(&self, state: &mut State, from: RoadSample, to: RoadSample) -> Result<(), Error> {
        match &self.chosen {
            Chosen::Rk4(m) => m.advance(state, from, to),
            Chosen::Implicit(m) => m.advance(state, from, to),
            Chosen::Exact(m) => m.advance(state, from, to),
        }
    }
}
