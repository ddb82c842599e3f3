//! [`SimulationSpec`]: one simulation set-up as a user states it — the tyre,
//! its load, the envelope, the road kind, the slope, the dynamic contact,
//! the in-plane ring, speed, step and integrator — checked once
//! ([`SimulationSpec::check`]) and resolved once ([`SimulationSpec::resolve`])
//! into the runner it needs ([`Runner`]: the 2-D road pipeline, an effective
//! road, a grid road; vertical or in-plane).
//!
//! The command line, the Python module and the study only fill one in.
//! Every field is used by the runner or refused by [`SimulationSpec::check`]
//! with an error naming it ([`Error::Field`]): a field that is accepted and
//! ignored cannot happen. Decided here and nowhere else:
//!
//! * the DEC cam's wheel load ([`cam_at_load`]): the tyre's static load with
//!   the TNO cam, the given `load` (or the paper's 2500 N) with the paper cam;
//! * raw or effective road from a table's columns ([`RoadKind::of_columns`]);
//! * a tyre file without a rigid-ring structure ([`Error::NoRigidRing`]);
//! * at least [`MIN_SAMPLES`] road samples ([`crate::pipeline::enough_samples`]);
//! * the plot's contact deflection ([`Trace`]).
//!
//! ```
//! use envsim::setup::{RoadKind, SimulationSpec};
//! let spec = SimulationSpec { speed: 20.0, ..SimulationSpec::default() };
//! let run = spec.resolve()?;
//! let z: Vec<f64> = (0..400).map(|i| if i > 200 { 0.01 } else { 0.0 }).collect();
//! let out = run.simulate(&z, None, 0.005)?;
//! assert_eq!(out.column("fz").unwrap().len(), 400);
//!
//! let eff = SimulationSpec { road: RoadKind::Effective, ..spec.clone() };
//! assert!(eff.check().is_ok());
//! let bad = SimulationSpec { dynamic_contact: true, ..eff };
//! assert!(matches!(bad.check(), Err(envsim::setup::Error::Field { field: "dynamic_contact", .. })));
//! # Ok::<(), envsim::setup::Error>(())
//! ```

use std::path::PathBuf;

use envsim_envelope::{CamSource, EnvelopeSpec, ModelKind};
use envsim_ringmodel::{
    AxleCompliance, InPlaneOptions, Integrator, SimOptions, SlipModel, TyreParams,
};
use serde::{Deserialize, Serialize};

mod crg;
mod run;
mod trace;

pub use crate::pipeline::MIN_SAMPLES;
pub use crg::effective_crg;
pub use run::{Resolved, Runner, Tyre};
pub use trace::Trace;

/// Errors of a set-up: a field that does not apply or is out of range
/// (the caller's usage), or an error of the part that read or ran it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A field of the spec that does not apply to the rest of it, or is out
    /// of range; `field` is its name in the spec (`load`, `slope`,
    /// `dynamic_contact`, `in_plane`, `envelope.load`, `tyre`, ...).
    #[error("{field}: {reason}")]
    Field {
        /// The field.
        field: &'static str,
        /// Why it is refused.
        reason: String,
    },
    /// A field that needs another field set (`axle_compliance` needs
    /// `quarter_car`): the names as in the spec.
    #[error("{field} needs {other}: {reason}")]
    Requires {
        /// The field given.
        field: &'static str,
        /// The field it needs.
        other: &'static str,
        /// Why.
        reason: String,
    },
    /// From the envelope (its spec or a run).
    #[error(transparent)]
    Envelope(#[from] envsim_envelope::Error),
    /// From the tyre model (its parameters, options or a run).
    #[error(transparent)]
    Ring(#[from] envsim_ringmodel::Error),
    /// From reading a tyre or road file.
    #[error(transparent)]
    Formats(#[from] envsim_formats::Error),
    /// From the composed pipeline (spacings, too few samples).
    #[error(transparent)]
    Pipeline(crate::pipeline::Error),
    /// A tyre property file without the rigid ring's structure.
    #[error(
        "{}: no rigid-ring structure in the file: the tyre model needs \
         [INERTIA] BELT_MASS, [STRUCTURAL] FREQ_LONG and DAMP_LONG",
        path.display()
    )]
    NoRigidRing {
        /// The file.
        path: PathBuf,
    },
    /// A table with neither the raw road's height column nor `w`.
    #[error("no column '{z}' (a raw road) or 'w' (an effective road)")]
    NoRoadColumn {
        /// The name of the height column looked for.
        z: String,
    },
}

