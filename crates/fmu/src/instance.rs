//! [`Instance`]: one FMU instance as a safe Rust type — the values of the
//! variable table, the phase of the FMI state machine, and the physics
//! built at initialisation from a [`SimulationSpec`].

use std::path::{Path, PathBuf};

use envsim::envelope::{EnvelopeSpec, ModelKind};
use envsim::setup::{InPlaneSpec, RoadKind, SimulationSpec, Tyre, TyreSource};
use envsim_ringmodel::{InPlaneModel, Integrator, MAX_MASSES, Model, idx};

use crate::Error;
use crate::physics::{Belt, Drive, Physics, Ring};
use crate::road::{EffectiveRoad, grid_road, read_profile};
use crate::vars::{Causality, Kind, Start, VARIABLES, Value, index};

const ROAD: usize = index("road");
const V_LATERAL: usize = index("v_lateral");
const MODEL: usize = index("model");
const TYRE: usize = index("tyre");
const INTEGRATOR: usize = index("integrator");
const IN_PLANE: usize = index("in_plane");
const X: usize = index("x");
const VX: usize = index("vx");
const Z: usize = index("z");
const VZ: usize = index("vz");
const OMEGA: usize = index("omega");
const FZ: usize = index("fz");
const FX: usize = index("fx");
const MY: usize = index("my");
const W: usize = index("w");
const BETA: usize = index("beta");
const DEFLECTION: usize = index("deflection");
const CONTACT: usize = index("contact");
const Z_STATIC: usize = index("z_static");
const OMEGA_FREE: usize = index("omega_free");

/// Where an instance is in the FMI 2.0 co-simulation state machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After `fmi2Instantiate` (or `fmi2Reset`): parameters may be set.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    Initialization,
    /// Stepping.
    Stepping,
    /// After `fmi2Terminate`.
    Terminated,
}

/// What a step changes (and `fmi2GetFMUstate` saves).
#[derive(Debug, Clone)]
pub(crate) struct Dynamic {
    pub phase: Phase,
    pub values: Vec<Value>,
    pub time: f64,
    pub belt: Belt,
    /// The outputs no longer follow the inputs (an input was set).
    pub dirty: bool,
}

/// A saved state ([`Instance::save`]).
#[derive(Debug, Clone)]
pub struct Snapshot(pub(crate) Dynamic);

/// One FMU instance: the table's values, the phase, the physics.
#[derive(Debug, Clone)]
pub struct Instance {
    resources: Option<PathBuf>,
    /// The start values (the table's, or the packed FMU's).
    starts: Vec<Value>,
    dynamic: Dynamic,
    physics: Option<Physics>,
}

fn start_values() -> Vec<Value> {
    VARIABLES
        .iter()
        .map(|v| match (v.start, v.kind) {
            (Start::Real(r), _) => Value::Real(r),
            (Start::Boolean(b), _) => Value::Boolean(b),
            (Start::String(s), _) => Value::String(s.to_string()),
            (Start::Computed, Kind::Integer) => Value::Integer(0),
            (Start::Computed, _) => Value::Real(0.0),
        })
        .collect()
}

impl Instance {
    /// A new instance; relative file names are looked up in `resources`
    /// (the FMU's `resources/` directory, if known).
    pub fn new(resources: Option<PathBuf>) -> Instance {
        Instance::with_starts(resources, start_values())
    }

    /// A new instance of a packed FMU: the start values of its
    /// `resources/` ([`crate::vars::STARTS_FILE`], if there is one) over the
    /// table's.
    pub fn open(resources: Option<PathBuf>) -> Result<Instance, Error> {
        let mut starts = start_values();
        if let Some(dir) = &resources {
            let path = dir.join(crate::vars::STARTS_FILE);
            if path.is_file() {
                let text = std::fs::read_to_string(&path).map_err(|e| Error::ReadFile {
                    path: path.clone(),
                    message: e.to_string(),
                })?;
                for (i, v) in crate::vars::parse_starts(&text)? {
                    starts[i] = v;
                }
            }
        }
        Ok(Instance::with_starts(resources, starts))
    }

    fn with_starts(resources: Option<PathBuf>, starts: Vec<Value>) -> Instance {
        Instance {
            resources,
            dynamic: Dynamic {
                phase: Phase::Instantiated,
                values: starts.clone(),
                time: 0.0,
                belt: Belt::rest(),
                dirty: true,
            },
            physics: None,
            starts,
        }
    }

    /// The phase.
    pub fn phase(&self) -> Phase {
        self.dynamic.phase
    }

    /// The time of the current communication point, s.
    pub fn time(&self) -> f64 {
        self.dynamic.time
    }

