//! The study's fatigue section: the rainflow damage and damage-equivalent
//! load of the axle force `f_axle` for each ISO road, speed and envelope,
//! over several road seeds, so that a difference between envelopes can be
//! set against the run-to-run spread of the road itself.
//!
//! The counting is `envsim::fatigue`'s: four-point rainflow, no hysteresis,
//! no classes, the residue as half cycles. The damage is on an elementary
//! Basquin curve (one slope `k` throughout), so its ratio between two
//! envelopes does not depend on `S_D` or `N_D`: `D ∝ Σ n S_aᵏ`.

use envsim_fatigue::{
    DamageModel, DelSum, Knee, MeanCorrection, Options, SnCurve, damage, damage_equivalent_load,
    load_spectrum, rainflow, signal_damage,
};
use envsim_ringmodel::SimOptions;
use envsim_road::{Iso8608Params, IsoClass, iso8608};

use super::config::StudyConfig;
use super::engine::MODELS;
use super::{Error, par, physics};

/// Speeds of the fatigue runs, m/s.
pub const SPEEDS: [f64; 3] = [10.0, 20.0, 30.0];
/// Length of each fatigue road, m (at most the study's road length).
pub const LENGTH: f64 = 100.0;
/// The S–N slopes: 5 (welded steel) and 8 (forged parts).
pub const SLOPES: [f64; 2] = [5.0, 8.0];
/// Reference cycles of the damage-equivalent load.
pub const N_REF: f64 = 1e6;
/// The speed whose load spectra are drawn, m/s.
pub const FIGURE_SPEED: f64 = 20.0;

/// One envelope on one road realisation at one speed.
#[derive(Debug, Clone, PartialEq)]
pub struct FatigueRun {
    /// The road's class.
    pub class: IsoClass,
    /// Index of the realisation, `0 .. realisations`.
    pub seed_index: u64,
    /// Speed, m/s.
    pub speed: f64,
    /// `scp`, `rwf` or `dec`.
    pub model: &'static str,
    /// Damage `Σ n (S_a/1 N)^k` on the unit curve, for each of [`SLOPES`].
    pub damage: [f64; 2],
    /// Damage-equivalent load (a range of `f_axle`, N) for `m = k` and [`N_REF`].
    pub del: [f64; 2],
    /// Whether the run stayed in the model's range (the criteria of the
    /// speed sweep: deflection and time in the air).
    pub valid: bool,
    /// The load spectrum (range, cycles at least), kept for the first
    /// realisation at [`FIGURE_SPEED`].
    pub spectrum: Option<Vec<(f64, f64)>>,
}

/// Everything of the fatigue section.
#[derive(Debug, Clone, PartialEq)]
pub struct Fatigue {
    /// Every run: class, realisation, speed, model (in that nesting).
    pub runs: Vec<FatigueRun>,
    /// Road length of each run, m (after the lead-in: `length - lead_in`).
    pub length: f64,
    /// The seeds of each class's realisations.
    pub seeds: Vec<(IsoClass, Vec<u64>)>,
    /// Road realisations per class ([`StudyConfig::realisations`]), each a
    /// different road of the same class.
    pub realisations: usize,
}

/// The seed of realisation `s` of the class at index `i`.
fn seed(cfg: &StudyConfig, i: usize, s: u64) -> u64 {
    cfg.seed_of(i).wrapping_add(1_000 + 7_919 * s)
}

/// The section's S–N curves, one per [`SLOPES`]: elementary, `S_D = 1`,
/// `N_D = 1`, no mean-stress correction, so that `D = Σ n S_aᵏ`.
pub fn unit_curves() -> [DamageModel; 2] {
    SLOPES.map(|k| DamageModel {
        curve: SnCurve::new(k, 1.0, 1.0, Knee::Elementary).expect("constant slopes are valid"),
        mean_correction: MeanCorrection::None,
    })
}

/// The damage on [`unit_curves`] and the DEL at [`N_REF`] of `x`, for each
/// of [`SLOPES`] (one pass per slope, no cycle list): the one counting of the
/// study's fatigue numbers (ISO rows, measured roads, the car's knuckle).
pub(crate) fn damage_and_del(x: &[f64]) -> Result<([f64; 2], [f64; 2]), Error> {
    let curves = unit_curves();
    let opts = Options::default();
    let (mut damage, mut del) = ([0.0; 2], [0.0; 2]);
    for (j, &k) in SLOPES.iter().enumerate() {
        let s = signal_damage(x, &opts, Some(&curves[j]), Some(DelSum::new(k, N_REF)?))?;
        damage[j] = s.damage;
        del[j] = s.del.unwrap_or(0.0);
    }
    Ok((damage, del))
}

