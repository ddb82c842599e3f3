//! Time integration: the fixed-step [`Stepper`], the streaming [`Simulator`]
//! and the whole-run [`simulate`].

use std::fmt;
use std::str::FromStr;

use nalgebra::DMatrix;

use crate::Error;
use crate::model::{Input, Model};
use crate::params::{MAX_MASSES, TyreParams};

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

/// The state of the chain: displacements and velocities of the masses from
/// their static equilibrium (m, m/s; positive up), entries `0..n` used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Time, s.
    pub t: f64,
    /// Displacements, m.
    pub z: [f64; MAX_MASSES],
    /// Velocities, m/s.
    pub v: [f64; MAX_MASSES],
    /// Whether the contact link carries force.
    pub contact: bool,
}

impl State {
    /// Static equilibrium at rest on a flat road at the reference height.
    pub fn rest() -> Self {
        State {
            t: 0.0,
            z: [0.0; MAX_MASSES],
            v: [0.0; MAX_MASSES],
            contact: true,
        }
    }
}

/// Why [`Stepper::step`] returned (the step is always completed; the reason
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

#[derive(Debug, Clone)]
struct ExactData {
    phi: [f64; MAX_STATES * MAX_STATES],
    p: [f64; MAX_STATES],
    q: [f64; MAX_STATES],
}

/// A fixed-step integrator bound to a model and a step `h`.
///
/// The road is linear in time over a step, from `from` to `to`; `w` is
/// measured from the reference height at which [`State::rest`] is the static
/// equilibrium.
///
/// ```
/// use envsim_ringmodel::{Integrator, Model, RoadSample, State, Stepper, StopReason, TyreParams};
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
    model: Model,
    integrator: Integrator,
    h: f64,
    /// Structural part of M + h/2 C + h²/4 K (implicit): diagonal and the
    /// sub-diagonal entry between j−1 and j.
    s_diag: [f64; MAX_MASSES],
    s_off: [f64; MAX_MASSES],
    exact: Option<Box<ExactData>>,
}

