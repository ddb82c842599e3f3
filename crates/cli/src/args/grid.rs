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
