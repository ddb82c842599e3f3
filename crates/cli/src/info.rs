//! `envsim info FILE`: a summary of a road or tyre file (.crg, .rdf, .tir,
//! .csv) as text or JSON. Glue only: the readers live in `envsim::formats`.

use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use envsim::formats::rdf::RdfKind;
use envsim::formats::tir::TirValue;
use serde_json::{Value, json};

use crate::UsageError;
use crate::args::tyre::read_tir;

/// File kinds `info` knows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InfoFormat {
    /// OpenCRG road (.crg).
    Crg,
    /// Road data file (.rdf).
    Rdf,
    /// Tyre property file (.tir).
    Tir,
    /// CSV table.
    Csv,
}

/// `envsim info` arguments.
#[derive(Debug, Args)]
#[command(
    after_long_help = "Examples:\n  envsim info examples/data/belgian_block.crg\n  \
envsim info examples/data/tno_205_60r15.tir --json"
)]
pub struct InfoArgs {
    /// The file.
    pub file: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// File kind (default: from the extension).
    #[arg(long, value_enum)]
    pub format: Option<InfoFormat>,
}

fn kind_of(path: &Path, given: Option<InfoFormat>) -> Result<InfoFormat> {
    if let Some(f) = given {
        return Ok(f);
    }
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    Ok(match ext.as_str() {
        "crg" => InfoFormat::Crg,
        "rdf" => InfoFormat::Rdf,
        "tir" => InfoFormat::Tir,
        "csv" | "txt" | "tsv" => InfoFormat::Csv,
        _ => {
            return Err(UsageError(format!(
                "{}: unknown file kind '.{ext}': give --format crg|rdf|tir|csv",
                path.display()
            ))
            .into());
        }
    })
}

fn range(v: impl IntoIterator<Item = f64>) -> Value {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.into_iter().filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if lo > hi {
        Value::Null
    } else {
        json!([lo, hi])
    }
}

fn crg(path: &Path) -> Result<Value> {
    let r = envsim::formats::read_crg(path)?;
    let nu = r.nu();
    let v = r.v();
    let inc = (v[v.len() - 1] - v[0]) / (v.len() - 1) as f64;
    let uniform = v
        .iter()
        .enumerate()
        .all(|(k, &x)| (x - (v[0] + k as f64 * inc)).abs() <= 1e-9 * inc);
    let channels: Vec<String> =
        r.kd.channels
            .iter()
            .map(|c| format!("{},{}", c.name, c.unit))
            .collect();
    let blocks: Vec<&str> = r.header.blocks.iter().map(|b| b.name.as_str()).collect();
    Ok(json!({
        "format": "crg",
        "file": r.path.display().to_string(),
        "encoding": r.encoding.name(),
        "nu": nu,
        "nv": r.nv(),
        "u_range": [r.grid.u0, r.grid.u_at(nu - 1)],
        "u_increment": r.grid.du,
        "v_range": [v[0], v[v.len() - 1]],
        "v_increment": if uniform { json!(inc) } else { Value::Null },
        "z_range": range(r.z().iter().copied()),
        "nan_count": r.nan_count(),
        "channels": channels,
        "reference_line": {
            "start_xy": [r.x[0], r.y[0]],
            "end_xy": [r.x[nu - 1], r.y[nu - 1]],
            "z_range": range(r.ref_z.iter().copied()),
            "banking_range": range(r.banking.iter().copied()),
            "phi_channel": r.grid.reference.phi.is_some(),
            "slope_channel": r.grid.reference.slope.is_some(),
            "banking_channel": r.grid.reference.banking.is_some(),
        },
        "blocks": blocks,
        "modifiers_applied": false,
    }))
}

