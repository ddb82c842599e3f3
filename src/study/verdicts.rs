//! The verdicts of the seed's findings, defined once.
//!
//! Each finding is a *margin* of one realisation's three runs (SCP, RWF,
//! DEC): a number that is positive where the finding holds on that road and
//! negative where it fails, built on one threshold per criterion
//! ([`AGREEMENT`], [`DOMINANCE`], [`MODE_TOLERANCE`]). A (class, speed)
//! cell of the ensemble ([`super::ensemble`]) gets a verdict only when at
//! least [`MIN_VALID`] of its realisations stayed in the model's range
//! ([`super::physics::in_range`]); the verdict is then read off the 90 %
//! interval of the mean margin over those valid realisations (Student's t):
//! it **holds** where the whole interval is above zero, **fails** where it is
//! below, and is **not resolved** where the interval contains zero.
//! Invalid runs never enter a mean.

use envsim_road::IsoClass;

use super::ensemble::{Ensemble, SeedRun, cells};
use super::metrics::ForceMetrics;
use super::physics::SWEEP_SPEEDS;

/// "Agree": two band RMS values within this fraction of each other
/// (findings 3 and 5, and the speed sweep's DEC–RWF comparison).
pub const AGREEMENT: f64 = 0.10;
/// "Significantly higher": at least this factor (finding 4).
pub const DOMINANCE: f64 = 1.25;
/// "The tyre mode shows": every spectrum's peak within this fraction of the
/// vehicle's own belt mode (finding 6).
pub const MODE_TOLERANCE: f64 = 0.15;
/// Fewest valid realisations of a cell for a verdict.
pub const MIN_VALID: usize = 6;
/// Two-sided confidence of the interval of a mean margin.
pub const CONFIDENCE: f64 = 0.90;

/// The findings judged over the ensemble, in the report's order.
pub const FINDINGS: [usize; 6] = [1, 2, 3, 4, 5, 6];

/// What each finding's margin measures, for the report.
pub fn criterion(finding: usize) -> String {
    let pct = |v: f64| format!("{:.0} %", 100.0 * v);
    match finding {
        1 => "min(SCP/RWF, SCP/DEC) − 1 of the largest |fz − F_static| (> 0: SCP's is the largest)"
            .into(),
        2 => "min(RWF/DEC, SCP/RWF) − 1 of the dynamic RMS force (> 0: DEC < RWF < SCP)".into(),
        3 => format!(
            "{} − (largest/smallest − 1) of the three 0–10 Hz band RMS (> 0: within {})",
            pct(AGREEMENT),
            pct(AGREEMENT)
        ),
        4 => format!(
            "smallest of SCP/RWF and SCP/DEC over the 19–60 and 60–100 Hz bands, minus {DOMINANCE} (> 0: SCP at least {DOMINANCE}× both)"
        ),
        5 => format!(
            "on B and D {a} − |DEC/RWF − 1| of the 60–100 Hz band RMS (> 0: within {a}); on F |DEC/RWF − 1| − {a} (> 0: beyond {a})",
            a = pct(AGREEMENT)
        ),
        _ => format!(
            "{} − largest |f_peak/f_belt − 1| of the three spectra's tyre-mode peaks (> 0: all within {} of the vehicle's belt mode)",
            pct(MODE_TOLERANCE),
            pct(MODE_TOLERANCE)
        ),
    }
}

/// The margin of `finding` on one realisation (`belt`: the vehicle's belt
/// mode, Hz, for finding 6).
pub fn margin(
    finding: usize,
    class: IsoClass,
    scp: &ForceMetrics,
    rwf: &ForceMetrics,
    dec: &ForceMetrics,
    belt: f64,
) -> f64 {
    match finding {
        1 => (scp.peak_dyn / rwf.peak_dyn).min(scp.peak_dyn / dec.peak_dyn) - 1.0,
        2 => (rwf.rms_dyn / dec.rms_dyn).min(scp.rms_dyn / rwf.rms_dyn) - 1.0,
        3 => {
            let b = [scp.band_rms[0], rwf.band_rms[0], dec.band_rms[0]];
            let hi = b.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let lo = b.iter().copied().fold(f64::INFINITY, f64::min);
            AGREEMENT - (hi / lo - 1.0)
        }
        4 => {
            let mut m = f64::INFINITY;
            for i in 2..4 {
                m = m.min(scp.band_rms[i] / rwf.band_rms[i]);
                m = m.min(scp.band_rms[i] / dec.band_rms[i]);
            }
            m - DOMINANCE
        }
        5 => {
            let d = (dec.band_rms[3] / rwf.band_rms[3] - 1.0).abs();
            match class {
                IsoClass::F => d - AGREEMENT,
                _ => AGREEMENT - d,
            }
        }
        _ => {
            let worst = [scp, rwf, dec]
                .iter()
                .map(|m| (m.mode_freq / belt - 1.0).abs())
                .fold(0.0, f64::max);
            MODE_TOLERANCE - worst
        }
    }
}