impl Stepper {
    /// Builds a stepper of step `h` (s). RK4 beyond [`Model::rk4_step_limit`]
    /// is refused with [`Error::Rk4Unstable`].
    pub fn new(model: &Model, integrator: Integrator, h: f64) -> Result<Self, Error> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::InvalidOption {
                name: "dt",
                value: h,
                reason: "must be a finite number > 0",
            });
        }
        let n = model.n;
        let mut s_diag = [0.0; MAX_MASSES];
        let mut s_off = [0.0; MAX_MASSES];
        let mut exact = None;
        match integrator {
            Integrator::Rk4 => {
                let limit = model.rk4_step_limit();
                if h > limit {
                    return Err(Error::Rk4Unstable { dt: h, limit });
                }
            }
            Integrator::Implicit => {
                s_diag[..n].copy_from_slice(&model.m[..n]);
                for j in 0..n {
                    let l = 0.5 * h * model.c[j] + 0.25 * h * h * model.k[j];
                    if j == 0 {
                        if model.fixed {
                            s_diag[0] += l;
                        }
                    } else {
                        s_diag[j] += l;
                        s_diag[j - 1] += l;
                        s_off[j] = -l;
                    }
                }
            }
            Integrator::Exact => {
                let (a, b) = model.linear_system().state_space();
                let ns = 2 * n;
                let big = 2 * n + 4;
                let mut mbig = DMatrix::<f64>::zeros(big, big);
                for i in 0..ns {
                    for j in 0..ns {
                        mbig[(i, j)] = a[(i, j)] * h;
                    }
                    for j in 0..2 {
                        mbig[(i, ns + j)] = b[(i, j)] * h;
                    }
                }
                mbig[(ns, ns + 2)] = h;
                mbig[(ns + 1, ns + 3)] = h;
                let e = mbig.exp();
                let mut d = ExactData {
                    phi: [0.0; MAX_STATES * MAX_STATES],
                    p: [0.0; MAX_STATES],
                    q: [0.0; MAX_STATES],
                };
                for i in 0..ns {
                    for j in 0..ns {
                        d.phi[i * MAX_STATES + j] = e[(i, j)];
                    }
                    d.p[i] = e[(i, ns)];
                    // exp([[A, B, 0], [0, 0, I], [0, 0, 0]] h) = [[Φ, Γ0, Γ1], ...] with
                    // Γ0 = ∫₀ʰ e^{Aσ} dσ B and Γ1 = ∫₀ʰ e^{A(h−τ)} τ dτ B; the input
                    // u = [w, ẇ] is u0 + u'τ with u0 = [w0, s], u' = [s, 0].
                    d.q[i] = e[(i, ns + 1)] + e[(i, ns + 2)];
                }
                if d.phi.iter().any(|x| !x.is_finite()) {
                    return Err(Error::Eigen);
                }
                exact = Some(Box::new(d));
            }
        }
        Ok(Stepper {
            model: model.clone(),
            integrator,
            h,
            s_diag,
            s_off,
            exact,
        })
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        self.h
    }

    /// The integrator.
    pub fn integrator(&self) -> Integrator {
        self.integrator
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Advances `state` by one step `h`, the road going linearly from `from`
    /// to `to`. Returns whether the contact changed; errors on a non-finite
    /// state ([`Error::NonFinite`]) and, for [`Integrator::Exact`], on a
    /// non-zero slope or a lift-off.
    pub fn step(
        &self,
        state: &mut State,
        from: RoadSample,
        to: RoadSample,
    ) -> Result<StopReason, Error> {
        let h = self.h;
        let wdot = (to.w - from.w) / h;
        let m = &self.model;
        let n = m.n;
        let before = state.contact;
        let in0 = m.input(from.w, wdot, from.beta);
        let in1 = m.input(to.w, wdot, to.beta);
        match self.integrator {
            Integrator::Rk4 => {
                let inm = m.input(0.5 * (from.w + to.w), wdot, 0.5 * (from.beta + to.beta));
                let (z0, v0) = (state.z, state.v);
                let mut a1 = [0.0; MAX_MASSES];
                let mut a2 = [0.0; MAX_MASSES];
                let mut a3 = [0.0; MAX_MASSES];
                let mut a4 = [0.0; MAX_MASSES];
                let mut zt = [0.0; MAX_MASSES];
                let mut vt = [0.0; MAX_MASSES];
                m.accel(&z0, &v0, &in0, &mut a1);
                for j in 0..n {
                    zt[j] = z0[j] + 0.5 * h * v0[j];
                    vt[j] = v0[j] + 0.5 * h * a1[j];
                }
                let v2 = vt;
                m.accel(&zt, &v2, &inm, &mut a2);
                for j in 0..n {
                    zt[j] = z0[j] + 0.5 * h * v2[j];
                    vt[j] = v0[j] + 0.5 * h * a2[j];
                }
                let v3 = vt;
                m.accel(&zt, &v3, &inm, &mut a3);
                for j in 0..n {
                    zt[j] = z0[j] + h * v3[j];
                    vt[j] = v0[j] + h * a3[j];
                }
                let v4 = vt;
                m.accel(&zt, &v4, &in1, &mut a4);
                for j in 0..n {
                    state.z[j] = z0[j] + h / 6.0 * (v0[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j]);
                    state.v[j] = v0[j] + h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j]);
                }
                let zb = state.z[n - 1];
                let vb = state.v[n - 1];
                state.contact = m.contact_force(zb, vb, &in1) > 0.0;
            }
            Integrator::Implicit => self.implicit_step(state, &in0, &in1),
            Integrator::Exact => {
                if from.beta != 0.0 || to.beta != 0.0 {
                    return Err(Error::ExactNotApplicable {
                        t: state.t,
                        reason: "the road slope beta is not zero (the slope coupling is nonlinear)",
                    });
                }
                let d = self.exact.as_deref().ok_or(Error::Eigen)?;
                let ns = 2 * n;
                let mut x = [0.0; MAX_STATES];
                x[..n].copy_from_slice(&state.z[..n]);
                x[n..ns].copy_from_slice(&state.v[..n]);
                let mut y = [0.0; MAX_STATES];
                for i in 0..ns {
                    let row = &d.phi[i * MAX_STATES..i * MAX_STATES + ns];
                    let mut acc = d.p[i] * from.w + d.q[i] * wdot;
                    for (r, xv) in row.iter().zip(&x[..ns]) {
                        acc += r * xv;
                    }
                    y[i] = acc;
                }
                state.z[..n].copy_from_slice(&y[..n]);
                state.v[..n].copy_from_slice(&y[n..ns]);
                let zb = state.z[n - 1];
                let vb = state.v[n - 1];
                let lin = m.f0 + m.k_vr * (in1.w - zb) + m.c_vr * (wdot - vb);
                if m.f0 + m.k_vr * (in1.w - zb) <= 0.0 || lin < 0.0 {
                    return Err(Error::ExactNotApplicable {
                        t: state.t + h,
                        reason: "the tyre lifts off (the contact force would pull)",
                    });
                }
                state.contact = true;
            }
        }
        state.t += h;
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

    /// Deviation forces `M a` with the contact forced on (linear, unclamped)
    /// or off.
    fn forces_linear(
        &self,
        z: &[f64; MAX_MASSES],
        v: &[f64; MAX_MASSES],
        inp: &Input,
        on: bool,
        out: &mut [f64; MAX_MASSES],
    ) {
        let m = &self.model;
        let n = m.n;
        let zb = z[n - 1];
        let vb = v[n - 1];
        let fz = if on {
            (inp.f_pre + inp.k_eff * (inp.w - zb) + m.c_vr * (inp.wdot - vb)) * inp.cos
        } else {
            0.0
        };
        m.net_forces(z, v, fz, out);
    }

    fn implicit_step(&self, state: &mut State, in0: &Input, in1: &Input) {
        let m = &self.model;
        let n = m.n;
        let h = self.h;
        let (z0, v0) = (state.z, state.v);
        // M a0 with the actual (clamped) contact at the start.
        let mut a0 = [0.0; MAX_MASSES];
        m.accel(&z0, &v0, in0, &mut a0);
        let mut y = [0.0; MAX_MASSES];
        for j in 0..n {
            y[j] = z0[j] + 0.5 * h * v0[j];
        }
        let zero = [0.0; MAX_MASSES];
        let solve = |on: bool| -> ([f64; MAX_MASSES], [f64; MAX_MASSES], bool) {
            let mut fy = [0.0; MAX_MASSES];
            self.forces_linear(&y, &zero, in1, on, &mut fy);
            let mut rhs = [0.0; MAX_MASSES];
            for j in 0..n {
                rhs[j] = m.m[j] * (v0[j] + 0.5 * h * a0[j]) + 0.5 * h * fy[j];
            }
            let mut diag = self.s_diag;
            if on {
                diag[n - 1] += in1.cos * (0.5 * h * m.c_vr + 0.25 * h * h * in1.k_eff);
            }
            // Thomas algorithm (symmetric positive definite tridiagonal).
            let mut cp = [0.0; MAX_MASSES];
            let mut dp = [0.0; MAX_MASSES];
            cp[0] = if n > 1 { self.s_off[1] / diag[0] } else { 0.0 };
            dp[0] = rhs[0] / diag[0];
            for j in 1..n {
                let den = diag[j] - self.s_off[j] * cp[j - 1];
                cp[j] = if j + 1 < n {
                    self.s_off[j + 1] / den
                } else {
                    0.0
                };
                dp[j] = (rhs[j] - self.s_off[j] * dp[j - 1]) / den;
            }
            let mut v1 = [0.0; MAX_MASSES];
            v1[n - 1] = dp[n - 1];
            for j in (0..n - 1).rev() {
                v1[j] = dp[j] - cp[j] * v1[j + 1];
            }
            let mut z1 = [0.0; MAX_MASSES];
            for j in 0..n {
                z1[j] = y[j] + 0.5 * h * v1[j];
            }
            let zb = z1[n - 1];
            let gap_closed = m.f0 + m.k_vr * (in1.w - zb) > 0.0;
            let fn_ = in1.f_pre + in1.k_eff * (in1.w - zb) + m.c_vr * (in1.wdot - v1[n - 1]);
            let consistent = if on {
                gap_closed && fn_ >= 0.0
            } else {
                !(gap_closed && fn_ > 0.0)
            };
            (z1, v1, consistent)
        };
        let first = state.contact;
        let (z1, v1, ok) = solve(first);
        let (z1, v1, contact) = if ok {
            (z1, v1, first)
        } else {
            let (z2, v2, ok2) = solve(!first);
            if ok2 {
                (z2, v2, !first)
            } else {
                // Neither is consistent (the damper's jump at first touch):
                // keep the solution without contact force.
                if first {
                    (z2, v2, false)
                } else {
                    (z1, v1, false)
                }
            }
        };
        state.z = z1;
        state.v = v1;
        state.contact = contact;
    }
}

