//! CSV input and output shared by the subcommands.
//!
//! # Input
//! * `-` (or no path) is standard input; anything else is a file path.
//! * `#` starts a comment line (the last line too, without a line break);
//!   blank lines are skipped; fields are trimmed.
//! * Lines end in `\n`, `\r\n` or `\r` alone (mixed in one file too); the
//!   LINE of an error is the bad row's own 1-based line in the file, comment
//!   and blank lines counted (`lines`).
//! * The delimiter is `,`, `;` or a tab (`--delimiter`); when not given it is
//!   detected from the first non-comment line: `;` if it has one (decimal-comma
//!   files), a tab if it has tabs (and at most one comma, a decimal comma, between
//!   two tabs), else `,`. The decimal separator
//!   is `.`; in a `;`- or tab-delimited file a decimal comma (`1,5`) is read too.
//! * Every row has the first row's field count (`--flexible` accepts ragged
//!   rows); a line longer than 1 MiB is an error.
//! * The first record is a header when any of its fields is not a number.
//!   Columns are found by name, case-insensitively.
//! * A file without a header is read by position: `x` then the value columns
//!   (`x,z` for a road), or the value column alone when there is a single column
//!   and the spacing is given with `--dx`.
//! * `--x-scale` and `--z-scale` multiply the x column and the height column
//!   as they are read (`--z-scale 0.001` for a file in mm); `--dx` is in m.
//! * When the file has an `x` column, the spacing comes from it; `--dx` is used
//!   only when there is none (then `x = x0 + i*dx` with `x0 = 0`).
//! * The spacing of a CSV profile is the difference of its first two x values
//!   as read (in f64: `730.01 - 730` is `0.009999999999990905`, within 1e-12 of
//!   0.01; the kernel is sampled at that spacing). A field file's rows are on
//!   its grid and its spacing is the grid's (`ProfileReader::prime`).
//! * `x` must increase strictly and uniformly: a spacing within `1e-6*dx` of the
//!   first one is the same spacing. With `--resample DX` any strictly
//!   increasing `x` is accepted and the values are linearly interpolated onto the
//!   grid `x0 + k*DX` up to the last `x` (`envsim::road::Resampler`; one gap may
//!   give at most 1e7 grid points).
//! * Every problem is reported as `FILE:LINE: problem` and ends the run with
//!   exit code 1; nothing is silently dropped, non-finite numbers are refused;
//!   input text echoed in a message is escaped and cut to about 100 bytes.
//!
//! # Output
//! See [`out`]: atomic files, FIFOs and devices written through, the input
//! never overwritten. A header row, then rows of numbers written in the
//! shortest form that reads back to the same `f64` (ryu).

mod blockread;
mod fastrows;
mod field;
#[cfg(test)]
mod fuzz;
mod lines;
pub mod out;
mod profile;
mod record;
mod records;
mod table;
#[cfg(test)]
mod tests;

use std::io::IsTerminal;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

pub use out::{CsvOut, OutFile};
pub use profile::{ColumnReader, ProfileOptions, ProfileReader};
pub use table::{CsvFormat, MissingColumn};

/// Set by a subcommand that draws its own progress bar (`simulate` counts
/// integration steps, `crate::budget`): the readers then draw none.
static OWN_PROGRESS: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
/// Whether that subcommand's rows go to a terminal (no bar is drawn then:
/// it would be torn by the rows).
static ROWS_TO_TERMINAL: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Called by a subcommand that shows its own progress, before it opens its
/// input, with its `-o`: the byte bar of [`progress`] stays hidden.
pub fn own_progress(output: Option<&str>) {
    use std::sync::atomic::Ordering::Relaxed;
    OWN_PROGRESS.store(true, Relaxed);
    let to_stdout = matches!(output, None | Some("-"));
    ROWS_TO_TERMINAL.store(to_stdout && std::io::stdout().is_terminal(), Relaxed);
}

/// Whether the rows go to a terminal (see [`own_progress`]).
pub fn rows_to_terminal() -> bool {
    ROWS_TO_TERMINAL.load(std::sync::atomic::Ordering::Relaxed)
}

/// A progress bar over `total_bytes` on stderr, hidden unless stderr is a
/// terminal (so pipelines and logs stay clean) and hidden with `--quiet` (or
/// after [`own_progress`]).
pub fn progress(total_bytes: Option<u64>) -> ProgressBar {
    if crate::quiet()
        || OWN_PROGRESS.load(std::sync::atomic::Ordering::Relaxed)
        || !std::io::stderr().is_terminal()
    {
        return ProgressBar::hidden();
    }
    let bar = match total_bytes {
        Some(n) => {
            let bar = ProgressBar::with_draw_target(Some(n), ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] {wide_bar} {bytes}/{total_bytes} ({eta})",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar
        }
        None => {
            let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
            bar.set_style(
                ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bytes} read")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            );
            bar
        }
    };
    bar.enable_steady_tick(Duration::from_millis(200));
    bar
}

