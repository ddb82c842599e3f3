//! The car on the road (SPEC §14): a [`VehicleSpec`] — the car (preset,
//! TOML or parameters), the one [`SimulationSpec`] for the tyre, the
//! envelope, the slope, the speed, the step and the integrator — resolved
//! once ([`VehicleSpec::resolve`]) into a streaming run ([`CarRun`]) that
//! drives the full car of [`envsim_vehicle`] with the effective road of each
//! of its four wheel paths.
//!
//! Roads ([`road`]): an OpenCRG grid (the left and right wheels at
//! `v ± T/2` around the lateral position `v`, each path enveloped along
//! itself with the 2-D model, or across the tyre width with `dec3d`), or two
//! parallel tracks `x, z_left, z_right` (a CSV, arrays, or the coherent ISO
//! 8608 pair of [`envsim_road::tracks`]) under the left and right wheels.
//! The rear wheels run on the front wheels' tracks a wheelbase `L` later:
//! each rear wheel's effective road is read at `x − L` (linear between its
//! samples when `L` is not a whole number of spacings), from a delay buffer
//! of `L/dx + 2` samples. The run starts with the rear axle on the road's
//! first sample: the first row is the front axle at `x0 + L`, and `x` in the
//! output is the front axle's position.
//!
//! Decided here and nowhere else: the tyre of the car (the car's `[tyre]`,
//! or a `.tir` file, mapped by [`crate::tir::ring_params`] and handed to the
//! vehicle as a parameter table), the DEC cam of each wheel at that wheel's
//! static load ([`crate::setup::cam_at_load`]), the fields of the
//! [`SimulationSpec`] that do not apply to a car ([`Error::Field`]).
//!
//! ```
//! use envsim::car::{CarSource, VehicleSpec};
//! use envsim::setup::SimulationSpec;
//! let spec = VehicleSpec {
//!     sim: SimulationSpec { speed: 20.0, ..SimulationSpec::default() },
//!     ..VehicleSpec::new(CarSource::Preset("sedan".into()))
//! };
//! let car = spec.resolve()?;
//! let dx = 0.01;
//! let z: Vec<f64> = (0..1000).map(|i| if i > 600 { 0.01 } else { 0.0 }).collect();
//! let out = car.run_tracks(0.0, dx, &z, &z)?;
//! let fz = out.column("fz_fl").unwrap();
//! assert_eq!(fz.len(), 1000 - 270); // the rear axle starts on the road
//! # Ok::<(), envsim::car::Error>(())
//! ```

use std::path::PathBuf;

use envsim_envelope::{EnvelopeSpec, ModelKind};
use envsim_ringmodel::Integrator;
use envsim_vehicle::{PointParams, SeatParams, TyreSpec, Vehicle, VehicleParams};

use crate::setup::{RoadKind, SimulationSpec, TyreSource};

pub mod road;
mod run;

pub use run::{CarRow, CarRun, WHEELS};

