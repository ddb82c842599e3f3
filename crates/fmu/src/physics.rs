//! The tyre below the wheel centre, built at initialisation: the vertical
//! ring ([`AxleStepper`]) or the in-plane ring ([`AxleInPlane`]), the
//! effective road, and the steppers cached per step size (the RK4
//! stability limit, an eigen decomposition, is computed once per model —
//! for the in-plane ring once per band of speeds — not per step).

use envsim_ringmodel::{
    AxleInPlane, AxleMotion, AxleStepper, InPlaneModel, InPlaneState, Integrator, MAX_STATES,
    Model, RoadSample, State, idx, shift_speed,
};

use std::collections::BTreeMap;

use crate::Error;
use crate::road::EffectiveRoad;

/// Most sub-steps of one communication step.
const MAX_SUB: f64 = 1e6;

/// The in-plane ring's RK4 stability limit depends on the speed (the slip's
/// relaxation `V/σ`, the free radius): it is computed at the edges of bands
/// of speeds `BAND0 · BAND^k .. BAND0 · BAND^(k+1)` (one band below
/// `BAND0`), and a band's limit is `SAFETY` times the smaller edge's, so a
/// host changing `vx` every step pays an eigen decomposition only when the
/// speed enters a new band (measured: 0.38 ms per limit on this model).
const BAND0: f64 = 0.1;
const BAND: f64 = 1.05;
const SAFETY: f64 = 0.98;

/// The band of `speed` (m/s, ≥ 0); -1 below `BAND0`.
fn band(speed: f64) -> i32 {
    if speed < BAND0 {
        -1
    } else {
        ((speed / BAND0).ln() / BAND.ln()).floor() as i32
    }
}

/// RK4's stable step for every speed of band `b` of `model` (driven).
fn band_limit(model: &InPlaneModel, b: i32) -> Result<f64, Error> {
    let (lo, hi) = if b < 0 {
        (0.0, BAND0)
    } else {
        (BAND0 * BAND.powi(b), BAND0 * BAND.powi(b + 1))
    };
    let mut m = model.clone();
    let mut limit = f64::INFINITY;
    for v in [lo, hi] {
        m.set_motion(v, 0.0)?;
        limit = limit.min(m.rk4_step_limit()?);
    }
    Ok(SAFETY * limit)
}

/// The ring and its cached stepper.
#[derive(Debug, Clone)]
pub(crate) enum Ring {
    /// The vertical chain (its contact law at the initial speed).
    Vertical {
        model: Model,
        limit: f64,
        stepper: Option<AxleStepper>,
    },
    /// The in-plane ring, rim driven, at the speed of the last step.
    InPlane {
        model: InPlaneModel,
        /// The limit of the band of the model's speed.
        limit: f64,
        /// The limits of the bands met (RK4 only).
        limits: BTreeMap<i32, f64>,
        stepper: Option<AxleInPlane>,
    },
}

/// The belt's states (what a step changes; saved and serialised).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Belt {
    /// The vertical chain's state (vertical ring).
    pub state: State,
    /// The in-plane state (in-plane ring; vertical states from the static
    /// position).
    pub ring: InPlaneState,
    /// The forward speed the in-plane fore-aft velocities are measured at, m/s.
    pub speed: f64,
    /// The road velocity of the last step (0 at the start), m/s.
    pub wdot: f64,
    /// The effective road height at the initial x (the reference of the
    /// belt's heights), m.
    pub w_ref: f64,
}

impl Belt {
    /// At rest, before initialisation.
    pub fn rest() -> Belt {
        Belt {
            state: State::rest(),
            ring: [0.0; MAX_STATES],
            speed: 0.0,
            wdot: 0.0,
            w_ref: 0.0,
        }
    }
}

/// The host's inputs over one communication step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Drive {
    /// Wheel centre position along the road at the start, m.
    pub x: f64,
    /// Its forward velocity, m/s.
    pub vx: f64,
    /// Its vertical displacement from the static ride height at the start, m.
    pub zt: f64,
    /// Its vertical velocity, m/s.
    pub vz: f64,
    /// The rim's spin rate, rad/s.
    pub omega: f64,
}

/// The outputs at one instant.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Outputs {
    pub fz: f64,
    pub fx: f64,
    pub my: f64,
    pub road: f64,
    pub deflection: f64,
}

/// What the physics needs, built once at initialisation.
#[derive(Debug, Clone)]
pub(crate) struct Physics {
    pub ring: Ring,
    pub integrator: Integrator,
    pub road: EffectiveRoad,
}

fn limit_of(
    integrator: Integrator,
    f: impl FnOnce() -> Result<f64, envsim_ringmodel::Error>,
) -> Result<f64, Error> {
    Ok(match integrator {
        Integrator::Rk4 => f()?,
        _ => f64::INFINITY,
    })
}

impl Ring {
    /// The vertical ring at its model's speed.
    pub fn vertical(model: Model, integrator: Integrator) -> Result<Ring, Error> {
        let limit = limit_of(integrator, || model.rk4_step_limit())?;
        // the stepper's checks (a fixed top, the contact law) up front
        AxleStepper::new(&model, integrator, limit.min(1e-6), limit)?;
        Ok(Ring::Vertical {
            model,
            limit,
            stepper: None,
        })
    }

