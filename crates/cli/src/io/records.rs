//! The records of a CSV input as the csv reader of [`super::table::csv_builder`]
//! reads them (`#` comments, blank lines skipped, any field count, quotes),
//! found line by line with `memchr` instead of byte by byte: a line without
//! a quote is split at the delimiter, and only a record holding a quote is
//! handed to `csv_core`, the csv crate's own state machine, from its first
//! byte to its end (it may span lines).
//!
//! The input comes through [`Track`] (every `\r` alone already a `\n`), so a
//! line ends at `\n`, after a `\r` or not; a UTF-8 byte order mark at the
//! start is skipped, as the csv reader skips it. Each record comes with its
//! own 1-based line (comments and blank lines counted) and its position
//! (the byte offset of its first byte, its line, its index).
//! `io::tests::records_are_the_csv_readers` checks all of this against the
//! csv reader on random texts.

use std::io::{self, Read};

use csv::ByteRecord;
use memchr::memchr;

use super::lines::Track;

/// Records of the input `R`; see the module documentation.
pub(crate) struct Records<R> {
    src: Track<R>,
    /// Bytes read and not yet consumed: `buf[at..end]`.
    buf: Vec<u8>,
    at: usize,
    end: usize,
    /// The input offset of `buf[0]`.
    base: u64,
    /// The 1-based line of the byte at `at`.
    line: u64,
    records: u64,
    eof: bool,
    started: bool,
    /// A UTF-8 byte order mark at the start is skipped (the start of an input).
    skip_bom: bool,
    delimiter: u8,
    /// For records with quotes: built at the first one (building it costs
    /// as much as splitting a thousand plain records).
    core: Option<csv_core::Reader>,
    out: Vec<u8>,
    ends: Vec<usize>,
    /// How many bytes one refill asks the source for.
    cap: usize,
}

impl<R: Read> Records<R> {
    /// The records of `src` with fields separated by `delimiter`, read
    /// `capacity` bytes at a time.
    pub(crate) fn new(src: Track<R>, delimiter: u8, capacity: usize) -> Records<R> {
        Records {
            src,
            buf: Vec::new(),
            at: 0,
            end: 0,
            base: 0,
            line: 1,
            records: 0,
            eof: false,
            started: false,
            skip_bom: true,
            delimiter,
            core: None,
            out: vec![0; 256],
            ends: vec![0; 16],
            cap: capacity.max(1),
        }
    }

    /// The same records from a line within an input (not its start): a byte
    /// order mark there is part of the first field, as the csv reader reads it.
    pub(crate) fn mid_input(mut self) -> Records<R> {
        self.skip_bom = false;
        self
    }

    /// Where the next record's reading starts: the input offset and its line.
    pub(crate) fn position(&self) -> (u64, u64) {
        (self.base + self.at as u64, self.line)
    }

