//! Every output of every subcommand goes through [`OutFile`].
//!
//! * `-` (or no `-o`): standard output; a closed standard output (`>&-`) is an
//!   error, not a silent success.
//! * A regular file or a new path: written atomically. A temporary file with an
//!   unpredictable name is created exclusively (`O_EXCL`, so a planted symlink
//!   is never followed) in the same directory, filled, `fsync`ed and renamed
//!   over the target on success; it is removed on error and on SIGINT/SIGTERM
//!   (exit 130/143), so the previous file stays intact until the new one is
//!   complete.
//! * Anything else — a FIFO, a character device, `/dev/stdout`, a symlink (its
//!   target) — is opened and written through, never replaced.
//! * An output that is one of the inputs (same device and inode) is refused
//!   before anything is written (exit 2).
//!
//! The file side is [`envsim::output::FileOut`], the one implementation that
//! `envsim study` and the Python module use too; this module adds standard
//! output, the input check and the signal handler.

use std::cell::RefCell;
use std::io::{self, BufWriter, Write};
use std::os::fd::AsFd;
use std::path::Path;
use std::rc::{Rc, Weak};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, bail};
use envsim::output::FileOut;

use crate::UsageError;

/// Whether standard output was closed when the process started.
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Call first in `main`: records whether stdout is open and installs the
/// SIGINT/SIGTERM handler that removes temporary outputs.
pub fn init() {
    STDOUT_CLOSED.store(stdout_was_closed(), Ordering::Relaxed);
    use signal_hook::consts::{SIGINT, SIGTERM};
    if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) {
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                envsim::output::remove_pending();
                std::process::exit(128 + sig);
            }
        });
    }
}

/// Whether fd 1 was closed when the process started. The Rust runtime
/// reopens a closed standard descriptor on `/dev/null` read-write before
/// `main`, where a shell's `>/dev/null` opens it write-only; so a read-write
/// `/dev/null` on fd 1 (or no fd 1 at all) means it was closed.
fn stdout_was_closed() -> bool {
    if io::stdout().as_fd().try_clone_to_owned().is_err() {
        return true;
    }
    let on_null = std::fs::read_link("/proc/self/fd/1").is_ok_and(|p| p == Path::new("/dev/null"));
    if !on_null {
        return false;
    }
    let Ok(info) = std::fs::read_to_string("/proc/self/fdinfo/1") else {
        return false;
    };
    info.lines()
        .find_map(|l| l.strip_prefix("flags:"))
        .and_then(|f| u32::from_str_radix(f.trim(), 8).ok())
        .is_some_and(|flags| flags & 0o3 == 0o2)
}

/// Standard output, or an error if it was closed when the process started.
pub fn stdout() -> Result<io::StdoutLock<'static>> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        bail!("standard output is closed: nothing can be written (give -o FILE)");
    }
    Ok(io::stdout().lock())
}

/// Refuses an output that is one of the inputs (`-` is standard input).
/// Standard output counts too: `envsim filter a.csv >> a.csv` is refused.
pub fn check_not_input(output: Option<&str>, inputs: &[&str]) -> Result<()> {
    let out_path = match output {
        None | Some("-") => "/dev/stdout",
        Some(p) => p,
    };
    for input in inputs {
        let in_path = if *input == "-" { "/dev/stdin" } else { input };
        if envsim::output::same_file(Path::new(out_path), Path::new(in_path)) {
            let shown = output.unwrap_or("standard output");
            return Err(UsageError(format!(
                "the output {shown} is the input {}: refusing to overwrite it \
                     (nothing was written; write to another file)",
                super::display_name(input)
            ))
            .into());
        }
    }
    Ok(())
}

enum Sink {
    Stdout(io::StdoutLock<'static>),
    File(FileOut),
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match self {
            Sink::Stdout(s) => s.write(buf),
            Sink::File(f) => f.write(buf),
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match self {
            Sink::Stdout(s) => s.flush(),
            Sink::File(f) => f.flush(),
        }
    }
}

/// An output being written; see the module docs. Call [`OutFile::commit`] on
/// success: dropping it uncommitted removes a temporary file.
pub struct OutFile {
    w: BufWriter<Sink>,
    name: String,
}

/// The size of the writes to the sink.
const OUT_BUF: usize = 1 << 16;

impl OutFile {
    /// Opens the output `path` (`None` or `-`: standard output), refusing one
    /// that is one of `inputs`.
    pub fn create(path: Option<&str>, inputs: &[&str]) -> Result<OutFile> {
        check_not_input(path, inputs)?;
        let (sink, name) = match path {
            None | Some("-") => (Sink::Stdout(stdout()?), "<stdout>".to_string()),
            Some(p) => (Sink::File(FileOut::create(Path::new(p))?), p.to_string()),
        };
        Ok(OutFile {
            w: BufWriter::with_capacity(OUT_BUF, sink),
            name,
        })
    }

