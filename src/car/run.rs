//! [`CarRun`]: the streaming run of the car — four envelope streams (one
//! per wheel path), the rear wheels' delay buffer, the vehicle.
#![allow(clippy::needless_range_loop)]

use std::collections::VecDeque;

use envsim_envelope::ModelKind;
use envsim_envelope::Stream;
use envsim_envelope::lanes::Stream3d;
use envsim_ringmodel::{Output, RoadSample, SimOptions};
use envsim_vehicle::{VehicleRow, VehicleSim};

use super::{CarResolved, Error};

/// The wheels, in the order of every per-wheel array and column.
pub const WHEELS: [&str; 4] = ["fl", "fr", "rl", "rr"];

/// The effective road of one wheel path.
#[derive(Debug, Clone)]
enum PathFilter {
    /// A 2-D envelope along the path.
    Line(Stream),
    /// `dec3d` lanes across the tyre width, from grid rows.
    Lanes(Box<Stream3d>),
}

/// The streaming car (see the module docs of [`crate::car`]): push the
/// road one sample (or grid row) at a time, get the rows of the car.
#[derive(Debug, Clone)]
pub struct CarRun {
    sim: VehicleSim,
    substeps: usize,
    filters: Vec<PathFilter>,
    /// Released effective samples per wheel, and the index of the first.
    queues: [VecDeque<RoadSample>; 4],
    heads: [u64; 4],
    /// The rear wheels read sample `i − m` and `i − m − 1` (weight `frac`).
    m: u64,
    frac: f64,
    x0: f64,
    dx: f64,
    pushed: u64,
    /// The next front index to emit.
    next: u64,
    /// The first front index emitted.
    first: u64,
    prev: Option<[RoadSample; 4]>,
    slope: bool,
    path_names: [&'static str; 4],
    /// The named body points `(x, y)`.
    points: Vec<(f64, f64)>,
    /// While the rear wheels' envelopes are the front ones' (the same 2-D
    /// model with the same parameters) and every push has been two tracks (the rear paths' heights the
    /// front ones'), the rear filters are not run: the front filters'
    /// outputs go to both queues ([`CarRun::push_tracks`]).
    mirrored: bool,
}

/// One row of the car: the vehicle's row, the front axle's `x` and the
/// effective road under each wheel.
#[derive(Debug, Clone, PartialEq)]
pub struct CarRow {
    /// Front axle position, m.
    pub x: f64,
    /// The vehicle's state and forces.
    pub row: VehicleRow,
    /// The effective road height under each wheel (`fl, fr, rl, rr`), m.
    pub w: [f64; 4],
    /// Each named body point's vertical displacement and acceleration
    /// (m, m/s²; [`VehicleRow::at_point`]), in the order of the car's
    /// points.
    pub points: Vec<(f64, f64)>,
    /// Whether the wheels carry the in-plane ring (the row then has
    /// [`CarRow::in_plane_names`]' columns before the points').
    pub in_plane: bool,
}

impl CarRow {
    /// The column names of [`CarRow::write_values`] for a car without
    /// named points (SPEC §14 with the pitch and roll accelerations
    /// `theta_dd`, `phi_dd` beside `a_body`, then the effective road of each
    /// wheel); [`CarResolved::column_names`] adds the points'.
    pub fn names() -> Vec<String> {
        let mut n: Vec<String> = [
            "t", "x", "z_body", "theta", "phi", "a_body", "theta_dd", "phi_dd", "a_seat",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for p in ["fz", "travel", "deflection", "w"] {
            n.extend(WHEELS.iter().map(|w| format!("{p}_{w}")));
        }
        n
    }

    /// The columns of the in-plane ring, after `w_*`: `fx_*` (the
    /// horizontal road force `F_X`, N, forward positive), `slip_*` (the
    /// transient slip `κ'`), `omega_*` (the rim spin, rad/s).
    pub fn in_plane_names() -> Vec<String> {
        let mut n = Vec::new();
        for p in ["fx", "slip", "omega"] {
            n.extend(WHEELS.iter().map(|w| format!("{p}_{w}")));
        }
        n
    }

    /// Appends the values in the order of [`CarResolved::column_names`].
    pub fn write_values(&self, out: &mut Vec<f64>) {
        let r = &self.row;
        out.extend([
            r.t, self.x, r.z_body, r.theta, r.phi, r.a_body, r.theta_dd, r.phi_dd, r.a_seat,
        ]);
        out.extend(r.fz);
        out.extend(r.travel);
        out.extend(r.deflection);
        out.extend(self.w);
        if self.in_plane {
            out.extend(r.fx);
            out.extend(r.slip);
            out.extend(r.omega);
        }
        for &(z, a) in &self.points {
            out.extend([z, a]);
        }
    }
}

impl CarResolved {
    /// A run on 2-D wheel paths of spacing `dx` from `x0`
    /// ([`CarRun::push_paths`], [`CarRun::push_tracks`]); `dec3d` needs a
    /// grid ([`CarResolved::grid_run`]).
    pub fn run(&self, dx: f64, x0: f64) -> Result<CarRun, Error> {
        if self.envelope.model == ModelKind::Dec3d {
            return super::field(
                "sim.envelope.model",
                "dec3d envelopes across the tyre width and needs a grid road (OpenCRG), not two tracks",
            );
        }
        let mut filters = Vec::with_capacity(4);
        for i in 0..4 {
            filters.push(PathFilter::Line(
                self.wheel_envelope(i).resolve(dx)?.stream(),
            ));
        }
        self.build(filters, dx, x0)
    }

