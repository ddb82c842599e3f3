//! [`SimulationSpec::resolve`]'s result and the runners it builds.

use envsim_envelope::{ContactLength, Envelope, EnvelopeSpec, ModelKind};
use envsim_ringmodel::{
    InPlaneParams, Model, Output, RoadSample, SimOptions, Simulator, TyreParams,
};

use super::{Error, RoadKind, SimulationSpec, Slope, TyreSource, cam_at_load, with_load};
use crate::pipeline::{RoadSimulation, enough_samples};
use crate::pipeline3d::GridSimulation;

/// The tyre a set-up runs.
#[derive(Debug, Clone, PartialEq)]
pub enum Tyre {
    /// The vertical chain.
    Vertical(Box<TyreParams>),
    /// The in-plane rigid ring (its options applied).
    InPlane(Box<InPlaneParams>),
}

/// A set-up resolved: the tyre read, the envelope with its cam at the static
/// load, every choice made ([`SimulationSpec::resolve`]).
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The tyre.
    pub tyre: Tyre,
    /// The envelope of a raw or grid road, its cam load set (`None` on an
    /// effective road).
    pub envelope: Option<EnvelopeSpec>,
    /// The road input.
    pub road: RoadKind,
    /// Whether the model sees the slope.
    pub slope: bool,
    /// The load-dependent cam distance (DEC on a raw road).
    pub contact_length: Option<ContactLength>,
    /// Speed, m/s.
    pub speed: f64,
    /// Largest step, s.
    pub dt: Option<f64>,
    /// The integrator.
    pub integrator: envsim_ringmodel::Integrator,
    /// Notes for the user from reading the tyre (defaults used, keys not used).
    pub notes: Vec<String>,
}

/// Reads the tyre of `spec` (already checked) and resolves it.
pub(super) fn resolve(spec: &SimulationSpec) -> Result<Resolved, Error> {
    let mut notes = Vec::new();
    let tir = match &spec.tyre {
        TyreSource::Tir(path) => Some(envsim_formats::read_tir(path)?),
        _ => None,
    };
    // Repeated keys or sections of the file (the first value kept).
    notes.extend(
        tir.iter()
            .flat_map(|t| t.warnings().iter().map(|w| w.to_string())),
    );
    let tyre = match &spec.in_plane {
        None => Tyre::Vertical(Box::new(with_load(
            vertical(spec, tir.as_ref(), &mut notes)?,
            spec.load,
        )?)),
        Some(ip) => {
            let o = ip.options();
            let p = match (&spec.tyre, &tir) {
                (TyreSource::Toml(path), _) => in_plane_toml(path)?,
                (_, Some(file)) => {
                    let (p, n) = crate::tir_inplane::in_plane_mapping(
                        file,
                        o.slip_model.unwrap_or_default(),
                    )?;
                    notes.extend(n);
                    p
                }
                _ => InPlaneParams::tno_205_60_r15(),
            };
            let mut p = p.with_options(&o);
            if spec.load.is_some() && p.tyre.top.kind != envsim_ringmodel::TopKind::Fixed {
                return Err(Error::Field {
                    field: "load",
                    reason: "sets the static load of a fixed axle; under the quarter car the \
                             load is the weight of the masses"
                        .into(),
                });
            }
            p.tyre = with_load(p.tyre, spec.load)?;
            match envsim_ringmodel::InPlaneModel::new(&p, 0.0) {
                Err(envsim_ringmodel::Error::InvalidParameter { key, .. })
                    if key == "in_plane.axle_x" =>
                {
                    return Err(Error::Requires {
                        field: "in_plane.axle_compliance",
                        other: "in_plane.quarter_car",
                        reason: "a hub above the belt (or a parameter chain with one)".into(),
                    });
                }
                other => other?,
            };
            Tyre::InPlane(Box::new(p))
        }
    };
    let static_load = match &tyre {
        Tyre::Vertical(p) => p.static_load(),
        Tyre::InPlane(p) => p.tyre.static_load(),
    };
    let envelope = match spec.envelope_spec() {
        None => None,
        Some(mut env) => {
            // The single contact point has no tyre geometry to take.
            if let Some(file) = tir.as_ref().filter(|_| env.model != ModelKind::Scp) {
                notes.extend(super::envelope_with_tir(&mut env, file)?);
            }
            Some(cam_at_load(env, static_load, spec.load))
        }
    };
    let contact_length = match (&envelope, spec.dynamic_contact) {
        (Some(env), true) => Some(env.contact_length()?),
        _ => None,
    };
    Ok(Resolved {
        tyre,
        envelope,
        road: spec.road,
        slope: spec.slope == Slope::Central,
        contact_length,
        speed: spec.speed,
        dt: spec.dt,
        integrator: spec.integrator,
        notes,
    })
}

