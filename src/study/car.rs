//! The study's "The car on the road" section (issue 21, SPEC §14): the
//! [`PRESET`] car with the default driver's seat ([`crate::car::default_seat`])
//! on the measured Belgian block (the `.crg` of [`super::belgian`]) and on
//! ISO 8608 B and D two-track roads ([`envsim_road::tracks`], the tracks the
//! car's front track width apart) at [`SPEEDS`], behind each envelope.
//!
//! Every run is [`crate::car`]'s (the car is not modelled here): the road
//! through the envelope of each wheel path into the full car. Per run, after
//! a lead-in ([`StudyConfig::lead_in`] on the ISO roads,
//! [`super::belgian::LEAD_IN`] on the block): the peak and the r.m.s. of the
//! dynamic part (`fz − F_static`) of each wheel load; the damage of the
//! front-left knuckle from `fz_fl`, counted as the fatigue section counts
//! ([`super::fatigue`]: four-point rainflow, the residue as half cycles, the
//! unit elementary Basquin curve of slopes [`SLOPES`](super::fatigue::SLOPES), the DEL at
//! [`N_REF`](super::fatigue::N_REF)); the seat's `a_w` (Wk, [`envsim_comfort`]); and whether the
//! run is inside the model ([`super::physics::in_range`] on the largest
//! deflection and the largest time in the air of the four wheels).
//!
//! [`compare`] states what changes between the envelopes: per realisation
//! whose runs are all valid, the ratio of a metric to DEC's, its margin
//! `AGREEMENT − |ratio − 1|` ([`super::verdicts::AGREEMENT`]) and the
//! verdict of [`super::verdicts`] over the realisations (at least
//! [`super::verdicts::MIN_VALID`] valid ones, the 90 % interval of the mean
//! margin).

use std::fmt;

use envsim_comfort::{Comfort, Weighting};
use envsim_envelope::{EnvelopeSpec, ModelKind};
use envsim_ringmodel::{Integrator, Output};
use envsim_road::{Iso8608Params, IsoClass, tracks::generate_tracks};

use super::config::{StudyConfig, StudyIntegrator};
use super::engine::{MODELS, model_kind};
use super::verdicts::{AGREEMENT, Verdict, interval, judge};
use super::{Error, belgian, par, physics};
use crate::car::{CarSource, VehicleSpec};
use crate::setup::SimulationSpec;

/// The car (an [`envsim_vehicle::PRESETS`] name).
pub const PRESET: &str = "sedan";
/// Speeds, m/s.
pub const SPEEDS: [f64; 3] = [10.0, 20.0, 30.0];
/// Longest ISO road, m (at most the study's road length).
pub const LENGTH: f64 = 100.0;
/// The envelopes on the measured block: the 2-D ones along each wheel
/// path, then DEC across each tyre's width.
pub const CRG_MODELS: [&str; 4] = ["scp", "rwf", "dec", "dec3d"];
/// The wheel-load columns, in [`crate::car::WHEELS`] order.
pub const FZ: [&str; 4] = ["fz_fl", "fz_fr", "fz_rl", "fz_rr"];
const DEFLECTION: [&str; 4] = [
    "deflection_fl",
    "deflection_fr",
    "deflection_rl",
    "deflection_rr",
];

/// A road of the section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CarRoad {
    /// The measured Belgian block (one realisation).
    Belgian,
    /// An ISO 8608 two-track road of this class.
    Iso(IsoClass),
}

impl fmt::Display for CarRoad {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CarRoad::Belgian => f.write_str("Belgian block"),
            CarRoad::Iso(c) => write!(f, "ISO {c}"),
        }
    }
}

/// What one run measured.
#[derive(Debug, Clone, PartialEq)]
pub struct CarMetrics {
    /// Largest wheel load, per wheel, N.
    pub peak: [f64; 4],
    /// R.m.s. of `fz − F_static`, per wheel, N.
    pub rms_dyn: [f64; 4],
    /// Front-left knuckle damage on the unit curve, per slope of [`SLOPES`](super::fatigue::SLOPES).
    pub damage: [f64; 2],
    /// Its damage-equivalent load (a range of `fz_fl`, N) at [`N_REF`](super::fatigue::N_REF).
    pub del: [f64; 2],
    /// The seat's Wk-weighted r.m.s. acceleration, m/s².
    pub a_w: f64,
    /// Largest tyre deflection of the four wheels, m.
    pub max_deflection: f64,
    /// Largest fraction of the samples in the air of the four wheels.
    pub airborne: f64,
}

impl CarMetrics {
    /// Inside the model's range ([`physics::in_range`]).
    pub fn valid(&self) -> bool {
        physics::in_range(self.max_deflection, self.airborne)
    }
}

