//! Profiles (`x` plus value columns) and single columns streamed from CSV.

use std::collections::VecDeque;

use anyhow::{Result, anyhow, bail};
use envsim::road::Resampler;

use csv::ByteRecord;

use super::blockread::BlockRows;
use super::record::RecordCtx;
use super::table::{CsvFormat, TableReader};

/// What to read from a profile-like input.
#[derive(Debug, Clone)]
pub struct ProfileOptions {
    /// The name of the `x` column (default `x`).
    pub x_col: Option<String>,
    /// The value columns to read, in order (e.g. `["z"]`, or `["w", "beta"]`).
    pub value_cols: Vec<String>,
    /// How many trailing `value_cols` may be absent (read as 0, see
    /// [`ProfileReader::present`]).
    pub optional_cols: usize,
    /// The spacing, for input without an `x` column.
    pub dx: Option<f64>,
    /// Resample onto a uniform grid of this spacing.
    pub resample: Option<f64>,
    /// Delimiter and field-count rule.
    pub csv: CsvFormat,
    /// Factor applied to the `x` column as it is read.
    pub x_scale: f64,
    /// Factor applied to the first value column (the height) as it is read.
    pub z_scale: f64,
}

impl ProfileOptions {
    /// Options reading `value_cols` after `x` (or `x_col`), no scaling,
    /// delimiter detected.
    pub fn columns(x_col: Option<String>, value_cols: Vec<String>, dx: Option<f64>) -> Self {
        ProfileOptions {
            x_col,
            value_cols,
            optional_cols: 0,
            dx,
            resample: None,
            csv: CsvFormat::default(),
            x_scale: 1.0,
            z_scale: 1.0,
        }
    }
}

/// The maximum number of value columns of a [`Row`].
pub const MAX_VALUES: usize = 4;

/// One row of a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// The input line it came from (for resampled rows: the line that closed
    /// the interval it lies in).
    pub line: u64,
    /// Travelled distance.
    pub x: f64,
    /// The requested values, in the order of [`ProfileOptions::value_cols`].
    pub v: [f64; MAX_VALUES],
}

/// Streams a uniformly spaced profile (`x` plus value columns) from CSV.
///
/// Holds O(1) memory: the input is never buffered beyond the current row.
pub struct ProfileReader {
    table: Box<TableReader>,
    spec: RowSpec,
    dx: f64,
    /// The input spacing given with `--dx` (for input without `x`).
    in_dx: f64,
    x0: f64,
    /// Index of the next row when `x` is synthesised from `--dx`.
    index: u64,
    prev: Option<Row>,
    first_spacing: Option<f64>,
    resampler: Option<Resampler>,
    queue: VecDeque<Row>,
    done: bool,
}

