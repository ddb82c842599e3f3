//! `envsim filter --threads N` (N > 1, and N = 1 for a regular file): the
//! profile in blocks, filtered in parallel, written in order (one thread: in
//! turn, on this thread, in pieces that stay in the core's cache:
//! `Batches::next_serial`).
//!
//! A regular CSV file is read in byte blocks parsed on the rayon pool
//! (`io::blockread`: the serial reader's lines, checks and first error); other
//! inputs (standard input, pipes, field files, `--dx`, `--resample`) are
//! read row by row. Each batch of `N` blocks of rows is filtered on the pool
//! in pieces of a few thousand rows (so that the threads share the work
//! evenly while the writer or another process takes a core), each from its
//! own samples plus the envelope's halo of its neighbours
//! (`Envelope::apply_span`, exact), and formatted as CSV on those threads;
//! the finished blocks are written in order, and for a regular file the
//! batch before is written while the next one is read and filtered. Memory
//! is bounded by two batches of `N × block` rows plus halos, whatever the
//! input's length, and the output is byte-identical to one thread's.

use anyhow::{Result, anyhow};
use envsim::envelope::Envelope;
use rayon::prelude::*;

use crate::io::out::format_row;
use crate::io::{CsvOut, ProfileReader};

/// The size of one write of formatted rows.
const WRITE_PIECE: usize = 1 << 16;

/// Rows per block at most with one thread.
const SERIAL_BLOCK: usize = 8192;

/// One finished block: its rows as CSV text, or as numbers (`x, z, w,
/// beta`) when one is not finite.
enum Block {
    Text(Vec<u8>, u64),
    Numbers(Vec<[f64; 4]>),
}

/// Appends rows until `zs` holds `want` or the input ends; returns whether
/// it ended.
fn fill_rows(
    reader: &mut ProfileReader,
    xs: &mut Vec<f64>,
    zs: &mut Vec<f64>,
    want: usize,
) -> Result<bool> {
    while zs.len() < want {
        match reader.next_row()? {
            Some(row) => {
                xs.push(row.x);
                zs.push(row.v[0]);
            }
            None => return Ok(true),
        }
    }
    Ok(false)
}

/// The rows read and the outputs computed so far.
struct Batches<'a> {
    env: &'a Envelope,
    /// Text buffers written out, to be filled again.
    spare: &'a Spare,
    pool: &'a rayon::ThreadPool,
    name: String,
    halo: usize,
    block: usize,
    batch: usize,
    /// Samples `base ..` of the profile; outputs from `done` on are still to
    /// be computed (`done - base` is at most one halo).
    xs: Vec<f64>,
    zs: Vec<f64>,
    base: usize,
    done: usize,
    eof: bool,
}

impl Batches<'_> {
    /// Reads (with `fill`, see [`fill_rows`]) until the next batch's last
    /// output has its halo ahead, and filters and formats the batch on the
    /// pool; `None` at the end.
    fn next(
        &mut self,
        fill: impl FnOnce(&mut Vec<f64>, &mut Vec<f64>, usize) -> Result<bool>,
    ) -> Result<Option<Vec<Block>>> {
        if self.eof {
            return Ok(None);
        }
        let want = self.done + self.batch + self.halo - self.base;
        self.eof = fill(&mut self.xs, &mut self.zs, want)?;
        let n_read = self.base + self.zs.len();
        if self.eof && n_read < envsim::pipeline::MIN_SAMPLES {
            return Ok(None);
        }
        let end = if self.eof {
            n_read
        } else {
            self.done + self.batch
        };
        let (halo, base, env, name) = (self.halo, self.base, self.env, &self.name);
        // Pieces of a block (see [`Batches::piece`]), not whole blocks, are
        // the tasks: a thread slowed down by the writer or by another
        // process leaves the rest of its block to the others.
        let starts: Vec<usize> = (self.done..end).step_by(self.piece()).collect();
        let (piece, spare) = (self.piece(), self.spare);
        let (xs, zs) = (&self.xs, &self.zs);
        let blocks: Vec<Result<Block>> = self.pool.install(|| {
            starts
                .par_iter()
                .map(|&a| {
                    let b = (a + piece).min(end);
                    let lo = a.saturating_sub(halo).max(base);
                    let hi = (b + halo).min(n_read);
                    let (mut w, mut beta) = (vec![0.0; b - a], vec![0.0; b - a]);
                    env.apply_span(&zs[lo - base..hi - base], a - lo, &mut w, &mut beta)
                        .map_err(|e| anyhow!("{name}: {e}"))?;
                    let rows = (a..b)
                        .zip(w.iter().zip(&beta))
                        .map(|(i, (&w, &beta))| [xs[i - base], zs[i - base], w, beta]);
                    // Formatted here, on this thread; a block with a
                    // non-finite value goes back as numbers, for the writer
                    // to report in its own words.
                    let popped = spare.lock().map(|mut v| v.pop()).ok().flatten();
                    let mut text = popped.unwrap_or_default();
                    text.clear();
                    text.reserve(80 * (b - a));
                    let mut buf = ryu::Buffer::new();
                    for row in rows.clone() {
                        if format_row(&mut text, &mut buf, &row).is_err() {
                            return Ok(Block::Numbers(rows.collect()));
                        }
                    }
                    Ok(Block::Text(text, (b - a) as u64))
                })
                .collect()
        });
        let blocks = blocks.into_iter().collect::<Result<Vec<_>>>()?;
        self.done = end;
        self.keep_halo();
        Ok(Some(blocks))
    }
}

