//! The reference study: the seed paper's comparison of the SCP, RWF
//! and DEC envelopes, end to end, with tables, SVG figures and a report.
//!
//! 1. **Verification on discrete roads.** A step of [`StudyConfig::step_height`]
//!    and sine roads of several wavelengths and amplitudes go through the three
//!    envelopes: the effective profiles over the step, the attenuation
//!    `(max w − min w) / (2 A)` against wavelength, the contact force of the
//!    vehicle over the step and its spectrum.
//! 2. **ISO 8608 roads.** Classes B, D, F (by default) are synthesised with
//!    fixed seeds, filtered by each envelope, and drive the vehicle (the
//!    `quarter-car` preset, with lift-off) at [`StudyConfig::speed`]; the
//!    contact force is compared over a 0.5 m stretch and by Welch PSD.
//! 3. **Tables** (CSV) per road × model and the DEC-vs-RWF differences.
//! 4. **`report.md`**: each finding of the seed stated, the measured numbers,
//!    and whether it holds here.
//!
//! [`compute`] runs the numbers, [`write()`] writes the files (atomically, all
//! or none: see there); [`run`] does both.
//! Everything is deterministic: the same configuration gives the same tables
//! on every run.
//!
//! ```no_run
//! use envsim::study::{run, StudyConfig};
//! let cfg = StudyConfig::reduced();
//! let summary = run(&cfg, std::path::Path::new("study-out"), &[], &mut |_p| {}).unwrap();
//! println!("wrote {} files", summary.files.len());
//! ```

pub mod belgian;
pub mod car;
mod car_report;
pub mod cleat;
mod cleat_report;
mod cleat_variants;
pub mod comfort;
pub mod config;
mod engine;
pub mod ensemble;
pub mod fatigue;
pub mod fatigue_measured;
mod fatigue_report;
pub mod metrics;
mod par;
pub mod physics;
pub mod plot;
mod report;
mod robust_report;
mod runs;
pub mod table;
pub mod tir_runs;
pub mod verdicts;

use std::io::Write as _;
use std::path::{Path, PathBuf};

pub use config::{StudyConfig, StudyIntegrator, parse_cam};
pub use engine::MODELS;
pub use metrics::ForceMetrics;
pub use par::{MAX_THREADS, thread_pool};
pub use runs::{
    AttenuationPoint, IntegratorCheck, ModelRun, RoadRun, StepRun, StudyResults, compute,
};

/// Errors of the study.
///
/// A library's error is carried as it is and displayed as it is, but not as
/// a separate source: several of them already print their own cause, so a
/// chain of causes (as the CLI prints it) would say it twice.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A configuration field is out of range.
    #[error("study option {field}: {reason}")]
    Config {
        /// The field (as in [`StudyConfig`]).
        field: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The envelope filter refused its input.
    #[error("{0}")]
    Envelope(envsim_envelope::Error),
    /// The envelope → tyre pipeline refused its set-up.
    #[error("{0}")]
    Pipeline(crate::pipeline::Error),
    /// The ring model refused its parameters or its run.
    #[error("{0}")]
    Ring(envsim_ringmodel::Error),
    /// The spectral tools refused their input.
    #[error("{0}")]
    Spectral(envsim_spectral::Error),
    /// The road generator refused its parameters.
    #[error("{0}")]
    Road(envsim_road::Error),
    /// The measured road file could not be read.
    #[error("{0}")]
    Formats(envsim_formats::Error),
    /// The fatigue counting refused its input.
    #[error("{0}")]
    Fatigue(envsim_fatigue::Error),
    /// An error of the comfort metrics (the ride-comfort section).
    #[error("{0}")]
    Comfort(envsim_comfort::Error),
    /// The car refused its set-up or its run (the car section).
    #[error("{0}")]
    Car(Box<crate::car::Error>),
    /// A figure could not be drawn.
    #[error("figure '{title}': {reason}")]
    Plot {
        /// Title of the figure.
        title: String,
        /// What went wrong.
        reason: String,
    },
    /// A table holds a non-finite number (a bug, never written).
    #[error("table {table}, row {row}, column {column}: non-finite value")]
    NonFinite {
        /// Table name.
        table: String,
        /// Row index (0-based, header excluded).
        row: usize,
        /// Column name.
        column: String,
    },
    /// The results lack a run the report needs (a bug of [`compute`]).
    #[error("results of {road} have no {model} run")]
    MissingRun {
        /// The road (`ISO B`, ...).
        road: String,
        /// The model.
        model: &'static str,
    },
    /// A simulation's output lacks a column the study reads (a bug).
    #[error("the simulation output has no column {column}")]
    MissingColumn {
        /// The column.
        column: &'static str,
    },
    /// Formatting the report failed.
    #[error("report: formatting failed")]
    Format(#[from] std::fmt::Error),
    /// An output file could not be written, or would overwrite an input
    /// (nothing is then written).
    #[error("{0}")]
    Output(crate::output::Error),
    /// The output directory could not be created.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// The system's message.
        reason: String,
    },
}

