//! `envsim rainflow` (cycles or matrices of a CSV column, streamed) and
//! `envsim damage` (Palmgren–Miner damage and the damage-equivalent load).
//! Glue only: the numerics are in `envsim::fatigue`.

use std::io::Write;

use anyhow::{Context, Result};
use envsim::fatigue::{
    Classes, Counter, Cycle, DamageModel, DelSum, Error as FatigueError, Knee, LevelCrossings,
    Matrix, MeanCorrection, Method, Options, ResidueMethod, SnCurve, TurningPoints, add_range_pair,
    from_to, load_spectrum, range_mean, range_pair,
};

use crate::UsageError;
use crate::args::plot::PlotArg;
use crate::io::{ColumnReader, CsvFormat, CsvOut, OutFile};

const RAINFLOW_EXAMPLES: &str = "\
Examples:
  envsim simulate examples/data/road.csv --speed 20 \\
    | envsim rainflow - --column fz
  envsim simulate examples/data/road.csv --speed 20 \\
    | envsim rainflow - --column f_axle --hysteresis 20 --residue repeated
  envsim simulate examples/data/road.csv --speed 20 \\
    | envsim rainflow - --column fz --classes 64 --class-width 200 \\
      --class-offset 0 --matrix from-to

Turning points: the first sample, then each reversal once the signal has
moved back by more than --hysteresis from the running extremum, then the last
extremum; with --classes N --class-width W --class-offset O every value is
first replaced by the midpoint of its class (a value outside [O, O + N*W) is
an error). Four-point rainflow (or --method astm, ASTM E1049-85 5.4.4).
Output: range,mean,count,start,end, one row per cycle as it closes (count 1),
then the residue (--residue half: each range 0.5; repeated: the residue
followed by itself counted again; none). start and end are 0-based indices
of the samples (data rows). --matrix from-to|range-mean|range-pair (needs the
classes) writes the nonzero cells instead: from,to,count / range,mean,count /
range,count (every range class); --matrix level-crossing (needs the classes)
writes level,count: the upward crossings of each interior class boundary by
the turning points (--residue and --method do not apply). Memory: the residue
(and the matrix).";

const DAMAGE_EXAMPLES: &str = "\
Examples:
  envsim simulate examples/data/road.csv --speed 20 \\
    | envsim damage - --column f_axle --k 5 --sd 500 --nd 2e6
  envsim simulate examples/data/road.csv --speed 20 \\
    | envsim damage - --column f_axle --k 5 --sd 500 --nd 2e6 \\
      --knee haibach --mean-correction goodman --su 20000 \\
      --del-m 5 --del-n 1e6 --json

S-N curve on the amplitude S_a = range/2: N = ND (S_a/SD)^-K; --knee
elementary (slope K throughout), original (no damage below SD) or haibach
(slope 2K-1 below SD). --mean-correction goodman|gerber (with --su) or swt
turns each cycle into a fully reversed amplitude. Damage D = sum n/N
(Palmgren-Miner), the cycles counted as `envsim rainflow` counts them (the
same counting flags). --del-m M --del-n N: the damage-equivalent load, the
constant range doing the same damage in N cycles, (sum n range^M / N)^(1/M).";

/// The counting flags shared by `rainflow` and `damage`.
#[derive(Debug, Clone, clap::Args)]
pub struct CountArgs {
    /// Input CSV (`-` or nothing: standard input).
    #[arg(default_value = "-")]
    pub input: String,
    /// The column to count (case-insensitive), e.g. `fz`.
    #[arg(long, short = 'c')]
    pub column: String,
    /// Hysteresis gate H (the column's unit): smaller reversals are ignored.
    #[arg(
        long,
        value_name = "H",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub hysteresis: f64,
    /// Number of classes (with --class-width and --class-offset).
    #[arg(long, value_name = "N", requires_all = ["class_width", "class_offset"])]
    pub classes: Option<usize>,
    /// Width of a class (the column's unit).
    #[arg(
        long,
        value_name = "W",
        requires = "classes",
        allow_negative_numbers = true
    )]
    pub class_width: Option<f64>,
    /// Lower edge of the first class.
    #[arg(
        long,
        value_name = "O",
        requires = "classes",
        allow_negative_numbers = true
    )]
    pub class_offset: Option<f64>,
    /// The residue: none, half (ASTM) or repeated (DIN 45667).
    #[arg(long, default_value = "half")]
    pub residue: String,
    /// Counting method: four-point or astm (three-point, ASTM E1049-85).
    #[arg(long, default_value = "four-point")]
    pub method: String,
}

