//! Bindings of the rigid-ring tyre model: `simulate`, `modes`, `tyre_params`.

use numpy::{IntoPyArray, PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyString};

use envsim::envelope::{EnvelopeSpec, ModelKind};
use envsim::ringmodel::{Integrator, Model, SimOptions, TyreParams};
use envsim::setup::{RoadKind, SimulationSpec, Slope, Tyre, TyreSource};

use crate::error::{FormatsError, RingError, bad_input};

/// The deepest nesting of a params dict (the TOML structure needs 3).
const MAX_DEPTH: usize = 32;
/// The most items of one list or dict in params.
const MAX_ITEMS: usize = 10_000;

/// A Python value (dict, list, str, bool, int, float) as JSON. Nesting is
/// bounded (a self-referencing dict is an error, not a crash).
fn to_json(obj: &Bound<'_, PyAny>) -> PyResult<serde_json::Value> {
    to_json_at(obj, 0)
}

fn to_json_at(obj: &Bound<'_, PyAny>, depth: usize) -> PyResult<serde_json::Value> {
    use serde_json::Value;
    if depth > MAX_DEPTH {
        return Err(bad_input(format!(
            "params dict: nested deeper than {MAX_DEPTH} levels (does it contain itself?)"
        )));
    }
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        if d.len() > MAX_ITEMS {
            return Err(bad_input(format!(
                "params dict: more than {MAX_ITEMS} keys"
            )));
        }
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| bad_input("params dict: keys must be strings"))?;
            map.insert(key, to_json_at(&v, depth + 1)?);
        }
        return Ok(Value::Object(map));
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.extract()?));
    }
    if let Ok(i) = obj.extract::<i64>()
        && obj.cast::<PyFloat>().is_err()
    {
        return Ok(Value::from(i));
    }
    if let Ok(f) = obj.extract::<f64>() {
        return serde_json::Number::from_f64(f)
            .map(Value::Number)
            .ok_or_else(|| bad_input(format!("params dict: {f} is not a finite number")));
    }
    if let Ok(items) = obj.try_iter() {
        let mut v = Vec::new();
        for item in items {
            if v.len() >= MAX_ITEMS {
                return Err(bad_input(format!(
                    "params: a list of more than {MAX_ITEMS} items"
                )));
            }
            v.push(to_json_at(&item?, depth + 1)?);
        }
        return Ok(Value::Array(v));
    }
    Err(bad_input(format!(
        "params dict: cannot read a value of type {}",
        obj.get_type().name()?
    )))
}

/// Tyre parameters from `params`: `None` (then `default()`), a preset name,
/// a path to a TOML file (`str` ending in `.toml` or an `os.PathLike`), or a
/// dict with the TOML's structure (as `simulate`'s `params=`).
pub(crate) fn resolve_params_or(
    params: Option<&Bound<'_, PyAny>>,
    default: fn() -> TyreParams,
) -> PyResult<TyreParams> {
    if params.is_none_or(|o| o.is_none()) {
        return Ok(default());
    }
    let spec = SimulationSpec {
        tyre: tyre_source(params, None)?,
        ..SimulationSpec::default()
    };
    match spec.resolve_tyre().map_err(SetupError)?.0 {
        Tyre::Vertical(p) => Ok(*p),
        Tyre::InPlane(p) => Ok(p.tyre.clone()),
    }
}

/// A params dict with the TOML's structure, through a serde_json::Value
/// built from the Python objects themselves: floats are taken as they are
/// (no text round trip).
fn params_from_dict(obj: &Bound<'_, PyAny>) -> PyResult<TyreParams> {
    let value = to_json(obj)?;
    let p: TyreParams =
        serde_json::from_value(value).map_err(|e| bad_input(format!("params dict: {e}")))?;
    p.validate().map_err(RingError::from)?;
    Ok(p)
}

