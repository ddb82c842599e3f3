//! The vehicle model: the body (heave, pitch, and for the full car roll), the
//! optional seat, and one rigid-ring chain of `envsim-ringmodel` per corner
//! hanging below its body point ([`Model::corner_accel`]).

use envsim_ringmodel::{
    CornerForces, CornerRoad, CornerTop, InPlaneCornerForces, InPlaneModel, LongState, MAX_MASSES,
    MassParams, Model, N_LONG, STANDARD_GRAVITY,
};

use crate::Error;
use crate::params::VehicleParams;

/// Most corners.
pub const MAX_CORNERS: usize = 4;
/// Size of the generalised coordinate arrays: body (3), seat (1), corners.
pub const N_DOF: usize = 4 + MAX_CORNERS * MAX_MASSES;
/// Index of the seat coordinate.
pub const SEAT: usize = 3;
/// Size of the longitudinal state array of the in-plane corners:
/// [`N_LONG`] per corner ([`VehicleState::l`]).
pub const N_LONG_ALL: usize = MAX_CORNERS * N_LONG;

/// Index of mass `j` of corner `i` in the coordinate arrays.
#[inline(always)]
pub const fn corner_dof(i: usize, j: usize) -> usize {
    4 + i * MAX_MASSES + j
}

/// The coordinates of the corner starting at `o` (its chain's masses).
#[inline(always)]
pub(crate) fn chunk(x: &[f64; N_DOF], o: usize) -> &[f64; MAX_MASSES] {
    (&x[o..o + MAX_MASSES])
        .try_into()
        .expect("a corner's coordinates lie inside N_DOF")
}

/// Half car or full car.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// One side of a left–right symmetric car: half the body mass and half
    /// the pitch inertia on one front and one rear corner (heave, pitch).
    Half,
    /// Four corners (heave, pitch, roll).
    Full,
}

/// The state: displacements `q` and velocities `u` of every coordinate from
/// the static equilibrium on a flat road (m, rad; up, nose up, left up).
/// Layout: `q[0]` heave, `q[1]` pitch, `q[2]` roll, `q[SEAT]` the seat,
/// then [`corner_dof`]`(i, j)`; unused entries stay 0. With the in-plane
/// ring ([`Vehicle::with_in_plane`]) `l[N_LONG i ..]` holds corner `i`'s
/// longitudinal states ([`envsim_ringmodel::long`]); 0 otherwise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleState {
    /// Time, s.
    pub t: f64,
    /// Displacements.
    pub q: [f64; N_DOF],
    /// Velocities.
    pub u: [f64; N_DOF],
    /// The in-plane corners' longitudinal states (first order).
    pub l: [f64; N_LONG_ALL],
}

impl VehicleState {
    /// At rest in the static equilibrium (the longitudinal states 0: for a
    /// car with the in-plane ring start from [`Vehicle::rest_state`]).
    pub fn rest() -> Self {
        VehicleState {
            t: 0.0,
            q: [0.0; N_DOF],
            u: [0.0; N_DOF],
            l: [0.0; N_LONG_ALL],
        }
    }
}

/// The longitudinal states of corner `i` in `l`.
#[inline(always)]
pub(crate) fn long_chunk(l: &[f64; N_LONG_ALL], i: usize) -> &LongState {
    (&l[N_LONG * i..N_LONG * (i + 1)])
        .try_into()
        .expect("a corner's longitudinal states lie inside N_LONG_ALL")
}

/// One corner: its body point and its chain.
#[derive(Debug, Clone)]
pub struct Corner {
    /// Name: `fl`, `fr`, `rl`, `rr` (full car) or `f`, `r` (half car).
    pub name: &'static str,
    /// Position ahead of the centre of mass, m.
    pub x: f64,
    /// Position left of the centre of mass, m.
    pub y: f64,
    /// Axle index: 0 front, 1 rear.
    pub axle: usize,
    /// The chain: the unsprung mass on the suspension, then the tyre.
    pub model: Model,
    /// The in-plane ring on this chain ([`Vehicle::with_in_plane`]; its
    /// chain is [`Corner::model`]), or `None`: the vertical tyre.
    pub ring: Option<InPlaneModel>,
}

