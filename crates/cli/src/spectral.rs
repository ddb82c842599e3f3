//! `envsim psd` (Welch PSD of a CSV column, streamed) and `envsim classify`
//! (ISO 8608 class of a road profile). Glue only: the numerics are in
//! `envsim::spectral` and `envsim::road`.

use std::io::Write;

use anyhow::{Context, Result, bail};
use envsim::road::{ClassifyConfig, IsoClass, classify_with};
use envsim::spectral::{Average, Detrend, Scaling, Welch, WelchConfig, Window, third_octave_bands};

use crate::UsageError;
use crate::args::plot::PlotArg;
use crate::io::{
    ColumnReader, CsvFormat, CsvOut, MissingColumn, ProfileOptions, ProfileReader, RoadInput,
};
use envsim::plots::{classify_figure, psd_figure};

const PSD_EXAMPLES: &str = "\
Examples:
  envsim simulate examples/data/road.csv --model dec --speed 20 \\
    | envsim psd - --column fz
  envsim simulate examples/data/road.csv --speed 20 -o out-sim.csv
  envsim psd out-sim.csv --column fz --nperseg 1024 -o out-fz-psd.csv \\
    --plot out-fz-psd.svg
  envsim psd out-sim.csv --column fz --window tukey:0.25 --nperseg 512
  envsim road iso8608 --class D --length 1000 --dx 0.05 --seed 1 \\
    | envsim psd - --column z --spatial --nperseg 2048

The sampling rate: --fs HZ for a signal without a time column; --spatial for
a road profile (fs = 1/dx from the x column, frequencies in cycles/m, PSD in
m^3); neither: fs = 1/dt from the uniformly spaced time column 't' (--t-col
to name it). With --third-octave: centre,lower,upper,mean_square,rms per
base-10 band. Output: f,psd (one-sided, density m^2/Hz-style units or, with
--scaling spectrum, power per bin). The input is streamed: memory stays
O(nperseg).";

/// Arguments of `envsim psd`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = PSD_EXAMPLES)]
pub struct PsdArgs {
    /// Input CSV (`-` or nothing: standard input).
    #[arg(default_value = "-")]
    pub input: String,
    /// The column to analyse (case-insensitive), e.g. `fz` or `z`.
    #[arg(long, short = 'c')]
    pub column: String,
    /// Sampling rate in Hz (the input needs no time column).
    #[arg(long, conflicts_with = "spatial")]
    pub fs: Option<f64>,
    /// Spatial PSD of a road profile: fs = 1/dx from the x column (cycles/m).
    #[arg(long)]
    pub spatial: bool,
    /// Name of the x column for --spatial (default x).
    #[arg(long)]
    pub x_col: Option<String>,
    /// Spacing for --spatial input without an x column, m.
    #[arg(long)]
    pub dx: Option<f64>,
    /// Name of the time column used when neither --fs nor --spatial is given.
    #[arg(long, default_value = "t")]
    pub t_col: String,
    /// Samples per segment.
    #[arg(long, default_value_t = 256)]
    pub nperseg: usize,
    /// Samples shared by consecutive segments (default nperseg/2).
    #[arg(long)]
    pub noverlap: Option<usize>,
    /// FFT length, >= nperseg (zero padding; default nperseg).
    #[arg(long)]
    pub nfft: Option<usize>,
    /// Window (periodic): hann, hamming, blackman, boxcar, or one with its
    /// parameter as NAME:VALUE, scipy's (NAME, VALUE): tukey:ALPHA (taper
    /// fraction, 0 boxcar to 1 hann), kaiser:BETA, gaussian:STD (samples).
    #[arg(long, default_value = "hann", value_name = "WINDOW")]
    pub window: String,
    /// Detrend of each segment: none, constant, linear.
    #[arg(long, default_value = "constant")]
    pub detrend: String,
    /// Scaling: density (units^2/Hz) or spectrum (units^2).
    #[arg(long, default_value = "density")]
    pub scaling: String,
    /// How segments are averaged: mean (Welch) or median (robust to bursts;
    /// keeps every segment's periodogram in memory).
    #[arg(long, default_value = "mean")]
    pub average: String,
    /// Write one-third-octave bands instead of the PSD:
    /// `centre,lower,upper,mean_square,rms` (base-10 bands inside the spectrum).
    #[arg(long)]
    pub third_octave: bool,
    /// Output CSV (default: standard output).
    #[arg(long, short = 'o')]
    pub output: Option<String>,
    /// The figure (log-log PSD, bands marked).
    #[command(flatten)]
    pub plot: PlotArg,
}

