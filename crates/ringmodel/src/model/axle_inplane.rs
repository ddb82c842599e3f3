//! The in-plane ring below a prescribed wheel centre: the wheel centre's
//! height, vertical velocity, forward speed and the rim's spin are the
//! host's; the belt's states are integrated below it with the in-plane
//! model of [`crate::InPlaneModel`] and its steppers ([`InPlaneStepper`]).
//!
//! Within a step the wheel centre moves at a constant velocity, so its frame
//! is inertial: the vertical states measured from the wheel centre obey the
//! fixed-axle equations on the road height relative to it (`w − z_t`,
//! linear in time over the step), the slip velocity takes the belt's
//! velocity over the road (`ż_b + v_t`, [`InPlaneModel::set_motion`]), the
//! fore-aft states are measured from the wheel centre already, and the rim
//! spins at the prescribed rate ([`InPlaneModel::driven`]). A wheel centre
//! at rest with a rim at the rest spin is the fixed axle's step bit for bit.

use crate::Error;
use crate::inplane::{InPlaneModel, InPlaneState, InPlaneStepper, idx};
use crate::model::AxleMotion;
use crate::step::{Integrator, RoadSample};

/// The in-plane ring below a wheel centre moving as a host says, at a
/// forward speed fixed per stepper (a new speed: a new stepper and
/// [`shift_speed`] on the state).
///
/// ```
/// use envsim_ringmodel::{AxleInPlane, AxleMotion, InPlaneModel, InPlaneParams, Integrator,
///     RoadSample, idx};
/// let model = InPlaneModel::new(&InPlaneParams::tno_205_60_r15(), 20.0).unwrap().driven();
/// let limit = model.rk4_step_limit().unwrap();
/// let mut ring = AxleInPlane::new(&model, Integrator::Rk4, 1e-4, limit).unwrap();
/// let mut y = model.equilibrium(0.0).unwrap();
/// let spin = y[idx::OR];
/// // the rim braked below its free-rolling spin: the road pulls the tyre back
/// for _ in 0..200 {
///     ring.step(&mut y, AxleMotion::default(), 0.98 * spin, RoadSample::default(),
///         RoadSample::default()).unwrap();
/// }
/// assert!(ring.forces(&y, AxleMotion::default(), RoadSample::default(), 0.0).fx < 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct AxleInPlane {
    stepper: InPlaneStepper,
}

/// The forces of the in-plane ring on its wheel centre at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InPlaneAxleForces {
    /// Vertical force of the tyre on the wheel centre, N, up (a fixed-axle
    /// run's `f_axle`).
    pub fz: f64,
    /// Fore-aft force of the tyre on the wheel centre, N, forward (a
    /// fixed-axle run's `f_axle_x`).
    pub fx: f64,
    /// Spin moment of the tyre on the rim, N·m, positive spinning it
    /// forward ([`InPlaneModel::rim_torque`]).
    pub my: f64,
    /// Vertical road force on the tyre `F_Z`, N (0 when lifted off).
    pub road: f64,
    /// The tyre's vertical deflection, m ([`InPlaneModel::deflection`]).
    pub deflection: f64,
}

impl AxleInPlane {
    /// A stepper of step `h` (s) with `integrator` on `model` (its speed is
    /// the run's; the rim is made [`InPlaneModel::driven`]); RK4 is refused
    /// beyond `rk4_limit` (the driven model's
    /// [`InPlaneModel::rk4_step_limit`]), a chain without a top link is
    /// refused.
    pub fn new(
        model: &InPlaneModel,
        integrator: Integrator,
        h: f64,
        rk4_limit: f64,
    ) -> Result<Self, Error> {
        if !model.chain().has_top_link() {
            return Err(Error::InvalidParameter {
                key: "top.kind".into(),
                value: f64::NAN,
                reason: "is free: a prescribed wheel centre needs the chain's top link (a fixed top)",
            });
        }
        let model = model.clone().driven();
        Ok(AxleInPlane {
            stepper: InPlaneStepper::with_limit(&model, integrator, h, rk4_limit)?,
        })
    }

    /// The (driven) model.
    pub fn model(&self) -> &InPlaneModel {
        self.stepper.model()
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        self.stepper.dt()
    }

    /// The forward speed of the next steps (m/s, finite, ≥ 0;
    /// [`InPlaneModel::set_motion`]): the caller keeps the step within the
    /// stability limit at that speed and shifts the state ([`shift_speed`]).
    pub fn set_speed(&mut self, speed: f64) -> Result<(), Error> {
        self.stepper.model_mut().set_motion(speed, 0.0)
    }

