//! `envsim filter`: a road profile through an envelope model, streamed.
//! Glue only: the filters are `envsim::envelope`.

use std::collections::VecDeque;

use anyhow::{Context, Result};
use envsim::envelope::{Envelope, ModelKind};
use envsim::plots::filter_figure;

use crate::UsageError;
use crate::args::envelope::EnvelopeArgs;
use crate::args::plot::PlotArg;
use crate::io::{CsvOut, ProfileReader, RoadInput};

/// Rows per block of `--threads` by default.
const DEFAULT_BLOCK: u32 = 65536;

const EXAMPLES: &str = "\
Examples:
  envsim filter examples/data/road.csv --model dec
  envsim filter examples/data/road.csv --model rwf --radius 0.3 -o out-rwf.csv
  envsim filter examples/data/road.csv --model dec --load 3000   # cam at 3 kN
  envsim filter examples/data/road.csv --model dec --contact-length paper
  envsim filter examples/data/road.csv --model dec --a-e 0.45 --c-e 2 --l-s 0.1
  envsim road step --height 0.01 --dx 0.001 | tail -n +2 | cut -d, -f2 \\
    | envsim filter - --dx 0.001 --model rwf     # heights alone, no header
  envsim filter examples/data/road.csv --x-col x --z-col z --resample 0.01
  envsim road iso8608 --class D --length 200 --dx 0.005 --seed 1 \\
    | envsim filter - --model dec
  envsim filter examples/data/road.csv --model dec -o out-eff.csv \\
    --plot out-eff.svg

Output: CSV x,z,w,beta, one row per input row (per grid point with
--resample): the input's x and z, the effective height w (m) and slope
beta = dw/dx (-).
SCP: w = z.
RWF: w[i] = max over |j dx| <= R of z[i+j] + sqrt(R^2 - (j dx)^2) - R.
DEC: one cam
  h[i] = max over |j dx| <= a_e of z[i+j] + b_e (1 - |j dx/a_e|^c_e)^(1/c_e) - b_e,
two cams l_s apart:
  w = (h(x + l_s/2) + h(x - l_s/2))/2, beta = (h(x + l_s/2) - h(x - l_s/2))/l_s.
Samples beyond the profile ends do not exist; a flat road stays flat.
TNO cam (MF-Swift .tir, 205/60 R15):
  a_e = 1.4634 R0, b_e = 0.9551 R0, c_e = 1.5257, l_s = 0.8328 * 2a,
  a = R0 (0.7308 rho/R0 + 0.6715 sqrt(rho/R0)), rho = Fz/209651.5.
Paper cam (seed paper eqs. 8, 9, 13):
  a = -1.26e-11 Fz^2 + 2.98e-6 Fz + 0.0317, a_e = R0 - zeta a, l_s = 2 a zeta.
From standard input or a pipe the output streams: SCP a row behind the
input, RWF and DEC at most 4096 rows plus the window behind (the batch
filter on blocks of the stream); memory does not grow with the input.";

/// Arguments of `envsim filter`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = EXAMPLES)]
pub struct FilterArgs {
    /// The road profile to read.
    #[command(flatten)]
    pub road: RoadInput,
    /// The envelope model and its options.
    #[command(flatten)]
    pub envelope: EnvelopeArgs,
    /// DEC wheel load Fz, N [default: 4000 (FNOMIN) with tno, 2500 with paper].
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub load: Option<f64>,
    /// Threads: N > 1 reads ahead N blocks, filters them in parallel (each with
    /// the window's halo of its neighbours) and writes them in order; the
    /// output is byte-identical to --threads 1, which streams (RWF and DEC a
    /// block of 4096 rows at a time; a regular file: block by block)
    /// [default: all cores for a regular file; 1 for standard input and
    /// pipes, where rows leave as soon as they are known].
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    pub threads: Option<u32>,
    /// Rows per block with --threads > 1 (memory is a few times threads x block rows).
    #[arg(long, default_value_t = DEFAULT_BLOCK, value_parser = clap::value_parser!(u32).range(1..))]
    pub block: u32,
    /// Output CSV (default: standard output). Written to a temporary file and
    /// renamed when complete, so a failed run leaves no partial result. With a
    /// .crg input and a .crg output, every long section is enveloped and the
    /// result written as a CRG on the same grid (the input's encoding).
    #[arg(long, short = 'o')]
    pub output: Option<String>,
    /// The figure (road and effective road, and the slope, over x). It holds
    /// the four columns in memory (32 bytes per row).
    #[command(flatten)]
    pub plot: PlotArg,
    /// Tyre property file (.tir): R0, the DEC cam (ELLIPS_*) and its contact
    /// length (Q_RA1, Q_RA2, VERTICAL_STIFFNESS, FNOMIN) from the file.
    #[arg(long, value_name = "FILE.tir")]
    pub tir: Option<String>,
}

