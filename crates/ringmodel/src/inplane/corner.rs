//! The in-plane ring below a moving body point: a vehicle's corner, the
//! in-plane counterpart of [`Model::corner_accel`](crate::Model::corner_accel).
//!
//! The vertical chain (the unsprung mass on the suspension, the belt) keeps
//! its displacements and velocities in the caller's arrays, measured from
//! the static position as the vertical corner's are; the longitudinal states
//! (belt fore-aft, wind-up, spins, slip, the hub's fore-aft motion) are a
//! [`LongState`]. The equations are those of the module [`crate::inplane`]
//! with the chain's top link attached to the body point: the slip velocity
//! takes the belt's absolute vertical velocity, the fore-aft states are
//! measured from the body (which moves at the constant speed `V`). With the
//! body point at rest this is the fixed-axle in-plane model of the same
//! chain, operation for operation.

use super::model::{InPlaneModel, InPlaneState, idx};
use crate::model::{CornerRoad, CornerTop};
use crate::params::MAX_MASSES;

/// Number of longitudinal states of an in-plane corner ([`long`]).
pub const N_LONG: usize = 8;

/// The longitudinal states of an in-plane corner (layout in [`long`]; the
/// hub's two are 0 without an axle compliance).
pub type LongState = [f64; N_LONG];

/// Indices of a [`LongState`].
pub mod long {
    /// Belt fore-aft displacement from the axle `x_b`, m.
    pub const X: usize = 0;
    /// `ẋ_b`, m/s.
    pub const VX: usize = 1;
    /// Wind-up angle `φ = θ_b − θ_r`, rad.
    pub const PHI: usize = 2;
    /// Belt spin `Ω_b`, rad/s.
    pub const OB: usize = 3;
    /// Rim spin `Ω_r`, rad/s.
    pub const OR: usize = 4;
    /// Contact slip deflection `u`, m.
    pub const U: usize = 5;
    /// Hub fore-aft displacement `x_h` (with an axle compliance), m.
    pub const XH: usize = 6;
    /// `ẋ_h`, m/s.
    pub const VH: usize = 7;
}

/// The forces of an in-plane corner at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InPlaneCornerForces {
    /// Vertical road force on the tyre `F_Z`, N (0 when lifted off).
    pub fz: f64,
    /// Horizontal road force on the tyre `F_X`, N (forward positive).
    pub fx: f64,
    /// Total force in the top link, N (as [`crate::CornerForces::top`]).
    pub top: f64,
    /// Fore-aft force of the wheel on the body, N: the sidewall's
    /// `k_bx x_b + c_bx ẋ_b`, or the axle link's `k_ax x_h + c_ax ẋ_h` with
    /// an axle compliance (a quarter car's `f_axle_x`).
    pub fx_axle: f64,
    /// Transient slip `κ' = u / σ`.
    pub slip: f64,
    /// Effective rolling radius `r_e`, m.
    pub r_e: f64,
}

impl InPlaneModel {
    /// The longitudinal states of a full in-plane state `y` (the hub's
    /// from [`InPlaneModel::hub_index`], else 0).
    pub fn long_state(&self, y: &InPlaneState) -> LongState {
        let mut l = [0.0; N_LONG];
        for (k, i) in [idx::X, idx::VX, idx::PHI, idx::OB, idx::OR, idx::U]
            .into_iter()
            .enumerate()
        {
            l[k] = y[i];
        }
        if let Some(i) = self.hub_index() {
            l[long::XH] = y[i];
            l[long::VH] = y[i + 1];
        }
        l
    }

