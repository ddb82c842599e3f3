//! The validated chain model [`Model`] and everything `impl Model`:
//! building and the static state (`mod.rs`), the forces of the links, the
//! contact and bottoming (`forces.rs`, `bottoming.rs`), the contact law in
//! force and the static equilibrium (`contact.rs`), the linearised system,
//! modes and RK4's limit (`linear.rs`), the frequency response (`frf.rs`).
//!
//! The contact law itself ([`crate::law`]) knows no `Model`.

use nalgebra::{DMatrix, DVector};

use crate::Error;
use crate::law::{Bottoming, Law};
use crate::params::{MAX_MASSES, TopKind, TyreParams};

mod axle;
mod axle_inplane;
mod bottoming;
mod contact;
mod corner;
mod forces;
mod frf;
mod linear;

pub use axle::{AxleForces, AxleMotion, AxleRk4, AxleStepper};
pub use axle_inplane::{AxleInPlane, InPlaneAxleForces, shift_speed};
pub use corner::{CornerForces, CornerRoad, CornerTop};
pub(crate) use linear::{rk4_amplification, rk4_radius};

/// The road input at one instant, relative to the reference height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Input {
    /// Effective road height minus the initial height, m.
    pub w: f64,
    /// Road velocity `dw/dt`, m/s.
    pub wdot: f64,
    /// `cos α`.
    pub cos: f64,
    /// `k_vr cos²α + k_cr sin²α`, N/m.
    pub k_eff: f64,
    /// The static-compression force at this stiffness, `F0 k_eff / k_vr`, N
    /// (exactly `F0` on a flat road).
    pub f_pre: f64,
    /// `k_eff / k_vr` (exactly 1 on a flat road): the slope's scaling of a
    /// non-linear spring law.
    pub ratio: f64,
}

/// A validated, ready-to-run chain model built from [`TyreParams`].
///
/// State variables are the displacements `z_j` (m, positive up) and
/// velocities `v_j` of the masses from their static equilibrium on a flat road
/// at the initial road height. With links numbered like the masses below
/// them (link `j` sits above mass `j`; link `n` is the contact), the force in
/// link `j` (compression positive) is
///
/// ```text
/// F_j = F_j0 + k_j (z_j − z_{j−1}) + c_j (v_j − v_{j−1})       (z_{−1} = 0: fixed axle)
/// ```
///
/// with the static preload `F_j0 = F0 − g Σ_{i≥j} m_i`, and the contact force is
///
/// ```text
/// s   = F0/k_vr + w − z_b                        (compression, m)
/// F_n = k_eff s + c_vr (ẇ − v_b),  k_eff = k_vr cos²α + k_cr sin²α
/// f_z = F_n cos α   if s > 0 and F_n > 0,   else 0   (lift-off: never pulls)
/// ```
///
/// so that `m_j a_j = F_{j+1} − F_j − m_j g`. With the MF vertical law
/// ([`crate::VerticalLaw`]) the contact link's spring is the residual law
/// `P(s)` for which the links below the rim and the contact link in series
/// follow MF's whole-tyre `F(ρ)`. With bottoming an element between the rim
/// and the road acts on the whole-tyre deflection `ρ`
/// ([`Model::tyre_deflection`]; on the rim mass, and in the road force
/// `f_z`): `BOTTOM_STIFF · max(0, ρ − ρ_btm)` in parallel, or its excess
/// over the contact force (MF 6.2's `max`), see
/// [`Model::bottoming_added`]. Gravity and the preloads cancel
/// exactly at rest, and the in-contact system at `α = 0` is linear:
/// `M ä + C ż + K z = b_k w + b_c ẇ` ([`Model::linear_system`]).
///
/// ```
/// use envsim_ringmodel::{Model, TyreParams};
/// let model = Model::new(&TyreParams::tno_205_60_r15()).unwrap();
/// let modes = model.modes().unwrap();
/// assert!((modes.freq_hz[0] - 81.6).abs() < 0.2);
/// ```
#[derive(Debug, Clone)]
pub struct Model {
    params: TyreParams,
    pub(crate) n: usize,
    pub(crate) fixed: bool,
    pub(crate) m: [f64; MAX_MASSES],
    pub(crate) inv_m: [f64; MAX_MASSES],
    /// Stiffness of the link above mass j (0 above a free top).
    pub(crate) k: [f64; MAX_MASSES],
    pub(crate) c: [f64; MAX_MASSES],
    /// Static force in the link above mass j, N (compression positive).
    pub(crate) f_link0: [f64; MAX_MASSES],
    pub(crate) k_vr: f64,
    pub(crate) k_cr: f64,
    pub(crate) c_vr: f64,
    /// Static contact load, N.
    pub(crate) f0: f64,
    /// The non-linear spring law of the contact link (`None`: the linear
    /// spring `k_vr`, on its own code path).
    pub(crate) law: Option<Law>,
    /// Static compression of the contact link, m.
    pub(crate) s0: f64,
    /// The rim mass (`None`: the fixed axle), see [`crate::VerticalLaw::rim`].
    pub(crate) rim: Option<usize>,
    /// Compliance of the links between the rim and the contact link (the
    /// sidewall in series), m/N.
    pub(crate) q_links: f64,
    /// Bottoming between the rim and the road (`None`: off).
    pub(crate) btm: Option<Bottoming>,
    names: Vec<String>,
}

