//! A CRG road read from a file: grid, reference line and evaluation.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use super::data::{self, Encoding};
use super::eval::{Lookup, Single};
use super::fill;
use super::header::{ChannelKind, CrgHeader, KdDefinition};
use super::read::Layout;
use super::write::{CrgGrid, ReferenceLine};
use crate::error::{Error, Result};

/// A road surface read from an OpenCRG file.
///
/// The grid is `nu × nv`, row-major by u (`z[iu * nv + iv]`); `u` is uniform,
/// `v` ascending (v > 0 left of the reference line). Heights as stored, NaN
/// cells kept in [`CrgRoad::z`]; evaluation uses the "keep last" filled grid.
///
/// The evaluation tables (the filled grid, its float32 copy, the line terms)
/// are made from the fields when the file is read: they describe the road as
/// read, not later changes to the public fields.
#[derive(Debug, Clone)]
pub struct CrgRoad {
    /// The file read (for a `$ROAD_CRG_FILE` reference: the file with the data).
    pub path: PathBuf,
    /// The structured part.
    pub header: CrgHeader,
    /// The data definition.
    pub kd: KdDefinition,
    /// The data encoding.
    pub encoding: Encoding,
    /// Grid and reference line as stored.
    pub grid: CrgGrid,
    /// Reference line x at every cross section (m).
    pub x: Vec<f64>,
    /// Reference line y at every cross section (m).
    pub y: Vec<f64>,
    /// Reference line elevation at every cross section (m): START_Z plus the
    /// integrated slope.
    pub ref_z: Vec<f64>,
    /// Banking at every cross section (m/m).
    pub banking: Vec<f64>,
    /// The filled grid when the grid has NaN cells (else it is `grid.z`);
    /// made on demand when evaluation uses the f32 copy.
    pub(super) filled: OnceLock<Vec<f64>>,
    pub(super) has_nan: bool,
    pub(super) empty_row: Option<usize>,
    pub(super) lookup: Lookup,
    pub(super) nu: usize,
}

/// Read an OpenCRG file (any of the eight encodings; a `$ROAD_CRG_FILE`
/// reference is followed, relative to the referencing file's folder).
///
/// Errors name the file and the line or byte offset: unknown encodings,
/// malformed channels, a data part shorter or longer than the header implies
/// (expected and actual byte or value counts), NaN in a reference-line channel.
pub fn read_crg(path: impl AsRef<Path>) -> Result<CrgRoad> {
    super::read::read_depth(path.as_ref(), 0)
}

pub(super) fn header_err(path: &Path, problem: String) -> Error {
    Error::Header {
        path: path.to_path_buf(),
        problem,
    }
}