macro_rules! from_library {
    ($($variant:ident($ty:ty)),*) => {
        $(impl From<$ty> for Error {
            fn from(e: $ty) -> Self {
                Error::$variant(e)
            }
        })*
    };
}

from_library!(
    Envelope(envsim_envelope::Error),
    Ring(envsim_ringmodel::Error),
    Spectral(envsim_spectral::Error),
    Road(envsim_road::Error),
    Formats(envsim_formats::Error),
    Fatigue(envsim_fatigue::Error),
    Output(crate::output::Error)
);

impl From<crate::car::Error> for Error {
    fn from(e: crate::car::Error) -> Self {
        Error::Car(Box::new(e))
    }
}

impl From<crate::pipeline::Error> for Error {
    /// The envelope's and the tyre model's errors as they are; the rest as
    /// [`Error::Pipeline`].
    fn from(e: crate::pipeline::Error) -> Self {
        match e {
            crate::pipeline::Error::Envelope(e) => Error::Envelope(e),
            crate::pipeline::Error::Ring(e) => Error::Ring(e),
            other => Error::Pipeline(other),
        }
    }
}

/// Where the study is, for a progress bar: `done` of `total` steps, and what
/// it is doing now.
#[derive(Debug, Clone, PartialEq)]
pub struct Progress {
    /// Steps finished.
    pub done: usize,
    /// Steps in all.
    pub total: usize,
    /// The step being run.
    pub stage: String,
}

/// What [`run`] wrote.
#[derive(Debug, Clone)]
pub struct Summary {
    /// Every file written, relative to the output directory, in order.
    pub files: Vec<PathBuf>,
    /// The tables, as written.
    pub tables: Vec<table::Table>,
}

/// The output directory's one rule: an empty path is refused (it would
/// write into the current directory, replacing files of the same names;
/// `"."` says so explicitly).
fn check_out_dir(out_dir: &Path) -> Result<(), Error> {
    if out_dir.as_os_str().is_empty() {
        return Err(Error::Config {
            field: "out",
            reason: "an empty path names no directory (give \".\" for the current one)".into(),
        });
    }
    Ok(())
}

/// Computes the study and writes it to `out_dir` (created if needed):
/// `report.md`, the CSV tables and `figures/*.svg` (see [`write()`]).
/// `inputs` are the caller's input files (a parameter file), which are never
/// overwritten.
pub fn run(
    cfg: &StudyConfig,
    out_dir: &Path,
    inputs: &[&Path],
    progress: &mut dyn FnMut(&Progress),
) -> Result<Summary, Error> {
    check_out_dir(out_dir)?;
    let results = compute(cfg, progress)?;
    write(&results, out_dir, inputs)
}

/// Files to write: `(path relative to the output directory, contents)`.
type Files = Vec<(PathBuf, Vec<u8>)>;

