//! The road under the wheel: a raw profile read from a file (CSV `x,z`,
//! the long section of a `.crg` at a lateral position, an `.rdf` sampled
//! along x), enveloped once at initialisation into the effective road
//! ([`EffectiveRoad`]), which a step reads at any x by linear
//! interpolation between its samples.

use std::path::{Path, PathBuf};

use crate::Error;

/// A uniformly sampled raw profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// x of the first sample, m.
    pub x0: f64,
    /// Spacing, m.
    pub dx: f64,
    /// Heights, m.
    pub z: Vec<f64>,
}

/// Reads the raw profile of `path`: `.crg` (the long section at `v`),
/// `.rdf` (sampled at its own step along y = `v`), else CSV text with
/// columns `x` and `z` (a header line; `#` lines and blank lines skipped;
/// uniform spacing).
pub fn read_profile(path: &Path, v: f64) -> Result<Profile, Error> {
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase());
    match ext.as_deref() {
        Some("crg") => {
            let road = envsim_formats::read_crg(path)?;
            let (x, z) = road.profile(v)?;
            Ok(Profile {
                x0: x[0],
                dx: road.grid.du,
                z,
            })
        }
        Some("rdf") => {
            let r = envsim_formats::read_rdf(path)?;
            let dx = r.default_step().ok_or_else(|| Error::Road {
                path: path.to_path_buf(),
                line: 0,
                reason: "is not uniformly sampled: the FMU needs an .rdf road with a step".into(),
            })?;
            let line = r.line(dx, v, envsim_formats::rdf::Span::default())?;
            Ok(Profile {
                x0: line.x0,
                dx: line.dx,
                z: line.z,
            })
        }
        _ => read_csv(path),
    }
}

fn read_csv(path: &Path) -> Result<Profile, Error> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::ReadFile {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let bad = |line: usize, reason: String| Error::Road {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hline, header) = lines
        .next()
        .ok_or_else(|| bad(0, "has no header line".into()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |name: &str| names.iter().position(|n| *n == name);
    let (Some(ix), Some(iz)) = (col("x"), col("z")) else {
        return Err(bad(
            hline,
            format!("the header {header:?} has no x and z columns (a raw road)"),
        ));
    };
    let (mut x, mut z) = (Vec::new(), Vec::new());
    for (n, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(bad(
                n,
                format!("has {} fields, the header {}", fields.len(), names.len()),
            ));
        }
        let num = |i: usize| -> Result<f64, Error> {
            match fields[i].parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                _ => Err(bad(
                    n,
                    format!("{}: {:?} is not a finite number", names[i], fields[i]),
                )),
            }
        };
        let (xi, zi) = (num(ix)?, num(iz)?);
        if let Some(&last) = x.last()
            && xi <= last
        {
            return Err(bad(
                n,
                format!("x is not increasing ({xi:?} after {last:?})"),
            ));
        }
        x.push(xi);
        z.push(zi);
        if x.len() >= 3 {
            let (d0, d) = (x[1] - x[0], xi - x[x.len() - 2]);
            if (d - d0).abs() > 1e-6 * d0 {
                return Err(bad(
                    n,
                    format!(
                        "the spacing {d:?} is not the first one {d0:?}: the road must be uniformly sampled"
                    ),
                ));
            }
        }
    }
    if x.len() < 2 {
        return Err(bad(
            0,
            format!("has {} samples, at least 2 needed", x.len()),
        ));
    }
    Ok(Profile {
        x0: x[0],
        dx: x[1] - x[0],
        z,
    })
}

/// The effective road (`w`, `beta` at spacing `dx` from `x0`), read at
/// any x between its first and last samples by linear interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct EffectiveRoad {
    /// The file it came from (for errors).
    pub path: PathBuf,
    /// x of the first sample, m.
    pub x0: f64,
    /// Spacing, m.
    pub dx: f64,
    /// Effective height, m.
    pub w: Vec<f64>,
    /// Effective slope.
    pub beta: Vec<f64>,
}

impl EffectiveRoad {
    /// The last x of the road, m.
    pub fn x_end(&self) -> f64 {
        self.x0 + (self.w.len() - 1) as f64 * self.dx
    }

    /// `(w, beta)` at `x`; off the road is [`Error::OffRoad`].
    #[inline]
    pub fn at(&self, x: f64) -> Result<(f64, f64), Error> {
        let f = (x - self.x0) / self.dx;
        let last = self.w.len() - 1;
        // a rounding below the first sample or past the last is on the road
        if !(f > -1e-9 && f < last as f64 + 1e-9) {
            return Err(Error::OffRoad {
                path: self.path.clone(),
                x,
                from: self.x0,
                to: self.x_end(),
            });
        }
        let i = (f.max(0.0).floor() as usize).min(last - 1);
        let t = f - i as f64;
        if t == 0.0 {
            return Ok((self.w[i], self.beta[i]));
        }
        let w = self.w[i] + t * (self.w[i + 1] - self.w[i]);
        let b = self.beta[i] + t * (self.beta[i + 1] - self.beta[i]);
        Ok((w, b))
    }
}
