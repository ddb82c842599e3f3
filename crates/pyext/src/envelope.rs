//! Python bindings of `envsim::envelope`: `filter`, `rigid_wheel`,
//! `tandem_cam`, `cam_params`, and the constant `R0`. Glue only: numpy in,
//! the library with the GIL released, numpy out.

use envsim::envelope::{CamParams, CamSource, Envelope, EnvelopeSpec, Filtered, ModelKind, R0};
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::{EnvelopeError, bad_input};

type F64Array<'py> = Bound<'py, PyArray1<f64>>;

/// Runs `env` on a copy of `z` with the GIL released, interruptible
/// (see `crate::array`); an overflowed result is an error (the library's
/// `Error::Overflow`, checked in its output pass: no further pass here).
fn run(py: Python<'_>, env: &Envelope, z: &Bound<'_, PyAny>) -> PyResult<Filtered> {
    let data = crate::array::floats(z, "z")?.into_vec();
    let env = env.clone();
    let out = crate::array::compute(py, data.len(), move || env.apply_vec(data))?
        .map_err(EnvelopeError)?;
    Ok(out)
}

fn envelope(spec: &EnvelopeSpec, dx: f64) -> PyResult<Envelope> {
    spec.resolve(dx).map_err(|e| EnvelopeError(e).into())
}

fn cam_source(name: &str) -> PyResult<CamSource> {
    name.parse().map_err(|e| EnvelopeError(e).into())
}

/// Sets the spec's options from Python keyword arguments; `keys` are the
/// ones `function` accepts (a subset of the spec's option names).
pub(crate) fn set_options(
    spec: &mut EnvelopeSpec,
    kwargs: Option<&Bound<'_, PyDict>>,
    function: &str,
    keys: &[&str],
) -> PyResult<()> {
    let Some(kw) = kwargs else {
        return Ok(());
    };
    for (k, v) in kw.iter() {
        let key: String = k.extract()?;
        if !keys.contains(&key.as_str()) {
            return Err(PyTypeError::new_err(format!(
                "{function}() got an unexpected keyword argument '{key}' (tyre options: {})",
                keys.join(", ")
            )));
        }
        if key == "tir" {
            let path: std::path::PathBuf = v.extract()?;
            let tir = envsim::formats::read_tir(&path).map_err(crate::error::FormatsError)?;
            envsim::setup::envelope_with_tir(spec, &tir).map_err(crate::ring::SetupError)?;
            continue;
        }
        if key == "contact_length" {
            spec.cam = Some(cam_source(&v.extract::<String>()?)?);
            continue;
        }
        let value = Some(
            v.extract::<f64>()
                .map_err(|_| bad_input(format!("{key} must be a number")))?,
        );
        match key.as_str() {
            "radius" => spec.radius = value,
            "a_e" => spec.a_e = value,
            "b_e" => spec.b_e = value,
            "c_e" => spec.c_e = value,
            "l_s" => spec.l_s = value,
            "load" => spec.load = value,
            _ => spec.zeta = value,
        }
    }
    Ok(())
}

const TYRE_KEYS: [&str; 9] = [
    "tir",
    "radius",
    "a_e",
    "b_e",
    "c_e",
    "l_s",
    "load",
    "contact_length",
    "zeta",
];

/// Effective road through an envelope model.
///
/// ``model``: ``"scp"`` (w = z), ``"rwf"`` (rigid wheel, keyword ``radius``,
/// default R0 = 0.3135 m) or ``"dec"`` (tandem elliptical cam; keywords
/// ``contact_length`` = ``"tno"`` (MF-Swift, default) or ``"paper"``,
/// ``load`` in N (4000 / 2500), ``zeta`` (paper, 0.7), and overrides ``a_e``,
/// ``b_e``, ``c_e``, ``l_s``); ``tir`` = a tyre property file (.tir) for the
/// tyre's R0, cam and contact length. ``z``: heights (m) every ``dx`` m.
/// Returns ``(w, beta)``: effective height (m) and slope dw/dx (-).
/// Raises ``EnvsimError`` for NaN/inf, fewer than 2 samples, bad parameters.
#[pyfunction]
#[pyo3(signature = (z, *, dx, model="dec", **tyre))]
fn filter<'py>(
    py: Python<'py>,
    z: &Bound<'py, PyAny>,
    dx: f64,
    model: &str,
    tyre: Option<&Bound<'py, PyDict>>,
) -> PyResult<(F64Array<'py>, F64Array<'py>)> {
    let env = envelope_from_kwargs(dx, model, tyre)?;
    let out = run(py, &env, z)?;
    Ok((out.w.into_pyarray(py), out.beta.into_pyarray(py)))
}

