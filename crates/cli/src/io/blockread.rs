//! The rest of a regular CSV file read in byte blocks that are parsed on
//! several threads, with the serial reader's rows, checks and messages.
//!
//! The file is read in the chunks the serial reader's line-length guard sees
//! (the same offsets, so a line too long is reported where it would be);
//! the bytes are cut into blocks at their last `\n` and each block is parsed
//! by its own record splitter (`io::records`, the serial reader's) on the
//! rayon pool, its `\r` alone made `\n` first (as `io::lines` does for the
//! serial reader). A block's line numbers come from the line breaks counted
//! before it, and the splitter gives each record its own line within the
//! block, so every record names its line, as in the serial path. The blocks are taken in file order: the
//! first error in the file wins, in the serial reader's words. A block
//! holding a quote (a field may then span lines), a file without `\n` (lines
//! ending in `\r` alone) or a read error hands the rest of the input to one
//! csv reader, row by row, as the serial path reads it.

use std::fs::File;
use std::io::{self, Read, Seek, SeekFrom};

use anyhow::{Result, anyhow};
use csv::ByteRecord;
use indicatif::ProgressBar;
use rayon::prelude::*;

use super::fastrows::FastRows;
use super::lines::{Track, lone_cr_to_lf};
use super::profile::{Row, RowSpec, check_spacing};
use super::record::{RecordCtx, Resume};
use super::records::Records;
use super::table::{CSV_BUF, LineGuard, MAX_LINE, csv_builder};

const CHUNK: u64 = CSV_BUF as u64;
/// Bytes the record splitter of one block takes at a time.
const BLOCK_BUF: usize = 1 << 16;

/// Pieces of a block parsed as separate tasks with several threads.
const PARTS: usize = 4;

/// The file read chunk by chunk at the serial reader's offsets, each chunk
/// through its line-length guard.
struct Raw {
    file: File,
    guard: LineGuard,
    /// File offset of the next read.
    pos: u64,
    eof: bool,
}

impl Raw {
    /// Opens `path` at `offset` (a record boundary); returns the reader and
    /// the bytes from `offset` to the first chunk it reads.
    fn open(path: &str, name: &str, offset: u64, sniffed: u64) -> Result<(Raw, Vec<u8>)> {
        let mut file = File::open(path).map_err(|e| anyhow!("cannot open {name}: {e}"))?;
        let read_err = |e: io::Error| anyhow::Error::new(e).context(format!("reading {name}"));
        // The serial guard saw the bytes before `sniffed` (delimiter
        // detection), then whole chunks from there on.
        let (start, from_chunk) = if offset < sniffed {
            (sniffed, false)
        } else {
            (sniffed + (offset - sniffed) / CHUNK * CHUNK, true)
        };
        let mut guard = LineGuard::default();
        let mut head = Vec::new();
        let mut buf = vec![0; CHUNK as usize];
        let mut at = 0u64;
        while at < start {
            let want = (start - at).min(CHUNK) as usize;
            let n = file.read(&mut buf[..want]).map_err(read_err)?;
            if n == 0 {
                break;
            }
            // (these reads passed the serial guard: only its state matters)
            let _ = guard.account(&buf[..n]);
            if at + n as u64 > offset {
                let from = offset.saturating_sub(at) as usize;
                head.extend_from_slice(&buf[from..n]);
            }
            at += n as u64;
        }
        file.seek(SeekFrom::Start(at)).map_err(read_err)?;
        let mut raw = Raw {
            file,
            guard,
            pos: at,
            eof: false,
        };
        if from_chunk {
            let mut first = Vec::new();
            raw.chunk(&mut first)
                .map_err(|e| super::table::read_error(name, e))?;
            head.extend_from_slice(&first[(offset - start) as usize..]);
        }
        Ok((raw, head))
    }

    /// Appends the next chunk to `out` (one read, as the serial reader's).
    fn chunk(&mut self, out: &mut Vec<u8>) -> io::Result<usize> {
        let old = out.len();
        out.resize(old + CHUNK as usize, 0);
        let n = match self.file.read(&mut out[old..]) {
            Ok(n) => n,
            Err(e) => {
                out.truncate(old);
                return Err(e);
            }
        };
        out.truncate(old + n);
        self.pos += n as u64;
        self.eof = n == 0;
        self.guard.account(&out[old..])?;
        Ok(n)
    }
}

/// Bytes already read, then the rest of the file, then a read error met
/// while reading ahead: the input of the row-by-row csv reader.
struct Rest {
    bytes: Vec<u8>,
    at: usize,
    raw: Option<Raw>,
    error: Option<io::Error>,
}