/// Simulates the rigid-ring tyre model over an effective road, or over a
/// raw road enveloped on the fly.
///
/// `w` (m) is sampled every `dx` m, read at `x = speed * t`; `beta` is its
/// slope (default 0). With `model` (`"scp"`, `"rwf"`, `"dec"`) `w` is a raw
/// road instead, enveloped as `filter` does (the DEC cam at the tyre's static
/// load, its geometry from `tir` when given). `params` or `tir` (a `.tir`
/// file, mapped as `envsim params --tir` shows) give the tyre, not both.
/// `slope="none"` drives the model with beta = 0 (the `beta` column keeps
/// the road's slope); `dynamic_contact=True` (DEC only) lets the cam distance
/// follow the contact force. The CLI's `simulate` with the same options gives
/// the same numbers (both fill one `envsim::setup::SimulationSpec`). Returns
/// a dict of float64 arrays with the CLI's column names:
/// `t, x, w, beta, fz, f_axle, z_<mass>, v_<mass>, a_<mass>`. `load` is the
/// static wheel load of a fixed-axle tyre, N (`--load`; also the paper
/// cam's load); the envelope keywords `radius`, `contact_length`, `zeta`,
/// `a_e`, `b_e`, `c_e`, `l_s` are the CLI's `--radius`, ... `--l-s` (with
/// `model`).
#[pyfunction]
#[pyo3(signature = (w, *, dx, speed, beta=None, params=None, tir=None, integrator="rk4", dt=None, model=None, slope="central", dynamic_contact=false, in_plane=false, in_plane_options=None, load=None, **envelope_options))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    w: &Bound<'py, PyAny>,
    dx: f64,
    speed: f64,
    beta: Option<&Bound<'py, PyAny>>,
    params: Option<&Bound<'py, PyAny>>,
    tir: Option<std::path::PathBuf>,
    integrator: &str,
    dt: Option<f64>,
    model: Option<&str>,
    slope: &str,
    dynamic_contact: bool,
    in_plane: bool,
    in_plane_options: Option<Bound<'py, PyDict>>,
    load: Option<f64>,
    envelope_options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let w = crate::array::floats(w, "w")?;
    let beta = beta.map(|b| crate::array::floats(b, "beta")).transpose()?;
    let mut envelope = model
        .map(|m| m.parse::<ModelKind>().map(EnvelopeSpec::new))
        .transpose()
        .map_err(crate::error::EnvelopeError)?;
    // Envelope keywords without a model: an effective road has no envelope
    // (the CLI refuses its envelope flags on one too).
    if envelope.is_none()
        && let Some(kw) = envelope_options.filter(|kw| !kw.is_empty())
    {
        let keys: Vec<String> = kw.keys().iter().map(|k| k.to_string()).collect();
        return Err(bad_input(format!(
            "{} apply to a raw road enveloped by model=; without model, w is an effective road",
            keys.join(", ")
        )));
    }
    if let Some(spec) = envelope.as_mut() {
        crate::envelope::set_options(spec, envelope_options, "simulate", &SIMULATE_ENVELOPE_KEYS)?;
    }
    let spec = SimulationSpec {
        tyre: tyre_source(params, tir)?,
        load,
        road: if envelope.is_some() {
            RoadKind::Raw
        } else {
            RoadKind::Effective
        },
        envelope,
        slope: slope.parse::<Slope>().map_err(SetupError)?,
        dynamic_contact,
        in_plane: crate::inplane::spec(in_plane, in_plane_options.as_ref())?,
        speed,
        dt,
        integrator: integrator.parse().map_err(RingError::from)?,
    };
    let res = spec.resolve().map_err(SetupError)?;
    envsim::pipeline::enough_samples(w.len()).map_err(|e| SetupError(e.into()))?;
    if beta.is_none()
        && spec.road == RoadKind::Effective
        && let Tyre::Vertical(p) = &res.tyre
        && let Some(d) = exact_into_numpy(py, &w.as_slice(), p, &res.options(dx, 0.0))?
    {
        return Ok(d);
    }
    // simulate_heights (an effective road without beta, vertical) vouches
    // for finite columns itself.
    let checked =
        beta.is_none() && spec.road == RoadKind::Effective && matches!(res.tyre, Tyre::Vertical(_));
    // One copy of the input before the GIL is released.
    let w = w.into_vec();
    let beta = beta.map(|b| b.into_vec());
    let out = crate::array::compute(py, usize::MAX, move || {
        res.simulate(&w, beta.as_deref(), dx)
    })?
    .map_err(SetupError)?;
    let d = PyDict::new(py);
    for (name, col) in out.names.into_iter().zip(out.columns) {
        if !checked && !all_finite(&col) {
            crate::array::finite(&name, &col)?;
        }
        d.set_item(name, col.into_pyarray(py))?;
    }
    Ok(d)
}