fn usage<T, E: std::fmt::Display>(r: std::result::Result<T, E>, flag: &str) -> Result<T> {
    r.map_err(|e| UsageError(format!("{flag}: {e}")).into())
}

/// The values of one column and where they come from.
enum Source {
    Column(ColumnReader),
    Profile(Box<ProfileReader>),
}

impl Source {
    fn next(&mut self) -> Result<Option<(u64, f64)>> {
        match self {
            Source::Column(c) => c.next_value(),
            Source::Profile(p) => Ok(p.next_row()?.map(|r| (r.line, r.v[0]))),
        }
    }

    fn name(&self) -> &str {
        match self {
            Source::Column(c) => c.name(),
            Source::Profile(p) => p.name(),
        }
    }
}

/// Runs `envsim psd`.
pub fn run_psd(args: PsdArgs) -> Result<()> {
    let cfg = WelchConfig {
        nperseg: args.nperseg,
        noverlap: args.noverlap,
        nfft: args.nfft,
        window: usage(args.window.parse::<Window>(), "--window")?,
        detrend: usage(args.detrend.parse::<Detrend>(), "--detrend")?,
        scaling: usage(args.scaling.parse::<Scaling>(), "--scaling")?,
        average: usage(args.average.parse::<Average>(), "--average")?,
    };
    // Validate early so that bad options are usage errors before reading anything.
    usage(Welch::new(args.fs.unwrap_or(1.0), &cfg), "psd options")?;
    let (mut src, fs) = if let Some(fs) = args.fs {
        (
            Source::Column(ColumnReader::open(
                &args.input,
                &args.column,
                &CsvFormat::default(),
            )?),
            fs,
        )
    } else {
        let (x_col, dx, hint) = if args.spatial {
            // `None` for the default name lets a header-less or x-less input
            // use --dx.
            let x_col = args.x_col.clone().filter(|c| !c.eq_ignore_ascii_case("x"));
            (
                x_col,
                args.dx,
                "--spatial reads a road profile: it needs an x column, or --dx",
            )
        } else {
            if args.dx.is_some() {
                return Err(UsageError("--dx goes with --spatial".into()).into());
            }
            (
                Some(args.t_col.clone()),
                None,
                "the time column gives fs: give --fs HZ for a signal without one, \
                 or --spatial for a road profile",
            )
        };
        let opts = ProfileOptions::columns(x_col, vec![args.column.clone()], dx);
        // The reader's own message (file, line, the missing column) first,
        // then what the columns were needed for.
        let reader = ProfileReader::open(&args.input, &opts).map_err(|e| {
            let usage = e.chain().any(|c| c.is::<UsageError>());
            // The hint is about the time/x column: not for the analysed one.
            let analysed = e.chain().any(|c| {
                c.downcast_ref::<MissingColumn>()
                    .is_some_and(|m| m.column.eq_ignore_ascii_case(&args.column))
            });
            let msg = if analysed {
                format!("{e:#}")
            } else {
                format!("{e:#} ({hint})")
            };
            if usage {
                anyhow::Error::new(UsageError(msg))
            } else {
                anyhow::anyhow!(msg)
            }
        })?;
        let fs = 1.0 / reader.dx();
        (Source::Profile(Box::new(reader)), fs)
    };
    let welch = usage(Welch::new(fs, &cfg), "sampling rate")?;
    let mut stream = welch.stream();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    while let Some((line, v)) = src.next()? {
        lo = lo.min(v);
        hi = hi.max(v);
        stream
            .push(v)
            .with_context(|| format!("{}:{line}: {}", src.name(), args.column))?;
    }
    let name = src.name().to_string();
    let n = stream.samples();
    if n < args.nperseg {
        bail!(
            "{name}: {n} values of '{}' are fewer than nperseg = {} (give --nperseg {} or less)",
            args.column,
            args.nperseg,
            n.max(1)
        );
    }
    if lo == hi {
        bail!(
            "{name}: column '{}' is constant (every value is {lo:?}): its PSD is zero, nothing to analyse",
            args.column
        );
    }
    let psd = stream.finish()?;
    args.plot.write(|| {
        let density = cfg.scaling == Scaling::Density;
        psd_figure(&psd.freq, &psd.values, &args.column, args.spatial, density)
    })?;
    if args.third_octave {
        let bands = third_octave_bands(&psd.freq, &psd.values).with_context(|| {
            format!(
                "{name}: no one-third-octave band fits in the spectrum (use a larger --nperseg)"
            )
        })?;
        let mut out = CsvOut::create(
            args.output.as_deref(),
            &[&args.input],
            &["centre", "lower", "upper", "mean_square", "rms"],
        )?;
        for b in &bands {
            out.row(&[b.centre, b.lower, b.upper, b.mean_square, b.rms()])?;
        }
        return out.finish();
    }
    let mut out = CsvOut::create(args.output.as_deref(), &[&args.input], &["f", "psd"])?;
    for (f, p) in psd.freq.iter().zip(&psd.values) {
        out.row(&[*f, *p])?;
    }
    out.finish()
}

