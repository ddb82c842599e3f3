//! The study's computations: discrete verification roads and ISO 8608 runs.

use envsim_ringmodel::Model as RingModel;
use envsim_road::{Iso8608Params, IsoClass, iso8608};
use envsim_spectral::{PeriodogramConfig, Spectrum, periodogram};

use envsim_envelope::{CamParams, CamSource, Envelope};

use super::config::StudyConfig;
use super::engine::{self, MODELS};
use super::metrics::ForceMetrics;
use super::{Error, Progress, par};

/// One envelope model's run over one road.
#[derive(Debug, Clone)]
pub struct ModelRun {
    /// `scp`, `rwf` or `dec`.
    pub model: &'static str,
    /// Effective height, m, one per road sample.
    pub w: Vec<f64>,
    /// Effective slope, -, one per road sample.
    pub beta: Vec<f64>,
    /// Contact force, N, one per road sample (`dt = dx / V`).
    pub fz: Vec<f64>,
    /// PSD of the contact force over the analysed samples, N²/Hz.
    pub psd: Spectrum,
    /// Figures of the contact force over the analysed samples.
    pub metrics: ForceMetrics,
}

/// The step verification: road, effective roads and forces.
#[derive(Debug, Clone)]
pub struct StepRun {
    /// Position of every sample, m (the step is at `x = 0`).
    pub x: Vec<f64>,
    /// Road height, m.
    pub z: Vec<f64>,
    /// One run per model (PSD: periodogram of the whole run, boxcar).
    pub runs: Vec<ModelRun>,
}

/// The attenuation of one envelope on one sine road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttenuationPoint {
    /// `scp`, `rwf` or `dec`.
    pub model: &'static str,
    /// Road amplitude `A`, m.
    pub amplitude: f64,
    /// Road wavelength, m.
    pub wavelength: f64,
    /// `(max w − min w) / (2 A)` away from the road ends.
    pub ratio: f64,
}

/// One ISO 8608 road and its runs.
#[derive(Debug, Clone)]
pub struct RoadRun {
    /// The class.
    pub class: IsoClass,
    /// The phase seed.
    pub seed: u64,
    /// Road heights, m, at `x = i dx`.
    pub z: Vec<f64>,
    /// Fitted `Gd(n0)` of the generated road, m³ (road crate's classifier).
    pub fitted_gd_n0: f64,
    /// Class letter of the fit.
    pub fitted_class: IsoClass,
    /// RMS of the road height, m.
    pub z_rms: f64,
    /// One run per model, in [`MODELS`] order.
    pub runs: Vec<ModelRun>,
    /// Index of the first analysed sample (after the lead-in).
    pub first: usize,
}

/// The same run with both integrators.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegratorCheck {
    /// The road's class.
    pub class: IsoClass,
    /// Name of the configured integrator and of the other one.
    pub names: [&'static str; 2],
    /// RMS of the dynamic contact force with each, N.
    pub rms_dyn: [f64; 2],
    /// Largest contact force with each, N.
    pub max: [f64; 2],
    /// Lift-off time with each, s.
    pub liftoff: [f64; 2],
}

/// Everything the study computed.
#[derive(Debug, Clone)]
pub struct StudyResults {
    /// The configuration it ran with.
    pub config: StudyConfig,
    /// Static contact force of the vehicle, N.
    pub static_load: f64,
    /// Natural frequencies (Hz) and damping ratios of the vehicle, in contact.
    pub vehicle_modes: Vec<(f64, f64)>,
    /// The same for the tyre on a fixed axle (`tno-205-60-r15` preset).
    pub rig_modes: Vec<(f64, f64)>,
    /// The same for the `seed` preset (the seed paper's structure).
    pub seed_modes: Vec<(f64, f64)>,
    /// The step verification.
    pub step: StepRun,
    /// Attenuation on sine roads, per model, amplitude and wavelength.
    pub attenuation: Vec<AttenuationPoint>,
    /// The ISO roads, in the order of [`StudyConfig::classes`].
    pub roads: Vec<RoadRun>,
    /// Integration check on the last (roughest) road with SCP, the hardest
    /// case (sharpest input, most lift-off): the contact force's dynamic RMS
    /// and maximum with the configured integrator and with the other one.
    pub integrator_check: IntegratorCheck,
    /// DEC with the other cam parameterisation on every road (a sensitivity
    /// check of the findings that compare DEC with RWF), in road order.
    pub other_cam: Vec<OtherCam>,
    /// The step under grid refinement, the speed sweep, the cam at the
    /// vehicle's load, and the validity of every run.
    pub robustness: super::physics::Robustness,
    /// The measured Belgian-block road, 2-D envelopes against DEC over the width.
    pub belgian: super::belgian::Belgian,
    /// The DEC cam of the configured parameterisation ([`StudyConfig::cam`]).
    pub cam: CamParams,
    /// The cleat test of the in-plane rigid ring.
    pub cleat: super::cleat::Cleat,
    /// Independent road realisations of every class at every sweep speed,
    /// and their convergence runs: what every finding's verdict rests on.
    pub ensemble: super::ensemble::Ensemble,
    /// The fatigue section: damage and DEL of the axle force per road,
    /// speed, envelope and road seed.
    pub fatigue: super::fatigue::Fatigue,
    /// The ride-comfort section.
    pub comfort: super::comfort::RideComfort,
    /// The car on the road.
    pub car: super::car::CarStudy,
}

