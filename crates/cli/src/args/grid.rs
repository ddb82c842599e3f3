//! The grid road input of `--model dec3d` (`filter`, `simulate`): a `.crg` file.

use anyhow::Result;
use envsim::formats::{CrgRoad, read_crg};

use crate::UsageError;
use crate::io::RoadInput;

/// The grid road of `road` (a `.crg` file; standard input and other files
/// are usage errors: the lanes need a grid). The flags of a table's columns
/// and grid (`--x-col`, `--z-col`, `--dx`, `--resample`, ...) do not apply
/// to a grid file and are refused.
pub fn open(road: &RoadInput) -> Result<CrgRoad> {
    let given = [
        ("--x-col", road.x_col.is_some()),
        ("--z-col", road.z_col.is_some()),
        ("--dx", road.dx.is_some()),
        ("--resample", road.resample.is_some()),
        ("--delimiter", road.delimiter.is_some()),
        ("--x-scale", road.x_scale != 1.0),
        ("--z-scale", road.z_scale != 1.0),
        ("--flexible", road.flexible),
        (
            "--format",
            road.format.is_some_and(|f| {
                clap::ValueEnum::to_possible_value(&f).is_none_or(|v| v.get_name() != "crg")
            }),
        ),
    ];
    if let Some((flag, _)) = given.iter().find(|(_, set)| *set) {
        return Err(UsageError(format!(
            "{flag} does not apply to --model dec3d, which reads the grid of a .crg file as it is"
        ))
        .into());
    }
    let input = road.input.as_str();
    if input == "-" || !input.to_ascii_lowercase().ends_with(".crg") {
        return Err(UsageError(format!(
            "--model dec3d needs a grid road file (.crg), got {}",
            if input == "-" {
                "standard input"
            } else {
                input
            }
        ))
        .into());
    }
    Ok(read_crg(input)?)
}

/// The one check of a road input's flags against the input they are
/// given with, for every command that reads a road profile (`filter`,
/// `simulate`, `iri`, `classify`): a flag the input has no use for is
/// refused with exit 2 naming it, never silently dropped.
///
/// - `--from`/`--to` choose the span of an `.rdf` road only;
/// - `--v` picks the long section of a `.crg`/`.rdf` road: a table (CSV)
///   has none;
/// - a field file (`.crg`, `.rdf`) becomes an `x,z` table of its own: the
///   table flags `--x-col`, `--z-col`, `--delimiter`, `--flexible` have no
///   columns to name, and `--dx` (the sampling step of an `.rdf` road) does
///   not apply to a `.crg` road, whose spacing is its grid's (resample it
///   with `--resample`).
pub fn check_input(road: &RoadInput) -> Result<()> {
    road.check_span()?;
    let kind = road
        .options(vec!["z".into()], 0)
        .csv
        .field
        .kind(&road.input);
    let name = clap::ValueEnum::to_possible_value(&kind).map(|v| v.get_name().to_string());
    let input = if road.input == "-" {
        "standard input"
    } else {
        &road.input
    };
    match name.as_deref() {
        Some("csv") | None => {
            if road.v.is_some() {
                return Err(UsageError(format!(
                    "--v picks the long section of a .crg or .rdf road; {input} is a table (CSV)"
                ))
                .into());
            }
        }
        Some(ext) => {
            let given = [
                ("--x-col", road.x_col.is_some()),
                ("--z-col", road.z_col.is_some()),
                ("--delimiter", road.delimiter.is_some()),
                ("--flexible", road.flexible),
                ("--dx", road.dx.is_some() && ext == "crg"),
            ];
            if let Some((flag, _)) = given.iter().find(|(_, set)| *set) {
                let why = if *flag == "--dx" {
                    "it is sampled on its own grid (its u increment)"
                } else {
                    "a road file is read from its own grid, not from table columns"
                };
                return Err(UsageError(format!(
                    "{flag} does not apply to {input}, a .{ext} road: {why}"
                ))
                .into());
            }
        }
    }
    Ok(())
}

/// The flag that set the profile's spacing, with its value, if one did:
/// `--resample`, else `--dx`, else an `--x-scale` other than 1 (which
/// scales the file's spacing).
pub fn spacing_flag(road: &RoadInput) -> Option<(&'static str, f64)> {
    road.resample
        .map(|v| ("--resample", v))
        .or(road.dx.map(|v| ("--dx", v)))
        .or((road.x_scale != 1.0).then_some(("--x-scale", road.x_scale)))
}

/// The one rule for a spacing refused by a library (too fine or too coarse
/// for the computation: the IRI's 2^27-sample lead-in or 0.3 m limit, an
/// envelope window of more than 2^20 samples, a sampling rate that is not
/// finite): when the command line set the spacing ([`spacing_flag`]) it is
/// a usage error (exit 2) naming the flag; a spacing read from the file
/// stays a data error (exit 1). Every command reading a road profile passes
/// its errors through here.
pub fn spacing_refused(road: &RoadInput, e: anyhow::Error) -> anyhow::Error {
    let Some((flag, value)) = spacing_flag(road) else {
        return e;
    };
    let refusal = e.chain().find(|c| refuses_spacing(*c));
    match refusal {
        Some(c) => UsageError(format!(
            "{flag} {value:?}: the spacing it sets is refused: {c}"
        ))
        .into(),
        None => e,
    }
}

/// Whether `e` is a library's refusal of a spacing, also inside the
/// set-up's, the pipeline's and the road crate's wrappers.
fn refuses_spacing(e: &(dyn std::error::Error + 'static)) -> bool {
    use envsim::{envelope, pipeline, road as rd, setup, spectral};
    let env = |e: &envelope::Error| {
        matches!(
            e,
            envelope::Error::WindowTooLarge { .. }
                | envelope::Error::InvalidParameter { name: "dx", .. }
        )
    };
    let spec =
        |e: &spectral::Error| matches!(e, spectral::Error::InvalidParameter { name: "fs", .. });
    if let Some(e) = e.downcast_ref::<envelope::Error>() {
        return env(e);
    }
    if let Some(e) = e.downcast_ref::<spectral::Error>() {
        return spec(e);
    }
    match (
        e.downcast_ref::<rd::Error>(),
        e.downcast_ref::<setup::Error>(),
        e.downcast_ref::<pipeline::Error>(),
    ) {
        (Some(rd::Error::InvalidParameter { name, .. }), _, _) => matches!(*name, "dx" | "fs"),
        (Some(rd::Error::Spectral(e)), _, _) => spec(e),
        (_, Some(setup::Error::Envelope(e)), _) | (_, _, Some(pipeline::Error::Envelope(e))) => {
            env(e)
        }
        _ => false,
    }
}
