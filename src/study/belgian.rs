//! The study's measured road: the Belgian block of the OpenCRG project
//! (`examples/data/belgian_block.crg`, 10 m × 3.4 m at 10 mm), driven by the
//! study's vehicle at [`SPEEDS`]: SCP, RWF and DEC on the centre line
//! ([`crate::iri::crg_section`]) against DEC over the tyre's width
//! (`dec3d`, [`crate::pipeline3d::GridSimulation`] on the grid's rows from
//! [`crate::pipeline3d::crg_row`]). Contact-force RMS and PSD, and the
//! camber slope `beta_x` the tyre sees.

use envsim_envelope::lanes::{Envelope3d, Lanes};
use envsim_ringmodel::SimOptions;
use envsim_spectral::Spectrum;

use super::Error;
use super::config::{StudyConfig, StudyIntegrator};
use super::engine;
use super::metrics::{BANDS, ForceMetrics};
use super::plot::{DEC_COLOR, LinePlot, RWF_COLOR, Rgb, SCP_COLOR};
use super::table::Table;

/// The road file, shipped with the sources.
pub const ROAD: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/examples/data/belgian_block.crg"
);
/// The road file's bytes, built into the library (so an installed binary
/// runs the study away from the checkout); errors name [`ROAD_LABEL`].
pub const ROAD_BYTES: &[u8] = include_bytes!("../../examples/data/belgian_block.crg");
/// The name the built-in road goes by.
pub const ROAD_LABEL: &str = "examples/data/belgian_block.crg";
/// The speeds driven, m/s.
pub const SPEEDS: [f64; 2] = [10.0, 20.0];
/// The models, in table order: the 2-D envelopes on the centre line, then
/// DEC over the width.
pub const MODELS: [&str; 4] = ["scp", "rwf", "dec", "dec3d"];
/// Road length skipped before the metrics (the start from rest), m.
pub const LEAD_IN: f64 = 1.0;
/// Welch segment length on this short road (1000 samples).
pub const NPERSEG: usize = 256;
/// Colour of `dec3d`.
const DEC3D_COLOR: Rgb = (148, 103, 189);

/// One model at one speed.
#[derive(Debug, Clone)]
pub struct BelgianRun {
    /// Speed, m/s.
    pub speed: f64,
    /// One of [`MODELS`].
    pub model: &'static str,
    /// Contact-force figures after [`LEAD_IN`].
    pub metrics: ForceMetrics,
    /// Its Welch PSD, N²/Hz.
    pub psd: Spectrum,
    /// RMS of the camber slope `beta_x` (0 for the 2-D models).
    pub beta_x_rms: f64,
    /// Largest `|beta_x|`.
    pub beta_x_max: f64,
    /// `(u, beta_x)` along the road (`dec3d` only, the first speed).
    pub camber: Vec<(f64, f64)>,
    /// The axle force after [`LEAD_IN`], N, one value per road sample (kept
    /// for the fatigue section, which counts it).
    pub f_axle: Vec<f64>,
}

/// The Belgian-block section's results.
#[derive(Debug, Clone)]
pub struct Belgian {
    /// Every model at every speed.
    pub runs: Vec<BelgianRun>,
    /// Road grid: spacing along u, m; lanes across the width; tread width, m.
    pub du: f64,
    /// Number of lanes of `dec3d`.
    pub lanes: usize,
    /// Tread width of `dec3d`, m.
    pub width: f64,
    /// RMS of the centre-line profile after [`LEAD_IN`], m.
    pub z_rms: f64,
}