/// One-sided 95 % quantile of Student's t with `df` degrees of freedom (the
/// half-width factor of a two-sided 90 % interval); the normal 1.645 past 30.
pub fn t95(df: usize) -> f64 {
    const T: [f64; 30] = [
        6.314, 2.920, 2.353, 2.132, 2.015, 1.943, 1.895, 1.860, 1.833, 1.812, 1.796, 1.782, 1.771,
        1.761, 1.753, 1.746, 1.740, 1.734, 1.729, 1.725, 1.721, 1.717, 1.714, 1.711, 1.708, 1.706,
        1.703, 1.701, 1.699, 1.697,
    ];
    match df {
        0 => f64::INFINITY,
        1..=30 => T[df - 1],
        _ => 1.645,
    }
}

/// Mean of `xs` and the half-width of its 90 % interval.
pub fn interval(xs: &[f64]) -> (f64, f64) {
    let n = xs.len();
    if n == 0 {
        return (f64::NAN, f64::INFINITY);
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return (mean, f64::INFINITY);
    }
    let var = xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64;
    (mean, t95(n - 1) * (var / n as f64).sqrt())
}

/// The verdict of one finding in one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The whole interval is above zero.
    Holds,
    /// The whole interval is below zero.
    Fails,
    /// The interval contains zero: the realisations do not decide.
    Unresolved,
    /// Fewer than [`MIN_VALID`] realisations stayed in the model's range.
    NoVerdict,
}

impl Verdict {
    /// The word in tables.
    pub fn word(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "fails",
            Verdict::Unresolved => "not resolved",
            Verdict::NoVerdict => "no verdict",
        }
    }
}

/// One finding in one (class, speed) cell of the ensemble.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// The finding (1–6).
    pub finding: usize,
    /// The road class.
    pub class: IsoClass,
    /// Speed, m/s.
    pub speed: f64,
    /// Realisations in the cell.
    pub n: usize,
    /// Of those, the ones in the model's range (all three runs).
    pub n_valid: usize,
    /// Mean margin over the valid realisations.
    pub mean: f64,
    /// Half-width of its 90 % interval.
    pub half_width: f64,
    /// The verdict.
    pub verdict: Verdict,
}

/// The margins of `finding` over the valid realisations of one cell, and
/// the number of realisations.
fn margins(cell: &[[&SeedRun; 3]], finding: usize, belt: f64) -> (Vec<f64>, usize) {
    let xs = cell
        .iter()
        .filter(|r| r.iter().all(|x| x.valid()))
        .map(|[s, r, d]| margin(finding, s.class, &s.metrics, &r.metrics, &d.metrics, belt))
        .collect();
    (xs, cell.len())
}

/// The verdict of margins `xs` (valid realisations) out of `n`.
pub(crate) fn judge(xs: &[f64]) -> (f64, f64, Verdict) {
    let (mean, hw) = interval(xs);
    let v = if xs.len() < MIN_VALID {
        Verdict::NoVerdict
    } else if mean - hw > 0.0 {
        Verdict::Holds
    } else if mean + hw < 0.0 {
        Verdict::Fails
    } else {
        Verdict::Unresolved
    };
    (mean, hw, v)
}

/// Every finding in every (class, speed) cell, finding by finding, classes
/// in road order, speeds in sweep order.
pub fn cells_of(e: &Ensemble, classes: &[IsoClass], belt: f64) -> Vec<Cell> {
    let mut out = Vec::new();
    for &finding in &FINDINGS {
        for &class in classes {
            for &speed in &SWEEP_SPEEDS {
                let cell = cells(e.runs.iter(), class, speed);
                if cell.is_empty() {
                    continue;
                }
                let (xs, n) = margins(&cell, finding, belt);
                let (mean, half_width, verdict) = judge(&xs);
                out.push(Cell {
                    finding,
                    class,
                    speed,
                    n,
                    n_valid: xs.len(),
                    mean,
                    half_width,
                    verdict,
                });
            }
        }
    }
    out
}

