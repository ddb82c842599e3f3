//! The in-plane rigid ring on every corner ([`Vehicle::with_in_plane`]):
//! its longitudinal states, the first-order state matrix of the whole car
//! (the RK4 guard and the damped modes), the trapezoidal rule over every
//! state, and the labels of the belt's in-plane modes.
//!
//! Each corner's chain (unsprung mass on the suspension, the tyre's masses,
//! the contact) carries the in-plane ring of `envsim-ringmodel`
//! ([`envsim_ringmodel::InPlaneModel::corner_accel`]): the belt's fore-aft
//! and wind-up motion on the sidewall, the belt and the free-rolling rim's
//! spins (no drive or brake torque), the contact's slip with first-order
//! relaxation, optionally the unsprung mass (the hub) on a fore-aft axle
//! compliance to the body. The body moves forward at the constant speed `V`
//! (SPEC §14): the fore-aft forces on the body (`f_axle_x` of the quarter
//! car) are reaction forces of that prescribed motion, their pitch moment is
//! not modelled (no height of the centre of mass in the parameters), and the
//! wheel centre's fore-aft position does not follow the body's pitch (small
//! angles).

use envsim_ringmodel::{
    CornerForces, CornerRoad, InPlaneCornerForces, InPlaneModel, InPlaneParams, N_LONG, RoadSample,
    long,
};
use nalgebra::{Complex, DMatrix, DVectorViewMut};

use crate::Error;
use crate::damped::DampedMode;
use crate::model::{MAX_CORNERS, N_DOF, N_LONG_ALL, Vehicle, VehicleState};
use crate::step::{StepOut, corner_roads};

/// The in-plane groups of a mode's label.
const GROUPS: [&str; 3] = ["tyre belt fore-aft", "tyre belt wind-up", "tyre rim spin"];
/// The axles of a mode's label.
const AXLES: [&str; 2] = ["front", "rear"];

impl Vehicle {
    /// The same vehicle with the in-plane ring on every corner at the
    /// forward speed `speed` (m/s): the ring's parameters `base` (belt
    /// inertia, `FREQ_LONG`, `FREQ_WINDUP`, slip law, effective radius,
    /// relaxation length, axle compliance) on each corner's own chain, which
    /// replaces [`Corner::model`](crate::Corner::model) (the ring's chain is
    /// built as [`envsim_ringmodel::InPlaneModel::new`] builds it: the
    /// vertical law at `speed`, as [`Vehicle::at_speed`]). A refusal names
    /// the wheel ([`Error::Tyre`]).
    pub fn with_in_plane(mut self, base: &InPlaneParams, speed: f64) -> Result<Self, Error> {
        for c in &mut self.corners {
            let mut p = base.clone();
            p.tyre = c.model.params().clone();
            let ring = InPlaneModel::new(&p, speed).map_err(|source| Error::Tyre {
                wheel: c.name.into(),
                source,
            })?;
            c.model = ring.chain().clone();
            c.ring = Some(ring);
        }
        Ok(self)
    }

    /// Whether the corners carry the in-plane ring.
    pub fn has_in_plane(&self) -> bool {
        self.corners.iter().any(|c| c.ring.is_some())
    }

    /// The static equilibrium with every in-plane corner in steady free
    /// rolling on a flat road ([`envsim_ringmodel::InPlaneModel::rest`]);
    /// [`VehicleState::rest`] for the vertical tyre.
    pub fn rest_state(&self) -> VehicleState {
        let mut s = VehicleState::rest();
        for (i, c) in self.corners.iter().enumerate() {
            if let Some(r) = &c.ring {
                s.l[N_LONG * i..N_LONG * (i + 1)].copy_from_slice(&r.long_state(&r.rest()));
            }
        }
        s
    }

    /// The longitudinal states in use: indices into [`VehicleState::l`]
    /// (six per in-plane corner, two more with an axle compliance).
    pub fn active_long(&self) -> Vec<usize> {
        let mut v = Vec::new();
        for (i, c) in self.corners.iter().enumerate() {
            if let Some(r) = &c.ring {
                let k = if r.hub_index().is_some() { 8 } else { 6 };
                v.extend((0..k).map(|j| N_LONG * i + j));
            }
        }
        v
    }