impl Read for Rest {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if self.at == self.bytes.len() {
            if let Some(e) = self.error.take() {
                self.raw = None;
                return Err(e);
            }
            let Some(raw) = self.raw.as_mut() else {
                return Ok(0);
            };
            self.bytes.clear();
            self.at = 0;
            if raw.chunk(&mut self.bytes)? == 0 {
                return Ok(0);
            }
        }
        let n = buf.len().min(self.bytes.len() - self.at);
        buf[..n].copy_from_slice(&self.bytes[self.at..self.at + n]);
        self.at += n;
        Ok(n)
    }
}

/// The row-by-row reader of the rest of the input.
struct Serial {
    rdr: csv::Reader<Track<Rest>>,
    /// The line of the first byte it reads.
    line0: u64,
}

/// One parsed block.
pub(crate) struct Parsed {
    pub xs: Vec<f64>,
    pub zs: Vec<f64>,
    pub first: Option<Row>,
    pub last: Option<Row>,
    /// The error that ended the block.
    pub err: Option<anyhow::Error>,
}

/// What the parse of a block needs.
pub(crate) struct Parse<'a> {
    pub ctx: &'a RecordCtx,
    pub spec: &'a RowSpec,
    pub spacing: Option<f64>,
    /// The plain lines' reader (`None`: every line through the splitter).
    pub fast: Option<FastRows>,
}

impl Parse<'_> {
    /// The rows of `bytes` (starting at line `line0`, its lone `\r` made
    /// `\n`), checked as the serial reader checks them; the spacing of the
    /// first row is checked by the caller.
    /// The columns go to `cols` (cleared first: buffers of an earlier block).
    pub(crate) fn block(&self, bytes: &[u8], line0: u64, cols: (Vec<f64>, Vec<f64>)) -> Parsed {
        let cap = bytes.len() / 16;
        let (mut xs, mut zs) = cols;
        xs.clear();
        zs.clear();
        xs.reserve(cap);
        zs.reserve(cap);
        let mut p = Parsed {
            xs,
            zs,
            first: None,
            last: None,
            err: None,
        };
        // The plain lines first (`io::fastrows`), then the rest of the block
        // (from the first line that is not plain) through the splitter.
        let (mut start, mut line0) = (0, line0);
        if let Some(fast) = &self.fast {
            let t = fast.lines(bytes, None, &mut p.xs, &mut p.zs);
            if let Some((x, z)) = t.last {
                let row = |line, x, z| {
                    let mut v = [0.0; super::profile::MAX_VALUES];
                    v[0] = z;
                    Row { line, x, v }
                };
                p.first = Some(row(line0, p.xs[0], p.zs[0]));
                p.last = Some(row(line0 + t.lines - 1, x, z));
            }
            start = t.bytes;
            line0 += t.lines;
        }
        if start == bytes.len() {
            return p;
        }
        // The serial reader's record splitter (`io::records`): the same
        // records and lines as the csv reader (a block holds no quote). A
        // block starts within the file (the serial reader read its first
        // rows), so a byte order mark there is a field's, as the csv reader
        // reads it.
        let mut rdr = Records::new(
            Track::new(&bytes[start..], BLOCK_BUF),
            self.ctx.delimiter,
            BLOCK_BUF,
        )
        .mid_input();
        let mut rec = ByteRecord::new();
        loop {
            let first = p.last.is_none();
            // (reading a slice cannot fail)
            let line = match rdr.read(&mut rec) {
                Ok(Some(line)) => line0 - 1 + line,
                Ok(None) => break,
                Err(e) => {
                    p.err = Some(anyhow!("{}: {e}", self.ctx.name));
                    break;
                }
            };
            let row = self
                .ctx
                .check_width(&rec, line)
                .and_then(|_| self.spec.parse(self.ctx, &rec, line, 0.0))
                .and_then(|row| match &p.last {
                    Some(prev) => {
                        let x_name = self.spec.x_name();
                        check_spacing(&self.ctx.name, x_name, self.spacing, prev, &row)?;
                        Ok(row)
                    }
                    None => Ok(row),
                });
            let row = match row {
                Ok(row) => row,
                Err(e) => {
                    p.err = Some(e);
                    break;
                }
            };
            if first {
                p.first = Some(row);
            }
            p.xs.push(row.x);
            p.zs.push(row.v[0]);
            p.last = Some(row);
        }
        p
    }
}

/// What [`BlockRows::next_block`] found.
enum Next {
    Block(Vec<u8>),
    Serial,
    End,
}

/// The rows of a regular CSV file after its first rows, parsed in blocks on
/// several threads (see the module's documentation); made by
/// [`super::ProfileReader::blocks`].
pub struct BlockRows {
    raw: Option<Raw>,
    /// Bytes read and not yet in a block, from line `buf_line` on.
    buf: Vec<u8>,
    buf_line: u64,
    error: Option<io::Error>,
    ctx: RecordCtx,
    spec: RowSpec,
    spacing: Option<f64>,
    prev: Row,
    queued: Vec<Row>,
    target: usize,
    /// Blocks parsed at once.
    jobs: usize,
    serial: Option<Serial>,
    bar: ProgressBar,
    done: bool,
    /// Buffers of parsed blocks, used again for the next ones (a buffer
    /// allocated per block faults its pages in every time).
    spare_bytes: Vec<Vec<u8>>,
    spare_cols: Vec<(Vec<f64>, Vec<f64>)>,
}

