//! Binding of the reference study: `envsim.study(out_dir, **options)`.

use std::path::PathBuf;

use pyo3::exceptions::PyOSError;
use pyo3::prelude::*;

use envsim::ringmodel::TyreParams;
use envsim::study::{
    Error as StudyError, StudyConfig, StudyIntegrator, config::parse_classes, parse_cam, run,
};

use crate::error::bad_input;
use crate::ring::resolve_params_or;

/// The study's error as a Python exception: `OSError` for a file that could
/// not be written, a file error of the readers (the `.tir`) as every reader
/// raises it (`FileNotFoundError`, ... : [`crate::error::FormatsError`]),
/// `EnvsimError` (a `ValueError`) for everything else.
fn to_py(e: StudyError) -> PyErr {
    match e {
        StudyError::Formats(f) => crate::error::FormatsError(f).into(),
        StudyError::Io { .. } => PyOSError::new_err(e.to_string()),
        StudyError::Output(
            envsim::output::Error::IsInput { .. } | envsim::output::Error::InsideOutput { .. },
        ) => bad_input(e.to_string()),
        StudyError::Output(_) => PyOSError::new_err(e.to_string()),
        other => bad_input(other.to_string()),
    }
}

/// The vehicle from `None` (the `quarter-car` preset), a preset name, a path
/// to a TOML file (`str` ending in `.toml`, or an `os.PathLike`), or a dict
/// with the TOML's structure (the same forms as `simulate`'s `params`).
fn vehicle(params: Option<&Bound<'_, PyAny>>) -> PyResult<TyreParams> {
    resolve_params_or(params, TyreParams::quarter_car)
}

/// Runs the reference study (ISO 8608 roads x SCP/RWF/DEC, quarter car with
/// lift-off) and writes `report.md`, the CSV tables and `figures/*.svg` to
/// `out_dir`, exactly as `envsim study --out DIR` does with the same options.
///
/// Options left at `None` keep the default (or, with `reduced=True`, the
/// reduced study's) value. `classes` is a string such as `"B,D,F"` or a list of
/// letters; `seeds` an int (one seed for every class) or a list (one per
/// class); `realisations` the road realisations per class the verdicts rest
/// on (default 8, as `--realisations`); `params` a preset name, a TOML path or a dict (default
/// `quarter-car`); `cam` `"paper"` or `"tno"`; `tir` the `.tir` file whose
/// tyre (with its bottoming) drives the ISO F road again (default: the shipped
/// `examples/data/tno_205_60r15_bottoming.tir`, as `--tir`); `threads` the
/// number of threads the independent runs share (default: all cores, as
/// `--threads`; the files are the same bytes for every count). Returns the
/// written files' paths. The GIL is released while the study runs.
#[pyfunction(name = "study")]
#[pyo3(signature = (out_dir, *, speed=None, length=None, dx=None, classes=None, seeds=None, realisations=None,
    params=None, cam=None, integrator=None, lead_in=None, stretch_start=None, nperseg=None, step_height=None,
    reduced=false, tir=None, threads=None))]
#[allow(clippy::too_many_arguments)]
fn study_py(
    py: Python<'_>,
    out_dir: PathBuf,
    speed: Option<f64>,
    length: Option<f64>,
    dx: Option<f64>,
    classes: Option<&Bound<'_, PyAny>>,
    seeds: Option<&Bound<'_, PyAny>>,
    realisations: Option<usize>,
    params: Option<&Bound<'_, PyAny>>,
    cam: Option<&str>,
    integrator: Option<&str>,
    lead_in: Option<f64>,
    stretch_start: Option<f64>,
    nperseg: Option<usize>,
    step_height: Option<f64>,
    reduced: bool,
    tir: Option<PathBuf>,
    threads: Option<usize>,
) -> PyResult<Vec<String>> {
    let mut cfg = if reduced {
        StudyConfig::reduced()
    } else {
        StudyConfig::default()
    };
    if let Some(v) = speed {
        cfg.speed = v;
    }
    if let Some(v) = length {
        cfg.length = v;
    }
    if let Some(v) = dx {
        cfg.dx = v;
    }
    if let Some(v) = lead_in {
        cfg.lead_in = v;
    }
    if let Some(v) = stretch_start {
        cfg.stretch_start = v;
    }
    if let Some(v) = nperseg {
        cfg.nperseg = v;
    }
    if let Some(v) = step_height {
        cfg.step_height = v;
    }
    if let Some(i) = integrator {
        cfg.integrator = i.parse::<StudyIntegrator>().map_err(to_py)?;
    }
    if let Some(c) = cam {
        cfg.cam = parse_cam(c).map_err(to_py)?;
    }
    if let Some(obj) = classes.filter(|o| !o.is_none()) {
        let text: String = if let Ok(s) = obj.extract::<String>() {
            s
        } else {
            let letters: Vec<String> = obj.extract().map_err(|_| {
                bad_input("classes must be a string like 'B,D,F' or a list of letters")
            })?;
            letters.join(",")
        };
        cfg.classes = parse_classes(&text).map_err(to_py)?;
    }
    if let Some(obj) = seeds.filter(|o| !o.is_none()) {
        cfg.seeds = if let Ok(s) = obj.extract::<u64>() {
            vec![s]
        } else {
            obj.extract::<Vec<u64>>()
                .map_err(|_| bad_input("seeds must be a non-negative int or a list of them"))?
        };
    }
    if let Some(n) = realisations {
        cfg.realisations = n;
    }
    cfg.vehicle = vehicle(params)?;
    if tir.is_some() {
        cfg.tir = tir;
    }
    // The library's one rule for the thread count (1 to 1024).
    let pool = envsim::study::thread_pool(threads).map_err(to_py)?;
    // A parameter file given by path is an input the study never overwrites.
    let input: Option<PathBuf> = params
        .and_then(|o| o.extract::<PathBuf>().ok())
        .filter(|p| p.is_file());
    let out = out_dir.clone();
    let summary = py
        .detach(move || {
            let inputs: Vec<&std::path::Path> = input.iter().map(|p| p.as_path()).collect();
            pool.install(|| run(&cfg, &out, &inputs, &mut |_| {}))
        })
        .map_err(to_py)?;
    Ok(summary
        .files
        .iter()
        .map(|f| out_dir.join(f).display().to_string())
        .collect())
}

/// Adds this area's functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(study_py, m)?)?;
    Ok(())
}