impl From<crate::pipeline::Error> for Error {
    fn from(e: crate::pipeline::Error) -> Self {
        match e {
            crate::pipeline::Error::Envelope(e) => Error::Envelope(e),
            crate::pipeline::Error::Ring(e) => Error::Ring(e),
            e => Error::Pipeline(e),
        }
    }
}

impl Error {
    /// Whether the error is in how the set-up was stated (a field refused,
    /// an option out of range, an unknown choice), not in data read or a
    /// run: the CLI's exit code 2.
    pub fn is_usage(&self) -> bool {
        match self {
            Error::Field { .. } | Error::Requires { .. } => true,
            Error::Envelope(e) => envelope_is_usage(e),
            Error::Ring(e) => ring_is_usage(e),
            _ => false,
        }
    }
}

/// Whether an envelope error is about an option (not a spacing read from data).
pub fn envelope_is_usage(e: &envsim_envelope::Error) -> bool {
    use envsim_envelope::Error as E;
    match e {
        E::InvalidParameter { name, .. } => *name != "dx",
        E::NotApplicable { .. } | E::InvalidDerived { .. } | E::UnknownChoice { .. } => true,
        _ => false,
    }
}

/// Whether a tyre-model error is about a run option (`speed`, `dt`) or a
/// name (preset, integrator, slip model), not the data.
pub fn ring_is_usage(e: &envsim_ringmodel::Error) -> bool {
    use envsim_ringmodel::Error as E;
    match e {
        E::InvalidOption { name, .. } => matches!(*name, "speed" | "dt"),
        E::UnknownPreset { .. } | E::UnknownIntegrator { .. } | E::UnknownSlipModel { .. } => true,
        _ => false,
    }
}

/// Where the tyre comes from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TyreSource {
    /// A named preset ([`TyreParams::preset`]; the in-plane ring takes none).
    Preset(String),
    /// A parameter file (TOML): the vertical chain, or with `in_plane` an
    /// in-plane parameter file.
    Toml(PathBuf),
    /// An MF-Tyre/MF-Swift property file: the ring model and the envelope's
    /// tyre (R0, the cam, the contact length; the lanes' width and count).
    Tir(PathBuf),
    /// Parameters given as they are (vertical only).
    Params(Box<TyreParams>),
}

impl Default for TyreSource {
    /// The TNO 205/60 R15 preset.
    fn default() -> Self {
        TyreSource::Preset("tno-205-60-r15".into())
    }
}

/// What the road input is.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RoadKind {
    /// Raw heights along x, enveloped on the fly (model DEC by default).
    #[default]
    Raw,
    /// An effective road `w` (and slope `beta`), used as it is.
    Effective,
    /// A grid road (OpenCRG) through the `dec3d` lanes, the wheel at
    /// lateral position `v` (m).
    Grid {
        /// Lateral position of the wheel, m (> 0 left of the reference line).
        v: f64,
    },
}

impl RoadKind {
    /// The road a table holds, from the columns it has: `w` makes it an
    /// effective road (the header decides), else the height column a raw
    /// road; neither is [`Error::NoRoadColumn`].
    ///
    /// ```
    /// use envsim::setup::RoadKind;
    /// assert_eq!(RoadKind::of_columns(true, true, "z").unwrap(), RoadKind::Effective);
    /// assert_eq!(RoadKind::of_columns(false, true, "z").unwrap(), RoadKind::Raw);
    /// assert!(RoadKind::of_columns(false, false, "z").is_err());
    /// ```
    pub fn of_columns(has_w: bool, has_z: bool, z_name: &str) -> Result<RoadKind, Error> {
        match (has_w, has_z) {
            (true, _) => Ok(RoadKind::Effective),
            (false, true) => Ok(RoadKind::Raw),
            (false, false) => Err(Error::NoRoadColumn {
                z: z_name.to_string(),
            }),
        }
    }
}

