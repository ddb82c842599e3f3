//! The chain below a moving point: the corner of a vehicle. The top link of
//! a fixed-top chain ([`crate::TopKind::Fixed`]) is attached to a point that
//! moves (a body point), so that a vehicle integrates its body and every
//! corner's chain in one step with the tyre physics of this crate, written
//! once: the fixed axle is the case of a top at rest.

use super::Model;
use crate::params::MAX_MASSES;

/// The effective road under one corner at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CornerRoad {
    /// Effective road height minus the initial height, m.
    pub w: f64,
    /// Road velocity `dw/dt`, m/s.
    pub wdot: f64,
    /// Effective road slope `β = dw/dx`.
    pub beta: f64,
}

/// The point the top link is attached to, and an extra force in that link.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CornerTop {
    /// Displacement of the top point from its static position, m (up).
    pub z: f64,
    /// Its velocity, m/s.
    pub v: f64,
    /// An extra force in the top link, N (compression positive: it pushes
    /// the top point up and the first mass down), e.g. an anti-roll bar's.
    pub extra: f64,
}

/// The forces of a corner at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerForces {
    /// Vertical road force, N (0 when lifted off).
    pub fz: f64,
    /// Total force in the top link, N (compression positive; the static
    /// value is [`Model::static_top_force`]); it pushes the top point up.
    pub top: f64,
}

impl Model {
    /// Whether the chain has a top link (a fixed top), so that it can hang
    /// below a moving point ([`Model::corner_accel`]).
    pub fn has_top_link(&self) -> bool {
        self.fixed
    }

    /// Mass `j` of the chain (top to bottom), kg.
    pub fn mass(&self, j: usize) -> f64 {
        self.m[j]
    }

    /// Stiffness and damping of the link above mass `j` (N/m, N·s/m).
    pub fn link(&self, j: usize) -> (f64, f64) {
        (self.k[j], self.c[j])
    }

    /// Accelerations `a` (m/s², entries `0..n`) of the chain's masses at
    /// displacements `z` and velocities `v` (from the static equilibrium),
    /// with the top link attached to `top` and the road `road`; returns the
    /// road force and the top link's force. The same forces as a fixed-axle
    /// run (which is `top` at rest): the contact law, bottoming and lift-off
    /// of [`Model`]. With a free top (no top link) `top` is ignored.
    ///
    /// ```
    /// use envsim_ringmodel::{CornerRoad, CornerTop, Model, TyreParams, MAX_MASSES};
    /// let m = Model::new(&TyreParams::tno_205_60_r15()).unwrap();
    /// let (z, v) = ([0.0; MAX_MASSES], [0.0; MAX_MASSES]);
    /// let mut a = [0.0; MAX_MASSES];
    /// // the axle 1 mm down: the sidewall pushes the belt down, the axle up
    /// let top = CornerTop { z: -0.001, ..CornerTop::default() };
    /// let f = m.corner_accel(top, &z, &v, CornerRoad::default(), &mut a);
    /// assert_eq!(f.fz, 4000.0);
    /// assert!(a[0] < 0.0 && f.top > m.static_top_force());
    /// ```
    #[inline]
    pub fn corner_accel(
        &self,
        top: CornerTop,
        z: &[f64; MAX_MASSES],
        v: &[f64; MAX_MASSES],
        road: CornerRoad,
        a: &mut [f64; MAX_MASSES],
    ) -> CornerForces {
        let inp = self.input(road.w, road.wdot, road.beta);
        self.corner_accel_at(top, z, v, &inp, a)
    }

    /// [`Model::corner_accel`] on the road input `inp` already formed (the
    /// in-plane ring's corner reads it too).
    #[inline(always)]
    pub(crate) fn corner_accel_at(
        &self,
        top: CornerTop,
        z: &[f64; MAX_MASSES],
        v: &[f64; MAX_MASSES],
        inp: &super::Input,
        a: &mut [f64; MAX_MASSES],
    ) -> CornerForces {
        let inp = *inp;
        let (zt, vt, fx) = if self.fixed {
            (top.z, top.v, top.extra)
        } else {
            (0.0, 0.0, 0.0)
        };
        if self.fixed && self.rim.is_none() && self.btm.is_some() {
            // The rim is the top point itself (`vertical.rim = "axle"`):
            // bottoming acts between it and the road, its deflection
            // measured from the moving top, its force pushing the top up.
            let n = self.n;
            let fc = self.contact_force(z[n - 1], v[n - 1], &inp);
            self.net_forces_below(z, v, fc, zt, vt, fx, a);
            let fb = self.bottoming_added(z, inp.w - zt, fc);
            for j in 0..n {
                a[j] *= self.inv_m[j];
            }
            let top = self.f_link0[0] + self.k[0] * (z[0] - zt) + self.c[0] * (v[0] - vt) + fx;
            return CornerForces {
                fz: fc + fb,
                top: top + fb,
            };
        }
        let fz = self.accel_below(z, v, &inp, zt, vt, fx, a);
        let top = if self.fixed {
            self.f_link0[0] + self.k[0] * (z[0] - zt) + self.c[0] * (v[0] - vt) + fx
        } else {
            self.top_force(z, v, fz)
        };
        CornerForces { fz, top }
    }
}