/// Runs `envsim filter`.
pub fn run(args: FilterArgs) -> Result<()> {
    crate::args::grid::check_input(&args.road)?;
    // The options first (usage errors before any reading), then the grid.
    let mut spec = args.envelope.spec(args.load);
    if let Some(path) = &args.tir {
        let tir = crate::args::tyre::read_tir(path)?;
        for n in envsim::setup::envelope_with_tir(&mut spec, &tir)? {
            crate::note(format_args!("{n}"));
        }
    }
    let crg_out = args
        .output
        .as_deref()
        .filter(|o| o.to_ascii_lowercase().ends_with(".crg"));
    // What a whole-grid output or the lanes do not use is refused.
    let whole = spec.model == ModelKind::Dec3d || crg_out.is_some();
    let what = if spec.model == ModelKind::Dec3d {
        "--model dec3d (one wheel's lanes, written as CSV)"
    } else {
        "a .crg output (the whole grid, written at once)"
    };
    if let (Some(out), ModelKind::Dec3d) = (crg_out, spec.model) {
        return Err(UsageError(format!(
            "-o {out}: a CRG output is the effective road of every long section (--model scp, \
             rwf or dec); --model dec3d gives one wheel's lanes, written as CSV"
        ))
        .into());
    }
    for (flag, given) in [
        ("--plot", args.plot.plot.is_some()),
        ("--threads", args.threads.is_some()),
        ("--block", args.block != DEFAULT_BLOCK),
    ] {
        if whole && given {
            return Err(UsageError(format!("{flag} does not apply to {what}")).into());
        }
    }
    if spec.model == ModelKind::Dec3d {
        return crate::dec3d::filter(&args.road, &spec, args.output.as_deref());
    }
    let model = spec.model()?;
    let model_name = model.name();
    if let Some(out) = crg_out {
        return filter_crg(&args.road.input, out, model);
    }
    let mut reader = ProfileReader::open(&args.road.input, &args.road.road_options())?;
    let name = reader.name().to_string();
    let env = Envelope::new(model, reader.dx()).with_context(|| name.clone())?;

    let out = CsvOut::create(
        args.output.as_deref(),
        &[&args.road.input],
        &["x", "z", "w", "beta"],
    )?;
    // By default all cores for a regular file; a pipe or terminal streams
    // row by row, so that rows leave as soon as they are known. A plot needs
    // the columns, which the row-by-row stream collects.
    let input_is_file =
        args.road.input != "-" && std::fs::metadata(&args.road.input).is_ok_and(|m| m.is_file());
    let threads = match args.threads {
        Some(t) => t as usize,
        None if input_is_file => std::thread::available_parallelism().map_or(1, |n| n.get()),
        None => 1,
    };
    // A regular file goes in blocks even on one thread: the batch dilation
    // costs a fraction of the stream's per sample, and the block reader's
    // splitter less than the row-by-row reader.
    let in_blocks = threads > 1 || input_is_file;
    if in_blocks && args.plot.plot.is_none() {
        return crate::blocks::filter_blocks(&env, &mut reader, out, threads, args.block as usize);
    }
    let mut cols = args.plot.plot.is_some().then(Columns::default);
    filter_stream(&env, &mut reader, out, cols.as_mut())?;
    args.plot.write(|| {
        let c = cols.unwrap_or_default();
        filter_figure(&c.x, &c.z, &c.w, &c.beta, model_name)
    })
}

