//! CSV tables of the study: text and numbers, numbers rounded to a fixed
//! number of significant digits so that the committed tables do not depend on
//! the last bit of a platform's `libm`.

use std::path::Path;

use super::Error;

/// Significant digits of every number written to a study table.
pub const SIGNIFICANT_DIGITS: usize = 6;

/// One cell of a [`Table`].
#[derive(Debug, Clone, PartialEq)]
pub enum Cell {
    /// Text, written as is (quoted by the CSV writer when needed).
    Text(String),
    /// A number, written with [`SIGNIFICANT_DIGITS`] significant digits.
    Num(f64),
    /// An integer count.
    Int(u64),
}

impl From<&str> for Cell {
    fn from(s: &str) -> Cell {
        Cell::Text(s.to_string())
    }
}

impl From<String> for Cell {
    fn from(s: String) -> Cell {
        Cell::Text(s)
    }
}

impl From<f64> for Cell {
    fn from(v: f64) -> Cell {
        Cell::Num(v)
    }
}

impl From<u64> for Cell {
    fn from(v: u64) -> Cell {
        Cell::Int(v)
    }
}

impl From<usize> for Cell {
    fn from(v: usize) -> Cell {
        Cell::Int(v as u64)
    }
}

/// A named CSV table: a header row and rows of cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// File name (`<name>.csv`) in the output directory.
    pub name: String,
    /// Column names (with units, e.g. `fz_rms_n`).
    pub header: Vec<String>,
    /// The rows; each has one cell per column.
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    /// An empty table with its header.
    pub fn new(name: &str, header: &[&str]) -> Table {
        Table {
            name: name.to_string(),
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (it must have one cell per column).
    pub fn push(&mut self, row: Vec<Cell>) {
        debug_assert_eq!(row.len(), self.header.len(), "table {}", self.name);
        self.rows.push(row);
    }

    /// The table as CSV text.
    ///
    /// A non-finite number is refused: it would be a bug of the study, and a
    /// table must never carry one.
    pub fn to_csv(&self) -> Result<String, Error> {
        let mut w = csv::Writer::from_writer(Vec::new());
        let io = |e: csv::Error| Error::Io {
            path: format!("{}.csv", self.name),
            reason: e.to_string(),
        };
        w.write_record(&self.header).map_err(io)?;
        for (r, row) in self.rows.iter().enumerate() {
            let mut rec = Vec::with_capacity(row.len());
            for (c, cell) in row.iter().enumerate() {
                rec.push(match cell {
                    Cell::Text(s) => s.clone(),
                    Cell::Int(v) => v.to_string(),
                    Cell::Num(v) => {
                        if !v.is_finite() {
                            return Err(Error::NonFinite {
                                table: self.name.clone(),
                                row: r,
                                column: self.header[c].clone(),
                            });
                        }
                        format_sig(*v, SIGNIFICANT_DIGITS)
                    }
                });
            }
            w.write_record(&rec).map_err(io)?;
        }
        let bytes = w.into_inner().map_err(|e| Error::Io {
            path: format!("{}.csv", self.name),
            reason: e.to_string(),
        })?;
        String::from_utf8(bytes).map_err(|e| Error::Io {
            path: format!("{}.csv", self.name),
            reason: e.to_string(),
        })
    }

    /// Writes `<dir>/<name>.csv` atomically ([`crate::output::FileOut`]).
    pub fn write(&self, dir: &Path) -> Result<(), Error> {
        use std::io::Write as _;
        let path = dir.join(format!("{}.csv", self.name));
        let text = self.to_csv()?;
        let mut out = crate::output::FileOut::create(&path)?;
        out.write_all(text.as_bytes())
            .map_err(|e| crate::output::Error::Io {
                action: "write",
                path,
                reason: e,
            })?;
        Ok(out.commit()?)
    }

    /// The number in column `col` of row `row`, if it is one.
    pub fn num(&self, row: usize, col: &str) -> Option<f64> {
        let c = self.header.iter().position(|h| h == col)?;
        match self.rows.get(row)?.get(c)? {
            Cell::Num(v) => Some(*v),
            Cell::Int(v) => Some(*v as f64),
            Cell::Text(_) => None,
        }
    }
}

/// `n` and a noun, the noun in the plural unless `n` is 1 ("1 road seed",
/// "8 road seeds"): report text that prints a configured count.
pub(crate) fn counted(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// `v` rounded to `digits` significant digits, written in the shortest form
/// that reads back to the rounded value: plain decimals for magnitudes in
/// `[1e-4, 1e7)`, scientific notation (`1.23457e-6`) otherwise.
///
/// ```
/// use envsim::study::table::format_sig;
/// assert_eq!(format_sig(1234.56789, 6), "1234.57");
/// assert_eq!(format_sig(0.000001234567, 6), "1.23457e-6");
/// assert_eq!(format_sig(-0.5, 6), "-0.5");
/// assert_eq!(format_sig(0.0, 6), "0");
/// ```
pub fn format_sig(v: f64, digits: usize) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let sci = format!("{:.*e}", digits.saturating_sub(1), v);
    let rounded: f64 = sci.parse().unwrap_or(v);
    let a = rounded.abs();
    if (1e-4..1e7).contains(&a) {
        format!("{rounded}")
    } else {
        // Shortest mantissa that reads back: trim trailing zeros.
        let (mant, exp) = sci.split_once('e').unwrap_or((&sci, "0"));
        let mant = if mant.contains('.') {
            mant.trim_end_matches('0').trim_end_matches('.')
        } else {
            mant
        };
        format!("{mant}e{exp}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits_round_trip() {
        for &v in &[
            1.0,
            123456.789,
            9.999995,
            1e-9,
            -3.2e12,
            0.1 + 0.2,
            78.123456789,
        ] {
            let s = format_sig(v, 6);
            let back: f64 = s.parse().unwrap();
            let rel = ((back - v) / v).abs();
            assert!(rel <= 5e-6, "{v} -> {s}");
        }
        assert_eq!(format_sig(0.1 + 0.2, 6), "0.3");
        assert_eq!(format_sig(1e7, 6), "1e7");
    }

    #[test]
    fn csv_refuses_non_finite() {
        let mut t = Table::new("t", &["a", "b"]);
        t.push(vec!["x".into(), Cell::Num(f64::NAN)]);
        assert!(matches!(t.to_csv(), Err(Error::NonFinite { row: 0, .. })));
        let mut t = Table::new("t", &["a", "b"]);
        t.push(vec!["x,y".into(), Cell::Num(2.5)]);
        assert_eq!(t.to_csv().unwrap(), "a,b\n\"x,y\",2.5\n");
        assert_eq!(t.num(0, "b"), Some(2.5));
    }
}

#[cfg(test)]
mod counted_tests {
    #[test]
    fn one_is_singular_and_every_other_count_plural() {
        assert_eq!(super::counted(1, "road seed"), "1 road seed");
        assert_eq!(super::counted(8, "road seed"), "8 road seeds");
        assert_eq!(super::counted(0, "realisation"), "0 realisations");
    }
}