/// Errors of the car's set-up and run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A field that does not apply to a car, or is out of range (`field` as
    /// in [`VehicleSpec`], the simulation's fields as `sim.<name>`).
    #[error("{field}: {reason}")]
    Field {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// A vehicle parameter file that could not be read as one.
    #[error("{}: {source}", path.display())]
    ParamsFile {
        /// The file.
        path: PathBuf,
        /// What is wrong (names the key or line).
        source: envsim_vehicle::Error,
    },
    /// From the simulation set-up (tyre file, envelope).
    #[error(transparent)]
    Setup(#[from] crate::setup::Error),
    /// From the vehicle model.
    #[error(transparent)]
    Vehicle(#[from] envsim_vehicle::Error),
    /// From the envelope.
    #[error(transparent)]
    Envelope(#[from] envsim_envelope::Error),
    /// From reading a file.
    #[error(transparent)]
    Formats(#[from] envsim_formats::Error),
    /// A wheel path (or a lane of its tyre) off the road grid.
    #[error(
        "wheel {wheel}: its path at v = {v:?} m is off the road grid (v from {min:?} to {max:?} m) at u = {u:?} m"
    )]
    OffGrid {
        /// The wheel (`fl`, `fr`, `rl`, `rr`).
        wheel: &'static str,
        /// The lateral position, m.
        v: f64,
        /// Where along the road, m.
        u: f64,
        /// The grid's first v, m.
        min: f64,
        /// The grid's last v, m.
        max: f64,
    },
    /// A road height that is not a number.
    #[error("road sample {index} (x = {x:?} m): {what} is not a finite number")]
    NonFiniteRoad {
        /// The sample (0-based, in the order pushed).
        index: u64,
        /// Its x, m.
        x: f64,
        /// The column or wheel path (`z_left`, `fl`, ...).
        what: &'static str,
    },
    /// A sample off the uniform spacing of the run.
    #[error(
        "road sample {index}: x = {x:?} m, expected {expected:?} m (a uniform spacing of dx = {dx:?} m)"
    )]
    Spacing {
        /// The sample (0-based).
        index: u64,
        /// Its x, m.
        x: f64,
        /// Where it should be, m.
        expected: f64,
        /// The spacing, m.
        dx: f64,
    },
    /// A road too short for the car.
    #[error(
        "the road has {samples} samples; the car needs at least {needed} (its wheelbase {wheelbase:?} m \
         at dx = {dx:?} m, and {min} samples under the front axle)",
        min = crate::pipeline::MIN_SAMPLES
    )]
    TooShort {
        /// Samples given.
        samples: usize,
        /// Samples needed.
        needed: usize,
        /// The wheelbase, m.
        wheelbase: f64,
        /// The spacing, m.
        dx: f64,
    },
}

impl Error {
    /// Whether the error is in how the run was stated (the CLI's exit 2).
    pub fn is_usage(&self) -> bool {
        use envsim_vehicle::Error as V;
        match self {
            Error::Field { .. } => true,
            Error::Setup(e) => e.is_usage(),
            Error::Envelope(e) => crate::setup::envelope_is_usage(e),
            Error::Vehicle(e) => matches!(
                e,
                V::UnknownPreset { .. } | V::InvalidOption { .. } | V::Rk4Unstable { .. }
            ),
            _ => false,
        }
    }
}

fn field<T>(field: &'static str, reason: impl Into<String>) -> Result<T, Error> {
    Err(Error::Field {
        field,
        reason: reason.into(),
    })
}

/// Where the car's parameters come from.
#[derive(Debug, Clone, PartialEq)]
pub enum CarSource {
    /// A preset ([`envsim_vehicle::PRESETS`]).
    Preset(String),
    /// A TOML parameter file (SPEC §14); a `[tyre] tir = "FILE"` in it is
    /// relative to the file's folder.
    Toml(PathBuf),
    /// Parameters as they are (a `tir` tyre relative to the working folder).
    Params(Box<VehicleParams>),
}

/// One run of the car (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleSpec {
    /// The car.
    pub car: CarSource,
    /// The tyre (`tyre`: the default, meaning the car's `[tyre]`, or a
    /// `.tir` file for every wheel), the envelope of every wheel path
    /// (`scp`, `rwf`, `dec`, or `dec3d` on a grid road; default DEC), the
    /// slope, `speed`, `dt` and `integrator` (`rk4` or `implicit`, the
    /// trapezoidal rule), `in_plane` (the in-plane ring on every wheel,
    /// [`Vehicle::with_in_plane`]: its slip law, rolling radius and axle
    /// compliance; `quarter_car` does not apply, the car is its own).
    /// `road` stays `raw` (the road is the run's input); `load` and
    /// `dynamic_contact` do not apply to a car.
    pub sim: SimulationSpec,
    /// Lateral position of the car's centre line on a grid road, m (> 0
    /// left of the reference line); must be 0 on a two-track road.
    pub v: f64,
    /// Both track widths of the car, m (default the car's own).
    pub track_width: Option<f64>,
    /// Adds the driver's seat of [`default_seat`] to a car without one.
    pub seat: bool,
    /// Named body points added to the car's own `[[points]]` (each adds
    /// the columns `z_<name>`, `a_<name>`; checked by
    /// [`PointParams::validate_all`], a refusal is [`Error::Field`]
    /// `points`).
    pub points: Vec<PointParams>,
}