/// Buffers of the one-thread path, reused from piece to piece.
#[derive(Default)]
struct Scratch {
    w: Vec<f64>,
    beta: Vec<f64>,
    text: Vec<u8>,
}

impl Batches<'_> {
    /// One thread: reads (with `fill`) like [`Batches::next`], then filters,
    /// formats and writes the batch here, in pieces of [`Batches::piece`]
    /// outputs, formatted into [`WRITE_PIECE`] bytes of text at a time, so
    /// that what one piece touches stays in the cache and no buffer is
    /// allocated again; `false` at the end.
    fn next_serial(
        &mut self,
        fill: impl FnOnce(&mut Vec<f64>, &mut Vec<f64>, usize) -> Result<bool>,
        s: &mut Scratch,
        out: &mut CsvOut,
    ) -> Result<bool> {
        if self.eof {
            return Ok(false);
        }
        let want = self.done + self.batch + self.halo - self.base;
        self.eof = fill(&mut self.xs, &mut self.zs, want)?;
        let n_read = self.base + self.zs.len();
        if self.eof && n_read < envsim::pipeline::MIN_SAMPLES {
            return Ok(false);
        }
        let end = if self.eof {
            n_read
        } else {
            self.done + self.batch
        };
        let (base, halo, piece) = (self.base, self.halo, self.piece());
        let mut buf = ryu::Buffer::new();
        let mut rows = 0u64;
        for a in (self.done..end).step_by(piece) {
            let b = (a + piece).min(end);
            let lo = a.saturating_sub(halo).max(base);
            let hi = (b + halo).min(n_read);
            s.w.resize(b - a, 0.0);
            s.beta.resize(b - a, 0.0);
            self.env
                .apply_span(
                    &self.zs[lo - base..hi - base],
                    a - lo,
                    &mut s.w,
                    &mut s.beta,
                )
                .map_err(|e| anyhow!("{}: {e}", self.name))?;
            for (i, (&w, &beta)) in (a..b).zip(s.w.iter().zip(&s.beta)) {
                let row = [self.xs[i - base], self.zs[i - base], w, beta];
                if format_row(&mut s.text, &mut buf, &row).is_err() {
                    // The rows before, then this one through the writer's
                    // own check, which names it.
                    out.formatted_rows(&s.text, rows)?;
                    s.text.clear();
                    return out.row(&row).map(|()| true);
                }
                rows += 1;
                if s.text.len() >= WRITE_PIECE {
                    out.formatted_rows(&s.text, rows)?;
                    s.text.clear();
                    rows = 0;
                }
            }
        }
        out.formatted_rows(&s.text, rows)?;
        s.text.clear();
        self.done = end;
        self.keep_halo();
        Ok(true)
    }

    /// Outputs filtered at once by one thread: 4096, or eight halos when
    /// the window is wider (the halos on both sides are filtered again).
    fn piece(&self) -> usize {
        4096.max(8 * self.halo).min(self.block.max(1))
    }

    /// Drops the samples more than a halo behind the next output.
    fn keep_halo(&mut self) {
        let keep_from = self.done.saturating_sub(self.halo).max(self.base);
        self.xs.drain(..keep_from - self.base);
        self.zs.drain(..keep_from - self.base);
        self.base = keep_from;
    }
}

