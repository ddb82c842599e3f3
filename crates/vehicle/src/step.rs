//! RK4 on the whole vehicle (body, seat and every corner's chain in one
//! step), its stability guard, and the streaming simulation.

use envsim_ringmodel::{
    CornerForces, CornerRoad, InPlaneCornerForces, RoadSample, long, rk4_amplification,
};

use crate::Error;
use crate::implicit::Trapezoidal;
use crate::model::{
    MAX_CORNERS, N_DOF, N_LONG_ALL, Vehicle, VehicleState, chunk, corner_dof, long_chunk,
};
use crate::ring::TrapezoidalLong;

/// The forces at the end of a step: every corner's, the in-plane corners'
/// own, the accelerations.
pub(crate) type StepOut = (
    [CornerForces; MAX_CORNERS],
    [InPlaneCornerForces; MAX_CORNERS],
    [f64; N_DOF],
);

impl Vehicle {
    /// The largest stable RK4 step, s: the smallest over the eigenvalues `λ`
    /// of the linearised vehicle's state matrix (the stiffest mode with the
    /// vehicle attached) of the step where `|R(λh)|` reaches 1, and over each
    /// corner's own [`envsim_ringmodel::Model::rk4_step_limit`] (which covers
    /// the contact law's stiffest tangent, the slope and bottoming).
    ///
    /// A linearisation that is not finite (extreme parameters) or whose
    /// eigenvalues do not converge within a bounded number of sweeps is an
    /// error ([`Error::Eigen`]), never a hang.
    pub fn rk4_step_limit(&self) -> Result<f64, Error> {
        let a = self.state_matrix();
        let n = a.nrows() / 2;
        if !a.iter().all(|v| v.is_finite()) {
            return Err(Error::Eigen);
        }
        let eig = nalgebra::Schur::try_new(a, f64::EPSILON, 100 * 4 * n)
            .ok_or(Error::Eigen)?
            .complex_eigenvalues();
        let stable = |h: f64| {
            eig.iter()
                .all(|l| rk4_amplification(l.re * h, l.im * h) <= 1.0 + 1e-13)
        };
        let mut hi = 1e-6;
        while stable(hi) && hi < 1.0 {
            hi *= 2.0;
        }
        let mut lo = 0.0;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if stable(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let mut limit = lo;
        for c in self.corners() {
            let own = match &c.ring {
                Some(r) => r.rk4_step_limit(),
                None => c.model.rk4_step_limit(),
            }
            .map_err(|source| Error::Tyre {
                wheel: c.name.to_string(),
                source,
            })?;
            limit = limit.min(own);
        }
        Ok(limit)
    }

    /// One classic RK4 step of `h` seconds, the road under each corner
    /// linear in time from `from` to `to` (mid-point at the middle stages,
    /// `ẇ = Δw/h`), as `envsim-ringmodel`'s RK4. Returns the corner forces at
    /// the end of the step and the accelerations there.
    pub fn rk4_step(
        &self,
        s: &mut VehicleState,
        h: f64,
        from: &[RoadSample],
        to: &[RoadSample],
    ) -> ([CornerForces; MAX_CORNERS], [f64; N_DOF]) {
        let (f, _, a) = if self.has_in_plane() {
            self.rk4_impl::<true>(s, h, from, to)
        } else {
            self.rk4_impl::<false>(s, h, from, to)
        };
        (f, a)
    }

    /// [`Vehicle::rk4_step`] also returning the in-plane corners' forces.
    pub(crate) fn rk4_step_long(
        &self,
        s: &mut VehicleState,
        h: f64,
        from: &[RoadSample],
        to: &[RoadSample],
    ) -> StepOut {
        if self.has_in_plane() {
            self.rk4_impl::<true>(s, h, from, to)
        } else {
            self.rk4_impl::<false>(s, h, from, to)
        }
    }

    /// RK4 on `(q, u)` and, with `IP`, on the longitudinal states `l` stage
    /// for stage (the in-plane quarter car's RK4 on its first-order state).
    #[inline(always)]
    fn rk4_impl<const IP: bool>(
        &self,
        s: &mut VehicleState,
        h: f64,
        from: &[RoadSample],
        to: &[RoadSample],
    ) -> StepOut {
        let [r0, rm, r1] = corner_roads(from, to, h, self.corners().len());
        let (q0, u0, l0) = (s.q, s.u, s.l);
        let mut f = [CornerForces { fz: 0.0, top: 0.0 }; MAX_CORNERS];
        let mut rf = [InPlaneCornerForces::default(); MAX_CORNERS];
        let mut a1 = [0.0; N_DOF];
        let mut a2 = [0.0; N_DOF];
        let mut a3 = [0.0; N_DOF];
        let mut a4 = [0.0; N_DOF];
        let mut d1 = [0.0; N_LONG_ALL];
        let mut d2 = [0.0; N_LONG_ALL];
        let mut d3 = [0.0; N_LONG_ALL];
        let mut d4 = [0.0; N_LONG_ALL];
        let mut qt = q0;
        let mut ut = u0;
        let mut lt = l0;
        let nl = if IP { N_LONG_ALL } else { 0 };
        self.accel_impl::<IP>(&q0, &u0, &l0, &r0, &mut a1, &mut d1, &mut f, &mut rf);
        for j in 0..N_DOF {
            qt[j] = q0[j] + 0.5 * h * u0[j];
            ut[j] = u0[j] + 0.5 * h * a1[j];
        }
        for j in 0..nl {
            lt[j] = l0[j] + 0.5 * h * d1[j];
        }
        let u2 = ut;
        self.accel_impl::<IP>(&qt, &u2, &lt, &rm, &mut a2, &mut d2, &mut f, &mut rf);
        for j in 0..N_DOF {
            qt[j] = q0[j] + 0.5 * h * u2[j];
            ut[j] = u0[j] + 0.5 * h * a2[j];
        }
        for j in 0..nl {
            lt[j] = l0[j] + 0.5 * h * d2[j];
        }
        let u3 = ut;
        self.accel_impl::<IP>(&qt, &u3, &lt, &rm, &mut a3, &mut d3, &mut f, &mut rf);
        for j in 0..N_DOF {
            qt[j] = q0[j] + h * u3[j];
            ut[j] = u0[j] + h * a3[j];
        }
        for j in 0..nl {
            lt[j] = l0[j] + h * d3[j];
        }
        let u4 = ut;
        self.accel_impl::<IP>(&qt, &u4, &lt, &r1, &mut a4, &mut d4, &mut f, &mut rf);
        for j in 0..N_DOF {
            s.q[j] = q0[j] + h / 6.0 * (u0[j] + 2.0 * u2[j] + 2.0 * u3[j] + u4[j]);
            s.u[j] = u0[j] + h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
        }
        for j in 0..nl {
            s.l[j] = l0[j] + h / 6.0 * (d1[j] + 2.0 * d2[j] + 2.0 * d3[j] + d4[j]);
        }
        s.t += h;
        let mut a = [0.0; N_DOF];
        self.accel_impl::<IP>(&s.q, &s.u, &s.l, &r1, &mut a, &mut d1, &mut f, &mut rf);
        (f, rf, a)
    }
}

/// The road under each corner at the start, the middle and the end of a step
/// of `h` seconds, linear in time (`ẇ = Δw/h`).
pub(crate) fn corner_roads(
    from: &[RoadSample],
    to: &[RoadSample],
    h: f64,
    nc: usize,
) -> [[CornerRoad; MAX_CORNERS]; 3] {
    let mut r = [[CornerRoad::default(); MAX_CORNERS]; 3];
    for i in 0..nc {
        let wdot = (to[i].w - from[i].w) / h;
        r[0][i] = CornerRoad {
            w: from[i].w,
            wdot,
            beta: from[i].beta,
        };
        r[1][i] = CornerRoad {
            w: 0.5 * (from[i].w + to[i].w),
            wdot,
            beta: 0.5 * (from[i].beta + to[i].beta),
        };
        r[2][i] = CornerRoad {
            w: to[i].w,
            wdot,
            beta: to[i].beta,
        };
    }
    r
}

/// One output row (SPEC §14 columns).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleRow {
    /// Time, s.
    pub t: f64,
    /// Body heave, m.
    pub z_body: f64,
    /// Pitch, rad (nose up).
    pub theta: f64,
    /// Roll, rad (left up).
    pub phi: f64,
    /// Body heave acceleration, m/s².
    pub a_body: f64,
    /// Pitch angular acceleration `θ̈`, rad/s² (nose up; small angles).
    pub theta_dd: f64,
    /// Roll angular acceleration `φ̈`, rad/s² (left up; 0 for the half car).
    pub phi_dd: f64,
    /// Seat acceleration, m/s² (0 without a seat).
    pub a_seat: f64,
    /// Road force per corner, N.
    pub fz: [f64; MAX_CORNERS],
    /// Suspension travel per corner (compression positive), m.
    pub travel: [f64; MAX_CORNERS],
    /// Tyre deflection per corner (the rim's, from the unloaded radius), m.
    pub deflection: [f64; MAX_CORNERS],
    /// With the in-plane ring: the horizontal road force `F_X` per corner,
    /// N (forward positive; 0 with the vertical tyre).
    pub fx: [f64; MAX_CORNERS],
    /// With the in-plane ring: the transient slip `κ' = u/σ` per corner.
    pub slip: [f64; MAX_CORNERS],
    /// With the in-plane ring: the rim spin `Ω_r` per corner, rad/s.
    pub omega: [f64; MAX_CORNERS],
}