/// The envelope of `filter`'s `dx`, `model` and tyre keywords.
pub(crate) fn envelope_from_kwargs(
    dx: f64,
    model: &str,
    tyre: Option<&Bound<'_, PyDict>>,
) -> PyResult<Envelope> {
    let mut spec = EnvelopeSpec::new(model.parse::<ModelKind>().map_err(EnvelopeError)?);
    if spec.model == ModelKind::Dec3d {
        return Err(bad_input(
            "model='dec3d' runs on a grid road: use filter_3d(road, ...)",
        ));
    }
    set_options(&mut spec, tyre, "filter", &TYRE_KEYS)?;
    envelope(&spec, dx)
}

/// Rigid wheel follower: ``w[i] = max over |j dx| <= R of z[i+j] +
/// sqrt(R^2 - (j dx)^2) - R`` (samples beyond the ends do not exist).
/// Equals ``scipy.ndimage.grey_dilation(z, structure=s, footprint=ones,
/// mode="constant", cval=-inf) - R`` with ``s = sqrt(R^2 - x_j^2)``.
#[pyfunction]
#[pyo3(signature = (z, *, dx, radius=R0))]
fn rigid_wheel<'py>(
    py: Python<'py>,
    z: &Bound<'py, PyAny>,
    dx: f64,
    radius: f64,
) -> PyResult<F64Array<'py>> {
    let spec = EnvelopeSpec {
        radius: Some(radius),
        ..EnvelopeSpec::new(ModelKind::Rwf)
    };
    let env = envelope(&spec, dx)?;
    Ok(run(py, &env, z)?.w.into_pyarray(py))
}

/// Tandem elliptical cam (Schmeitz): ``(w, beta)``. Defaults: the TNO
/// 205/60 R15 cam at 4000 N (a_e = 0.4588, b_e = 0.2994, c_e = 1.5257,
/// l_s = 0.1097 m).
#[pyfunction]
#[pyo3(signature = (z, *, dx, a_e=CamParams::default().a_e, b_e=CamParams::default().b_e, c_e=CamParams::default().c_e, l_s=None))]
fn tandem_cam<'py>(
    py: Python<'py>,
    z: &Bound<'py, PyAny>,
    dx: f64,
    a_e: f64,
    b_e: f64,
    c_e: f64,
    l_s: Option<f64>,
) -> PyResult<(F64Array<'py>, F64Array<'py>)> {
    let spec = EnvelopeSpec {
        a_e: Some(a_e),
        b_e: Some(b_e),
        c_e: Some(c_e),
        l_s,
        ..EnvelopeSpec::new(ModelKind::Dec)
    };
    let env = envelope(&spec, dx)?;
    let out = run(py, &env, z)?;
    Ok((out.w.into_pyarray(py), out.beta.into_pyarray(py)))
}

/// The DEC cam parameters as a dict ``{"a_e", "b_e", "c_e", "l_s"}`` (m):
/// ``contact_length="tno"`` (MF-Swift, ``load`` default 4000 N) or
/// ``"paper"`` (the seed's eqs. 8, 9, 13; ``load`` 2500 N, ``zeta`` 0.7).
#[pyfunction]
#[pyo3(signature = (*, contact_length="tno", load=None, zeta=None))]
fn cam_params<'py>(
    py: Python<'py>,
    contact_length: &str,
    load: Option<f64>,
    zeta: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = EnvelopeSpec {
        cam: Some(cam_source(contact_length)?),
        load,
        zeta,
        ..EnvelopeSpec::default()
    };
    let cam = spec.cam().map_err(EnvelopeError)?;
    let d = PyDict::new(py);
    d.set_item("a_e", cam.a_e)?;
    d.set_item("b_e", cam.b_e)?;
    d.set_item("c_e", cam.c_e)?;
    d.set_item("l_s", cam.l_s)?;
    Ok(d)
}

/// Adds this area's functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(filter, m)?)?;
    m.add_function(wrap_pyfunction!(rigid_wheel, m)?)?;
    m.add_function(wrap_pyfunction!(tandem_cam, m)?)?;
    m.add_function(wrap_pyfunction!(cam_params, m)?)?;
    m.add("R0", R0)?;
    Ok(())
}
