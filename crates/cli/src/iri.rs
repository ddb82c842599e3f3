//! `envsim iri`: the International Roughness Index of a road profile, whole
//! and per segment, optionally beside that of the tyre's effective road.
//! Glue only: the numbers are `envsim::road::iri` and `envsim::iri`.

use std::io::Write;

use anyhow::{Context, Result};
use envsim::envelope::{EnvelopeSpec, ModelKind};
use envsim::iri::{RoughnessRun, crg_section, crg_track_iri, plot_svg};
use envsim::road::{Error as RoadError, Iri, IriReport};

use crate::UsageError;
use crate::io::{CsvOut, ProfileReader, RoadInput};

const EXAMPLES: &str = "\
Examples:
  envsim iri examples/data/road.csv
  envsim road iso8608 --class C --length 1000 --dx 0.05 --seed 1 \\
    | envsim iri - --segment 100
  envsim road iso8608 --class C --length 200 --dx 0.05 --seed 1 \\
    | envsim iri - --segment 20 --envelope dec --plot out-iri.svg
  envsim road iso8608 --class C --length 200 --dx 0.25 --seed 1 \\
    | tail -n +2 | cut -d, -f2 | envsim iri - --dx 0.25 --json  # heights only

Output: CSV start,end,iri,partial (m, m, m/km, 0/1): one row per segment
(--segment L) or one for the whole profile; partial = 1 marks a last segment
shorter than L. With --envelope, a column iri_rwf or iri_dec beside iri: the IRI
of the effective road that model makes of the profile (RWF of radius R0 =
0.3135 m, or the TNO 205/60 R15 tandem cam at 4000 N).

Method (ASTM E1926, Sayers 1995): the golden quarter car (k1 = 653, k2 = 63.3,
c = 6, mu = 0.15 per unit sprung mass) at 80 km/h, driven by the slope of the
profile smoothed over 250 mm (rounded to whole samples: b = max(1, round(0.25/dx))
intervals, halves up), exact state-transition matrices for the spacing, started
on the slope of the first 11 m; IRI = mean |stroke rate| / speed. Segments come
from one run over the whole profile (the car's state carries across segment
boundaries); a step belongs to the segment holding the middle of its sample
interval. Heights in m give m/km. The spacing must be uniform and at most
0.3 m; the profile at least 11 m long. The input is streamed: memory does not
grow with its length. An OpenCRG road (.crg) gives the long section at --v
(grid interpolated across v, plus the reference line's elevation and banking);
--track T writes start,end,iri_left,iri_right,mri,partial for the paths at
v + T/2 (left) and v - T/2 (right) and their mean, the Mean Roughness Index.";

/// An envelope model whose effective road's IRI is reported.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum EnvelopeArg {
    /// Rigid wheel follower of radius R0 = 0.3135 m.
    Rwf,
    /// Tandem elliptical cam of the TNO 205/60 R15 at 4000 N.
    Dec,
}

/// Arguments of `envsim iri`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = EXAMPLES)]
pub struct IriArgs {
    /// The road profile to read.
    #[command(flatten)]
    pub road: RoadInput,
    /// Segment length, m (IRI per segment; without it, of the whole profile).
    #[arg(long, value_name = "L")]
    pub segment: Option<f64>,
    /// Print JSON instead of CSV.
    #[arg(long)]
    pub json: bool,
    /// Also the IRI of the effective road of this envelope model.
    #[arg(long, value_enum, value_name = "MODEL")]
    pub envelope: Option<EnvelopeArg>,
    /// Draw the IRI per segment along the road as SVG into this file.
    #[arg(long, value_name = "FILE", requires = "segment")]
    pub plot: Option<String>,
    /// For an OpenCRG road: the left and right wheel paths T m apart, centred
    /// on --v; writes both paths' IRI and their mean, the MRI.
    #[arg(long, value_name = "T", conflicts_with_all = ["envelope", "plot"])]
    pub track: Option<f64>,
}

impl EnvelopeArg {
    fn name(self) -> &'static str {
        match self {
            EnvelopeArg::Rwf => "rwf",
            EnvelopeArg::Dec => "dec",
        }
    }

    /// The model with every option at its default (RWF of radius R0; the
    /// TNO cam at FNOMIN).
    fn spec(self) -> EnvelopeSpec {
        EnvelopeSpec::new(match self {
            EnvelopeArg::Rwf => ModelKind::Rwf,
            EnvelopeArg::Dec => ModelKind::Dec,
        })
    }
}