/// One envelope on one road (realisation) at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct CarRun {
    /// The road.
    pub road: CarRoad,
    /// The seed of the ISO realisation (`None` on the block).
    pub seed: Option<u64>,
    /// Speed, m/s.
    pub speed: f64,
    /// `scp`, `rwf`, `dec` (or `dec3d` on the block).
    pub model: &'static str,
    /// What it measured.
    pub metrics: CarMetrics,
}

/// Everything of the section.
#[derive(Debug, Clone, PartialEq)]
pub struct CarStudy {
    /// Block runs (speed, model), then ISO runs (class, seed, speed, model).
    pub runs: Vec<CarRun>,
    /// Length analysed per ISO run (after the wheelbase and the lead-in), m.
    pub iso_length: f64,
    /// Length analysed per block run, m.
    pub belgian_length: f64,
    /// Spacing of the ISO roads, m.
    pub dx: f64,
    /// The seeds of each class's realisations.
    pub seeds: Vec<(IsoClass, Vec<u64>)>,
    /// Road realisations per ISO class ([`StudyConfig::realisations`]).
    pub realisations: usize,
}

/// The car run of `model` at `speed`: [`PRESET`] with the default seat,
/// the study's cam (DEC, dec3d) and integrator.
pub fn spec(cfg: &StudyConfig, model: &str, speed: f64) -> Result<VehicleSpec, Error> {
    let kind = model_kind(model)?;
    Ok(VehicleSpec {
        sim: SimulationSpec {
            envelope: Some(EnvelopeSpec {
                cam: matches!(kind, ModelKind::Dec | ModelKind::Dec3d).then_some(cfg.cam),
                ..EnvelopeSpec::new(kind)
            }),
            speed,
            integrator: match cfg.integrator {
                StudyIntegrator::Rk4 => Integrator::Rk4,
                StudyIntegrator::Implicit => Integrator::Implicit,
            },
            ..SimulationSpec::default()
        },
        seat: true,
        ..VehicleSpec::new(CarSource::Preset(PRESET.into()))
    })
}

/// The seed of realisation `s` of the class at index `i` of the study's
/// classes (each class its own realisations, also with one study seed).
fn seed(cfg: &StudyConfig, i: usize, s: u64) -> u64 {
    cfg.seed_of(i)
        .wrapping_add(3_000 + 7_919 * s + 100_003 * i as u64)
}

/// The section's ISO roads: `(class, seed)` of B and D among the study's classes.
pub fn roads(cfg: &StudyConfig) -> Vec<(IsoClass, u64)> {
    cfg.classes
        .iter()
        .enumerate()
        .filter(|(_, c)| matches!(c, IsoClass::B | IsoClass::D))
        .flat_map(|(i, &c)| (0..cfg.realisations as u64).map(move |s| (c, seed(cfg, i, s))))
        .collect()
}

/// The left and right tracks of an ISO road (the car's front track apart).
pub fn iso_tracks(
    cfg: &StudyConfig,
    class: IsoClass,
    seed: u64,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let track = spec(cfg, "dec", 1.0)?.params()?.0.body.track_front;
    let p = Iso8608Params::class(class, LENGTH.min(cfg.length), cfg.dx, seed);
    let (l, r) = generate_tracks(&p, track)?;
    Ok((l.z, r.z))
}

/// The metrics of a car run's output after its first `first` rows, at the
/// sample rate `fs` (Hz), with the static wheel loads `statics` (N).
pub fn metrics(
    out: &Output,
    statics: [f64; 4],
    first: usize,
    fs: f64,
) -> Result<CarMetrics, Error> {
    let tail = |column: &'static str| -> Result<&[f64], Error> {
        let c = out.column(column).ok_or(Error::MissingColumn { column })?;
        if c.len() < first + 2 {
            return Err(Error::Config {
                field: "length",
                reason: format!(
                    "the car's run has {} rows, the lead-in {first}: too short to analyse",
                    c.len()
                ),
            });
        }
        Ok(&c[first..])
    };
    let (mut peak, mut rms_dyn, mut airborne, mut max_deflection) = ([0.0; 4], [0.0; 4], 0.0, 0.0);
    for i in 0..4 {
        let fz = tail(FZ[i])?;
        let n = fz.len() as f64;
        peak[i] = fz.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        rms_dyn[i] = (fz.iter().map(|f| (f - statics[i]).powi(2)).sum::<f64>() / n).sqrt();
        airborne = f64::max(
            airborne,
            fz.iter().filter(|f| **f <= 0.0).count() as f64 / n,
        );
        let d = tail(DEFLECTION[i])?;
        max_deflection = d.iter().copied().fold(max_deflection, f64::max);
    }
    let (damage, del) = knuckle(tail(FZ[0])?)?;
    let a = tail("a_seat")?;
    let mut c = Comfort::new(Weighting::Wk, fs, tau(a.len(), fs)).map_err(Error::Comfort)?;
    c.push(a).map_err(Error::Comfort)?;
    let a_w = c.finish().map_err(Error::Comfort)?.summary.a_w;
    Ok(CarMetrics {
        peak,
        rms_dyn,
        damage,
        del,
        a_w,
        max_deflection,
        airborne,
    })
}

