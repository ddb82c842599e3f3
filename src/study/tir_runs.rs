//! ISO F again with the tyre from a `.tir` file and its bottoming on: the
//! study's vehicle with its tyre (belt, sidewall, residual contact spring and
//! the MF vertical law with bottoming) replaced by the file's
//! ([`crate::tir::ring_params`]), driven over the ISO F road at every speed
//! of the sweep through SCP, RWF and DEC, and for each run whether the model
//! stayed in its range of validity: the largest tyre deflection against the
//! deflection available before the rim reaches the road
//! (`UNLOADED_RADIUS − RIM_RADIUS` of the file) and the time in the air
//! against [`MAX_AIRBORNE`]. Findings are read off the valid runs only.

use std::path::{Path, PathBuf};

use envsim_ringmodel::{SimOptions, TyreParams};
use envsim_road::IsoClass;

use super::config::StudyConfig;
use super::metrics::ForceMetrics;
use super::physics::{MAX_AIRBORNE, SWEEP_SPEEDS, drive_rows, integrator};
use super::runs::RoadRun;
use super::{Error, engine, par};

/// The `.tir` file of these runs when the configuration names none (shipped
/// with the sources).
pub const DEFAULT_TIR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/data/tno_205_60r15_bottoming.tir"
);

/// The text of [`DEFAULT_TIR`], built into the library (an installed binary
/// runs the study away from the checkout).
pub const DEFAULT_TIR_TEXT: &str = include_str!("../../examples/data/tno_205_60r15_bottoming.tir");

/// The `.tir` of `cfg`: its own file read from disk, or the built-in
/// [`DEFAULT_TIR_TEXT`].
pub fn read_tir_of(cfg: &StudyConfig) -> Result<envsim_formats::tir::TirFile, Error> {
    Ok(match &cfg.tir {
        Some(path) => envsim_formats::read_tir(path)?,
        None => envsim_formats::parse_tir(DEFAULT_TIR, DEFAULT_TIR_TEXT)?,
    })
}

/// One model at one speed on the ISO F road with the file's tyre.
#[derive(Debug, Clone, PartialEq)]
pub struct TirRow {
    /// Speed, m/s.
    pub speed: f64,
    /// `scp`, `rwf` or `dec`.
    pub model: &'static str,
    /// Figures of the contact force.
    pub metrics: ForceMetrics,
    /// Largest tyre deflection (rim to road), m.
    pub max_deflection: f64,
    /// Fraction of the samples in which the bottoming element adds force,
    /// by its law (`physics::bottoming_engaged`; 0 without
    /// bottoming).
    pub bottomed_fraction: f64,
    /// Deflection below the available one and time in the air at most
    /// [`MAX_AIRBORNE`].
    pub valid: bool,
}

/// The ISO F runs with the `.tir` tyre.
#[derive(Debug, Clone, PartialEq)]
pub struct TirRuns {
    /// The file, as the report names it (relative to the sources for the
    /// shipped file, else as given).
    pub file: String,
    /// The road's class (F).
    pub class: IsoClass,
    /// The vehicle driven (the study's, with the file's tyre).
    pub vehicle: TyreParams,
    /// Deflection available before the rim reaches the road,
    /// `UNLOADED_RADIUS − RIM_RADIUS`, m.
    pub available: f64,
    /// Deflection at which bottoming starts, `UNLOADED_RADIUS − RIM_RADIUS −
    /// BOTTOM_OFFST`, m (`None`: the file defines no bottoming).
    pub bottom_onset: Option<f64>,
    /// `BOTTOM_STIFF`, N/m (0 without bottoming).
    pub bottom_stiff: f64,
    /// Every speed × model.
    pub rows: Vec<TirRow>,
}

/// The path of the `.tir` of `cfg` (its own, or [`DEFAULT_TIR`]).
pub fn tir_path(cfg: &StudyConfig) -> PathBuf {
    cfg.tir
        .clone()
        .unwrap_or_else(|| PathBuf::from(DEFAULT_TIR))
}

/// `vehicle` with its tyre replaced by the one of the `.tir` file `tir`:
/// the lowest mass (the belt) with the link above it (the sidewall), the
/// contact spring and damper and the vertical law.
pub fn with_tir_tyre(
    vehicle: &TyreParams,
    tir: &envsim_formats::tir::TirFile,
) -> Result<TyreParams, Error> {
    let mapping = crate::tir::ring_params(tir)?;
    let tyre = mapping.params.ok_or_else(|| Error::Config {
        field: "tir",
        reason: mapping.notes.join("; "),
    })?;
    let mut v = vehicle.clone();
    if let (Some(belt), Some(mine)) = (tyre.masses.last(), v.masses.last_mut()) {
        *mine = belt.clone();
    }
    v.contact = tyre.contact.clone();
    v.vertical = tyre.vertical.clone();
    v.name = format!("{} with the tyre of {}", vehicle.name, tyre.name);
    v.validate()?;
    Ok(v)
}