impl ProfileReader {
    /// Opens `path` (`-` is stdin), finds the columns, and reads ahead as far as
    /// needed to know the spacing ([`ProfileReader::dx`]).
    pub fn open(path: &str, opts: &ProfileOptions) -> Result<ProfileReader> {
        if opts.value_cols.is_empty() || opts.value_cols.len() > MAX_VALUES {
            bail!("internal: between 1 and {MAX_VALUES} value columns can be read");
        }
        for (flag, v) in [
            ("--dx", opts.dx),
            ("--resample", opts.resample),
            ("--x-scale", Some(opts.x_scale)),
            ("--z-scale", Some(opts.z_scale)),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0)
            {
                return Err(crate::UsageError(format!(
                    "{flag} must be a positive finite number, got {v:?}"
                ))
                .into());
            }
        }
        let table = Box::new(TableReader::open(path, &opts.csv)?);
        let x_name = opts.x_col.clone().unwrap_or_else(|| "x".to_string());
        let required = opts.value_cols.len() - opts.optional_cols.min(opts.value_cols.len());
        let (x_idx, val_idx) = if table.header().is_some() {
            let x_idx = table.column_index(&x_name);
            if x_idx.is_none() && (opts.x_col.is_some() || opts.dx.is_none()) {
                if opts.x_col.is_some() {
                    return Err(table.missing_column(&x_name));
                }
                return Err(anyhow!(
                    "{}; give the spacing with --dx when there is no x column",
                    table.missing_column(&x_name)
                ));
            }
            let mut val_idx = Vec::new();
            for (i, c) in opts.value_cols.iter().enumerate() {
                let idx = table.column_index(c);
                if idx.is_none() && i < required {
                    return Err(table.missing_column(c));
                }
                val_idx.push(idx);
            }
            (x_idx, val_idx)
        } else {
            let width = table.width();
            let nv = opts.value_cols.len();
            if width == 1 {
                if opts.dx.is_none() {
                    bail!(
                        "{}: a single column without a header is read as {} alone: give its spacing with --dx",
                        table.name(),
                        opts.value_cols[0]
                    );
                }
                if required > 1 {
                    bail!(
                        "{}: one column without a header, but {} columns ({}) are needed",
                        table.name(),
                        required,
                        opts.value_cols[..required].join(", ")
                    );
                }
                (None, (0..nv).map(|i| (i == 0).then_some(0)).collect())
            } else {
                if width < 1 + required {
                    bail!(
                        "{}: {width} columns without a header, but x and {} are needed",
                        table.name(),
                        opts.value_cols[..required].join(", ")
                    );
                }
                let val_idx = (0..nv).map(|i| (1 + i < width).then_some(1 + i)).collect();
                (Some(0), val_idx)
            }
        };
        let mut r = ProfileReader {
            table,
            spec: RowSpec {
                x_idx,
                val_idx,
                names: opts.value_cols.clone(),
                x_name,
                x_scale: opts.x_scale,
                z_scale: opts.z_scale,
            },
            dx: opts.dx.unwrap_or(f64::NAN),
            in_dx: opts.dx.unwrap_or(f64::NAN),
            x0: 0.0,
            index: 0,
            prev: None,
            first_spacing: None,
            resampler: match opts.resample {
                Some(step) => Some(
                    Resampler::new(step, opts.value_cols.len())
                        .map_err(|e| crate::UsageError(format!("--resample: {e}")))?,
                ),
                None => None,
            },
            queue: VecDeque::new(),
            done: false,
        };
        let grid = r.table.grid_spacing().map(|dx| dx * opts.x_scale);
        r.prime(grid)?;
        Ok(r)
    }

    /// Reads the first rows: enough to know `x0` and the spacing. The
    /// spacing is `grid` when the input is a field file's grid (its rows'
    /// x are `u0 + i*du`, whose differences are `du` only to within
    /// rounding), else the difference of the first two x values.
    fn prime(&mut self, grid: Option<f64>) -> Result<()> {
        let first = self.read_raw()?;
        let Some(first) = first else {
            bail!("{}: empty input (no data rows)", self.table.name());
        };
        self.x0 = first.x;
        if let Some(r) = &self.resampler {
            self.dx = r.dx();
        } else if self.spec.x_idx.is_some() {
            // Need the second row to know the spacing.
            let second = self.read_raw()?;
            let Some(second) = second else {
                bail!(
                    "{}:{}: only one data row: the spacing cannot be known (give at least 2 rows)",
                    self.table.name(),
                    first.line
                );
            };
            self.first_spacing = grid;
            self.check_spacing(&first, &second)?;
            self.dx = grid.unwrap_or(second.x - first.x);
            self.first_spacing = Some(self.dx);
            self.queue.push_back(first);
            self.queue.push_back(second);
            self.prev = Some(second);
            return Ok(());
        }
        self.accept(first)?;
        Ok(())
    }

    /// Reads one input row as it is (no spacing checks).
    fn read_raw(&mut self) -> Result<Option<Row>> {
        if self.table.next_record()?.is_none() {
            return Ok(None);
        }
        // (used only without an x column)
        let x = self.x0 + self.index as f64 * self.in_dx;
        self.index += 1;
        let (rec, line, ctx) = self.table.record();
        self.spec.parse(ctx, rec, line, x).map(Some)
    }

    fn check_spacing(&self, prev: &Row, row: &Row) -> Result<()> {
        check_spacing(
            self.table.name(),
            &self.spec.x_name,
            self.first_spacing,
            prev,
            row,
        )
    }

    /// Takes a new input row into the queue (checking or resampling).
    fn accept(&mut self, row: Row) -> Result<()> {
        match self.resampler.as_mut() {
            None => {
                if let Some(prev) = self.prev
                    && self.spec.x_idx.is_some()
                {
                    self.check_spacing(&prev, &row)?;
                }
                self.queue.push_back(row);
            }
            Some(r) => {
                let n = self.spec.names.len();
                let queue = &mut self.queue;
                r.push(row.x, &row.v[..n], |x, vals| {
                    let mut v = [0.0; MAX_VALUES];
                    v[..n].copy_from_slice(vals);
                    queue.push_back(Row {
                        line: row.line,
                        x,
                        v,
                    });
                })
                .map_err(|e| match (e, self.prev) {
                    (envsim::road::Error::NotIncreasing { .. }, Some(prev)) => {
                        not_increasing(self.table.name(), &self.spec.x_name, &prev, &row)
                    }
                    (e, _) => {
                        anyhow::Error::new(e).context(format!("{}:{}", self.table.name(), row.line))
                    }
                })?;
            }
        }
        self.prev = Some(row);
        Ok(())
    }

    /// The next row of the (uniform) profile; `Ok(None)` at the end.
    pub fn next_row(&mut self) -> Result<Option<Row>> {
        // The common case first: nothing queued, no resampling, an x column.
        if self.queue.is_empty()
            && !self.done
            && self.resampler.is_none()
            && self.spec.x_idx.is_some()
            && let Some(prev) = self.prev
        {
            let Some(row) = self.read_raw()? else {
                self.done = true;
                return Ok(None);
            };
            self.check_spacing(&prev, &row)?;
            self.prev = Some(row);
            return Ok(Some(row));
        }
        loop {
            if let Some(r) = self.queue.pop_front() {
                return Ok(Some(r));
            }
            if self.done {
                return Ok(None);
            }
            match self.read_raw()? {
                Some(row) => self.accept(row)?,
                None => self.done = true,
            }
        }
    }

    /// The rest of the input as blocks to be parsed on several threads
    /// ([`BlockRows`]), when it is a regular CSV file with an x column read
    /// without resampling; `None` otherwise (then read on with
    /// [`ProfileReader::next_row`]). The rows read ahead come first.
    pub fn blocks(&mut self, threads: usize, block_rows: usize) -> Result<Option<BlockRows>> {
        if self.resampler.is_some() || self.spec.x_idx.is_none() || self.done {
            return Ok(None);
        }
        let (Some(resume), Some(prev)) = (self.table.resume(), self.prev) else {
            return Ok(None);
        };
        let queued: Vec<Row> = self.queue.drain(..).collect();
        BlockRows::open(
            resume,
            self.spec.clone(),
            self.first_spacing,
            prev,
            queued,
            threads,
            block_rows,
        )
        .map(Some)
    }

    /// The spacing of the profile (after resampling, the resampling step).
    pub fn dx(&self) -> f64 {
        self.dx
    }

    /// The first `x`.
    pub fn x0(&self) -> f64 {
        self.x0
    }

    /// The input's display name.
    pub fn name(&self) -> &str {
        self.table.name()
    }

    /// Whether value column `i` is present in the input (optional columns may
    /// be absent; they then read as 0).
    pub fn present(&self, i: usize) -> bool {
        self.spec.val_idx.get(i).is_some_and(|c| c.is_some())
    }

    /// About how many rows the input holds (a regular file's size over the
    /// length of the rows read so far), if that can be known.
    pub fn estimated_rows(&self) -> Option<u64> {
        self.table.estimated_rows()
    }

    /// The input's header, if it has one.
    pub fn header(&self) -> Option<&[String]> {
        self.table.header()
    }
}