    /// One step: the wheel centre moving as `axle` (its vertical
    /// displacement from the static position at the start of the step and
    /// its velocity), the rim spinning at `omega` (rad/s), the road linear
    /// in time from `from` to `to` (heights from the reference height).
    /// `y` holds the vertical states from the static position (not from the
    /// wheel centre) and the rim spin `omega` afterwards.
    pub fn step(
        &mut self,
        y: &mut InPlaneState,
        axle: AxleMotion,
        omega: f64,
        from: RoadSample,
        to: RoadSample,
    ) -> Result<(), Error> {
        let h = self.stepper.dt();
        let speed = self.stepper.model().speed();
        self.stepper.model_mut().set_motion(speed, axle.v)?;
        let (zt0, zt1, vt) = (axle.z, axle.z + h * axle.v, axle.v);
        let n = self.stepper.model().chain().n_masses();
        vertical(n, y, -zt0, -vt);
        y[idx::OR] = omega;
        let f = RoadSample {
            w: from.w - zt0,
            beta: from.beta,
        };
        let t = RoadSample {
            w: to.w - zt1,
            beta: to.beta,
        };
        let done = self.stepper.step(y, f, t);
        vertical(n, y, zt1, vt);
        done
    }

    /// The forces on the wheel centre at displacement `axle.z`, velocity
    /// `axle.v`, on the road `road` (from the reference height) rising at
    /// `wdot` (m/s), with the state `y` (as [`AxleInPlane::step`] keeps it).
    pub fn forces(
        &self,
        y: &InPlaneState,
        axle: AxleMotion,
        road: RoadSample,
        wdot: f64,
    ) -> InPlaneAxleForces {
        AxleInPlane::forces_of(self.stepper.model(), y, axle, road, wdot)
    }

    /// [`AxleInPlane::forces`] of `m` (driven or not: the rim's spin is
    /// `y`'s), without a stepper.
    pub fn forces_of(
        m: &InPlaneModel,
        y: &InPlaneState,
        axle: AxleMotion,
        road: RoadSample,
        wdot: f64,
    ) -> InPlaneAxleForces {
        let mut rel = *y;
        vertical(m.chain().n_masses(), &mut rel, -axle.z, -axle.v);
        let w = road.w - axle.z;
        let inp = m.input(w, wdot - axle.v, road.beta);
        let mut dy = [0.0; crate::inplane::MAX_STATES];
        let f = m.deriv(&rel, &inp, road.beta, &mut dy);
        let (fx, fz) = m.axle_forces(&rel, f.fz);
        InPlaneAxleForces {
            fz,
            fx,
            my: m.rim_torque(&rel),
            road: f.fz,
            deflection: m.deflection(&rel, w),
        }
    }
}

/// Adds `dz`, `dv` to the chain's vertical displacements and velocities.
fn vertical(n: usize, y: &mut InPlaneState, dz: f64, dv: f64) {
    y[idx::Z] += dz;
    y[idx::VZ] += dv;
    for j in 0..n - 1 {
        y[idx::ABOVE + 2 * j] += dz;
        y[idx::ABOVE + 2 * j + 1] += dv;
    }
}