pub(super) fn from_parts(
    path: &Path,
    header: CrgHeader,
    layout: Layout,
    data: &[u8],
    offset: usize,
    data_line: usize,
) -> Result<CrgRoad> {
    let Layout { kd, encoding, rows } = layout;
    let num = |key: &str| header.number(path, "ROAD_CRG", key);
    let (uv_beg, uv_inc) = kd.u_virtual.unwrap_or((None, None));
    let start_u = num("REFERENCE_LINE_START_U")?;
    let u0 = uv_beg.or(start_u).unwrap_or(0.0);
    let du = uv_inc.or(num("REFERENCE_LINE_INCREMENT")?).unwrap_or(0.01);
    // Long sections: all numbered or all positioned, sorted by v.
    let mut secs: Vec<(f64, usize)> = Vec::new();
    let (mut numbered, mut positioned) = (0usize, 0usize);
    for (i, c) in kd.channels.iter().enumerate() {
        match c.kind {
            ChannelKind::Numbered(n) => {
                numbered += 1;
                secs.push((n as f64, i));
            }
            ChannelKind::At(v) => {
                positioned += 1;
                secs.push((v, i));
            }
            _ => {}
        }
    }
    if numbered > 0 && positioned > 0 {
        return Err(header_err(
            path,
            "long sections defined both by number and by position".into(),
        ));
    }
    let nv = secs.len();
    if nv < 2 {
        return Err(header_err(
            path,
            format!("{nv} long section(s); at least 2 needed"),
        ));
    }
    secs.sort_by(|a, b| a.0.total_cmp(&b.0));
    if secs.windows(2).any(|w| w[0].0 == w[1].0) {
        return Err(header_err(
            path,
            "two long sections at the same position or number".into(),
        ));
    }
    let nc = kd.channels.len();
    let col = |kind: &ChannelKind| kd.channels.iter().position(|c| &c.kind == kind);
    // One pass over the data: each row's long sections go straight into the
    // grid in v order (one slice copy per row when they are adjacent channels
    // in that order, as OpenCRG writes them), the reference-line channels into
    // their columns.
    let map: Vec<usize> = secs.iter().map(|s| s.1).collect();
    let adjacent = map.windows(2).all(|w| w[1] == w[0] + 1);
    let line_cols = [
        col(&ChannelKind::Phi),
        col(&ChannelKind::Slope),
        col(&ChannelKind::Banking),
    ];
    let mut columns: [Vec<f64>; 3] = Default::default();
    let mut z = Vec::with_capacity(rows.unwrap_or(0).saturating_mul(nv).min(data.len()));
    let mut sink = |row: &[f64]| {
        if adjacent {
            z.extend_from_slice(&row[map[0]..map[0] + nv]);
        } else {
            z.extend(map.iter().map(|&c| row[c]));
        }
        for (c, out) in line_cols.iter().zip(columns.iter_mut()) {
            if let Some(c) = *c {
                out.push(row[c]);
            }
        }
    };
    let nu = data::decode(path, data, offset, data_line, encoding, nc, rows, &mut sink)?;
    if nu < 2 {
        return Err(header_err(
            path,
            format!("{nu} cross section(s); at least 2 needed"),
        ));
    }
    let [phi_col, slope_col, banking_col] = columns;

    let v: Vec<f64> = if numbered > 0 {
        if secs.iter().enumerate().any(|(k, s)| s.0 != (k + 1) as f64) {
            return Err(header_err(
                path,
                format!("long sections must be numbered 1..{nv}"),
            ));
        }
        let inc = num("LONG_SECTION_V_INCREMENT")?.unwrap_or(0.01);
        if inc <= 0.0 {
            return Err(header_err(
                path,
                format!("LONG_SECTION_V_INCREMENT = {inc:?} must be > 0"),
            ));
        }
        let vmin = num("LONG_SECTION_V_RIGHT")?.unwrap_or(-inc * (nv - 1) as f64 / 2.0);
        let vmax = vmin + inc * (nv - 1) as f64;
        // Every derived value finite: an increment of 1e308 overflows v.
        for (what, x) in [
            ("v of the right-most long section", vmin),
            ("v of the left-most long section", vmax),
        ] {
            if !x.is_finite() {
                return Err(Error::NotFinite {
                    path: path.to_path_buf(),
                    what: format!("{what} (LONG_SECTION_V_RIGHT/INCREMENT)"),
                    value: x,
                });
            }
        }
        if let Some(left) = num("LONG_SECTION_V_LEFT")?
            && (left - vmax).abs() > 1e-6 * inc.max(vmax.abs())
        {
            return Err(header_err(
                path,
                format!(
                    "LONG_SECTION_V_LEFT = {left:?}, but {nv} sections from {vmin:?} by {inc:?} end at {vmax:?}"
                ),
            ));
        }
        (0..nv).map(|k| vmin + k as f64 * inc).collect()
    } else {
        secs.iter().map(|s| s.0).collect()
    };
    // Reference-line channels (the first phi/slope value is unused).
    let segment_channel = |c: Option<usize>, column: Vec<f64>, what: &str| {
        if c.is_none() {
            return Ok(None);
        }
        let vals = column[1..].to_vec();
        if let Some(i) = vals.iter().position(|x| !x.is_finite()) {
            return Err(header_err(
                path,
                format!(
                    "reference line {what} is not a number at cross section {}",
                    i + 1
                ),
            ));
        }
        Ok(Some(vals))
    };
    let phi = segment_channel(line_cols[0], phi_col, "phi")?;
    let slope = segment_channel(line_cols[1], slope_col, "slope")?;
    let banking_ch = match line_cols[2] {
        None => None,
        Some(_) => {
            let b = banking_col;
            if let Some(i) = b.iter().position(|x| !x.is_finite()) {
                return Err(header_err(
                    path,
                    format!("reference line banking is not a number at cross section {i}"),
                ));
            }
            Some(b)
        }
    };
    let end_xy = match (num("REFERENCE_LINE_END_X")?, num("REFERENCE_LINE_END_Y")?) {
        (Some(x), Some(y)) => Some((x, y)),
        _ => None,
    };
    let reference = ReferenceLine {
        start_x: num("REFERENCE_LINE_START_X")?.unwrap_or(0.0),
        start_y: num("REFERENCE_LINE_START_Y")?.unwrap_or(0.0),
        start_z: num("REFERENCE_LINE_START_Z")?.unwrap_or(0.0),
        start_phi: num("REFERENCE_LINE_START_PHI")?.unwrap_or(0.0),
        end_xy,
        end_z: num("REFERENCE_LINE_END_Z")?,
        slope0: num("REFERENCE_LINE_START_S")?.unwrap_or(0.0),
        banking0: num("REFERENCE_LINE_START_B")?.unwrap_or(0.0),
        phi,
        slope,
        banking: banking_ch,
    };
    let grid = CrgGrid {
        u0,
        du,
        v,
        z,
        reference,
    };
    CrgRoad::build(path.to_path_buf(), header, kd, encoding, grid)
}

