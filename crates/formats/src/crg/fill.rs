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
/// than of one chain of compares.
fn max_abs(row: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let chunks = row.chunks_exact(8);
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

/// What one pass over a grid finds.
pub(super) struct Scan {
    /// Whether any cell is NaN.
    pub has_nan: bool,
    /// The first cross section without any valid cell.
    pub empty_row: Option<usize>,
    /// The first infinite cell (index into the grid) and its value.
    pub infinite: Option<(usize, f64)>,
    /// The largest |z| of the finite cells (0 when there is none).
    pub max_abs: f64,
    /// The filled grid as f32, when `single` says the values may be f32 and
    /// every one is.
    pub filled32: Option<Vec<f32>>,
}

/// Scans `z` (`nv` cells per cross section) once: NaN cells, empty cross
/// sections, and the filled grid as f32 if exact. A cross section without NaN
/// is converted as it is; one with NaN is filled in a scratch row first.
pub(super) fn scan(z: &[f64], nv: usize, single: Single) -> Scan {
    let mut s = Scan {
        has_nan: false,
        empty_row: None,
        infinite: None,
        max_abs: 0.0,
        filled32: (single != Single::No).then(|| Vec::with_capacity(z.len())),
    };
    let mut exact = true;
    let mut scratch = vec![0.0; nv];
    for (i, row) in z.chunks_exact(nv).enumerate() {
        // The largest |z| (inf when a cell is ±inf, found again then).
        let m = max_abs(row);
        s.max_abs = s.max_abs.max(m);
        if m == f64::INFINITY
            && s.infinite.is_none()
            && let Some(k) = row.iter().position(|x| x.is_infinite())
        {
            s.infinite = Some((i * nv + k, row[k]));
        }
        let src: &[f64] = if row.iter().any(|x| x.is_nan()) {
            s.has_nan = true;
            scratch.copy_from_slice(row);
            if !fill_row(&mut scratch) && s.empty_row.is_none() {
                s.empty_row = Some(i);
            }
            &scratch
        } else {
            row
        };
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
    }
    s
}