/// The wheel centre's forward speed jumps by `dv` (m/s) between two steps:
/// the fore-aft velocities measured from it (the belt's, and the hub's with
/// an axle compliance) drop by `dv`, the velocities over the road being
/// continuous.
pub fn shift_speed(model: &InPlaneModel, y: &mut InPlaneState, dv: f64) {
    y[idx::VX] -= dv;
    if let Some(i) = model.hub_index() {
        y[i + 1] -= dv;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{AxleStepper, InPlaneParams, Method, Model, Rk4, State, TyreParams};

    /// The wheel centre `t` after the host's point `t_k = k H`: a 1 mm,
    /// 25 Hz bounce at those points, linear between them (as a host's
    /// inputs move it).
    fn axle(k: usize, big_h: f64, t: f64) -> AxleMotion {
        let z = |k: usize| 0.001 * (2.0 * std::f64::consts::PI * 25.0 * k as f64 * big_h).sin();
        let v = (z(k + 1) - z(k)) / big_h;
        AxleMotion { z: z(k) + v * t, v }
    }

    const BIG_H: f64 = 1e-3;
    const HOST_STEPS: usize = 40;

    /// The vertical chain's displacements after the run, `m` sub-steps per
    /// host step.
    fn chain(integrator: Integrator, m: usize) -> f64 {
        let model = Model::new(&TyreParams::tno_205_60_r15()).unwrap();
        let limit = model.rk4_step_limit().unwrap();
        let h = BIG_H / m as f64;
        let s = AxleStepper::new(&model, integrator, h, limit).unwrap();
        let mut state = State::rest();
        for k in 0..HOST_STEPS {
            for j in 0..m {
                let at = axle(k, BIG_H, j as f64 * h);
                s.step(&mut state, at, RoadSample::default(), RoadSample::default())
                    .unwrap();
            }
        }
        state.z[..model.n_masses()].iter().sum()
    }

    /// The in-plane belt after the run with the rim braked 2 % below its
    /// free-rolling spin.
    fn ring(integrator: Integrator, m: usize) -> f64 {
        let model = InPlaneModel::new(&InPlaneParams::tno_205_60_r15(), 20.0)
            .unwrap()
            .driven();
        let limit = model.rk4_step_limit().unwrap();
        let h = BIG_H / m as f64;
        let mut s = AxleInPlane::new(&model, integrator, h, limit).unwrap();
        let mut y = model.equilibrium(0.0).unwrap();
        let omega = 0.98 * y[idx::OR];
        for k in 0..HOST_STEPS {
            for j in 0..m {
                let at = axle(k, BIG_H, j as f64 * h);
                s.step(
                    &mut y,
                    at,
                    omega,
                    RoadSample::default(),
                    RoadSample::default(),
                )
                .unwrap();
            }
        }
        s.forces(&y, axle(HOST_STEPS, BIG_H, 0.0), RoadSample::default(), 0.0)
            .fx
    }

    /// Observed orders `log2(e(m) / e(2m))` of the differences from a fine
    /// RK4 reference.
    fn orders(
        run: &dyn Fn(Integrator, usize) -> f64,
        integrator: Integrator,
        ms: &[usize],
    ) -> Vec<f64> {
        let reference = run(Integrator::Rk4, 256);
        let e: Vec<f64> = ms
            .iter()
            .map(|&m| (run(integrator, m) - reference).abs())
            .collect();
        e.windows(2).map(|p| (p[0] / p[1]).log2()).collect()
    }

    #[test]
    fn rk4_and_the_trapezoidal_rule_converge_at_their_orders_below_a_moving_axle() {
        for (name, run) in [
            ("chain", &chain as &dyn Fn(Integrator, usize) -> f64),
            ("ring", &ring),
        ] {
            let rk4 = orders(run, Integrator::Rk4, &[8, 16, 32]);
            let imp = orders(run, Integrator::Implicit, &[8, 16, 32, 64]);
            eprintln!("{name}: observed orders rk4 {rk4:?}, trapezoidal {imp:?}");
            assert!(
                rk4.iter().all(|p| (3.5..4.5).contains(p)),
                "{name} rk4: {rk4:?}"
            );
            assert!(
                imp.iter().all(|p| (1.8..2.2).contains(p)),
                "{name} trapezoidal: {imp:?}"
            );
        }
    }

    #[test]
    fn an_axle_at_rest_is_the_fixed_axle() {
        // the vertical chain: RK4 and the trapezoidal rule, bit for bit
        let model = Model::new(&TyreParams::tno_205_60_r15()).unwrap();
        let limit = model.rk4_step_limit().unwrap();
        let bump = RoadSample {
            w: 0.002,
            beta: 0.1,
        };
        for integrator in [Integrator::Rk4, Integrator::Implicit] {
            let s = AxleStepper::new(&model, integrator, 1e-4, limit).unwrap();
            let (mut a, mut b) = (State::rest(), State::rest());
            s.step(&mut a, AxleMotion::default(), RoadSample::default(), bump)
                .unwrap();
            match integrator {
                Integrator::Rk4 => {
                    Rk4::new(&model, 1e-4)
                        .unwrap()
                        .step(&mut b, RoadSample::default(), bump)
                }
                _ => crate::Implicit::new(&model, 1e-4).unwrap().step(
                    &mut b,
                    RoadSample::default(),
                    bump,
                ),
            }
            .unwrap();
            assert_eq!(a, b, "{integrator:?}");
        }
        // the in-plane ring with the rim at its spin: a rim too heavy to
        // change it (its Ω̇_r h is below the last bit of Ω_r)
        let mut p = InPlaneParams::tno_205_60_r15();
        p.rim_iyy = 1e30;
        let free = InPlaneModel::new(&p, 20.0).unwrap();
        let fixed = InPlaneStepper::new(&free, Integrator::Rk4, 1e-4).unwrap();
        let limit = free.clone().driven().rk4_step_limit().unwrap();
        let mut s = AxleInPlane::new(&free, Integrator::Rk4, 1e-4, limit).unwrap();
        let (mut a, mut b) = (
            free.equilibrium(0.1).unwrap(),
            free.equilibrium(0.1).unwrap(),
        );
        let omega = a[idx::OR];
        let tilt = RoadSample { w: 0.0, beta: 0.1 };
        for _ in 0..50 {
            s.step(&mut a, AxleMotion::default(), omega, tilt, bump)
                .unwrap();
            fixed.step(&mut b, tilt, bump).unwrap();
        }
        assert_eq!(b[idx::OR], omega);
        assert_eq!(a[..free.n_states()], b[..free.n_states()]);
    }
}