/// The envelope keywords of `simulate` (the CLI's envelope flags; `tir`
/// and `load` are keywords of their own there).
const SIMULATE_ENVELOPE_KEYS: [&str; 7] = [
    "radius",
    "contact_length",
    "zeta",
    "a_e",
    "b_e",
    "c_e",
    "l_s",
];

/// An error of a set-up in the binding's keyword names.
#[derive(Debug)]
pub(crate) struct SetupError(pub envsim::setup::Error);

impl From<SetupError> for PyErr {
    fn from(e: SetupError) -> PyErr {
        use envsim::setup::Error;
        let kw = |field: &'static str| match field {
            "tyre" => "params".to_string(),
            "envelope" | "envelope.model" | "road" => "model".to_string(),
            f => match f.strip_prefix("in_plane.") {
                Some(key) => format!("in_plane_options[{key:?}]"),
                None => f.to_string(),
            },
        };
        match e.0 {
            Error::Field { field, reason } => bad_input(format!("{} {reason}", kw(field))),
            Error::Requires {
                field,
                other,
                reason,
            } => bad_input(format!("{} needs {}: {reason}", kw(field), kw(other))),
            Error::Envelope(e) => crate::error::EnvelopeError(e).into(),
            Error::Ring(e) => RingError(e).into(),
            Error::Formats(e) => FormatsError(e).into(),
            other => bad_input(other.to_string()),
        }
    }
}

/// The tyre of `params=` or `tir=` (as the CLI's `--params`/`--preset`/`--tir`).
fn tyre_source(
    params: Option<&Bound<'_, PyAny>>,
    tir: Option<std::path::PathBuf>,
) -> PyResult<TyreSource> {
    let params = params.filter(|p| !p.is_none());
    match (params, tir) {
        (Some(_), Some(_)) => Err(bad_input("params and tir both given: pass one of them")),
        (None, Some(t)) => Ok(TyreSource::Tir(t)),
        (None, None) => Ok(TyreSource::default()),
        (Some(obj), None) => {
            if let Ok(s) = obj.cast::<PyString>() {
                let s: String = s.extract()?;
                return Ok(if s.ends_with(".toml") {
                    TyreSource::Toml(s.into())
                } else {
                    TyreSource::Preset(s)
                });
            }
            if obj.cast::<PyDict>().is_ok() {
                return Ok(TyreSource::Params(Box::new(params_from_dict(obj)?)));
            }
            let os = obj.py().import("os")?;
            match os.call_method1("fspath", (obj,)) {
                Ok(path) => Ok(TyreSource::Toml(path.str()?.extract::<String>()?.into())),
                Err(_) => Err(bad_input(
                    "params must be None, a preset name, a path to a TOML file, or a dict",
                )),
            }
        }
    }
}

/// Whether every value is finite: a branch-free pass over blocks (it
/// vectorises; a million values take well under a millisecond), the cheap
/// common case before [`crate::array::finite`] names the first bad value.
fn all_finite(values: &[f64]) -> bool {
    values
        .chunks(256)
        .all(|c| c.iter().fold(true, |ok, v| ok & v.is_finite()))
}