/// Every long section of a CRG road through the envelope, written as a CRG
/// on the same grid ([`envsim::setup::effective_crg`]), in the input's encoding.
fn filter_crg(input: &str, output: &str, model: envsim::envelope::Model) -> Result<()> {
    if !input.to_ascii_lowercase().ends_with(".crg") {
        return Err(UsageError(format!(
            "-o {output}: a CRG output needs a .crg input (got {input})"
        ))
        .into());
    }
    let same = std::fs::canonicalize(input)
        .ok()
        .zip(std::fs::canonicalize(output).ok());
    if same.is_some_and(|(a, b)| a == b) {
        return Err(UsageError(format!("-o {output} would overwrite the input")).into());
    }
    let road = envsim::formats::read_crg(input)?;
    let env = Envelope::new(model, road.grid.du).with_context(|| input.to_string())?;
    let grid = envsim::setup::effective_crg(&road, &env).with_context(|| input.to_string())?;
    envsim::formats::write_crg(output, &grid, road.encoding)?;
    Ok(())
}

/// The columns kept for `--plot`.
#[derive(Debug, Default)]
struct Columns {
    x: Vec<f64>,
    z: Vec<f64>,
    w: Vec<f64>,
    beta: Vec<f64>,
}

fn filter_stream(
    env: &Envelope,
    reader: &mut ProfileReader,
    mut out: CsvOut,
    mut cols: Option<&mut Columns>,
) -> Result<()> {
    let name = reader.name().to_string();
    let mut emit = |row: [f64; 4], out: &mut CsvOut| -> Result<()> {
        if let Some(c) = cols.as_deref_mut() {
            c.x.push(row[0]);
            c.z.push(row[1]);
            c.w.push(row[2]);
            c.beta.push(row[3]);
        }
        out.row(&row)
    };
    // RWF and DEC: the batch kernel on blocks of the stream, rows leave a
    // block at a time (at most `STREAM_BLOCK` rows plus the window after
    // they came in). SCP has no kernel: row by row, a row behind.
    let mut stream = Rows::new(env).map_err(|e| anyhow::anyhow!("{name}: {e}"))?;
    // (x, z) of the rows whose outputs are still in the stream: O(latency).
    let mut pending: VecDeque<(f64, f64)> = VecDeque::with_capacity(stream.latency() + 2);
    let mut ready = Vec::with_capacity(envsim::envelope::STREAM_BLOCK);
    while let Some(row) = reader.next_row()? {
        let z = row.v[0];
        stream
            .push(z, &mut ready)
            .map_err(|e| anyhow::anyhow!("{name}:{}: {e}", row.line))?;
        pending.push_back((row.x, z));
        for (w, beta) in ready.drain(..) {
            let (x, z) = pending.pop_front().expect("a row per output");
            emit([x, z, w, beta], &mut out)?;
        }
    }
    envsim::pipeline::enough_samples(stream.pushed()).with_context(|| name.clone())?;
    for (w, beta) in stream.finish() {
        let (x, z) = pending.pop_front().expect("a row per output");
        emit([x, z, w, beta], &mut out)?;
    }
    out.finish()
}

/// The stream of `filter_stream`: the incremental envelope for SCP (an
/// output per row, one row behind), the batch kernel in blocks otherwise.
enum Rows {
    Each(envsim::envelope::Stream),
    Blocks(envsim::envelope::BlockStream),
}

impl Rows {
    fn new(env: &Envelope) -> Result<Rows, envsim::envelope::Error> {
        Ok(if env.half_width() == 0 {
            Rows::Each(env.stream())
        } else {
            Rows::Blocks(env.block_stream(envsim::envelope::STREAM_BLOCK)?)
        })
    }

    fn latency(&self) -> usize {
        match self {
            Rows::Each(_) => 1,
            Rows::Blocks(s) => s.latency(),
        }
    }

    fn push(&mut self, z: f64, out: &mut Vec<(f64, f64)>) -> Result<(), envsim::envelope::Error> {
        match self {
            Rows::Each(s) => s.push_chunk(&[z], out),
            Rows::Blocks(s) => s.push_chunk(&[z], out),
        }
    }

    fn pushed(&self) -> usize {
        match self {
            Rows::Each(s) => s.pushed(),
            Rows::Blocks(s) => s.pushed(),
        }
    }

    fn finish(&mut self) -> Vec<(f64, f64)> {
        match self {
            Rows::Each(s) => s.finish(),
            Rows::Blocks(s) => s.finish(),
        }
    }
}
