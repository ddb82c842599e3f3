//! The study's robustness sections: the step under grid refinement, the speed
//! sweep with the tandem's comb notch, the paper cam at the vehicle's load,
//! and the validity of every ISO run (deflection against the sidewall, time
//! in the air).

use envsim_envelope::{CamParams, Envelope, Model};
use envsim_ringmodel::{Model as RingModel, RoadSample, SimOptions, Simulator, TyreParams};
use envsim_road::IsoClass;

use super::Error;
use super::config::{StudyConfig, StudyIntegrator};
use super::metrics::ForceMetrics;
use super::runs::RoadRun;
use super::{engine, par};

/// The grid spacings of the step refinement, m.
pub const REFINE_DX: [f64; 5] = [0.004, 0.002, 0.001, 0.0005, 0.00025];
/// The speeds of the sweep, m/s.
pub const SWEEP_SPEEDS: [f64; 5] = [10.0, 15.0, 20.0, 25.0, 30.0];
/// Half width of the window around the step over which the impulse is
/// integrated, m (beyond every envelope's reach, DEC's `a_e + l_s/2`).
pub const IMPULSE_HALF_WINDOW: f64 = 0.6;
/// Deflection the TNO 205/60 R15 has before the rim meets the road,
/// `UNLOADED_RADIUS − RIM_RADIUS`, m.
pub const AVAILABLE_DEFLECTION: f64 = 0.3135 - 0.1905;
/// Largest fraction of time in the air for a run to count as within the
/// model's range (a point-contact tyre model that leaves the road often is
/// outside what it was fitted to).
pub const MAX_AIRBORNE: f64 = 0.05;

/// One model at one grid spacing over the step.
#[derive(Debug, Clone, PartialEq)]
pub struct RefineRow {
    /// `scp`, `rwf` or `dec`.
    pub model: &'static str,
    /// `central` or `none` (the slope input of the tyre model).
    pub slope: &'static str,
    /// Grid spacing, m.
    pub dx: f64,
    /// Largest and smallest contact force, N.
    pub max_fz: f64,
    /// Smallest contact force, N.
    pub min_fz: f64,
    /// `∫ (fz − F0) dt` over `|x| ≤ IMPULSE_HALF_WINDOW`, N s.
    pub impulse: f64,
    /// Largest `|beta|` of the effective road.
    pub max_beta: f64,
}

/// One model on one ISO road at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// Speed, m/s.
    pub speed: f64,
    /// The road's class.
    pub class: IsoClass,
    /// `scp`, `rwf` or `dec`.
    pub model: &'static str,
    /// Figures of the contact force.
    pub metrics: ForceMetrics,
    /// This model's 60–100 Hz band RMS over RWF's.
    pub ratio_to_rwf: f64,
    /// Largest tyre deflection (rim to road), m.
    pub max_deflection: f64,
}

impl SweepRow {
    /// Whether the run stayed in the model's range: deflection below
    /// [`AVAILABLE_DEFLECTION`] and at most [`MAX_AIRBORNE`] in the air.
    pub fn valid(&self) -> bool {
        in_range(self.max_deflection, self.metrics.liftoff_fraction)
    }
}

/// The one definition of a run inside the model's range of validity: its
/// largest tyre deflection below [`AVAILABLE_DEFLECTION`] and at most
/// [`MAX_AIRBORNE`] of its samples in the air.
pub fn in_range(max_deflection: f64, liftoff_fraction: f64) -> bool {
    max_deflection < AVAILABLE_DEFLECTION && liftoff_fraction <= MAX_AIRBORNE
}

/// DEC with the paper cam at a given load on one road.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadRow {
    /// The road's class.
    pub class: IsoClass,
    /// `paper` or `tno`.
    pub cam: &'static str,
    /// The load the cam is built at, N.
    pub load: f64,
    /// Its cam distance, m.
    pub l_s: f64,
    /// Figures of the contact force.
    pub metrics: ForceMetrics,
    /// 60–100 Hz band RMS over RWF's.
    pub ratio_to_rwf: f64,
}

/// Everything of this module.
#[derive(Debug, Clone, PartialEq)]
pub struct Robustness {
    /// The step refinement.
    pub refine: Vec<RefineRow>,
    /// The speed sweep (speed, class, model).
    pub sweep: Vec<SweepRow>,
    /// The cam at the paper's load and at the vehicle's.
    pub load: Vec<LoadRow>,
    /// The DEC cam distance of the configured cam, m (the notch `V/(2 l_s)`).
    pub l_s: f64,
    /// The tyre mode predicted by the model's road-to-force FRF, Hz.
    pub frf_mode_hz: f64,
    /// ISO F again with the tyre of a `.tir` file, bottoming on (`None`
    /// without an ISO F road).
    pub tir: Option<super::tir_runs::TirRuns>,
    /// The name of the vehicle of the sweep.
    pub vehicle: String,
}