/// The slope the model sees.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Slope {
    /// The envelope's own slope (or the effective road's `beta`).
    #[default]
    Central,
    /// `beta = 0` in the model (the output's `beta` column keeps the road's).
    None,
}

impl std::str::FromStr for Slope {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "central" => Ok(Slope::Central),
            "none" => Ok(Slope::None),
            _ => Err(Error::Field {
                field: "slope",
                reason: format!("{s:?} is not a slope (central or none)"),
            }),
        }
    }
}

/// The effective rolling radius of the in-plane ring.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RollingRadius {
    /// MF-Swift's `r_e` with the deflection, when the file has BREFF, DREFF, FREFF.
    #[default]
    Mf,
    /// The constant `R0 - FNOMIN/(3 VERTICAL_STIFFNESS)`.
    Constant,
}

impl std::str::FromStr for RollingRadius {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "mf" => Ok(RollingRadius::Mf),
            "constant" => Ok(RollingRadius::Constant),
            _ => Err(Error::Field {
                field: "in_plane.rolling_radius",
                reason: format!("{s:?} is not a rolling radius (mf or constant)"),
            }),
        }
    }
}

/// The in-plane ring's options (fore-aft, wind-up, longitudinal slip).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InPlaneSpec {
    /// The slip force law [default: linear, or as the parameters say].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub slip_model: Option<SlipModel>,
    /// The effective rolling radius.
    pub rolling_radius: RollingRadius,
    /// The tyre under the quarter car instead of a fixed axle.
    pub quarter_car: bool,
    /// The hub on a fore-aft spring and damper (defaults of
    /// [`AxleCompliance::default`]; implied by `axle_k` or `axle_c`).
    pub axle_compliance: bool,
    /// Fore-aft axle stiffness, N/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axle_k: Option<f64>,
    /// Fore-aft axle damping, N s/m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub axle_c: Option<f64>,
}

impl InPlaneSpec {
    /// As the tyre model's [`InPlaneOptions`].
    pub fn options(&self) -> InPlaneOptions {
        InPlaneOptions {
            slip_model: self.slip_model,
            constant_radius: self.rolling_radius == RollingRadius::Constant,
            quarter_car: self.quarter_car,
            axle_x: AxleCompliance::requested(self.axle_compliance, self.axle_k, self.axle_c),
        }
    }
}