/// The display name of an input path (`<stdin>` for `-`).
pub fn display_name(path: &str) -> String {
    if path == "-" {
        "<stdin>".to_string()
    } else {
        table::escape(path.as_bytes())
    }
}

/// Parses `--delimiter`: `,`, `;`, `tab` (or `\t`, a tab character).
fn parse_delimiter(s: &str) -> Result<u8, String> {
    match s {
        "," => Ok(b','),
        ";" => Ok(b';'),
        "tab" | "\\t" | "\t" => Ok(b'\t'),
        other => Err(format!("expected ',', ';' or 'tab', got '{other}'")),
    }
}

/// The road-profile input options shared by `filter`, `simulate` and
/// `classify` (flattened into their arguments).
#[derive(Debug, Clone, clap::Args)]
pub struct RoadInput {
    /// Input CSV (`-` or nothing: standard input).
    #[arg(default_value = "-")]
    pub input: String,
    /// Name of the x column [default: x].
    #[arg(long, value_name = "NAME")]
    pub x_col: Option<String>,
    /// Name of the height column of a raw road [default: z].
    #[arg(long, value_name = "NAME")]
    pub z_col: Option<String>,
    /// Spacing, m, for input without an x column.
    #[arg(long, value_name = "DX")]
    pub dx: Option<f64>,
    /// Resample onto a uniform grid of this spacing, m (linear interpolation).
    #[arg(long, value_name = "DX")]
    pub resample: Option<f64>,
    /// Field delimiter: ',', ';' or 'tab' [default: detected from the first line].
    #[arg(long, value_name = "D", value_parser = parse_delimiter)]
    pub delimiter: Option<u8>,
    /// Factor from the x column's unit to m (e.g. 0.001 for mm).
    #[arg(long, value_name = "F", default_value_t = 1.0)]
    pub x_scale: f64,
    /// Factor from the height column's unit to m (e.g. 0.001 for mm).
    #[arg(long, value_name = "F", default_value_t = 1.0)]
    pub z_scale: f64,
    /// Accept rows with another number of fields than the first row.
    #[arg(long)]
    pub flexible: bool,
    /// Input format [default: from the extension: .crg, .rdf, else csv].
    #[arg(long, value_enum)]
    pub format: Option<field::RoadFormat>,
    /// Lateral position of the long section of a .crg/.rdf road, m (v > 0
    /// left of the reference line; on a two-track .rdf road v >= 0 reads
    /// Z_left, v < 0 Z_right) [default: 0].
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    pub v: Option<f64>,
    /// First x of an .rdf road to read, m [default: the road's start; a far
    /// flat lead-in is left out, with a note].
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    pub from: Option<f64>,
    /// Last x of an .rdf road to read, m [default: the road's end, a far
    /// flat run-out left out; required for a flat road].
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    pub to: Option<f64>,
}

impl RoadInput {
    /// `--from`/`--to` are for `.rdf` roads: refused (exit 2) for others,
    /// also on the paths that read a `.crg` road without [`ProfileReader`].
    pub fn check_span(&self) -> anyhow::Result<()> {
        let field = self.options(vec!["z".into()], 0).csv.field;
        field.refuse_span(field.kind(&self.input))
    }

    /// The options of a road profile (`x` and the height column).
    pub fn road_options(&self) -> ProfileOptions {
        let z = self.z_col.clone().unwrap_or_else(|| "z".to_string());
        self.options(vec![z], 0)
    }

    /// Options reading `value_cols` (the first is the height, scaled by
    /// `--z-scale`), of which the last `optional_cols` may be absent.
    pub fn options(&self, value_cols: Vec<String>, optional_cols: usize) -> ProfileOptions {
        let field = field::FieldRead {
            format: self.format,
            v: self.v.unwrap_or(0.0),
            dx: self.dx,
            from: self.from,
            to: self.to,
        };
        // A field file is read as an `x,z` table: its columns, its own spacing.
        let is_field = field.kind(&self.input) != field::RoadFormat::Csv;
        let mut value_cols = value_cols;
        if is_field {
            value_cols[0] = "z".into();
        }
        ProfileOptions {
            x_col: if is_field { None } else { self.x_col.clone() },
            value_cols,
            optional_cols,
            dx: if is_field { None } else { self.dx },
            resample: self.resample,
            csv: CsvFormat {
                delimiter: self.delimiter,
                flexible: self.flexible,
                field,
            },
            x_scale: self.x_scale,
            z_scale: self.z_scale,
        }
    }
}