/// How the cells of one finding came out: (holds, fails, not resolved, no
/// verdict), each as the cells' labels `B 10`, ...
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Summary {
    /// Cells where the finding holds.
    pub holds: Vec<(IsoClass, f64)>,
    /// Cells where it fails.
    pub fails: Vec<(IsoClass, f64)>,
    /// Cells the realisations do not decide.
    pub unresolved: Vec<(IsoClass, f64)>,
    /// Cells outside the model's range.
    pub no_verdict: Vec<(IsoClass, f64)>,
}

/// The summary of `finding` over `cells`.
pub fn summary(cells: &[Cell], finding: usize) -> Summary {
    let mut s = Summary::default();
    for c in cells.iter().filter(|c| c.finding == finding) {
        let at = (c.class, c.speed);
        match c.verdict {
            Verdict::Holds => s.holds.push(at),
            Verdict::Fails => s.fails.push(at),
            Verdict::Unresolved => s.unresolved.push(at),
            Verdict::NoVerdict => s.no_verdict.push(at),
        }
    }
    s
}

impl Summary {
    /// The report's bold headline: holds / does not hold / holds in part /
    /// not resolved / no verdict, over the valid cells only.
    pub fn headline(&self) -> &'static str {
        let (h, f, u) = (
            !self.holds.is_empty(),
            !self.fails.is_empty(),
            !self.unresolved.is_empty(),
        );
        match (h, f, u) {
            (true, false, false) => "**Holds** wherever the model is valid.",
            (false, true, false) => "**Does not hold** wherever the model is valid.",
            (false, false, true) => "**Not resolved**: the realisations do not decide it.",
            (false, false, false) => "**No verdict**: no cell stayed in the model's range.",
            (true, _, _) => "**Holds only in part.**",
            (false, true, true) => "**Does not hold** where the realisations decide.",
        }
    }

    /// One sentence: where it holds, fails, is not resolved, has no verdict.
    pub fn sentence(&self, realisations: usize) -> String {
        let mut parts = Vec::new();
        let list = |v: &[(IsoClass, f64)]| places(v);
        if !self.holds.is_empty() {
            parts.push(format!("holds on {}", list(&self.holds)));
        }
        if !self.fails.is_empty() {
            parts.push(format!("fails on {}", list(&self.fails)));
        }
        if !self.unresolved.is_empty() {
            parts.push(format!(
                "is not resolved on {} (the 90 % interval contains the criterion)",
                list(&self.unresolved)
            ));
        }
        if !self.no_verdict.is_empty() {
            parts.push(format!(
                "has no verdict on {} (fewer than {MIN_VALID} of {realisations} realisations in the model's range)",
                list(&self.no_verdict)
            ));
        }
        format!(
            "Over {realisations} independent road realisations per class and speed, the finding {}.",
            parts.join("; ")
        )
    }
}