/// Runs `envsim iri`.
pub fn run_iri(args: IriArgs) -> Result<()> {
    crate::args::grid::check_input(&args.road)?;
    if let Some(l) = args.segment
        && !(l.is_finite() && l > 0.0)
    {
        return Err(UsageError(format!(
            "--segment must be a positive length in m, got {l:?}"
        ))
        .into());
    }
    let is_crg = args.road.input.to_ascii_lowercase().ends_with(".crg");
    if !is_crg && args.track.is_some() {
        return Err(UsageError(
            "--track applies to an OpenCRG road (.crg), the grid of two paths".into(),
        )
        .into());
    }
    if is_crg {
        return run_crg(&args);
    }
    let mut reader = ProfileReader::open(&args.road.input, &args.road.road_options())?;
    let name = reader.name().to_string();
    let (dx, x0) = (reader.dx(), reader.x0());
    let mut rows = std::iter::from_fn(|| reader.next_row().transpose())
        .map(|r| r.map(|row| (row.line, row.v[0])));
    report(&args, (&name, ""), dx, x0, &mut rows)
}

/// `envsim iri road.crg [--v V] [--track T]`.
fn run_crg(args: &IriArgs) -> Result<()> {
    let path = &args.road.input;
    let road = envsim::formats::read_crg(path)?;
    let v = args.road.v.unwrap_or(0.0);
    if let Some(track) = args.track {
        if !(track.is_finite() && track > 0.0) {
            return Err(UsageError(format!(
                "--track must be a positive width in m, got {track:?}"
            ))
            .into());
        }
        let (u0, [l, r, m]) = crg_track_iri(&road, v, track, args.segment)
            .map_err(segment_usage)
            .context("--v/--track")?;
        let end = road.u().last().copied().unwrap_or(u0);
        return write_track(args, (u0, end), &l, &r, &m);
    }
    let (u0, dx, z) = crg_section(&road, v).context("--v")?;
    let mut rows = z
        .into_iter()
        .enumerate()
        .map(|(i, z)| Ok((i as u64 + 1, z)));
    report(args, (path, " cross section "), dx, u0, &mut rows)
}

/// A segment length too short for the baselength is a usage error.
fn segment_usage(e: envsim::iri::Error) -> anyhow::Error {
    match e {
        envsim::iri::Error::Road(RoadError::InvalidParameter {
            name: "segment",
            value,
            ..
        }) => UsageError(format!(
            "--segment {value:?}: must be at least the moving average's baselength \
             (250 mm rounded to whole samples)"
        ))
        .into(),
        e => e.into(),
    }
}

/// Left, right and mean (MRI) per segment, or one row for the whole road.
fn write_track(
    args: &IriArgs,
    (u0, end): (f64, f64),
    l: &IriReport,
    r: &IriReport,
    m: &IriReport,
) -> Result<()> {
    if args.json {
        let seg = |rep: &IriReport| -> Vec<serde_json::Value> {
            rep.segments
                .iter()
                .map(|s| serde_json::json!({"start": u0 + s.start, "end": u0 + s.end, "iri": s.iri, "partial": s.partial}))
                .collect()
        };
        let v = serde_json::json!({
            "unit": "m/km", "iri_left": l.iri, "iri_right": r.iri, "mri": m.iri,
            "left": seg(l), "right": seg(r), "mean": seg(m),
        });
        let mut out = crate::io::out::stdout()?;
        writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
        return Ok(());
    }
    let mut out = CsvOut::create(
        None,
        &[],
        &["start", "end", "iri_left", "iri_right", "mri", "partial"],
    )?;
    if m.segments.is_empty() {
        flag_row(&mut out, &[u0, end, l.iri, r.iri, m.iri], false)?;
    }
    for ((a, b), c) in l.segments.iter().zip(&r.segments).zip(&m.segments) {
        let row = [u0 + a.start, u0 + a.end, a.iri, b.iri, c.iri];
        flag_row(&mut out, &row, a.partial)?;
    }
    out.finish()
}

/// One row of numbers and then the `partial` flag, written `0` or `1`.
fn flag_row(out: &mut CsvOut, values: &[f64], partial: bool) -> Result<()> {
    let mut line = Vec::with_capacity(128);
    if let Err(i) = crate::io::out::format_row(&mut line, &mut ryu::Buffer::new(), values) {
        anyhow::bail!("output column {}: {:?} is not finite", i + 1, values[i]);
    }
    line.pop();
    line.extend_from_slice(if partial { b",1\n" } else { b",0\n" });
    out.formatted_rows(&line, 1)
}