    /// A run on grid rows of spacing `du` from `u0` on the long sections at
    /// `v` ([`CarRun::push_row`]): `dec3d` across each tyre's width, at
    /// the wheel's lateral position. A lane off the grid is
    /// [`Error::OffGrid`].
    pub fn grid_run(&self, du: f64, u0: f64, v: &[f64]) -> Result<CarRun, Error> {
        if self.envelope.model != ModelKind::Dec3d {
            return super::field(
                "sim.envelope.model",
                "of a grid run is dec3d (a 2-D model runs on the paths: run)",
            );
        }
        let (lo, hi) = (
            v.first().copied().unwrap_or(0.0),
            v.last().copied().unwrap_or(0.0),
        );
        let mut filters = Vec::with_capacity(4);
        for (i, vi) in self.wheel_v().into_iter().enumerate() {
            let lanes = self.wheel_envelope(i).resolve_lanes(du, vi)?;
            let f = &lanes[0].1;
            for p in f.lanes().positions() {
                if !(p >= lo && p <= hi) {
                    return Err(Error::OffGrid {
                        wheel: WHEELS[i],
                        v: p,
                        u: u0,
                        min: lo,
                        max: hi,
                    });
                }
            }
            filters.push(PathFilter::Lanes(Box::new(f.stream(v)?)));
        }
        self.build(filters, du, u0)
    }

    fn build(&self, filters: Vec<PathFilter>, dx: f64, x0: f64) -> Result<CarRun, Error> {
        let rear_is_front = matches!(filters[0], PathFilter::Line(_))
            && self.wheel_envelope(0) == self.wheel_envelope(2)
            && self.wheel_envelope(1) == self.wheel_envelope(3);
        if !(dx.is_finite() && dx > 0.0) {
            return super::field("dx", format!("must be a finite number > 0, got {dx:?}"));
        }
        // The one rule of the sample period and the sub-steps (a bounded
        // count, as for one wheel): envsim-ringmodel's.
        let (period, substeps) = SimOptions::new(dx, self.speed)
            .with_dt(self.dt)
            .timing()
            .map_err(crate::setup::Error::Ring)?;
        let h = period / substeps as f64;
        let vehicle = self.vehicle.clone();
        let sim = if self.implicit {
            VehicleSim::implicit(vehicle, h)?
        } else {
            VehicleSim::new(vehicle, h)?
        };
        let d = self.wheelbase() / dx;
        // A wheelbase within 1e-9 spacings of a whole number is that number.
        let m = if (d - d.round()).abs() < 1e-9 {
            d.round()
        } else {
            d.floor()
        };
        Ok(CarRun {
            sim,
            substeps,
            filters,
            queues: Default::default(),
            heads: [0; 4],
            m: m as u64,
            frac: (d - m).max(0.0),
            x0,
            dx,
            pushed: 0,
            next: m as u64 + u64::from(d - m > 0.0),
            first: m as u64 + u64::from(d - m > 0.0),
            prev: None,
            slope: self.slope,
            path_names: WHEELS,
            points: self
                .vehicle
                .params()
                .points
                .iter()
                .map(|p| (p.x, p.y))
                .collect(),
            mirrored: rear_is_front,
        })
    }
}

impl CarRun {
    /// Samples needed before the first row: the wheelbase in spacings
    /// (rounded up), plus one.
    pub fn first_row(&self) -> u64 {
        self.first
    }

