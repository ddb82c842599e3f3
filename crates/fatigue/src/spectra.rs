//! Histograms, matrices and spectra of counted cycles.

use crate::{Classes, Cycle, Point};

/// A dense matrix of cycle counts with its row and column labels.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Matrix {
    /// Row labels (class midpoints, or ranges).
    pub rows: Vec<f64>,
    /// Column labels.
    pub cols: Vec<f64>,
    /// Counts, row-major, `rows.len() × cols.len()`.
    pub counts: Vec<f64>,
}

impl Matrix {
    fn zeros(rows: Vec<f64>, cols: Vec<f64>) -> Matrix {
        let n = rows.len() * cols.len();
        Matrix {
            rows,
            cols,
            counts: vec![0.0; n],
        }
    }

    /// The count at row `i`, column `j`.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.counts[i * self.cols.len() + j]
    }

    fn add(&mut self, i: usize, j: usize, v: f64) {
        let n = self.cols.len();
        self.counts[i * n + j] += v;
    }

    /// Adds one cycle to a from-to matrix made by [`from_to`] on `classes`
    /// (a stream of cycles, one cell at a time).
    pub fn add_from_to(&mut self, cy: &Cycle, classes: &Classes) {
        self.add(
            classes.class_of_midpoint(cy.from),
            classes.class_of_midpoint(cy.to),
            cy.count,
        );
    }

    /// Adds one cycle to a range-mean matrix made by [`range_mean`] on
    /// `classes`.
    pub fn add_range_mean(&mut self, cy: &Cycle, classes: &Classes) {
        let ncol = 2 * classes.count() - 1;
        let i = ((2.0 * (cy.mean() - classes.offset()) / classes.width()).round() as isize - 1)
            .clamp(0, ncol as isize - 1) as usize;
        self.add(range_class(classes, cy.range()), i, cy.count);
    }
}

/// Adds one cycle to a range-pair histogram made by [`range_pair`] on
/// `classes`.
pub fn add_range_pair(h: &mut [(f64, f64)], cy: &Cycle, classes: &Classes) {
    h[range_class(classes, cy.range())].1 += cy.count;
}

/// The range class of a range on classes (ranges are whole numbers of widths).
fn range_class(c: &Classes, range: f64) -> usize {
    ((range / c.width()).round() as usize).min(c.count() - 1)
}

/// Range-pair histogram: counts per range `j·width`, `j = 0 .. count`.
///
/// ```
/// use envsim_fatigue::{rainflow, range_pair, Classes, Options};
/// let c = Classes::new(10, 1.0, -5.0).unwrap();
/// let cy = rainflow(&[-2.0, 1.0, -3.0, 5.0 - 1e-9, -1.0, 3.0, -4.0, 4.0, -2.0],
///                   &Options { classes: Some(c), ..Default::default() }).unwrap();
/// let h = range_pair(&cy, &c);
/// assert_eq!(h[4], (4.0, 1.5)); // one cycle and one half of range 4
/// ```
pub fn range_pair(cycles: &[Cycle], classes: &Classes) -> Vec<(f64, f64)> {
    let mut h: Vec<(f64, f64)> = (0..classes.count())
        .map(|j| (j as f64 * classes.width(), 0.0))
        .collect();
    for cy in cycles {
        add_range_pair(&mut h, cy, classes);
    }
    h
}

/// From-to (Markov) matrix: row = class of the cycle's first point, column =
/// class of its second point.
pub fn from_to(cycles: &[Cycle], classes: &Classes) -> Matrix {
    let mids: Vec<f64> = (0..classes.count()).map(|j| classes.midpoint(j)).collect();
    let mut m = Matrix::zeros(mids.clone(), mids);
    for cy in cycles {
        m.add_from_to(cy, classes);
    }
    m
}