/// Which fields of a record make a [`Row`], and their scaling.
#[derive(Debug, Clone)]
pub(crate) struct RowSpec {
    x_idx: Option<usize>,
    val_idx: Vec<Option<usize>>,
    names: Vec<String>,
    x_name: String,
    x_scale: f64,
    z_scale: f64,
}

impl RowSpec {
    /// `x` in field `x`, the height in field `z`, scaled (the unit tests'
    /// tables).
    #[cfg(test)]
    pub(crate) fn columns(x: usize, z: usize, x_scale: f64, z_scale: f64) -> RowSpec {
        RowSpec {
            x_idx: Some(x),
            val_idx: vec![Some(z)],
            names: vec!["z".to_string()],
            x_name: "x".to_string(),
            x_scale,
            z_scale,
        }
    }

    /// The row of record `rec` at `line`; `x` is used when there is no x
    /// column. Errors name the field and the line.
    pub(crate) fn parse(
        &self,
        ctx: &RecordCtx,
        rec: &ByteRecord,
        line: u64,
        x: f64,
    ) -> Result<Row> {
        let x = match self.x_idx {
            Some(i) => ctx.field(rec, line, i, &self.x_name)? * self.x_scale,
            None => x,
        };
        let mut v = [0.0; MAX_VALUES];
        for (k, idx) in self.val_idx.iter().enumerate() {
            if let Some(i) = idx {
                v[k] = ctx.field(rec, line, *i, &self.names[k])?;
            }
        }
        v[0] *= self.z_scale;
        if !(x.is_finite() && v[0].is_finite()) {
            bail!(
                "{}:{}: the scaled value is not finite (x = {x:?}, {} = {:?})",
                ctx.name,
                line,
                self.names[0],
                v[0]
            );
        }
        Ok(Row { line, x, v })
    }