/// Runs the fatigue section.
pub fn compute(cfg: &StudyConfig, f_static: f64) -> Result<Fatigue, Error> {
    let length = LENGTH.min(cfg.length);
    let first = (cfg.lead_in / cfg.dx).round() as usize;
    let roads: Vec<(usize, IsoClass, u64)> = cfg
        .classes
        .iter()
        .enumerate()
        .flat_map(|(i, &c)| (0..cfg.realisations as u64).map(move |s| (i, c, s)))
        .collect();
    let effective = par::map(&roads, |&(i, class, s)| {
        let z = iso8608::generate(&Iso8608Params::class(
            class,
            length,
            cfg.dx,
            seed(cfg, i, s),
        ))?
        .z;
        let mut out = Vec::with_capacity(MODELS.len());
        for name in MODELS {
            let kind = super::engine::model_kind(name)?;
            let env = StudyConfig::envelope_spec(kind, cfg.cam, f_static).resolve(cfg.dx)?;
            out.push(env.apply(&z)?);
        }
        Ok(out)
    })?;
    let mut cases = Vec::new();
    for (r, &(_, class, s)) in roads.iter().enumerate() {
        for &speed in &SPEEDS {
            for (m, &model) in MODELS.iter().enumerate() {
                cases.push((r, class, s, speed, m, model));
            }
        }
    }
    let curves = unit_curves();
    let runs = par::map(&cases, |&(r, class, s, speed, m, model)| {
        let eff = &effective[r][m];
        let opts = SimOptions::new(cfg.dx, speed).with_integrator(physics::integrator(cfg));
        let (mut axle, mut max_defl, mut off, mut n) = (Vec::new(), 0.0f64, 0usize, 0usize);
        let mut i = 0;
        physics::drive_with(&cfg.vehicle, &eff.w, &eff.beta, &opts, |row, d| {
            if i >= first {
                axle.push(row.f_axle);
                max_defl = max_defl.max(d);
                off += usize::from(row.fz <= 0.0);
                n += 1;
            }
            i += 1;
        })?;
        let cycles = rainflow(&axle, &Options::default())?;
        let mut dmg = [0.0; 2];
        let mut del = [0.0; 2];
        for j in 0..2 {
            dmg[j] = damage(&cycles, &curves[j])?;
            del[j] = damage_equivalent_load(&cycles, SLOPES[j], N_REF)?;
        }
        let airborne = off as f64 / n.max(1) as f64;
        Ok(FatigueRun {
            class,
            seed_index: s,
            speed,
            model,
            damage: dmg,
            del,
            valid: physics::in_range(max_defl, airborne),
            spectrum: (s == 0 && speed == FIGURE_SPEED).then(|| load_spectrum(&cycles)),
        })
    })?;
    let seeds = cfg
        .classes
        .iter()
        .enumerate()
        .map(|(i, &c)| {
            let n = cfg.realisations as u64;
            (c, (0..n).map(|s| seed(cfg, i, s)).collect())
        })
        .collect();
    Ok(Fatigue {
        runs,
        length: length - cfg.lead_in,
        seeds,
        realisations: cfg.realisations,
    })
}

/// The median and the 5–95 % interval of `v` (linear interpolation between
/// the sorted values, as numpy's default `percentile`).
pub fn spread(v: &[f64]) -> (f64, f64, f64) {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let q = |p: f64| {
        let h = p * (s.len() - 1) as f64;
        let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
        s[lo] + (h - lo as f64) * (s[hi] - s[lo])
    };
    (q(0.5), q(0.05), q(0.95))
}

#[cfg(test)]
mod tests {
    use super::spread;

    #[test]
    fn spread_is_numpys_percentile() {
        // numpy.percentile([1..8], [50, 5, 95]) = 4.5, 1.35, 7.65
        let v: Vec<f64> = (1..=8).map(f64::from).collect();
        let (m, lo, hi) = spread(&v);
        assert_eq!(m, 4.5);
        assert!((lo - 1.35).abs() < 1e-12 && (hi - 7.65).abs() < 1e-12);
    }
}
