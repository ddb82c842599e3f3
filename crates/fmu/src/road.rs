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

/// The longest line a road CSV may have, bytes (the CLI's CSV reader has the
/// same bound): a longer line, or a stream such as `/dev/zero` that never
/// ends one, is refused before more is read.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// The lines of `path` (1-based numbers, trimmed; blank and `#` lines
/// skipped), each read with at most [`MAX_LINE_BYTES`] bytes.
fn bounded_lines(
    path: &Path,
) -> Result<impl Iterator<Item = Result<(usize, String), Error>> + '_, Error> {
    use std::io::{BufRead, Read};
    let read_err = move |e: std::io::Error| Error::ReadFile {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let mut reader =
        std::io::BufReader::with_capacity(1 << 16, std::fs::File::open(path).map_err(read_err)?);
    let mut n = 0usize;
    let mut buf = Vec::new();
    Ok(std::iter::from_fn(move || {
        loop {
            buf.clear();
            n += 1;
            let got = match (&mut reader)
                .take(MAX_LINE_BYTES as u64 + 1)
                .read_until(b'\n', &mut buf)
            {
                Ok(got) => got,
                Err(e) => return Some(Err(read_err(e))),
            };
            if got == 0 {
                return None;
            }
            if buf.len() > MAX_LINE_BYTES {
                return Some(Err(Error::Road {
                    path: path.to_path_buf(),
                    line: n,
                    reason: format!(
                        "is longer than {MAX_LINE_BYTES} bytes (the most read for a line)"
                    ),
                }));
            }
            let Ok(text) = std::str::from_utf8(&buf) else {
                return Some(Err(Error::Road {
                    path: path.to_path_buf(),
                    line: n,
                    reason: "is not UTF-8 text".into(),
                }));
            };
            let line = text.trim();
            if !line.is_empty() && !line.starts_with('#') {
                return Some(Ok((n, line.to_string())));
            }
        }
    }))
}

fn read_csv(path: &Path) -> Result<Profile, Error> {
    let bad = |line: usize, reason: String| Error::Road {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut lines = bounded_lines(path)?;
    let (hline, header) = lines
        .next()
        .transpose()?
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
    for item in lines {
        let (n, line) = item?;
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

/// The effective road of a `.crg` grid road through the `dec3d` lanes of
/// `env` (its cam at the static load, resolved), the wheel at lateral
/// position `v`: `w` and the forward slope `beta_y` at every cross section,
/// as `envsim simulate road.crg --model dec3d` drives the tyre.
pub fn grid_road(
    path: &Path,
    v: f64,
    env: &envsim_envelope::EnvelopeSpec,
) -> Result<EffectiveRoad, Error> {
    let road = envsim_formats::read_crg(path)?;
    let (u0, du) = (road.grid.u0, road.grid.du);
    let lanes = env.resolve_lanes(du, v)?;
    let mut stream = lanes[0].1.stream(road.v())?;
    let filled = road.filled()?;
    let mut cells = Vec::with_capacity(road.nv());
    let (mut w, mut beta) = (Vec::with_capacity(road.nu()), Vec::with_capacity(road.nu()));
    let mut take = |s: envsim_envelope::lanes::Sample3d| {
        w.push(s.w);
        beta.push(s.beta_y);
    };
    for i in 0..road.nu() {
        envsim::pipeline3d::crg_row(&road, filled, i, &mut cells);
        if let Some(s) = stream.push_row(&cells)? {
            take(s);
        }
    }
    stream.finish().into_iter().for_each(&mut take);
    Ok(EffectiveRoad {
        path: path.to_path_buf(),
        x0: u0,
        dx: du,
        w,
        beta,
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
