//! `envsim study`: the reference study (the seed paper's comparison) end to end, written to a directory.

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
  envsim study --out out-study --reduced       # a short run of every part
  envsim study --out out-study --reduced --speed 25 --classes B,D --seeds 7
  envsim study --out out-study --reduced --preset seed  # fixed axle
  envsim study --out out-study --reduced --threads 1     # one core, same files
  envsim study --out out-study --reduced \\
    --params examples/data/quarter-car.toml

The committed study, docs/study, is `envsim study --out docs/study` (every
option at its default: `make study`).";

/// Runs the reference study (ISO 8608 B/D/F roads x SCP/RWF/DEC envelopes,
/// quarter car with lift-off) and writes report.md, CSV tables and SVG figures.
#[derive(Debug, clap::Args)]
#[command(after_long_help = STUDY_EXAMPLES)]
pub struct StudyArgs {
    /// Output directory (created if needed; files of the same names are replaced).
    #[arg(long, short = 'o', default_value = "study-out")]
    out: PathBuf,
    /// Driving speed, m/s [default: 20].
    #[arg(long)]
    speed: Option<f64>,
    /// Length of each ISO 8608 road, m [default: 250; 60 with --reduced].
    #[arg(long)]
    length: Option<f64>,
    /// Sample spacing of the ISO roads, m [default: 0.005].
    #[arg(long)]
    dx: Option<f64>,
    /// ISO 8608 classes, e.g. B,D,F [default: B,D,F].
    #[arg(long)]
    classes: Option<String>,
    /// Road phase seeds: one for all classes, or one per class (comma-separated) [default: 1].
    #[arg(long, value_delimiter = ',')]
    seeds: Option<Vec<u64>>,
    /// Independent road realisations per class that every finding's verdict rests on [default: 8].
    #[arg(long)]
    realisations: Option<usize>,
    /// Road length left out at the start of each run, m [default: 10; 5 with --reduced].
    #[arg(long)]
    lead_in: Option<f64>,
    /// Start of the 0.5 m stretch of the time-domain figure, m [default: 100; 30 with --reduced].
    #[arg(long)]
    stretch_start: Option<f64>,
    /// Welch segment length of the force PSD, samples [default: 4096; 1024 with --reduced].
    #[arg(long)]
    nperseg: Option<usize>,
    /// Height of the verification step, m [default: 0.01].
    #[arg(long)]
    step_height: Option<f64>,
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
    #[arg(long, value_name = "FILE.toml")]
    params: Option<PathBuf>,
    /// The .tir file whose tyre (with its bottoming) drives the ISO F road
    /// again, each run judged for validity [default: examples/data/tno_205_60r15_bottoming.tir].
    #[arg(long, value_name = "FILE")]
    tir: Option<PathBuf>,
    /// A smaller study of the same structure (60 m roads, fewer sines), for a quick look.
    #[arg(long)]
    reduced: bool,
    /// Threads for the study's independent runs (roads x models, the speed
    /// sweep, the refinement, the cleat runs); the files are byte-identical
    /// for every N [default: all cores].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=envsim::study::MAX_THREADS as i64))]
    threads: Option<u32>,
}

fn config(a: &StudyArgs) -> Result<StudyConfig> {
    let mut cfg = if a.reduced {
        StudyConfig::reduced()
    } else {
        StudyConfig::default()
    };
    cfg.vehicle = match &a.params {
        Some(path) => TyreParams::from_toml_path(path)?,
        None => TyreParams::preset(&a.preset)
            .map_err(|e| UsageError(format!("--preset {}: {e}", a.preset)))?,
    };
    if let Some(c) = &a.classes {
        cfg.classes = study::config::parse_classes(c).map_err(|e| UsageError(e.to_string()))?;
    }
    if let Some(s) = &a.seeds {
        cfg.seeds = s.clone();
    }
    if let Some(n) = a.realisations {
        cfg.realisations = n;
    }
    cfg.cam = study::parse_cam(&a.cam).map_err(|e| UsageError(e.to_string()))?;
    cfg.integrator = a
        .integrator
        .parse()
        .map_err(|e: study::Error| UsageError(e.to_string()))?;
    let set = |dst: &mut f64, v: Option<f64>| {
        if let Some(v) = v {
            *dst = v;
        }
    };
    set(&mut cfg.speed, a.speed);
    set(&mut cfg.length, a.length);
    set(&mut cfg.dx, a.dx);
    set(&mut cfg.lead_in, a.lead_in);
    set(&mut cfg.stretch_start, a.stretch_start);
    set(&mut cfg.step_height, a.step_height);
    if let Some(n) = a.nperseg {
        cfg.nperseg = n;
    }
    cfg.tir = a.tir.clone();
    Ok(cfg)
}

/// Runs `envsim study`.
pub fn run_study(args: StudyArgs) -> Result<()> {
    let cfg = config(&args)?;
    if let Err(e) = cfg.validate() {
        return Err(UsageError(option_error(&e)).into());
    }
    let bar = if !crate::quiet() && std::io::stderr().is_terminal() {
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
    let inputs: Vec<&std::path::Path> = args.params.iter().map(|p| p.as_path()).collect();
    let pool = envsim::study::thread_pool(args.threads.map(|t| t as usize))
        .map_err(|e| UsageError(e.to_string()))?;
    let summary = pool.install(|| {
        study::run(&cfg, &args.out, &inputs, &mut |p| {
            bar.set_length(p.total as u64);
            bar.set_position(p.done as u64);
            bar.set_message(p.stage.clone());
        })
    });
    bar.finish_and_clear();
    if let Err(
        e @ study::Error::Output(
            envsim::output::Error::IsInput { .. } | envsim::output::Error::InsideOutput { .. },
        ),
    ) = &summary
    {
        return Err(UsageError(e.to_string()).into());
    }
    let summary = summary.with_context(|| format!("study into {}", args.out.display()))?;
    crate::note(format_args!(
        "study: wrote {} files to {} (report: {})",
        summary.files.len(),
        args.out.display(),
        args.out.join("report.md").display()
    ));
    Ok(())
}

/// A configuration error as the command line says it: a field that is one
/// of `envsim study`'s flags (clap's argument ids are the field names) is
/// named as the flag, `--lead-in: …`; another field (one only a library
/// caller sets) keeps the library's words.
fn option_error(e: &study::Error) -> String {
    use clap::Args as _;
    if let study::Error::Config { field, reason } = e {
        let cmd = StudyArgs::augment_args(clap::Command::new("study"));
        if let Some(arg) = cmd.get_arguments().find(|a| a.get_id() == *field)
            && let Some(long) = arg.get_long()
        {
            return format!("--{long}: {reason}");
        }
    }
    e.to_string()
}