    /// Flushes, syncs a temporary file to disk and renames it over the target.
    pub fn commit(self) -> Result<()> {
        let name = self.name;
        let sink = self
            .w
            .into_inner()
            .map_err(|e| e.into_error())
            .with_context(|| format!("cannot write {name}"))?;
        if let Sink::File(f) = sink {
            f.commit()?;
        }
        Ok(())
    }
}

impl Write for OutFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.w.write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        self.w.write_all(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.w.flush()
    }
}

/// A shared output that the input side flushes before it waits for more input
/// (see [`flush_waiting`]), so rows leave as soon as they are known.
pub type SharedOut = Rc<RefCell<OutFile>>;

thread_local! {
    static WAITING: RefCell<Vec<Weak<RefCell<OutFile>>>> = const { RefCell::new(Vec::new()) };
    static DEFERRED: RefCell<Option<io::Error>> = const { RefCell::new(None) };
}

/// Registers `out` to be flushed whenever an input is about to wait.
pub fn flush_when_waiting(out: &SharedOut) {
    WAITING.with(|w| w.borrow_mut().push(Rc::downgrade(out)));
}

/// Flushes every registered output (called by the input before a read that
/// may block). A write error is kept and returned by [`take_deferred_error`].
pub fn flush_waiting() {
    WAITING.with(|w| {
        w.borrow_mut().retain(|o| o.strong_count() > 0);
        for o in w.borrow().iter() {
            if let Some(o) = o.upgrade()
                && let Ok(mut o) = o.try_borrow_mut()
                && let Err(e) = o.flush()
            {
                DEFERRED.with(|d| *d.borrow_mut() = Some(e));
            }
        }
    });
}

/// A write error met by [`flush_waiting`], if any.
pub fn take_deferred_error() -> Option<io::Error> {
    DEFERRED.with(|d| d.borrow_mut().take())
}

/// Writes `s` as one CSV field (quoted when it holds `,`, `"` or a line break).
fn push_field(line: &mut Vec<u8>, s: &str) {
    if s.contains([',', '"', '\n', '\r']) {
        line.push(b'"');
        line.extend_from_slice(s.replace('"', "\"\"").as_bytes());
        line.push(b'"');
    } else {
        line.extend_from_slice(s.as_bytes());
    }
}

/// The shortest text that reads back to finite `v`, byte for byte what
/// `ryu` writes: `zmij` (the same shortest digits and the same layout, in
/// about half the time) below `1e16` in magnitude, `ryu` from there on,
/// where `zmij` writes the exponent as `e+16` and `ryu` as `e16`
/// (`io::tests::shortest_is_ryu` checks the two agree).
#[inline]
pub(crate) fn shortest<'a>(z: &'a mut zmij::Buffer, r: &'a mut ryu::Buffer, v: f64) -> &'a [u8] {
    // (+0 is every row's `beta` of SCP and of a flat road)
    if v.to_bits() == 0 {
        b"0.0"
    } else if v.abs() < 1e16 {
        z.format_finite(v).as_bytes()
    } else {
        r.format_finite(v).as_bytes()
    }
}

/// Appends one row of [`CsvOut`]'s format to `line`: the numbers in the
/// shortest form that reads back to the same `f64` (ryu's bytes, see
/// [`shortest`]), comma-separated, a newline. A value equal (bit for bit)
/// to the one before it is not formatted again: its text is copied.
/// `Err(i)` if value `i` is not finite (nothing is then appended).
#[inline]
pub fn format_row(line: &mut Vec<u8>, buf: &mut ryu::Buffer, values: &[f64]) -> Result<(), usize> {
    let _ = buf;
    if let Some(i) = values.iter().position(|v| !v.is_finite()) {
        return Err(i);
    }
    if values.is_empty() {
        line.push(b'\n');
        return Ok(());
    }
    let last = values.len().div_ceil(GROUP) - 1;
    for (g, group) in values.chunks(GROUP).enumerate() {
        // The group's numbers are all formatted before the first is copied:
        // a text copied right after the formatter wrote it is read while its
        // stores are still on their way to the cache (a store-forwarding
        // stall of about 20 cycles a number).
        let mut z: [zmij::Buffer; GROUP] = std::array::from_fn(|_| zmij::Buffer::new());
        let mut r: [ryu::Buffer; GROUP] = std::array::from_fn(|_| ryu::Buffer::new());
        let mut texts: [&[u8]; GROUP] = [b""; GROUP];
        let mut prev = None;
        for (((t, z), r), v) in texts.iter_mut().zip(&mut z).zip(&mut r).zip(group) {
            *t = match prev {
                Some((bits, text)) if bits == v.to_bits() => text,
                _ => shortest(z, r, *v),
            };
            prev = Some((v.to_bits(), *t));
        }
        // Into zeroed room at the end of `line` (every piece moved in fixed
        // sizes, see [`copy_small`]), then cut to the row's length.
        let start = line.len();
        line.resize(start + GROUP * 25 + 32, 0);
        let row = &mut line[start..];
        let mut at = 0;
        for t in &texts[..group.len()] {
            copy_small(&mut row[at..at + 32], t);
            at += t.len();
            row[at] = b',';
            at += 1;
        }
        if g == last {
            row[at - 1] = b'\n';
        }
        line.truncate(start + at);
    }
    Ok(())
}