/// Drives the Belgian block.
pub fn compute(cfg: &StudyConfig, f_static: f64) -> Result<Belgian, Error> {
    let road = envsim_formats::parse_crg(std::path::Path::new(ROAD_LABEL), ROAD_BYTES)?;
    let (_, du, z) = crate::iri::crg_section(&road, 0.0).map_err(|e| Error::Config {
        field: "belgian_block",
        reason: e.to_string(),
    })?;
    let du = if du.is_finite() { du } else { road.grid.du };
    let first = (LEAD_IN / du).round() as usize;
    let tail = &z[first.min(z.len())..];
    let mean = tail.iter().sum::<f64>() / tail.len() as f64;
    let z_rms =
        (tail.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / tail.len() as f64).sqrt();
    let lanes = Lanes::tno(0.0)?;
    let (n_lanes, width) = (lanes.n(), lanes.width());
    let filled = road.filled()?;
    let integrator = match cfg.integrator {
        StudyIntegrator::Rk4 => envsim_ringmodel::Integrator::Rk4,
        StudyIntegrator::Implicit => envsim_ringmodel::Integrator::Implicit,
    };
    let cases: Vec<(usize, f64, &'static str)> = SPEEDS
        .iter()
        .enumerate()
        .flat_map(|(k, &speed)| MODELS.iter().map(move |&m| (k, speed, m)))
        .collect();
    let runs = super::par::map(&cases, |&(k, speed, model)| {
        let (fz, f_axle, beta_x) = if model == "dec3d" {
            let env = StudyConfig::envelope_spec(engine::model_kind("dec")?, cfg.cam, f_static)
                .resolve(du)?;
            let dec3d = Envelope3d::new(env, Lanes::tno(0.0)?);
            let opts = SimOptions::new(du, speed).with_integrator(integrator);
            let mut sim =
                crate::pipeline3d::GridSimulation::new(&dec3d, road.v(), &cfg.vehicle, &opts)?;
            let mut rows = Vec::with_capacity(road.nu());
            let mut cells = Vec::with_capacity(road.nv());
            for i in 0..road.nu() {
                crate::pipeline3d::crg_row(&road, filled, i, &mut cells);
                rows.extend(sim.push(road.grid.u0 + i as f64 * du, &cells)?);
            }
            rows.extend(sim.finish()?);
            let fz: Vec<f64> = rows.iter().map(|(r, _)| r.fz).collect();
            let f_axle: Vec<f64> = rows.iter().map(|(r, _)| r.f_axle).collect();
            let bx: Vec<(f64, f64)> = rows.iter().map(|(r, s)| (r.x, s.beta_x)).collect();
            (fz, f_axle, bx)
        } else {
            let env = StudyConfig::envelope_spec(engine::model_kind(model)?, cfg.cam, f_static)
                .resolve(du)?;
            let d = engine::drive(&env, &cfg.vehicle, &z, speed, cfg.integrator)?;
            (d.fz, d.f_axle, Vec::new())
        };
        let fz_tail = &fz[first.min(fz.len())..];
        let psd = engine::psd(fz_tail, speed / du, NPERSEG)?;
        let metrics = ForceMetrics::new(fz_tail, du / speed, f_static, &psd)?;
        let bx_tail = &beta_x[first.min(beta_x.len())..];
        let (beta_x_rms, beta_x_max) = if bx_tail.is_empty() {
            (0.0, 0.0)
        } else {
            (
                (bx_tail.iter().map(|(_, b)| b * b).sum::<f64>() / bx_tail.len() as f64).sqrt(),
                bx_tail.iter().fold(0.0f64, |m, (_, b)| m.max(b.abs())),
            )
        };
        Ok(BelgianRun {
            speed,
            model,
            metrics,
            psd,
            beta_x_rms,
            beta_x_max,
            camber: if k == 0 { beta_x } else { Vec::new() },
            f_axle: f_axle[first.min(f_axle.len())..].to_vec(),
        })
    })?;
    Ok(Belgian {
        runs,
        du,
        lanes: n_lanes,
        width,
        z_rms,
    })
}

/// The colour of `model` in the study's figures (the block's and the car's).
pub(crate) fn color(model: &str) -> Rgb {
    match model {
        "scp" => SCP_COLOR,
        "rwf" => RWF_COLOR,
        "dec" => DEC_COLOR,
        _ => DEC3D_COLOR,
    }
}

/// `belgian_block.csv`.
pub fn table(b: &Belgian) -> Table {
    let mut t = Table::new(
        "belgian_block",
        &[
            "speed",
            "model",
            "rms_dyn",
            "max_fz",
            "min_fz",
            "band_0_10_rms",
            "band_10_19_rms",
            "band_19_60_rms",
            "band_60_100_rms",
            "mode_hz",
            "airborne_fraction",
            "beta_x_rms",
            "beta_x_max",
        ],
    );
    for r in &b.runs {
        let m = &r.metrics;
        t.push(vec![
            r.speed.into(),
            r.model.into(),
            m.rms_dyn.into(),
            m.max.into(),
            m.min.into(),
            m.band_rms[0].into(),
            m.band_rms[1].into(),
            m.band_rms[2].into(),
            m.band_rms[3].into(),
            m.mode_freq.into(),
            m.liftoff_fraction.into(),
            r.beta_x_rms.into(),
            r.beta_x_max.into(),
        ]);
    }
    t
}

/// `belgian_block_psd_<V>` per speed and `belgian_block_camber`.
pub fn figures(b: &Belgian) -> Result<Vec<(String, String)>, Error> {
    let mut out = Vec::new();
    for &speed in &SPEEDS {
        let mut p = LinePlot::new(
            &format!("Belgian block, contact-force PSD at {speed:.0} m/s"),
            "frequency [Hz]",
            "PSD of fz [N^2/Hz]",
        );
        p.y_log = true;
        for r in b.runs.iter().filter(|r| r.speed == speed) {
            let pts: Vec<(f64, f64)> = r
                .psd
                .freq
                .iter()
                .zip(&r.psd.values)
                .filter(|(f, v)| **f >= 2.0 && **f <= 200.0 && **v > 0.0)
                .map(|(&f, &v)| (f, v))
                .collect();
            p.line(&r.model.to_uppercase(), color(r.model), pts);
        }
        out.push((format!("belgian_block_psd_{speed:.0}"), p.to_svg(800, 500)?));
    }
    let mut p = LinePlot::new(
        "Belgian block, camber slope seen by the tyre (dec3d)",
        "u [m]",
        "beta_x [-]",
    );
    if let Some(r) = b
        .runs
        .iter()
        .find(|r| r.model == "dec3d" && !r.camber.is_empty())
    {
        p.line("beta_x, DEC over the width", DEC3D_COLOR, r.camber.clone());
    }
    out.push(("belgian_block_camber".into(), p.to_svg(800, 400)?));
    Ok(out)
}

/// The report's section on the Belgian block.
pub fn markdown(b: &Belgian) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "\n## A measured road: the Belgian block\n");
    let _ = writeln!(
        s,
        "`belgian_block.csv`, {}, `figures/belgian_block_camber.svg`: the OpenCRG \
         Belgian block (examples/data/belgian_block.crg, measured cobblestones, {:.0} mm grid; centre-line profile \
         {:.1} mm RMS) under the study's vehicle. SCP, RWF and DEC follow the centre line (v = 0); DEC over the width \
         (dec3d) runs {} tandem cams on lanes across a {:.0} mm tread and reads the camber slope beta_x (least-squares \
         slope across the lanes). The first {LEAD_IN} m (start from rest) is left out; the PSD uses {NPERSEG}-sample \
         Welch segments, so on this 10 m road it is coarse (a few segments).\n",
        SPEEDS
            .iter()
            .map(|v| format!("`figures/belgian_block_psd_{v:.0}.svg`"))
            .collect::<Vec<_>>()
            .join(", "),
        1e3 * b.du,
        1e3 * b.z_rms,
        b.lanes,
        1e3 * b.width
    );
    let _ = writeln!(
        s,
        "| speed (m/s) | model | dyn. RMS (N) | max fz (N) | min fz (N) | 19-60 Hz (N) | 60-100 Hz (N) | airborne | beta_x RMS | max abs beta_x |\n|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in &b.runs {
        let m = &r.metrics;
        let _ = writeln!(
            s,
            "| {:.0} | {} | {:.0} | {:.0} | {:.0} | {:.0} | {:.0} | {:.1} % | {:.4} | {:.4} |",
            r.speed,
            r.model.to_uppercase(),
            m.rms_dyn,
            m.max,
            m.min,
            m.band_rms[2],
            m.band_rms[3],
            100.0 * m.liftoff_fraction,
            r.beta_x_rms,
            r.beta_x_max
        );
    }
    let _ = writeln!(s);
    for &speed in &SPEEDS {
        let by = |m: &str| {
            b.runs
                .iter()
                .find(|r| r.speed == speed && r.model == m)
                .map(|r| &r.metrics)
        };
        if let (Some(scp), Some(rwf), Some(dec), Some(d3)) =
            (by("scp"), by("rwf"), by("dec"), by("dec3d"))
        {
            let pct = |a: f64, c: f64| 100.0 * (a - c) / c;
            let _ = writeln!(
                s,
                "- {speed:.0} m/s: dynamic RMS SCP {:.0}, RWF {:.0}, DEC {:.0}, dec3d {:.0} N. Over the width DEC \
                 differs from centre-line DEC by {:+.0} % in RMS, {:+.0} % in 19-60 Hz and {:+.0} % in 60-100 Hz; \
                 centre-line DEC differs from RWF by {:+.0} % in RMS{}.",
                scp.rms_dyn,
                rwf.rms_dyn,
                dec.rms_dyn,
                d3.rms_dyn,
                pct(d3.rms_dyn, dec.rms_dyn),
                pct(d3.band_rms[2], dec.band_rms[2]),
                pct(d3.band_rms[3], dec.band_rms[3]),
                pct(dec.rms_dyn, rwf.rms_dyn),
                if [scp, rwf, dec, d3]
                    .iter()
                    .any(|m| m.liftoff_fraction > super::physics::MAX_AIRBORNE)
                {
                    let air = [scp, rwf, dec, d3].map(|m| m.liftoff_fraction);
                    format!(
                        "; the tyre is in the air {:.0}-{:.0} % of the time, beyond the {:.0} % this study accepts: \
                         these runs are outside the model's range of validity",
                        100.0 * air.iter().copied().fold(f64::INFINITY, f64::min),
                        100.0 * air.iter().copied().fold(0.0, f64::max),
                        100.0 * super::physics::MAX_AIRBORNE
                    )
                } else {
                    String::new()
                }
            );
        }
    }
    let camber = b.runs.iter().find(|r| r.model == "dec3d");
    let air = b.runs.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), r| {
        let f = r.metrics.liftoff_fraction;
        (lo.min(f), hi.max(f))
    });
    let _ = writeln!(
        s,
        "\nWhat this shows and what it does not. At the quarter car's load the Belgian block is rough enough that, \
         at both speeds, every model leaves the road for a large part of the time, so by this \
         study's own validity rule no finding of the seed is judged on it; the force RMS and peaks above are \
         dominated by lift-off and landing, and the models' ranking is not a verdict. What does not depend on \
         that: one centre line of a cobblestone road is one draw of stones, while the tread rides on several \
         stones side by side, and averaging the lanes smooths the height the tyre sees. Whether that makes \
         dec3d's force nearer the truth than centre-line DEC's cannot be read off these runs: they are all in the \
         air for {:.0}-{:.0} % of the time, and the road comes with no measured force to compare with, so none of the \
         four is a reference here. The camber slope the tyre sees is a \
         property of the road and the lanes alone (the same at both speeds): RMS {:.3} ({:.1} deg), largest {:.3} \
         ({:.1} deg). The vertical model does not use it (it is carried beside the force), so its effect on the \
         force needs a tyre model with camber stiffness, which this study does not have. The road is 10 m long: \
         the bands above {:.0} Hz rest on a few Welch segments and single-bin peaks (the mode column of the table) \
         are not reliable here.",
        100.0 * air.0,
        100.0 * air.1,
        camber.map_or(f64::NAN, |r| r.beta_x_rms),
        camber.map_or(f64::NAN, |r| r.beta_x_rms.atan().to_degrees()),
        camber.map_or(f64::NAN, |r| r.beta_x_max),
        camber.map_or(f64::NAN, |r| r.beta_x_max.atan().to_degrees()),
        BANDS[2].0
    );
    s
}