impl VehicleRow {
    /// Vertical displacement and acceleration (m, m/s²) of the body point
    /// `x` ahead of and `y` left of the centre of mass, small angles (SPEC
    /// §14's body point `z + x θ + y φ`): `(z_body + x θ + y φ,
    /// a_body + x θ̈ + y φ̈)`. At the centre of mass these are `z_body` and
    /// `a_body`; the half car has `φ = φ̈ = 0`.
    #[inline]
    pub fn at_point(&self, x: f64, y: f64) -> (f64, f64) {
        (
            self.z_body + (x * self.theta + y * self.phi),
            self.a_body + (x * self.theta_dd + y * self.phi_dd),
        )
    }
}

/// Streaming simulation: one row per pushed set of corner road samples.
#[derive(Debug, Clone)]
pub struct VehicleSim {
    vehicle: Vehicle,
    dt: f64,
    state: VehicleState,
    prev: Option<[RoadSample; MAX_CORNERS]>,
    implicit: Option<Trapezoidal>,
    implicit_long: Option<TrapezoidalLong>,
    base: [f64; MAX_CORNERS],
    index: u64,
}

impl VehicleSim {
    /// RK4 of step `dt` (one step per pushed sample), refused beyond
    /// [`Vehicle::rk4_step_limit`].
    pub fn new(vehicle: Vehicle, dt: f64) -> Result<Self, Error> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidOption {
                name: "dt",
                value: dt,
                reason: "must be a finite number > 0",
            });
        }
        let limit = vehicle.rk4_step_limit()?;
        if dt > limit {
            return Err(Error::Rk4Unstable { dt, limit });
        }
        Ok(VehicleSim {
            state: vehicle.rest_state(),
            vehicle,
            dt,
            prev: None,
            implicit: None,
            implicit_long: None,
            base: [0.0; MAX_CORNERS],
            index: 0,
        })
    }

    /// The trapezoidal rule ([`Trapezoidal`], A-stable: no step limit) of
    /// step `dt` instead of RK4.
    pub fn implicit(vehicle: Vehicle, dt: f64) -> Result<Self, Error> {
        let (implicit, implicit_long) = if vehicle.has_in_plane() {
            (None, Some(TrapezoidalLong::new(&vehicle, dt)?))
        } else {
            (Some(Trapezoidal::new(&vehicle, dt)?), None)
        };
        Ok(VehicleSim {
            state: vehicle.rest_state(),
            vehicle,
            dt,
            prev: None,
            implicit,
            implicit_long,
            base: [0.0; MAX_CORNERS],
            index: 0,
        })
    }

    /// Starts from `state` instead of rest (before the first push).
    pub fn with_state(mut self, state: VehicleState) -> Self {
        self.state = state;
        self
    }

    /// The state.
    pub fn state(&self) -> &VehicleState {
        &self.state
    }

    /// The vehicle.
    pub fn vehicle(&self) -> &Vehicle {
        &self.vehicle
    }

    /// Pushes the road sample under every corner (heights absolute: the
    /// first sample of each corner is its reference height).
    pub fn push(&mut self, samples: &[RoadSample]) -> Result<VehicleRow, Error> {
        let nc = self.vehicle.corners().len();
        if samples.len() != nc {
            return Err(Error::WheelCount {
                expected: nc,
                got: samples.len(),
            });
        }
        let mut rel = [RoadSample::default(); MAX_CORNERS];
        for i in 0..nc {
            if !(samples[i].w.is_finite() && samples[i].beta.is_finite()) {
                return Err(Error::NonFiniteInput {
                    wheel: self.vehicle.corners()[i].name,
                    index: self.index,
                });
            }
            if self.prev.is_none() {
                self.base[i] = samples[i].w;
            }
            rel[i] = RoadSample {
                w: samples[i].w - self.base[i],
                beta: samples[i].beta,
            };
        }
        let (f, rf, a) = match self.prev {
            None => {
                let mut a = [0.0; N_DOF];
                let mut f = [CornerForces { fz: 0.0, top: 0.0 }; MAX_CORNERS];
                let mut rf = [InPlaneCornerForces::default(); MAX_CORNERS];
                let mut dl = [0.0; N_LONG_ALL];
                let mut roads = [CornerRoad::default(); MAX_CORNERS];
                for i in 0..nc {
                    roads[i] = CornerRoad {
                        w: rel[i].w,
                        wdot: 0.0,
                        beta: rel[i].beta,
                    };
                }
                let s = &self.state;
                if self.vehicle.has_in_plane() {
                    self.vehicle
                        .accel_long(&s.q, &s.u, &s.l, &roads, &mut a, &mut dl, &mut f, &mut rf);
                } else {
                    self.vehicle.accel(&s.q, &s.u, &roads, &mut a, &mut f);
                }
                (f, rf, a)
            }
            Some(p) => match (&self.implicit, &self.implicit_long) {
                (Some(t), _) => {
                    let (f, a) = t.step(&self.vehicle, &mut self.state, &p[..nc], &rel[..nc])?;
                    (f, [InPlaneCornerForces::default(); MAX_CORNERS], a)
                }
                (_, Some(t)) => t.step(&self.vehicle, &mut self.state, &p[..nc], &rel[..nc])?,
                _ => self
                    .vehicle
                    .rk4_step_long(&mut self.state, self.dt, &p[..nc], &rel[..nc]),
            },
        };
        self.prev = Some(rel);
        self.index += 1;
        if self
            .state
            .q
            .iter()
            .chain(self.state.u.iter())
            .chain(self.state.l.iter())
            .any(|v| !v.is_finite())
        {
            return Err(Error::NonFinite { t: self.state.t });
        }
        Ok(self.row(&f, &rf, &a, &rel))
    }

    fn row(
        &self,
        f: &[CornerForces; MAX_CORNERS],
        rf: &[InPlaneCornerForces; MAX_CORNERS],
        a: &[f64; N_DOF],
        rel: &[RoadSample; MAX_CORNERS],
    ) -> VehicleRow {
        let v = &self.vehicle;
        let s = &self.state;
        let nc = v.corners().len();
        let mut row = VehicleRow {
            t: s.t,
            z_body: s.q[0],
            theta: s.q[1],
            phi: s.q[2],
            a_body: a[0],
            theta_dd: a[1],
            phi_dd: a[2],
            a_seat: a[crate::model::SEAT],
            fz: [0.0; MAX_CORNERS],
            travel: [0.0; MAX_CORNERS],
            deflection: [0.0; MAX_CORNERS],
            fx: [0.0; MAX_CORNERS],
            slip: [0.0; MAX_CORNERS],
            omega: [0.0; MAX_CORNERS],
        };
        for i in 0..nc {
            row.fz[i] = f[i].fz;
            row.travel[i] = v.travel(&s.q, i);
            let c = &v.corners()[i];
            row.deflection[i] = c
                .model
                .tyre_deflection(chunk(&s.q, corner_dof(i, 0)), rel[i].w);
            if c.ring.is_some() {
                row.fx[i] = rf[i].fx;
                row.slip[i] = rf[i].slip;
                row.omega[i] = long_chunk(&s.l, i)[long::OR];
            }
        }
        row
    }
}