    /// The in-plane ring, rim driven, at its model's speed.
    pub fn in_plane(model: InPlaneModel, integrator: Integrator) -> Result<Ring, Error> {
        let model = model.driven();
        let mut limits = BTreeMap::new();
        let limit = match integrator {
            Integrator::Rk4 => {
                let b = band(model.speed());
                let l = band_limit(&model, b)?;
                limits.insert(b, l);
                l
            }
            _ => f64::INFINITY,
        };
        AxleInPlane::new(&model, integrator, limit.min(1e-6), limit)?;
        Ok(Ring::InPlane {
            model,
            limit,
            limits,
            stepper: None,
        })
    }
}

impl Physics {
    /// One communication step `h` (s) of `belt` driven as `d`: the fewest
    /// equal sub-steps within the stable step (one for the implicit rule).
    pub fn step(&mut self, belt: &mut Belt, d: Drive, h: f64) -> Result<(), Error> {
        let integrator = self.integrator;
        if let Ring::InPlane {
            model,
            limit,
            limits,
            stepper,
        } = &mut self.ring
        {
            if !(d.vx >= 0.0) {
                return Err(Error::Parameter {
                    name: "vx",
                    reason: format!("= {:?}: the in-plane ring rolls forward (vx >= 0)", d.vx),
                });
            }
            if d.vx.to_bits() != model.speed().to_bits() {
                model.set_motion(d.vx, 0.0)?;
                if let Some(s) = stepper {
                    s.set_speed(d.vx)?;
                }
                if integrator == Integrator::Rk4 {
                    let b = band(d.vx);
                    *limit = match limits.get(&b) {
                        Some(l) => *l,
                        None => {
                            let l = band_limit(model, b)?;
                            limits.insert(b, l);
                            l
                        }
                    };
                }
            }
            if d.vx.to_bits() != belt.speed.to_bits() {
                shift_speed(model, &mut belt.ring, d.vx - belt.speed);
                belt.speed = d.vx;
            }
        }
        let limit = match &self.ring {
            Ring::Vertical { limit, .. } | Ring::InPlane { limit, .. } => *limit,
        };
        let sub = ((h / limit) - 1e-9).ceil().max(1.0);
        if sub > MAX_SUB {
            return Err(Error::Step { h });
        }
        let sub = sub as usize;
        let hs = h / sub as f64;
        let (road, w_ref) = (&self.road, belt.w_ref);
        let road_at = |k: usize| -> Result<RoadSample, Error> {
            let t = if k == sub { h } else { k as f64 * hs };
            let (w, beta) = road.at(d.x + d.vx * t)?;
            Ok(RoadSample { w: w - w_ref, beta })
        };
        let axle = |k: usize| AxleMotion {
            z: d.zt + d.vz * (k as f64 * hs),
            v: d.vz,
        };
        let first = road_at(0)?;
        let mut from = first;
        match &mut self.ring {
            Ring::Vertical {
                model,
                limit,
                stepper,
            } => {
                if stepper.as_ref().is_none_or(|s| s.dt() != hs) {
                    *stepper = Some(AxleStepper::new(model, integrator, hs, *limit)?);
                }
                let s = stepper.as_ref().expect("built");
                for k in 0..sub {
                    let to = road_at(k + 1)?;
                    s.step(&mut belt.state, axle(k), from, to)?;
                    from = to;
                }
            }
            Ring::InPlane {
                model,
                limit,
                stepper,
                ..
            } => {
                if stepper.as_ref().is_none_or(|s| s.dt() != hs) {
                    *stepper = Some(AxleInPlane::new(model, integrator, hs, *limit)?);
                }
                let s = stepper.as_mut().expect("built");
                for k in 0..sub {
                    let to = road_at(k + 1)?;
                    s.step(&mut belt.ring, axle(k), d.omega, from, to)?;
                    from = to;
                }
            }
        }
        let to = from;
        belt.wdot = (to.w - first.w) / h;
        Ok(())
    }

    /// The outputs with the wheel centre at `x`, displacement `zt`,
    /// velocity `vt`, the rim spinning at `omega`.
    pub fn outputs(
        &self,
        belt: &Belt,
        x: f64,
        zt: f64,
        vt: f64,
        omega: f64,
    ) -> Result<Outputs, Error> {
        let (w, beta) = self.road.at(x)?;
        let road = RoadSample {
            w: w - belt.w_ref,
            beta,
        };
        Ok(match &self.ring {
            Ring::Vertical { model, .. } => {
                let s = &belt.state;
                let f = model.axle_forces(zt, vt, &s.z, &s.v, road.w, belt.wdot, road.beta);
                Outputs {
                    fz: f.axle,
                    fx: 0.0,
                    my: 0.0,
                    road: f.road,
                    deflection: f.deflection,
                }
            }
            Ring::InPlane { model, .. } => {
                let mut y = belt.ring;
                y[idx::OR] = omega;
                let f =
                    AxleInPlane::forces_of(model, &y, AxleMotion { z: zt, v: vt }, road, belt.wdot);
                Outputs {
                    fz: f.fz,
                    fx: f.fx,
                    my: f.my,
                    road: f.road,
                    deflection: f.deflection,
                }
            }
        })
    }
}