/// Options of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Road sample spacing, m (> 0).
    pub dx: f64,
    /// Speed `V`, m/s (> 0): the road is read at `x = x0 + V t`.
    pub speed: f64,
    /// The integrator.
    pub integrator: Integrator,
    /// Largest time step, s; `None` is `dx / V`. The step used divides the
    /// road sample period: `(dx/V) / ceil((dx/V) / dt)` (so a step below
    /// `dx/V` sub-steps, one above it is `dx/V`), and output stays one row
    /// per road sample.
    pub dt: Option<f64>,
    /// Position of the first sample, m (only copied to the `x` column).
    pub x0: f64,
}

impl SimOptions {
    /// Options with the default step, RK4 and `x0 = 0`.
    pub fn new(dx: f64, speed: f64) -> Self {
        SimOptions {
            dx,
            speed,
            integrator: Integrator::Rk4,
            dt: None,
            x0: 0.0,
        }
    }

    /// The same options with another integrator.
    pub fn with_integrator(mut self, integrator: Integrator) -> Self {
        self.integrator = integrator;
        self
    }

    /// The same options with a requested time step.
    pub fn with_dt(mut self, dt: Option<f64>) -> Self {
        self.dt = dt;
        self
    }

    /// Checks `dx`, `speed`, `dt`; returns `(sample period, substeps)`.
    pub fn timing(&self) -> Result<(f64, usize), Error> {
        if !(self.dx.is_finite() && self.dx > 0.0) {
            return Err(Error::InvalidOption {
                name: "dx",
                value: self.dx,
                reason: "must be a finite number > 0",
            });
        }
        if !(self.speed.is_finite() && self.speed > 0.0) {
            return Err(Error::InvalidOption {
                name: "speed",
                value: self.speed,
                reason: "must be a finite number > 0",
            });
        }
        if !self.x0.is_finite() {
            return Err(Error::InvalidOption {
                name: "x0",
                value: self.x0,
                reason: "must be finite",
            });
        }
        let period = self.dx / self.speed;
        let sub = match self.dt {
            None => 1,
            Some(dt) => {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(Error::InvalidOption {
                        name: "dt",
                        value: dt,
                        reason: "must be a finite number > 0",
                    });
                }
                let r = period / dt;
                if r > 1e9 {
                    return Err(Error::InvalidOption {
                        name: "dt",
                        value: dt,
                        reason: "asks for more than 1e9 sub-steps per road sample",
                    });
                }
                ((r - 1e-9).ceil().max(1.0)) as usize
            }
        };
        Ok((period, sub))
    }
}