/// Runs ISO F (if it is one of the study's classes) with the `.tir` tyre at
/// every speed of the sweep; `None` without an ISO F road.
pub fn compute(
    cfg: &StudyConfig,
    roads: &[RoadRun],
    f_static: f64,
) -> Result<Option<TirRuns>, Error> {
    let Some(road) = roads.iter().find(|r| r.class == IsoClass::F) else {
        return Ok(None);
    };
    let path = tir_path(cfg);
    let tir = read_tir_of(cfg)?;
    let vehicle = with_tir_tyre(&cfg.vehicle, &tir)?;
    let r0 = tir.number("DIMENSION", "UNLOADED_RADIUS")?;
    let rim = tir.number("DIMENSION", "RIM_RADIUS")?;
    let available = r0 - rim;
    let law = vehicle.vertical.as_ref();
    let bottom_onset = law.and_then(|l| l.bottom_deflection());
    let bottom_stiff = law.map_or(0.0, |l| l.bottom_stiff);
    let mut cases = Vec::new();
    for &speed in &SWEEP_SPEEDS {
        for run in &road.runs {
            cases.push((speed, run));
        }
    }
    let rows = par::map(&cases, |&(speed, run)| {
        let opts = SimOptions::new(cfg.dx, speed).with_integrator(integrator(cfg));
        let (mut fz, mut defl, mut engaged) = (Vec::new(), Vec::new(), Vec::new());
        drive_rows(&vehicle, &run.w, &run.beta, &opts, |row, d, on| {
            fz.push(row.fz);
            defl.push(d);
            engaged.push(on);
        })?;
        let tail = &fz[road.first..];
        let psd = engine::psd(tail, speed / cfg.dx, cfg.nperseg)?;
        let metrics = ForceMetrics::new(tail, cfg.dx / speed, f_static, &psd)?;
        let defl = &defl[road.first..];
        let max_deflection = defl.iter().copied().fold(0.0, f64::max);
        // Counted by the law's own rule (mf62 acts deeper than its spring's onset).
        let bottomed = engaged[road.first..].iter().filter(|&&on| on).count();
        Ok(TirRow {
            speed,
            model: run.model,
            valid: max_deflection < available && metrics.liftoff_fraction <= MAX_AIRBORNE,
            metrics,
            max_deflection,
            bottomed_fraction: bottomed as f64 / defl.len() as f64,
        })
    })?;
    Ok(Some(TirRuns {
        file: shown(&path),
        class: road.class,
        vehicle,
        available,
        bottom_onset,
        bottom_stiff,
        rows,
    }))
}

/// The report's name of a `.tir` path: relative to the sources for a file
/// inside them (so the committed report does not depend on where the sources
/// are), else as given.
fn shown(path: &Path) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    path.strip_prefix(root)
        .unwrap_or(path)
        .display()
        .to_string()
}

/// `iso_f_tir.csv` (no rows without an ISO F road).
pub fn table(t: Option<&TirRuns>) -> super::table::Table {
    let mut tab = super::table::Table::new(
        "iso_f_tir",
        &[
            "speed",
            "model",
            "rms_dyn",
            "max_fz",
            "peak_dyn",
            "band_60_100_rms",
            "max_deflection",
            "bottom_onset",
            "available_deflection",
            "bottomed_fraction",
            "airborne_fraction",
            "valid",
        ],
    );
    let Some(t) = t else {
        return tab;
    };
    for r in &t.rows {
        tab.push(vec![
            r.speed.into(),
            r.model.into(),
            r.metrics.rms_dyn.into(),
            r.metrics.max.into(),
            r.metrics.peak_dyn.into(),
            r.metrics.band_rms[3].into(),
            r.max_deflection.into(),
            t.bottom_onset
                .map_or_else(|| "none".into(), super::table::Cell::Num),
            t.available.into(),
            r.bottomed_fraction.into(),
            r.metrics.liftoff_fraction.into(),
            (if r.valid { "yes" } else { "no" }).into(),
        ]);
    }
    tab
}