/// The integrator as its name, for serde.
mod integrator_name {
    use envsim_ringmodel::Integrator;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(i: &Integrator, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(i.name())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Integrator, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

/// One simulation set-up (see the module docs). Defaults: the TNO 205/60
/// R15 preset at its own load, a raw road through DEC, the central slope,
/// no dynamic contact, the vertical model, RK4 at one step per road sample;
/// `speed` has no default (0 is refused).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimulationSpec {
    /// The tyre.
    pub tyre: TyreSource,
    /// Static wheel load of a fixed-axle tyre, N (overrides the tyre's; also
    /// the paper cam's load).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load: Option<f64>,
    /// The envelope of a raw road or a grid road (`None`: DEC, or `dec3d` on
    /// a grid road). Its `load` is not given: the cam's load is decided by
    /// [`cam_at_load`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub envelope: Option<EnvelopeSpec>,
    /// The road input.
    pub road: RoadKind,
    /// The slope the model sees.
    pub slope: Slope,
    /// DEC on a raw road: the cam distance follows the contact force.
    pub dynamic_contact: bool,
    /// The in-plane ring with these options instead of the vertical model.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub in_plane: Option<InPlaneSpec>,
    /// Speed, m/s (> 0).
    pub speed: f64,
    /// Largest integration step, s (default the sample period `dx / speed`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dt: Option<f64>,
    /// The integrator.
    #[serde(with = "integrator_name")]
    pub integrator: Integrator,
}

impl Default for SimulationSpec {
    fn default() -> Self {
        SimulationSpec {
            tyre: TyreSource::default(),
            load: None,
            envelope: None,
            road: RoadKind::Raw,
            slope: Slope::Central,
            dynamic_contact: false,
            in_plane: None,
            speed: 0.0,
            dt: None,
            integrator: Integrator::Rk4,
        }
    }
}

/// The DEC cam at the static load — the one rule: a tandem cam (DEC or
/// `dec3d`) with the TNO cam is taken at the tyre's `static_load`, with the
/// paper cam at `load` (the spec's load, `None`: the paper's 2500 N); other
/// models are returned as they are.
///
/// ```
/// use envsim::envelope::{CamSource, EnvelopeSpec, ModelKind};
/// use envsim::setup::cam_at_load;
/// let tno = cam_at_load(EnvelopeSpec::new(ModelKind::Dec), 3500.0, None);
/// assert_eq!(tno.load, Some(3500.0));
/// let paper = EnvelopeSpec { cam: Some(CamSource::Paper), ..EnvelopeSpec::new(ModelKind::Dec) };
/// assert_eq!(cam_at_load(paper, 3500.0, None).load, None);
/// ```
pub fn cam_at_load(mut spec: EnvelopeSpec, static_load: f64, load: Option<f64>) -> EnvelopeSpec {
    if matches!(spec.model, ModelKind::Dec | ModelKind::Dec3d) {
        spec.load = match spec.cam_source() {
            CamSource::Paper => load,
            CamSource::Tno => Some(static_load),
        };
    }
    spec
}

/// The tyre of a property file into an envelope spec: its geometry (R0,
/// the cam, the contact length) and, for `dec3d`, the tread width and lane
/// count where the spec does not give them
/// ([`crate::pipeline3d::apply_tir`]). Returns a note (naming the file) for
/// each default used. The single contact point has no tyre geometry: a
/// file for it is refused ([`Error::Field`] `tir`).
pub fn envelope_with_tir(
    spec: &mut EnvelopeSpec,
    tir: &envsim_formats::tir::TirFile,
) -> Result<Vec<String>, Error> {
    if spec.model == ModelKind::Scp {
        refuse(
            "tir",
            "does not apply to the single contact point (scp), which uses no tyre geometry",
        )?;
    }
    if spec.model == ModelKind::Dec3d {
        Ok(crate::pipeline3d::apply_tir(spec, tir)?
            .into_iter()
            .map(|n| format!("{}: {n}", tir.path().display()))
            .collect())
    } else {
        spec.tyre = crate::tir::geometry(tir)?;
        Ok(Vec::new())
    }
}

fn refuse(field: &'static str, reason: impl Into<String>) -> Result<(), Error> {
    Err(Error::Field {
        field,
        reason: reason.into(),
    })
}

impl SimulationSpec {
    /// The envelope model of the road (the given one, else DEC, or `dec3d`
    /// on a grid road); `None` on an effective road.
    pub fn envelope_spec(&self) -> Option<EnvelopeSpec> {
        match self.road {
            RoadKind::Effective => None,
            RoadKind::Raw => Some(self.envelope.clone().unwrap_or_default()),
            RoadKind::Grid { .. } => Some(
                self.envelope
                    .clone()
                    .unwrap_or_else(|| EnvelopeSpec::new(ModelKind::Dec3d)),
            ),
        }
    }