/// Cells grouped per class: `ISO B at 10–30 m/s, ISO D at 10, 20 m/s`.
pub fn places(v: &[(IsoClass, f64)]) -> String {
    let mut classes: Vec<IsoClass> = Vec::new();
    for (c, _) in v {
        if !classes.contains(c) {
            classes.push(*c);
        }
    }
    classes
        .iter()
        .map(|c| {
            let speeds: Vec<f64> = v.iter().filter(|x| x.0 == *c).map(|x| x.1).collect();
            format!("ISO {} at {}", c.letter(), ranges(&speeds))
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Speeds of the sweep grouped into runs of neighbours: `10-20, 30 m/s`.
pub fn ranges(speeds: &[f64]) -> String {
    let idx: Vec<usize> = speeds
        .iter()
        .filter_map(|v| SWEEP_SPEEDS.iter().position(|s| s == v))
        .collect();
    let mut groups: Vec<(usize, usize)> = Vec::new();
    for i in idx {
        match groups.last_mut() {
            Some(g) if g.1 + 1 == i => g.1 = i,
            _ => groups.push((i, i)),
        }
    }
    let text: Vec<String> = groups
        .iter()
        .map(|&(a, b)| {
            if a == b {
                format!("{:.0}", SWEEP_SPEEDS[a])
            } else {
                format!("{:.0}-{:.0}", SWEEP_SPEEDS[a], SWEEP_SPEEDS[b])
            }
        })
        .collect();
    format!("{} m/s", text.join(", "))
}

/// The convergence of one finding on one class at the study's speed: the
/// mean margin over the realisations valid on both grids, on the study's
/// grid and on the halved one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// The finding.
    pub finding: usize,
    /// The class.
    pub class: IsoClass,
    /// Realisations valid on both grids.
    pub n_valid: usize,
    /// Mean margin on the study's grid and time step.
    pub coarse: f64,
    /// Mean margin with both halved.
    pub fine: f64,
    /// Half-width of the 90 % interval on the study's grid (the statistical
    /// precision the margin is stated with).
    pub half_width: f64,
}

impl Convergence {
    /// Whether halving the grid moved the mean margin by less than its
    /// statistical precision (the half-width of its interval).
    pub fn converged(&self) -> bool {
        (self.fine - self.coarse).abs() < self.half_width
    }
}

/// Every finding's convergence on every class.
pub fn convergence(e: &Ensemble, classes: &[IsoClass], belt: f64) -> Vec<Convergence> {
    let mut out = Vec::new();
    let grid = |refinement: u32, class: IsoClass| {
        let runs = e
            .convergence
            .iter()
            .filter(|c| c.refinement == refinement)
            .map(|c| &c.run);
        let speed = e.convergence.first().map_or(f64::NAN, |c| c.run.speed);
        cells(runs, class, speed)
    };
    for &finding in &FINDINGS {
        for &class in classes {
            let (a, b) = (grid(1, class), grid(2, class));
            let both: Vec<(&[&SeedRun; 3], &[&SeedRun; 3])> = a
                .iter()
                .filter_map(|x| {
                    b.iter()
                        .find(|y| y[0].realisation == x[0].realisation)
                        .map(|y| (x, y))
                })
                .filter(|(x, y)| x.iter().chain(y.iter()).all(|r| r.valid()))
                .collect();
            let m = |r: &[&SeedRun; 3]| {
                margin(
                    finding,
                    class,
                    &r[0].metrics,
                    &r[1].metrics,
                    &r[2].metrics,
                    belt,
                )
            };
            let coarse: Vec<f64> = both.iter().map(|(x, _)| m(x)).collect();
            let fine: Vec<f64> = both.iter().map(|(_, y)| m(y)).collect();
            let (mc, hw) = interval(&coarse);
            let (mf, _) = interval(&fine);
            out.push(Convergence {
                finding,
                class,
                n_valid: both.len(),
                coarse: mc,
                fine: mf,
                half_width: hw,
            });
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn neighbouring_speeds_group_into_ranges() {
        assert_eq!(ranges(&[10.0, 15.0, 20.0, 30.0]), "10-20, 30 m/s");
        assert_eq!(ranges(&[25.0]), "25 m/s");
    }

    /// Student's t density with `df` degrees of freedom (Γ of halves exact).
    fn t_pdf(x: f64, df: usize) -> f64 {
        // Γ(a) for a a positive multiple of 1/2.
        fn gamma_half(twice: usize) -> f64 {
            let mut g = if twice.is_multiple_of(2) {
                1.0
            } else {
                std::f64::consts::PI.sqrt()
            };
            let mut a = if twice.is_multiple_of(2) { 1.0 } else { 0.5 };
            while (2.0 * a) < twice as f64 - 0.5 {
                g *= a;
                a += 1.0;
            }
            g
        }
        let v = df as f64;
        gamma_half(df + 1) / ((v * std::f64::consts::PI).sqrt() * gamma_half(df))
            * (1.0 + x * x / v).powf(-(v + 1.0) / 2.0)
    }

    #[test]
    fn t_quantiles_match_the_integrated_density() {
        // P(T <= t95(df)) = 0.95: Simpson over [0, t] of the density, + 0.5.
        for df in 1..=30 {
            let t = t95(df);
            let n = 20_000;
            let h = t / n as f64;
            let mut s = t_pdf(0.0, df) + t_pdf(t, df);
            for i in 1..n {
                let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                s += w * t_pdf(i as f64 * h, df);
            }
            let p = 0.5 + s * h / 3.0;
            // the table has 4 significant digits: the probability to ~1e-4
            assert!((p - 0.95).abs() < 2e-4, "df {df}: P = {p}");
        }
    }

    #[test]
    fn a_verdict_needs_the_whole_interval_on_one_side() {
        let tight = [0.10, 0.11, 0.09, 0.10, 0.12, 0.08];
        assert_eq!(judge(&tight).2, Verdict::Holds);
        let neg: Vec<f64> = tight.iter().map(|x| -x).collect();
        assert_eq!(judge(&neg).2, Verdict::Fails);
        let straddle = [0.10, -0.11, 0.09, -0.10, 0.12, -0.08];
        assert_eq!(judge(&straddle).2, Verdict::Unresolved);
        assert_eq!(judge(&tight[..MIN_VALID - 1]).2, Verdict::NoVerdict);
        // the half-width is t95(n-1)·s/√n
        let (m, hw) = interval(&[1.0, 3.0]);
        assert_eq!(m, 2.0);
        assert!((hw - 6.314 * (2.0f64).sqrt() / (2.0f64).sqrt()).abs() < 1e-12);
    }
}