/// The vertical parameters of the tyre source.
fn vertical(
    spec: &SimulationSpec,
    tir: Option<&envsim_formats::tir::TirFile>,
    notes: &mut Vec<String>,
) -> Result<TyreParams, Error> {
    Ok(match &spec.tyre {
        TyreSource::Preset(name) => TyreParams::preset(name).map_err(|_| Error::Field {
            field: "tyre",
            reason: format!(
                "{name:?} is not a preset (presets: {})",
                envsim_ringmodel::PRESETS.join(", ")
            ),
        })?,
        TyreSource::Toml(path) => TyreParams::from_toml_path(path)?,
        TyreSource::Params(p) => {
            p.validate()?;
            (**p).clone()
        }
        TyreSource::Tir(path) => {
            let file = tir.expect("the .tir file was read");
            let m = crate::tir::ring_params(file)?;
            notes.extend(m.notes);
            m.params
                .ok_or_else(|| Error::NoRigidRing { path: path.clone() })?
        }
    })
}

/// An in-plane parameter file.
fn in_plane_toml(path: &std::path::Path) -> Result<InPlaneParams, Error> {
    let text = envsim_ringmodel::read_parameter_file(path).map_err(|e| {
        envsim_ringmodel::Error::ReadFile {
            path: path.to_path_buf(),
            kind: e.kind(),
            os_code: e.raw_os_error(),
            message: e.to_string(),
        }
    })?;
    InPlaneParams::from_toml_str(&text).map_err(|e| {
        Error::Ring(envsim_ringmodel::Error::InFile {
            path: path.to_path_buf(),
            error: Box::new(e),
        })
    })
}

impl Resolved {
    /// The tyre's static load, N.
    pub fn static_load(&self) -> f64 {
        match &self.tyre {
            Tyre::Vertical(p) => p.static_load(),
            Tyre::InPlane(p) => p.tyre.static_load(),
        }
    }

    /// The run options on a road of spacing `dx` starting at `x0`.
    pub fn options(&self, dx: f64, x0: f64) -> SimOptions {
        let mut o = SimOptions::new(dx, self.speed)
            .with_dt(self.dt)
            .with_integrator(self.integrator);
        o.x0 = x0;
        o
    }

    /// Integration steps per road sample of spacing `dx`.
    pub fn steps_per_sample(&self, dx: f64) -> Result<usize, Error> {
        Ok(self.options(dx, 0.0).timing()?.1)
    }

    /// The envelope filter on a grid of spacing `dx` (`None` on an effective road).
    pub fn envelope(&self, dx: f64) -> Result<Option<Envelope>, Error> {
        self.envelope
            .as_ref()
            .map(|e| e.resolve(dx))
            .transpose()
            .map_err(Into::into)
    }

    /// The runner of a 2-D road (raw or effective) of spacing `dx` from `x0`.
    pub fn runner(&self, dx: f64, x0: f64) -> Result<Runner, Error> {
        let opts = self.options(dx, x0);
        let env = self.envelope(dx)?;
        let kind = match (&self.tyre, self.road) {
            (_, RoadKind::Grid { .. }) => {
                return Err(Error::Field {
                    field: "road",
                    reason: "of a grid needs the grid's columns (grid_runner)".into(),
                });
            }
            (Tyre::InPlane(p), _) => Kind::InPlane {
                params: p.clone(),
                opts,
                env,
                slope: self.slope,
                w: Vec::new(),
                beta: Vec::new(),
            },
            (Tyre::Vertical(p), RoadKind::Raw) => {
                let env = env.expect("a raw road has an envelope");
                let mut run =
                    RoadSimulation::from_model(&env, Model::new(p)?, &opts)?.with_slope(self.slope);
                if let Some(length) = self.contact_length {
                    run = run.with_contact_length(&env, length)?;
                }
                Kind::Raw(Box::new(run))
            }
            (Tyre::Vertical(p), RoadKind::Effective) => Kind::Effective {
                sim: Box::new(Simulator::new(Model::new(p)?, &opts)?),
                slope: self.slope,
            },
        };
        Ok(Runner::new(kind, self.column_names()?))
    }