    /// Checks every field against the others, without reading a file: an
    /// option that does not apply is [`Error::Field`] naming it; the
    /// envelope's options are checked by [`EnvelopeSpec::check`], `speed`
    /// and `dt` by [`SimOptions::timing`]. What needs the tyre (`load` on a
    /// free top, an axle compliance without a hub) is checked by
    /// [`SimulationSpec::resolve`].
    pub fn check(&self) -> Result<(), Error> {
        // speed and dt: a sample period of dt (or 1 s), so that the
        // sub-step count is 1.
        let dx = self.dt.filter(|d| d.is_finite() && *d > 0.0).unwrap_or(1.0) * self.speed.abs();
        SimOptions::new(
            if dx > 0.0 && dx.is_finite() { dx } else { 1.0 },
            self.speed,
        )
        .with_dt(self.dt)
        .timing()?;
        if let Some(env) = &self.envelope {
            if env.load.is_some() {
                refuse(
                    "envelope.load",
                    "is not given: the cam's load is the tyre's static load (set load)",
                )?;
            }
            match (self.road, env.model) {
                (RoadKind::Effective, _) => refuse(
                    "envelope",
                    "does not apply to an effective road (w, beta), which is used as it is",
                )?,
                (RoadKind::Raw, ModelKind::Dec3d) => {
                    refuse("envelope.model", "dec3d needs a grid road (OpenCRG)")?
                }
                (RoadKind::Grid { .. }, m) if m != ModelKind::Dec3d => refuse(
                    "road",
                    "of a grid runs through the dec3d lanes only (another model reads one long section as a profile)",
                )?,
                _ => {}
            }
            if env.track.is_some() {
                refuse(
                    "envelope.track",
                    "does not apply to a simulation, which drives one wheel at the road's lateral position",
                )?;
            }
        }
        if let Some(env) = self.envelope_spec() {
            cam_at_load(env, 1.0, self.load).check()?;
        }
        if self.dynamic_contact {
            match self.road {
                RoadKind::Raw => {}
                RoadKind::Effective => refuse(
                    "dynamic_contact",
                    "needs a raw road to envelope; an effective road (w) is used as it is",
                )?,
                RoadKind::Grid { .. } => refuse(
                    "dynamic_contact",
                    "applies to the 2-D DEC cam of a raw road, not to the dec3d lanes",
                )?,
            }
            if self.in_plane.is_some() {
                refuse(
                    "dynamic_contact",
                    "applies to the vertical model, not the in-plane ring",
                )?;
            }
            if let Some(env) = self.envelope_spec() {
                env.contact_length()?;
            }
        }
        if self.in_plane.is_some() {
            if let RoadKind::Grid { .. } = self.road {
                refuse("in_plane", "runs on a 2-D road, not a grid road")?;
            }
            match &self.tyre {
                TyreSource::Preset(_) | TyreSource::Params(_)
                    if self.tyre != TyreSource::default() =>
                {
                    refuse(
                        "tyre",
                        "does not apply to the in-plane ring, which takes its parameters from a \
                         .tir file, an in-plane parameter file (TOML) or the TNO 205/60 R15 \
                         default (quarter_car puts the tyre under the quarter car)",
                    )?
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// Checks the spec ([`SimulationSpec::check`]), reads the tyre and
    /// resolves what runs: the tyre (with `load`), the envelope with its cam
    /// at the static load ([`cam_at_load`]), the slope, the options.
    pub fn resolve(&self) -> Result<Resolved, Error> {
        self.check()?;
        run::resolve(self)
    }

    /// The tyre alone (its modes, its parameters): `tyre`, `load` and
    /// `in_plane` checked and read as [`SimulationSpec::resolve`] does; the
    /// road and run fields are not used (give them their defaults). Returns
    /// the tyre and the notes of reading it.
    pub fn resolve_tyre(&self) -> Result<(Tyre, Vec<String>), Error> {
        let road_fields = SimulationSpec {
            tyre: self.tyre.clone(),
            load: self.load,
            in_plane: self.in_plane,
            ..SimulationSpec::default()
        };
        // (compared as printed: a NaN load or in-plane option is equal to
        // itself here, and refused by name in `resolve` below, not taken
        // for a road field)
        if format!("{self:?}") != format!("{road_fields:?}") {
            refuse(
                "road",
                "is not used by the tyre alone (only tyre, load and in_plane)",
            )?;
        }
        let spec = SimulationSpec {
            road: RoadKind::Effective,
            speed: 1.0,
            ..road_fields
        };
        let r = spec.resolve()?;
        Ok((r.tyre, r.notes))
    }
}

/// A fixed-top parameter set with the static load `load` (N); refused on a
/// free top, or out of range ([`TyreParams::validate`] owns the range).
pub(crate) fn with_load(mut p: TyreParams, load: Option<f64>) -> Result<TyreParams, Error> {
    let Some(load) = load else {
        return Ok(p);
    };
    if p.top.kind == envsim_ringmodel::TopKind::Free {
        refuse(
            "load",
            "sets the static load of a fixed-axle model; with a free top (quarter car) the \
             load is the weight of the masses: change them in a parameter file",
        )?;
    }
    p.top.static_load = Some(load);
    match p.validate() {
        Err(envsim_ringmodel::Error::InvalidParameter { key, reason, .. })
            if key == "top.static_load" =>
        {
            Err(Error::Field {
                field: "load",
                reason: format!("{reason}, got {load:?}"),
            })
        }
        other => other.map(|()| p).map_err(Error::Ring),
    }
}