/// One output row (one per road sample).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// Time `t = i dx / V`, s.
    pub t: f64,
    /// Position `x0 + i dx`, m.
    pub x: f64,
    /// Effective road height, m (as given).
    pub w: f64,
    /// Effective slope (as given).
    pub beta: f64,
    /// Vertical contact force, N (≥ 0; 0 in the air).
    pub fz: f64,
    /// Force in the top link, N (compression positive: the hub load).
    pub f_axle: f64,
    /// Displacements from static equilibrium, m.
    pub z: [f64; MAX_MASSES],
    /// Velocities, m/s.
    pub v: [f64; MAX_MASSES],
    /// Accelerations, m/s² (at the end of the step, with the road velocity of
    /// the interval just travelled; 0 in the first row).
    pub a: [f64; MAX_MASSES],
    /// Whether the tyre touches the road.
    pub contact: bool,
}

impl Row {
    /// Appends the row's values in the order of [`Model::column_names`].
    pub fn write_values(&self, n: usize, out: &mut Vec<f64>) {
        out.extend_from_slice(&[self.t, self.x, self.w, self.beta, self.fz, self.f_axle]);
        for j in 0..n {
            out.extend_from_slice(&[self.z[j], self.v[j], self.a[j]]);
        }
    }
}

impl Model {
    /// Output column names: `t,x,w,beta,fz,f_axle`, then
    /// `z_<mass>,v_<mass>,a_<mass>` per mass, top to bottom.
    pub fn column_names(&self) -> Vec<String> {
        let mut v: Vec<String> = ["t", "x", "w", "beta", "fz", "f_axle"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        for name in self.mass_names() {
            for p in ["z", "v", "a"] {
                v.push(format!("{p}_{name}"));
            }
        }
        v
    }

    /// Static equilibrium on a constant slope `beta` at the reference height.
    pub fn equilibrium(&self, beta: f64) -> Result<State, Error> {
        let mut s = State::rest();
        if beta == 0.0 {
            return Ok(s);
        }
        if !beta.is_finite() {
            return Err(Error::NonFiniteInput {
                index: 0,
                name: "beta",
            });
        }
        let inp = self.input(0.0, 0.0, beta);
        let mut sys = self.linear_system();
        let n = self.n;
        sys.k[(n - 1, n - 1)] += inp.cos * inp.k_eff - self.k_vr;
        let mut rhs = nalgebra::DVector::zeros(n);
        rhs[n - 1] = inp.cos * inp.f_pre - self.f0;
        let z = sys.k.lu().solve(&rhs).ok_or(Error::NoEquilibrium)?;
        for j in 0..n {
            s.z[j] = z[j];
        }
        if self.contact_force(s.z[n - 1], 0.0, &inp) <= 0.0 {
            return Err(Error::NoEquilibrium);
        }
        Ok(s)
    }
}

/// The streaming runner: push road samples, get one output row per sample.
/// Memory is O(1) in the length of the road.
///
/// The first sample sets the reference height (`w[0]`): the chain starts at
/// rest in static equilibrium there (on the slope `beta[0]`).
///
/// ```
/// use envsim_ringmodel::{Model, RoadSample, SimOptions, Simulator, TyreParams};
/// let model = Model::new(&TyreParams::tno_205_60_r15()).unwrap();
/// let mut sim = Simulator::new(model, &SimOptions::new(0.001, 20.0)).unwrap();
/// for _ in 0..100 {
///     let row = sim.push(RoadSample { w: 0.0, beta: 0.0 }).unwrap();
///     assert_eq!(row.fz, 4000.0);
/// }
/// ```
#[derive(Debug, Clone)]
pub struct Simulator {
    stepper: Stepper,
    period: f64,
    sub: usize,
    opts: SimOptions,
    state: State,
    prev: RoadSample,
    w_ref: f64,
    index: u64,
}

impl Simulator {
    /// Validates the options and builds the runner (RK4's stability guard
    /// applies to the sub-step).
    pub fn new(model: Model, opts: &SimOptions) -> Result<Self, Error> {
        let (period, sub) = opts.timing()?;
        let h = period / sub as f64;
        let stepper = Stepper::new(&model, opts.integrator, h)?;
        Ok(Simulator {
            stepper,
            period,
            sub,
            opts: *opts,
            state: State::rest(),
            prev: RoadSample::default(),
            w_ref: 0.0,
            index: 0,
        })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        self.stepper.model()
    }