/// Contact force and tyre deflection of `vehicle` on `(w, beta)`.
pub(super) fn drive(
    vehicle: &TyreParams,
    w: &[f64],
    beta: &[f64],
    opts: &SimOptions,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let (mut fz, mut defl) = (Vec::with_capacity(w.len()), Vec::with_capacity(w.len()));
    drive_with(vehicle, w, beta, opts, |row, d| {
        fz.push(row.fz);
        defl.push(d);
    })?;
    Ok((fz, defl))
}

/// `vehicle` on `(w, beta)`: each output row with the tyre deflection
/// (rim to road, m: the model's own, [`RingModel::tyre_deflection`]) to
/// `each`.
pub(super) fn drive_with(
    vehicle: &TyreParams,
    w: &[f64],
    beta: &[f64],
    opts: &SimOptions,
    mut each: impl FnMut(&envsim_ringmodel::Row, f64),
) -> Result<(), Error> {
    drive_rows(vehicle, w, beta, opts, |row, d, _| each(row, d))
}

/// [`drive_with`], and for each row whether the bottoming element carries
/// force there by the law's own rule ([`bottoming_engaged`]).
pub(super) fn drive_rows(
    vehicle: &TyreParams,
    w: &[f64],
    beta: &[f64],
    opts: &SimOptions,
    mut each: impl FnMut(&envsim_ringmodel::Row, f64, bool),
) -> Result<(), Error> {
    let form = vehicle
        .vertical
        .as_ref()
        .filter(|l| l.bottoming())
        .map(|l| l.bottoming);
    let mut sim = Simulator::new(RingModel::new(vehicle)?, opts)?;
    // The simulator measures the road from its first sample.
    let w0 = w.first().copied().unwrap_or(0.0);
    for (&wi, &bi) in w.iter().zip(beta) {
        let row = sim.push(RoadSample { w: wi, beta: bi })?;
        let model = sim.model();
        let deflection = model.tyre_deflection(&row.z, wi - w0);
        let f_btm = model.bottoming_force(&row.z, wi - w0);
        each(&row, deflection, bottoming_engaged(form, f_btm, row.fz));
    }
    Ok(())
}

/// Whether the bottoming element of form `form` adds to the road force
/// `fz` when its spring force is `f_btm` (N): `parallel` adds `F_btm`
/// whenever the spring is compressed; `mf62` makes the road force
/// `max(F_c, F_btm)`, so the element acts only once `F_btm` reaches the
/// contact link's force `F_c`, i.e. when `fz` is `F_btm` (to rounding: `fz`
/// is computed as `F_c + (F_btm − F_c)`). Its onset is then deeper than the
/// spring's `R0 − RIM_RADIUS − BOTTOM_OFFST`.
pub(super) fn bottoming_engaged(
    form: Option<envsim_ringmodel::BottomingForm>,
    f_btm: f64,
    fz: f64,
) -> bool {
    use envsim_ringmodel::BottomingForm as F;
    f_btm > 0.0
        && match form {
            Some(F::Parallel) => true,
            Some(F::Mf62) => f_btm >= fz * (1.0 - 1e-12),
            None => false,
        }
}

pub(super) fn integrator(cfg: &StudyConfig) -> envsim_ringmodel::Integrator {
    match cfg.integrator {
        StudyIntegrator::Rk4 => envsim_ringmodel::Integrator::Rk4,
        StudyIntegrator::Implicit => envsim_ringmodel::Integrator::Implicit,
    }
}

/// The step under grid refinement (2 m before, 8 m after), the time step
/// fixed at the finest grid's `dx/V` so that only the grid changes.
fn refine(cfg: &StudyConfig, f_static: f64) -> Result<Vec<RefineRow>, Error> {
    let finest = REFINE_DX[REFINE_DX.len() - 1];
    let mut cases = Vec::new();
    for (model, slope) in [
        ("scp", "central"),
        ("scp", "none"),
        ("rwf", "central"),
        ("dec", "central"),
    ] {
        for &dx in &REFINE_DX {
            cases.push((model, slope, dx));
        }
    }
    par::map(&cases, |&(model, slope, dx)| {
        let n0 = (2.0 / dx).round() as usize;
        let n = n0 + (8.0 / dx).round() as usize + 1;
        let z: Vec<f64> = (0..n)
            .map(|i| if i >= n0 { cfg.step_height } else { 0.0 })
            .collect();
        let env = StudyConfig::envelope_spec(engine::model_kind(model)?, cfg.cam, f_static)
            .resolve(dx)?;
        let eff = env.apply(&z)?;
        let beta: Vec<f64> = if slope == "none" {
            vec![0.0; n]
        } else {
            eff.beta.clone()
        };
        let opts = SimOptions::new(dx, cfg.speed)
            .with_integrator(integrator(cfg))
            .with_dt(Some(finest / cfg.speed));
        let (fz, _) = drive(&cfg.vehicle, &eff.w, &beta, &opts)?;
        let dt = dx / cfg.speed;
        let mut impulse = 0.0;
        for (i, &f) in fz.iter().enumerate() {
            let x = (i as f64 - n0 as f64) * dx;
            if x.abs() <= IMPULSE_HALF_WINDOW {
                impulse += (f - f_static) * dt;
            }
        }
        Ok(RefineRow {
            model,
            slope,
            dx,
            max_fz: fz.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            min_fz: fz.iter().copied().fold(f64::INFINITY, f64::min),
            impulse,
            max_beta: beta.iter().fold(0.0, |m, b| m.max(b.abs())),
        })
    })
}

