//! The one rule for a value the command line gave and a library refused:
//! a usage error (exit 2) naming the flag, whatever the command.
//!
//! A library error names the parameter it refuses (`InvalidParameter {
//! name: "a_e", .. }`, `WindowTooLarge { name: "l_s", .. }`,
//! `InvalidDerived { from: ["load", "tyre"], .. }`); [`parameters`] reads
//! those names from every library's error kinds (through the wrappers of
//! `setup`, `pipeline`, `iri` and `car`), adds what a parameter is derived
//! from ([`derived`]: a cam length from `--load`, a road length from
//! `--dx`, the time step from the spacing), and [`given`]
//! keeps the ones set on the command line, by clap's own record of where
//! each value came from (a default or a file does not count). A refusal of
//! a value no flag gave (a file's spacing, a `.tir` key) stays what it was.

use std::error::Error as StdError;

use clap::CommandFactory;
use clap::parser::ValueSource;

/// The spacing a road input's flags set: `--resample`, `--dx`, `--x-scale`.
const SPACING: [&str; 3] = ["resample", "dx", "x_scale"];

/// The parameters (library names, which are the CLI's argument ids) whose
/// values led to the refusal `e`, if it is a refusal of values.
pub fn parameters(e: &(dyn StdError + 'static)) -> Vec<&'static str> {
    use envsim::{comfort, envelope, fatigue, pipeline, ringmodel, road, setup, spectral, vehicle};
    if let Some(e) = e.downcast_ref::<envelope::Error>() {
        return match e {
            envelope::Error::InvalidParameter { name, .. } => derived(name),
            envelope::Error::InvalidDerived { name, from, .. } => {
                let mut v = from.to_vec();
                v.extend(derived(name));
                v
            }
            envelope::Error::WindowTooLarge { name, .. } => {
                let mut v = derived(name);
                v.extend(SPACING);
                v
            }
            _ => vec![],
        };
    }
    if let Some(e) = e.downcast_ref::<road::Error>() {
        return match e {
            road::Error::InvalidParameter { name, .. } => derived(name),
            // (only `--resample` changes how many samples a file gives)
            road::Error::TooShortToClassify { .. } | road::Error::TooShortForIri { .. } => {
                vec!["resample"]
            }
            // (a later, longer gap is the data's)
            road::Error::ResampleGap { first: true, .. } => vec!["resample"],
            road::Error::EmptyBand { .. } => vec!["n_min", "n_max", "length", "dx"],
            road::Error::Spectral(e) => parameters(e),
            _ => vec![],
        };
    }
    if let Some(e) = e.downcast_ref::<spectral::Error>() {
        return match e {
            spectral::Error::InvalidParameter { name, .. }
            | spectral::Error::TooLarge { name, .. } => derived(name),
            _ => vec![],
        };
    }
    if let Some(e) = e.downcast_ref::<ringmodel::Error>() {
        return match e {
            // (sub-steps per sample: dx / V / dt, the speed counts)
            ringmodel::Error::InvalidOption { name: "dt", .. } => {
                let mut v = derived("dt");
                v.push("speed");
                v
            }
            ringmodel::Error::InvalidOption { name, .. } => derived(name),
            ringmodel::Error::Rk4Unstable { .. } => derived("dt"),
            _ => vec![],
        };
    }
    if let Some(e) = e.downcast_ref::<vehicle::Error>() {
        return match e {
            vehicle::Error::InvalidOption { name, .. } => derived(name),
            vehicle::Error::Rk4Unstable { .. } => derived("dt"),
            _ => vec![],
        };
    }
    if let Some(comfort::Error::InvalidParameter { name, .. }) = e.downcast_ref::<comfort::Error>()
    {
        return derived(name);
    }
    if let Some(fatigue::Error::Parameter { name, .. }) = e.downcast_ref::<fatigue::Error>() {
        return derived(name);
    }
    if let Some(e) = e.downcast_ref::<envsim_fmu::Error>() {
        return match e {
            envsim_fmu::Error::Parameter { name, .. } | envsim_fmu::Error::Input { name, .. } => {
                derived(name)
            }
            _ => vec![],
        };
    }
    if let Some(e) = e.downcast_ref::<setup::Error>() {
        return match e {
            setup::Error::Envelope(e) => parameters(e),
            setup::Error::Ring(e) => parameters(e),
            _ => vec![],
        };
    }
    if let Some(e) = e.downcast_ref::<pipeline::Error>() {
        return match e {
            pipeline::Error::Envelope(e) => parameters(e),
            pipeline::Error::Ring(e) => parameters(e),
            pipeline::Error::TooShort { .. } => vec!["resample"],
            _ => vec![],
        };
    }
    if let Some(e) = e.downcast_ref::<envsim::iri::Error>() {
        return match e {
            envsim::iri::Error::Road(e) => parameters(e),
            envsim::iri::Error::Envelope(e) => parameters(e),
            _ => vec![],
        };
    }
    if let Some(e) = e.downcast_ref::<envsim::car::Error>() {
        return match e {
            envsim::car::Error::Setup(e) => parameters(e),
            envsim::car::Error::Vehicle(e) => parameters(e),
            envsim::car::Error::Envelope(e) => parameters(e),
            _ => vec![],
        };
    }
    vec![]
}

/// `name` and the parameters it is computed from when not given itself:
/// the cam's lengths from the load (and `zeta`, the paper's cam), a road's
/// length in samples from its spacing, the time step from the spacing
/// (`dt = dx / V` unless `--dt`; a speed that makes the step unstable is
/// the run's, a data error with its hint), a sampling rate or spacing from
/// the road input's spacing flags, a comfort window from the rate.
fn derived(name: &'static str) -> Vec<&'static str> {
    let mut v = vec![name];
    v.extend_from_slice(match name {
        "a_e" | "b_e" | "c_e" | "l_s" => &["load", "zeta"],
        // (an obstacle road's length is its lead-in, shape and run-out)
        "length" => &["dx", "lead_in", "lead_out", "wavelength", "cycles"],
        "dt" => &SPACING,
        "dx" | "fs" => &SPACING,
        "tau" => &["fs"],
        _ => &[],
    });
    v
}

/// A value as the command line gave it, echoed short: a number in its
/// shortest round-trip form (`1e308`, never 309 digits), anything else
/// through the one quote rule.
fn echo(raw: &str) -> String {
    match raw.trim().parse::<f64>() {
        Ok(v) => format!("{v:?}"),
        Err(_) => envsim::formats::quote(raw),
    }
}

/// The flags among `names` (argument ids) that the command line set, as
/// `--flag VALUE` in command-line order of the names; empty if none.
fn given(names: &[&str]) -> Vec<String> {
    let mut cmd = crate::Cli::command();
    cmd.build();
    let Ok(mut m) = cmd.clone().try_get_matches_from(std::env::args_os()) else {
        return vec![];
    };
    let mut cmd = cmd;
    while let Some((sub, sm)) = m.subcommand() {
        let Some(c) = cmd.find_subcommand(sub).cloned() else {
            break;
        };
        cmd = c;
        m = sm.clone();
    }
    let mut out: Vec<String> = Vec::new();
    for id in names {
        let Some(arg) = cmd.get_arguments().find(|a| a.get_id() == *id) else {
            continue;
        };
        if m.value_source(id) != Some(ValueSource::CommandLine) {
            continue;
        }
        let Some(long) = arg.get_long() else { continue };
        if *id == "x_scale" && m.try_get_one::<f64>(id).ok().flatten() == Some(&1.0) {
            continue;
        }
        let value = m
            .get_raw(id)
            .map(|vs| {
                vs.map(|v| echo(&v.to_string_lossy()))
                    .collect::<Vec<_>>()
                    .join(" ")
            })
            .unwrap_or_default();
        let flag = if value.is_empty() {
            format!("--{long}")
        } else {
            format!("--{long} {value}")
        };
        if !out.contains(&flag) {
            out.push(flag);
        }
    }
    out
}

/// The flags (with their values) that gave a value the refusal `err` is
/// about, when the command line set any of them: `main`'s report makes the
/// error a usage error, its message `msg` led by those of them it does not
/// show already. `None` when no error of the chain refuses a value, or when
/// none of its values came from a flag.
pub fn flags_refused(err: &anyhow::Error, msg: &str) -> Option<String> {
    let names: Vec<&'static str> = err.chain().flat_map(parameters).collect();
    if names.is_empty() {
        return None;
    }
    let flags = given(&names);
    if flags.is_empty() {
        return None;
    }
    let new: Vec<String> = flags
        .into_iter()
        .filter(|f| !msg.contains(f.as_str()))
        .collect();
    Some(if new.is_empty() {
        msg.to_string()
    } else {
        format!("{}: {msg}", new.join(" "))
    })
}
