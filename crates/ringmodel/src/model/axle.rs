//! The chain below a prescribed wheel centre: the top of a fixed-top chain
//! ([`crate::TopKind::Fixed`]) moves as a host says (a co-simulation host,
//! the FMU), and the chain is integrated below it with the forces of this
//! crate written once ([`Model::corner_accel`]'s contact law, bottoming
//! and lift-off). A wheel centre at rest is the fixed axle: [`AxleRk4`]
//! then equals [`crate::Rk4`] bit for bit.

use super::{Input, Model, State};
use crate::Error;
use crate::params::MAX_MASSES;
use crate::step::{Implicit, Integrator, Method, RoadSample};

/// The wheel centre over one step: its displacement from its static
/// position at the start of the step (m, up) and its velocity (m/s),
/// constant over the step (the centre moves linearly in time).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxleMotion {
    /// Displacement at the start of the step, m.
    pub z: f64,
    /// Velocity over the step, m/s.
    pub v: f64,
}

/// The forces of a chain below a wheel centre at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxleForces {
    /// Vertical road force, N (0 when lifted off; contact link plus bottoming).
    pub road: f64,
    /// Force the tyre applies to the wheel centre, N, up (the top link's,
    /// compression positive, plus bottoming when the rim is the wheel
    /// centre): what a fixed-axle run calls `f_axle`.
    pub axle: f64,
    /// Whole-tyre deflection `ρ = ρ_0 + w − z_rim`, m, the rim at the wheel
    /// centre when the chain has no rim mass ([`Model::tyre_deflection`]).
    pub deflection: f64,
}

impl Model {
    /// Accelerations below a wheel centre at displacement `zt`, velocity
    /// `vt`; returns the vertical road force. When the rim is the wheel
    /// centre itself (no rim mass), bottoming acts between the wheel centre
    /// and the road, so its deflection is measured from `zt`.
    #[inline(always)]
    fn accel_axle(
        &self,
        z: &[f64; MAX_MASSES],
        v: &[f64; MAX_MASSES],
        inp: &Input,
        zt: f64,
        vt: f64,
        a: &mut [f64; MAX_MASSES],
    ) -> f64 {
        if self.rim.is_some() || self.btm.is_none() {
            return self.accel_below(z, v, inp, zt, vt, 0.0, a);
        }
        let n = self.n;
        let mut fz = self.contact_force(z[n - 1], v[n - 1], inp);
        self.net_forces_below(z, v, fz, zt, vt, 0.0, a);
        fz += self.bottoming_added(z, inp.w - zt, fz);
        for j in 0..n {
            a[j] *= self.inv_m[j];
        }
        fz
    }

    /// The forces at displacements `z`, velocities `v` (from the static
    /// equilibrium) below a wheel centre at displacement `zt` and velocity
    /// `vt`, on the road `w` (from the reference height), `wdot`, slope
    /// `beta`. With `zt = vt = 0` these are a fixed-axle run's `fz` and
    /// `f_axle`. Needs a fixed top ([`Model::has_top_link`]).
    ///
    /// ```
    /// use envsim_ringmodel::{Model, TyreParams, MAX_MASSES};
    /// let m = Model::new(&TyreParams::tno_205_60_r15()).unwrap();
    /// let (z, v) = ([0.0; MAX_MASSES], [0.0; MAX_MASSES]);
    /// let rest = m.axle_forces(0.0, 0.0, &z, &v, 0.0, 0.0, 0.0);
    /// assert_eq!((rest.road, rest.axle), (4000.0, m.static_top_force()));
    /// // the wheel centre 1 mm down: the sidewall pushes it up harder
    /// assert!(m.axle_forces(-0.001, 0.0, &z, &v, 0.0, 0.0, 0.0).axle > rest.axle);
    /// ```
    #[allow(clippy::too_many_arguments)]
    pub fn axle_forces(
        &self,
        zt: f64,
        vt: f64,
        z: &[f64; MAX_MASSES],
        v: &[f64; MAX_MASSES],
        w: f64,
        wdot: f64,
        beta: f64,
    ) -> AxleForces {
        let inp = self.input(w, wdot, beta);
        let mut a = [0.0; MAX_MASSES];
        let road = self.accel_axle(z, v, &inp, zt, vt, &mut a);
        let deflection = match self.rim {
            Some(_) => self.tyre_deflection(z, w),
            None => self.tyre_deflection(z, w - zt),
        };
        let mut axle = self.f_link0[0] + self.k[0] * (z[0] - zt) + self.c[0] * (v[0] - vt);
        if self.rim.is_none() && self.btm.is_some() {
            let n = self.n;
            let fc = self.contact_force(z[n - 1], v[n - 1], &inp);
            axle += self.bottoming_added(z, inp.w - zt, fc);
        }
        AxleForces {
            road,
            axle,
            deflection,
        }
    }
}