fn rdf(path: &Path) -> Result<Value> {
    let r = envsim::formats::read_rdf(path)?;
    for w in &r.warnings {
        crate::note(format_args!("{w}"));
    }
    let mut out = json!({ "format": "rdf", "method": r.method, "road_type": r.road_type });
    let o = out.as_object_mut().context("object")?;
    match &r.kind {
        RdfKind::PolyLine { x, z_left, z_right } => {
            o.insert("points".into(), json!(x.len()));
            o.insert("x_range".into(), range(x.iter().copied()));
            let dx = x.windows(2).map(|w| w[1] - w[0]);
            o.insert("x_increment_range".into(), range(dx));
            o.insert("z_left_range".into(), range(z_left.iter().copied()));
            o.insert(
                "z_right_range".into(),
                z_right
                    .as_ref()
                    .map_or(Value::Null, |z| range(z.iter().copied())),
            );
        }
        RdfKind::Plank {
            start,
            length,
            height,
            bevel,
            offset,
        } => {
            o.insert("plank".into(), json!({"start": start, "length": length, "height": height, "bevel": bevel, "offset": offset}));
        }
        RdfKind::Flat { offset } => {
            o.insert("offset".into(), json!(offset));
        }
        RdfKind::Mesh {
            nodes,
            elements,
            mu,
        } => {
            o.insert("nodes".into(), json!(nodes.len()));
            o.insert("elements".into(), json!(elements.len()));
            for (k, name) in ["x_range", "y_range", "z_range"].iter().enumerate() {
                o.insert((*name).into(), range(nodes.iter().map(|n| n[k])));
            }
            o.insert("mu_range".into(), range(mu.iter().copied()));
        }
        _ => {}
    }
    Ok(out)
}

fn tir(path: &Path) -> Result<Value> {
    let t = read_tir(path)?;
    let mut sections = serde_json::Map::new();
    for (name, keys) in t.to_map() {
        let mut m = serde_json::Map::new();
        for (k, v) in keys {
            m.insert(
                k,
                match v {
                    TirValue::Number(x) => json!(x),
                    TirValue::Text(s) => json!(s),
                },
            );
        }
        sections.insert(name, Value::Object(m));
    }
    let geometry = match envsim::tir::geometry(&t) {
        Ok(g) => {
            let cam = g.cam(g.fnomin);
            json!({"r0": g.r0, "fnomin": g.fnomin, "cz": g.cz, "half_contact_length": g.half_contact_length(g.fnomin),
                   "cam_at_fnomin": {"a_e": cam.a_e, "b_e": cam.b_e, "c_e": cam.c_e, "l_s": cam.l_s}})
        }
        Err(e) => json!({"error": e.to_string()}),
    };
    let ring = match envsim::tir::ring_params(&t) {
        Ok(m) => json!({"defined": m.params.is_some(), "notes": m.notes}),
        Err(e) => json!({"error": e.to_string()}),
    };
    Ok(json!({
        "format": "tir",
        "units_si": t.units.is_si(),
        "sections": Value::Object(sections),
        "envelope": geometry,
        "ring_model": ring,
        "unconverted": t.unconverted(),
        "tables": tir_tables(&t),
    }))
}

/// Every table of a `.tir` file: where it is, its columns, rows and the
/// range of each column (SI); the values themselves are `read_tir`'s.
fn tir_tables(t: &envsim::formats::tir::TirFile) -> Value {
    let tables: Vec<Value> = t
        .tables()
        .iter()
        .map(|tb| {
            let ranges: Value = match &tb.values {
                Some(rows) => {
                    let width = rows.first().map_or(0, Vec::len);
                    (0..width)
                        .map(|k| range(rows.iter().map(|r| r[k])))
                        .collect()
                }
                None => Value::String("not all numbers".into()),
            };
            json!({
                "section": tb.section,
                "block": tb.block,
                "line": tb.line,
                "columns": tb.columns.join(" "),
                "rows": tb.cells.len(),
                "column_ranges": ranges,
            })
        })
        .collect();
    Value::Array(tables)
}

/// The longest CSV line `info` reads (1 MiB): `/dev/zero` or a one-line
/// 50 MB file is refused at its first line instead of read whole.
const MAX_CSV_LINE: u64 = 1 << 20;