/// The validated vehicle.
///
/// Equations (small body angles, constant speed): the body point of corner
/// `i` is `z_i = z + x_i θ + y_i φ`; its chain's top link is the suspension
/// (`spring`, `damper`) to the unsprung mass, then the tyre's links and the
/// contact law of `envsim-ringmodel`. With the top-link force `F_i` (static
/// `F_i0`, compression positive, plus the axle's anti-roll force
/// `± k_arb (s_l − s_r)`, `s = z_unsprung − z_i`) the body obeys
/// `m z̈ = Σ (F_i − F_i0) − F_s`, `I_θ θ̈ = Σ x_i (F_i − F_i0) − x_s F_s`,
/// `I_φ φ̈ = Σ y_i (F_i − F_i0) − y_s F_s`, with the seat force
/// `F_s = k_s (z_p − z_s) + c_s (ż_p − ż_s)` at its point `z_p`, and
/// `m_s z̈_s = F_s`. Linearised about the rest state this is
/// `M q̈ + C q̇ + K q = f(road)` ([`Vehicle::linear_system`]).
///
/// Static loads: the sprung weight, with the seat's weight at its point,
/// split front/rear by the lever rule and left/right by the lever rule on
/// each axle; per front wheel of the full car `m g b/(2L)` without a seat.
#[derive(Debug, Clone)]
pub struct Vehicle {
    params: VehicleParams,
    layout: Layout,
    pub(crate) corners: Vec<Corner>,
    /// Inverse body mass and inertias (0 for a coordinate not modelled).
    inv_body: [f64; 3],
    body_mass: [f64; 3],
    seat: Option<(f64, f64, f64, f64, f64)>, // x, y, m, k, c
    gravity: f64,
}

impl Vehicle {
    /// The vehicle at driving speed `speed` (m/s, finite): every tyre's
    /// speed term (`Q_V2` of the vertical law) is resolved with it, as
    /// [`envsim_ringmodel::Model::at_speed`] does for one wheel. A vehicle
    /// from [`Vehicle::half`] or [`Vehicle::full`] is at standstill.
    pub fn at_speed(mut self, speed: f64) -> Self {
        for c in &mut self.corners {
            c.model = c.model.clone().at_speed(speed);
        }
        self
    }

    /// Builds the half car of `params` (see [`Layout::Half`]).
    pub fn half(params: &VehicleParams) -> Result<Self, Error> {
        Self::new(params, Layout::Half)
    }

    /// Builds the full car of `params`.
    pub fn full(params: &VehicleParams) -> Result<Self, Error> {
        Self::new(params, Layout::Full)
    }

