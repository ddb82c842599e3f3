//! The in-plane rigid ring: state layout and right-hand side.

use super::mf::MfFx;
use super::params::{InPlaneParams, SlipModel};
use crate::Error;
use crate::model::{Input, Model};
use crate::params::MAX_MASSES;

/// Number of the tyre's own states (belt vertical and fore-aft, wind-up,
/// spins, slip): the whole state of the fixed-axle model.
pub const N_STATES: usize = 8;

/// Capacity of an [`InPlaneState`]: the tyre's states, two per chain mass
/// above the belt, two for the hub's fore-aft motion.
pub const MAX_STATES: usize = N_STATES + 2 * (MAX_MASSES - 1) + 2;

/// The in-plane state vector (the first [`InPlaneModel::n_states`] entries
/// are used; layout in [`idx`]).
pub type InPlaneState = [f64; MAX_STATES];

/// State indices: belt vertical displacement and velocity, belt fore-aft
/// displacement and velocity (from the body's reference, i.e. from the axle
/// when the hub is held), wind-up angle `φ = θ_b − θ_r`, belt spin `Ω_b`,
/// rim spin `Ω_r`, contact slip deflection `u`; then the chain's masses
/// above the belt, top to bottom (`ABOVE + 2j`: `z_j`, `ABOVE + 2j + 1`:
/// `ż_j`), then, with an axle compliance, the hub's fore-aft displacement
/// and velocity ([`InPlaneModel::hub_index`]).
pub mod idx {
    /// `z_b`, m.
    pub const Z: usize = 0;
    /// `ż_b`, m/s.
    pub const VZ: usize = 1;
    /// `x_b`, m.
    pub const X: usize = 2;
    /// `ẋ_b`, m/s.
    pub const VX: usize = 3;
    /// `φ`, rad.
    pub const PHI: usize = 4;
    /// `Ω_b`, rad/s.
    pub const OB: usize = 5;
    /// `Ω_r`, rad/s.
    pub const OR: usize = 6;
    /// `u`, m.
    pub const U: usize = 7;
    /// First state of the chain's masses above the belt.
    pub const ABOVE: usize = 8;
}

/// The forces of one evaluation (N, on the tyre from the road, axle frame).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForces {
    /// Horizontal force `F_X = F_t cos α − F_n sin α`.
    pub fx: f64,
    /// Vertical force `F_Z = F_n cos α + F_t sin α`.
    pub fz: f64,
    /// Normal force `F_n` (≥ 0).
    pub fn_: f64,
    /// Tangential (slip) force `F_t`.
    pub ft: f64,
    /// Transient slip `κ' = u / σ`.
    pub slip: f64,
}

/// How the effective rolling radius is found.
#[derive(Debug, Clone)]
pub(super) enum Radius {
    /// A constant.
    Constant(f64),
    /// MF-Swift with the deflection: `R_Ω` at the run's speed, the static
    /// sidewall compression (m), `ρ_Fz0`, `1/ρ_Fz0` and the law's
    /// `DREFF`, `BREFF`, `FREFF` (the law of [`super::mf::EffectiveRadius`]
    /// with its constants folded).
    Deflection {
        r_omega: f64,
        sidewall0: f64,
        rho_fz0: f64,
        inv_rho_fz0: f64,
        d: f64,
        b: f64,
        f: f64,
    },
}