    /// `fmi2SetupExperiment`: the start time.
    pub fn setup(&mut self, start: f64) -> Result<(), Error> {
        self.expect("fmi2SetupExperiment", &[Phase::Instantiated])?;
        if !start.is_finite() {
            return Err(Error::Input {
                name: "startTime",
                value: start,
            });
        }
        self.dynamic.time = start;
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> Result<(), Error> {
        self.expect("fmi2EnterInitializationMode", &[Phase::Instantiated])?;
        self.dynamic.phase = Phase::Initialization;
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: reads the files, builds the tyre and
    /// the effective road, puts the tyre in its static equilibrium at the
    /// initial x. A missing file or a bad parameter is an error naming it.
    pub fn exit_initialization(&mut self) -> Result<(), Error> {
        self.expect("fmi2ExitInitializationMode", &[Phase::Initialization])?;
        let (physics, r0) = self.build()?;
        let x = self.real(X);
        let (w, beta) = physics.road.at(x)?;
        let mut belt = Belt::rest();
        belt.w_ref = w;
        let (deflection, omega) = match &physics.ring {
            Ring::Vertical { model, .. } => {
                belt.state = model.equilibrium(beta)?;
                (model.static_tyre_deflection(), 0.0)
            }
            Ring::InPlane { model, .. } => {
                belt.ring = model.equilibrium(beta)?;
                belt.speed = model.speed();
                (model.chain().static_tyre_deflection(), belt.ring[idx::OR])
            }
        };
        self.dynamic.values[Z_STATIC] = Value::Real(w + r0 - deflection);
        self.dynamic.values[OMEGA_FREE] = Value::Real(omega);
        self.dynamic.belt = belt;
        self.physics = Some(physics);
        self.dynamic.phase = Phase::Stepping;
        self.dynamic.dirty = true;
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<(), Error> {
        self.expect("fmi2Terminate", &[Phase::Stepping])?;
        self.dynamic.phase = Phase::Terminated;
        Ok(())
    }

    /// `fmi2Reset`: back to the state after instantiation (start values).
    pub fn reset(&mut self) {
        *self = Instance::with_starts(self.resources.take(), std::mem::take(&mut self.starts));
    }

    fn expect(&self, call: &'static str, phases: &[Phase]) -> Result<(), Error> {
        if phases.contains(&self.dynamic.phase) {
            Ok(())
        } else {
            Err(Error::Phase {
                call,
                phase: self.dynamic.phase,
            })
        }
    }

    fn real(&self, i: usize) -> f64 {
        match self.dynamic.values[i] {
            Value::Real(r) => r,
            _ => unreachable!("{} is a real", VARIABLES[i].name),
        }
    }

    fn string(&self, i: usize) -> &str {
        match &self.dynamic.values[i] {
            Value::String(s) => s,
            _ => unreachable!("{} is a string", VARIABLES[i].name),
        }
    }

    /// A file parameter: absolute, or in the resources directory.
    fn file(&self, name: &str) -> PathBuf {
        let p = Path::new(name);
        match &self.resources {
            Some(dir) if p.is_relative() => dir.join(p),
            _ => p.to_path_buf(),
        }
    }

    /// The set-up the parameters say (the one set-up type of the project).
    fn spec(&self) -> Result<SimulationSpec, Error> {
        let model: ModelKind = match self.string(MODEL) {
            "scp" => ModelKind::Scp,
            "rwf" => ModelKind::Rwf,
            "dec" => ModelKind::Dec,
            "dec3d" => ModelKind::Dec3d,
            other => {
                return Err(Error::Parameter {
                    name: "model",
                    reason: format!("{other:?} is not an envelope model (scp, rwf, dec, dec3d)"),
                });
            }
        };
        let road = if model == ModelKind::Dec3d {
            if !self.string(ROAD).to_ascii_lowercase().ends_with(".crg") {
                return Err(Error::Parameter {
                    name: "model",
                    reason: "dec3d needs a grid road (.crg)".into(),
                });
            }
            RoadKind::Grid {
                v: self.real(V_LATERAL),
            }
        } else {
            RoadKind::Raw
        };
        let integrator = match self.string(INTEGRATOR) {
            "rk4" => Integrator::Rk4,
            "implicit" => Integrator::Implicit,
            other => {
                return Err(Error::Parameter {
                    name: "integrator",
                    reason: format!("{other:?} is not an integrator of the FMU (rk4, implicit)"),
                });
            }
        };
        let in_plane =
            (self.dynamic.values[IN_PLANE] == Value::Boolean(true)).then(InPlaneSpec::default);
        let tyre = self.string(TYRE);
        let lower = tyre.to_ascii_lowercase();
        let tyre = if lower.ends_with(".tir") {
            TyreSource::Tir(self.file(tyre))
        } else if lower.ends_with(".toml") {
            TyreSource::Toml(self.file(tyre))
        } else {
            TyreSource::Preset(tyre.to_string())
        };
        let vx = self.real(VX);
        Ok(SimulationSpec {
            tyre,
            envelope: Some(EnvelopeSpec::new(model)),
            road,
            // the spec's speed is the run's; the contact law's speed is vx
            // at initialisation (1 m/s standing in for a host at rest)
            speed: if vx.abs() > 0.0 { vx.abs() } else { 1.0 },
            integrator,
            in_plane,
            ..SimulationSpec::default()
        })
    }

    /// The physics and the unloaded radius R0 of the envelope's tyre (m).
    fn build(&self) -> Result<(Physics, f64), Error> {
        let spec = self.spec()?;
        let road_name = self.string(ROAD);
        if road_name.is_empty() {
            return Err(Error::Parameter {
                name: "road",
                reason: "no road file given".into(),
            });
        }
        let path = self.file(road_name);
        if !path.is_file() {
            return Err(Error::ReadFile {
                path,
                message: "no such file (the road)".into(),
            });
        }
        let v = self.real(V_LATERAL);
        let resolved = spec.resolve()?;
        let env = resolved
            .envelope
            .as_ref()
            .expect("a raw or grid road has an envelope");
        let road = if let RoadKind::Grid { v } = resolved.road {
            grid_road(&path, v, env)?
        } else {
            let profile = read_profile(&path, v)?;
            let f = env.resolve(profile.dx)?.apply(&profile.z)?;
            EffectiveRoad {
                path,
                x0: profile.x0,
                dx: profile.dx,
                w: f.w,
                beta: f.beta,
            }
        };
        envsim::pipeline::enough_samples(road.w.len()).map_err(envsim::setup::Error::from)?;
        let speed = self.real(VX).abs();
        let free_top = |has: bool| -> Result<(), Error> {
            if has {
                Ok(())
            } else {
                Err(Error::Parameter {
                    name: "tyre",
                    reason: "has a free top (a quarter car): the FMU's wheel centre is the top of a fixed-top chain".into(),
                })
            }
        };
        let ring = match &resolved.tyre {
            Tyre::Vertical(params) => {
                // the contact law's speed: |vx| at initialisation (its static
                // compression, the reference of the belt states and of
                // z_static, depends on it)
                let model = Model::new(params)?.at_speed(speed);
                free_top(model.has_top_link())?;
                Ring::vertical(model, spec.integrator)?
            }
            Tyre::InPlane(params) => {
                if self.real(VX) < 0.0 {
                    return Err(Error::Parameter {
                        name: "vx",
                        reason: "the in-plane ring rolls forward (vx >= 0)".into(),
                    });
                }
                let model = InPlaneModel::new(params, speed)?;
                free_top(model.chain().has_top_link())?;
                Ring::in_plane(model, spec.integrator)?
            }
        };
        let r0 = resolved.envelope.as_ref().map_or(0.0, |e| e.tyre.r0);
        let physics = Physics {
            ring,
            integrator: spec.integrator,
            road,
        };
        Ok((physics, r0))
    }

    /// `fmi2DoStep` from the current communication point over `h` (s):
    /// the wheel centre moves from the inputs `x, z` at the rates `vx, vz`;
    /// RK4 sub-steps (the fewest equal ones within its stable step).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), Error> {
        self.expect("fmi2DoStep", &[Phase::Stepping])?;
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::Step { h });
        }
        if !t.is_finite() {
            return Err(Error::Input {
                name: "currentCommunicationPoint",
                value: t,
            });
        }
        let d = Drive {
            x: self.real(X),
            vx: self.real(VX),
            zt: self.real(Z) - self.real(Z_STATIC),
            vz: self.real(VZ),
            omega: self.real(OMEGA),
        };
        let phys = self.physics.as_mut().expect("initialised");
        let mut belt = self.dynamic.belt;
        phys.step(&mut belt, d, h)?;
        self.dynamic.belt = belt;
        self.dynamic.time = t + h;
        self.outputs_at(d.x + d.vx * h, d.zt + d.vz * h, d.vz)?;
        self.dynamic.dirty = false;
        Ok(())
    }