/// A column name as `info` prints it: as written when it is short and
/// plain, else through the quote rule (escaped, cut at 60 characters).
fn column_name(s: &str) -> String {
    let q = envsim::formats::quote(s);
    if q.len() == s.len() + 2 {
        s.to_string()
    } else {
        q
    }
}

fn csv_info(path: &Path) -> Result<Value> {
    let f = std::fs::File::open(path).with_context(|| path.display().to_string())?;
    let mut rows = 0usize;
    let mut delim: Option<u8> = None;
    let mut header: Option<Vec<String>> = None;
    let mut ranges: Vec<(f64, f64)> = Vec::new();
    let mut columns = 0usize;
    let mut reader = std::io::BufReader::new(f);
    let mut buf = Vec::new();
    for i in 0.. {
        buf.clear();
        let n = (&mut reader)
            .take(MAX_CSV_LINE + 1)
            .read_until(b'\n', &mut buf)
            .with_context(|| format!("{}:{}", path.display(), i + 1))?;
        if n == 0 {
            break;
        }
        if n as u64 > MAX_CSV_LINE {
            anyhow::bail!(
                "{}:{}: line longer than {MAX_CSV_LINE} bytes: not a CSV table (starts {})",
                path.display(),
                i + 1,
                envsim::formats::quote_bytes(&buf)
            );
        }
        let line = String::from_utf8_lossy(&buf);
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let d = *delim.get_or_insert_with(|| {
            [b'\t', b';', b',']
                .into_iter()
                .find(|&c| t.as_bytes().contains(&c))
                .unwrap_or(b',')
        });
        let cells: Vec<&str> = t.split(d as char).map(str::trim).collect();
        if header.is_none() && rows == 0 && cells.iter().any(|c| c.parse::<f64>().is_err()) {
            header = Some(cells.iter().map(|c| column_name(c)).collect());
            columns = cells.len();
            continue;
        }
        columns = columns.max(cells.len());
        ranges.resize(columns, (f64::INFINITY, f64::NEG_INFINITY));
        for (k, c) in cells.iter().enumerate() {
            if let Ok(x) = c.parse::<f64>() {
                ranges[k] = (ranges[k].0.min(x), ranges[k].1.max(x));
            }
        }
        rows += 1;
    }
    let names = header.unwrap_or_else(|| (1..=columns).map(|k| format!("column {k}")).collect());
    let cols: Vec<Value> = names
        .iter()
        .enumerate()
        .map(|(k, n)| {
            let r = ranges
                .get(k)
                .filter(|r| r.0 <= r.1)
                .map_or(Value::Null, |r| json!([r.0, r.1]));
            json!({"name": n, "range": r})
        })
        .collect();
    let d = match delim.unwrap_or(b',') {
        b'\t' => "tab".to_string(),
        c => (c as char).to_string(),
    };
    Ok(json!({"format": "csv", "rows": rows, "columns": cols, "delimiter": d}))
}

/// Keys printed after the others (the long lists: summary first).
const LAST: [&str; 4] = ["sections", "tables", "blocks", "channels"];

/// `long section 1,m` … `long section 341,m` as one line: "long section
/// 1 … 341,m (341 long sections)"; other channels as they are.
fn fold_channels(channels: &[Value]) -> Vec<Value> {
    let number = |c: &Value| {
        c.as_str()
            .and_then(|s| s.strip_prefix("long section "))
            .and_then(|s| s.strip_suffix(",m"))
            .and_then(|n| n.trim().parse::<u64>().ok())
    };
    let mut out = Vec::new();
    let mut i = 0;
    while i < channels.len() {
        let Some(first) = number(&channels[i]) else {
            out.push(channels[i].clone());
            i += 1;
            continue;
        };
        let mut j = i + 1;
        while j < channels.len() && number(&channels[j]) == Some(first + (j - i) as u64) {
            j += 1;
        }
        out.push(if j - i > 2 {
            Value::String(format!(
                "long section {first} … {},m ({} long sections)",
                first + (j - i - 1) as u64,
                j - i
            ))
        } else {
            channels[i].clone()
        });
        if j - i <= 2 {
            j = i + 1;
        }
        i = j;
    }
    out
}