/// The report's section on the ISO F runs with the `.tir` tyre.
pub fn markdown(t: Option<&TirRuns>) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let Some(t) = t else {
        return s;
    };
    let n3 = |v: f64| super::table::format_sig(v, 3);
    let _ = writeln!(
        s,
        "\n## ISO {} with the tyre of a `.tir` file{}\n",
        t.class.letter(),
        if t.bottom_onset.is_some() {
            ", bottoming on"
        } else {
            " (which defines no bottoming)"
        }
    );
    let bottoming = match t.bottom_onset {
        Some(d) => format!(
            "bottoming on: past a deflection of R0 − RIM_RADIUS − BOTTOM_OFFST = {} mm a spring of \
             BOTTOM_STIFF = {} N/m is compressed, and {}; the \"bottomed\" column counts the samples in which it \
             adds force",
            n3(1e3 * d),
            n3(t.bottom_stiff),
            match t.vehicle.vertical.as_ref().map(|l| l.bottoming) {
                Some(envsim_ringmodel::BottomingForm::Parallel) => {
                    "its force adds to the tyre's (the `parallel` form)"
                }
                _ => {
                    "the road force is the larger of the tyre's and the spring's (MF 6.2), so the spring acts \
                     only once its force reaches the tyre's, deeper than that"
                }
            }
        ),
        None => {
            "the file defines no bottoming (no BOTTOM_STIFF), so these runs have none".to_string()
        }
    };
    let _ = writeln!(
        s,
        "[iso_f_tir.csv](iso_f_tir.csv): the ISO {} road again, at every speed of the sweep, with the vehicle's tyre \
         (belt, sidewall, contact spring and the MF vertical law) taken from `{}` (`{}`); {}. A run stays in the \
         model's range when its largest tyre deflection (rim to road) is below the {} mm the tyre has before the rim \
         reaches the road (UNLOADED_RADIUS − RIM_RADIUS) and it spends at most {} % of the time in the air; only \
         such runs are read in the findings' paragraphs above.\n",
        t.class.letter(),
        t.file,
        t.vehicle.name,
        bottoming,
        n3(1e3 * t.available),
        n3(100.0 * MAX_AIRBORNE)
    );
    let _ = writeln!(
        s,
        "| speed (m/s) | model | max deflection (mm) | bottomed | airborne | max fz (N) | RMS dyn. (N) | in range |\n|---|---|---|---|---|---|---|---|"
    );
    for r in &t.rows {
        let _ = writeln!(
            s,
            "| {:.0} | {} | {} | {} % | {} % | {} | {} | {} |",
            r.speed,
            r.model.to_uppercase(),
            n3(1e3 * r.max_deflection),
            n3(100.0 * r.bottomed_fraction),
            n3(100.0 * r.metrics.liftoff_fraction),
            n3(r.metrics.max),
            n3(r.metrics.rms_dyn),
            if r.valid { "yes" } else { "no" }
        );
    }
    let valid = t.rows.iter().filter(|r| r.valid).count();
    let deep = t
        .rows
        .iter()
        .filter(|r| r.max_deflection >= t.available)
        .count();
    let engaged: Vec<&TirRow> = t
        .rows
        .iter()
        .filter(|r| r.bottomed_fraction > 0.0)
        .collect();
    let (air_lo, air_hi) = t.rows.iter().fold((f64::INFINITY, 0.0f64), |(a, b), r| {
        (
            a.min(r.metrics.liftoff_fraction),
            b.max(r.metrics.liftoff_fraction),
        )
    });
    let _ = write!(
        s,
        "\n{valid} of {} runs stayed in the model's range. ",
        t.rows.len()
    );
    if t.bottom_onset.is_some() {
        let _ = write!(
            s,
            "Bottoming engaged in {} runs (at most {} % of the samples, force peaks up to {} N); ",
            engaged.len(),
            n3(100.0
                * engaged
                    .iter()
                    .fold(0.0f64, |m, r| m.max(r.bottomed_fraction))),
            n3(engaged.iter().fold(0.0f64, |m, r| m.max(r.metrics.max)))
        );
    }
    let _ = write!(
        s,
        "{deep} runs still reached the deflection at which the rim meets the road; the time in the air was {}–{} % \
         of the run (limit {} %).",
        n3(100.0 * air_lo),
        n3(100.0 * air_hi),
        n3(100.0 * MAX_AIRBORNE)
    );
    if valid == 0 {
        let _ = write!(
            s,
            " So no finding is read off ISO F with this tyre either: whatever the deflection does, a tyre model \
             that is off the road this often is outside what it was built for (its contact and its envelope assume \
             a tyre rolling on the road), and the runs say how violent the road is at these speeds, not how the \
             envelopes compare."
        );
    } else {
        let _ = write!(s, " The findings' paragraphs above read the valid speeds.");
    }
    let _ = writeln!(s, "\n");
    s
}
