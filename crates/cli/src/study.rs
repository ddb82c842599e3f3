//! `envsim study`: the reference study (SPEC §1) end to end, written to a directory.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Duration;

use anyhow::{Context, Result};
use envsim::ringmodel::TyreParams;
use envsim::study::{self, StudyConfig};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::UsageError;

const STUDY_EXAMPLES: &str = "\
Examples:
  envsim study --out docs/study            # the committed study (defaults)
  envsim study --out /tmp/s --speed 25 --classes B,D,F --seeds 7
  envsim study --out /tmp/s --preset seed  # the seed paper's tyre on a fixed axle
  envsim study --out /tmp/s --params my_car.toml --reduced";

/// Runs the reference study (ISO 8608 B/D/F roads x SCP/RWF/DEC envelopes,
/// quarter car with lift-off) and writes report.md, CSV tables and SVG figures.
#[derive(Debug, clap::Args)]
#[command(after_long_help = STUDY_EXAMPLES)]
pub struct StudyArgs {
    /// Output directory (created if needed; files of the same names are replaced).
    #[arg(long, short = 'o', default_value = "study-out")]
    out: PathBuf,
    /// Driving speed, m/s.
    #[arg(long, default_value_t = StudyConfig::default().speed)]
    speed: f64,
    /// Length of each ISO 8608 road, m.
    #[arg(long, default_value_t = StudyConfig::default().length)]
    length: f64,
    /// Sample spacing of the ISO roads, m.
    #[arg(long, default_value_t = StudyConfig::default().dx)]
    dx: f64,
    /// ISO 8608 classes, e.g. B,D,F.
    #[arg(long, default_value = "B,D,F")]
    classes: String,
    /// Road phase seeds: one for all classes, or one per class (comma-separated).
    #[arg(long, value_delimiter = ',', default_value = "1")]
    seeds: Vec<u64>,
    /// Road length left out at the start of each run, m.
    #[arg(long, default_value_t = StudyConfig::default().lead_in)]
    lead_in: f64,
    /// Start of the 0.5 m stretch of the time-domain figure, m.
    #[arg(long, default_value_t = StudyConfig::default().stretch_start)]
    stretch_start: f64,
    /// Welch segment length of the force PSD, samples.
    #[arg(long, default_value_t = StudyConfig::default().nperseg)]
    nperseg: usize,
    /// Height of the verification step, m.
    #[arg(long, default_value_t = StudyConfig::default().step_height)]
    step_height: f64,
    /// DEC cam parameterisation: paper (the seed's eqs. 8, 9, 13) or tno (MF-Swift, at the static load).
    #[arg(long, default_value = "paper")]
    cam: String,
    /// Integrator: rk4 or implicit (trapezoidal; for stiff custom parameters).
    #[arg(long, default_value = "rk4")]
    integrator: String,
    /// Vehicle parameter preset (tno-205-60-r15, quarter-car, seed).
    #[arg(long, default_value = "quarter-car", conflicts_with = "params")]
    preset: String,
    /// Vehicle parameter file (TOML, as `envsim params` prints).
    #[arg(long)]
    params: Option<PathBuf>,
    /// A smaller study of the same structure (60 m roads, fewer sines), for a quick look.
    #[arg(long)]
    reduced: bool,
}

fn config(a: &StudyArgs) -> Result<StudyConfig> {
    let base = if a.reduced {
        StudyConfig::reduced()
    } else {
        StudyConfig::default()
    };
    let d = StudyConfig::default();
    // Options left at their default keep the (possibly reduced) base value.
    let pick = |v: f64, def: f64, base: f64| if v == def { base } else { v };
    let vehicle = match &a.params {
        Some(path) => {
            let text = std::fs::read_to_string(path)
                .with_context(|| format!("cannot read {}", path.display()))?;
            TyreParams::from_toml_str(&text).with_context(|| path.display().to_string())?
        }
        None => TyreParams::preset(&a.preset)
            .map_err(|e| UsageError(format!("--preset {}: {e}", a.preset)))?,
    };
    let classes =
        study::config::parse_classes(&a.classes).map_err(|e| UsageError(e.to_string()))?;
    let cam: study::CamChoice = a
        .cam
        .parse()
        .map_err(|e: study::Error| UsageError(e.to_string()))?;
    let integrator: study::StudyIntegrator = a
        .integrator
        .parse()
        .map_err(|e: study::Error| UsageError(e.to_string()))?;
    Ok(StudyConfig {
        cam,
        integrator,
        speed: a.speed,
        length: pick(a.length, d.length, base.length),
        dx: a.dx,
        classes,
        seeds: a.seeds.clone(),
        vehicle,
        lead_in: pick(a.lead_in, d.lead_in, base.lead_in),
        stretch_start: pick(a.stretch_start, d.stretch_start, base.stretch_start),
        nperseg: if a.nperseg == d.nperseg {
            base.nperseg
        } else {
            a.nperseg
        },
        step_height: a.step_height,
        ..base
    })
}

/// Runs `envsim study`.
pub fn run_study(args: StudyArgs) -> Result<()> {
    let cfg = config(&args)?;
    if let Err(e) = cfg.validate() {
        return Err(UsageError(e.to_string()).into());
    }
    let bar = if std::io::stderr().is_terminal() {
        let bar = ProgressBar::with_draw_target(Some(1), ProgressDrawTarget::stderr());
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.enable_steady_tick(Duration::from_millis(200));
        bar
    } else {
        ProgressBar::hidden()
    };
    let summary = study::run(&cfg, &args.out, &mut |p| {
        bar.set_length(p.total as u64);
        bar.set_position(p.done as u64);
        bar.set_message(p.stage.clone());
    });
    bar.finish_and_clear();
    let summary = summary.with_context(|| format!("study into {}", args.out.display()))?;
    eprintln!(
        "envsim study: wrote {} files to {} (report: {})",
        summary.files.len(),
        args.out.display(),
        args.out.join("report.md").display()
    );
    Ok(())
}