/// Integrate `d` (n−1 increments) from `start`; with `end`, OpenCRG's
/// forward/backward weighted scheme so the line ends exactly at `end`.
pub(crate) fn integrate(start: f64, end: Option<f64>, d: &[f64]) -> Vec<f64> {
    let n = d.len() + 1;
    let mut r = vec![start; n];
    match end {
        None => {
            for i in 0..n - 1 {
                r[i + 1] = r[i] + d[i];
            }
        }
        Some(end) => {
            r[n - 1] = end;
            for i in (0..n - 1).rev() {
                r[i] = r[i + 1] - d[i];
            }
            r[0] = start;
            // Matlab (1-based) i = 1..nu-2; here 0-based i = 0..n-3.
            for i in 0..n.saturating_sub(2) {
                let w = (i + 1) as f64;
                r[i + 1] = ((n as f64 - w - 1.0) * (r[i] + d[i]) + w * r[i + 1]) / (n as f64 - 1.0);
            }
        }
    }
    r
}

impl CrgRoad {
    /// Build the evaluator state (reference line, fill) from a grid; every
    /// cell, every derived value (u at the end, the reference line x, y, z,
    /// the banking) and the largest elevation |z| + |z_ref| + |banking·v|
    /// must be finite.
    pub(crate) fn build(
        path: PathBuf,
        header: CrgHeader,
        kd: KdDefinition,
        encoding: Encoding,
        grid: CrgGrid,
    ) -> Result<CrgRoad> {
        let nv = grid.v.len();
        let nu = grid.z.len() / nv;
        let du = grid.du;
        let r = &grid.reference;
        let (x, y) = match &r.phi {
            Some(p) => {
                let dx: Vec<f64> = p.iter().map(|a| du * a.cos()).collect();
                let dy: Vec<f64> = p.iter().map(|a| du * a.sin()).collect();
                (
                    integrate(r.start_x, r.end_xy.map(|e| e.0), &dx),
                    integrate(r.start_y, r.end_xy.map(|e| e.1), &dy),
                )
            }
            None => (
                (0..nu)
                    .map(|i| r.start_x + i as f64 * du * r.start_phi.cos())
                    .collect(),
                (0..nu)
                    .map(|i| r.start_y + i as f64 * du * r.start_phi.sin())
                    .collect(),
            ),
        };
        let ref_z = match &r.slope {
            Some(s) => {
                let d: Vec<f64> = s.iter().map(|s| du * s).collect();
                integrate(r.start_z, r.end_z, &d)
            }
            None => (0..nu)
                .map(|i| r.start_z + i as f64 * du * r.slope0)
                .collect(),
        };
        let banking = r.banking.clone().unwrap_or_else(|| vec![r.banking0; nu]);
        let single = match (encoding.double, encoding.binary) {
            (true, _) => Single::No,
            (false, true) => Single::Binary,
            (false, false) => Single::Text,
        };
        let scan = fill::scan(&grid.z, nv, single);
        let not_finite = |what: String, value: f64| Error::NotFinite {
            path: path.clone(),
            what,
            value,
        };
        if let Some((k, value)) = scan.infinite {
            return Err(not_finite(
                format!(
                    "the height at cross section {} (u = {:?}), long section {} (v = {:?})",
                    k / nv,
                    grid.u_at(k / nv),
                    k % nv,
                    grid.v[k % nv]
                ),
                value,
            ));
        }
        let u_end = grid.u_at(nu - 1);
        if !u_end.is_finite() {
            return Err(not_finite("u of the last cross section".into(), u_end));
        }
        let max_abs = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        for (what, vals) in [
            ("reference line x", &x),
            ("reference line y", &y),
            ("reference line z", &ref_z),
            ("banking", &banking),
        ] {
            if let Some(i) = vals.iter().position(|x| !x.is_finite()) {
                return Err(not_finite(format!("{what} at cross section {i}"), vals[i]));
            }
        }
        let vmax = grid.v[0].abs().max(grid.v[nv - 1].abs());
        let lift = |m: f64| m + max_abs(&ref_z) + max_abs(&banking) * vmax;
        // The scan's bound of |z| first (sums round monotonically, so a
        // finite bound proves the exact sum finite); the exact largest |z|
        // only when the bound overflows, so the error names the real sum.
        if !lift(scan.max_abs).is_finite()
            && let top = lift(fill::max_abs(&grid.z))
            && !top.is_finite()
        {
            return Err(not_finite(
                "the largest elevation |z| + |reference z| + |banking·v|".into(),
                top,
            ));
        }
        // The f64 filled grid: now if evaluation needs it, else on demand.
        let filled = OnceLock::new();
        if scan.has_nan && scan.filled32.is_none() {
            let f = scan.filled64.unwrap_or_else(|| fill::fill_all(&grid.z, nv));
            let _ = filled.set(f);
        }
        let lookup = Lookup::new(
            (grid.u0, grid.du, nu),
            &grid.v,
            &ref_z,
            &banking,
            scan.filled32,
        );
        Ok(CrgRoad {
            lookup,
            nu,
            path,
            header,
            kd,
            encoding,
            x,
            y,
            ref_z,
            banking,
            filled,
            has_nan: scan.has_nan,
            empty_row: scan.empty_row,
            grid,
        })
    }

