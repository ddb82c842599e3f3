//! The study's "Ride comfort" section: what the occupant of the quarter car
//! feels (ISO 2631-1) on ISO 8608 B and D roads at 10, 20 and 30 m/s behind
//! each envelope, with the run-to-run spread over [`StudyConfig::realisations`] road seeds
//! (seeds `1 ..= realisations`).
//!
//! Each run is the study's chain (road → envelope → the vehicle), the body's
//! acceleration `a_<first mass>` (the quarter car's `a_body`) weighted by Wk
//! and reduced to `a_w`, VDV and the Annex C band after the lead-in. A run is
//! valid by the criteria of the speed sweep ([`super::physics::SweepRow::valid`]: deflection
//! below the rim, at most 5 % of the time in the air); only valid runs enter
//! the statistics and the findings.

use envsim_comfort::{Comfort, Weighting, comfort_reaction};
use envsim_ringmodel::{Model as RingModel, RoadSample, SimOptions, Simulator};
use envsim_road::IsoClass;
use envsim_road::iso8608::{Iso8608Params, generate};

use super::config::StudyConfig;
use super::engine::{MODELS, model_kind};
use super::physics::{AVAILABLE_DEFLECTION, MAX_AIRBORNE, drive, integrator};
use super::table::{Cell, Table};
use super::{Error, par};

/// Speeds of the section, m/s.
pub const SPEEDS: [f64; 3] = [10.0, 20.0, 30.0];
/// Longest road of the section, m (shorter if the study's roads are, but
/// never below the lead-in plus 2 s at 30 m/s).
pub const MAX_LENGTH: f64 = 120.0;
/// The Finding 3 criterion of the force bands, applied to `a_w`: the three
/// envelopes within 10 % of each other.
pub const F3_TOLERANCE_PCT: f64 = 10.0;

/// One run: one model on one road at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct ComfortRun {
    /// Road class.
    pub class: IsoClass,
    /// Road seed.
    pub seed: u64,
    /// Speed, m/s.
    pub speed: f64,
    /// `scp`, `rwf` or `dec`.
    pub model: &'static str,
    /// Wk-weighted r.m.s. of the body acceleration, m/s².
    pub a_w: f64,
    /// Vibration dose value, m/s^1.75.
    pub vdv: f64,
    /// In the model's range (see the module).
    pub valid: bool,
}

/// The section's runs.
#[derive(Debug, Clone, PartialEq)]
pub struct RideComfort {
    /// Every run, by class, seed, speed, model.
    pub runs: Vec<ComfortRun>,
    /// Road length, m.
    pub length: f64,
    /// The body's column name.
    pub body: String,
    /// Road seeds per class ([`StudyConfig::realisations`]): seeds
    /// `1 ..= realisations`.
    pub realisations: usize,
}

