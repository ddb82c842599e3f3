//! `envsim comfort` (ISO 2631-1 metrics of an acceleration column) and
//! `envsim weight` (the weighted signal). Glue only: the numerics are in
//! `envsim::comfort`.

use std::io::Write;

use anyhow::{Context, Result};
use envsim::comfort::{Axis, Comfort, Field, Filter, Weighting};
use envsim::plots::comfort::{running_rms_figure, weighting_figure};
use envsim::spectral::{Welch, WelchConfig};

use crate::UsageError;
use crate::args::plot::PlotArg;
use crate::io::{ColumnReader, CsvFormat, CsvOut, ProfileOptions, ProfileReader};

const COMFORT_EXAMPLES: &str = "\
Examples:
  envsim simulate examples/data/road.csv --speed 20 --preset quarter-car \\
    | envsim comfort - --column a_body
  envsim simulate examples/data/road.csv --speed 20 --preset quarter-car \\
    | envsim comfort - --column a_body --json
  envsim simulate examples/data/road.csv --speed 20 --preset quarter-car \\
    | envsim comfort - --column a_rim --weighting wb --tau 0.5

Metrics (ISO 2631-1:1997 section 6, weightings as ISO 8041-1:2017): weighted
r.m.s. a_w, VDV, MTVV of the linear and the exponential running r.m.s.
(integration time --tau), crest factor, MTVV/a_w and VDV/(a_w T^1/4), the
Annex C comfort reaction of a_w, MSDV (the same input weighted by Wf), and
A(8) = k a_w were the record's vibration to last 8 h a day (k = 1.4 for x and
y, 1 for z: --axis) against the EU action/limit values 0.5/1.15 m/s^2.
--axis also picks the weighting (z: Wk, x and y: Wd) unless --weighting is
given. Without --fs the sampling rate is 1/dt of the uniformly spaced time
column (--t-col, default t). The input is streamed: memory stays O(tau fs).";

const WEIGHT_EXAMPLES: &str = "\
Examples:
  envsim simulate examples/data/road.csv --speed 20 --preset quarter-car \\
    | envsim weight - --column a_body --weighting wk

Writes t,<column>_w (with --fs and no time column: the sample index / fs as t),
the column filtered by the weighting's digital realisation (within 0.5 % and
1 degree of the ISO 8041-1 analog definition up to fs/10), streamed, the
filter starting at rest. --plot draws the Welch PSDs before and after with
the weighting curve.";

/// The input signal: a column, and where its sampling rate comes from.
#[derive(Debug, clap::Args)]
pub struct SignalArgs {
    /// Input CSV (`-` or nothing: standard input).
    #[arg(default_value = "-")]
    pub input: String,
    /// The acceleration column (m/s², case-insensitive), e.g. `a_body`.
    #[arg(long, short = 'c')]
    pub column: String,
    /// Sampling rate in Hz (the input needs no time column).
    #[arg(long)]
    pub fs: Option<f64>,
    /// Name of the time column that gives fs when --fs is not given.
    #[arg(long, default_value = "t")]
    pub t_col: String,
}

/// Arguments of `envsim comfort`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = COMFORT_EXAMPLES)]
pub struct ComfortArgs {
    /// The signal.
    #[command(flatten)]
    pub signal: SignalArgs,
    /// Frequency weighting: wk, wd, wf, wc, we, wj, wb, wm (default: by --axis).
    #[arg(long, short = 'w')]
    pub weighting: Option<String>,
    /// Axis of the seat: z (Wk, k = 1), x or y (Wd, k = 1.4).
    #[arg(long, default_value = "z")]
    pub axis: String,
    /// Integration time of the running r.m.s., s.
    #[arg(long, default_value_t = 1.0)]
    pub tau: f64,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Also write the linear running r.m.s. as t,a_w_running to this CSV.
    #[arg(long, value_name = "OUT.csv")]
    pub running: Option<String>,
    /// The figure (running r.m.s. with MTVV marked).
    #[command(flatten)]
    pub plot: PlotArg,
}

/// Arguments of `envsim weight`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = WEIGHT_EXAMPLES)]
pub struct WeightArgs {
    /// The signal.
    #[command(flatten)]
    pub signal: SignalArgs,
    /// Frequency weighting: wk, wd, wf, wc, we, wj, wb, wm.
    #[arg(long, short = 'w')]
    pub weighting: String,
    /// Output CSV (default: standard output).
    #[arg(long, short = 'o')]
    pub output: Option<String>,
    /// The figure (PSD before and after, and the weighting curve).
    #[command(flatten)]
    pub plot: PlotArg,
}

/// Rows per block of the library calls (the memory stays `O(BLOCK)`).
const BLOCK: usize = 4096;

/// A column being read, with its sampling rate.
struct Signal {
    reader: Reader,
    fs: f64,
}

enum Reader {
    Column(ColumnReader),
    Timed(Box<ProfileReader>),
}