/// The linearised in-contact system at zero slope:
/// `M z̈ + C ż + K z = b_k w + b_c ẇ`, in the model's deviation coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSystem {
    /// Mass matrix (diagonal), kg.
    pub m: DMatrix<f64>,
    /// Damping matrix (tridiagonal), N·s/m.
    pub c: DMatrix<f64>,
    /// Stiffness matrix (tridiagonal), N/m.
    pub k: DMatrix<f64>,
    /// Force per metre of road height (`k_vr` on the lowest mass), N/m.
    pub b_k: DVector<f64>,
    /// Force per m/s of road velocity (`c_vr` on the lowest mass), N·s/m.
    pub b_c: DVector<f64>,
}

impl LinearSystem {
    /// First-order form `ẋ = A x + B [w, ẇ]ᵀ` with `x = [z; v]` (2n states).
    pub fn state_space(&self) -> (DMatrix<f64>, DMatrix<f64>) {
        let n = self.m.nrows();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        let mut b = DMatrix::zeros(2 * n, 2);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            let im = 1.0 / self.m[(i, i)];
            for j in 0..n {
                a[(n + i, j)] = -self.k[(i, j)] * im;
                a[(n + i, n + j)] = -self.c[(i, j)] * im;
            }
            b[(n + i, 0)] = self.b_k[i] * im;
            b[(n + i, 1)] = self.b_c[i] * im;
        }
        (a, b)
    }
}

/// Natural frequencies, damping ratios and mode shapes of the linearised
/// in-contact model (lowest frequency first).
#[derive(Debug, Clone, PartialEq)]
pub struct Modes {
    /// Undamped natural frequency `|λ| / 2π` of each mode, Hz, from the
    /// eigenvalues `λ` of the state matrix `A`.
    pub freq_hz: Vec<f64>,
    /// Damping ratio `−Re λ / |λ|` of each mode.
    pub damping_ratio: Vec<f64>,
    /// Damped natural frequency `|Im λ| / 2π`, Hz (0 for an over-damped pair).
    pub damped_freq_hz: Vec<f64>,
    /// Mode shapes: `shapes[mode][mass]`, the undamped (classical) normal mode
    /// `K φ = ω² M φ` paired with the damped mode by frequency order, scaled
    /// so that the largest component is +1.
    pub shapes: Vec<Vec<f64>>,
    /// The mass names, in the order of the shape components.
    pub names: Vec<String>,
}

impl Model {
    /// Validates `params` and builds the model.
    pub fn new(params: &TyreParams) -> Result<Self, Error> {
        params.validate()?;
        let n = params.masses.len();
        let fixed = params.top.kind == TopKind::Fixed;
        let f0 = params.static_load();
        let mut m = [1.0; MAX_MASSES];
        let mut inv_m = [1.0; MAX_MASSES];
        let mut k = [0.0; MAX_MASSES];
        let mut c = [0.0; MAX_MASSES];
        let mut f_link0 = [0.0; MAX_MASSES];
        for (j, mp) in params.masses.iter().enumerate() {
            m[j] = mp.mass;
            inv_m[j] = 1.0 / mp.mass;
            k[j] = mp.k;
            c[j] = mp.c;
            let below: f64 = params.masses[j..].iter().map(|q| q.mass).sum();
            f_link0[j] = if j == 0 && !fixed {
                0.0
            } else {
                f0 - params.gravity * below
            };
        }
        let k_vr = params.contact.k;
        let rim = params.rim_node()?;
        let q_links = params.sidewall_compliance(rim);
        let btm = params.vertical.as_ref().and_then(|v| {
            v.bottom_deflection().map(|rho_btm| Bottoming {
                k: v.bottom_stiff,
                rho_btm,
                form: v.bottoming,
            })
        });
        let mut model = Model {
            params: params.clone(),
            n,
            fixed,
            m,
            inv_m,
            k,
            c,
            f_link0,
            k_vr: params.contact.k,
            k_cr: params.k_cr(),
            c_vr: params.contact.c,
            f0,
            law: None,
            s0: f0 / k_vr,
            rim,
            q_links,
            btm,
            names: params.masses.iter().map(|q| q.name.clone()).collect(),
        };
        model.set_speed(0.0);
        model.check_law()?;
        // the static equilibrium must not bottom (at standstill the contact
        // spring is softest: no speed gives a larger deflection)
        if let Some(b) = &model.btm {
            let rho0 = model.static_tyre_deflection();
            if rho0.is_nan() || rho0 >= b.rho_btm {
                return Err(Error::InvalidParameter {
                    key: "vertical.bottom_offst".into(),
                    value: params
                        .vertical
                        .as_ref()
                        .map_or(f64::NAN, |v| v.bottom_offst),
                    reason: "leaves the static load bottomed: the static tyre deflection reaches unloaded_radius - rim_radius - bottom_offst",
                });
            }
        }
        Ok(model)
    }

    /// The parameters the model was built from.
    pub fn params(&self) -> &TyreParams {
        &self.params
    }

    /// Number of masses.
    pub fn n_masses(&self) -> usize {
        self.n
    }

    /// The mass names, top to bottom.
    pub fn mass_names(&self) -> &[String] {
        &self.names
    }

    /// Static contact force on a flat road, N.
    pub fn static_load(&self) -> f64 {
        self.f0
    }

    /// Static force in the top link, N: the link to the fixed axle, or with a
    /// free top the link below the first mass (the suspension of a quarter
    /// car; the contact when there is a single mass).
    pub fn static_top_force(&self) -> f64 {
        match self.top_link() {
            Some(j) => self.f_link0[j],
            None => self.f0,
        }
    }

    /// Index of the top link (None: the contact is the top link).
    pub(crate) fn top_link(&self) -> Option<usize> {
        if self.fixed {
            Some(0)
        } else if self.n >= 2 {
            Some(1)
        } else {
            None
        }
    }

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