    /// The reader of plain lines for a table with an `x` column and one
    /// value (`io::fastrows`); `None` for any other layout.
    pub(crate) fn fast_rows(
        &self,
        ctx: &RecordCtx,
        spacing: Option<f64>,
    ) -> Option<super::fastrows::FastRows> {
        let x = self.x_idx?;
        let [Some(z)] = self.val_idx[..] else {
            return None;
        };
        let (xs, zs) = (self.x_scale, self.z_scale);
        super::fastrows::FastRows::new((ctx.width, x, z), xs, zs, ctx.delimiter, spacing)
    }

    /// The name of the x column.
    pub(crate) fn x_name(&self) -> &str {
        &self.x_name
    }
}

/// `road.csv:1042: x is not increasing (12.34 after 12.35)`.
fn not_increasing(name: &str, x_name: &str, prev: &Row, row: &Row) -> anyhow::Error {
    anyhow!(
        "{}:{}: {} is not increasing ({:?} after {:?})",
        name,
        row.line,
        x_name,
        row.x,
        prev.x
    )
}

/// Checks that `row` follows `prev` at the first spacing (`first`, once known).
pub(crate) fn check_spacing(
    name: &str,
    x_name: &str,
    first: Option<f64>,
    prev: &Row,
    row: &Row,
) -> Result<()> {
    let d = row.x - prev.x;
    if d <= 0.0 || !d.is_finite() {
        return Err(not_increasing(name, x_name, prev, row));
    }
    if let Some(dx) = first
        && (d - dx).abs() > 1e-6 * dx
    {
        bail!(
            "{}:{}: spacing is not uniform ({:?} - {:?} = {:?} where the first spacing is {:?}); \
                 use --resample DX to interpolate onto a uniform grid",
            name,
            row.line,
            row.x,
            prev.x,
            d,
            dx
        );
    }
    Ok(())
}

/// Streams one named numeric column (e.g. `fz` of `envsim simulate`).
///
/// A file without a header is accepted when it has a single column.
pub struct ColumnReader {
    table: Box<TableReader>,
    idx: usize,
    col: String,
}

impl ColumnReader {
    /// Opens `path` (`-` is stdin) and finds column `col`.
    pub fn open(path: &str, col: &str, csv: &CsvFormat) -> Result<ColumnReader> {
        let table = Box::new(TableReader::open(path, csv)?);
        let idx = match table.header() {
            Some(_) => table
                .column_index(col)
                .ok_or_else(|| table.missing_column(col))?,
            None if table.width() == 1 => 0,
            None => bail!(
                "{}: no header row, so column '{col}' cannot be found (add a header naming the columns)",
                table.name()
            ),
        };
        Ok(ColumnReader {
            table,
            idx,
            col: col.to_string(),
        })
    }

    /// The next value and its line; `Ok(None)` at the end.
    pub fn next_value(&mut self) -> Result<Option<(u64, f64)>> {
        if self.table.next_record()?.is_none() {
            return Ok(None);
        }
        let v = self.table.field(self.idx, &self.col)?;
        Ok(Some((self.table.line(), v)))
    }

    /// The input's display name.
    pub fn name(&self) -> &str {
        self.table.name()
    }
}