impl Signal {
    fn open(a: &SignalArgs) -> Result<Signal> {
        if let Some(fs) = a.fs {
            let r = ColumnReader::open(&a.input, &a.column, &CsvFormat::default())?;
            return Ok(Signal {
                reader: Reader::Column(r),
                fs,
            });
        }
        let opts = ProfileOptions::columns(Some(a.t_col.clone()), vec![a.column.clone()], None);
        let r = ProfileReader::open(&a.input, &opts).with_context(|| {
            format!(
                "the time column '{}' gives fs: give --fs HZ for a signal without one",
                a.t_col
            )
        })?;
        let fs = 1.0 / r.dx();
        Ok(Signal {
            reader: Reader::Timed(Box::new(r)),
            fs,
        })
    }

    /// Reads the next [`BLOCK`] values (fewer at the end) into `x`; after a
    /// read error `x` holds the values before it.
    fn fill(&mut self, x: &mut Vec<f64>) -> Result<()> {
        x.clear();
        while x.len() < BLOCK {
            match self.next()? {
                Some(v) => x.push(v),
                None => break,
            }
        }
        Ok(())
    }

    /// The next value; `Ok(None)` at the end.
    fn next(&mut self) -> Result<Option<f64>> {
        Ok(match &mut self.reader {
            Reader::Column(c) => c.next_value()?.map(|v| v.1),
            Reader::Timed(p) => p.next_row()?.map(|r| r.v[0]),
        })
    }

    fn name(&self) -> String {
        match &self.reader {
            Reader::Column(c) => c.name().to_string(),
            Reader::Timed(p) => p.name().to_string(),
        }
    }
}

/// A library error about a flag's value as a usage error naming the flag.
fn flag<T>(r: envsim::comfort::Result<T>, flag: &str) -> Result<T> {
    r.map_err(|e| UsageError(format!("{flag}: {e}")).into())
}

/// The library's refusal of fs (a value of --fs, or read from the time column).
fn rate<T>(r: envsim::comfort::Result<T>, args: &SignalArgs, name: &str) -> Result<T> {
    match args.fs {
        Some(_) => flag(r, "--fs"),
        None => r.with_context(|| {
            format!(
                "{name}: sampling rate from the time column '{}'",
                args.t_col
            )
        }),
    }
}

/// Keeps at most `2 * CAP` points of a running curve in `O(1)` memory: the
/// maximum of each bucket, the bucket doubling when full.
struct Decimated {
    points: Vec<(f64, f64)>,
    bucket: u64,
    filled: u64,
}

const CAP: usize = 2000;

impl Decimated {
    fn push(&mut self, t: f64, v: f64) {
        if self.filled == 0 {
            self.points.push((t, v));
        } else if let Some(last) = self.points.last_mut()
            && v > last.1
        {
            *last = (t, v);
        }
        self.filled = (self.filled + 1) % self.bucket;
        if self.points.len() > 2 * CAP && self.filled == 0 {
            self.points = self
                .points
                .chunks(2)
                .map(|c| *c.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap())
                .collect();
            self.bucket *= 2;
        }
    }
}

