//! Array input and long computations at the Python boundary, shared by every
//! binding.
//!
//! * An array argument accepts what `numpy.asarray(x, dtype=float64)` does
//!   ([`floats`], the one conversion every binding uses): float64 arrays
//!   (strided too), arrays of another real dtype (float32, ints, bool),
//!   lists and tuples of numbers, anything numpy converts; a 0-d or N-D
//!   value is an `EnvsimError` naming the argument and its shape. The data
//!   is copied once: a float64 array is read in place until it is copied
//!   into Rust-owned memory, other dtypes and sequences are converted
//!   straight into that copy (only objects numpy alone understands are
//!   converted by numpy first).
//! * Input arrays are **copied** into Rust-owned memory before the GIL is
//!   released ([`owned`], [`Floats::into_vec`]): another Python thread that
//!   writes or resizes the array during the call cannot change the result or
//!   free memory under it.
//!   The copy costs well under 1 ns per sample (a memcpy), against the tens of
//!   ns per sample of the filters (measured in `docs/reliability.md`).
//!   A binding that streams ([`Chunked::for_each`], `welch`) copies one chunk
//!   at a time, with the GIL held, into a reused buffer: a chunk already copied
//!   cannot change, later ones are read as they are when their turn comes.
//! * A long computation runs on a worker thread while the calling thread waits
//!   with the GIL released and checks for signals every 50 ms ([`compute`]):
//!   Ctrl-C raises `KeyboardInterrupt` within about 0.1 s (the worker's result
//!   is then dropped when it ends). A panic in the worker, should one exist,
//!   becomes an `EnvsimError`, never a `PanicException`.
//! * Results are checked for values that overflowed ([`finite`]): finite input
//!   never comes back as inf/NaN silently.

use std::panic::AssertUnwindSafe;
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

use std::borrow::Cow;

use numpy::ndarray::ArrayD;
use numpy::{
    PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArray1, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

use crate::error::bad_input;

/// Below this many samples a call runs inline (it ends within milliseconds).
const INLINE: usize = 1 << 15;

/// A Rust-owned copy of a 1-D float64 array (contiguous or strided).
pub(crate) fn owned(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().iter().copied().collect(),
    }
}

/// A 1-D float64 argument, as [`floats`] made it: a float64 array read in
/// place, or the one converted copy.
pub(crate) enum Floats<'py> {
    /// A float64 array (contiguous or strided), not yet copied.
    View(PyReadonlyArray1<'py, f64>),
    /// Converted from another dtype or a sequence (the one copy).
    Owned(Vec<f64>),
}

impl Floats<'_> {
    /// The number of values.
    pub(crate) fn len(&self) -> usize {
        match self {
            Floats::View(a) => a.len(),
            Floats::Owned(v) => v.len(),
        }
    }

    /// The values as a slice: borrowed where they are contiguous, else
    /// gathered (a strided view).
    pub(crate) fn as_slice(&self) -> Cow<'_, [f64]> {
        match self {
            Floats::View(a) => match a.as_slice() {
                Ok(s) => Cow::Borrowed(s),
                Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
            },
            Floats::Owned(v) => Cow::Borrowed(v),
        }
    }

    /// The values as a Rust-owned vector (a view is copied, a conversion moved).
    pub(crate) fn into_vec(self) -> Vec<f64> {
        match self {
            Floats::View(a) => owned(&a),
            Floats::Owned(v) => v,
        }
    }
}

impl<'py> Floats<'py> {
    /// The values to be read chunk by chunk ([`Chunked::for_each`]), the
    /// array's borrow released: rust-numpy keys a borrow by the data
    /// address, so a borrow held while the GIL is released (and another
    /// thread resizes the array) could not be released afterwards.
    pub(crate) fn chunked(self) -> Chunked<'py> {
        match self {
            Floats::View(a) => Chunked {
                n: a.len(),
                array: Some((*a).clone()),
                owned: Vec::new(),
            },
            Floats::Owned(v) => Chunked {
                n: v.len(),
                array: None,
                owned: v,
            },
        }
    }
}

/// A 1-D float64 argument read a chunk at a time (see [`Floats::chunked`]).
pub(crate) struct Chunked<'py> {
    n: usize,
    /// A float64 array, not borrowed between chunks.
    array: Option<Bound<'py, PyArray1<f64>>>,
    /// Or the converted copy.
    owned: Vec<f64>,
}