    /// Sets the outputs for the wheel centre at `x`, displacement `zt`,
    /// velocity `vt`, with the current state and the last step's road velocity.
    fn outputs_at(&mut self, x: f64, zt: f64, vt: f64) -> Result<(), Error> {
        let phys = self.physics.as_ref().expect("initialised");
        let (w, beta) = phys.road.at(x)?;
        let f = phys.outputs(&self.dynamic.belt, x, zt, vt, self.real(OMEGA))?;
        let values = [f.fz, f.fx, f.my, f.road, f.deflection];
        if values.iter().any(|v| !v.is_finite()) {
            return Err(Error::Ring(envsim_ringmodel::Error::NonFinite {
                t: self.dynamic.time,
            }));
        }
        let out = &mut self.dynamic.values;
        out[FZ] = Value::Real(f.fz);
        out[FX] = Value::Real(f.fx);
        out[MY] = Value::Real(f.my);
        out[W] = Value::Real(w);
        out[BETA] = Value::Real(beta);
        out[DEFLECTION] = Value::Real(f.deflection);
        out[CONTACT] = Value::Integer(i32::from(f.road > 0.0));
        Ok(())
    }

    /// Brings the outputs up to the inputs set since the last step.
    fn refresh(&mut self) -> Result<(), Error> {
        if self.dynamic.dirty && self.physics.is_some() {
            let zt = self.real(Z) - self.real(Z_STATIC);
            self.outputs_at(self.real(X), zt, self.real(VZ))?;
            self.dynamic.dirty = false;
        }
        Ok(())
    }

