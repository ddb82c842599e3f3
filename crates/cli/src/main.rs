//! `envsim`: the command-line tool. Glue only: CSV in and out, flags, exit codes;
//! all numerics live in the library crates.

mod args;
mod blocks;
mod budget;
mod comfort;
mod dec3d;
mod fatigue;
mod filter;
mod fmu;
mod info;
mod io;
mod iri;
mod meminfo;
mod parse_error;
mod ring;
mod road;
mod simulate;
mod spectral;
mod study;
mod vehicle;

use std::io::Write;
use std::process::ExitCode;

use clap::{CommandFactory, Parser, Subcommand};

/// Tyre terrain-envelope filtering and rigid-ring tyre response.
#[derive(Debug, Parser)]
#[command(name = "envsim", version, about, long_about = None, propagate_version = true)]
#[command(after_long_help = EXAMPLES)]
struct Cli {
    /// Print no notes or progress on stderr (errors are still printed).
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

const EXAMPLES: &str = "\
Examples:
  envsim filter examples/data/road.csv --model dec
  envsim road iso8608 --class D --length 200 --dx 0.005 --seed 1 \\
    | envsim filter - --model dec
  envsim study --out out-study --reduced";

const COMPLETIONS_EXAMPLES: &str = "\
Examples:
  envsim completions bash > out-envsim.bash  # then: source out-envsim.bash
  envsim completions zsh > out-_envsim  # then into a directory of $fpath
  envsim completions fish | head -n 3";

/// Set once from `--quiet` before any subcommand runs.
static QUIET: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether `--quiet` was given: notes and progress bars stay silent.
pub fn quiet() -> bool {
    QUIET.load(std::sync::atomic::Ordering::Relaxed)
}

/// Prints a note (`envsim: note: ...`) on stderr unless `--quiet`: something
/// the user may want to know that is not an error.
pub fn note(msg: std::fmt::Arguments<'_>) {
    if !quiet() {
        say(format_args!("envsim: note: {msg}"));
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Effective road of a profile through an envelope model (SCP, RWF, DEC).
    Filter(filter::FilterArgs),
    /// Drive the rigid-ring tyre model with a road or an effective road.
    Simulate(simulate::SimulateArgs),
    /// Natural frequencies and damping ratios of the tyre model.
    Modes(ring::ModesArgs),
    /// Print a parameter preset as TOML.
    Params(ring::ParamsArgs),
    /// Welch power spectral density of a CSV column.
    Psd(spectral::PsdArgs),
    /// Generate a road profile: ISO 8608 random road or a discrete obstacle.
    Road(road::RoadArgs),
    /// ISO 8608 class of a road profile.
    Classify(spectral::ClassifyArgs),
    /// International Roughness Index of a road profile, whole or per segment.
    Iri(iri::IriArgs),
    /// Run the reference study (ISO B/D/F x SCP/RWF/DEC) end to end.
    Study(study::StudyArgs),
    /// Rainflow cycles (or matrices) of a CSV column.
    Rainflow(fatigue::RainflowArgs),
    /// Palmgren-Miner damage and damage-equivalent load of a CSV column.
    Damage(fatigue::DamageArgs),
    /// Summary of a road or tyre file (.crg, .rdf, .tir, .csv).
    Info(info::InfoArgs),
    /// Ride comfort of an acceleration column (ISO 2631-1: a_w, VDV, MTVV, comfort band).
    Comfort(comfort::ComfortArgs),
    /// Frequency-weighted acceleration (ISO 8041-1 Wk, Wd, Wf, ...), streamed.
    Weight(comfort::WeightArgs),
    /// Pack the tyre on a road as an FMI 2.0 co-simulation FMU.
    Fmu(fmu::FmuArgs),
    /// The full car (half/full car ride model) on a road: simulate, modes, params.
    Vehicle(vehicle::VehicleArgs),
    /// Print a shell completion script.
    #[command(after_long_help = COMPLETIONS_EXAMPLES)]
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
}

/// An error in how the tool was called (exit code 2), as opposed to bad data
/// (1): only for flag combinations clap cannot express and that no library
/// owns (an output extension, a file kind); a library's own usage errors
/// are told apart by [`report`] from their kinds.
#[derive(Debug)]
pub struct UsageError(pub String);

impl std::fmt::Display for UsageError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UsageError {}

/// Whether an error is a closed output pipe (`envsim ... | head`), which ends quietly.
fn is_broken_pipe(err: &anyhow::Error) -> bool {
    err.chain().any(|e| {
        if let Some(io) = e.downcast_ref::<std::io::Error>() {
            return io.kind() == std::io::ErrorKind::BrokenPipe;
        }
        if let Some(c) = e.downcast_ref::<csv::Error>()
            && let csv::ErrorKind::Io(io) = c.kind()
        {
            return io.kind() == std::io::ErrorKind::BrokenPipe;
        }
        false
    })
}

fn dispatch(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Filter(a) => filter::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Modes(a) => ring::run_modes(a),
        Command::Params(a) => ring::run_params(a),
        Command::Psd(a) => spectral::run_psd(a),
        Command::Road(a) => road::run_road(a),
        Command::Classify(a) => spectral::run_classify(a),
        Command::Iri(a) => iri::run_iri(a),
        Command::Study(a) => study::run_study(a),
        Command::Info(a) => info::run(a),
        Command::Rainflow(a) => fatigue::run_rainflow(a),
        Command::Damage(a) => fatigue::run_damage(a),
        Command::Comfort(a) => comfort::run_comfort(a),
        Command::Weight(a) => comfort::run_weight(a),
        Command::Fmu(a) => fmu::run(a),
        Command::Vehicle(a) => vehicle::run(a),
        Command::Completions { shell } => {
            // Generated into memory: clap_complete panics on a write error.
            let mut cmd = Cli::command();
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut cmd, "envsim", &mut script);
            let mut out = io::OutFile::create(None, &[])?;
            out.write_all(&script)?;
            out.commit()
        }
    }
}