/// DEC on one road with the cam parameterisation not configured.
#[derive(Debug, Clone)]
pub struct OtherCam {
    /// The road's class.
    pub class: IsoClass,
    /// The cam parameterisation used.
    pub cam: CamSource,
    /// Its parameters.
    pub params: CamParams,
    /// Figures of the contact force.
    pub metrics: ForceMetrics,
}

/// The envelope of the study's model `name` with the cam `cam` on a grid of
/// spacing `dx` ([`StudyConfig::envelope_spec`]).
fn envelope(name: &str, cam: CamSource, f_static: f64, dx: f64) -> Result<Envelope, Error> {
    let kind = engine::model_kind(name)?;
    Ok(StudyConfig::envelope_spec(kind, cam, f_static).resolve(dx)?)
}

/// Road `z` through `envelope` and the vehicle; the PSD and the metrics are
/// of the contact force from sample `first` on.
fn model_run(
    cfg: &StudyConfig,
    name: &'static str,
    envelope: &Envelope,
    z: &[f64],
    first: usize,
    f_static: f64,
) -> Result<ModelRun, Error> {
    let d = engine::drive(envelope, &cfg.vehicle, z, cfg.speed, cfg.integrator)?;
    let tail = &d.fz[first..];
    let psd = engine::psd(tail, cfg.fs(), cfg.nperseg)?;
    let metrics = ForceMetrics::new(tail, cfg.dx / cfg.speed, f_static, &psd)?;
    Ok(ModelRun {
        model: name,
        w: d.w,
        beta: d.beta,
        fz: d.fz,
        psd,
        metrics,
    })
}

fn modes_of(p: &envsim_ringmodel::TyreParams) -> Result<Vec<(f64, f64)>, Error> {
    let m = RingModel::new(p)?.modes()?;
    Ok(m.freq_hz
        .iter()
        .copied()
        .zip(m.damping_ratio.iter().copied())
        .collect())
}

