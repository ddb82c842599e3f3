//! The "keep last" fill of NaN cells and the single-precision copy of the
//! filled grid, made in one pass over the cross sections.

use super::eval::Single;

/// Fills the NaN cells of one cross section in place, "keep last": from the
/// right (low v) to the left, then the leading NaNs from the first valid
/// value (OpenCRG's `crgLoaderHandleNaNs`). False when no cell is valid.
pub(super) fn fill_row(row: &mut [f64]) -> bool {
    for k in 1..row.len() {
        if row[k].is_nan() {
            row[k] = row[k - 1];
        }
    }
    for k in (1..row.len()).rev() {
        if row[k - 1].is_nan() {
            row[k - 1] = row[k];
        }
    }
    !row[0].is_nan()
}

/// The whole grid (`nv` cells per cross section) filled.
pub(super) fn fill_all(z: &[f64], nv: usize) -> Vec<f64> {
    let mut f = z.to_vec();
    for row in f.chunks_exact_mut(nv) {
        fill_row(row);
    }
    f
}

/// The largest |x| of `row`, NaN ignored (inf when a cell is ±inf): eight
/// independent maxima, so the loop runs at the speed of the loads rather
/// than of one chain of compares. The ±inf test of a cross section with NaN
/// cells, and the exact bound when the reference line or the banking lifts
/// the road (see [`Scan::max_abs`]).
pub(super) fn max_abs(z: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let chunks = z.chunks_exact(8);
    let tail = chunks.remainder();
    for c in chunks {
        for k in 0..8 {
            let a = c[k].abs();
            acc[k] = if a > acc[k] { a } else { acc[k] };
        }
    }
    for (k, &x) in tail.iter().enumerate() {
        let a = x.abs();
        acc[k] = if a > acc[k] { a } else { acc[k] };
    }
    acc.iter().fold(0.0, |m, &a| if a > m { a } else { m })
}

/// Fills the NaN cells of one cross section in place like [`fill_row`] and
/// returns (any NaN, any valid cell, whether a cell is ±inf). The fill's
/// loop tests for NaN alone; the ±inf test is [`max_abs`] of the filled row
/// (eight lanes, while the row is in cache; every value of the filled row
/// is a copy of one of its cells), and the position is looked for in the
/// caller only when there is one.
fn fill_row_checked(row: &mut [f64]) -> (bool, bool, Option<usize>) {
    let mut nan = row[0].is_nan();
    for k in 1..row.len() {
        if row[k].is_nan() {
            nan = true;
            row[k] = row[k - 1];
        }
    }
    // After the forward pass only a leading run is NaN: it takes the first
    // valid value, as the backward "keep last" pass would give it.
    if nan && let Some(first) = row.iter().position(|x| !x.is_nan()) {
        let v = row[first];
        row[..first].fill(v);
    }
    let any_inf = max_abs(row) == f64::INFINITY;
    (nan, !row[0].is_nan(), any_inf.then_some(0))
}

/// What one pass over a grid finds.
pub(super) struct Scan {
    /// Whether any cell is NaN.
    pub has_nan: bool,
    /// The first cross section without any valid cell.
    pub empty_row: Option<usize>,
    /// The first infinite cell (index into the grid) and its value.
    pub infinite: Option<(usize, f64)>,
    /// An upper bound of the largest |z| of the finite cells: `f32::MAX`
    /// when every value is an f32, `f64::MAX` otherwise (every cell is
    /// finite once `infinite` is `None`). The exact maximum ([`max_abs`]) is
    /// needed only when this bound plus the reference line overflows.
    pub max_abs: f64,
    /// The filled grid as f32, when `single` says the values may be f32 and
    /// every one is.
    pub filled32: Option<Vec<f32>>,
    /// The filled grid as f64, for double-precision data with NaN cells
    /// (made here rather than by a second fill pass).
    pub filled64: Option<Vec<f64>>,
}

/// Scans `z` (`nv` cells per cross section) once: NaN and ±inf cells, empty
/// cross sections, and the filled grid as f32 if exact (as f64 for double
/// data with NaN). A cross section with only finite cells is converted as it
/// is; one with NaN is filled in a scratch row first.
pub(super) fn scan(z: &[f64], nv: usize, single: Single) -> Scan {
    let mut s = Scan {
        has_nan: false,
        empty_row: None,
        infinite: None,
        max_abs: if single == Single::No {
            f64::MAX
        } else {
            f32::MAX as f64
        },
        filled32: (single != Single::No).then(|| Vec::with_capacity(z.len())),
        filled64: None,
    };
    let mut exact = true;
    let mut scratch = vec![0.0; nv];
    for (i, row) in z.chunks_exact(nv).enumerate() {
        // One compare finds NaN and ±inf alike; only such a row is looked at
        // again (filled, and its first ±inf kept).
        let src: &[f64] = if row.iter().any(|x| !x.is_finite()) {
            scratch.copy_from_slice(row);
            let (nan, valid, infinite) = fill_row_checked(&mut scratch);
            if infinite.is_some()
                && s.infinite.is_none()
                && let Some(k) = row.iter().position(|x| x.is_infinite())
            {
                s.infinite = Some((i * nv + k, row[k]));
            }
            if nan {
                if !s.has_nan && single == Single::No {
                    let mut f = Vec::with_capacity(z.len());
                    f.extend_from_slice(&z[..i * nv]);
                    s.filled64 = Some(f);
                }
                s.has_nan = true;
                if !valid && s.empty_row.is_none() {
                    s.empty_row = Some(i);
                }
            }
            &scratch
        } else {
            row
        };
        if let Some(f) = &mut s.filled64 {
            f.extend_from_slice(src);
        }
        if let Some(f) = &mut s.filled32 {
            match single {
                // Binary single precision: every value is an f32.
                Single::Binary => f.extend(src.iter().map(|&x| x as f32)),
                // Text with 10 characters: f32 only if every value is one.
                _ => f.extend(src.iter().map(|&x| {
                    let r = x as f32;
                    exact &= r as f64 == x || x.is_nan();
                    r
                })),
            }
        }
    }
    if !exact {
        s.filled32 = None;
        s.max_abs = f64::MAX;
    }
    s
}