/// Runs the section (B and D among the study's classes).
pub fn compute(cfg: &StudyConfig, f_static: f64) -> Result<RideComfort, Error> {
    // At least 2 s after the lead-in at the fastest speed (two integration times).
    let length = cfg
        .length
        .min(MAX_LENGTH)
        .max(cfg.lead_in + 2.0 * SPEEDS[SPEEDS.len() - 1]);
    let mut cases = Vec::new();
    for class in cfg
        .classes
        .iter()
        .copied()
        .filter(|c| matches!(c, IsoClass::B | IsoClass::D))
    {
        for seed in 1..=cfg.realisations as u64 {
            for model in MODELS {
                cases.push((class, seed, model));
            }
        }
    }
    let first = (cfg.lead_in / cfg.dx).round() as usize;
    let per_road = par::map(&cases, |&(class, seed, model)| {
        let z = generate(&Iso8608Params::class(class, length, cfg.dx, seed))?.z;
        let env =
            StudyConfig::envelope_spec(model_kind(model)?, cfg.cam, f_static).resolve(cfg.dx)?;
        let eff = env.apply(&z)?;
        let mut out = Vec::new();
        for speed in SPEEDS {
            let opts = SimOptions::new(cfg.dx, speed).with_integrator(integrator(cfg));
            let (fz, defl) = drive(&cfg.vehicle, &eff.w, &eff.beta, &opts)?;
            let tail = &fz[first..];
            let airborne = tail.iter().filter(|f| **f <= 0.0).count() as f64 / tail.len() as f64;
            let max_defl = defl[first..].iter().copied().fold(0.0, f64::max);
            // The body: the first mass's acceleration, on a second pass.
            let mut sim = Simulator::new(RingModel::new(&cfg.vehicle)?, &opts)?;
            let mut a = Vec::with_capacity(eff.w.len());
            for (&w, &beta) in eff.w.iter().zip(&eff.beta) {
                a.push(sim.push(RoadSample { w, beta })?.a[0]);
            }
            let fs = speed / cfg.dx;
            let mut c = Comfort::new(Weighting::Wk, fs, 1.0).map_err(Error::Comfort)?;
            c.push(&a[first..]).map_err(Error::Comfort)?;
            let r = c.finish().map_err(Error::Comfort)?;
            out.push(ComfortRun {
                class,
                seed,
                speed,
                model,
                a_w: r.summary.a_w,
                vdv: r.summary.vdv,
                valid: max_defl < AVAILABLE_DEFLECTION && airborne <= MAX_AIRBORNE,
            });
        }
        Ok(out)
    })?;
    let body = format!(
        "a_{}",
        cfg.vehicle
            .masses
            .first()
            .map_or("body", |m| m.name.as_str())
    );
    Ok(RideComfort {
        runs: per_road.into_iter().flatten().collect(),
        length,
        body,
        realisations: cfg.realisations,
    })
}

/// The `q` quantile (0..1, linear interpolation) of sorted `v`.
fn quantile(v: &[f64], q: f64) -> f64 {
    let p = q * (v.len() - 1) as f64;
    let (i, f) = (p.floor() as usize, p.fract());
    if i + 1 < v.len() {
        v[i] * (1.0 - f) + v[i + 1] * f
    } else {
        v[i]
    }
}

/// Median and 90 % interval (5 %, 95 % quantiles) of `v`; `None` if empty.
fn spread(mut v: Vec<f64>) -> Option<(f64, f64, f64)> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some((quantile(&v, 0.5), quantile(&v, 0.05), quantile(&v, 0.95)))
}

/// The groups `(class, speed)` in order.
fn groups(rc: &RideComfort) -> Vec<(IsoClass, f64)> {
    let mut g: Vec<(IsoClass, f64)> = Vec::new();
    for r in &rc.runs {
        if !g.contains(&(r.class, r.speed)) {
            g.push((r.class, r.speed));
        }
    }
    g
}

/// Per seed where all three runs are valid: the spread `(max − min)/min` of
/// their `a_w`, %.
fn model_spread(rc: &RideComfort, class: IsoClass, speed: f64) -> Vec<f64> {
    (1..=rc.realisations as u64)
        .filter_map(|seed| {
            let runs: Vec<&ComfortRun> = rc
                .runs
                .iter()
                .filter(|r| r.class == class && r.speed == speed && r.seed == seed)
                .collect();
            if runs.len() != MODELS.len() || !runs.iter().all(|r| r.valid) {
                return None;
            }
            let hi = runs.iter().map(|r| r.a_w).fold(f64::NEG_INFINITY, f64::max);
            let lo = runs.iter().map(|r| r.a_w).fold(f64::INFINITY, f64::min);
            Some(100.0 * (hi - lo) / lo)
        })
        .collect()
}