/// The flag of a library parameter.
fn flag(name: &str) -> &'static str {
    match name {
        "hysteresis" => "--hysteresis",
        "class_count" => "--classes",
        "class_width" => "--class-width",
        "class_offset" => "--class-offset",
        "residue" => "--residue",
        "method" => "--method",
        "k" => "--k",
        "sd" => "--sd",
        "nd" => "--nd",
        "su" => "--su",
        "knee" => "--knee",
        "mean_correction" => "--mean-correction",
        "m" => "--del-m",
        "n_ref" => "--del-n",
        _ => "option",
    }
}

/// A library error about the options, as a usage error naming the flag.
fn usage(e: FatigueError) -> anyhow::Error {
    let msg = match &e {
        FatigueError::Parameter { name, .. } | FatigueError::UnknownName { name, .. } => {
            format!("{}: {e}", flag(name))
        }
        FatigueError::RepeatedWithAstm => {
            "--residue repeated goes with --method four-point (ASTM counts its residue as half cycles)".into()
        }
        FatigueError::MissingSu { correction } => {
            format!("--mean-correction {correction} needs --su S (the ultimate strength)")
        }
        FatigueError::UnusedSu => "--su goes with --mean-correction goodman or gerber".into(),
        other => other.to_string(),
    };
    // (the library's error stays in the chain for the CLI's one rule)
    anyhow::Error::new(e).context(UsageError(msg))
}

impl CountArgs {
    fn options(&self) -> Result<Options> {
        let classes = match self.classes {
            None => None,
            Some(n) => Some(
                Classes::new(
                    n,
                    self.class_width.unwrap_or(f64::NAN),
                    self.class_offset.unwrap_or(f64::NAN),
                )
                .map_err(usage)?,
            ),
        };
        let o = Options {
            hysteresis: self.hysteresis,
            classes,
            residue: self.residue.parse::<ResidueMethod>().map_err(usage)?,
            method: self.method.parse::<Method>().map_err(usage)?,
        };
        o.validate().map_err(usage)?;
        Ok(o)
    }

    /// Counts the column, every cycle to `each` as it closes (then the
    /// residue's). Data errors name the file and line.
    fn count(&self, opts: &Options, mut each: impl FnMut(&Cycle) -> Result<()>) -> Result<()> {
        let mut reader = ColumnReader::open(&self.input, &self.column, &CsvFormat::default())?;
        let mut counter = Counter::new(opts).map_err(usage)?;
        let mut buf: Vec<Cycle> = Vec::new();
        while let Some((line, v)) = reader.next_value()? {
            counter
                .push(v, &mut |c| buf.push(c))
                .with_context(|| format!("{}:{line}: column '{}'", reader.name(), self.column))?;
            for c in buf.drain(..) {
                each(&c)?;
            }
        }
        counter.finish(&mut |c| buf.push(c));
        for c in &buf {
            each(c)?;
        }
        Ok(())
    }

    /// The level crossings of the column on `classes` (streamed: the
    /// turning points go to the counts as they are confirmed).
    fn crossings(&self, opts: &Options, classes: &Classes) -> Result<LevelCrossings> {
        let mut reader = ColumnReader::open(&self.input, &self.column, &CsvFormat::default())?;
        let mut tp = TurningPoints::new(opts).map_err(usage)?;
        let mut lc = LevelCrossings::new(classes);
        while let Some((line, v)) = reader.next_value()? {
            tp.push(v, &mut |p| lc.push(p))
                .with_context(|| format!("{}:{line}: column '{}'", reader.name(), self.column))?;
        }
        tp.finish(&mut |p| lc.push(p));
        Ok(lc)
    }
}

/// Arguments of `envsim rainflow`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = RAINFLOW_EXAMPLES)]
pub struct RainflowArgs {
    /// Input and counting options.
    #[command(flatten)]
    pub count: CountArgs,
    /// Write a matrix on the classes instead of the cycles: from-to,
    /// range-mean or range-pair.
    #[arg(long, value_name = "KIND")]
    pub matrix: Option<String>,
    /// Output CSV (default: standard output).
    #[arg(long, short = 'o')]
    pub output: Option<String>,
    /// The figure: the load spectrum (cycles), or the matrix as a heat map.
    /// A load spectrum holds every cycle's range in memory.
    #[command(flatten)]
    pub plot: PlotArg,
}

enum Kind {
    FromTo,
    RangeMean,
    RangePair,
    LevelCrossing,
}