/// A string of the text listing (a key, a file's text value, a note): as
/// written when it has no control character and at most [`MAX_PLAIN`]
/// bytes, else through the quote rule (escaped, cut at 60 characters), so
/// no file reaches the terminal raw.
fn plain(s: &str) -> String {
    if s.len() <= MAX_PLAIN && !s.chars().any(char::is_control) {
        s.to_string()
    } else {
        envsim::formats::quote(s)
    }
}

/// The longest string [`plain`] prints as written (a note is shorter).
const MAX_PLAIN: usize = 1024;

/// A value as the text listing prints it, by the rules every message
/// follows: a number in shortest round-trip form (`{:?}`: `1e308`, not 309
/// digits), a string by [`plain`]; an array `[a, b]` of such.
fn scalar(v: &Value) -> String {
    match v {
        Value::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
            (Some(i), _, _) => i.to_string(),
            (_, Some(u), _) => u.to_string(),
            (_, _, Some(f)) => format!("{f:?}"),
            _ => n.to_string(),
        },
        Value::String(s) => plain(s),
        Value::Array(a) => {
            let items: Vec<String> = a.iter().map(scalar).collect();
            format!("[{}]", items.join(", "))
        }
        other => other.to_string(),
    }
}

fn text(v: &Value, indent: usize, out: &mut String) {
    if let Value::Object(m) = v {
        let ordered = m
            .iter()
            .filter(|(k, _)| !LAST.contains(&k.as_str()))
            .chain(LAST.iter().filter_map(|k| m.get_key_value(*k)));
        for (k, x) in ordered {
            let folded;
            let x = match x {
                Value::Array(a) if k == "channels" => {
                    folded = Value::Array(fold_channels(a));
                    &folded
                }
                _ => x,
            };
            match x {
                Value::Object(_) => {
                    out.push_str(&format!("{:indent$}{}:\n", "", plain(k)));
                    text(x, indent + 2, out);
                }
                Value::Array(a)
                    if a.iter().all(|e| !e.is_object())
                        && (a.len() > 2 || LAST.contains(&k.as_str())) =>
                {
                    out.push_str(&format!("{:indent$}{}:\n", "", plain(k)));
                    for e in a {
                        out.push_str(&format!("{:indent$}  {}\n", "", scalar(e)));
                    }
                }
                Value::Array(a) if a.iter().any(Value::is_object) => {
                    out.push_str(&format!("{:indent$}{}:\n", "", plain(k)));
                    for (n, e) in a.iter().enumerate() {
                        out.push_str(&format!("{:indent$}  {} {}:\n", "", plain(k), n + 1));
                        text(e, indent + 4, out);
                    }
                }
                _ => out.push_str(&format!("{:indent$}{}: {}\n", "", plain(k), scalar(x))),
            }
        }
    }
}

/// Run `envsim info`.
pub fn run(a: InfoArgs) -> Result<()> {
    let v = match kind_of(&a.file, a.format)? {
        InfoFormat::Crg => crg(&a.file)?,
        InfoFormat::Rdf => rdf(&a.file)?,
        InfoFormat::Tir => tir(&a.file)?,
        InfoFormat::Csv => csv_info(&a.file)?,
    };
    let s = if a.json {
        serde_json::to_string_pretty(&v)? + "\n"
    } else {
        let mut s = String::new();
        text(&v, 0, &mut s);
        s
    };
    use std::io::Write;
    let stdout = std::io::stdout();
    let mut lock = stdout.lock();
    lock.write_all(s.as_bytes())?;
    lock.flush()?;
    Ok(())
}