    /// The integration step in use, s.
    pub fn dt(&self) -> f64 {
        self.stepper.dt()
    }

    /// Number of integration steps per road sample.
    pub fn substeps(&self) -> usize {
        self.sub
    }

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Number of samples pushed so far.
    pub fn samples(&self) -> u64 {
        self.index
    }

    /// Takes the next road sample and returns the row at its time.
    pub fn push(&mut self, sample: RoadSample) -> Result<Row, Error> {
        if !sample.w.is_finite() {
            return Err(Error::NonFiniteInput {
                index: self.index,
                name: "w",
            });
        }
        if !sample.beta.is_finite() {
            return Err(Error::NonFiniteInput {
                index: self.index,
                name: "beta",
            });
        }
        let model = self.stepper.model();
        let n = model.n;
        if self.index == 0 {
            self.w_ref = sample.w;
        }
        let rel = RoadSample {
            w: sample.w - self.w_ref,
            beta: sample.beta,
        };
        let wdot;
        if self.index == 0 {
            if self.opts.integrator == Integrator::Exact && sample.beta != 0.0 {
                return Err(Error::ExactNotApplicable {
                    t: 0.0,
                    reason: "the road slope beta is not zero (the slope coupling is nonlinear)",
                });
            }
            self.state = model.equilibrium(sample.beta)?;
            self.prev = RoadSample {
                w: 0.0,
                beta: sample.beta,
            };
            wdot = 0.0;
        } else {
            let (w0, b0) = (self.prev.w, self.prev.beta);
            let (dw, db) = (rel.w - w0, rel.beta - b0);
            let inv = 1.0 / self.sub as f64;
            let mut from = self.prev;
            for k in 1..=self.sub {
                let to = if k == self.sub {
                    rel
                } else {
                    let f = k as f64 * inv;
                    RoadSample {
                        w: w0 + dw * f,
                        beta: b0 + db * f,
                    }
                };
                self.stepper.step(&mut self.state, from, to)?;
                from = to;
            }
            wdot = dw / self.period;
            self.prev = rel;
        }
        let t = self.index as f64 * self.period;
        self.state.t = t;
        let inp = model.input(rel.w, wdot, rel.beta);
        let mut a = [0.0; MAX_MASSES];
        let fz = model.accel(&self.state.z, &self.state.v, &inp, &mut a);
        let f_axle = model.top_force(&self.state.z, &self.state.v, fz);
        let row = Row {
            t,
            x: self.opts.x0 + self.index as f64 * self.opts.dx,
            w: sample.w,
            beta: sample.beta,
            fz,
            f_axle,
            z: self.state.z,
            v: self.state.v,
            a,
            contact: fz > 0.0,
        };
        for j in 0..n {
            if !row.a[j].is_finite() {
                return Err(Error::NonFinite { t });
            }
        }
        self.index += 1;
        Ok(row)
    }
}

/// A whole run's output, column by column.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// Column names ([`Model::column_names`]).
    pub names: Vec<String>,
    /// Columns, in the order of `names`, one value per road sample.
    pub columns: Vec<Vec<f64>>,
}