/// Runs `envsim comfort`.
pub fn run_comfort(args: ComfortArgs) -> Result<()> {
    let axis = flag(Axis::from_name(&args.axis), "--axis")?;
    let weighting = match &args.weighting {
        Some(w) => flag(Weighting::from_name(w), "--weighting")?,
        None => axis.weighting(),
    };
    let mut sig = Signal::open(&args.signal)?;
    let name = sig.name();
    let mut c = match Comfort::new(weighting, sig.fs, args.tau) {
        Err(e @ envsim::comfort::Error::InvalidParameter { name: "tau", .. }) => {
            return Err(UsageError(format!("--tau: {e}")).into());
        }
        r => rate(r, &args.signal, &name)?,
    }
    .with_axis_factor(axis.factor())?;
    let mut running = match &args.running {
        Some(path) => Some(CsvOut::create(
            Some(path),
            &[&args.signal.input],
            &["t", "a_w_running"],
        )?),
        None => None,
    };
    let mut plot = args.plot.plot.is_some().then(|| Decimated {
        points: Vec::new(),
        bucket: 1,
        filled: 0,
    });
    let (fs, mut i) = (sig.fs, 0u64);
    let mut chunk = Vec::with_capacity(BLOCK);
    loop {
        sig.fill(&mut chunk)?;
        if chunk.is_empty() {
            break;
        }
        if running.is_none() && plot.is_none() {
            // No per-sample running value wanted: the one-pass path (the same numbers).
            c.push(&chunk).with_context(|| name.clone())?;
            continue;
        }
        let mut err = Ok(());
        c.push_with(&chunk, |r| {
            let t = i as f64 / fs;
            i += 1;
            if let Some(p) = plot.as_mut() {
                p.push(t, r);
            }
            if let Some(out) = running.as_mut()
                && err.is_ok()
            {
                err = out.row(&[t, r]);
            }
        })
        .with_context(|| name.clone())?;
        err?;
    }
    let r = c
        .finish()
        .with_context(|| format!("{name}: column '{}'", args.signal.column))?;
    if let Some(out) = running {
        out.finish()?;
    }
    if let Some(p) = plot {
        args.plot
            .write(|| running_rms_figure(&p.points, r.summary.a_w, weighting, args.tau))?;
    }
    let mut out = crate::io::out::stdout()?;
    let fields = r.fields();
    if args.json {
        // Written key by key: the report order (serde_json's map sorts keys).
        let mut items: Vec<(&str, serde_json::Value)> = fields
            .into_iter()
            .map(|(k, v)| {
                let v = match v {
                    Field::Number(x) => serde_json::json!(x),
                    Field::Text(s) => serde_json::json!(s),
                    Field::Missing => serde_json::Value::Null,
                };
                (k, v)
            })
            .collect();
        items.push(("axis", serde_json::json!(args.axis.to_ascii_lowercase())));
        writeln!(out, "{{")?;
        for (i, (k, v)) in items.iter().enumerate() {
            let sep = if i + 1 < items.len() { "," } else { "" };
            writeln!(out, "  {}: {v}{sep}", serde_json::Value::from(*k))?;
        }
        writeln!(out, "}}")?;
    } else {
        for (k, v) in fields {
            let unit = match k {
                "a_w" | "mtvv_linear" | "mtvv_exponential" | "a8" => " m/s^2",
                "vdv" => " m/s^1.75",
                "msdv" => " m/s^1.5",
                "duration" | "tau" => " s",
                "fs" => " Hz",
                _ => "",
            };
            match v {
                Field::Number(x) => writeln!(out, "{k}: {x:.6}{unit}")?,
                Field::Text(s) => writeln!(out, "{k}: {s}")?,
                _ => writeln!(out, "{k}: n/a")?,
            }
        }
    }
    Ok(())
}

/// Runs `envsim weight`.
pub fn run_weight(args: WeightArgs) -> Result<()> {
    let weighting = flag(Weighting::from_name(&args.weighting), "--weighting")?;
    let mut sig = Signal::open(&args.signal)?;
    let name = sig.name();
    let mut f = rate(Filter::new(weighting, sig.fs), &args.signal, &name)?;
    let fs = sig.fs;
    // The figure's spectra: Welch, periodic Hann, segments of 2^k >= 4 fs samples (0.25 Hz).
    let mut spectra = match args.plot.plot {
        Some(_) => {
            let cfg = WelchConfig {
                nperseg: ((4.0 * fs).ceil() as usize).next_power_of_two(),
                ..WelchConfig::default()
            };
            let w = Welch::new(fs, &cfg).context("--plot spectra")?;
            Some((w.stream(), w.stream()))
        }
        None => None,
    };
    let column = format!("{}_w", args.signal.column);
    let mut out = CsvOut::create(
        args.output.as_deref(),
        &[&args.signal.input],
        &["t", &column],
    )?;
    // Blocks of rows through the pipeline (the per-sample numbers bit for
    // bit); a block that ends in a bad row or a read error is written up to
    // it first, so the output is the per-row output whatever happens.
    let mut i = 0u64;
    let (mut x, mut y) = (Vec::with_capacity(BLOCK), Vec::with_capacity(BLOCK));
    loop {
        let read = sig.fill(&mut x);
        let bad = envsim::comfort::check_finite(&x, i).err();
        let good = match &bad {
            Some(envsim::comfort::Error::NonFinite { index, .. }) => (index - i) as usize,
            _ => x.len(),
        };
        y.clear();
        y.extend_from_slice(&x[..good]);
        f.apply_in_place(&mut y);
        for (&v, &w) in x.iter().zip(&y) {
            let w = envsim::comfort::finite_output("the weighted signal", w)
                .with_context(|| format!("{name}: row {}", i + 1))?;
            if let Some((a, b)) = spectra.as_mut() {
                a.push(v)?;
                b.push(w)?;
            }
            out.row(&[i as f64 / fs, w])?;
            i += 1;
        }
        if let Some(e) = bad {
            return Err(e).with_context(|| name.clone());
        }
        read?;
        if x.len() < BLOCK {
            break;
        }
    }
    if let Some((a, b)) = spectra {
        let n = a.samples();
        let (pa, pb) = match (a.finish(), b.finish()) {
            (Ok(pa), Ok(pb)) => (pa, pb),
            _ => anyhow::bail!(
                "{name}: {n} samples are too few for the --plot spectra ({} s at least)",
                ((4.0 * fs).ceil() as usize).next_power_of_two() as f64 / fs
            ),
        };
        args.plot.write(|| {
            weighting_figure(
                &pa.freq,
                &pa.values,
                &pb.values,
                weighting,
                &args.signal.column,
            )
        })?;
    }
    out.finish()
}