/// Runs `envsim rainflow`.
pub fn run_rainflow(args: RainflowArgs) -> Result<()> {
    let opts = args.count.options()?;
    let kind = match args.matrix.as_deref() {
        None => None,
        Some("from-to") => Some(Kind::FromTo),
        Some("range-mean") => Some(Kind::RangeMean),
        Some("range-pair") => Some(Kind::RangePair),
        Some("level-crossing") => Some(Kind::LevelCrossing),
        Some(other) => {
            return Err(UsageError(format!(
                "--matrix: unknown '{other}' (expected from-to, range-mean, range-pair or level-crossing)"
            ))
            .into());
        }
    };
    let Some(kind) = kind else {
        return write_cycles(&args, &opts);
    };
    let Some(classes) = opts.classes else {
        return Err(UsageError(
            "--matrix needs the classes: --classes N --class-width W --class-offset O".into(),
        )
        .into());
    };
    if let Kind::LevelCrossing = kind {
        return write_crossings(&args, &opts, &classes);
    }
    let mut m: Matrix = match kind {
        Kind::FromTo => from_to(&[], &classes),
        _ => range_mean(&[], &classes),
    };
    let mut pair = range_pair(&[], &classes);
    args.count.count(&opts, |c| {
        match kind {
            Kind::FromTo => m.add_from_to(c, &classes),
            Kind::RangeMean => m.add_range_mean(c, &classes),
            Kind::RangePair | Kind::LevelCrossing => add_range_pair(&mut pair, c, &classes),
        }
        Ok(())
    })?;
    let inputs = [args.count.input.as_str()];
    match kind {
        Kind::RangePair => {
            args.plot.write(|| {
                let cum = cumulative(&pair);
                envsim::plots::load_spectrum_figure(&cum, &args.count.column)
            })?;
            let mut out = CsvOut::create(args.output.as_deref(), &inputs, &["range", "count"])?;
            for (r, n) in &pair {
                out.row(&[*r, *n])?;
            }
            out.finish()
        }
        _ => {
            let (title, header) = match kind {
                Kind::FromTo => ("From-to matrix", ["from", "to", "count"]),
                _ => ("Range-mean matrix", ["range", "mean", "count"]),
            };
            let c = &args.count.column;
            args.plot.write(|| {
                let (y, x) = (
                    format!("{} of {c}", header[0]),
                    format!("{} of {c}", header[1]),
                );
                envsim::plots::matrix_figure(&m, title, &x, &y)
            })?;
            let mut out = CsvOut::create(args.output.as_deref(), &inputs, &header)?;
            for (i, r) in m.rows.iter().enumerate() {
                for (j, col) in m.cols.iter().enumerate() {
                    let n = m.get(i, j);
                    if n > 0.0 {
                        out.row(&[*r, *col, n])?;
                    }
                }
            }
            out.finish()
        }
    }
}

/// `envsim rainflow --matrix level-crossing`: `level,count`, and with
/// `--plot` the crossings against the level.
fn write_crossings(args: &RainflowArgs, opts: &Options, classes: &Classes) -> Result<()> {
    for (flag, value, default) in [
        ("--residue", &args.count.residue, "half"),
        ("--method", &args.count.method, "four-point"),
    ] {
        if value != default {
            return Err(UsageError(format!(
                "{flag} does not apply to --matrix level-crossing (the crossings of the turning points)"
            ))
            .into());
        }
    }
    let lc = args.count.crossings(opts, classes)?.counts();
    args.plot.write(|| {
        let pts: Vec<(f64, f64)> = lc.iter().map(|&(l, n)| (l, n as f64)).collect();
        envsim::plots::level_crossing_figure(&pts, &args.count.column)
    })?;
    let inputs = [args.count.input.as_str()];
    let mut out = CsvOut::create(args.output.as_deref(), &inputs, &["level", "count"])?;
    for (l, n) in &lc {
        out.row(&[*l, *n as f64])?;
    }
    out.finish()
}

/// The load spectrum of a range histogram.
fn cumulative(pair: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut total = 0.0;
    let mut out = Vec::new();
    for &(r, n) in pair.iter().rev() {
        total += n;
        if n > 0.0 {
            out.push((r, total));
        }
    }
    out
}