    /// The runner of a grid road of spacing `du` from `u0`, on the long
    /// sections at `v` (m), the wheel at the spec's lateral position.
    pub fn grid_runner(&self, du: f64, u0: f64, v: &[f64]) -> Result<Runner, Error> {
        let (RoadKind::Grid { v: at }, Tyre::Vertical(p), Some(env)) =
            (self.road, &self.tyre, &self.envelope)
        else {
            return Err(Error::Field {
                field: "road",
                reason: "is not a grid road through dec3d with the vertical model".into(),
            });
        };
        let wheels = env.resolve_lanes(du, at)?;
        let opts = self.options(du, u0);
        let run = GridSimulation::from_model(&wheels[0].1, v, Model::new(p)?, &opts)?
            .with_slope(self.slope);
        let mut names = Model::new(p)?.column_names();
        names.extend(["beta_x".to_string(), "kappa".to_string()]);
        Ok(Runner::new(Kind::Grid(Box::new(run)), names))
    }

    /// The output columns of a 2-D run.
    pub fn column_names(&self) -> Result<Vec<String>, Error> {
        Ok(match &self.tyre {
            Tyre::Vertical(p) => Model::new(p)?.column_names(),
            Tyre::InPlane(p) => envsim_ringmodel::in_plane_column_names(
                &envsim_ringmodel::InPlaneModel::new(p, self.speed)?,
            ),
        })
    }

    /// A whole 2-D run: `road` the raw heights (a raw road) or `w` (an
    /// effective road, slope `beta`, default 0), spacing `dx`, from x = 0.
    /// Equal, bit for bit, to pushing the samples through [`Resolved::runner`].
    pub fn simulate(&self, road: &[f64], beta: Option<&[f64]>, dx: f64) -> Result<Output, Error> {
        enough_samples(road.len())?;
        let opts = self.options(dx, 0.0);
        if let Some(b) = beta {
            if self.road != RoadKind::Effective {
                return Err(Error::Field {
                    field: "beta",
                    reason:
                        "is the slope of an effective road; a raw road's slope is the envelope's"
                            .into(),
                });
            }
            if b.len() != road.len() {
                return Err(Error::Field {
                    field: "beta",
                    reason: format!("has {} samples but the road has {}", b.len(), road.len()),
                });
            }
        }
        match (&self.tyre, self.road) {
            (Tyre::Vertical(p), RoadKind::Raw) => Ok(crate::pipeline::simulate_road_with(
                road,
                &self.envelope(dx)?.expect("a raw road has an envelope"),
                p,
                &opts,
                self.slope,
                self.contact_length,
            )?),
            (Tyre::Vertical(p), RoadKind::Effective) => match beta {
                // The copy of the heights becomes the `w` column as it is.
                None => Ok(envsim_ringmodel::simulate_heights(p, road.to_vec(), &opts)?),
                Some(b) => {
                    let samples = samples(road, b, self.slope);
                    let mut out = envsim_ringmodel::simulate(p, &samples, &opts)?;
                    if !self.slope
                        && let Some(i) = out.names.iter().position(|n| n == "beta")
                    {
                        out.columns[i] = b.to_vec();
                    }
                    Ok(out)
                }
            },
            (Tyre::InPlane(_), _) => {
                let mut run = self.runner(dx, 0.0)?;
                for (i, &v) in road.iter().enumerate() {
                    run.push(i as f64 * dx, &[v, beta.map_or(0.0, |b| b[i])])?;
                }
                let rows = run.finish()?;
                let names = run.columns().to_vec();
                let columns = (0..names.len())
                    .map(|j| rows.iter().map(|r| r[j]).collect())
                    .collect();
                Ok(Output { names, columns })
            }
            (_, RoadKind::Grid { .. }) => Err(Error::Field {
                field: "road",
                reason: "of a grid runs through grid_runner".into(),
            }),
        }
    }
}

fn samples(w: &[f64], beta: &[f64], slope: bool) -> Vec<RoadSample> {
    w.iter()
        .zip(beta)
        .map(|(&w, &b)| RoadSample {
            w,
            beta: if slope { b } else { 0.0 },
        })
        .collect()
}