    /// Reads more input after the unconsumed bytes; `false` at its end.
    fn refill(&mut self) -> io::Result<bool> {
        if self.eof {
            return Ok(false);
        }
        if self.at > 0 {
            self.base += self.at as u64;
            self.buf.copy_within(self.at..self.end, 0);
            self.end -= self.at;
            self.at = 0;
        }
        // (the buffer only grows: no bytes are cleared for a read)
        if self.buf.len() < self.end + self.cap {
            self.buf.resize(self.end + self.cap, 0);
        }
        let n = loop {
            match self.src.read(&mut self.buf[self.end..self.end + self.cap]) {
                Ok(n) => break n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        };
        self.end += n;
        if n == 0 {
            self.eof = true;
        }
        if !self.started && (self.end >= 3 || self.eof) {
            self.started = true;
            if self.skip_bom && self.buf[..self.end].starts_with(b"\xef\xbb\xbf") {
                self.at = 3;
            }
        }
        Ok(n > 0)
    }

    /// Reads the next record into `rec` (its position set); returns its
    /// line, `None` at the end of the input.
    #[inline]
    pub(crate) fn read(&mut self, rec: &mut ByteRecord) -> io::Result<Option<u64>> {
        loop {
            if !self.started {
                self.refill()?;
                continue;
            }
            if let Some(line) = self.read_short(rec) {
                return Ok(Some(line));
            }
            let rest = &self.buf[self.at..self.end];
            let (len, next) = match memchr(b'\n', rest) {
                Some(i) => (i, i + 1),
                None if !self.eof => {
                    self.refill()?;
                    continue;
                }
                None if rest.is_empty() => return Ok(None),
                None => (rest.len(), rest.len()),
            };
            let mut text = &rest[..len];
            if let [head @ .., b'\r'] = text {
                text = head;
            }
            if text.is_empty() || text[0] == b'#' {
                self.at += next;
                self.line += (next > len) as u64;
                continue;
            }
            let (line, start) = (self.line, self.base + self.at as u64);
            if memchr(b'"', text).is_some() {
                self.quoted(rec)?;
            } else {
                rec.clear();
                let mut field = text;
                while let Some(i) = memchr(self.delimiter, field) {
                    rec.push_field(&field[..i]);
                    field = &field[i + 1..];
                }
                rec.push_field(field);
                self.at += next;
                self.line += (next > len) as u64;
            }
            let mut pos = csv::Position::new();
            pos.set_byte(start).set_line(line).set_record(self.records);
            rec.set_position(Some(pos));
            self.records += 1;
            return Ok(Some(line));
        }
    }

    /// [`Records::read`] for the common line: shorter than 64 bytes, ending
    /// in `\n` within the next 64 bytes read, without a quote. The line
    /// breaks, quotes and delimiters of those 64 bytes are found at once
    /// (16 bytes per comparison); `None` (nothing consumed) for any other
    /// line.
    #[inline]
    fn read_short(&mut self, rec: &mut ByteRecord) -> Option<u64> {
        let window: &[u8; 64] = self.buf[..self.end]
            .get(self.at..self.at + 64)?
            .try_into()
            .ok()?;
        let (nl, quote, delim) = masks(window, self.delimiter);
        if nl == 0 {
            return None;
        }
        let len = nl.trailing_zeros() as usize;
        let before = (1u64 << len) - 1;
        if quote & before != 0 {
            return None;
        }
        let text_len = if len > 0 && window[len - 1] == b'\r' {
            len - 1
        } else {
            len
        };
        if text_len == 0 || window[0] == b'#' {
            return None;
        }
        rec.clear();
        let mut from = 0;
        let mut d = delim & ((1u64 << text_len) - 1);
        while d != 0 {
            let i = d.trailing_zeros() as usize;
            rec.push_field(&window[from..i]);
            from = i + 1;
            d &= d - 1;
        }
        rec.push_field(&window[from..text_len]);
        let line = self.line;
        let mut pos = csv::Position::new();
        pos.set_byte(self.base + self.at as u64)
            .set_line(line)
            .set_record(self.records);
        rec.set_position(Some(pos));
        self.records += 1;
        self.at += len + 1;
        self.line += 1;
        Some(line)
    }

    /// The record at `at` (which holds a quote) by `csv_core`, to its end.
    fn quoted(&mut self, rec: &mut ByteRecord) -> io::Result<()> {
        let delimiter = self.delimiter;
        let mut core = self.core.take().unwrap_or_else(|| {
            let mut core = csv_core::ReaderBuilder::new()
                .delimiter(delimiter)
                .comment(Some(b'#'))
                .build();
            // One record read first, so that it strips no byte order mark
            // from a record in the middle of the input (it does on its first
            // read; the one at the start is skipped by `Records`).
            let _ = core.read_record(b"-\n", &mut [0; 4], &mut [0; 4]);
            core
        });
        let r = self.quoted_with(&mut core, rec);
        self.core = Some(core);
        r
    }

    /// [`Records::quoted`] with its `csv_core` reader.
    fn quoted_with(&mut self, core: &mut csv_core::Reader, rec: &mut ByteRecord) -> io::Result<()> {
        use csv_core::ReadRecordResult as R;
        let (mut nout, mut nend) = (0, 0);
        loop {
            let input = &self.buf[self.at..self.end];
            let (res, i, o, e) =
                core.read_record(input, &mut self.out[nout..], &mut self.ends[nend..]);
            self.line += memchr::memchr_iter(b'\n', &input[..i]).count() as u64;
            self.at += i;
            nout += o;
            nend += e;
            match res {
                // (at the end of the input, the next call, with no input,
                // ends the record)
                R::InputEmpty => {
                    self.refill()?;
                }
                R::OutputFull => {
                    let n = self.out.len();
                    self.out.resize(2 * n, 0);
                }
                R::OutputEndsFull => {
                    let n = self.ends.len();
                    self.ends.resize(2 * n, 0);
                }
                R::Record | R::End => break,
            }
        }
        rec.clear();
        let mut from = 0;
        for &end in &self.ends[..nend] {
            rec.push_field(&self.out[from..end]);
            from = end;
        }
        Ok(())
    }
}

/// Bit `i` set where `window[i]` is `\n`, `"` and `delimiter`.
#[inline]
fn masks(window: &[u8; 64], delimiter: u8) -> (u64, u64, u64) {
    use wide::u8x16;
    let (nl, quote, delim) = (
        u8x16::splat(b'\n'),
        u8x16::splat(b'"'),
        u8x16::splat(delimiter),
    );
    let (mut n, mut q, mut d) = (0u64, 0u64, 0u64);
    for (k, part) in window.chunks_exact(16).enumerate() {
        let v = u8x16::new(part.try_into().expect("16 bytes"));
        n |= (v.simd_eq(nl).to_bitmask() as u64) << (16 * k);
        q |= (v.simd_eq(quote).to_bitmask() as u64) << (16 * k);
        d |= (v.simd_eq(delim).to_bitmask() as u64) << (16 * k);
    }
    (n, q, d)
}
