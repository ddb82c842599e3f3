//! The I/O floor of `envsim filter`: the least a program can do that reads a
//! CSV road profile and writes its effective road with the crates the CLI
//! uses. It reads `x,z` (csv `ByteRecord`, fields trimmed, `#` comments,
//! fast-float2), refuses a missing or unreadable field, a non-finite number,
//! a row with another field count, and an `x` that does not increase or is
//! not uniformly spaced (within `1e-6` of the first spacing, as the CLI
//! checks), and writes `x,z,w,beta` with `w = z` and `beta = 0` (shortest
//! round trip) through a 64 KiB `BufWriter` to standard output. No
//! allocation per row; an error message is built only when there is an
//! error.
//!
//! The numbers are written with `ryu` (issue 24's floor), or with `--zmij`
//! with `zmij` (about twice as fast, the formatter the CLI uses; `ryu` from
//! `1e16` in magnitude on, where `zmij` writes `e+16`): the fastest
//! formatting these crates give, the limit for a CLI that formats with
//! `zmij`. Either way a row's two numbers are formatted before either is
//! written (a text copied right after it was formatted waits for the
//! formatter's stores: a store-forwarding stall).
//!
//! ```text
//! cargo build --release -p envsim-cli --example io_floor
//! target/release/examples/io_floor road.csv > out.csv
//! target/release/examples/io_floor road.csv --zmij > out.csv
//! ```
//!
//! Its `x,z,w` columns are the bytes `envsim filter --model scp` writes
//! (`crates/cli/tests/io_floor.rs`); `make compare` and
//! `benches/floor_pairs.py` time it against `envsim filter --model scp` and
//! `--model dec` on the same file and print the ratios.
use std::io::{BufWriter, Write};
use std::process::ExitCode;

/// Field `i` of `rec` as a finite number.
#[inline]
fn num(rec: &csv::ByteRecord, i: usize, path: &str) -> Result<f64, String> {
    let line = || rec.position().map_or(0, |p| p.line());
    let raw = rec
        .get(i)
        .ok_or_else(|| format!("{path}:{}: missing field {}", line(), i + 1))?
        .trim_ascii();
    match fast_float2::parse::<f64, _>(raw) {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!(
            "{path}:{}: field {} is not a finite number",
            line(),
            i + 1
        )),
    }
}

/// The formatter of the floor's numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmt {
    /// `ryu` (issue 24's floor).
    Ryu,
    /// `zmij` below `1e16` in magnitude, `ryu` from there on (the same bytes).
    Zmij,
}

/// `v` as text: `zmij` below `1e16` in magnitude with [`Fmt::Zmij`], else `ryu`.
#[inline(always)]
fn text<'a>(fmt: Fmt, r: &'a mut ryu::Buffer, z: &'a mut zmij::Buffer, v: f64) -> &'a [u8] {
    if fmt == Fmt::Zmij && v.abs() < 1e16 {
        z.format_finite(v).as_bytes()
    } else {
        r.format_finite(v).as_bytes()
    }
}

/// Reads `path` and writes the rows to `sink` through a 64 KiB buffer,
/// the numbers formatted with `ryu`.
pub fn run<W: Write>(path: &str, sink: W) -> Result<(), String> {
    run_with(path, sink, Fmt::Ryu)
}

/// [`run`] with the numbers formatted by `fmt`.
pub fn run_with<W: Write>(path: &str, sink: W, fmt: Fmt) -> Result<(), String> {
    let mut rdr = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .buffer_capacity(1 << 16)
        .from_path(path)
        .map_err(|e| format!("{path}: {e}"))?;
    let mut out = BufWriter::with_capacity(1 << 16, sink);
    let io = |e: std::io::Error| format!("writing: {e}");
    out.write_all(b"x,z,w,beta\n").map_err(io)?;
    let mut rec = csv::ByteRecord::new();
    let (mut prev, mut first) = (None::<f64>, None::<f64>);
    let (mut rx, mut rz) = (ryu::Buffer::new(), ryu::Buffer::new());
    let (mut zx, mut zz) = (zmij::Buffer::new(), zmij::Buffer::new());
    while rdr
        .read_byte_record(&mut rec)
        .map_err(|e| format!("{path}: {e}"))?
    {
        let (x, z) = (num(&rec, 0, path)?, num(&rec, 1, path)?);
        if let Some(p) = prev {
            let d = x - p;
            let line = || rec.position().map_or(0, |p| p.line());
            if !(d > 0.0 && d.is_finite()) {
                return Err(format!(
                    "{path}:{}: x is not increasing ({x:?} after {p:?})",
                    line()
                ));
            }
            match first {
                None => first = Some(d),
                Some(dx) if (d - dx).abs() > 1e-6 * dx => {
                    return Err(format!(
                        "{path}:{}: spacing is not uniform ({d:?} where the first is {dx:?})",
                        line()
                    ));
                }
                Some(_) => {}
            }
        }
        prev = Some(x);
        let xs = text(fmt, &mut rx, &mut zx, x);
        let zs = text(fmt, &mut rz, &mut zz, z);
        for part in [xs, b",", zs, b",", zs, b",0.0\n"] {
            out.write_all(part).map_err(io)?;
        }
    }
    out.flush().map_err(io)
}

#[allow(dead_code)] // (also compiled into `tests/io_floor.rs`, which has its own `main`)
fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (path, fmt) = match &args[..] {
        [p] => (p, Fmt::Ryu),
        [p, z] if z == "--zmij" => (p, Fmt::Zmij),
        _ => {
            eprintln!("usage: io_floor ROAD.csv [--zmij] > OUT.csv");
            return ExitCode::from(2);
        }
    };
    match run_with(path, std::io::stdout().lock(), fmt) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("io_floor: {e}");
            ExitCode::FAILURE
        }
    }
}