    /// Pushes the raw heights of the four wheel paths at `x`
    /// (`fl, fr, rl, rr`, each path at the same `x`).
    pub fn push_paths(&mut self, x: f64, z: [f64; 4]) -> Result<Option<CarRow>, Error> {
        if self.mirrored {
            // the rear filters take up the front ones' state (their inputs
            // have been the same so far)
            self.mirrored = false;
            if self.pushed > 0 {
                self.filters[2] = self.filters[0].clone();
                self.filters[3] = self.filters[1].clone();
            }
        }
        self.push_heights(x, z)
    }

    fn push_heights(&mut self, x: f64, z: [f64; 4]) -> Result<Option<CarRow>, Error> {
        self.check_x(x)?;
        for (i, zi) in z.iter().enumerate() {
            if !zi.is_finite() {
                return Err(Error::NonFiniteRoad {
                    index: self.pushed,
                    x,
                    what: self.path_names[i],
                });
            }
        }
        let own = if self.mirrored { 2 } else { 4 };
        for i in 0..own {
            let out = match &mut self.filters[i] {
                PathFilter::Line(s) => s.push(z[i])?,
                PathFilter::Lanes(_) => {
                    return super::field("road", "of a grid run takes grid rows (push_row)");
                }
            };
            if let Some((w, beta)) = out {
                self.queues[i].push_back(RoadSample { w, beta });
                if own == 2 {
                    self.queues[i + 2].push_back(RoadSample { w, beta });
                }
            }
        }
        self.pushed += 1;
        self.drain_one()
    }

    /// Pushes the two tracks' heights at `x`: the left one under `fl` and
    /// `rl`, the right one under `fr` and `rr`.
    pub fn push_tracks(&mut self, x: f64, left: f64, right: f64) -> Result<Option<CarRow>, Error> {
        self.path_names = ["z_left", "z_right", "z_left", "z_right"];
        self.push_heights(x, [left, right, left, right])
    }

    /// Pushes the grid row (heights at the run's `v`) at `u`.
    pub fn push_row(&mut self, u: f64, row: &[f64]) -> Result<Option<CarRow>, Error> {
        self.check_x(u)?;
        if row.iter().any(|z| !z.is_finite()) {
            return Err(Error::NonFiniteRoad {
                index: self.pushed,
                x: u,
                what: "grid row",
            });
        }
        for i in 0..4 {
            let out = match &mut self.filters[i] {
                PathFilter::Lanes(s) => s.push_row(row)?,
                PathFilter::Line(_) => {
                    return super::field("road", "of a path run takes heights (push_paths)");
                }
            };
            if let Some(s) = out {
                self.queues[i].push_back(RoadSample {
                    w: s.w,
                    beta: s.beta_y,
                });
            }
        }
        self.pushed += 1;
        self.drain_one()
    }

    /// Ends the road: the rows of the samples still in the envelopes' windows.
    pub fn finish(&mut self) -> Result<Vec<CarRow>, Error> {
        let own = if self.mirrored { 2 } else { 4 };
        for i in 0..own {
            let rest: Vec<RoadSample> = match &mut self.filters[i] {
                PathFilter::Line(s) => s
                    .finish()
                    .into_iter()
                    .map(|(w, beta)| RoadSample { w, beta })
                    .collect(),
                PathFilter::Lanes(s) => s
                    .finish()
                    .into_iter()
                    .map(|s| RoadSample {
                        w: s.w,
                        beta: s.beta_y,
                    })
                    .collect(),
            };
            if own == 2 {
                self.queues[i + 2].extend(rest.iter().copied());
            }
            self.queues[i].extend(rest);
        }
        let mut rows = Vec::new();
        while let Some(r) = self.drain_one()? {
            rows.push(r);
        }
        Ok(rows)
    }