impl VehicleSpec {
    /// The car of `car` with every other field at its default (the speed
    /// is 0 and must be set).
    pub fn new(car: CarSource) -> Self {
        VehicleSpec {
            car,
            sim: SimulationSpec::default(),
            v: 0.0,
            track_width: None,
            seat: false,
            points: Vec::new(),
        }
    }

    /// The car's parameters with `track_width` and `seat` applied, and
    /// the tyre file they name, if any (without reading it).
    pub fn params(&self) -> Result<(VehicleParams, Option<PathBuf>), Error> {
        let (mut p, dir) = match &self.car {
            CarSource::Preset(name) => (VehicleParams::preset(name)?, None),
            CarSource::Toml(path) => {
                let text = envsim_ringmodel::read_parameter_file(path).map_err(|e| {
                    crate::setup::Error::Ring(envsim_ringmodel::Error::ReadFile {
                        path: path.clone(),
                        kind: e.kind(),
                        os_code: e.raw_os_error(),
                        message: e.to_string(),
                    })
                })?;
                let p = VehicleParams::from_toml_str(&text).map_err(|e| Error::ParamsFile {
                    path: path.clone(),
                    source: e,
                })?;
                (p, path.parent().map(|d| d.to_path_buf()))
            }
            CarSource::Params(p) => ((**p).clone(), None),
        };
        if let Some(t) = self.track_width {
            if !(t.is_finite() && t > 0.0) {
                return field(
                    "track_width",
                    format!("must be a finite number > 0, got {t:?}"),
                );
            }
            p.body.track_front = t;
            p.body.track_rear = t;
        }
        if self.seat {
            if p.seat.is_some() {
                return field(
                    "seat",
                    "the car's parameters have a [seat] already (drop the option or the table)",
                );
            }
            p.seat = Some(default_seat(&p));
        }
        if !self.points.is_empty() {
            PointParams::validate_all(&self.points).or_else(|e| field("points", e.to_string()))?;
            p.points.extend(self.points.iter().cloned());
        }
        p.validate()?;
        let tir = match (&self.sim.tyre, &p.tyre) {
            (TyreSource::Tir(path), _) => Some(path.clone()),
            (t, TyreSpec::Tir { tir }) if *t == TyreSource::default() => {
                let f = PathBuf::from(tir);
                Some(match dir {
                    Some(d) if f.is_relative() => d.join(f),
                    _ => f,
                })
            }
            (t, _) if *t == TyreSource::default() => None,
            _ => {
                return field(
                    "sim.tyre",
                    "of a car is its [tyre] table or a .tir file for every wheel",
                );
            }
        };
        Ok((p, tir))
    }

    /// Checks the fields that do not need a file.
    pub fn check(&self) -> Result<(), Error> {
        let s = &self.sim;
        if s.road != RoadKind::Raw {
            field(
                "sim.road",
                "the car's road is the run's input (a grid or two tracks); its lateral position is `v`",
            )?;
        }
        if s.load.is_some() {
            field(
                "sim.load",
                "the wheel loads of a car are its weight distribution (m g b/(2L), m g a/(2L))",
            )?;
        }
        if s.dynamic_contact {
            field("sim.dynamic_contact", "does not apply to a car")?;
        }
        if s.in_plane.is_some_and(|ip| ip.quarter_car) {
            field(
                "sim.in_plane.quarter_car",
                "does not apply to a car: every wheel's chain is its own unsprung mass on \
                 its suspension below the body",
            )?;
        }
        if !matches!(s.integrator, Integrator::Rk4 | Integrator::Implicit) {
            field(
                "sim.integrator",
                format!(
                    "{} is not an integrator of the car (rk4 or implicit)",
                    s.integrator.name()
                ),
            )?;
        }
        if !self.v.is_finite() {
            field("v", format!("must be finite, got {:?}", self.v))?;
        }
        // speed, dt and the envelope's own options, as for one wheel.
        self.sim_for_check().check()?;
        Ok(())
    }