/// Runs the whole study (no files written; see [`super::write()`]).
///
/// The independent runs (verification roads, roads × models, the other cam,
/// the refinement, the speed sweep, the load check, the Belgian block) run in
/// parallel on the current rayon pool (results and the first error kept in serial order); the results are
/// bit-identical to a serial run whatever the number of threads. `progress`
/// is called from this thread, once per stage.
pub fn compute(
    cfg: &StudyConfig,
    progress: &mut dyn FnMut(&Progress),
) -> Result<StudyResults, Error> {
    cfg.validate()?;
    // The inputs first: a missing or bad `.tir` ends the study before any run.
    super::tir_runs::read_tir_of(cfg)?;
    let total = 5 + cfg.sine_wavelengths.len() + cfg.classes.len() * MODELS.len();
    let mut done = 0usize;
    let mut tick = |stage: String, steps: usize, done: &mut usize| {
        progress(&Progress {
            done: *done,
            total,
            stage,
        });
        *done += steps;
    };
    let f_static = cfg.vehicle.static_load();
    tick("modes".into(), 1, &mut done);
    let vehicle_modes = modes_of(&cfg.vehicle)?;
    let rig_modes = modes_of(&envsim_ringmodel::TyreParams::tno_205_60_r15())?;
    let seed_modes = modes_of(&envsim_ringmodel::TyreParams::seed())?;

    tick(
        "step and sine roads".into(),
        1 + cfg.sine_wavelengths.len(),
        &mut done,
    );
    let mut sines = Vec::new();
    for &lambda in &cfg.sine_wavelengths {
        for &a in &cfg.sine_amplitudes {
            for name in MODELS {
                sines.push((name, a, lambda));
            }
        }
    }
    let (step, attenuation) = par::join(
        || step_run(cfg, f_static),
        || {
            par::map(&sines, |&(model, amplitude, wavelength)| {
                let ratio = sine_attenuation(cfg, model, f_static, amplitude, wavelength)?;
                Ok(AttenuationPoint {
                    model,
                    amplitude,
                    wavelength,
                    ratio,
                })
            })
        },
    )?;

    tick(
        "ISO 8608 roads".into(),
        cfg.classes.len() * MODELS.len(),
        &mut done,
    );
    let classes: Vec<(usize, IsoClass)> = cfg.classes.iter().copied().enumerate().collect();
    let first = (cfg.lead_in / cfg.dx).round() as usize;
    let generated = par::map(&classes, |&(i, class)| {
        let seed = cfg.seed_of(i);
        let road = iso8608::generate(&Iso8608Params::class(class, cfg.length, cfg.dx, seed))?;
        let z = road.z;
        let fit = envsim_road::classify(&z, cfg.dx)?;
        let z_rms = (z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64).sqrt();
        Ok((class, seed, z, fit, z_rms))
    })?;
    let pairs: Vec<(usize, &'static str)> = (0..generated.len())
        .flat_map(|k| MODELS.iter().map(move |&m| (k, m)))
        .collect();
    let mut model_runs = par::map(&pairs, |&(k, name)| {
        let env = envelope(name, cfg.cam, f_static, cfg.dx)?;
        model_run(cfg, name, &env, &generated[k].2, first, f_static)
    })?
    .into_iter();
    let roads: Vec<RoadRun> = generated
        .into_iter()
        .map(|(class, seed, z, fit, z_rms)| RoadRun {
            class,
            seed,
            z,
            fitted_gd_n0: fit.gd_n0,
            fitted_class: fit.class,
            z_rms,
            runs: model_runs.by_ref().take(MODELS.len()).collect(),
            first,
        })
        .collect();

    tick(
        "DEC with the other cam, refinement, speed sweep, load, Belgian block, cleats".into(),
        2,
        &mut done,
    );
    let other = match cfg.cam {
        CamSource::Paper => CamSource::Tno,
        CamSource::Tno => CamSource::Paper,
    };
    let dec = |cam| StudyConfig::envelope_spec(envsim_envelope::ModelKind::Dec, cam, f_static);
    let other_params = dec(other).cam()?;
    let other_env = dec(other).resolve(cfg.dx)?;
    let last = roads.last().ok_or(Error::Config {
        field: "classes",
        reason: "at least one ISO 8608 class is needed".into(),
    })?;
    let (
        ((other_cam, integrator_check), ((robustness, belgian), (cleat, (fatigue, comfort)))),
        (ensemble, car),
    ) = par::join(
        || {
            par::join(
                || {
                    par::join(
                        || {
                            par::map(&roads, |road| {
                                let run = model_run(
                                    cfg, "dec", &other_env, &road.z, road.first, f_static,
                                )?;
                                Ok(OtherCam {
                                    class: road.class,
                                    cam: other,
                                    params: other_params,
                                    metrics: run.metrics,
                                })
                            })
                        },
                        || integrator_check(cfg, last),
                    )
                },
                || {
                    par::join(
                        || {
                            par::join(
                                || super::physics::compute(cfg, &roads, f_static),
                                || super::belgian::compute(cfg, f_static),
                            )
                        },
                        || {
                            par::join(super::cleat::compute, || {
                                par::join(
                                    || super::fatigue::compute(cfg, f_static),
                                    || super::comfort::compute(cfg, f_static),
                                )
                            })
                        },
                    )
                },
            )
        },
        || {
            par::join(
                || super::ensemble::compute(cfg, f_static),
                || super::car::compute(cfg),
            )
        },
    )?;
    tick("integrator check".into(), 1, &mut done);
    progress(&Progress {
        done: total,
        total,
        stage: "done".into(),
    });
    Ok(StudyResults {
        config: cfg.clone(),
        static_load: f_static,
        vehicle_modes,
        rig_modes,
        seed_modes,
        step,
        attenuation,
        roads,
        integrator_check,
        other_cam,
        robustness,
        belgian,
        cam: dec(cfg.cam).cam()?,
        cleat,
        ensemble,
        fatigue,
        comfort,
        car,
    })
}

fn integrator_check(cfg: &StudyConfig, road: &RoadRun) -> Result<IntegratorCheck, Error> {
    use super::config::StudyIntegrator::{Implicit, Rk4};
    let other = match cfg.integrator {
        Rk4 => Implicit,
        Implicit => Rk4,
    };
    let name = |i| match i {
        Rk4 => "rk4",
        Implicit => "implicit",
    };
    let scp = road
        .runs
        .iter()
        .find(|r| r.model == "scp")
        .ok_or(Error::Config {
            field: "models",
            reason: "the integrator check needs the SCP run".into(),
        })?;
    let env = envelope("scp", cfg.cam, scp.metrics.f_static, cfg.dx)?;
    let d = engine::drive(&env, &cfg.vehicle, &road.z, cfg.speed, other)?;
    let tail = &d.fz[road.first..];
    let psd = engine::psd(tail, cfg.fs(), cfg.nperseg)?;
    let m = ForceMetrics::new(tail, cfg.dx / cfg.speed, scp.metrics.f_static, &psd)?;
    Ok(IntegratorCheck {
        class: road.class,
        names: [name(cfg.integrator), name(other)],
        rms_dyn: [scp.metrics.rms_dyn, m.rms_dyn],
        max: [scp.metrics.max, m.max],
        liftoff: [scp.metrics.liftoff_time, m.liftoff_time],
    })
}

/// Road before the step, m (the vehicle settles on flat road first).
pub const STEP_BEFORE: f64 = 2.0;
/// Road after the step, m (long enough for the body mode to settle).
pub const STEP_AFTER: f64 = 48.0;

fn step_run(cfg: &StudyConfig, f_static: f64) -> Result<StepRun, Error> {
    let dx = cfg.verify_dx;
    let n0 = (STEP_BEFORE / dx).round() as usize;
    let n = n0 + (STEP_AFTER / dx).round() as usize + 1;
    let x: Vec<f64> = (0..n).map(|i| (i as f64 - n0 as f64) * dx).collect();
    let z: Vec<f64> = (0..n)
        .map(|i| if i >= n0 { cfg.step_height } else { 0.0 })
        .collect();
    let fs = cfg.speed / dx;
    let runs = par::map(&MODELS, |&name| {
        let env = envelope(name, cfg.cam, f_static, dx)?;
        let d = engine::drive(&env, &cfg.vehicle, &z, cfg.speed, cfg.integrator)?;
        let fz = d.fz;
        let dynamic: Vec<f64> = fz.iter().map(|f| f - f_static).collect();
        let psd = periodogram(&dynamic, fs, &PeriodogramConfig::default())?;
        let metrics = ForceMetrics::new(&fz, dx / cfg.speed, f_static, &psd)?;
        Ok(ModelRun {
            model: name,
            w: d.w,
            beta: d.beta,
            fz,
            psd,
            metrics,
        })
    })?;
    Ok(StepRun { x, z, runs })
}

/// Margin at each end of a sine road that the attenuation ignores, m: more
/// than any envelope's half window (the DEC cam's `a_e + l_s/2 ≈ 0.52 m`).
pub const SINE_MARGIN: f64 = 1.0;

fn sine_attenuation(
    cfg: &StudyConfig,
    name: &str,
    f_static: f64,
    amplitude: f64,
    wavelength: f64,
) -> Result<f64, Error> {
    let dx = cfg.verify_dx;
    // At least 4 whole wavelengths inside the margins, and at least 4 m.
    let inner = (4.0 * wavelength).max(4.0);
    let len = inner + 2.0 * SINE_MARGIN;
    let n = (len / dx).round() as usize + 1;
    let k = std::f64::consts::TAU / wavelength;
    let z: Vec<f64> = (0..n)
        .map(|i| amplitude * (k * i as f64 * dx).sin())
        .collect();
    let eff = envelope(name, cfg.cam, f_static, dx)?.apply(&z)?;
    let lo = (SINE_MARGIN / dx).round() as usize;
    let hi = n - lo;
    let (mut wmin, mut wmax) = (f64::INFINITY, f64::NEG_INFINITY);
    for &w in &eff.w[lo..hi] {
        wmin = wmin.min(w);
        wmax = wmax.max(w);
    }
    Ok((wmax - wmin) / (2.0 * amplitude))
}