/// Classic RK4 (the table of [`crate::Rk4`]) of a fixed-top chain whose top,
/// the wheel centre, moves as prescribed ([`AxleMotion`]) while the road
/// goes linearly in time from one sample to the next. A wheel centre at
/// rest gives [`crate::Rk4`]'s step exactly.
///
/// ```
/// use envsim_ringmodel::{AxleMotion, AxleRk4, Method, Model, Rk4, RoadSample, State, TyreParams};
/// let model = Model::new(&TyreParams::tno_205_60_r15()).unwrap();
/// let (axle, rk4) = (AxleRk4::new(&model, 1e-4).unwrap(), Rk4::new(&model, 1e-4).unwrap());
/// let (mut a, mut b) = (State::rest(), State::rest());
/// let bump = RoadSample { w: 0.002, beta: 0.1 };
/// axle.step(&mut a, AxleMotion::default(), RoadSample::default(), bump).unwrap();
/// rk4.step(&mut b, RoadSample::default(), bump).unwrap();
/// assert_eq!(a, b);
/// ```
#[derive(Debug, Clone)]
pub struct AxleRk4 {
    model: Model,
    h: f64,
}

impl AxleRk4 {
    /// RK4 of step `h` (s) below a moving wheel centre: refused beyond the
    /// stability limit ([`Error::Rk4Unstable`]) and for a chain without a
    /// top link (a free top, [`Error::InvalidParameter`] `top.kind`), and
    /// a contact law no residual spring follows at the model's speed.
    pub fn new(model: &Model, h: f64) -> Result<Self, Error> {
        let limit = if h.is_finite() && h > 0.0 {
            model.rk4_step_limit()?
        } else {
            f64::INFINITY
        };
        AxleRk4::with_limit(model, h, limit)
    }