    /// The state matrix of `ẋ = A x`, `x = [q; q̇; l]` over
    /// [`Vehicle::active_dofs`] and [`Vehicle::active_long`], by central
    /// differences of [`Vehicle::accel_long`] about
    /// [`Vehicle::rest_state`] on a flat road.
    pub fn long_state_matrix(&self) -> DMatrix<f64> {
        let dofs = self.active_dofs();
        let ls = self.active_long();
        let (nd, nl) = (dofs.len(), ls.len());
        let n = 2 * nd + nl;
        let rest = self.rest_state();
        let mut a = DMatrix::zeros(n, n);
        let roads = [CornerRoad::default(); MAX_CORNERS];
        let eval = |s: &VehicleState| {
            let mut acc = [0.0; N_DOF];
            let mut dl = [0.0; N_LONG_ALL];
            let mut f = [CornerForces { fz: 0.0, top: 0.0 }; MAX_CORNERS];
            let mut rf = [InPlaneCornerForces::default(); MAX_CORNERS];
            self.accel_long(&s.q, &s.u, &s.l, &roads, &mut acc, &mut dl, &mut f, &mut rf);
            let mut out = vec![0.0; n];
            for (r, &d) in dofs.iter().enumerate() {
                out[r] = s.u[d];
                out[nd + r] = acc[d];
            }
            for (r, &j) in ls.iter().enumerate() {
                out[2 * nd + r] = dl[j];
            }
            out
        };
        for col in 0..n {
            let (mut sp, mut sm) = (rest, rest);
            let h = if col < 2 * nd {
                1e-7
            } else {
                1e-7 * rest.l[ls[col - 2 * nd]].abs().max(1e-3)
            };
            let slot = |s: &mut VehicleState, dv: f64| {
                if col < nd {
                    s.q[dofs[col]] += dv;
                } else if col < 2 * nd {
                    s.u[dofs[col - nd]] += dv;
                } else {
                    s.l[ls[col - 2 * nd]] += dv;
                }
            };
            slot(&mut sp, h);
            slot(&mut sm, -h);
            let (fp, fm) = (eval(&sp), eval(&sm));
            for r in 0..n {
                a[(r, col)] = (fp[r] - fm[r]) / (2.0 * h);
            }
        }
        a
    }

    /// The damped modes of the car with the in-plane ring (the eigenvalues
    /// of [`Vehicle::long_state_matrix`]), labelled by where the mode's
    /// kinetic energy is: a vertical mode as [`Vehicle::damped_modes`]
    /// labels it, else `tyre belt fore-aft <axle>` (the belt's and hub's fore-aft
    /// motion), `tyre belt wind-up <axle>` (the belt's spin), `tyre rim spin <axle>`
    /// (the wheel's spin on the contact's slip stiffness), or `slip <axle>`
    /// (a mode of the contact's slip alone, no kinetic energy), `<axle>`
    /// `front` or `rear` (a left and a right wheel's in-plane modes are
    /// degenerate on a symmetric car).
    pub(crate) fn long_damped_modes(&self) -> Result<Vec<DampedMode>, Error> {
        let a = self.long_state_matrix();
        let n = a.nrows();
        if !a.iter().all(|v| v.is_finite()) {
            return Err(Error::Eigen);
        }
        let eig = nalgebra::Schur::try_new(a.clone(), f64::EPSILON, 100 * 2 * n)
            .ok_or(Error::Eigen)?
            .complex_eigenvalues();
        let dofs = self.active_dofs();
        let ls = self.active_long();
        let nd = dofs.len();
        let ac: DMatrix<Complex<f64>> = a.map(|v| Complex::new(v, 0.0));
        let mut out = Vec::new();
        for l in eig.iter().filter(|l| l.im >= 0.0) {
            let x = crate::damped::null_vector(&ac, *l, n)?;
            if x.iter().any(|v| !v.norm().is_finite()) {
                return Err(Error::Eigen);
            }
            // kinetic energy of the vertical coordinates and of each
            // corner's in-plane groups (fore-aft, belt spin, rim spin)
            let vert: f64 = (0..nd)
                .map(|r| self.dof_mass(dofs[r]) * x[nd + r].norm_sqr())
                .sum();
            // per axle (the left and right wheels' in-plane modes are
            // degenerate: a wheel's own shape is not determined)
            let mut groups = [[0.0f64; 3]; 2];
            let mut slip = (0.0, String::new());
            for (r, &j) in ls.iter().enumerate() {
                let (i, k) = (j / N_LONG, j % N_LONG);
                let c = &self.corners[i];
                let ring = c.ring.as_ref().expect("active_long lists in-plane corners");
                let p = ring.params();
                let e = x[2 * nd + r].norm_sqr();
                let (w, group) = match k {
                    long::VX => (p.belt_mass(), 0),
                    long::VH => (p.hub_mass().unwrap_or(0.0), 0),
                    long::OB => (p.belt_iyy, 1),
                    long::OR => (p.rim_iyy, 2),
                    long::U if e > slip.0 => {
                        slip = (e, format!("slip {}", AXLES[c.axle]));
                        continue;
                    }
                    _ => continue,
                };
                groups[c.axle][group] += w * e;
            }
            let mut best = (vert, String::new());
            for (axle, g) in groups.iter().enumerate() {
                for (k, &e) in g.iter().enumerate() {
                    if e > best.0 {
                        best = (e, format!("{} {}", GROUPS[k], AXLES[axle]));
                    }
                }
            }
            let total = vert + best.0;
            let label = if !best.1.is_empty() {
                best.1
            } else if total <= 1e-12 * x.iter().map(|v| v.norm_sqr()).sum::<f64>()
                && !slip.1.is_empty()
            {
                slip.1
            } else {
                // the vertical label, from the displacement part
                let big = x[..nd]
                    .iter()
                    .copied()
                    .fold(Complex::new(0.0, 0.0), |a, b| {
                        if b.norm() > a.norm() { b } else { a }
                    });
                if big.norm() == 0.0 {
                    slip.1
                } else {
                    let phi: Vec<f64> = x[..nd].iter().map(|v| (v / big).re).collect();
                    let energy: Vec<f64> = (0..nd)
                        .map(|r| self.dof_mass(dofs[r]) * (x[r] / big).norm_sqr())
                        .collect();
                    self.label_energy(&dofs, &energy, &phi)
                }
            };
            out.push(DampedMode::of(label, *l));
        }
        out.sort_by(|a, b| a.freq_hz.total_cmp(&b.freq_hz));
        Ok(out)
    }
}

