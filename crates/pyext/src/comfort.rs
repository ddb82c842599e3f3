//! Python bindings of `envsim::comfort`: `weighting_response`, `weighting_sos`,
//! `weight` (N-D, `axis=`) and `comfort`. Glue only.

use envsim::comfort::{self as cf, Field, Filter, Weighting};
use numpy::ndarray::{ArrayD, Axis};
use numpy::{Complex64, IntoPyArray, PyArray1, PyArray2, PyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict};

use crate::array::{compute, floats, floats_nd};
use crate::error::bad_input;
use std::panic::AssertUnwindSafe;

/// Samples per step of `comfort` (half a MiB: the step stays in L2).
const STEP: usize = 1 << 16;

/// An error of the comfort metrics, raised as `EnvsimError`.
fn err(e: cf::Error) -> PyErr {
    crate::error::EnvsimError::new_err(e.to_string())
}

fn parse(name: &str) -> PyResult<Weighting> {
    Weighting::from_name(name).map_err(err)
}

/// The complex analog response ``H(j2πf)`` of an ISO 8041-1 weighting
/// (``"Wk"``, ``"Wd"``, ``"Wf"``, ``"Wc"``, ``"We"``, ``"Wj"``, ``"Wb"``, ``"Wm"``,
/// case-insensitive) at ``f`` Hz: a complex for a number, a complex array for
/// an array (what ``scipy.signal.freqs`` gives for the analog definition).
#[pyfunction]
fn weighting_response<'py>(
    py: Python<'py>,
    name: &str,
    f: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let w = parse(name)?;
    if let Ok(v) = f.extract::<f64>() {
        let h = cf::weighting_response(w.name(), v).map_err(err)?;
        return Ok(PyComplex::from_doubles(py, h.re, h.im).into_any());
    }
    let fa = floats(f, "f")?;
    let out: PyResult<Vec<Complex64>> = fa
        .as_slice()
        .iter()
        .map(|&v| {
            cf::weighting_response(w.name(), v)
                .map(|h| Complex64::new(h.re, h.im))
                .map_err(err)
        })
        .collect();
    Ok(PyArray1::from_vec(py, out?).into_any())
}

/// The second-order sections of the weighting's digital realisation at
/// ``fs`` Hz, scipy's layout: an ``(n, 6)`` array of ``[b0, b1, b2, 1, a1, a2]``
/// rows, so ``scipy.signal.sosfilt(weighting_sos(name, fs), x)`` equals
/// ``weight(x, fs, name)``.
#[pyfunction]
fn weighting_sos<'py>(py: Python<'py>, name: &str, fs: f64) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let f = Filter::new(parse(name)?, fs).map_err(err)?;
    let rows: Vec<Vec<f64>> = f.sos().iter().map(|r| r.to_vec()).collect();
    PyArray2::from_vec2(py, &rows).map_err(|e| bad_input(e.to_string()))
}

/// ``x`` frequency-weighted along ``axis`` (each lane filtered from rest),
/// the digital realisation within 0.5 % and 1° of the ISO 8041-1 analog
/// definition from the band's lowest one-third octave to ``fs/10``.
#[pyfunction]
#[pyo3(signature = (x, fs, weighting = "Wk", axis = -1), text_signature = "(x, fs, weighting='Wk', axis=-1)")]
fn weight<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    weighting: &str,
    axis: isize,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let w = parse(weighting)?;
    let filter = Filter::new(w, fs).map_err(err)?;
    let a: ArrayD<f64> = floats_nd(x, "x")?;
    let nd = a.ndim() as isize;
    if axis < -nd || axis >= nd {
        return Err(bad_input(format!(
            "axis {axis} is out of bounds for an array of {nd} dimensions"
        )));
    }
    let ax = Axis(axis.rem_euclid(nd) as usize);
    // A non-finite sample is named by its index tuple (C order).
    if let Some(flat) = a.iter().position(|v| !v.is_finite()) {
        let mut idx = vec![0usize; a.ndim()];
        let mut rest = flat;
        for (d, n) in a.shape().iter().enumerate().rev() {
            idx[d] = rest % n;
            rest /= n;
        }
        let value = a.iter().nth(flat).copied().unwrap_or(f64::NAN);
        return Err(bad_input(format!("x{idx:?} is not finite ({value:?})")));
    }
    let size = a.len();
    let out = compute(py, size, move || {
        let mut a = a;
        for mut lane in a.lanes_mut(ax) {
            let mut f = filter.clone();
            // (the pipeline: the same numbers as `step` sample by sample)
            if let Some(s) = lane.as_slice_mut() {
                f.apply_in_place(s);
            } else {
                let mut v = lane.to_vec();
                f.apply_in_place(&mut v);
                lane.iter_mut().zip(v).for_each(|(o, y)| *o = y);
            }
        }
        a
    })?;
    // The library's output rule: no inf or NaN leaves.
    for &v in out.iter() {
        cf::finite_output("the weighted signal", v).map_err(err)?;
    }
    Ok(out.into_pyarray(py))
}

/// ISO 2631-1 metrics of the 1-D acceleration ``x`` (m/s²) sampled at ``fs``
/// Hz: a dict with the keys of ``envsim comfort --json`` (``a_w``, ``vdv``,
/// ``mtvv_linear``, ``mtvv_exponential``, ``crest_factor``, ``mtvv_ratio``,
/// ``vdv_ratio``, ``comfort``, ``msdv``, ``duration``, ``fs``, ``weighting``,
/// ``tau``, ``axis_factor``, ``a8``, ``exposure``; ``axis`` is ``"z"``);
/// ratios of a zero record are ``None``.
#[pyfunction]
#[pyo3(signature = (x, fs, weighting = "Wk", tau = 1.0))]
fn comfort<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    weighting: &str,
    tau: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let w = parse(weighting)?;
    // Its numpy borrow released before the GIL is (see `Floats::chunked`).
    let x = floats(x, "x")?.chunked();
    let mut c = cf::Comfort::new(w, fs, tau).map_err(err)?;
    // The stream in steps: each copied (GIL held) into a buffer that stays in
    // cache, then weighted with the GIL released; signals are checked between
    // steps. No copy of the whole array (its page faults cost as much as the
    // weighting); another thread writing the array cannot reach a step, and
    // one resizing it between steps is refused (`Chunked::for_each`).
    x.for_each(py, "x", STEP, |part| {
        match std::panic::catch_unwind(AssertUnwindSafe(|| c.push(part))) {
            Ok(r) => r.map_err(err),
            Err(_) => Err(bad_input("internal error: the computation failed")),
        }
    })??;
    let r = c.finish().map_err(err)?;
    let d = PyDict::new(py);
    for (k, v) in r.fields() {
        match v {
            Field::Number(x) => d.set_item(k, x)?,
            Field::Text(s) => d.set_item(k, s)?,
            Field::Missing => d.set_item(k, py.None())?,
        }
    }
    d.set_item("axis", "z")?;
    Ok(d)
}

/// Registers the functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(weighting_response, m)?)?;
    m.add_function(wrap_pyfunction!(weighting_sos, m)?)?;
    m.add_function(wrap_pyfunction!(weight, m)?)?;
    m.add_function(wrap_pyfunction!(comfort, m)?)?;
    Ok(())
}