/// The peak of the model's road-height-to-contact-force FRF over the mode
/// search band, Hz (0.05 Hz grid).
pub fn frf_mode(vehicle: &TyreParams) -> Result<f64, Error> {
    let model = RingModel::new(vehicle)?;
    let (lo, hi) = super::metrics::MODE_SEARCH_BAND;
    let mut best = (lo, 0.0);
    let steps = ((hi - lo) / 0.05).round() as usize;
    for s in 0..=steps {
        let f = lo + s as f64 * 0.05;
        let h = model.contact_force_gain(f)?;
        if h > best.1 {
            best = (f, h);
        }
    }
    Ok(best.0)
}

/// Computes the robustness sections from the study's ISO roads.
pub fn compute(cfg: &StudyConfig, roads: &[RoadRun], f_static: f64) -> Result<Robustness, Error> {
    let refine = refine(cfg, f_static)?;
    let mut cases = Vec::new();
    for &speed in &SWEEP_SPEEDS {
        for road in roads {
            for run in &road.runs {
                cases.push((speed, road, run));
            }
        }
    }
    let mut sweep = par::map(&cases, |&(speed, road, run)| {
        let fs = speed / cfg.dx;
        let opts = SimOptions::new(cfg.dx, speed).with_integrator(integrator(cfg));
        let (fz, defl) = drive(&cfg.vehicle, &run.w, &run.beta, &opts)?;
        let tail = &fz[road.first..];
        let psd = engine::psd(tail, fs, cfg.nperseg)?;
        let metrics = ForceMetrics::new(tail, cfg.dx / speed, f_static, &psd)?;
        let max_deflection = defl[road.first..].iter().copied().fold(0.0, f64::max);
        Ok(SweepRow {
            speed,
            class: road.class,
            model: run.model,
            metrics,
            ratio_to_rwf: 0.0,
            max_deflection,
        })
    })?;
    for rows in sweep.chunk_by_mut(|a, b| a.speed == b.speed && a.class == b.class) {
        let rwf = rows
            .iter()
            .find(|r| r.model == "rwf")
            .map(|r| r.metrics.band_rms[3]);
        for r in rows.iter_mut() {
            r.ratio_to_rwf = rwf.map_or(f64::NAN, |b| r.metrics.band_rms[3] / b);
        }
    }
    let mut cases = Vec::new();
    for road in roads {
        for (cam, at, params) in [
            ("paper", 2500.0, CamParams::paper()),
            ("paper", f_static, CamParams::paper_at(f_static, 0.7)),
            ("tno", f_static, CamParams::tno(f_static)),
        ] {
            cases.push((road, cam, at, params));
        }
    }
    let load = par::map(&cases, |&(road, cam, at, params)| {
        let rwf = road.runs[1].metrics.band_rms[3];
        let eff = Envelope::new(Model::Dec(params), cfg.dx)?.apply(&road.z)?;
        let opts = SimOptions::new(cfg.dx, cfg.speed).with_integrator(integrator(cfg));
        let (fz, _) = drive(&cfg.vehicle, &eff.w, &eff.beta, &opts)?;
        let tail = &fz[road.first..];
        let psd = engine::psd(tail, cfg.fs(), cfg.nperseg)?;
        let metrics = ForceMetrics::new(tail, cfg.dx / cfg.speed, f_static, &psd)?;
        Ok(LoadRow {
            class: road.class,
            cam,
            load: at,
            l_s: params.l_s,
            ratio_to_rwf: metrics.band_rms[3] / rwf,
            metrics,
        })
    })?;
    let l_s = StudyConfig::envelope_spec(envsim_envelope::ModelKind::Dec, cfg.cam, f_static)
        .cam()?
        .l_s;
    Ok(Robustness {
        refine,
        sweep,
        load,
        l_s,
        frf_mode_hz: frf_mode(&cfg.vehicle)?,
        tir: super::tir_runs::compute(cfg, roads, f_static)?,
        vehicle: cfg.vehicle.name.clone(),
    })
}

pub use super::robust_report::{figure, markdown, tables};

#[cfg(test)]
#[path = "physics_tests.rs"]
mod tests;