/// Range-mean matrix: rows the ranges `j·width`, columns the means (the
/// half-class grid `offset + (i+1)·width/2`, `i = 0 .. 2·count-1`).
pub fn range_mean(cycles: &[Cycle], classes: &Classes) -> Matrix {
    let w = classes.width();
    let rows = (0..classes.count()).map(|j| j as f64 * w).collect();
    let cols = (0..2 * classes.count() - 1)
        .map(|i| classes.offset() + (i as f64 + 1.0) * 0.5 * w)
        .collect();
    let mut m = Matrix::zeros(rows, cols);
    for cy in cycles {
        m.add_range_mean(cy, classes);
    }
    m
}

/// Level crossings: for each interior class boundary `offset + j·width`,
/// `j = 1 .. count-1`, the number of upward crossings by the turning points
/// (classed values never lie on a boundary). See [`LevelCrossings`] for a
/// stream.
pub fn level_crossings(points: &[Point], classes: &Classes) -> Vec<(f64, u64)> {
    let mut lc = LevelCrossings::new(classes);
    for &p in points {
        lc.push(p);
    }
    lc.counts()
}

/// Level crossings counted as turning points arrive ([`level_crossings`]
/// on a stream): memory is one count per class boundary and the last point.
///
/// ```
/// use envsim_fatigue::{Classes, LevelCrossings, Options, TurningPoints};
/// let c = Classes::new(4, 1.0, 0.0).unwrap();
/// let mut tp = TurningPoints::new(&Options { classes: Some(c), ..Default::default() }).unwrap();
/// let mut lc = LevelCrossings::new(&c);
/// for x in [0.5, 3.5, 1.5, 2.5, 0.2] {
///     tp.push(x, &mut |p| lc.push(p)).unwrap();
/// }
/// tp.finish(&mut |p| lc.push(p));
/// assert_eq!(lc.counts(), [(1.0, 1), (2.0, 2), (3.0, 1)]);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LevelCrossings {
    classes: Classes,
    counts: Vec<u64>,
    last: Option<f64>,
}

impl LevelCrossings {
    /// No crossings yet, on `classes`.
    pub fn new(classes: &Classes) -> LevelCrossings {
        LevelCrossings {
            classes: *classes,
            counts: vec![0; classes.count() - 1],
            last: None,
        }
    }

    /// The next turning point (a class midpoint, as the detector gives it).
    pub fn push(&mut self, p: Point) {
        if let Some(prev) = self.last
            && p.value > prev
        {
            let lo = self.classes.class_of_midpoint(prev);
            let hi = self.classes.class_of_midpoint(p.value);
            // Crosses the boundaries above classes lo .. hi-1.
            for n in &mut self.counts[lo..hi] {
                *n += 1;
            }
        }
        self.last = Some(p.value);
    }

    /// `(level, upward crossings)` for each interior class boundary, lowest
    /// first.
    pub fn counts(&self) -> Vec<(f64, u64)> {
        let c = &self.classes;
        (1..c.count())
            .map(|j| c.offset() + j as f64 * c.width())
            .zip(self.counts.iter().copied())
            .collect()
    }
}

/// The cumulative load spectrum (Kollektiv): for each distinct range `r`,
/// largest first, the number of cycles with range `>= r`.
///
/// ```
/// use envsim_fatigue::{load_spectrum, Cycle};
/// let c = |r: f64, n| Cycle { from: 0.0, to: r, count: n, start: 0, end: 1 };
/// let s = load_spectrum(&[c(1.0, 1.0), c(3.0, 0.5), c(1.0, 1.0)]);
/// assert_eq!(s, [(3.0, 0.5), (1.0, 2.5)]);
/// ```
pub fn load_spectrum(cycles: &[Cycle]) -> Vec<(f64, f64)> {
    let mut rc: Vec<(f64, f64)> = cycles.iter().map(|c| (c.range(), c.count)).collect();
    rc.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut total = 0.0;
    for (r, n) in rc {
        total += n;
        match out.last_mut() {
            Some(last) if last.0 == r => last.1 = total,
            _ => out.push((r, total)),
        }
    }
    out
}