impl BlockRows {
    /// The rest of the file of `resume`, after the rows `queued` (already
    /// checked, `prev` the last row read); blocks of about `block_rows` rows,
    /// `threads` of them parsed at once.
    pub(crate) fn open(
        resume: Resume,
        spec: RowSpec,
        spacing: Option<f64>,
        prev: Row,
        queued: Vec<Row>,
        threads: usize,
        block_rows: usize,
    ) -> Result<BlockRows> {
        let (raw, head) = Raw::open(
            &resume.path,
            &resume.ctx.name,
            resume.offset,
            resume.sniffed,
        )?;
        // About 24 bytes a row, at most 64 MiB a block; several threads
        // parse [`PARTS`] pieces of a block each, so that a thread slowed
        // down (by the writer, or by another process on its core) leaves
        // pieces for the others to take.
        let parts = if threads > 1 { PARTS } else { 1 };
        let target = (block_rows.saturating_mul(24) / parts).clamp(1, 64 << 20);
        let mut buf = Vec::with_capacity(target + 2 * CHUNK as usize);
        buf.extend_from_slice(&head);
        Ok(BlockRows {
            raw: Some(raw),
            buf,
            buf_line: resume.line,
            error: None,
            ctx: resume.ctx,
            spec,
            spacing,
            prev,
            queued,
            target,
            jobs: threads.max(1) * parts,
            serial: None,
            bar: resume.bar,
            done: false,
            spare_bytes: Vec::new(),
            spare_cols: Vec::new(),
        })
    }

    /// The next block: whole lines of about the target size.
    fn next_block(&mut self) -> Next {
        let Some(raw) = self.raw.as_mut() else {
            return Next::Serial;
        };
        loop {
            if raw.eof || self.buf.len() >= self.target {
                // At the last `\n` within the target size (else the first
                // after it); at the end of the input, all that is left.
                let t = self.target.min(self.buf.len());
                let cut = match self.buf[..t].iter().rposition(|&b| b == b'\n') {
                    Some(p) => Some(p + 1),
                    None => match self.buf[t..].iter().position(|&b| b == b'\n') {
                        Some(p) => Some(t + p + 1),
                        None if raw.eof => Some(self.buf.len()),
                        None => None,
                    },
                };
                match cut {
                    Some(0) => return Next::End,
                    Some(c) => {
                        let mut rest = self.spare_bytes.pop().unwrap_or_else(|| {
                            Vec::with_capacity(self.target + 2 * CHUNK as usize)
                        });
                        rest.clear();
                        rest.extend_from_slice(&self.buf[c..]);
                        self.buf.truncate(c);
                        return Next::Block(std::mem::replace(&mut self.buf, rest));
                    }
                    // Lines that do not end in `\n`: read row by row.
                    None if self.buf.len() > self.target + MAX_LINE + 2 * CHUNK as usize => {
                        return Next::Serial;
                    }
                    None => {}
                }
            }
            if let Err(e) = raw.chunk(&mut self.buf) {
                self.error = Some(e);
                return Next::Serial;
            }
        }
    }

    /// From here on, the rest of the input (`bytes` first) row by row.
    fn go_serial(&mut self, mut bytes: Vec<u8>) {
        bytes.extend_from_slice(&self.buf);
        self.buf = Vec::new();
        let rest = Rest {
            bytes,
            at: 0,
            raw: self.raw.take(),
            error: self.error.take(),
        };
        self.serial = Some(Serial {
            rdr: csv_builder(self.ctx.delimiter).from_reader(Track::new(rest, CHUNK as usize)),
            line0: self.buf_line,
        });
    }