/// `ride_comfort.csv`: per class, speed and model, over the valid seeds.
pub fn table(rc: &RideComfort) -> Table {
    let mut t = Table::new(
        "ride_comfort",
        &[
            "class",
            "speed_m_s",
            "model",
            "valid_runs",
            "a_w_median_m_s2",
            "a_w_p05_m_s2",
            "a_w_p95_m_s2",
            "vdv_median_m_s175",
            "comfort",
        ],
    );
    for (class, speed) in groups(rc) {
        for model in MODELS {
            let runs: Vec<&ComfortRun> = rc
                .runs
                .iter()
                .filter(|r| r.class == class && r.speed == speed && r.model == model && r.valid)
                .collect();
            let a = spread(runs.iter().map(|r| r.a_w).collect());
            let v = spread(runs.iter().map(|r| r.vdv).collect());
            // No valid run: "n/a", never a NaN in a table.
            let num = |x: Option<f64>| x.map_or(Cell::from("n/a"), Cell::from);
            t.push(vec![
                class.to_string().into(),
                speed.into(),
                model.into(),
                runs.len().into(),
                num(a.map(|a| a.0)),
                num(a.map(|a| a.1)),
                num(a.map(|a| a.2)),
                num(v.map(|v| v.0)),
                a.map_or("n/a".to_string(), |a| comfort_reaction(a.0))
                    .into(),
            ]);
        }
    }
    t
}

/// The report section.
pub fn markdown(rc: &RideComfort) -> String {
    let mut md = String::from("\n## Ride comfort\n\n");
    if rc.runs.is_empty() {
        md.push_str("No ISO B or D road in this configuration: nothing to report.\n");
        return md;
    }
    md.push_str(&format!(
        "What the occupant feels, as ISO 2631-1 measures it: the body acceleration `{}` of the vehicle, \
         weighted by Wk (ISO 8041-1, digital realisation within 0.5 % / 1° to fs/10), on ISO B and D roads of \
         {} m (the lead-in excluded) behind each envelope, {} per class. Median and 90 % interval \
         (5 % to 95 % over the seeds) of the valid runs only (deflection below the rim, at most 5 % of the \
         time in the air); the Annex C band of the median (`ride_comfort.csv`).\n\n",
        rc.body, rc.length, crate::study::table::counted(rc.realisations, "road seed")
    ));
    md.push_str("| class | speed (m/s) | model | valid | a_w median (m/s²) | a_w 90 % interval | VDV median (m/s^1.75) | comfort |\n");
    md.push_str("|---|---|---|---|---|---|---|---|\n");
    let t = table(rc);
    for row in &t.rows {
        let c = |i: usize| match &row[i] {
            Cell::Text(s) => s.clone(),
            Cell::Num(v) => format!("{v:.3}"),
            Cell::Int(n) => format!("{n}/{}", rc.realisations),
        };
        let speed = match &row[1] {
            Cell::Num(v) => format!("{v}"),
            _ => c(1),
        };
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} to {} | {} | {} |\n",
            c(0),
            speed,
            c(2),
            c(3),
            c(4),
            c(5),
            c(6),
            c(7),
            c(8)
        ));
    }
    md.push_str(&format!(
        "\n**Finding 3 for the occupant** (\"below 10 Hz no significant difference between the envelopes\"): \
         Wk weights the body's 0.5–10 Hz most, so the finding predicts the three envelopes give the same `a_w`. \
         Measured: the spread `(max − min)/min` of the three `a_w` on the same road, per seed with all three \
         runs valid; it holds where the 95 % end of its interval is within {F3_TOLERANCE_PCT} % (the force \
         criterion of Finding 3).\n\n"
    ));
    for (class, speed) in groups(rc) {
        let s = model_spread(rc, class, speed);
        match spread(s.clone()) {
            None => md.push_str(&format!("- ISO {class}, {speed} m/s: no seed with three valid runs, no verdict.\n")),
            Some((m, lo, hi)) => md.push_str(&format!(
                "- ISO {class}, {speed} m/s: spread {m:.1} % (90 % interval {lo:.1} to {hi:.1} %, {} seeds): {}.\n",
                s.len(),
                if hi <= F3_TOLERANCE_PCT { "holds" } else { "does not hold" }
            )),
        }
    }
    md
}