/// The IRI of the heights `rows` (`(line, z)` in order, spacing `dx`, first
/// at `x0`), written as CSV, JSON and, if asked, a plot. Errors name the
/// input and the line: `{name}:{prefix}{line}`.
fn report(
    args: &IriArgs,
    (name, prefix): (&str, &str),
    dx: f64,
    x0: f64,
    rows: &mut dyn Iterator<Item = Result<(u64, f64)>>,
) -> Result<()> {
    let name = name.to_string();
    let iri = Iri::new(dx).with_context(|| format!("{name}: cannot compute the IRI"))?;
    let env = match args.envelope {
        Some(e) => Some(
            e.spec()
                .resolve(dx)
                .with_context(|| format!("{name}: --envelope {}", e.name()))?,
        ),
        None => None,
    };
    let mut run = match RoughnessRun::new(&iri, args.segment, env.as_ref()) {
        Ok(r) => r,
        Err(envsim::iri::Error::Road(RoadError::InvalidParameter {
            name: "segment",
            value,
            ..
        })) => {
            return Err(UsageError(format!(
                "--segment {value:?}: must be at least the moving average's baselength, {:?} m at this spacing",
                iri.baselength()
            ))
            .into());
        }
        Err(e) => return Err(anyhow::Error::new(e).context(name)),
    };
    let mut n = 0usize;
    for row in rows {
        let (at, z) = row?;
        run.push(z)
            .with_context(|| format!("{name}:{prefix}{at}"))?;
        n += 1;
    }
    let (raw, eff) = run
        .finish()
        .with_context(|| format!("{name}: cannot compute the IRI"))?;
    let length = n.saturating_sub(1) as f64 * dx;
    let eff = args.envelope.zip(eff);
    if let Some(path) = &args.plot {
        // Standard input has no name worth a title.
        let seg = args.segment.unwrap_or(length);
        let title = if args.road.input == "-" {
            format!("IRI per {seg} m segment")
        } else {
            format!("IRI per {seg} m segment: {name}")
        };
        let svg = plot_svg(&title, &raw, eff.as_ref().map(|(e, r)| (e.name(), r)), x0)?;
        write_file(path, svg.as_bytes())?;
    }
    if args.json {
        return print_json(&raw, eff.as_ref(), dx, &iri, n, x0, length);
    }
    let mut header = vec!["start".to_string(), "end".to_string(), "iri".to_string()];
    if let Some((e, _)) = &eff {
        header.push(format!("iri_{}", e.name()));
    }
    header.push("partial".to_string());
    let mut out = CsvOut::create(None, &[], &header)?;
    if args.segment.is_none() {
        let mut row = vec![x0, x0 + length, raw.iri];
        row.extend(eff.as_ref().map(|(_, r)| r.iri));
        flag_row(&mut out, &row, false)?;
    }
    for (i, s) in raw.segments.iter().enumerate() {
        let mut row = vec![x0 + s.start, x0 + s.end, s.iri];
        row.extend(eff.as_ref().map(|(_, r)| r.segments[i].iri));
        flag_row(&mut out, &row, s.partial)?;
    }
    out.finish()
}

fn print_json(
    raw: &IriReport,
    eff: Option<&(EnvelopeArg, IriReport)>,
    dx: f64,
    iri: &Iri,
    samples: usize,
    x0: f64,
    length: f64,
) -> Result<()> {
    let segments: Vec<serde_json::Value> = raw
        .segments
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut v = serde_json::json!({
                "start": x0 + s.start,
                "end": x0 + s.end,
                "iri": s.iri,
                "steps": s.steps,
                "partial": s.partial,
            });
            if let Some((e, r)) = eff {
                v[format!("iri_{}", e.name())] = serde_json::json!(r.segments[i].iri);
            }
            v
        })
        .collect();
    let mut v = serde_json::json!({
        "iri": raw.iri,
        "unit": "m/km",
        "start": x0,
        "end": x0 + length,
        "samples": samples,
        "steps": raw.steps,
        "dx": dx,
        "baselength": iri.baselength(),
        "baselength_samples": iri.baselength_samples(),
        "segments": segments,
    });
    if let Some((e, r)) = eff {
        v[format!("iri_{}", e.name())] = serde_json::json!(r.iri);
    }
    let mut out = crate::io::out::stdout()?;
    writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
    Ok(())
}

/// Writes `path` with the one output writer (atomic for regular files,
/// written through for pipes and devices).
fn write_file(path: &str, data: &[u8]) -> Result<()> {
    let mut f = crate::io::OutFile::create(Some(path), &[])?;
    f.write_all(data)?;
    f.commit()
}