/// The exact integrator's whole run over heights alone, written straight
/// into numpy arrays (allocated by numpy, which asks for huge pages on large
/// arrays: far fewer page faults than fresh memory of our own): the input
/// is copied into the `w` array while the GIL is held, the run goes with the
/// GIL released and checks for Ctrl-C between segments. `None` when it does
/// not apply (the caller then runs `simulate_heights`, which reports any
/// error as before).
fn exact_into_numpy<'py>(
    py: Python<'py>,
    w: &[f64],
    p: &TyreParams,
    opts: &SimOptions,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    if opts.integrator != Integrator::Exact {
        return Ok(None);
    }
    let names = Model::new(p).map_err(RingError::from)?.column_names();
    let len = w.len();
    let arrays: Vec<Array<'py>> = names
        .iter()
        .map(|_| PyArray1::<f64>::zeros(py, len, false))
        .collect();
    let mut rw: Vec<_> = arrays.iter().map(|a| a.readwrite()).collect();
    let mut cols: Vec<&mut [f64]> = Vec::with_capacity(rw.len());
    for a in rw.iter_mut() {
        cols.push(
            a.as_slice_mut()
                .map_err(|e| bad_input(format!("internal: {e}")))?,
        );
    }
    cols[2].copy_from_slice(w);
    let mut interrupted: Option<PyErr> = None;
    let how = py.detach(|| {
        let mut keep_going = || match Python::attach(|py| py.check_signals()) {
            Ok(()) => true,
            Err(e) => {
                interrupted = Some(e);
                false
            }
        };
        envsim::ringmodel::simulate_heights_into(p, opts, &mut cols, &mut keep_going)
    });
    let how = how.map_err(RingError::from)?;
    drop(cols);
    drop(rw);
    match how {
        envsim::ringmodel::Whole::Filled => {
            let d = PyDict::new(py);
            for (name, a) in names.into_iter().zip(arrays) {
                d.set_item(name, a)?;
            }
            Ok(Some(d))
        }
        envsim::ringmodel::Whole::Stopped => {
            Err(interrupted.unwrap_or_else(|| bad_input("the run was stopped")))
        }
        _ => Ok(None),
    }
}

/// A float64 numpy array.
type Array<'py> = Bound<'py, PyArray1<f64>>;

/// Natural frequencies (Hz) and damping ratios of the linearised in-contact
/// tyre model, lowest first; the tyre from `params` or a `.tir` file (`tir`).
#[pyfunction]
#[pyo3(signature = (params=None, *, tir=None, in_plane=false, speed=10.0, in_plane_options=None))]
fn modes<'py>(
    py: Python<'py>,
    params: Option<&Bound<'py, PyAny>>,
    tir: Option<std::path::PathBuf>,
    in_plane: bool,
    speed: f64,
    in_plane_options: Option<Bound<'py, PyDict>>,
) -> PyResult<(Array<'py>, Array<'py>)> {
    let spec = SimulationSpec {
        tyre: tyre_source(params, tir)?,
        in_plane: crate::inplane::spec(in_plane, in_plane_options.as_ref())?,
        ..SimulationSpec::default()
    };
    let (freq, zeta) = match spec.resolve_tyre().map_err(SetupError)?.0 {
        Tyre::InPlane(ip) => {
            let m = envsim::ringmodel::InPlaneModel::new(&ip, speed).map_err(RingError::from)?;
            let modes = m.modes().map_err(RingError::from)?;
            (modes.freq_hz, modes.damping_ratio)
        }
        Tyre::Vertical(p) => {
            let modes = Model::new(&p)
                .and_then(|m| m.modes())
                .map_err(RingError::from)?;
            (modes.freq_hz, modes.damping_ratio)
        }
    };
    Ok((freq.into_pyarray(py), zeta.into_pyarray(py)))
}

/// A parameter preset as a dict (the TOML's structure), to modify and pass
/// as `params=`.
#[pyfunction]
#[pyo3(signature = (preset="tno-205-60-r15"))]
fn tyre_params<'py>(py: Python<'py>, preset: &str) -> PyResult<Bound<'py, PyAny>> {
    let p = TyreParams::preset(preset).map_err(RingError::from)?;
    let text = serde_json::to_string(&p).map_err(|e| bad_input(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Adds this area's functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(tyre_params, m)?)?;
    Ok(())
}
