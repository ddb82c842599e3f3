//! Figures of the command-line results, as SVG documents in the house style
//! of [`chart`] (the same as the reference study's figures).
//!
//! Each function takes the columns a command computed and returns the SVG
//! text; nothing here reads or writes files.
//!
//! * [`filter_figure`]: road and effective road over distance, and the slope.
//! * [`simulate_figure`]: contact force and contact deflection over distance.
//! * [`psd_figure`]: a PSD on log–log axes in the column's unit
//!   ([`column_unit`]), a road's ISO 8608 fit band marked.
//! * [`classify_figure`]: a road's PSD against the ISO 8608 class bands.
//! * [`comfort`]: weighted and unweighted spectra with the weighting; the running r.m.s. with MTVV.
//!
//! ```
//! let x: Vec<f64> = (0..200).map(|i| i as f64 * 0.01).collect();
//! let z: Vec<f64> = x.iter().map(|x| if *x > 1.0 { 0.01 } else { 0.0 }).collect();
//! let svg = envsim::plots::filter_figure(&x, &z, &z, &vec![0.0; 200], "scp").unwrap();
//! assert!(svg.starts_with("<svg"));
//! ```

pub mod chart;
pub mod comfort;
mod fatigue;
mod layout;

pub use fatigue::{
    SpectrumCurve, level_crossing_figure, load_spectrum_figure, matrix_figure, spectrum_figure,
};

use chart::{LinePlot, Marker, ROAD_COLOR, RWF_COLOR, Rgb, SCP_COLOR, Series, VLine, stack_svg};
use envsim_road::iso8608::{CLASSIFY_N_MAX, CLASSIFY_N_MIN, N0};
use envsim_road::{Classification, IsoClass};
use envsim_spectral::{Welch, WelchConfig};

/// Size of a one-panel figure, px.
pub const SIZE: (u32, u32) = (960, 540);
/// Size of a two-panel figure, px.
pub const SIZE_TWO: (u32, u32) = (960, 760);

/// Colour of the fitted and reference lines.
const FIT_COLOR: Rgb = (20, 20, 20);
/// Colour of the class boundaries and band edges.
const GUIDE_COLOR: Rgb = (150, 150, 150);

/// Errors of the figures.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The figure could not be drawn (nothing drawable, or the backend failed).
    #[error("figure '{title}': {reason}")]
    Plot {
        /// Title of the figure.
        title: String,
        /// What went wrong.
        reason: String,
    },
    /// Two columns of one figure differ in length.
    #[error("figure '{title}': column {column} has {got} values, expected {expected}")]
    Length {
        /// Title of the figure.
        title: String,
        /// The column.
        column: &'static str,
        /// Its length.
        got: usize,
        /// The length of the x column.
        expected: usize,
    },
    /// The spectrum of the classified profile could not be computed.
    #[error("figure '{title}': {error}")]
    Spectral {
        /// Title of the figure.
        title: String,
        /// The spectral tools' error.
        error: envsim_spectral::Error,
    },
}