/// The files of the study as they will be written (tables first, then the
/// figures, the report last) and the tables.
fn render(results: &StudyResults) -> Result<(Files, Vec<table::Table>), Error> {
    let mut files = Vec::new();
    let derived = report::Derived::new(results)?;
    let mut tables = report::tables(results, &derived);
    tables.extend(physics::tables(&results.robustness));
    tables.push(belgian::table(&results.belgian));
    tables.push(tir_runs::table(results.robustness.tir.as_ref()));
    tables.push(cleat::table(&results.cleat));
    tables.push(cleat::variants_table(&results.cleat));
    tables.push(fatigue_report::table(&results.fatigue));
    let measured = fatigue_measured::compute(&results.belgian, &results.cleat)?;
    tables.push(fatigue_measured::table(&measured));
    tables.push(comfort::table(&results.comfort));
    tables.extend(car_report::tables(&results.car));
    for t in &tables {
        files.push((
            PathBuf::from(format!("{}.csv", t.name)),
            t.to_csv()?.into_bytes(),
        ));
    }
    // the figures and the report are independent: drawn side by side
    let (mut figures, (more, (cleats, md))) = par::join(
        || report::figures(results),
        || {
            par::join(
                || {
                    let mut f = vec![physics::figure(&results.robustness)?];
                    f.extend(belgian::figures(&results.belgian)?);
                    f.extend(fatigue_report::figures(&results.fatigue)?);
                    f.extend(car_report::figures(&results.car)?);
                    Ok(f)
                },
                || {
                    par::join(
                        || cleat::figures(&results.cleat),
                        || {
                            let mut md = report::markdown(results, &derived)?;
                            md.push_str(&physics::markdown(&results.robustness, &results.config));
                            md.push_str(&tir_runs::markdown(results.robustness.tir.as_ref()));
                            md.push_str(&belgian::markdown(&results.belgian));
                            md.push_str(&cleat::markdown(&results.cleat));
                            md.push_str(&fatigue_report::markdown(&results.fatigue));
                            md.push_str(&fatigue_measured::markdown(&measured));
                            md.push_str(&comfort::markdown(&results.comfort));
                            md.push_str(&car_report::markdown(&results.car));
                            Ok(md)
                        },
                    )
                },
            )
        },
    )?;
    figures.extend(more);
    figures.extend(cleats);
    for (name, svg) in figures {
        files.push((
            PathBuf::from("figures").join(format!("{name}.svg")),
            svg.into_bytes(),
        ));
    }
    files.push((PathBuf::from("report.md"), md.into_bytes()));
    Ok((files, tables))
}

/// The study's own input files (the shipped road and tyre files it reads;
/// the configured `.tir` besides), never overwritten by [`write()`].
pub fn own_inputs() -> Vec<&'static Path> {
    vec![Path::new(belgian::ROAD), Path::new(cleat::TIR)]
}

/// Writes computed results to `out_dir`: the tables, the figures and the
/// report. Existing files of the same names are replaced; nothing else in the
/// directory is touched.
///
/// Every file is written as [`crate::output::FileOut`] writes (a temporary
/// with an unpredictable name in the same directory, synced, renamed; FIFOs,
/// devices and symlinks' targets written through), in two phases: all the
/// files are formatted and written to their temporaries first, and only when
/// every one is complete are they renamed into place. So a failure (a table
/// that cannot be formatted, a full disk, a target that is a directory)
/// leaves every previous file intact and no temporary behind. A target that
/// is one of `inputs` or of the study's own inputs ([`own_inputs`]) is
/// refused before anything is written ([`crate::output::Error::IsInput`]),
/// and so is one of `inputs` or the configured `.tir` anywhere inside
/// `out_dir` under any other name ([`crate::output::Error::InsideOutput`]).
pub fn write(results: &StudyResults, out_dir: &Path, inputs: &[&Path]) -> Result<Summary, Error> {
    check_out_dir(out_dir)?;
    let (files, tables) = render(results)?;
    let tir = tir_runs::tir_path(&results.config);
    let mut guarded: Vec<&Path> = own_inputs();
    guarded.push(&tir);
    guarded.extend_from_slice(inputs);
    for (rel, _) in &files {
        let path = out_dir.join(rel);
        if let Some(input) = guarded.iter().find(|i| crate::output::same_file(&path, i)) {
            return Err(crate::output::Error::IsInput {
                path,
                input: input.to_path_buf(),
            }
            .into());
        }
    }
    // The user's inputs (`--params`, `--tir`) anywhere inside DIR, under any
    // name, as docs/reliability.md promises.
    let users: Vec<&Path> = std::iter::once(tir.as_path())
        .chain(inputs.iter().copied())
        .collect();
    if let Some(input) = users.iter().find(|i| crate::output::inside(out_dir, i)) {
        return Err(crate::output::Error::InsideOutput {
            dir: out_dir.to_path_buf(),
            input: input.to_path_buf(),
        }
        .into());
    }
    let fig_dir = out_dir.join("figures");
    std::fs::create_dir_all(&fig_dir).map_err(|e| Error::Io {
        path: fig_dir.display().to_string(),
        reason: e.to_string(),
    })?;
    let mut staged = Vec::with_capacity(files.len());
    for (rel, bytes) in &files {
        let path = out_dir.join(rel);
        let mut out = crate::output::FileOut::create(&path)?;
        out.write_all(bytes).map_err(|e| crate::output::Error::Io {
            action: "write",
            path,
            reason: e,
        })?;
        staged.push(out);
    }
    for out in staged {
        out.commit()?;
    }
    Ok(Summary {
        files: files.into_iter().map(|(rel, _)| rel).collect(),
        tables,
    })
}