    /// Number of cross sections (rows along u).
    pub fn nu(&self) -> usize {
        self.nu
    }

    /// Number of long sections (columns across v).
    pub fn nv(&self) -> usize {
        self.grid.v.len()
    }

    /// The u position of every cross section (m).
    pub fn u(&self) -> Vec<f64> {
        (0..self.nu()).map(|i| self.grid.u_at(i)).collect()
    }

    /// The lateral positions of the long sections (m, ascending).
    pub fn v(&self) -> &[f64] {
        &self.grid.v
    }

    /// Heights as stored (`nu × nv`, row-major, NaN kept).
    pub fn z(&self) -> &[f64] {
        &self.grid.z
    }

    /// Number of NaN cells in the stored grid.
    pub fn nan_count(&self) -> usize {
        self.grid.z.iter().filter(|z| z.is_nan()).count()
    }

    pub(super) fn check_filled(&self) -> Result<()> {
        match self.empty_row {
            Some(index) => Err(Error::EmptyCrossSection {
                path: self.path.clone(),
                index,
                u: self.grid.u_at(index),
            }),
            None => Ok(()),
        }
    }

    /// The grid with NaN cells filled "keep last" along v (`nu × nv`).
    ///
    /// A cross section without any valid height is an error.
    pub fn filled(&self) -> Result<&[f64]> {
        self.check_filled()?;
        Ok(self.filled_grid())
    }

    /// The filled grid, without the check for empty cross sections.
    pub(super) fn filled_grid(&self) -> &[f64] {
        if !self.has_nan {
            return &self.grid.z;
        }
        // The float32 copy, when there is one, is the filled grid as read
        // (exactly: every value is a float32), so `filled()` and evaluation
        // always agree.
        self.filled.get_or_init(|| match &self.lookup.filled32 {
            Some(f) => f.iter().map(|&x| x as f64).collect(),
            None => fill::fill_all(&self.grid.z, self.nv()),
        })
    }
}