    /// [`AxleRk4::new`] with the model's stability limit `limit` (s,
    /// [`Model::rk4_step_limit`]) already known: no eigen decomposition, so
    /// a host that changes its step pays the limit once per model.
    pub fn with_limit(model: &Model, h: f64, limit: f64) -> Result<Self, Error> {
        if !model.has_top_link() {
            return Err(Error::InvalidParameter {
                key: "top.kind".into(),
                value: f64::NAN,
                reason: "is free: a prescribed wheel centre needs the chain's top link (a fixed top)",
            });
        }
        crate::step::check_dt(h)?;
        if h > limit {
            return Err(Error::Rk4Unstable { dt: h, limit });
        }
        model.check_law()?;
        Ok(AxleRk4 {
            model: model.clone(),
            h,
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        self.h
    }

    /// Advances `state` (and its time) by one step with the wheel centre
    /// moving as `axle` and the road linear in time from `from` to `to`;
    /// errors on a non-finite state ([`Error::NonFinite`]).
    pub fn step(
        &self,
        state: &mut State,
        axle: AxleMotion,
        from: RoadSample,
        to: RoadSample,
    ) -> Result<(), Error> {
        let h = self.h;
        let wdot = (to.w - from.w) / h;
        let m = &self.model;
        let n = m.n;
        let in0 = m.input(from.w, wdot, from.beta);
        let in1 = m.input(to.w, wdot, to.beta);
        let inm = m.input(0.5 * (from.w + to.w), wdot, 0.5 * (from.beta + to.beta));
        let (zt0, ztm, zt1, vt) = (
            axle.z,
            axle.z + 0.5 * h * axle.v,
            axle.z + h * axle.v,
            axle.v,
        );
        let (z0, v0) = (state.z, state.v);
        let mut a1 = [0.0; MAX_MASSES];
        let mut a2 = [0.0; MAX_MASSES];
        let mut a3 = [0.0; MAX_MASSES];
        let mut a4 = [0.0; MAX_MASSES];
        let mut zt = [0.0; MAX_MASSES];
        let mut vs = [0.0; MAX_MASSES];
        m.accel_axle(&z0, &v0, &in0, zt0, vt, &mut a1);
        for j in 0..n {
            zt[j] = z0[j] + 0.5 * h * v0[j];
            vs[j] = v0[j] + 0.5 * h * a1[j];
        }
        let v2 = vs;
        m.accel_axle(&zt, &v2, &inm, ztm, vt, &mut a2);
        for j in 0..n {
            zt[j] = z0[j] + 0.5 * h * v2[j];
            vs[j] = v0[j] + 0.5 * h * a2[j];
        }
        let v3 = vs;
        m.accel_axle(&zt, &v3, &inm, ztm, vt, &mut a3);
        for j in 0..n {
            zt[j] = z0[j] + h * v3[j];
            vs[j] = v0[j] + h * a3[j];
        }
        let v4 = vs;
        m.accel_axle(&zt, &v4, &in1, zt1, vt, &mut a4);
        for j in 0..n {
            state.z[j] = z0[j] + h / 6.0 * (v0[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
            state.v[j] = v0[j] + h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
        }
        state.contact = m.contact_force(state.z[n - 1], state.v[n - 1], &in1) > 0.0;
        state.t += h;
        if (0..n).any(|j| !(state.z[j].is_finite() && state.v[j].is_finite())) {
            return Err(Error::NonFinite { t: state.t });
        }
        Ok(())
    }
}

/// The project's integrators below a prescribed wheel centre: [`AxleRk4`],
/// or the trapezoidal rule ([`Implicit`]) in the wheel centre's frame.
/// Within a step the wheel centre moves at a constant velocity, so that
/// frame is inertial: the chain's displacements and velocities measured
/// from the wheel centre obey the fixed-axle equations on the road height
/// relative to it (`w − z_t`, linear in time over the step). The trapezoidal
/// step is [`Implicit`]'s on those, with its contact active set; a wheel
/// centre at rest is [`Implicit`]'s step bit for bit.
///
/// ```
/// use envsim_ringmodel::{AxleMotion, AxleStepper, Implicit, Integrator, Method, Model,
///     RoadSample, State, TyreParams};
/// let model = Model::new(&TyreParams::tno_205_60_r15()).unwrap();
/// let limit = model.rk4_step_limit().unwrap();
/// let imp = AxleStepper::new(&model, Integrator::Implicit, 1e-3, limit).unwrap();
/// let (mut a, mut b) = (State::rest(), State::rest());
/// let bump = RoadSample { w: 0.002, beta: 0.1 };
/// imp.step(&mut a, AxleMotion::default(), RoadSample::default(), bump).unwrap();
/// Implicit::new(&model, 1e-3).unwrap().step(&mut b, RoadSample::default(), bump).unwrap();
/// assert_eq!(a.z, b.z);
/// ```
#[derive(Debug, Clone)]
pub enum AxleStepper {
    /// Classic RK4 below the moving wheel centre.
    Rk4(AxleRk4),
    /// The trapezoidal rule in the wheel centre's frame.
    Implicit(Implicit),
}

impl AxleStepper {
    /// A stepper of step `h` (s) with `integrator` (`rk4` within `rk4_limit`,
    /// the model's [`Model::rk4_step_limit`]; `implicit` at any step; the
    /// exact discretisation is refused: the top moves). Needs a fixed top.
    pub fn new(
        model: &Model,
        integrator: Integrator,
        h: f64,
        rk4_limit: f64,
    ) -> Result<Self, Error> {
        match integrator {
            Integrator::Rk4 => Ok(AxleStepper::Rk4(AxleRk4::with_limit(model, h, rk4_limit)?)),
            Integrator::Implicit => {
                // the same checks as RK4's but the stability limit
                AxleRk4::with_limit(model, h, f64::INFINITY)?;
                Ok(AxleStepper::Implicit(Implicit::new(model, h)?))
            }
            Integrator::Exact => Err(Error::ExactNotApplicable {
                t: 0.0,
                reason: "(below a moving wheel centre)",
            }),
        }
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        match self {
            AxleStepper::Rk4(r) => r.dt(),
            AxleStepper::Implicit(i) => i.dt(),
        }
    }

    /// Advances `state` (and its time) by one step, the wheel centre moving
    /// as `axle`, the road linear in time from `from` to `to`.
    pub fn step(
        &self,
        state: &mut State,
        axle: AxleMotion,
        from: RoadSample,
        to: RoadSample,
    ) -> Result<(), Error> {
        let imp = match self {
            AxleStepper::Rk4(r) => return r.step(state, axle, from, to),
            AxleStepper::Implicit(i) => i,
        };
        let h = imp.dt();
        let n = imp.model().n;
        let (zt0, zt1, vt) = (axle.z, axle.z + h * axle.v, axle.v);
        let mut rel = *state;
        for j in 0..n {
            rel.z[j] -= zt0;
            rel.v[j] -= vt;
        }
        let (f, t) = (
            RoadSample {
                w: from.w - zt0,
                beta: from.beta,
            },
            RoadSample {
                w: to.w - zt1,
                beta: to.beta,
            },
        );
        imp.step(&mut rel, f, t)?;
        for j in 0..n {
            state.z[j] = rel.z[j] + zt1;
            state.v[j] = rel.v[j] + vt;
        }
        state.contact = rel.contact;
        state.t = rel.t;
        Ok(())
    }
}