impl Chunked<'_> {
    /// Feeds the values to `f` in order, `chunk` (`>= 1`) at a time, `f`
    /// running with the GIL released and signals (Ctrl-C) checked between
    /// chunks. A float64 array is copied chunk by chunk into one reused
    /// buffer with the GIL held (the boundary's one copy, `chunk` values
    /// long), through a read-only borrow taken again for every chunk and
    /// dropped before the GIL is released: the array's data pointer and
    /// length are read afresh each time, so another thread that writes or
    /// resizes the array between chunks never has its memory read without
    /// the GIL (nor through a stale pointer), and a resize is refused naming
    /// `name`. A converted copy is already Rust-owned and is read in place.
    /// Stops at the first error of `f`.
    pub(crate) fn for_each<E: Send>(
        &self,
        py: Python<'_>,
        name: &str,
        chunk: usize,
        mut f: impl FnMut(&[f64]) -> Result<(), E> + Send,
    ) -> PyResult<Result<(), E>> {
        let n = self.n;
        let chunk = chunk.clamp(1, n.max(1));
        let mut buf = Vec::with_capacity(if self.array.is_some() { chunk } else { 0 });
        for lo in (0..n).step_by(chunk) {
            let hi = n.min(lo + chunk);
            let part: &[f64] = match &self.array {
                None => &self.owned[lo..hi],
                Some(arr) => {
                    let a = arr.try_readonly()?;
                    if a.len() != n {
                        return Err(bad_input(format!(
                            "{name} was resized by another thread during the call \
                             ({n} values, then {})",
                            a.len()
                        )));
                    }
                    buf.clear();
                    match a.as_slice() {
                        Ok(s) => buf.extend_from_slice(&s[lo..hi]),
                        Err(_) => buf.extend(
                            a.as_array()
                                .slice(numpy::ndarray::s![lo..hi])
                                .iter()
                                .copied(),
                        ),
                    }
                    &buf
                }
            };
            if let Err(e) = py.detach(|| f(part)) {
                return Ok(Err(e));
            }
            py.check_signals()?;
        }
        Ok(Ok(()))
    }
}

/// The shape of a refused array argument, for its message.
fn wrong_ndim(name: &str, want: usize, shape: &[usize]) -> PyErr {
    let got = match shape.len() {
        0 => "a 0-d array (a scalar)".to_string(),
        n => format!("a {n}-D array of shape {shape:?}"),
    };
    bad_input(format!(
        "{name} must be a {want}-D array of numbers, got {got}"
    ))
}

/// Reads a numpy array of a real dtype other than float64 into `f64`s
/// (the values `astype(float64)` gives), `None` for other dtypes.
fn cast_array(a: &Bound<'_, PyAny>) -> Option<Vec<f64>> {
    macro_rules! try_dtype {
        ($($t:ty),*) => {$(
            if let Ok(x) = a.cast::<PyArrayDyn<$t>>() {
                return x.try_readonly().ok().map(|r| r.as_array().iter().map(|&v| v as f64).collect());
            }
        )*};
    }
    try_dtype!(f32, i64, i32, i16, i8, u64, u32, u16, u8);
    if let Ok(x) = a.cast::<PyArrayDyn<bool>>() {
        return x.try_readonly().ok().map(|r| {
            r.as_array()
                .iter()
                .map(|&v| f64::from(u8::from(v)))
                .collect()
        });
    }
    None
}

/// `numpy.asarray(obj, dtype=float64)` of a 1-D argument `name` (see the
/// module's notes: one copy, a 0-d or N-D value refused naming `name`).
pub(crate) fn floats<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Floats<'py>> {
    if let Ok(a) = obj.cast::<PyUntypedArray>() {
        if a.ndim() != 1 {
            return Err(wrong_ndim(name, 1, a.shape()));
        }
        if let Ok(f) = obj.cast::<PyArray1<f64>>() {
            if let Ok(r) = f.try_readonly() {
                return Ok(Floats::View(r));
            }
        } else if let Some(v) = cast_array(obj) {
            return Ok(Floats::Owned(v));
        }
    } else if (obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>())
        && let Ok(v) = obj.extract::<Vec<f64>>()
    {
        return Ok(Floats::Owned(v));
    }
    // Anything else (nested sequences, strings of numbers, objects with
    // __array__, ...): numpy's own conversion, then the shape check.
    let arr = asarray(obj, name)?;
    let a = arr.cast::<PyUntypedArray>()?;
    if a.ndim() != 1 {
        return Err(wrong_ndim(name, 1, a.shape()));
    }
    Ok(Floats::View(arr.cast::<PyArray1<f64>>()?.try_readonly()?))
}

