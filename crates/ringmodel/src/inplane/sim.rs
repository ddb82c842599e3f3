//! Fixed-step integration of the in-plane model (RK4 and trapezoidal) and
//! the whole-run [`simulate_in_plane`].

use nalgebra::{DMatrix, DVector};

use super::model::{InPlaneModel, InPlaneState, MAX_STATES, N_STATES, idx};
use super::params::InPlaneParams;
use crate::Error;
use crate::params::MAX_MASSES;
use crate::simulator::{Output, SimOptions};
use crate::step::{Integrator, RoadSample};

/// Most output columns: the chain's six plus three per mass, seven
/// in-plane ones and `x_hub`.
const MAX_COLUMNS: usize = 6 + 3 * MAX_MASSES + 8;

/// Most Newton iterations of one trapezoidal step.
const MAX_NEWTON: usize = 60;

/// One fixed-step method on the in-plane model (its own stepper: the
/// chain's [`crate::Method`] works on the chain's `State` of displacements
/// and velocities; the in-plane state adds angles, spins and the slip
/// deflection, a first-order state the chain's second-order steppers have
/// no slot for).
///
/// * RK4: the chain's RK4 stage for stage (same operations, so with the
///   longitudinal states frozen the vertical states are the chain's to the
///   last bit); refused beyond [`InPlaneModel::rk4_step_limit`].
/// * Implicit: the trapezoidal rule `y₁ = y₀ + h/2 (f(y₀) + f(y₁))` on all
///   states, solved by Newton's method with a central-difference Jacobian
///   (refreshed every iteration), to `|Δy| ≤ 1e-13` in scaled units. The
///   lift-off is not resolved by an active set as in the chain's implicit
///   stepper; the contact's kink enters through the Newton iteration.
#[derive(Debug, Clone)]
pub struct InPlaneStepper {
    model: InPlaneModel,
    integrator: Integrator,
    h: f64,
}

impl InPlaneStepper {
    /// A stepper of step `h` (s). RK4 beyond its stability limit is refused
    /// with [`Error::Rk4Unstable`]; `exact` is refused (the in-plane model is
    /// not linear).
    pub fn new(model: &InPlaneModel, integrator: Integrator, h: f64) -> Result<Self, Error> {
        let limit = match integrator {
            Integrator::Rk4 if h.is_finite() && h > 0.0 => model.rk4_step_limit()?,
            _ => f64::INFINITY,
        };
        Self::with_limit(model, integrator, h, limit)
    }