const CLASSIFY_EXAMPLES: &str = "\
Examples:
  envsim road iso8608 --class D --length 1000 --dx 0.05 --seed 1 \\
    | envsim classify
  envsim classify examples/data/road.csv --z-col z --json
  envsim classify examples/data/road.csv --plot out-class.svg

Method: Welch PSD (periodic Hann, half overlap, segments of the largest power of
two not above N/8 samples) of the profile in cycles/m; least-squares fit of
log Gd(n0) (n0 = 0.1 cycles/m) with the exponent fixed at 2 over the bins in
0.011-2.83 cycles/m that the data covers; class by the ISO boundaries (half and
twice the class means 16, 64, ... 262144 x 1e-6 m^3). Also a free fit of the
waviness. The whole profile is held in memory (8 bytes per sample).";

/// Arguments of `envsim classify`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = CLASSIFY_EXAMPLES)]
pub struct ClassifyArgs {
    /// The road profile to read.
    #[command(flatten)]
    pub road: RoadInput,
    /// Welch segment length in samples (default: automatic).
    #[arg(long)]
    pub nperseg: Option<usize>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// The figure (the profile's PSD against the ISO 8608 class bands).
    #[command(flatten)]
    pub plot: PlotArg,
}

/// Runs `envsim classify`.
pub fn run_classify(args: ClassifyArgs) -> Result<()> {
    crate::args::grid::check_input(&args.road)?;
    let mut reader = ProfileReader::open(&args.road.input, &args.road.road_options())?;
    let mut z = Vec::new();
    while let Some(row) = reader.next_row()? {
        if z.len() >= envsim::road::MAX_SAMPLES {
            bail!(
                "{}:{}: more than {} samples: too long to classify in memory",
                reader.name(),
                row.line,
                envsim::road::MAX_SAMPLES
            );
        }
        z.push(row.v[0]);
    }
    let dx = reader.dx();
    let name = reader.name().to_string();
    if let Some(0) = args.nperseg {
        return Err(UsageError("--nperseg must be at least 1".into()).into());
    }
    let cfg = ClassifyConfig {
        nperseg: args.nperseg,
        ..ClassifyConfig::default()
    };
    let c = classify_with(&z, dx, &cfg).with_context(|| format!("{name}: cannot classify"))?;
    args.plot.write(|| classify_figure(&z, dx, &c))?;
    let cls: IsoClass = c.class;
    // The IRI beside the class; a profile it does not apply to (shorter than
    // 11 m, spacing above 0.3 m) still gets its class.
    let iri = envsim::road::iri::iri(&z, dx);
    let mut out = crate::io::out::stdout()?;
    if args.json {
        let v = c.summary(dx, z.len(), iri.as_ref().ok().copied());
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
    } else {
        let upper = if cls.upper_bound().is_finite() {
            format!("{:.0}", cls.upper_bound() * 1e6)
        } else {
            "inf".to_string()
        };
        writeln!(out, "class: {cls}")?;
        match &iri {
            Ok(v) => writeln!(out, "iri: {v:.3} m/km (ASTM E1926, whole profile)")?,
            Err(e) => writeln!(out, "iri: n/a ({e})")?,
        }
        writeln!(
            out,
            "gd_n0: {:.6e} m^3 ({:.1} x 1e-6; class {cls}: mean {:.0}, range {:.0} to {upper})",
            c.gd_n0,
            c.gd_n0 * 1e6,
            cls.gd_n0() * 1e6,
            cls.lower_bound() * 1e6
        )?;
        writeln!(out, "rms: {:.6e} m (profile, mean removed)", c.rms)?;
        writeln!(
            out,
            "band_rms: {:.6e} m (PSD integrated over the band)",
            c.band_rms
        )?;
        writeln!(
            out,
            "band: {:.6} to {:.6} cycles/m ({} bins, Welch nperseg {} = {} m)",
            c.n_lo,
            c.n_hi,
            c.n_bins,
            c.nperseg,
            c.nperseg as f64 * dx
        )?;
        writeln!(
            out,
            "free_fit: gd_n0 {:.6e} m^3, waviness {:.4}",
            c.free_gd_n0, c.free_waviness
        )?;
    }
    Ok(())
}