/// The validated in-plane model at a constant forward speed `V` (free-rolling
/// rim; fixed axle or hub on the vertical chain). See the module
/// documentation for the equations.
///
/// ```
/// use envsim_ringmodel::{InPlaneModel, InPlaneParams};
/// let m = InPlaneModel::new(&InPlaneParams::tno_205_60_r15(), 10.0).unwrap();
/// let free = m.free_belt_modes().unwrap();
/// assert!((free.freq_hz[0] - 67.73).abs() < 1e-6);
/// ```
#[derive(Debug, Clone)]
pub struct InPlaneModel {
    pub(super) params: InPlaneParams,
    pub(super) chain: Model,
    pub(super) speed: f64,
    pub(super) frozen: bool,
    /// The rim's spin is prescribed (`Ω̇_r = 0`; [`InPlaneModel::driven`]).
    pub(super) driven: bool,
    /// The wheel centre's vertical velocity, m/s (0 on a fixed axle; the
    /// belt's states are measured from the wheel centre, the slip velocity
    /// takes the belt's velocity over the road).
    pub(super) axle_vz: f64,
    pub(super) n_states: usize,
    pub(super) m_b: f64,
    pub(super) kx: f64,
    pub(super) cx: f64,
    pub(super) kt: f64,
    pub(super) ct: f64,
    pub(super) radius: Radius,
    pub(super) sigma: f64,
    pub(super) mf: Option<MfFx>,
    /// `(index of x_h, 1/m_h, k_ax, c_ax)`.
    pub(super) hub: Option<(usize, f64, f64, f64)>,
    /// `1/m_b`, `1/I_b`, `1/I_r`, `1/σ`, `V/σ`, `1/FNOMIN`.
    pub(super) inv: [f64; 6],
}