fn check(title: &str, x: &[f64], cols: &[(&'static str, &[f64])]) -> Result<(), Error> {
    for (column, c) in cols {
        if c.len() != x.len() {
            return Err(Error::Length {
                title: title.to_string(),
                column,
                got: c.len(),
                expected: x.len(),
            });
        }
    }
    Ok(())
}

fn zip(x: &[f64], y: &[f64], scale: f64) -> Vec<(f64, f64)> {
    x.iter().zip(y).map(|(&a, &b)| (a, b * scale)).collect()
}

/// Road `z` and effective road `w` (mm) over `x` (m), and the effective slope
/// `beta` below, for the envelope `model` (its name goes in the legend).
pub fn filter_figure(
    x: &[f64],
    z: &[f64],
    w: &[f64],
    beta: &[f64],
    model: &str,
) -> Result<String, Error> {
    let title = format!("Road and effective road ({model})");
    check(&title, x, &[("z", z), ("w", w), ("beta", beta)])?;
    let mut top = LinePlot::new(&title, "x [m]", "height [mm]");
    top.line("road z", ROAD_COLOR, zip(x, z, 1e3));
    top.line(
        &format!("effective road w ({model})"),
        SCP_COLOR,
        zip(x, w, 1e3),
    );
    let mut bottom = LinePlot::new("Effective slope", "x [m]", "beta = dw/dx [-]");
    bottom.line(&format!("beta ({model})"), RWF_COLOR, zip(x, beta, 1.0));
    stack_svg(&[top, bottom], SIZE_TWO.0, SIZE_TWO.1)
}

/// Contact force `fz` (N) and contact deflection (mm, the change from the
/// static one, compression positive) over `x` (m).
pub fn simulate_figure(x: &[f64], fz: &[f64], deflection: &[f64]) -> Result<String, Error> {
    let title = "Tyre response: contact force";
    check(title, x, &[("fz", fz), ("deflection", deflection)])?;
    let mut top = LinePlot::new(title, "x [m]", "fz [N]");
    top.line("contact force fz", SCP_COLOR, zip(x, fz, 1.0));
    let mut bottom = LinePlot::new(
        "Contact deflection (change from static)",
        "x [m]",
        "deflection [mm]",
    );
    bottom.line(
        "w - z of the lowest mass",
        RWF_COLOR,
        zip(x, deflection, 1e3),
    );
    stack_svg(&[top, bottom], SIZE_TWO.0, SIZE_TWO.1)
}

/// The unit of a column envsim writes, by its name (case-insensitive):
/// `fz`, `fx`, `f_axle`, `f_axle_x` in N; `x`, `z`, `w`, `z_<mass>`, `x_b`,
/// `x_hub`, `r_e` in m; `v_<mass>` in m/s; `a_<mass>` in m/s²; `t` in s;
/// `beta`, `slip` dimensionless (`-`); `theta_b` in rad, `omega` in rad/s.
/// `None` for a name it does not know.
///
/// ```
/// use envsim::plots::column_unit;
/// assert_eq!(column_unit("fz"), Some("N"));
/// assert_eq!(column_unit("a_belt"), Some("m/s²"));
/// assert_eq!(column_unit("pressure"), None);
/// ```
pub fn column_unit(column: &str) -> Option<&'static str> {
    let c = column.to_ascii_lowercase();
    Some(match c.as_str() {
        "fz" | "fx" | "f_axle" | "f_axle_x" => "N",
        "x" | "z" | "w" | "x_b" | "x_hub" | "r_e" => "m",
        "t" => "s",
        "beta" | "slip" => "-",
        "theta_b" => "rad",
        "omega" => "rad/s",
        _ if c.starts_with("z_") => "m",
        _ if c.starts_with("v_") => "m/s",
        _ if c.starts_with("a_") => "m/s²",
        _ => return None,
    })
}

/// The axis label of the PSD (or, not `density`, the power spectrum) of
/// `column`: its unit squared per frequency unit, from [`column_unit`]
/// (`N²/Hz`; a height per cycles/m is `m³`, ISO 8608's unit of Gd).
fn psd_label(column: &str, spatial: bool, density: bool) -> String {
    let per = if spatial { "(cycles/m)" } else { "Hz" };
    let what = if density { "PSD" } else { "power spectrum" };
    let unit = match (column_unit(column), spatial, density) {
        (Some("m"), true, true) => "m³".to_string(),
        (Some("-"), _, true) => format!("1/{per}"),
        (Some("-"), _, false) => "-".to_string(),
        (Some(u), _, d) => {
            let sq = if u.contains('/') {
                format!("({u})²")
            } else {
                format!("{u}²")
            };
            if d { format!("{sq}/{per}") } else { sq }
        }
        (None, _, true) => format!("({column} unit)²/{per}"),
        (None, _, false) => format!("({column} unit)²"),
    };
    format!("{what} of {column} [{unit}]")
}

/// A one-sided PSD (`density`; else a power spectrum, power per bin) on
/// log–log axes (the DC bin and zeros left out), its axis in the column's
/// unit ([`column_unit`]). For a road profile (`spatial`, frequencies in
/// cycles/m) the band the ISO 8608 classification fits,
/// 0.011–2.83 cycles/m, is marked and named; a time signal's spectrum has
/// no marks.
pub fn psd_figure(
    freq: &[f64],
    psd: &[f64],
    column: &str,
    spatial: bool,
    density: bool,
) -> Result<String, Error> {
    let what = if density { "PSD" } else { "power spectrum" };
    let title = format!("Welch {what} of {column}");
    check(&title, freq, &[("psd", psd)])?;
    let x_label = if spatial {
        "spatial frequency [cycles/m]"
    } else {
        "frequency [Hz]"
    };
    let mut p = LinePlot::new(&title, x_label, &psd_label(column, spatial, density));
    p.x_log = true;
    p.y_log = true;
    p.line(column, SCP_COLOR, zip(freq, psd, 1.0));
    if spatial {
        for (x, end) in [(CLASSIFY_N_MIN, "from"), (CLASSIFY_N_MAX, "to")] {
            p.vlines.push(VLine {
                x,
                label: format!("ISO 8608 fit band {end} {x} c/m"),
                color: GUIDE_COLOR,
            });
        }
    }
    p.to_svg(SIZE.0, SIZE.1)
}

/// The displacement PSD of a profile `z` (every `dx` m; Welch with the
/// segment length the classification used) against the ISO 8608 class bands
/// `Gd(n) = Gd(n0) (n/n0)^-2` (boundaries as thin lines, class letters
/// between them), with the fitted line over the band it used.
pub fn classify_figure(z: &[f64], dx: f64, c: &Classification) -> Result<String, Error> {
    let title = format!("ISO 8608: class {} (Gd(n0) = {:.3e} m³)", c.class, c.gd_n0);
    let spectral = |error| Error::Spectral {
        title: title.clone(),
        error,
    };
    let welch = Welch::new(
        1.0 / dx,
        &WelchConfig {
            nperseg: c.nperseg,
            ..WelchConfig::default()
        },
    )
    .map_err(spectral)?;
    let s = welch.psd(z).map_err(spectral)?;
    let mut p = LinePlot::new(&title, "spatial frequency n [cycles/m]", "Gd(n) [m³]");
    p.x_log = true;
    p.y_log = true;
    let pts: Vec<(f64, f64)> = zip(&s.freq, &s.values, 1.0)
        .into_iter()
        .filter(|&(n, g)| n > 0.0 && g > 0.0)
        .collect();
    let (n_a, n_b) = match (pts.first(), pts.last()) {
        (Some(a), Some(b)) => (a.0, b.0),
        _ => {
            return Err(Error::Plot {
                title,
                reason: "the profile's PSD has no positive bins".to_string(),
            });
        }
    };
    let line = |g0: f64, a: f64, b: f64| -> Vec<(f64, f64)> {
        (0..=32)
            .map(|i| {
                let n = a * (b / a).powf(i as f64 / 32.0);
                (n, g0 * (n / N0).powi(-2))
            })
            .collect()
    };
    // Class boundaries within reach of the data, and the letters between.
    let (g_lo, g_hi) = pts
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), &(n, g)| {
            let g0 = g * (n / N0).powi(2);
            (lo.min(g0), hi.max(g0))
        });
    let mut named = false;
    for cls in IsoClass::ALL {
        let upper = cls.upper_bound();
        if upper.is_finite() && upper > g_lo / 8.0 && upper < g_hi * 8.0 {
            // The legend names the boundaries once.
            let name = if named {
                String::new()
            } else {
                "ISO 8608 class boundaries".to_string()
            };
            named = true;
            p.series.push(Series {
                name,
                points: line(upper, n_a, n_b),
                color: GUIDE_COLOR,
                width: 1,
                dashed: false,
            });
        }
        // The class's name on its mean line, between its two boundaries.
        let mean = cls.gd_n0();
        if mean > g_lo / 8.0 && mean < g_hi * 8.0 {
            p.notes.push(Marker {
                at: (n_a * 1.3, mean * (n_a * 1.3 / N0).powi(-2)),
                label: format!("class {cls}"),
                color: GUIDE_COLOR,
            });
        }
    }
    p.line("profile PSD (Welch)", RWF_COLOR, pts);
    p.dashed(
        &format!("fit, exponent 2: class {}", c.class),
        FIT_COLOR,
        line(c.gd_n0, c.n_lo, c.n_hi),
    );
    p.to_svg(SIZE.0, SIZE.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figures_carry_their_labels() {
        let x: Vec<f64> = (0..500).map(|i| i as f64 * 0.01).collect();
        let z: Vec<f64> = x.iter().map(|x| (x * 3.0).sin() * 0.01).collect();
        let svg = filter_figure(&x, &z, &z, &z, "dec").unwrap();
        for needle in ["effective road w (dec)", "road z", "beta (dec)", "x [m]"] {
            assert!(svg.contains(needle), "{needle}");
        }
        let svg = simulate_figure(&x, &z, &z).unwrap();
        assert!(svg.contains("fz [N]") && svg.contains("deflection [mm]"));
        let f: Vec<f64> = (0..200).map(|i| i as f64).collect();
        let p: Vec<f64> = f.iter().map(|f| 1.0 / (1.0 + f * f)).collect();
        let svg = psd_figure(&f, &p, "fz", false, true).unwrap();
        assert!(svg.contains("PSD of fz [N²/Hz]"), "the force's unit");
        assert!(!svg.contains(" Hz<"), "no unexplained marks on a time PSD");
        let svg = psd_figure(&f, &p, "fz", false, false).unwrap();
        assert!(svg.contains("power spectrum of fz [N²]"));
        let svg = psd_figure(&f, &p, "a_belt", false, true).unwrap();
        assert!(svg.contains("PSD of a_belt [(m/s²)²/Hz]"));
        let svg = psd_figure(&f, &p, "q", false, true).unwrap();
        assert!(svg.contains("PSD of q [(q unit)²/Hz]"));
        let svg = psd_figure(&f, &p, "z", true, true).unwrap();
        assert!(svg.contains("ISO 8608 fit band to 2.83 c/m") && svg.contains("PSD of z [m³]"));
        assert!(matches!(
            filter_figure(&x, &z[1..], &z, &z, "dec"),
            Err(Error::Length { column: "z", .. })
        ));
    }

    #[test]
    fn classify_figure_shows_class_and_bands() {
        use envsim_road::{Iso8608Params, classify, iso8608};
        let road = iso8608::generate(&Iso8608Params::class(IsoClass::D, 500.0, 0.05, 3)).unwrap();
        let c = classify(&road.z, road.dx).unwrap();
        let svg = classify_figure(&road.z, road.dx, &c).unwrap();
        assert!(svg.contains("class D"), "title and fit name the class");
        let texts: Vec<&str> = svg
            .split("<text")
            .skip(1)
            .filter_map(|t| t.split('>').nth(1))
            .map(|t| t.split('<').next().unwrap_or("").trim())
            .collect();
        for letter in ["class C", "class D", "class E"] {
            assert!(texts.contains(&letter), "class label {letter} in {texts:?}");
        }
        assert!(texts.contains(&"ISO 8608 class boundaries"), "{texts:?}");
    }
}