fn write_cycles(args: &RainflowArgs, opts: &Options) -> Result<()> {
    let mut out = CsvOut::create(
        args.output.as_deref(),
        &[&args.count.input],
        &["range", "mean", "count", "start", "end"],
    )?;
    let mut ranges: Vec<Cycle> = Vec::new();
    let keep = args.plot.plot.is_some();
    let (mut line, mut buf) = (Vec::with_capacity(96), ryu::Buffer::new());
    args.count.count(opts, |c| {
        if keep {
            ranges.push(*c);
        }
        // Indices as integers, the rest as CsvOut writes numbers.
        line.clear();
        crate::io::out::format_row(&mut line, &mut buf, &[c.range(), c.mean(), c.count])
            .map_err(|_| anyhow::anyhow!("internal: a non-finite cycle"))?;
        line.pop();
        writeln!(line, ",{},{}", c.start, c.end)?;
        out.formatted_rows(&line, 1)
    })?;
    args.plot.write(|| {
        envsim::plots::load_spectrum_figure(&load_spectrum(&ranges), &args.count.column)
    })?;
    out.finish()
}

/// Arguments of `envsim damage`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = DAMAGE_EXAMPLES)]
pub struct DamageArgs {
    /// Input and counting options.
    #[command(flatten)]
    pub count: CountArgs,
    /// Slope k of the S-N curve (5: welded steel; 8: forged parts).
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub k: f64,
    /// Amplitude at the knee, S_D (the column's unit).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub sd: f64,
    /// Cycles to failure at the knee, N_D.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub nd: f64,
    /// The curve below the knee: elementary, original or haibach.
    #[arg(long, default_value = "elementary")]
    pub knee: String,
    /// Mean-stress correction: goodman, gerber (both with --su) or swt.
    #[arg(long, value_name = "KIND")]
    pub mean_correction: Option<String>,
    /// Ultimate strength for --mean-correction goodman or gerber.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub su: Option<f64>,
    /// Slope m of the damage-equivalent load (with --del-n).
    #[arg(
        long,
        value_name = "M",
        requires = "del_n",
        allow_negative_numbers = true
    )]
    pub del_m: Option<f64>,
    /// Reference cycles of the damage-equivalent load (with --del-m).
    #[arg(
        long,
        value_name = "N",
        requires = "del_m",
        allow_negative_numbers = true
    )]
    pub del_n: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The figure: the load spectrum (holds every cycle's range in memory).
    #[command(flatten)]
    pub plot: PlotArg,
}

/// Runs `envsim damage`.
pub fn run_damage(args: DamageArgs) -> Result<()> {
    let opts = args.count.options()?;
    let knee: Knee = args.knee.parse().map_err(usage)?;
    let model = DamageModel {
        curve: SnCurve::new(args.k, args.sd, args.nd, knee).map_err(usage)?,
        mean_correction: MeanCorrection::from_name(args.mean_correction.as_deref(), args.su)
            .map_err(usage)?,
    };
    let mut del = match (args.del_m, args.del_n) {
        (Some(m), Some(n)) => Some(DelSum::new(m, n).map_err(usage)?),
        _ => None,
    };
    let (mut d, mut n) = (0.0, 0.0);
    let mut kept: Vec<Cycle> = Vec::new();
    let keep = args.plot.plot.is_some();
    let name = crate::io::display_name(&args.count.input);
    args.count.count(&opts, |c| {
        model
            .add(&mut d, c)
            .with_context(|| format!("{name}: column '{}'", args.count.column))?;
        if let Some(s) = &mut del {
            s.add(c);
        }
        n += c.count;
        if keep {
            kept.push(*c);
        }
        Ok(())
    })?;
    args.plot
        .write(|| envsim::plots::load_spectrum_figure(&load_spectrum(&kept), &args.count.column))?;
    let del_value = del.map(|s| s.value()).transpose()?;
    let d = envsim::fatigue::finite("damage", d)?;
    let mut out = OutFile::create(None, &[])?;
    if args.json {
        let v = serde_json::json!({
            "damage": d,
            "del": del_value,
            "cycles": n,
            "column": args.count.column,
            "k": args.k, "sd": args.sd, "nd": args.nd, "knee": args.knee,
            "mean_correction": args.mean_correction, "su": args.su,
            "del_m": args.del_m, "del_n": args.del_n,
            "hysteresis": opts.hysteresis,
            "classes": opts.classes.map(|c| (c.count(), c.width(), c.offset())),
            "residue": args.count.residue, "method": args.count.method,
        });
        writeln!(out, "{v}")?;
    } else {
        writeln!(out, "damage  {d:?}")?;
        if let Some(v) = del_value {
            writeln!(
                out,
                "del     {v:?}  (m = {:?}, n_ref = {:?})",
                args.del_m.unwrap_or_default(),
                args.del_n.unwrap_or_default()
            )?;
        }
        writeln!(out, "cycles  {n:?}")?;
    }
    out.commit()
}