    fn variable(&self, vr: u32, kind: Kind) -> Result<usize, Error> {
        match VARIABLES.get(vr as usize) {
            Some(v) if v.kind == kind => Ok(vr as usize),
            _ => Err(Error::Reference {
                vr,
                kind: kind.name(),
            }),
        }
    }

    /// The value of variable `vr` of type `kind` (outputs computed first).
    pub fn get(&mut self, vr: u32, kind: Kind) -> Result<&Value, Error> {
        let i = self.variable(vr, kind)?;
        if matches!(
            VARIABLES[i].causality,
            Causality::Output | Causality::CalculatedParameter
        ) {
            self.expect("fmi2Get*", &[Phase::Stepping, Phase::Terminated])?;
            self.refresh()?;
        }
        Ok(&self.dynamic.values[i])
    }

    /// Sets variable `vr`: a parameter before initialisation ends, an input
    /// at any time (finite); outputs are not set.
    pub fn set(&mut self, vr: u32, value: Value) -> Result<(), Error> {
        let kind = match &value {
            Value::Real(_) => Kind::Real,
            Value::Integer(_) => Kind::Integer,
            Value::Boolean(_) => Kind::Boolean,
            Value::String(_) => Kind::String,
        };
        let i = self.variable(vr, kind)?;
        let var = &VARIABLES[i];
        match var.causality {
            Causality::Parameter => self.expect(
                "fmi2Set* of a parameter",
                &[Phase::Instantiated, Phase::Initialization],
            )?,
            Causality::Input => {}
            _ => return Err(Error::NotSettable { name: var.name }),
        }
        if let Value::Real(r) = value
            && !r.is_finite()
        {
            return Err(Error::Input {
                name: var.name,
                value: r,
            });
        }
        if var.causality == Causality::Input {
            self.dynamic.dirty = true;
        }
        self.dynamic.values[i] = value;
        Ok(())
    }

    /// `fmi2GetFMUstate`: everything a step changes.
    pub fn save(&self) -> Snapshot {
        Snapshot(self.dynamic.clone())
    }

    /// `fmi2SetFMUstate`: back to a saved state of this instance, of one
    /// with the same parameters, or (into an instance not yet initialised,
    /// e.g. a fresh one) a state with its parameters: the physics is then
    /// built from the saved parameters.
    pub fn restore(&mut self, s: &Snapshot) -> Result<(), Error> {
        if matches!(s.0.phase, Phase::Stepping | Phase::Terminated) {
            if self.physics.is_some() {
                for (i, var) in VARIABLES.iter().enumerate() {
                    if var.causality == Causality::Parameter
                        && self.dynamic.values[i] != s.0.values[i]
                    {
                        return Err(Error::Parameter {
                            name: var.name,
                            reason: "the state was saved with another value of it".into(),
                        });
                    }
                }
            } else {
                let mine = std::mem::replace(&mut self.dynamic.values, s.0.values.clone());
                match self.build() {
                    Ok((physics, _)) => self.physics = Some(physics),
                    Err(e) => {
                        self.dynamic.values = mine;
                        return Err(e);
                    }
                }
            }
        }
        self.dynamic = s.0.clone();
        Ok(())
    }

    /// The chain's displacements (m, from the static equilibrium).
    pub fn displacements(&self) -> [f64; MAX_MASSES] {
        self.dynamic.belt.state.z
    }
}
