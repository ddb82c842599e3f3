//! The complete rigid ring in the wheel plane: the belt's fore-aft,
//! vertical and wind-up motion on the sidewall, a free-rolling rim, and the
//! contact's longitudinal slip with first-order relaxation, on a fixed axle
//! (a cleat-drum rig) or under the vertical chain's hub (the quarter car),
//! the hub optionally on a fore-aft axle compliance.
//!
//! # Equations
//!
//! States `y = [z_b, ż_b, x_b, ẋ_b, φ, Ω_b, Ω_r, u]` ([`idx`]): belt
//! vertical and fore-aft displacement from the axle, wind-up angle
//! `φ = θ_b − θ_r`, belt and rim spin (positive rolling forward), slip
//! deflection of the contact `u`. With the effective road `w`, `β = tan α`:
//!
//! ```text
//! F_n = the vertical chain's contact normal force (residual spring, law, damper; ≥ 0)
//! κ'  = u / σ,             F_t = K(F_n) κ'  or  Fx0(κ', F_n) (MfFx)   (0 when lifted off)
//! K(F) = F (PKX1 + PKX2 dfz) exp(PKX3 dfz),  dfz = (F − FNOMIN)/FNOMIN   (MF 6.1 pure slip)
//! r_e = r_e(ρ), ρ = the tyre's deflection (EffectiveRadius; or a constant)
//! F_X = F_t cos α − F_n sin α,   F_Z = F_n cos α + F_t sin α
//! m_b z̈_b = (the vertical chain's belt equation with F_n cos α) + F_t sin α
//! m_b ẍ_b = F_X − k_bx (x_b − x_h) − c_bx (ẋ_b − ẋ_h)
//! m_h ẍ_h = k_bx (x_b − x_h) + c_bx (ẋ_b − ẋ_h) − k_ax x_h − c_ax ẋ_h   (x_h ≡ 0 without compliance)
//! I_b Ω̇_b = −k_bθ φ − c_bθ (Ω_b − Ω_r) − r_e F_t
//! I_r Ω̇_r =  k_bθ φ + c_bθ (Ω_b − Ω_r)              (free rolling: no drive torque)
//! V_sx = (V + ẋ_b) cos α + ż_b sin α − r_e Ω_b     (slip velocity along the effective plane)
//! u̇   = −V_sx − (V/σ) u                            (first-order relaxation, length σ)
//! ```
//!
//! Sources: the rigid-ring structure and the `[STRUCTURAL]` frequencies as
//! free-tyre modes on a fixed rim — Zegelaar (1998) and Schmeitz (2004)
//! (TU Delft theses), Pacejka, *Tire and Vehicle Dynamics*, ch. 9 (MF-Swift);
//! the transient slip equation `du/dt + V u/σ = −V_sx`, `κ' = u/σ` —
//! Pacejka ch. 7 (first-order relaxation); the slip stiffness — MF 6.1
//! pure longitudinal slip (`K_xκ`) and the full curve (Pacejka 3rd ed.
//! §4.3.2, [`MfFx`]); the effective rolling radius with the deflection —
//! Besselink, Schmeitz & Pacejka (2010), MF-Swift ([`EffectiveRadius`]).
//! The same `r_e` is the slip velocity's radius and the lever arm of `F_t`
//! on the belt, so that with damping off the contact only stores energy in
//! the slip spring. No rolling resistance is modelled: on a flat road at
//! constant speed the steady state has `F_X = 0`. `σ` is a constant (a
//! choice, see [`InPlaneParams::tno_205_60_r15`]). The body above the hub
//! moves at the constant speed `V` (its fore-aft motion is not modelled).

mod corner;
mod linear;
mod mf;
mod model;
mod params;
mod sim;

pub use corner::{InPlaneCornerForces, LongState, N_LONG, long};
pub use linear::{InPlaneModes, modes_of};
pub(crate) use linear::{eigenvalues, matrix_exp, symmetric_eigen};
pub use mf::{EPSILON_X, EffectiveRadius, MfFx};
pub use model::{ContactForces, InPlaneModel, InPlaneState, MAX_STATES, N_STATES, idx};
pub use params::{
    AxleCompliance, InPlaneOptions, InPlaneParams, SlipModel, half_contact_length, tno_inplane,
};
pub use sim::{InPlaneStepper, in_plane_column_names, simulate_in_plane};