/// How one error of the chain is reported.
pub(crate) enum Verdict {
    /// A usage error (exit 2) in the CLI's words: this message alone.
    Usage(String),
    /// A data or runtime error (exit 1): the chain's message, with a hint.
    Data(Option<&'static str>),
}

/// The verdict on `e` from its library's error kinds, or `None` for an
/// error no library classifies (a context string, an I/O error: data).
///
/// This is the one place where usage (2) and data (1) are told apart. A
/// library crate plugs in with one arm: downcast to its `Error` and name
/// its usage kinds (an option out of range, an unknown choice), mapping its
/// parameter names to flags (`args::flags`); every other kind is data.
fn verdict(e: &(dyn std::error::Error + 'static)) -> Option<Verdict> {
    use envsim::{envelope, pipeline, ringmodel, setup};
    if let Some(u) = e.downcast_ref::<UsageError>() {
        return Some(Verdict::Usage(u.0.clone()));
    }
    if let Some(e) = e.downcast_ref::<setup::Error>() {
        return Some(match e {
            setup::Error::Field { field, reason } => Verdict::Usage(format!(
                "{} {reason}",
                args::flags::of_field(field).unwrap_or(field)
            )),
            setup::Error::Requires {
                field,
                other,
                reason,
            } => Verdict::Usage(format!(
                "{} needs {}: {reason}",
                args::flags::of_field(field).unwrap_or(field),
                args::flags::of_field(other).unwrap_or(other)
            )),
            setup::Error::Envelope(e) => envelope_verdict(e),
            setup::Error::Ring(e) => ring_verdict(e),
            _ => Verdict::Data(None),
        });
    }
    if let Some(e) = e.downcast_ref::<envsim::car::Error>() {
        return Some(vehicle::verdict(e).unwrap_or_else(|| match e {
            envsim::car::Error::Setup(e) => verdict(e).unwrap_or(Verdict::Data(None)),
            envsim::car::Error::Envelope(e) => envelope_verdict(e),
            _ => Verdict::Data(None),
        }));
    }
    if let Some(e) = e.downcast_ref::<envsim::vehicle::Error>() {
        return Some(vehicle::verdict_vehicle(e));
    }
    if let Some(e) = e.downcast_ref::<pipeline::Error>() {
        return Some(match e {
            pipeline::Error::Envelope(e) => envelope_verdict(e),
            pipeline::Error::Ring(e) => ring_verdict(e),
            _ => Verdict::Data(None),
        });
    }
    if let Some(e) = e.downcast_ref::<envelope::Error>() {
        return Some(envelope_verdict(e));
    }
    if let Some(e) = e.downcast_ref::<ringmodel::Error>() {
        return Some(ring_verdict(e));
    }
    None
}

/// An envelope error: usage when it names a flag's parameter (`a_e` -> `--a-e`).
fn envelope_verdict(e: &envsim::envelope::Error) -> Verdict {
    match args::envelope::usage_message(e) {
        Some(m) if envsim::setup::envelope_is_usage(e) => Verdict::Usage(m),
        _ => Verdict::Data(None),
    }
}

/// A tyre-model error: usage for a run option or a name given on the
/// command line ([`envsim::setup::ring_is_usage`]).
fn ring_verdict(e: &envsim::ringmodel::Error) -> Verdict {
    use envsim::ringmodel::Error as E;
    match e {
        E::InvalidOption {
            name,
            value,
            reason,
        } if envsim::setup::ring_is_usage(e) => {
            Verdict::Usage(format!("--{name} {value:?}: {reason}"))
        }
        E::UnknownPreset { .. } => Verdict::Usage(format!("--preset: {e}")),
        _ if envsim::setup::ring_is_usage(e) => Verdict::Usage(e.to_string()),
        E::Rk4Unstable { .. } => {
            Verdict::Data(Some("--dt S below the limit, or --integrator implicit"))
        }
        _ => Verdict::Data(None),
    }
}

/// The message and exit code of an error: the first error of the chain a
/// library classifies decides ([`verdict`]); a usage error (2) is its own
/// message, any other (1) the chain's messages joined with `: `, each cause
/// once (a cause already in the message, as `path: io error` holds its
/// I/O error, is not repeated).
fn report(err: &anyhow::Error) -> (String, u8) {
    // (a usage error given as the context of a library's error, which
    // stays in the chain for the rule below, is found by anyhow's downcast)
    let first = match err.downcast_ref::<UsageError>() {
        Some(u) => Some(Verdict::Usage(u.0.clone())),
        None => err.chain().find_map(verdict),
    };
    if let Some(Verdict::Usage(msg)) = first {
        return (args::refused::flags_refused(err, &msg).unwrap_or(msg), 2);
    }
    let mut msg = String::new();
    for e in err.chain() {
        let text = e.to_string();
        if msg.contains(&text) {
            continue;
        }
        if !msg.is_empty() {
            msg.push_str(": ");
        }
        msg.push_str(&text);
    }
    if let Some(Verdict::Data(Some(hint))) = first {
        msg.push_str(&format!(" ({hint})"));
    }
    // The one rule for a value the command line gave and a library refused
    // (`--a-e 1e308`, `--resample 1e308`): usage, led by the flags.
    match args::refused::flags_refused(err, &msg) {
        Some(msg) => (msg, 2),
        None => (msg, 1),
    }
}

/// Writes one line to stderr; a stderr that cannot be written (`2>/dev/full`)
/// is ignored, never a panic.
pub fn say(args: std::fmt::Arguments<'_>) {
    let _ = writeln!(std::io::stderr().lock(), "{args}");
}

fn main() -> ExitCode {
    io::out::init();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // `--help`/`--version` go to stdout; both may be closed or full:
        // never panic.
        Err(e) if !e.use_stderr() => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            say(format_args!("{}", parse_error::message(&e)));
            return ExitCode::from(2);
        }
    };
    QUIET.store(cli.quiet, std::sync::atomic::Ordering::Relaxed);
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) if is_broken_pipe(&err) => ExitCode::SUCCESS,
        Err(err) => {
            let (msg, code) = report(&err);
            say(format_args!("envsim: error: {msg}"));
            ExitCode::from(code)
        }
    }
}