    /// The simulation spec as one wheel of it would run (a grid road for
    /// `dec3d`).
    fn sim_for_check(&self) -> SimulationSpec {
        let mut s = self.sim.clone();
        if s.envelope
            .as_ref()
            .is_some_and(|e| e.model == ModelKind::Dec3d)
        {
            s.road = RoadKind::Grid { v: 0.0 };
        }
        s.integrator = Integrator::Rk4;
        // the ring of a car is resolved by `ring_params`
        s.in_plane = None;
        s
    }

    /// The in-plane ring's parameters of every wheel (without its vertical
    /// chain, which is each corner's): the `.tir` file's mapping
    /// ([`crate::tir_inplane::in_plane_mapping`]) or the TNO preset's, with
    /// the options of `sim.in_plane` applied; `None` without `in_plane`.
    fn ring_params(
        &self,
        tir: Option<&std::path::Path>,
        notes: &mut Vec<String>,
    ) -> Result<Option<envsim_ringmodel::InPlaneParams>, Error> {
        let Some(ip) = &self.sim.in_plane else {
            return Ok(None);
        };
        let o = ip.options();
        let base = match tir {
            Some(path) => {
                let file = envsim_formats::read_tir(path)?;
                let (p, n) =
                    crate::tir_inplane::in_plane_mapping(&file, o.slip_model.unwrap_or_default())?;
                notes.extend(n);
                p
            }
            None => envsim_ringmodel::InPlaneParams::tno_205_60_r15(),
        };
        Ok(Some(base.with_options(&o)))
    }

    /// The vehicle at standstill (tyre read and mapped) and the notes of
    /// reading the tyre. The road and run fields (`sim.envelope`, `dt`, ...)
    /// are not used; `speed` only with `in_plane` (the ring's free rolling,
    /// [`Vehicle::with_in_plane`], at that speed: > 0).
    pub fn vehicle(&self) -> Result<(Vehicle, Vec<String>), Error> {
        let tyre_only = VehicleSpec {
            sim: SimulationSpec {
                tyre: self.sim.tyre.clone(),
                speed: if self.sim.in_plane.is_some() {
                    self.sim.speed
                } else {
                    1.0
                },
                in_plane: self.sim.in_plane,
                ..SimulationSpec::default()
            },
            ..self.clone()
        };
        if self.sim.in_plane.is_some() {
            tyre_only.check()?;
        }
        let ((car, notes), _, ring) = tyre_only.vehicle_and_envelope()?;
        let car = match ring {
            Some(r) => car.with_in_plane(&r, tyre_only.sim.speed)?,
            None => car,
        };
        Ok((car, notes))
    }

    /// The car at standstill, the notes, the envelope and the in-plane
    /// ring's parameters (with `in_plane`).
    #[allow(clippy::type_complexity)]
    fn vehicle_and_envelope(
        &self,
    ) -> Result<
        (
            (Vehicle, Vec<String>),
            EnvelopeSpec,
            Option<envsim_ringmodel::InPlaneParams>,
        ),
        Error,
    > {
        let (mut p, tir) = self.params()?;
        let mut sim = self.sim_for_check();
        let mut ring_notes = Vec::new();
        let ring = self.ring_params(tir.as_deref(), &mut ring_notes)?;
        if let Some(path) = tir {
            sim.tyre = TyreSource::Tir(path);
        }
        let (envelope, tyre, mut notes) = {
            let r = sim.resolve()?;
            let env = r.envelope.clone().unwrap_or_default();
            (env, r.tyre, r.notes)
        };
        if let (TyreSource::Tir(_), crate::setup::Tyre::Vertical(t)) = (&sim.tyre, tyre) {
            let mut t = *t;
            t.top.kind = envsim_ringmodel::TopKind::Fixed;
            p.tyre = TyreSpec::Table(Box::new(t));
        }
        notes.extend(ring_notes);
        Ok(((Vehicle::full(&p)?, notes), envelope, ring))
    }