/// The running-r.m.s. time of [`Comfort`]: ISO 2631-1's 1 s, or the whole
/// record when it is shorter (the block at speed). It enters only the MTVV,
/// which the section does not report; `a_w` is the r.m.s. of the whole
/// weighted record either way.
pub fn tau(samples: usize, fs: f64) -> f64 {
    f64::min(1.0, samples as f64 / fs)
}

/// The damage (per slope of [`SLOPES`](super::fatigue::SLOPES), unit elementary curve) and the DEL
/// at [`N_REF`](super::fatigue::N_REF) of the load history `fz`.
fn knuckle(fz: &[f64]) -> Result<([f64; 2], [f64; 2]), Error> {
    super::fatigue::damage_and_del(fz)
}

/// The static wheel loads of a resolved car, N.
fn statics(car: &crate::car::CarResolved) -> [f64; 4] {
    let c = car.vehicle.corners();
    std::array::from_fn(|i| c[i].model.static_load())
}

/// One ISO run: the car behind `model` at `speed` on the tracks `(left, right)`.
pub fn iso_run(
    cfg: &StudyConfig,
    tracks: &(Vec<f64>, Vec<f64>),
    speed: f64,
    model: &str,
) -> Result<CarMetrics, Error> {
    let car = spec(cfg, model, speed)?.resolve()?;
    let out = car.run_tracks(0.0, cfg.dx, &tracks.0, &tracks.1)?;
    let first = (cfg.lead_in / cfg.dx).round() as usize;
    metrics(&out, statics(&car), first, speed / cfg.dx)
}

/// The measured Belgian block.
pub fn belgian_road() -> Result<envsim_formats::CrgRoad, Error> {
    Ok(envsim_formats::parse_crg(
        std::path::Path::new(belgian::ROAD_LABEL),
        belgian::ROAD_BYTES,
    )?)
}

/// One block run: the car behind `model` at `speed` on the block's centre line.
pub fn belgian_run(
    cfg: &StudyConfig,
    road: &envsim_formats::CrgRoad,
    speed: f64,
    model: &str,
) -> Result<CarMetrics, Error> {
    let car = spec(cfg, model, speed)?.resolve()?;
    let out = car.run_crg(road)?;
    let du = road.grid.du;
    let first = (belgian::LEAD_IN / du).round() as usize;
    metrics(&out, statics(&car), first, speed / du)
}

/// Runs the section.
pub fn compute(cfg: &StudyConfig) -> Result<CarStudy, Error> {
    let block = belgian_road()?;
    let roads = roads(cfg);
    let tracks = par::map(&roads, |&(class, seed)| iso_tracks(cfg, class, seed))?;
    // (road index or None for the block, speed, model)
    let mut cases: Vec<(Option<usize>, f64, &'static str)> = Vec::new();
    for &speed in &SPEEDS {
        cases.extend(CRG_MODELS.iter().map(|&m| (None, speed, m)));
    }
    for r in 0..roads.len() {
        for &speed in &SPEEDS {
            cases.extend(MODELS.iter().map(|&m| (Some(r), speed, m)));
        }
    }
    let runs = par::map(&cases, |&(r, speed, model)| {
        let (road, seed, metrics) = match r {
            None => (
                CarRoad::Belgian,
                None,
                belgian_run(cfg, &block, speed, model)?,
            ),
            Some(r) => (
                CarRoad::Iso(roads[r].0),
                Some(roads[r].1),
                iso_run(cfg, &tracks[r], speed, model)?,
            ),
        };
        Ok(CarRun {
            road,
            seed,
            speed,
            model,
            metrics,
        })
    })?;
    let wheelbase = {
        let b = spec(cfg, "dec", 1.0)?.params()?.0.body;
        b.a + b.b
    };
    let block_len = block.u().last().copied().unwrap_or(0.0) - block.u()[0];
    let mut seeds: Vec<(IsoClass, Vec<u64>)> = Vec::new();
    for &(c, s) in &roads {
        match seeds.iter_mut().find(|(k, _)| *k == c) {
            Some((_, v)) => v.push(s),
            None => seeds.push((c, vec![s])),
        }
    }
    Ok(CarStudy {
        runs,
        iso_length: LENGTH.min(cfg.length) - wheelbase - cfg.lead_in,
        belgian_length: block_len - wheelbase - belgian::LEAD_IN,
        dx: cfg.dx,
        seeds,
        realisations: cfg.realisations,
    })
}

/// A metric the finding compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    /// Peak `fz_fl`.
    PeakFl,
    /// R.m.s. of the dynamic `fz_fl`.
    RmsFl,
    /// Front-left knuckle damage, slope 5.
    DamageK5,
    /// Front-left knuckle damage, slope 8.
    DamageK8,
    /// Seat `a_w`.
    SeatAw,
}