    fn check_x(&self, x: f64) -> Result<(), Error> {
        let expected = self.x0 + self.pushed as f64 * self.dx;
        let tol = 1e-6 * self.dx + 1e-12 * expected.abs();
        if (x - expected).abs() > tol || x.is_nan() {
            return Err(Error::Spacing {
                index: self.pushed,
                x,
                expected,
                dx: self.dx,
            });
        }
        Ok(())
    }

    /// The sample of wheel `i` at index `k`, if released.
    fn at(&self, i: usize, k: u64) -> Option<RoadSample> {
        k.checked_sub(self.heads[i])
            .and_then(|j| self.queues[i].get(j as usize).copied())
    }

    /// Emits the next row if every wheel's sample is there.
    fn drain_one(&mut self) -> Result<Option<CarRow>, Error> {
        let k = self.next;
        let mut s = [RoadSample::default(); 4];
        for i in 0..2 {
            match self.at(i, k) {
                Some(v) => s[i] = v,
                None => return Ok(None),
            }
        }
        for i in 2..4 {
            let j = k - self.m;
            let Some(hi) = self.at(i, j) else {
                return Ok(None);
            };
            s[i] = if self.frac > 0.0 {
                let lo = self.at(i, j - 1).expect("kept in the delay buffer");
                RoadSample {
                    w: hi.w - self.frac * (hi.w - lo.w),
                    beta: hi.beta - self.frac * (hi.beta - lo.beta),
                }
            } else {
                hi
            };
        }
        let w = [s[0].w, s[1].w, s[2].w, s[3].w];
        let mut drive = s;
        if !self.slope {
            for d in &mut drive {
                d.beta = 0.0;
            }
        }
        let row = match self.prev {
            Some(p) if self.substeps > 1 => {
                let n = self.substeps as f64;
                let mut last = None;
                for j in 1..=self.substeps {
                    let f = j as f64 / n;
                    let mid: Vec<RoadSample> = (0..4)
                        .map(|i| RoadSample {
                            w: p[i].w + f * (drive[i].w - p[i].w),
                            beta: p[i].beta + f * (drive[i].beta - p[i].beta),
                        })
                        .collect();
                    last = Some(self.sim.push(&mid)?);
                }
                last.expect("at least one sub-step")
            }
            _ => self.sim.push(&drive)?,
        };
        self.prev = Some(drive);
        // Drop what no later row reads: front samples up to k, rear ones
        // below k + 1 − m − 1.
        for i in 0..4 {
            let keep_from = if i < 2 {
                k + 1
            } else {
                (k + 1 - self.m).saturating_sub(1)
            };
            while self.heads[i] < keep_from && !self.queues[i].is_empty() {
                self.queues[i].pop_front();
                self.heads[i] += 1;
            }
        }
        self.next += 1;
        let points = self
            .points
            .iter()
            .map(|&(x, y)| row.at_point(x, y))
            .collect();
        Ok(Some(CarRow {
            x: self.x0 + k as f64 * self.dx,
            row,
            w,
            points,
            in_plane: self.sim.vehicle().has_in_plane(),
        }))
    }
}

/// Collects rows into columns ([`CarResolved::column_names`]).
#[derive(Debug)]
pub(crate) struct Columns {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    buf: Vec<f64>,
}

impl Columns {
    /// Columns `names` for about `rows` rows (reserved at once: growing 30
    /// long columns row by row was a fifth of a run's time).
    pub(crate) fn new(names: Vec<String>, rows: usize) -> Self {
        let columns = (0..names.len()).map(|_| Vec::with_capacity(rows)).collect();
        Columns {
            names,
            columns,
            buf: Vec::new(),
        }
    }

    pub(crate) fn put(&mut self, row: &CarRow) {
        self.buf.clear();
        row.write_values(&mut self.buf);
        debug_assert_eq!(self.buf.len(), self.columns.len());
        for (c, v) in self.columns.iter_mut().zip(&self.buf) {
            c.push(*v);
        }
    }

    pub(crate) fn output(self) -> Output {
        Output {
            names: self.names,
            columns: self.columns,
        }
    }
}