impl Output {
    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }
}

/// Runs the model over a whole effective road (one row per sample).
///
/// ```
/// use envsim_ringmodel::{simulate, Integrator, RoadSample, SimOptions, TyreParams};
/// let road = vec![RoadSample::default(); 50];
/// let opts = SimOptions::new(0.001, 10.0).with_integrator(Integrator::Exact);
/// let out = simulate(&TyreParams::tno_205_60_r15(), &road, &opts).unwrap();
/// assert!(out.column("fz").unwrap().iter().all(|&f| f == 4000.0));
/// ```
pub fn simulate(
    params: &TyreParams,
    road: &[RoadSample],
    opts: &SimOptions,
) -> Result<Output, Error> {
    let model = Model::new(params)?;
    let names = model.column_names();
    let n = model.n;
    let mut sim = Simulator::new(model, opts)?;
    let mut columns: Vec<Vec<f64>> = (0..names.len())
        .map(|_| Vec::with_capacity(road.len()))
        .collect();
    let mut buf = Vec::with_capacity(names.len());
    for s in road {
        let row = sim.push(*s)?;
        buf.clear();
        row.write_values(n, &mut buf);
        for (c, v) in columns.iter_mut().zip(&buf) {
            c.push(*v);
        }
    }
    Ok(Output { names, columns })
}