    /// Accelerations `a` of the chain's masses (entries `0..n`, as
    /// [`crate::Model::corner_accel`]) and the derivatives `dl` of the
    /// longitudinal states `l` at displacements `z`, velocities `v` (from the
    /// static position), the top link attached to `top`, on the road `road`;
    /// returns the corner's forces. The chain needs a top link
    /// ([`crate::Model::has_top_link`]). Only `dl[..6]` and, with an axle
    /// compliance, `dl[6..]` are written.
    ///
    /// ```
    /// use envsim_ringmodel::{CornerRoad, CornerTop, InPlaneModel, InPlaneParams, MAX_MASSES,
    ///     N_LONG};
    /// let m = InPlaneModel::new(&InPlaneParams::tno_205_60_r15(), 20.0).unwrap();
    /// let l = m.long_state(&m.rest());
    /// let (z, v) = ([0.0; MAX_MASSES], [0.0; MAX_MASSES]);
    /// let (mut a, mut dl) = ([0.0; MAX_MASSES], [0.0; N_LONG]);
    /// let f = m.corner_accel(CornerTop::default(), &z, &v, &l, CornerRoad::default(), &mut a,
    ///     &mut dl);
    /// // free rolling on a flat road: no fore-aft force, the spin steady
    /// assert!(f.fx.abs() < 1e-9 && dl[3].abs() < 1e-9);
    /// ```
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub fn corner_accel(
        &self,
        top: CornerTop,
        z: &[f64; MAX_MASSES],
        v: &[f64; MAX_MASSES],
        l: &LongState,
        road: CornerRoad,
        a: &mut [f64; MAX_MASSES],
        dl: &mut LongState,
    ) -> InPlaneCornerForces {
        let beta = road.beta;
        let inp = self.input(road.w, road.wdot, beta);
        let cf = self.chain.corner_accel_at(top, z, v, &inp, a);
        let f = self.forces_from(cf.fz, l[long::U], &inp, beta);
        let n = self.chain.n;
        let above = if n >= 2 { z[n - 2] } else { top.z };
        let (xh, vh) = match self.hub {
            Some(_) => (l[long::XH], l[long::VH]),
            None => (0.0, 0.0),
        };
        let fx_axle = match self.hub {
            Some((_, _, k, c)) => k * xh + c * vh,
            None => self.kx * l[long::X] + self.cx * l[long::VX],
        };
        let r = self.radius_of(z[n - 1], above, inp.w);
        let forces = InPlaneCornerForces {
            fz: f.fz,
            fx: f.fx,
            top: cf.top,
            fx_axle,
            slip: f.slip,
            r_e: r,
        };
        if self.frozen {
            for d in dl.iter_mut().take(if self.hub.is_some() { 8 } else { 6 }) {
                *d = 0.0;
            }
            return forces;
        }
        // the quarter car's `deriv_n`, operation for operation
        let cos = inp.cos;
        let sin = beta * cos;
        a[n - 1] += f.ft * sin * self.inv[0];
        let f_side = self.kx * (l[long::X] - xh) + self.cx * (l[long::VX] - vh);
        dl[long::X] = l[long::VX];
        dl[long::VX] = (f.fx - f_side) * self.inv[0];
        if let Some((_, inv_mh, k_ax, c_ax)) = self.hub {
            dl[long::XH] = vh;
            dl[long::VH] = (f_side - k_ax * xh - c_ax * vh) * inv_mh;
        }
        let rel = l[long::OB] - l[long::OR];
        let torque = self.kt * l[long::PHI] + self.ct * rel;
        dl[long::PHI] = rel;
        dl[long::OB] = (-torque - r * f.ft) * self.inv[1];
        dl[long::OR] = if self.driven {
            0.0
        } else {
            torque * self.inv[2]
        };
        let vsx =
            (self.speed + l[long::VX]) * cos + (v[n - 1] + self.axle_vz) * sin - r * l[long::OB];
        dl[long::U] = -vsx - self.inv[4] * l[long::U];
        forces
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Input;
    use crate::{InPlaneParams, MAX_STATES, TopKind, TyreParams};

    /// The in-plane quarter car's chain below a fixed top (the body point).
    fn corner_params(axle: bool) -> InPlaneParams {
        let mut p = InPlaneParams::quarter_car();
        p.tyre = TyreParams::quarter_car();
        p.tyre.masses.remove(0);
        p.tyre.top.kind = TopKind::Fixed;
        p.tyre.top.static_load = Some(4000.0);
        if axle {
            p.axle_x = Some(crate::AxleCompliance::default());
        }
        p
    }

    #[test]
    fn top_at_rest_is_the_fixed_axle_derivative_bit_for_bit() {
        for (axle, mf) in [(false, false), (true, false), (false, true), (true, true)] {
            let mut p = corner_params(axle);
            if mf {
                p.slip_model = crate::SlipModel::Mf;
            }
            let m = InPlaneModel::new(&p, 20.0).unwrap();
            let n = m.chain().n_masses();
            let mut y = m.rest();
            // an arbitrary state off the equilibrium
            for (k, v) in y.iter_mut().take(m.n_states()).enumerate() {
                *v += 1e-4 * ((k as f64 + 1.0) * 1.7).sin();
            }
            for (w, wdot, beta) in [(0.0, 0.0, 0.0), (0.003, 0.4, 0.2), (-0.02, -1.0, -0.1)] {
                let inp: Input = m.input(w, wdot, beta);
                let mut dy = [0.0; MAX_STATES];
                let cf = m.deriv_n(&y, &inp, beta, &mut dy);
                let (mut z, mut v) = ([0.0; MAX_MASSES], [0.0; MAX_MASSES]);
                for j in 0..n - 1 {
                    z[j] = y[idx::ABOVE + 2 * j];
                    v[j] = y[idx::ABOVE + 2 * j + 1];
                }
                z[n - 1] = y[idx::Z];
                v[n - 1] = y[idx::VZ];
                let l = m.long_state(&y);
                let (mut a, mut dl) = ([0.0; MAX_MASSES], [0.0; N_LONG]);
                let road = CornerRoad { w, wdot, beta };
                let f = m.corner_accel(CornerTop::default(), &z, &v, &l, road, &mut a, &mut dl);
                let bits = |x: f64| x.to_bits();
                assert_eq!(bits(f.fz), bits(cf.0.fz));
                assert_eq!(bits(f.fx), bits(cf.0.fx));
                assert_eq!(bits(f.slip), bits(cf.0.slip));
                assert_eq!(bits(f.r_e), bits(cf.1));
                let (fax, faz) = m.axle_forces(&y, cf.0.fz);
                assert_eq!(bits(f.fx_axle), bits(fax));
                assert_eq!(bits(f.top), bits(faz), "axle {axle} mf {mf}");
                assert_eq!(bits(a[n - 1]), bits(dy[idx::VZ]));
                for j in 0..n - 1 {
                    assert_eq!(bits(a[j]), bits(dy[idx::ABOVE + 2 * j + 1]));
                }
                let want = m.long_state(&dy);
                for k in 0..N_LONG {
                    assert_eq!(bits(dl[k]), bits(want[k]), "state {k} axle {axle} mf {mf}");
                }
            }
        }
    }
}

#[cfg(test)]
mod speed_tests {
    use crate::{InPlaneModel, InPlaneParams, Model, VerticalLaw};

    #[test]
    fn the_ring_chain_has_the_vertical_law_at_the_run_speed() {
        // SPEC §10: the vertical law's speed term Q_V2 belongs to the tyre
        // at its speed; the ring's chain is the vertical model at that speed
        let mut p = InPlaneParams::tno_205_60_r15();
        p.tyre.vertical = Some(VerticalLaw {
            q_v2: 0.04,
            ..VerticalLaw::default()
        });
        let ring = InPlaneModel::new(&p, 30.0).unwrap();
        let want = Model::new(&p.tyre).unwrap().at_speed(30.0);
        let still = Model::new(&p.tyre).unwrap();
        assert!(want.static_compression() < still.static_compression());
        assert_eq!(
            ring.chain().static_compression().to_bits(),
            want.static_compression().to_bits()
        );
    }
}