/// The trapezoidal rule on every state of a car with the in-plane ring
/// (`[q; q̇; l]`), by modified Newton iterations with the constant Jacobian
/// `I − h/2 A` of [`Vehicle::long_state_matrix`], each state converged to
/// `1e-12` of its size (at least `1e-3` of its unit). A-stable.
#[derive(Debug, Clone)]
pub(crate) struct TrapezoidalLong {
    h: f64,
    dofs: Vec<usize>,
    ls: Vec<usize>,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl TrapezoidalLong {
    pub(crate) fn new(vehicle: &Vehicle, h: f64) -> Result<Self, Error> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::InvalidOption {
                name: "dt",
                value: h,
                reason: "must be a finite number > 0",
            });
        }
        let a = vehicle.long_state_matrix();
        if !a.iter().all(|v| v.is_finite()) {
            return Err(Error::Eigen);
        }
        let n = a.nrows();
        let j = DMatrix::identity(n, n) - a * (0.5 * h);
        Ok(TrapezoidalLong {
            h,
            dofs: vehicle.active_dofs(),
            ls: vehicle.active_long(),
            lu: j.lu(),
        })
    }

    pub(crate) fn step(
        &self,
        v: &Vehicle,
        s: &mut VehicleState,
        from: &[RoadSample],
        to: &[RoadSample],
    ) -> Result<StepOut, Error> {
        let h = self.h;
        let [r0, _, r1] = corner_roads(from, to, h, v.corners().len());
        let mut f = [CornerForces { fz: 0.0, top: 0.0 }; MAX_CORNERS];
        let mut rf = [InPlaneCornerForces::default(); MAX_CORNERS];
        let (mut a0, mut d0) = ([0.0; N_DOF], [0.0; N_LONG_ALL]);
        v.accel_long(&s.q, &s.u, &s.l, &r0, &mut a0, &mut d0, &mut f, &mut rf);
        let (q0, u0, l0) = (s.q, s.u, s.l);
        let (nd, nl) = (self.dofs.len(), self.ls.len());
        let n = 2 * nd + nl;
        // predictor: explicit Euler
        let (mut q, mut u, mut l) = (q0, u0, l0);
        for &d in &self.dofs {
            q[d] = q0[d] + h * u0[d];
            u[d] = u0[d] + h * a0[d];
        }
        for &j in &self.ls {
            l[j] = l0[j] + h * d0[j];
        }
        let (mut a1, mut d1) = ([0.0; N_DOF], [0.0; N_LONG_ALL]);
        let mut buf = [0.0; 2 * N_DOF + N_LONG_ALL];
        for _ in 0..100 {
            v.accel_long(&q, &u, &l, &r1, &mut a1, &mut d1, &mut f, &mut rf);
            for (i, &d) in self.dofs.iter().enumerate() {
                buf[i] = q[d] - q0[d] - 0.5 * h * (u0[d] + u[d]);
                buf[nd + i] = u[d] - u0[d] - 0.5 * h * (a0[d] + a1[d]);
            }
            for (i, &j) in self.ls.iter().enumerate() {
                buf[2 * nd + i] = l[j] - l0[j] - 0.5 * h * (d0[j] + d1[j]);
            }
            let mut dx = DVectorViewMut::from_slice(&mut buf[..n], n);
            if !self.lu.solve_mut(&mut dx) {
                return Err(Error::Eigen);
            }
            let mut done = true;
            let mut check = |x: &mut f64, d: f64| {
                *x -= d;
                if d.abs() > 1e-12 * x.abs().max(1e-3) || d.is_nan() {
                    done = false;
                }
            };
            for (i, &d) in self.dofs.iter().enumerate() {
                check(&mut q[d], dx[i]);
                check(&mut u[d], dx[nd + i]);
            }
            for (i, &j) in self.ls.iter().enumerate() {
                check(&mut l[j], dx[2 * nd + i]);
            }
            if dx.iter().any(|d| !d.is_finite()) {
                return Err(Error::NonFinite { t: s.t + h });
            }
            if done {
                s.q = q;
                s.u = u;
                s.l = l;
                s.t += h;
                v.accel_long(&s.q, &s.u, &s.l, &r1, &mut a1, &mut d1, &mut f, &mut rf);
                return Ok((f, rf, a1));
            }
        }
        Err(Error::NotConverged { t: s.t + h })
    }
}