/// What a runner runs.
#[derive(Debug)]
enum Kind {
    Raw(Box<RoadSimulation>),
    Effective {
        sim: Box<Simulator>,
        slope: bool,
    },
    Grid(Box<GridSimulation>),
    /// The in-plane ring runs the whole road at the end.
    InPlane {
        params: Box<InPlaneParams>,
        opts: SimOptions,
        env: Option<Envelope>,
        slope: bool,
        w: Vec<f64>,
        beta: Vec<f64>,
    },
}

/// Road samples in, output rows out ([`Resolved::runner`],
/// [`Resolved::grid_runner`]): [`Runner::push`] each sample, then
/// [`Runner::finish`]. Rows are the values of [`Runner::columns`].
#[derive(Debug)]
pub struct Runner {
    kind: Kind,
    columns: Vec<String>,
    buf: Vec<f64>,
    pushed: usize,
}

impl Runner {
    fn new(kind: Kind, columns: Vec<String>) -> Runner {
        Runner {
            kind,
            buf: Vec::with_capacity(columns.len()),
            columns,
            pushed: 0,
        }
    }

    /// The names of the row values.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Pushes the sample at `x`: a raw road's height `[z]`, an effective
    /// road's `[w, beta]` (`beta` may be left out: 0), a grid road's row of
    /// heights across v. Returns the row it releases, if any (the envelope
    /// delays raw and grid roads; the in-plane ring releases all at the end).
    pub fn push(&mut self, x: f64, values: &[f64]) -> Result<Option<&[f64]>, Error> {
        self.pushed += 1;
        let n = self.columns.len();
        self.buf.clear();
        match &mut self.kind {
            Kind::Raw(run) => match run.push(x, values[0])? {
                Some(row) => row.write_values(masses(n, 6), &mut self.buf),
                None => return Ok(None),
            },
            Kind::Effective { sim, slope } => {
                let beta = values.get(1).copied().unwrap_or(0.0);
                let mut row = sim.push(RoadSample {
                    w: values[0],
                    beta: if *slope { beta } else { 0.0 },
                })?;
                row.x = x;
                row.beta = beta;
                row.write_values(masses(n, 6), &mut self.buf);
            }
            Kind::Grid(run) => match run.push(x, values)? {
                Some((row, s)) => {
                    row.write_values(masses(n, 8), &mut self.buf);
                    self.buf.extend_from_slice(&[s.beta_x, s.kappa]);
                }
                None => return Ok(None),
            },
            Kind::InPlane { w, beta, .. } => {
                w.push(values[0]);
                beta.push(values.get(1).copied().unwrap_or(0.0));
                return Ok(None);
            }
        }
        Ok(Some(&self.buf))
    }

    /// Ends the road: the rows still held. Fewer than
    /// [`super::MIN_SAMPLES`] samples pushed is an error.
    pub fn finish(&mut self) -> Result<Vec<Vec<f64>>, Error> {
        enough_samples(self.pushed)?;
        let n = self.columns.len();
        let mut rows = Vec::new();
        match &mut self.kind {
            Kind::Raw(run) => {
                for row in run.finish()? {
                    let mut v = Vec::with_capacity(n);
                    row.write_values(masses(n, 6), &mut v);
                    rows.push(v);
                }
            }
            Kind::Effective { .. } => {}
            Kind::Grid(run) => {
                for (row, s) in run.finish()? {
                    let mut v = Vec::with_capacity(n);
                    row.write_values(masses(n, 8), &mut v);
                    v.extend_from_slice(&[s.beta_x, s.kappa]);
                    rows.push(v);
                }
            }
            Kind::InPlane {
                params,
                opts,
                env,
                slope,
                w,
                beta,
            } => {
                let (w, beta) = match env {
                    Some(env) => {
                        let f = env.apply(w)?;
                        (f.w, f.beta)
                    }
                    None => (std::mem::take(w), std::mem::take(beta)),
                };
                let road = samples(&w, &beta, *slope);
                let out = envsim_ringmodel::simulate_in_plane(params, &road, opts, false)?;
                self.columns = out.names;
                for i in 0..road.len() {
                    rows.push(out.columns.iter().map(|c| c[i]).collect());
                }
            }
        }
        Ok(rows)
    }
}

/// The number of masses of a vertical row of `n` values with `fixed`
/// columns before the masses' three each (t, x, w, beta, fz, f_axle, and
/// beta_x, kappa on a grid).
fn masses(n: usize, fixed: usize) -> usize {
    (n - fixed) / 3
}