    /// Checks and resolves the run.
    pub fn resolve(&self) -> Result<CarResolved, Error> {
        self.check()?;
        let ((vehicle, notes), envelope, ring) = self.vehicle_and_envelope()?;
        let vehicle = vehicle.at_speed(self.sim.speed);
        let vehicle = match ring {
            Some(r) => vehicle.with_in_plane(&r, self.sim.speed)?,
            None => vehicle,
        };
        if envelope.model != ModelKind::Dec3d && envelope.track.is_some() {
            field(
                "sim.envelope.track",
                "does not apply: the car's tracks are its own",
            )?;
        }
        Ok(CarResolved {
            vehicle,
            envelope,
            slope: self.sim.slope == crate::setup::Slope::Central,
            speed: self.sim.speed,
            dt: self.sim.dt,
            implicit: self.sim.integrator == Integrator::Implicit,
            v: self.v,
            notes,
        })
    }
}

/// The driver's seat added by [`VehicleSpec::seat`]: on the left (a
/// left-hand-drive car) at `y = 0.37` m, 1.3 m behind the front axle
/// (`x = a − 1.3`); seat cushion and occupant 75 kg on a cushion of 4 Hz
/// with 30 % damping (`k = m (2π·4)²`, `c = 2·0.3·√(k m)`). Typical values
/// (the seat resonance of 3–5 Hz in Griffin, Handbook of Human Vibration,
/// 1990, ch. 9), not a measured seat.
pub fn default_seat(p: &VehicleParams) -> SeatParams {
    let mass: f64 = 75.0;
    let k = mass * (2.0 * std::f64::consts::PI * 4.0).powi(2);
    SeatParams {
        x: p.body.a - 1.3,
        y: 0.37,
        mass,
        stiffness: k,
        damping: 2.0 * 0.3 * (k * mass).sqrt(),
    }
}

/// A car run resolved ([`VehicleSpec::resolve`]).
#[derive(Debug, Clone)]
pub struct CarResolved {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The envelope of every wheel path (its cam load set per wheel when run).
    pub envelope: EnvelopeSpec,
    /// Whether the tyres see the slope.
    pub slope: bool,
    /// Speed, m/s.
    pub speed: f64,
    /// Largest step, s (default the sample period).
    pub dt: Option<f64>,
    /// The trapezoidal rule instead of RK4.
    pub implicit: bool,
    /// The lateral position of the car on a grid road, m.
    pub v: f64,
    /// Notes from reading the tyre.
    pub notes: Vec<String>,
}

impl CarResolved {
    /// The lateral position of each wheel path (`fl, fr, rl, rr`), m.
    pub fn wheel_v(&self) -> [f64; 4] {
        let b = &self.vehicle.params().body;
        [
            self.v + 0.5 * b.track_front,
            self.v - 0.5 * b.track_front,
            self.v + 0.5 * b.track_rear,
            self.v - 0.5 * b.track_rear,
        ]
    }

    /// The column names of the run: [`CarRow::names`], then `z_<name>`,
    /// `a_<name>` of each named body point (in the order given).
    pub fn column_names(&self) -> Vec<String> {
        let mut n = CarRow::names();
        if self.vehicle.has_in_plane() {
            n.extend(CarRow::in_plane_names());
        }
        for p in &self.vehicle.params().points {
            n.push(format!("z_{}", p.name));
            n.push(format!("a_{}", p.name));
        }
        n
    }

    /// The wheelbase `L = a + b`, m.
    pub fn wheelbase(&self) -> f64 {
        let b = &self.vehicle.params().body;
        b.a + b.b
    }

    /// The envelope of wheel `i` with its cam at the wheel's static load.
    pub fn wheel_envelope(&self, i: usize) -> EnvelopeSpec {
        let load = self.vehicle.corners()[i].model.static_load();
        crate::setup::cam_at_load(self.envelope.clone(), load, None)
    }
}
