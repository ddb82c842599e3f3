//! The trapezoidal rule (implicit, A-stable) on the whole vehicle.

use envsim_ringmodel::{CornerForces, RoadSample};
use nalgebra::{DMatrix, DVectorViewMut};

use crate::Error;
use crate::model::{MAX_CORNERS, N_DOF, Vehicle, VehicleState};

/// The trapezoidal rule `y₁ = y₀ + h/2 (f(y₀, t₀) + f(y₁, t₁))` on the first-order
/// form `y = [q; u]` of the whole vehicle, solved by Newton iterations with the
/// constant Jacobian `I − h/2 A` of the linearised vehicle at rest (modified
/// Newton: exact in one step where the forces are linear, iterated to
/// `1e-12` relative otherwise, e.g. at lift-off). A-stable: no step limit.
#[derive(Debug, Clone)]
pub struct Trapezoidal {
    h: f64,
    dofs: Vec<usize>,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl Trapezoidal {
    /// The rule of step `h` on `vehicle`.
    pub fn new(vehicle: &Vehicle, h: f64) -> Result<Self, Error> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::InvalidOption {
                name: "dt",
                value: h,
                reason: "must be a finite number > 0",
            });
        }
        let (m, c, k) = vehicle.linear_system();
        let n = m.nrows();
        let mut j = DMatrix::identity(2 * n, 2 * n);
        for i in 0..n {
            j[(i, n + i)] -= 0.5 * h;
            for s in 0..n {
                j[(n + i, s)] += 0.5 * h * k[(i, s)] / m[(i, i)];
                j[(n + i, n + s)] += 0.5 * h * c[(i, s)] / m[(i, i)];
            }
        }
        Ok(Trapezoidal {
            h,
            dofs: vehicle.active_dofs(),
            lu: j.lu(),
        })
    }

    /// One step from `from` to `to` (road linear in time, `ẇ = Δw/h`);
    /// returns the corner forces and accelerations at the end.
    pub fn step(
        &self,
        v: &Vehicle,
        s: &mut VehicleState,
        from: &[RoadSample],
        to: &[RoadSample],
    ) -> Result<([CornerForces; MAX_CORNERS], [f64; N_DOF]), Error> {
        let h = self.h;
        let [r0, _, r1] = crate::step::corner_roads(from, to, h, v.corners().len());
        let mut f = [CornerForces { fz: 0.0, top: 0.0 }; MAX_CORNERS];
        let mut a0 = [0.0; N_DOF];
        v.accel(&s.q, &s.u, &r0, &mut a0, &mut f);
        let (q0, u0) = (s.q, s.u);
        let n = self.dofs.len();
        // predictor: explicit Euler
        let (mut q, mut u) = (q0, u0);
        for &d in &self.dofs {
            q[d] = q0[d] + h * u0[d];
            u[d] = u0[d] + h * a0[d];
        }
        let mut a1 = [0.0; N_DOF];
        // the residual and the Newton correction, on the stack (no allocation per step)
        let mut buf = [0.0; 2 * N_DOF];
        for _ in 0..100 {
            v.accel(&q, &u, &r1, &mut a1, &mut f);
            for (i, &d) in self.dofs.iter().enumerate() {
                buf[i] = q[d] - q0[d] - 0.5 * h * (u0[d] + u[d]);
                buf[n + i] = u[d] - u0[d] - 0.5 * h * (a0[d] + a1[d]);
            }
            let mut dx = DVectorViewMut::from_slice(&mut buf[..2 * n], 2 * n);
            if !self.lu.solve_mut(&mut dx) {
                return Err(Error::Eigen);
            }
            let mut big: f64 = 0.0;
            let mut scale: f64 = 1e-3;
            for (i, &d) in self.dofs.iter().enumerate() {
                q[d] -= dx[i];
                u[d] -= dx[n + i];
                big = big.max(dx[i].abs());
                scale = scale.max(q[d].abs());
            }
            if !big.is_finite() {
                return Err(Error::NonFinite { t: s.t + h });
            }
            if big <= 1e-12 * scale {
                s.q = q;
                s.u = u;
                s.t += h;
                v.accel(&s.q, &s.u, &r1, &mut a1, &mut f);
                return Ok((f, a1));
            }
        }
        Err(Error::NotConverged { t: s.t + h })
    }
}