/// Text buffers of blocks already written (used again: a new one of this
/// size would fault its pages in).
type Spare = std::sync::Mutex<Vec<Vec<u8>>>;

/// Writes finished blocks in order; their buffers go to `spare`.
fn write(out: &mut CsvOut, blocks: Vec<Block>, spare: &Spare) -> Result<()> {
    for blk in blocks {
        match blk {
            Block::Text(text, n) => {
                // In pieces the size of a write buffer: one write of a whole
                // block costs the kernel several times more per byte.
                let mut pieces = text.chunks(WRITE_PIECE).peekable();
                while let Some(p) = pieces.next() {
                    let rows = if pieces.peek().is_none() { n } else { 0 };
                    out.formatted_rows(p, rows)?;
                }
                if let Ok(mut v) = spare.lock() {
                    v.push(text);
                }
            }
            Block::Numbers(rows) => {
                for row in rows {
                    out.row(&row)?;
                }
            }
        }
    }
    Ok(())
}

/// Filters the whole profile of `reader` into `out` with `threads` threads
/// and blocks of `block` rows. Errors as the streaming path (the reader's
/// messages name the file and line; fewer than 2 rows is an error).
pub fn filter_blocks(
    env: &Envelope,
    reader: &mut ProfileReader,
    mut out: CsvOut,
    threads: usize,
    block: usize,
) -> Result<()> {
    // `threads` blocks per batch (the output does not depend on it), on
    // at most one worker per core: more workers than cores only spin in
    // rayon's idle loop (--threads 1024 --block 1 took 49 s for 4002 rows).
    // One thread: blocks small enough that a block's bytes, columns and
    // text stay in the core's cache between the reading, the filtering and
    // the writing (about 200 kB of CSV).
    let block = if threads == 1 {
        block.min(SERIAL_BLOCK)
    } else {
        block
    };
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.min(workers))
        .build()
        .map_err(|e| anyhow!("cannot start {threads} threads: {e}"))?;
    let spare = Spare::default();
    let mut b = Batches {
        env,
        spare: &spare,
        pool: &pool,
        name: reader.name().to_string(),
        halo: env.halo(),
        block,
        batch: threads * block,
        xs: Vec::new(),
        zs: Vec::new(),
        base: 0,
        done: 0,
        eof: false,
    };
    let mut s = Scratch::default();
    match reader.blocks(threads, block)? {
        Some(mut rows) if threads == 1 => {
            // One thread: read, filter and write in turn.
            while b.next_serial(
                |xs, zs, want| rows.fill(&pool, xs, zs, want),
                &mut s,
                &mut out,
            )? {}
        }
        None if threads == 1 => {
            while b.next_serial(
                |xs, zs, want| fill_rows(reader, xs, zs, want),
                &mut s,
                &mut out,
            )? {}
        }
        Some(mut rows) => {
            // The batch before is written here while the pool reads and
            // filters the next one; a write error is about earlier rows, so
            // it comes first.
            let mut ready: Option<Vec<Block>> = None;
            loop {
                let (mut next, mut wrote) = (None, Ok(()));
                pool.in_place_scope(|s| {
                    s.spawn(|_| {
                        next = Some(b.next(|xs, zs, want| rows.fill(&pool, xs, zs, want)));
                    });
                    if let Some(blocks) = ready.take() {
                        wrote = write(&mut out, blocks, &spare);
                    }
                });
                wrote?;
                match next.expect("the batch task ran")? {
                    Some(blocks) => ready = Some(blocks),
                    None => break,
                }
            }
        }
        None => {
            while let Some(blocks) = b.next(|xs, zs, want| fill_rows(reader, xs, zs, want))? {
                write(&mut out, blocks, &spare)?;
            }
        }
    }
    envsim::pipeline::enough_samples(b.base + b.zs.len())
        .map_err(|e| anyhow::Error::new(e).context(b.name.clone()))?;
    out.finish()
}