    /// Builds the vehicle.
    pub fn new(params: &VehicleParams, layout: Layout) -> Result<Self, Error> {
        params.validate()?;
        let tyre = params.tyre_params()?;
        let g = tyre.gravity;
        let b = &params.body;
        let l = b.a + b.b;
        let (mass, i_pitch, i_roll) = match layout {
            Layout::Half => (0.5 * b.mass, 0.5 * b.i_pitch, 0.0),
            Layout::Full => (b.mass, b.i_pitch, b.i_roll),
        };
        let inv = |v: f64| if v > 0.0 { 1.0 / v } else { 0.0 };
        let tyre_mass: f64 = tyre.masses.iter().map(|m| m.mass).sum();
        // static sprung share of each axle and side
        let (sx, sy, sm) = match &params.seat {
            Some(s) => (s.x, if layout == Layout::Full { s.y } else { 0.0 }, s.mass),
            None => (0.0, 0.0, 0.0),
        };
        let axle_share = |axle: usize| -> f64 {
            let body = if axle == 0 {
                mass * b.b / l
            } else {
                mass * b.a / l
            };
            let seat = if axle == 0 {
                sm * (b.b + sx) / l
            } else {
                sm * (b.a - sx) / l
            };
            g * (body + seat)
        };
        let mut specs: Vec<(&'static str, f64, f64, usize)> = Vec::new();
        match layout {
            Layout::Half => {
                specs.push(("f", b.a, 0.0, 0));
                specs.push(("r", -b.b, 0.0, 1));
            }
            Layout::Full => {
                specs.push(("fl", b.a, 0.5 * b.track_front, 0));
                specs.push(("fr", b.a, -0.5 * b.track_front, 0));
                specs.push(("rl", -b.b, 0.5 * b.track_rear, 1));
                specs.push(("rr", -b.b, -0.5 * b.track_rear, 1));
            }
        }
        let mut corners = Vec::new();
        for (name, x, y, axle) in specs {
            let ax = if axle == 0 {
                &params.front
            } else {
                &params.rear
            };
            let share = axle_share(axle);
            let side = match layout {
                Layout::Half => share,
                Layout::Full => {
                    let t = if axle == 0 {
                        b.track_front
                    } else {
                        b.track_rear
                    };
                    // the seat's part of the axle share by the lever rule across
                    let seat_axle = if axle == 0 {
                        sm * (b.b + sx) / l
                    } else {
                        sm * (b.a - sx) / l
                    };
                    let body_half = 0.5 * (share - g * seat_axle);
                    body_half + g * seat_axle * (0.5 + y.signum() * sy / t)
                }
            };
            if side.is_nan() || side <= 0.0 {
                return Err(Error::InvalidParameter {
                    key: "seat.x".into(),
                    value: sx,
                    reason: "leaves a wheel without static load",
                });
            }
            let mut p = tyre.clone();
            p.top.static_load = Some(side + g * (ax.unsprung_mass + tyre_mass));
            let mut masses = vec![MassParams {
                name: "unsprung".into(),
                mass: ax.unsprung_mass,
                k: ax.spring,
                c: ax.damper,
            }];
            masses.extend(p.masses.iter().cloned());
            if masses.len() > MAX_MASSES {
                return Err(Error::InvalidParameter {
                    key: "tyre.mass".into(),
                    value: p.masses.len() as f64,
                    reason: "too many tyre masses: the unsprung mass and the tyre's take at most 6",
                });
            }
            p.masses = masses;
            // The tyre's "axle" (its wheel centre, the top of the tyre
            // alone) is the unsprung mass of the corner's chain.
            if let Some(v) = p.vertical.as_mut()
                && v.rim.as_deref() == Some("axle")
            {
                v.rim = Some("unsprung".into());
            }
            let model = Model::new(&p).map_err(|e| Error::Tyre {
                wheel: name.into(),
                source: e,
            })?;
            corners.push(Corner {
                name,
                x,
                y,
                axle,
                model,
                ring: None,
            });
        }
        Ok(Vehicle {
            params: params.clone(),
            layout,
            corners,
            inv_body: [inv(mass), inv(i_pitch), inv(i_roll)],
            body_mass: [mass, i_pitch, i_roll],
            seat: params
                .seat
                .as_ref()
                .map(|s| (s.x, sy, s.mass, s.stiffness, s.damping)),
            gravity: if g > 0.0 { g } else { STANDARD_GRAVITY },
        })
    }

    /// The parameters.
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// Half or full.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The corners (front first; left before right).
    pub fn corners(&self) -> &[Corner] {
        &self.corners
    }

    /// Gravity, m/s².
    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// Number of body coordinates (2 half car, 3 full car).
    pub fn n_body(&self) -> usize {
        match self.layout {
            Layout::Half => 2,
            Layout::Full => 3,
        }
    }

    /// The coordinates in use, in array order.
    pub fn active_dofs(&self) -> Vec<usize> {
        let mut v: Vec<usize> = (0..self.n_body()).collect();
        if self.seat.is_some() {
            v.push(SEAT);
        }
        for (i, c) in self.corners.iter().enumerate() {
            for j in 0..c.model.n_masses() {
                v.push(corner_dof(i, j));
            }
        }
        v
    }

    /// The (diagonal) mass of coordinate `d`, kg or kg·m².
    pub fn dof_mass(&self, d: usize) -> f64 {
        if d < 3 {
            self.body_mass[d]
        } else if d == SEAT {
            self.seat.map_or(0.0, |s| s.2)
        } else {
            let i = (d - 4) / MAX_MASSES;
            self.corners[i].model.mass((d - 4) % MAX_MASSES)
        }
    }

    /// Name of coordinate `d`: `heave`, `pitch`, `roll`, `seat`,
    /// `<mass>_<corner>` (e.g. `unsprung_fl`, `belt_rr`).
    pub fn dof_name(&self, d: usize) -> String {
        match d {
            0 => "heave".into(),
            1 => "pitch".into(),
            2 => "roll".into(),
            SEAT => "seat".into(),
            _ => {
                let i = (d - 4) / MAX_MASSES;
                let c = &self.corners[i];
                format!("{}_{}", c.model.mass_names()[(d - 4) % MAX_MASSES], c.name)
            }
        }
    }

    /// Body point displacement and velocity at `(x, y)`.
    #[inline(always)]
    fn point(&self, q: &[f64; N_DOF], u: &[f64; N_DOF], x: f64, y: f64) -> (f64, f64) {
        match self.layout {
            Layout::Half => (q[0] + x * q[1], u[0] + x * u[1]),
            Layout::Full => (q[0] + x * q[1] + y * q[2], u[0] + x * u[1] + y * u[2]),
        }
    }

    /// Suspension travel (compression positive, m) of corner `i`:
    /// `z_unsprung − z_point`.
    pub fn travel(&self, q: &[f64; N_DOF], i: usize) -> f64 {
        let c = &self.corners[i];
        let zp = match self.layout {
            Layout::Half => q[0] + c.x * q[1],
            Layout::Full => q[0] + c.x * q[1] + c.y * q[2],
        };
        q[corner_dof(i, 0)] - zp
    }

    /// Accelerations `a` of every coordinate, and each corner's forces, for
    /// the state `(q, u)` and the road under each corner.
    pub fn accel(
        &self,
        q: &[f64; N_DOF],
        u: &[f64; N_DOF],
        roads: &[CornerRoad],
        a: &mut [f64; N_DOF],
        forces: &mut [CornerForces; MAX_CORNERS],
    ) {
        let l = [0.0; N_LONG_ALL];
        let mut dl = [0.0; N_LONG_ALL];
        let mut ring = [InPlaneCornerForces::default(); MAX_CORNERS];
        self.accel_impl::<false>(q, u, &l, roads, a, &mut dl, forces, &mut ring);
    }

    /// [`Vehicle::accel`] with the in-plane corners' longitudinal states `l`
    /// and their derivatives `dl` (entries of a vertical corner untouched);
    /// `ring[i]` the forces of in-plane corner `i` (`forces[i]` carries its
    /// `F_Z` and top-link force).
    #[allow(clippy::too_many_arguments)]
    pub fn accel_long(
        &self,
        q: &[f64; N_DOF],
        u: &[f64; N_DOF],
        l: &[f64; N_LONG_ALL],
        roads: &[CornerRoad],
        a: &mut [f64; N_DOF],
        dl: &mut [f64; N_LONG_ALL],
        forces: &mut [CornerForces; MAX_CORNERS],
        ring: &mut [InPlaneCornerForces; MAX_CORNERS],
    ) {
        self.accel_impl::<true>(q, u, l, roads, a, dl, forces, ring);
    }

    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(crate) fn accel_impl<const IP: bool>(
        &self,
        q: &[f64; N_DOF],
        u: &[f64; N_DOF],
        l: &[f64; N_LONG_ALL],
        roads: &[CornerRoad],
        a: &mut [f64; N_DOF],
        dl: &mut [f64; N_LONG_ALL],
        forces: &mut [CornerForces; MAX_CORNERS],
        ring: &mut [InPlaneCornerForces; MAX_CORNERS],
    ) {
        let nc = self.corners.len();
        // anti-roll forces per corner (full car): +k d on the left, −k d on the right
        let mut extra = [0.0; MAX_CORNERS];
        if self.layout == Layout::Full {
            for (axle, (l, r)) in [(0usize, (0usize, 1usize)), (1, (2, 3))] {
                let k = if axle == 0 {
                    self.params.front.anti_roll
                } else {
                    self.params.rear.anti_roll
                };
                if k != 0.0 {
                    let d = self.travel(q, l) - self.travel(q, r);
                    extra[l] = k * d;
                    extra[r] = -k * d;
                }
            }
        }
        // per axle: Σ ΔF and Σ y ΔF, summed side by side
        let mut sum = [0.0; 2];
        let mut ysum = [0.0; 2];
        let mut x_axle = [0.0; 2];
        for i in 0..nc {
            let c = &self.corners[i];
            let (zt, vt) = self.point(q, u, c.x, c.y);
            // the corner's coordinates in place (no copy): its chain reads and
            // writes only its own masses `0..n`
            let o = corner_dof(i, 0);
            let z = chunk(q, o);
            let v = chunk(u, o);
            let top = CornerTop {
                z: zt,
                v: vt,
                extra: extra[i],
            };
            let ac: &mut [f64; MAX_MASSES] = (&mut a[o..o + MAX_MASSES])
                .try_into()
                .expect("a corner's coordinates lie inside N_DOF");
            let f = match (IP, &c.ring) {
                (true, Some(r)) => {
                    let dli: &mut LongState = (&mut dl[N_LONG * i..N_LONG * (i + 1)])
                        .try_into()
                        .expect("a corner's longitudinal states lie inside N_LONG_ALL");
                    let rf = r.corner_accel(top, z, v, long_chunk(l, i), roads[i], ac, dli);
                    ring[i] = rf;
                    CornerForces {
                        fz: rf.fz,
                        top: rf.top,
                    }
                }
                _ => c.model.corner_accel(top, z, v, roads[i], ac),
            };
            let df = f.top - c.model.static_top_force();
            sum[c.axle] += df;
            ysum[c.axle] += c.y * df;
            x_axle[c.axle] = c.x;
            forces[i] = f;
        }
        let mut qb = [
            sum[0] + sum[1],
            x_axle[0] * sum[0] + x_axle[1] * sum[1],
            ysum[0] + ysum[1],
        ];
        if let Some((sx, sy, sm, sk, sc)) = self.seat {
            let (zp, vp) = self.point(q, u, sx, sy);
            let fs = sk * (zp - q[SEAT]) + sc * (vp - u[SEAT]);
            a[SEAT] = fs / sm;
            qb[0] -= fs;
            qb[1] -= sx * fs;
            qb[2] -= sy * fs;
        }
        for d in 0..3 {
            a[d] = qb[d] * self.inv_body[d];
        }
    }

    /// The linearised system at rest on a flat road, over
    /// [`Vehicle::active_dofs`]: `M` (diagonal), `C`, `K` by central
    /// differences of [`Vehicle::accel`] (exact up to round-off where the
    /// forces are linear: in contact, no bottoming, linear contact spring;
    /// the tangent of a non-linear law otherwise).
    pub fn linear_system(
        &self,
    ) -> (
        nalgebra::DMatrix<f64>,
        nalgebra::DMatrix<f64>,
        nalgebra::DMatrix<f64>,
    ) {
        let dofs = self.active_dofs();
        let n = dofs.len();
        let mut m = nalgebra::DMatrix::zeros(n, n);
        let mut c = nalgebra::DMatrix::zeros(n, n);
        let mut k = nalgebra::DMatrix::zeros(n, n);
        let roads = [CornerRoad::default(); MAX_CORNERS];
        let mut f = [CornerForces { fz: 0.0, top: 0.0 }; MAX_CORNERS];
        for (r, &d) in dofs.iter().enumerate() {
            m[(r, r)] = self.dof_mass(d);
        }
        for (col, &d) in dofs.iter().enumerate() {
            for (is_vel, mat) in [(false, &mut k), (true, &mut c)] {
                let h = 1e-7;
                let mut q = [0.0; N_DOF];
                let mut u = [0.0; N_DOF];
                let mut ap = [0.0; N_DOF];
                let mut am = [0.0; N_DOF];
                if is_vel {
                    u[d] = h;
                } else {
                    q[d] = h;
                }
                self.accel(&q, &u, &roads, &mut ap, &mut f);
                if is_vel {
                    u[d] = -h;
                } else {
                    q[d] = -h;
                }
                self.accel(&q, &u, &roads, &mut am, &mut f);
                for (row, &e) in dofs.iter().enumerate() {
                    mat[(row, col)] = -m[(row, row)] * (ap[e] - am[e]) / (2.0 * h);
                }
            }
        }
        (m, c, k)
    }
}