/// Numbers of a row formatted before they are copied ([`format_row`]).
const GROUP: usize = 4;

/// `dst[..src.len()] = src` for `src` of at most 32 bytes, in two
/// overlapping moves of a fixed size (no call to `memcpy`, whose dispatch
/// on the length costs more than the copy).
#[inline(always)]
fn copy_small(dst: &mut [u8], src: &[u8]) {
    let n = src.len();
    debug_assert!(n <= 32 && dst.len() >= 32);
    if n >= 16 {
        dst[..16].copy_from_slice(&src[..16]);
        dst[n - 16..n].copy_from_slice(&src[n - 16..]);
    } else if n >= 8 {
        dst[..8].copy_from_slice(&src[..8]);
        dst[n - 8..n].copy_from_slice(&src[n - 8..]);
    } else if n >= 4 {
        dst[..4].copy_from_slice(&src[..4]);
        dst[n - 4..n].copy_from_slice(&src[n - 4..]);
    } else {
        for (d, s) in dst.iter_mut().zip(src) {
            *d = *s;
        }
    }
}

/// A CSV writer of numeric rows (a header, then numbers in the shortest form
/// that reads back to the same `f64`, ryu). A non-finite value is never
/// written: it is an error. Rows leave as soon as they are written when the
/// input is slow (the output is flushed before the input waits).
pub struct CsvOut {
    out: SharedOut,
    header: Vec<String>,
    buf: ryu::Buffer,
    line: Vec<u8>,
    rows: u64,
}

impl CsvOut {
    /// Creates the output (`None` or `-` is stdout; see [`OutFile::create`])
    /// and writes the header.
    pub fn create<S: AsRef<str>>(
        path: Option<&str>,
        inputs: &[&str],
        header: &[S],
    ) -> Result<CsvOut> {
        let out = Rc::new(RefCell::new(OutFile::create(path, inputs)?));
        flush_when_waiting(&out);
        let header: Vec<String> = header.iter().map(|h| h.as_ref().to_string()).collect();
        let mut line = Vec::with_capacity(256);
        for (i, h) in header.iter().enumerate() {
            if i > 0 {
                line.push(b',');
            }
            push_field(&mut line, h);
        }
        line.push(b'\n');
        out.borrow_mut().write_all(&line)?;
        Ok(CsvOut {
            out,
            header,
            buf: ryu::Buffer::new(),
            line,
            rows: 0,
        })
    }

    /// Writes one row of numbers (as many as the header has columns).
    pub fn row(&mut self, values: &[f64]) -> Result<()> {
        debug_assert_eq!(values.len(), self.header.len());
        self.rows += 1;
        self.line.clear();
        if let Err(i) = format_row(&mut self.line, &mut self.buf, values) {
            bail!(
                "output row {}: {} is not finite ({:?}); nothing non-finite is written",
                self.rows,
                self.header.get(i).map(String::as_str).unwrap_or("?"),
                values[i]
            );
        }
        if let Some(e) = take_deferred_error() {
            return Err(e.into());
        }
        self.out.borrow_mut().write_all(&self.line)?;
        Ok(())
    }

    /// Writes `rows` rows already formatted by [`format_row`] (so that
    /// threads can format blocks of rows while this one writes).
    pub fn formatted_rows(&mut self, text: &[u8], rows: u64) -> Result<()> {
        self.rows += rows;
        if let Some(e) = take_deferred_error() {
            return Err(e.into());
        }
        self.out.borrow_mut().write_all(text)?;
        Ok(())
    }

    /// Completes the output (flush; an atomic file is renamed into place).
    pub fn finish(self) -> Result<()> {
        if let Some(e) = take_deferred_error() {
            return Err(e.into());
        }
        let out = Rc::try_unwrap(self.out)
            .map_err(|_| anyhow::anyhow!("internal: output still shared"))?
            .into_inner();
        out.commit()
    }
}