    /// [`InPlaneStepper::new`] with RK4's stability limit `limit` (s) of
    /// this model already known ([`InPlaneModel::rk4_step_limit`]).
    pub(crate) fn with_limit(
        model: &InPlaneModel,
        integrator: Integrator,
        h: f64,
        limit: f64,
    ) -> Result<Self, Error> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::InvalidOption {
                name: "dt",
                value: h,
                reason: "must be a finite number > 0",
            });
        }
        match integrator {
            Integrator::Rk4 => {
                if h > limit {
                    return Err(Error::Rk4Unstable { dt: h, limit });
                }
            }
            Integrator::Implicit => {}
            Integrator::Exact => {
                return Err(Error::ExactNotApplicable {
                    t: 0.0,
                    reason: "(the in-plane model's slip stiffness depends on the load)",
                });
            }
        }
        Ok(InPlaneStepper {
            model: model.clone(),
            integrator,
            h,
        })
    }

    /// The model.
    pub fn model(&self) -> &InPlaneModel {
        &self.model
    }

    /// The model, to change its motion ([`InPlaneModel::set_motion`]).
    pub(crate) fn model_mut(&mut self) -> &mut InPlaneModel {
        &mut self.model
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        self.h
    }

    /// One step `h`, the road linear in time from `from` to `to` (heights
    /// relative to the reference height of [`InPlaneModel::equilibrium`]).
    pub fn step(
        &self,
        y: &mut InPlaneState,
        from: RoadSample,
        to: RoadSample,
    ) -> Result<(), Error> {
        match self.integrator {
            Integrator::Implicit => self.trapezoidal(y, from, to)?,
            _ => self.rk4(y, from, to),
        }
        // v * 0 is ±0 for a finite v and NaN otherwise: one branch per step
        let probe: f64 = y[..self.model.n_states()].iter().map(|v| v * 0.0).sum();
        if probe != 0.0 {
            return Err(Error::NonFinite { t: f64::NAN });
        }
        Ok(())
    }

    /// RK4 on the used states only: a working state of exactly the used
    /// length for the presets' sizes (8: the fixed axle; 12, 14: the
    /// quarter car without and with the fore-aft axle compliance), else the
    /// whole [`InPlaneState`].
    fn rk4(&self, y: &mut InPlaneState, from: RoadSample, to: RoadSample) {
        match self.model.n_states() {
            N_STATES => self.rk4_n::<N_STATES>(y, from, to),
            12 => self.rk4_n::<12>(y, from, to),
            14 => self.rk4_n::<14>(y, from, to),
            _ => self.rk4_n::<MAX_STATES>(y, from, to),
        }
    }

    #[inline(always)]
    fn rk4_n<const N: usize>(&self, y: &mut InPlaneState, from: RoadSample, to: RoadSample) {
        let h = self.h;
        let m = &self.model;
        let wdot = (to.w - from.w) / h;
        let bm = 0.5 * (from.beta + to.beta);
        let in0 = m.input(from.w, wdot, from.beta);
        let in1 = m.input(to.w, wdot, to.beta);
        let inm = m.input(0.5 * (from.w + to.w), wdot, bm);
        let mut y0 = [0.0; N];
        y0.copy_from_slice(&y[..N]);
        let mut k1 = [0.0; N];
        let mut k2 = [0.0; N];
        let mut k3 = [0.0; N];
        let mut k4 = [0.0; N];
        let mut yt = [0.0; N];
        m.deriv_n(&y0, &in0, from.beta, &mut k1);
        for j in 0..N {
            yt[j] = y0[j] + 0.5 * h * k1[j];
        }
        m.deriv_n(&yt, &inm, bm, &mut k2);
        for j in 0..N {
            yt[j] = y0[j] + 0.5 * h * k2[j];
        }
        m.deriv_n(&yt, &inm, bm, &mut k3);
        for j in 0..N {
            yt[j] = y0[j] + h * k3[j];
        }
        m.deriv_n(&yt, &in1, to.beta, &mut k4);
        for j in 0..N {
            y[j] = y0[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }

    fn trapezoidal(
        &self,
        y: &mut InPlaneState,
        from: RoadSample,
        to: RoadSample,
    ) -> Result<(), Error> {
        let h = self.h;
        let m = &self.model;
        let n = m.n_states();
        let wdot = (to.w - from.w) / h;
        let in0 = m.input(from.w, wdot, from.beta);
        let in1 = m.input(to.w, wdot, to.beta);
        let y0 = *y;
        let mut f0 = [0.0; MAX_STATES];
        m.deriv(&y0, &in0, from.beta, &mut f0);
        let mut y1 = y0;
        let mut f1 = [0.0; MAX_STATES];
        let mut fp = [0.0; MAX_STATES];
        let mut fm = [0.0; MAX_STATES];
        for _ in 0..MAX_NEWTON {
            m.deriv(&y1, &in1, to.beta, &mut f1);
            let mut g = DVector::zeros(n);
            for j in 0..n {
                g[j] = y1[j] - y0[j] - 0.5 * h * (f0[j] + f1[j]);
            }
            let mut jac = DMatrix::identity(n, n);
            for c in 0..n {
                let d = 1e-7 * y1[c].abs().max(1e-3);
                let (mut yp, mut ym) = (y1, y1);
                yp[c] += d;
                ym[c] -= d;
                m.deriv(&yp, &in1, to.beta, &mut fp);
                m.deriv(&ym, &in1, to.beta, &mut fm);
                for r in 0..n {
                    jac[(r, c)] -= 0.5 * h * (fp[r] - fm[r]) / (2.0 * d);
                }
            }
            let dy = jac.lu().solve(&g).ok_or(Error::Eigen)?;
            let mut moved: f64 = 0.0;
            for j in 0..n {
                y1[j] -= dy[j];
                moved = moved.max(dy[j].abs() / y1[j].abs().max(1e-3));
            }
            if moved <= 1e-13 || !moved.is_finite() {
                break;
            }
        }
        *y = y1;
        Ok(())
    }
}

/// Column names of [`simulate_in_plane`]: the chain's columns, then
/// `fx, f_axle_x, x_b, theta_b, omega, slip, r_e`, and `x_hub` with an axle
/// compliance.
pub fn in_plane_column_names(model: &InPlaneModel) -> Vec<String> {
    let mut v = model.chain().column_names();
    for s in ["fx", "f_axle_x", "x_b", "theta_b", "omega", "slip", "r_e"] {
        v.push(s.to_string());
    }
    if model.hub_index().is_some() {
        v.push("x_hub".to_string());
    }
    v
}

/// Runs the in-plane model over a whole effective road at `opts.speed` (one
/// row per sample, sub-stepped like [`crate::Simulator`]; the first sample
/// sets the reference height, the tyre starts in steady free rolling on the
/// slope `beta[0]`). Columns: [`in_plane_column_names`], with `fz` the
/// vertical force on the tyre `F_Z`, `f_axle` the vertical axle force,
/// `fx` the horizontal contact force `F_X`, `f_axle_x` the horizontal axle
/// force, `x_b` the belt's fore-aft displacement, `theta_b` the wind-up
/// angle `θ_b − θ_r`, `omega` the belt spin, `slip` the transient slip `κ'`,
/// `r_e` the effective rolling radius, `x_hub` the hub's fore-aft
/// displacement (with an axle compliance; `f_axle_x` is then the force in
/// the fore-aft axle link).
///
/// ```
/// use envsim_ringmodel::{simulate_in_plane, InPlaneParams, RoadSample, SimOptions};
/// let road = vec![RoadSample::default(); 100];
/// let out = simulate_in_plane(&InPlaneParams::tno_205_60_r15(), &road,
///     &SimOptions::new(0.001, 10.0).with_dt(Some(2e-5)), false).unwrap();
/// assert!(out.column("fx").unwrap().iter().all(|f| f.abs() < 1e-9));
/// ```
pub fn simulate_in_plane(
    params: &InPlaneParams,
    road: &[RoadSample],
    opts: &SimOptions,
    frozen: bool,
) -> Result<Output, Error> {
    let (period, sub) = opts.timing()?;
    let mut model = InPlaneModel::new(params, opts.speed)?;
    if frozen {
        model = model.frozen();
    }
    let names = in_plane_column_names(&model);
    let stepper = InPlaneStepper::new(&model, opts.integrator, period / sub as f64)?;
    let mut columns: Vec<Vec<f64>> = (0..names.len())
        .map(|_| Vec::with_capacity(road.len()))
        .collect();
    let mut y = [0.0; MAX_STATES];
    let n = model.chain().n_masses();
    let hub = model.hub_index();
    let mut prev = RoadSample::default();
    let mut w_ref = 0.0;
    for (i, s) in road.iter().enumerate() {
        for (name, v) in [("w", s.w), ("beta", s.beta)] {
            if !v.is_finite() {
                return Err(Error::NonFiniteInput {
                    index: i as u64,
                    name,
                });
            }
        }
        let wdot;
        if i == 0 {
            w_ref = s.w;
            y = model.equilibrium(s.beta)?;
            prev = RoadSample {
                w: 0.0,
                beta: s.beta,
            };
            wdot = 0.0;
        } else {
            let rel = RoadSample {
                w: s.w - w_ref,
                beta: s.beta,
            };
            let (w0, b0) = (prev.w, prev.beta);
            let (dw, db) = (rel.w - w0, rel.beta - b0);
            let inv = 1.0 / sub as f64;
            let mut from = prev;
            for k in 1..=sub {
                let to = if k == sub {
                    rel
                } else {
                    let f = k as f64 * inv;
                    RoadSample {
                        w: w0 + dw * f,
                        beta: b0 + db * f,
                    }
                };
                stepper.step(&mut y, from, to).map_err(|e| match e {
                    Error::NonFinite { .. } => Error::NonFinite {
                        t: i as f64 * period,
                    },
                    other => other,
                })?;
                from = to;
            }
            wdot = dw / period;
            prev = rel;
        }
        let t = i as f64 * period;
        let inp = model.input(prev.w, wdot, prev.beta);
        let mut dy = [0.0; MAX_STATES];
        let (f, r_e) = if model.n_states() == N_STATES {
            // the fixed axle's path (no chain loop, no hub branch)
            let mut y8 = [0.0; N_STATES];
            let mut d8 = [0.0; N_STATES];
            y8.copy_from_slice(&y[..N_STATES]);
            let fr = model.deriv_n(&y8, &inp, prev.beta, &mut d8);
            dy[..N_STATES].copy_from_slice(&d8);
            fr
        } else {
            model.deriv_n(&y, &inp, prev.beta, &mut dy)
        };
        let (fax, faz) = model.axle_forces(&y, f.fz);
        // the row in the order of in_plane_column_names
        let mut row = [0.0; MAX_COLUMNS];
        row[..6].copy_from_slice(&[t, opts.x0 + i as f64 * opts.dx, s.w, s.beta, f.fz, faz]);
        let mut c = 6;
        for j in 0..n {
            let (iz, iv) = if j + 1 == n {
                (idx::Z, idx::VZ)
            } else {
                (idx::ABOVE + 2 * j, idx::ABOVE + 2 * j + 1)
            };
            row[c..c + 3].copy_from_slice(&[y[iz], y[iv], dy[iv]]);
            c += 3;
        }
        row[c..c + 7].copy_from_slice(&[
            f.fx,
            fax,
            y[idx::X],
            y[idx::PHI],
            y[idx::OB],
            f.slip,
            r_e,
        ]);
        c += 7;
        if let Some(i) = hub {
            row[c] = y[i];
            c += 1;
        }
        let row = &row[..c];
        // v * 0 is ±0 for a finite v and NaN otherwise
        if row.iter().map(|v| v * 0.0).sum::<f64>() != 0.0 {
            return Err(Error::NonFinite { t });
        }
        for (col, v) in columns.iter_mut().zip(row) {
            col.push(*v);
        }
    }
    Output { names, columns }.checked()
}