impl Metric {
    /// Every metric, in the report's order.
    pub const ALL: [Metric; 5] = [
        Metric::PeakFl,
        Metric::RmsFl,
        Metric::DamageK5,
        Metric::DamageK8,
        Metric::SeatAw,
    ];

    /// Its name in tables.
    pub fn name(self) -> &'static str {
        match self {
            Metric::PeakFl => "peak fz_fl",
            Metric::RmsFl => "rms dyn fz_fl",
            Metric::DamageK5 => "FL damage k=5",
            Metric::DamageK8 => "FL damage k=8",
            Metric::SeatAw => "seat a_w",
        }
    }

    /// Its value in `m`.
    pub fn of(self, m: &CarMetrics) -> f64 {
        match self {
            Metric::PeakFl => m.peak[0],
            Metric::RmsFl => m.rms_dyn[0],
            Metric::DamageK5 => m.damage[0],
            Metric::DamageK8 => m.damage[1],
            Metric::SeatAw => m.a_w,
        }
    }
}

/// `model` against DEC on one metric, road and speed.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The road.
    pub road: CarRoad,
    /// Speed, m/s.
    pub speed: f64,
    /// The metric.
    pub metric: Metric,
    /// The envelope set against DEC.
    pub model: &'static str,
    /// Realisations of the road.
    pub n: usize,
    /// Per realisation whose runs (every envelope's) are all valid: the
    /// ratio of `model`'s metric to DEC's.
    pub ratios: Vec<f64>,
    /// Mean ratio and the half-width of its 90 % interval.
    pub ratio: (f64, f64),
    /// Seed-to-seed coefficient of variation (sd / mean) of DEC's metric
    /// over the same realisations (0 for one realisation).
    pub seed_cv: f64,
    /// Mean margin `AGREEMENT − |ratio − 1|` and its 90 % half-width.
    pub margin: (f64, f64),
    /// [`Verdict::Holds`]: within [`AGREEMENT`] of DEC; [`Verdict::Fails`]:
    /// beyond it (see [`super::verdicts`]).
    pub verdict: Verdict,
}

/// The runs of one realisation at one speed (the block is one).
fn realisations(s: &CarStudy, road: CarRoad, speed: f64) -> Vec<Vec<&CarRun>> {
    let mut out: Vec<(Option<u64>, Vec<&CarRun>)> = Vec::new();
    for r in s.runs.iter().filter(|r| r.road == road && r.speed == speed) {
        match out.iter_mut().find(|(k, _)| *k == r.seed) {
            Some((_, v)) => v.push(r),
            None => out.push((r.seed, vec![r])),
        }
    }
    out.into_iter().map(|(_, v)| v).collect()
}

/// `model` against DEC on `metric`, `road` and `speed`: only realisations
/// whose runs are all valid count (see the module docs).
pub fn compare(
    s: &CarStudy,
    road: CarRoad,
    speed: f64,
    metric: Metric,
    model: &'static str,
) -> Comparison {
    let all = realisations(s, road, speed);
    let mut ratios = Vec::new();
    let mut dec = Vec::new();
    for runs in all.iter().filter(|v| v.iter().all(|r| r.metrics.valid())) {
        let find = |m: &str| {
            runs.iter()
                .find(|r| r.model == m)
                .map(|r| metric.of(&r.metrics))
        };
        if let (Some(a), Some(d)) = (find(model), find("dec")) {
            ratios.push(a / d);
            dec.push(d);
        }
    }
    let margins: Vec<f64> = ratios.iter().map(|r| AGREEMENT - (r - 1.0).abs()).collect();
    let (mean, hw, verdict) = judge(&margins);
    let (m, sd) = mean_sd(&dec);
    Comparison {
        road,
        speed,
        metric,
        model,
        n: all.len(),
        ratio: interval(&ratios),
        seed_cv: if dec.len() > 1 { sd / m } else { 0.0 },
        ratios,
        margin: (mean, hw),
        verdict,
    }
}

/// Mean and sample standard deviation (0 for fewer than two values).
pub fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    if v.len() < 2 {
        return (mean, 0.0);
    }
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

#[cfg(test)]
#[path = "car_tests.rs"]
mod tests;