/// `numpy.asarray(obj, dtype=float64)`; numpy's refusal is an `EnvsimError`
/// naming the argument.
fn asarray<'py>(obj: &Bound<'py, PyAny>, name: &str) -> PyResult<Bound<'py, PyAny>> {
    let py = obj.py();
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    py.import("numpy")?
        .getattr("asarray")?
        .call((obj,), Some(&kwargs))
        .map_err(|e| bad_input(format!("{name} must be an array of numbers: {e}")))
}

/// `numpy.asarray(obj, dtype=float64)` of a 2-D argument `name`: the values
/// in row-major order (one copy) and the shape; any other dimension count
/// is refused naming `name`.
pub(crate) fn floats2(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<f64>, [usize; 2])> {
    let arr = match obj.cast::<PyUntypedArray>() {
        Ok(_) => obj.clone(),
        Err(_) => asarray(obj, name)?,
    };
    let a = arr.cast::<PyUntypedArray>()?;
    if a.ndim() != 2 {
        return Err(wrong_ndim(name, 2, a.shape()));
    }
    let shape = [a.shape()[0], a.shape()[1]];
    if let Ok(f) = arr.cast::<PyArrayDyn<f64>>() {
        return Ok((
            f.try_readonly()?.as_array().iter().copied().collect(),
            shape,
        ));
    }
    if let Some(v) = cast_array(&arr) {
        return Ok((v, shape));
    }
    let conv = asarray(&arr, name)?;
    let f = conv.cast::<PyArrayDyn<f64>>()?;
    Ok((
        f.try_readonly()?.as_array().iter().copied().collect(),
        shape,
    ))
}

/// `numpy.asarray(obj, dtype=float64)` of an N-D argument `name` (at least
/// one dimension; a 0-d value is refused naming `name`): a Rust-owned copy
/// in C order, whatever the input's dtype, strides or kind.
pub(crate) fn floats_nd(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<ArrayD<f64>> {
    let arr = match obj.cast::<PyUntypedArray>() {
        Ok(_) => obj.clone(),
        Err(_) => asarray(obj, name)?,
    };
    let shape = arr.cast::<PyUntypedArray>()?.shape().to_vec();
    if shape.is_empty() {
        return Err(bad_input(format!(
            "{name} must be an array of numbers of at least one dimension, got a 0-d array (a scalar)"
        )));
    }
    let values = if let Ok(f) = arr.cast::<PyArrayDyn<f64>>() {
        f.try_readonly()?.as_array().iter().copied().collect()
    } else if let Some(v) = cast_array(&arr) {
        v
    } else {
        let conv = asarray(&arr, name)?;
        let f = conv.cast::<PyArrayDyn<f64>>()?;
        f.try_readonly()?.as_array().iter().copied().collect()
    };
    ArrayD::from_shape_vec(shape, values).map_err(|e| bad_input(e.to_string()))
}

/// Runs `f` with the GIL released; for `size` samples or more on a worker
/// thread, checking for Ctrl-C (and other signals) every 50 ms.
pub(crate) fn compute<T: Send + 'static>(
    py: Python<'_>,
    size: usize,
    f: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    if size < INLINE {
        return Ok(py.detach(f));
    }
    let slot: Arc<(Mutex<Option<Option<T>>>, Condvar)> = Arc::default();
    let worker = Arc::clone(&slot);
    std::thread::Builder::new()
        .name("envsim-compute".into())
        .spawn(move || {
            // `None` inside: the computation panicked.
            let r = std::panic::catch_unwind(AssertUnwindSafe(f)).ok();
            let (m, cv) = &*worker;
            *m.lock().unwrap_or_else(|e| e.into_inner()) = Some(r);
            cv.notify_all();
        })
        .map_err(|e| bad_input(format!("cannot start a computation thread: {e}")))?;
    loop {
        let done = py.detach(|| {
            let (m, cv) = &*slot;
            let g = m.lock().unwrap_or_else(|e| e.into_inner());
            let (mut g, _) = cv
                .wait_timeout_while(g, Duration::from_millis(50), |v| v.is_none())
                .unwrap_or_else(|e| e.into_inner());
            g.take()
        });
        match done {
            Some(Some(v)) => return Ok(v),
            Some(None) => return Err(bad_input("internal error: the computation failed")),
            None => py.check_signals()?,
        }
    }
}

/// Refuses a result with a non-finite value: the computation overflowed
/// (finite input too large in magnitude, e.g. near ±1e308).
pub(crate) fn finite(what: &str, values: &[f64]) -> PyResult<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(bad_input(format!(
            "{what}[{i}] overflowed to {}: the input is too large in magnitude for \
             this computation (scale it down, e.g. to m)",
            values[i]
        ))),
    }
}