impl InPlaneModel {
    /// Validates `params` and builds the model at the forward speed `speed`
    /// (m/s, finite, ≥ 0).
    pub fn new(params: &InPlaneParams, speed: f64) -> Result<Self, Error> {
        params.validate()?;
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(Error::InvalidOption {
                name: "speed",
                value: speed,
                reason: "must be a finite number >= 0",
            });
        }
        // the vertical law at the run's speed (SPEC §10: its `Q_V2` term), as
        // the vertical model's run has it ([`crate::Simulator`])
        let chain = Model::new(&params.tyre)?.at_speed(speed);
        chain.check_law()?;
        let (kx, cx) = params.fore_aft();
        let (kt, ct) = params.windup();
        let n = chain.n;
        let mut n_states = N_STATES + 2 * (n - 1);
        let hub = match (&params.axle_x, params.hub_mass()) {
            (Some(a), Some(m_h)) => {
                n_states += 2;
                Some((n_states - 2, 1.0 / m_h, a.k, a.c))
            }
            _ => None,
        };
        let radius = match &params.effective_radius {
            None => Radius::Constant(params.rolling_radius),
            Some(law) => {
                let rho_fz0 = law.fnomin / law.vertical_stiffness;
                Radius::Deflection {
                    r_omega: law.free_radius(speed),
                    sidewall0: chain.f_link0[n - 1] / chain.k[n - 1],
                    rho_fz0,
                    inv_rho_fz0: 1.0 / rho_fz0,
                    d: law.dreff,
                    b: law.breff,
                    f: law.freff,
                }
            }
        };
        let mf = match params.slip_model {
            SlipModel::Linear => None,
            SlipModel::Mf => params.mf_fx.clone(),
        };
        Ok(InPlaneModel {
            m_b: params.belt_mass(),
            chain,
            speed,
            frozen: false,
            driven: false,
            axle_vz: 0.0,
            n_states,
            kx,
            cx,
            kt,
            ct,
            radius,
            sigma: params.relaxation_length,
            mf,
            hub,
            inv: [
                1.0 / params.belt_mass(),
                1.0 / params.belt_iyy,
                1.0 / params.rim_iyy,
                1.0 / params.relaxation_length,
                speed / params.relaxation_length,
                1.0 / params.fnomin,
            ],
            params: params.clone(),
        })
    }

    /// The same model with the longitudinal degrees of freedom frozen (`x_b`,
    /// `φ`, the spins, `u` and the hub's fore-aft motion held at their
    /// initial values, `F_t = 0`): the vertical chain alone.
    pub fn frozen(mut self) -> Self {
        self.frozen = true;
        self
    }

    /// The same model with the rim's spin `Ω_r` prescribed instead of free
    /// rolling: `Ω̇_r = 0` inside a step, the caller sets `Ω_r` (the state
    /// [`idx::OR`]) between steps — a wheel centre driven by a host.
    pub fn driven(mut self) -> Self {
        self.driven = true;
        self
    }

    /// The forward speed `V` (m/s, finite, ≥ 0) and the wheel centre's
    /// vertical velocity `vz` (m/s) of the next steps: the slip velocity
    /// `V_sx = (V + ẋ_b) cos α + (ż_b + vz) sin α − r_e Ω_b`, the
    /// relaxation `V/σ` and the free radius `R_Ω(V)` follow; the vertical
    /// chain's contact law keeps the speed [`InPlaneModel::new`] built it at. A value that is not finite is refused.
    pub fn set_motion(&mut self, speed: f64, vz: f64) -> Result<(), Error> {
        for (name, value) in [("speed", speed), ("vz", vz)] {
            if !value.is_finite() || (name == "speed" && speed < 0.0) {
                return Err(Error::InvalidOption {
                    name,
                    value,
                    reason: "must be a finite number (the speed >= 0)",
                });
            }
        }
        self.axle_vz = vz;
        if speed.to_bits() != self.speed.to_bits() {
            self.speed = speed;
            self.inv[4] = speed / self.params.relaxation_length;
            if let (Radius::Deflection { r_omega, .. }, Some(law)) =
                (&mut self.radius, &self.params.effective_radius)
            {
                *r_omega = law.free_radius(speed);
            }
        }
        Ok(())
    }

    /// The parameters.
    pub fn params(&self) -> &InPlaneParams {
        &self.params
    }

    /// The vertical chain model.
    pub fn chain(&self) -> &Model {
        &self.chain
    }

    /// Forward speed, m/s.
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Number of states used (8 for the fixed axle, + 2 per chain mass
    /// above the belt, + 2 with the axle compliance).
    pub fn n_states(&self) -> usize {
        self.n_states
    }

    /// Index of the hub's fore-aft displacement `x_h` (its velocity follows);
    /// `None` without an axle compliance.
    pub fn hub_index(&self) -> Option<usize> {
        self.hub.map(|h| h.0)
    }

    /// The tyre's vertical deflection `ρ` (m, ≥ 0) at state `y` over the
    /// road height `w` (relative to the reference height): the sidewall's
    /// compression plus the contact's (when positive), static values
    /// included — in contact `ρ = ρ_static + w − z_hub`.
    pub fn deflection(&self, y: &InPlaneState, w: f64) -> f64 {
        let n = self.chain.n;
        let sw0 = self.chain.f_link0[n - 1] / self.chain.k[n - 1];
        self.deflection_with(sw0, y, w)
    }

    #[inline(always)]
    fn deflection_with(&self, sidewall0: f64, y: &[f64], w: f64) -> f64 {
        let n = self.chain.n;
        let above = if n >= 2 {
            y[idx::ABOVE + 2 * (n - 2)]
        } else {
            0.0
        };
        self.deflection_of(sidewall0, y[idx::Z], above, w)
    }

    /// The deflection of a belt at `zb` below the mass (or top point) at
    /// `above` over the road height `w`.
    #[inline(always)]
    pub(super) fn deflection_of(&self, sidewall0: f64, zb: f64, above: f64, w: f64) -> f64 {
        let s = self.chain.s0 + w - zb;
        (sidewall0 + zb - above + s.max(0.0)).max(0.0)
    }

    /// The effective rolling radius `r_e` (m) at state `y` and road height `w`.
    pub fn rolling_radius(&self, y: &InPlaneState, w: f64) -> f64 {
        self.radius_at(y, w)
    }

    /// [`InPlaneModel::rolling_radius`] on the first states of any length.
    #[inline(always)]
    fn radius_at(&self, y: &[f64], w: f64) -> f64 {
        let n = self.chain.n;
        if let Radius::Constant(r) = self.radius {
            return r;
        }
        let above = if n >= 2 {
            y[idx::ABOVE + 2 * (n - 2)]
        } else {
            0.0
        };
        self.radius_of(y[idx::Z], above, w)
    }

    /// The effective rolling radius of a belt at `zb` below the mass (or
    /// top point) at `above` over the road height `w`.
    #[inline(always)]
    pub(super) fn radius_of(&self, zb: f64, above: f64, w: f64) -> f64 {
        match self.radius {
            Radius::Constant(r) => r,
            Radius::Deflection {
                r_omega,
                sidewall0,
                rho_fz0,
                inv_rho_fz0,
                d,
                b,
                f,
            } => {
                // EffectiveRadius::radius_from, constants folded
                let rd = self.deflection_of(sidewall0, zb, above, w) * inv_rho_fz0;
                r_omega - rho_fz0 * (d * (b * rd).atan() + f * rd)
            }
        }
    }

    pub(crate) fn input(&self, w: f64, wdot: f64, beta: f64) -> Input {
        self.chain.input(w, wdot, beta)
    }

    /// The slip force `F_t` at the normal load `fn_` and transient slip `slip`.
    #[inline(always)]
    pub(super) fn slip_force(&self, fn_: f64, slip: f64) -> f64 {
        // InPlaneParams::slip_stiffness with 1/FNOMIN folded
        let p = &self.params;
        let dfz = (fn_ - p.fnomin) * self.inv[5];
        let k = fn_ * (p.pkx1 + p.pkx2 * dfz) * (p.pkx3 * dfz).exp();
        match &self.mf {
            None => k * slip,
            Some(mf) => mf.fx0(slip, fn_, k, dfz),
        }
    }

    /// Contact forces for the chain's vertical contact force `fzv`
    /// (`F_n cos α`), the slip deflection `u`, road input `inp` (slope
    /// `beta`).
    #[inline(always)]
    pub(crate) fn forces_from(&self, fzv: f64, u: f64, inp: &Input, beta: f64) -> ContactForces {
        if self.frozen {
            return ContactForces {
                fz: fzv,
                fx: -fzv * beta,
                fn_: fzv / inp.cos,
                ..ContactForces::default()
            };
        }
        let cos = inp.cos;
        let sin = beta * cos;
        let fn_ = fzv / cos;
        let slip = u * self.inv[3];
        let ft = if fzv > 0.0 {
            self.slip_force(fn_, slip)
        } else {
            0.0
        };
        ContactForces {
            fx: ft * cos - fzv * beta,
            fz: fzv + ft * sin,
            fn_,
            ft,
            slip,
        }
    }

    /// The chain's displacements and velocities at `y`, into `z`, `v`.
    #[inline(always)]
    fn chain_state(&self, y: &[f64], z: &mut [f64; MAX_MASSES], v: &mut [f64; MAX_MASSES]) {
        let n = self.chain.n;
        for j in 0..n - 1 {
            z[j] = y[idx::ABOVE + 2 * j];
            v[j] = y[idx::ABOVE + 2 * j + 1];
        }
        z[n - 1] = y[idx::Z];
        v[n - 1] = y[idx::VZ];
    }

    /// The right-hand side `ẏ = f(y, road)` (road height `inp.w`); returns
    /// the contact forces. Only the first [`InPlaneModel::n_states`] entries
    /// of `out` are written.
    pub(crate) fn deriv(
        &self,
        y: &InPlaneState,
        inp: &Input,
        beta: f64,
        out: &mut InPlaneState,
    ) -> ContactForces {
        self.deriv_n(y, inp, beta, out).0
    }

    /// [`InPlaneModel::deriv`] on a state of length `N` (≥
    /// [`InPlaneModel::n_states`]; the first `n_states` entries are read and
    /// written), also returning the effective rolling radius. `N` =
    /// [`N_STATES`] is the fixed axle (one chain mass, no hub): its path has
    /// no chain loop and no hub branch.
    #[inline(always)]
    pub(crate) fn deriv_n<const N: usize>(
        &self,
        y: &[f64; N],
        inp: &Input,
        beta: f64,
        out: &mut [f64; N],
    ) -> (ContactForces, f64) {
        let fixed_axle = N == N_STATES;
        debug_assert!(N >= self.n_states && (!fixed_axle || self.n_states == N_STATES));
        let n = if fixed_axle { 1 } else { self.chain.n };
        let mut z = [0.0; MAX_MASSES];
        let mut v = [0.0; MAX_MASSES];
        let mut a = [0.0; MAX_MASSES];
        if fixed_axle {
            z[0] = y[idx::Z];
            v[0] = y[idx::VZ];
        } else {
            self.chain_state(y, &mut z, &mut v);
        }
        let fzv = self.chain.accel(&z, &v, inp, &mut a);
        let f = self.forces_from(fzv, y[idx::U], inp, beta);
        out[idx::Z] = y[idx::VZ];
        if !fixed_axle {
            for j in 0..n - 1 {
                out[idx::ABOVE + 2 * j] = y[idx::ABOVE + 2 * j + 1];
                out[idx::ABOVE + 2 * j + 1] = a[j];
            }
        }
        let hub = if fixed_axle { None } else { self.hub };
        if self.frozen {
            out[idx::VZ] = a[n - 1];
            for j in idx::X..=idx::U {
                out[j] = 0.0;
            }
            if let Some((i, ..)) = hub {
                out[i] = 0.0;
                out[i + 1] = 0.0;
            }
            return (f, self.radius_at(y, inp.w));
        }
        let cos = inp.cos;
        let sin = beta * cos;
        out[idx::VZ] = a[n - 1] + f.ft * sin * self.inv[0];
        let (xh, vh) = match hub {
            Some((i, ..)) => (y[i], y[i + 1]),
            None => (0.0, 0.0),
        };
        let f_side = self.kx * (y[idx::X] - xh) + self.cx * (y[idx::VX] - vh);
        out[idx::X] = y[idx::VX];
        out[idx::VX] = (f.fx - f_side) * self.inv[0];
        if let Some((i, inv_mh, k_ax, c_ax)) = hub {
            out[i] = vh;
            out[i + 1] = (f_side - k_ax * xh - c_ax * vh) * inv_mh;
        }
        let r = self.radius_at(y, inp.w);
        let rel = y[idx::OB] - y[idx::OR];
        let torque = self.kt * y[idx::PHI] + self.ct * rel;
        out[idx::PHI] = rel;
        out[idx::OB] = (-torque - r * f.ft) * self.inv[1];
        out[idx::OR] = if self.driven {
            0.0
        } else {
            torque * self.inv[2]
        };
        let vsx =
            (self.speed + y[idx::VX]) * cos + (y[idx::VZ] + self.axle_vz) * sin - r * y[idx::OB];
        out[idx::U] = -vsx - self.inv[4] * y[idx::U];
        (f, r)
    }

    /// The wind-up torque the sidewall applies to the rim, N·m
    /// (`k_bθ φ + c_bθ (Ω_b − Ω_r)`, positive spinning the rim forward).
    pub fn rim_torque(&self, y: &InPlaneState) -> f64 {
        if self.frozen {
            return 0.0;
        }
        self.kt * y[idx::PHI] + self.ct * (y[idx::OB] - y[idx::OR])
    }

    /// Force on the body from the tyre: `(horizontal, vertical)`, N — the
    /// fore-aft axle link (the sidewall's fore-aft force when the hub is
    /// held) and the chain's top link ([`Model::static_top_force`] plus the
    /// deviation).
    pub fn axle_forces(&self, y: &InPlaneState, fzv: f64) -> (f64, f64) {
        let mut z = [0.0; MAX_MASSES];
        let mut v = [0.0; MAX_MASSES];
        self.chain_state(y, &mut z, &mut v);
        let fa = self.chain.top_force(&z, &v, fzv);
        let fx = match self.hub {
            Some((i, _, k, c)) => k * y[i] + c * y[i + 1],
            None => self.kx * y[idx::X] + self.cx * y[idx::VX],
        };
        (fx, fa)
    }
}