    /// Appends rows (x to `xs`, the height to `zs`) until `zs` holds `want`
    /// or the input ends; returns whether it ended.
    pub fn fill(
        &mut self,
        pool: &rayon::ThreadPool,
        xs: &mut Vec<f64>,
        zs: &mut Vec<f64>,
        want: usize,
    ) -> Result<bool> {
        for r in self.queued.drain(..) {
            xs.push(r.x);
            zs.push(r.v[0]);
        }
        while zs.len() < want && !self.done {
            if self.serial.is_some() {
                self.fill_serial(xs, zs, want)?;
                continue;
            }
            // The raw blocks first; then the scans for line breaks and
            // quotes and the lone `\r` pass, block by block on the pool (with
            // several threads they are not serial work).
            let mut raw = Vec::with_capacity(self.jobs);
            let mut tail = None;
            while raw.len() < self.jobs {
                match self.next_block() {
                    Next::Block(b) => raw.push(b),
                    other => {
                        tail = Some(other);
                        break;
                    }
                }
            }
            let scans: Vec<(u64, bool)> = if raw.len() > 1 {
                pool.install(|| raw.par_iter().map(|b| scan(b)).collect())
            } else {
                raw.iter().map(|b| scan(b)).collect()
            };
            // A quoted field may hold line breaks: from the first block with
            // a quote on, the rest of the input is read row by row.
            let quoted = raw.split_off(scans.iter().position(|s| s.1).unwrap_or(raw.len()));
            // (a block ends in `\n`, or at the end of the input)
            let lones: Vec<u64> = if raw.len() > 1 {
                pool.install(|| raw.par_iter_mut().map(|b| lone_cr_to_lf(b, None)).collect())
            } else {
                raw.iter_mut().map(|b| lone_cr_to_lf(b, None)).collect()
            };
            let mut blocks = Vec::with_capacity(raw.len());
            for ((b, &(lines, _)), lone) in raw.into_iter().zip(&scans).zip(lones) {
                blocks.push((b, self.buf_line));
                self.buf_line += lines + lone;
            }
            if !quoted.is_empty() {
                self.go_serial(quoted.concat());
            } else {
                match tail {
                    Some(Next::Serial) => self.go_serial(Vec::new()),
                    Some(Next::End) => {
                        self.done = true;
                        self.bar.finish_and_clear();
                    }
                    _ => {}
                }
            }
            let parse = Parse {
                ctx: &self.ctx,
                spec: &self.spec,
                spacing: self.spacing,
                fast: self.spec.fast_rows(&self.ctx, self.spacing),
            };
            let jobs: Vec<_> = blocks
                .iter()
                .map(|(b, line0)| (b, *line0, self.spare_cols.pop().unwrap_or_default()))
                .collect();
            // One block is parsed here: on the pool it would be parsed on
            // another core, away from the caches that then read it.
            let parsed: Vec<Parsed> = if jobs.len() == 1 {
                jobs.into_iter()
                    .map(|(b, line0, cols)| parse.block(b, line0, cols))
                    .collect()
            } else {
                pool.install(|| {
                    jobs.into_par_iter()
                        .map(|(b, line0, cols)| parse.block(b, line0, cols))
                        .collect()
                })
            };
            self.spare_bytes.extend(blocks.into_iter().map(|(b, _)| b));
            for p in parsed {
                if let Some(first) = &p.first {
                    let x_name = self.spec.x_name();
                    check_spacing(&self.ctx.name, x_name, self.spacing, &self.prev, first)?;
                }
                xs.extend_from_slice(&p.xs);
                zs.extend_from_slice(&p.zs);
                if let Some(last) = p.last {
                    self.prev = last;
                }
                if let Some(e) = p.err {
                    return Err(e);
                }
                self.spare_cols.push((p.xs, p.zs));
            }
            if let Some(raw) = &self.raw {
                self.bar.set_position(raw.pos);
            }
        }
        Ok(self.done)
    }

    /// [`BlockRows::fill`] from the row-by-row reader.
    fn fill_serial(&mut self, xs: &mut Vec<f64>, zs: &mut Vec<f64>, want: usize) -> Result<()> {
        let s = self.serial.as_mut().expect("the row-by-row reader");
        let mut rec = ByteRecord::new();
        while zs.len() < want {
            let got = s
                .rdr
                .read_byte_record(&mut rec)
                .map_err(|e| self.ctx.csv_error(e, s.line0))?;
            let end = s.rdr.position().byte();
            if !got || s.rdr.get_ref().comment_at_end(end, &rec) {
                self.done = true;
                self.bar.finish_and_clear();
                break;
            }
            let pos = s.rdr.position();
            let line = s.rdr.get_ref().line_of(pos.byte(), pos.line(), &rec) + (s.line0 - 1);
            self.ctx.check_width(&rec, line)?;
            let row = self.spec.parse(&self.ctx, &rec, line, 0.0)?;
            let x_name = self.spec.x_name();
            check_spacing(&self.ctx.name, x_name, self.spacing, &self.prev, &row)?;
            xs.push(row.x);
            zs.push(row.v[0]);
            self.prev = row;
        }
        Ok(())
    }
}

/// The `\n` in `bytes` and whether it holds a quote.
fn scan(bytes: &[u8]) -> (u64, bool) {
    let (mut lines, mut quote) = (0u64, false);
    for c in bytes.chunks(4096) {
        let mut n = 0u32;
        let mut q = false;
        for &b in c {
            n += (b == b'\n') as u32;
            q |= b == b'"';
        }
        lines += n as u64;
        quote |= q;
    }
    (lines, quote)
}
