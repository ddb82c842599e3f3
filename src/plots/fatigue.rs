//! Figures of the fatigue results: the cumulative load spectrum and a count
//! matrix as a heat map.

use plotters::prelude::*;

use super::Error;
use super::chart::{LinePlot, Rgb, SCP_COLOR};
use envsim_fatigue::Matrix;

/// The cumulative load spectrum (Kollektiv) of `column`: range against the
/// number of cycles with at least that range, on a logarithmic cycle axis,
/// drawn as steps. `spectrum` as [`envsim_fatigue::load_spectrum`] returns it.
pub fn load_spectrum_figure(spectrum: &[(f64, f64)], column: &str) -> Result<String, Error> {
    spectrum_figure(
        &[(column.to_string(), SCP_COLOR, spectrum.to_vec())],
        column,
    )
}

/// Level crossings: the upward crossings of each level (log axis) against
/// the level, as a step line through the levels crossed at least once.
pub fn level_crossing_figure(crossings: &[(f64, f64)], column: &str) -> Result<String, Error> {
    let title = format!("Level crossings of {column}");
    let mut p = LinePlot::new(
        &title,
        "upward crossings [-]",
        &format!("level of {column}"),
    );
    p.x_log = true;
    let pts: Vec<(f64, f64)> = crossings
        .iter()
        .filter(|&&(_, n)| n > 0.0)
        .map(|&(l, n)| (n, l))
        .collect();
    if pts.is_empty() {
        return Err(Error::Plot {
            title,
            reason: "no crossings to draw".into(),
        });
    }
    p.line(column, SCP_COLOR, pts);
    p.to_svg(super::SIZE.0, super::SIZE.1)
}

/// One named curve of a load-spectrum figure: name, colour, spectrum.
pub type SpectrumCurve = (String, Rgb, Vec<(f64, f64)>);

/// Several load spectra on one plot (the study's envelope comparison).
pub fn spectrum_figure(curves: &[SpectrumCurve], what: &str) -> Result<String, Error> {
    let title = format!("Load spectrum of {what}");
    let mut p = LinePlot::new(
        &title,
        "cycles with at least this range [-]",
        &format!("range of {what}"),
    );
    p.x_log = true;
    for (name, color, s) in curves {
        let mut pts = Vec::with_capacity(2 * s.len());
        let mut prev = None;
        for &(r, n) in s {
            if let Some(pn) = prev {
                pts.push((pn, r));
            }
            pts.push((n, r));
            prev = Some(n);
        }
        p.line(name, *color, pts);
    }
    if p.series.iter().all(|s| s.points.is_empty()) {
        return Err(Error::Plot {
            title,
            reason: "no cycles to draw".into(),
        });
    }
    p.to_svg(super::SIZE.0, super::SIZE.1)
}

/// A count matrix as a heat map (log colour scale; empty cells white).
pub fn matrix_figure(
    m: &Matrix,
    title: &str,
    x_label: &str,
    y_label: &str,
) -> Result<String, Error> {
    let fail = |reason: String| Error::Plot {
        title: title.to_string(),
        reason,
    };
    let max = m.counts.iter().cloned().fold(0.0, f64::max);
    if max <= 0.0 || m.rows.is_empty() || m.cols.is_empty() {
        return Err(fail("the matrix is empty".into()));
    }
    let step = |v: &[f64]| if v.len() > 1 { v[1] - v[0] } else { 1.0 };
    let (dx, dy) = (step(&m.cols), step(&m.rows));
    let xr = (m.cols[0] - dx / 2.0)..(m.cols[m.cols.len() - 1] + dx / 2.0);
    let yr = (m.rows[0] - dy / 2.0)..(m.rows[m.rows.len() - 1] + dy / 2.0);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, super::SIZE).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fail(e.to_string()))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(64)
            .build_cartesian_2d(xr, yr)
            .map_err(|e| fail(e.to_string()))?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .map_err(|e| fail(e.to_string()))?;
        let lmax = (1.0 + max).ln();
        let cells = m.rows.iter().enumerate().flat_map(|(i, &y)| {
            m.cols.iter().enumerate().filter_map(move |(j, &x)| {
                let c = m.get(i, j);
                (c > 0.0).then(|| {
                    let t = (1.0 + c).ln() / lmax;
                    let shade = RGBColor(
                        (255.0 - 180.0 * t) as u8,
                        (255.0 - 230.0 * t) as u8,
                        (255.0 - 200.0 * t) as u8,
                    );
                    Rectangle::new(
                        [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                        shade.filled(),
                    )
                })
            })
        });
        chart.draw_series(cells).map_err(|e| fail(e.to_string()))?;
        root.present().map_err(|e| fail(e.to_string()))?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spectrum_and_heat_map_draw() {
        let svg = load_spectrum_figure(&[(4.0, 1.0), (2.0, 10.0)], "fz").unwrap();
        assert!(svg.contains("Load spectrum of fz"));
        let c = envsim_fatigue::Classes::new(4, 1.0, 0.0).unwrap();
        let cy = envsim_fatigue::rainflow(
            &[0.5, 3.5, 1.5, 2.5, 0.5],
            &envsim_fatigue::Options {
                classes: Some(c),
                ..Default::default()
            },
        )
        .unwrap();
        let m = envsim_fatigue::from_to(&cy, &c);
        let svg = matrix_figure(&m, "From-to", "to", "from").unwrap();
        assert!(svg.contains("<rect"));
        assert!(load_spectrum_figure(&[], "fz").is_err());
    }
}
