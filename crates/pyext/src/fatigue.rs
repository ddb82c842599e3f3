//! Python bindings of `envsim::fatigue`: `rainflow`, `damage`,
//! `damage_equivalent_load`, `level_crossings`, and the chunk step of `envsim.dask.rainflow`.
//! Glue only: keyword names in, library calls with the GIL released.

use envsim::fatigue::{
    Carry, ChunkPoints, ChunkStack, chunk_carry, chunk_points, chunk_stack, merge_chunks,
};
use envsim::fatigue::{
    Classes, Counter, CounterState, Cycle, DamageModel, DelSum, Error, Knee, LevelCrossings,
    MeanCorrection, Method, Options, ResidueMethod, SignalDamage, SnCurve, TurningPoints,
    signal_damage, signal_damage_checked,
};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::array::Floats;
use crate::error::{EnvsimError, bad_input};
use crate::spectral::slice;

/// A library error in the binding's keyword names (`del_m` for the
/// library's `m` in `damage`, `x[i]` for sample `i`).
fn py_err(e: Error, del_kw: bool) -> PyErr {
    let kw = |n: &str| -> String {
        match n {
            "class_count" => "classes[0] (count)".into(),
            "class_width" => "classes[1] (width)".into(),
            "class_offset" => "classes[2] (offset)".into(),
            "m" if del_kw => "del_m".into(),
            "n_ref" if del_kw => "del_n".into(),
            other => other.into(),
        }
    };
    let msg = match &e {
        Error::NotFinite { index, value } => format!("x[{index}] is not finite ({value:?})"),
        Error::OutsideClasses {
            index,
            value,
            lower,
            upper,
        } => format!("x[{index}] = {value:?} is outside the classes [{lower:?}, {upper:?})"),
        Error::Parameter {
            name,
            value,
            expected,
        } => format!("{} must be {expected}, got {value:?}", kw(name)),
        Error::RepeatedWithAstm => "residue=\"repeated\" goes with method=\"four-point\" \
             (ASTM E1049-85 counts its residue as half cycles)"
            .into(),
        Error::MissingSu { correction } => {
            format!("mean_correction=\"{correction}\" needs su= (the ultimate strength)")
        }
        Error::UnusedSu => "su= is used only by mean_correction=\"goodman\" or \"gerber\"".into(),
        other => other.to_string(),
    };
    EnvsimError::new_err(msg)
}

type ClassArg = Option<(usize, f64, f64)>;

fn options(hysteresis: f64, classes: ClassArg, residue: &str, method: &str) -> PyResult<Options> {
    let e = |e| py_err(e, false);
    let o = Options {
        hysteresis,
        classes: match classes {
            None => None,
            Some((n, w, off)) => Some(Classes::new(n, w, off).map_err(e)?),
        },
        residue: residue.parse::<ResidueMethod>().map_err(e)?,
        method: method.parse::<Method>().map_err(e)?,
    };
    o.validate().map_err(e)?;
    Ok(o)
}

/// The cycles of `x`, one pass (the chunk-parallel `rainflow_par` gives the
/// same cycles but is slower on few cores: docs/fatigue.md, "The parallel
/// stack").
fn count(py: Python<'_>, x: &Bound<'_, PyAny>, o: Options) -> PyResult<Vec<Cycle>> {
    let xs = slice(x, "x")?;
    let n = xs.len();
    crate::array::compute(py, n, move || envsim::fatigue::rainflow(&xs, &o))?
        .map_err(|e| py_err(e, false))
}

/// Samples read between two checks for Ctrl-C when the GIL is held.
const CHECK_EVERY: usize = 1 << 20;

/// The damage sums of `x` in one streaming pass, no cycle list. On classes
/// a contiguous float64 array is read in place with the GIL held (no other
/// Python thread can change it meanwhile), checking for signals every
/// [`CHECK_EVERY`] samples: the class path reads each sample about once, so
/// the copy the GIL's release needs would cost more than the count
/// (docs/fatigue.md, "The class path"). Otherwise the array is copied and
/// counted with the GIL released.
fn summed(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    o: Options,
    model: Option<DamageModel>,
    del: Option<DelSum>,
) -> PyResult<Result<SignalDamage, Error>> {
    let f = crate::array::floats(x, "x")?;
    if o.classes.is_some()
        && let Floats::View(a) = &f
        && let Ok(xs) = a.as_slice()
    {
        let mut interrupt = None;
        let mut check = || match py.check_signals() {
            Ok(()) => true,
            Err(e) => {
                interrupt = Some(e);
                false
            }
        };
        let r = signal_damage_checked(xs, &o, model.as_ref(), del, CHECK_EVERY, &mut check);
        return match (r, interrupt) {
            (Ok(Some(v)), _) => Ok(Ok(v)),
            (Err(e), _) => Ok(Err(e)),
            (Ok(None), Some(i)) => Err(i),
            (Ok(None), None) => Err(bad_input("internal error: the count stopped")),
        };
    }
    let xs = f.into_vec();
    crate::array::compute(py, xs.len(), move || {
        signal_damage(&xs, &o, model.as_ref(), del)
    })
}

/// The cycles as a numpy structured array `range, mean, count` (float64),
/// `start, end` (int64).
fn structured<'py>(py: Python<'py>, cycles: &[Cycle]) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let dtype = vec![
        ("range", "f8"),
        ("mean", "f8"),
        ("count", "f8"),
        ("start", "i8"),
        ("end", "i8"),
    ];
    let kw = PyDict::new(py);
    kw.set_item("dtype", dtype)?;
    let out = np.call_method("empty", (cycles.len(),), Some(&kw))?;
    let f = |g: fn(&Cycle) -> f64| cycles.iter().map(g).collect::<Vec<f64>>();
    out.set_item("range", f(Cycle::range).into_pyarray(py))?;
    out.set_item("mean", f(Cycle::mean).into_pyarray(py))?;
    out.set_item("count", f(|c| c.count).into_pyarray(py))?;
    let idx = |g: fn(&Cycle) -> u64| cycles.iter().map(|c| g(c) as i64).collect::<Vec<i64>>();
    out.set_item("start", idx(|c| c.start).into_pyarray(py))?;
    out.set_item("end", idx(|c| c.end).into_pyarray(py))?;
    Ok(out)
}

/// Rainflow cycles of `x` (SPEC §12): turning points with the hysteresis
/// gate (a reversal counts once the signal moved back by more than
/// `hysteresis`) on `classes=(count, width, offset)` if given (classed first,
/// then gated), four-point counting (or `method="astm"`, ASTM E1049-85
/// §5.4.4), the residue `"none" | "half" | "repeated"`. Returns a structured
/// array with fields `range, mean, count` (1 or 0.5) and `start, end`
/// (0-based sample indices): closed cycles in the order they close, then the
/// residue's.
#[pyfunction]
#[pyo3(signature = (x, *, hysteresis=0.0, classes=None, residue="half", method="four-point"))]
fn rainflow<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    hysteresis: f64,
    classes: ClassArg,
    residue: &str,
    method: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let o = options(hysteresis, classes, residue, method)?;
    let c = count(py, x, o)?;
    structured(py, &c)
}

/// Palmgren–Miner damage of `x` on the Basquin curve `N = nd (S_a/sd)^-k`
/// (`knee`: "elementary", "original" or "haibach"), with an optional
/// mean-stress correction ("goodman" or "gerber" with `su`, or "swt"),
/// counted as :func:`rainflow` counts. Returns a dict: `damage`, `del` (the
/// damage-equivalent load for `del_m` and `del_n`, else None), `cycles` (the
/// total count) and the settings.
#[pyfunction]
#[pyo3(signature = (x, *, k, sd, nd, knee="elementary", mean_correction=None, su=None,
    hysteresis=0.0, classes=None, residue="half", method="four-point", del_m=None, del_n=None))]
#[allow(clippy::too_many_arguments)]
fn damage<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    k: f64,
    sd: f64,
    nd: f64,
    knee: &str,
    mean_correction: Option<&str>,
    su: Option<f64>,
    hysteresis: f64,
    classes: ClassArg,
    residue: &str,
    method: &str,
    del_m: Option<f64>,
    del_n: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let e = |e| py_err(e, true);
    let o = options(hysteresis, classes, residue, method)?;
    let model = DamageModel {
        curve: SnCurve::new(k, sd, nd, knee.parse::<Knee>().map_err(e)?).map_err(e)?,
        mean_correction: MeanCorrection::from_name(mean_correction, su).map_err(e)?,
    };
    let del = match (del_m, del_n) {
        (Some(m), Some(n)) => Some(DelSum::new(m, n).map_err(e)?),
        (None, None) => None,
        _ => return Err(bad_input("del_m and del_n go together")),
    };
    let r = summed(py, x, o, Some(model), del)?.map_err(e)?;
    let (d, del_value, total) = (r.damage, r.del, r.cycles);
    let out = PyDict::new(py);
    out.set_item("damage", d)?;
    out.set_item("del", del_value)?;
    out.set_item("cycles", total)?;
    out.set_item("k", k)?;
    out.set_item("sd", sd)?;
    out.set_item("nd", nd)?;
    out.set_item("knee", knee)?;
    out.set_item("mean_correction", mean_correction)?;
    out.set_item("su", su)?;
    out.set_item("hysteresis", hysteresis)?;
    out.set_item("classes", classes)?;
    out.set_item("residue", residue)?;
    out.set_item("method", method)?;
    out.set_item("del_m", del_m)?;
    out.set_item("del_n", del_n)?;
    Ok(out)
}

/// Damage-equivalent load of `x`: the constant range that does, in `n_ref`
/// cycles on a curve of slope `m`, the damage of its rainflow cycles:
/// `(sum n_i range_i^m / n_ref)^(1/m)`.
#[pyfunction]
#[pyo3(signature = (x, *, m, n_ref, hysteresis=0.0, classes=None, residue="half", method="four-point"))]
#[allow(clippy::too_many_arguments)]
fn damage_equivalent_load(
    py: Python<'_>,
    x: &Bound<'_, PyAny>,
    m: f64,
    n_ref: f64,
    hysteresis: f64,
    classes: ClassArg,
    residue: &str,
    method: &str,
) -> PyResult<f64> {
    let o = options(hysteresis, classes, residue, method)?;
    let sum = DelSum::new(m, n_ref).map_err(|e| py_err(e, false))?;
    let r = summed(py, x, o, None, Some(sum))?.map_err(|e| py_err(e, false))?;
    // Always `Some`: a `DelSum` was given.
    Ok(r.del.unwrap_or(0.0))
}

/// Level crossings of `x` on `classes=(count, width, offset)`: the upward
/// crossings of each interior class boundary `offset + j*width`
/// (`j = 1 .. count-1`) by the turning points (with the `hysteresis` gate,
/// as :func:`rainflow` finds them; values classed first). Returns a
/// structured array with fields `level` (float64) and `count` (int64).
#[pyfunction]
#[pyo3(signature = (x, *, classes, hysteresis=0.0))]
fn level_crossings<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    classes: (usize, f64, f64),
    hysteresis: f64,
) -> PyResult<Bound<'py, PyAny>> {
    let o = options(hysteresis, Some(classes), "half", "four-point")?;
    let c = o
        .classes
        .ok_or_else(|| bad_input("classes=(count, width, offset) is required"))?;
    let xs = slice(x, "x")?;
    let lc = crate::array::compute(py, xs.len(), move || {
        let mut tp = TurningPoints::new(&o)?;
        let mut lc = LevelCrossings::new(&c);
        for &v in &xs {
            tp.push(v, &mut |p| lc.push(p))?;
        }
        tp.finish(&mut |p| lc.push(p));
        Ok(lc.counts())
    })?
    .map_err(|e: Error| py_err(e, false))?;
    let np = py.import("numpy")?;
    let kw = PyDict::new(py);
    kw.set_item("dtype", vec![("level", "f8"), ("count", "i8")])?;
    let out = np.call_method("empty", (lc.len(),), Some(&kw))?;
    let levels: Vec<f64> = lc.iter().map(|p| p.0).collect();
    let counts: Vec<i64> = lc.iter().map(|p| p.1 as i64).collect();
    out.set_item("level", levels.into_pyarray(py))?;
    out.set_item("count", counts.into_pyarray(py))?;
    Ok(out)
}

/// One chunk of a count carried from chunk to chunk (`envsim.dask.rainflow`):
/// goes on from `state` (None: the start), returns the cycles closed in this
/// chunk (with the residue's when `last`) and the state after it (None when
/// `last`). Indices count from the start of the whole signal.
#[pyfunction]
#[pyo3(signature = (x, *, state, last, hysteresis=0.0, classes=None, residue="half", method="four-point"))]
#[allow(clippy::too_many_arguments)]
fn _rainflow_chunk<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    state: Option<&str>,
    last: bool,
    hysteresis: f64,
    classes: ClassArg,
    residue: &str,
    method: &str,
) -> PyResult<(Bound<'py, PyAny>, Option<String>)> {
    let o = options(hysteresis, classes, residue, method)?;
    let mut counter = match state {
        None => Counter::new(&o).map_err(|e| py_err(e, false))?,
        Some(s) => {
            let st: CounterState = serde_json::from_str(s)
                .map_err(|e| bad_input(format!("state: not a rainflow state ({e})")))?;
            Counter::resume(&o, st).map_err(|e| py_err(e, false))?
        }
    };
    let xs = slice(x, "x")?;
    let (cycles, next) = crate::array::compute(py, xs.len(), move || {
        let mut out = Vec::new();
        counter.push_slice(&xs, &mut |c| out.push(c))?;
        if last {
            counter.finish(&mut |c| out.push(c));
            Ok((out, None))
        } else {
            Ok((out, Some(counter.state())))
        }
    })?
    .map_err(|e: Error| py_err(e, false))?;
    let next = match next {
        None => None,
        Some(s) => Some(serde_json::to_string(&s).map_err(|e| bad_input(e.to_string()))?),
    };
    Ok((structured(py, &cycles)?, next))
}

/// Stage 1 of the parallel `envsim.dask.rainflow` (`envsim::fatigue`'s
/// `chunked` module): the block's turning points by a fresh detector, its
/// first sample being sample `first` of the whole; a record (bytes).
#[pyfunction]
#[pyo3(signature = (x, *, first, hysteresis=0.0, classes=None, residue="half", method="four-point"))]
#[allow(clippy::too_many_arguments)]
fn _rainflow_points<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    first: u64,
    hysteresis: f64,
    classes: ClassArg,
    residue: &str,
    method: &str,
) -> PyResult<Bound<'py, PyBytes>> {
    let o = options(hysteresis, classes, residue, method)?;
    let xs = slice(x, "x")?;
    let b = crate::array::compute(py, xs.len(), move || {
        chunk_points(&xs, first, &o).map(|c| c.to_bytes())
    })?
    .map_err(|e| py_err(e, false))?;
    Ok(PyBytes::new(py, &b))
}

/// Stage 2 (the serial chain): the block `x` with its stage-1 record
/// `points`, after the blocks whose chain left `carry` (None: the first).
#[pyfunction]
#[pyo3(signature = (x, points, carry, *, hysteresis=0.0, classes=None, residue="half", method="four-point"))]
#[allow(clippy::too_many_arguments)]
fn _rainflow_carry<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    points: &[u8],
    carry: Option<&[u8]>,
    hysteresis: f64,
    classes: ClassArg,
    residue: &str,
    method: &str,
) -> PyResult<Bound<'py, PyBytes>> {
    let e = |e| py_err(e, false);
    let o = options(hysteresis, classes, residue, method)?;
    let fresh = ChunkPoints::from_bytes(points).map_err(e)?;
    let prev = match carry {
        None => Carry::start(),
        Some(b) => Carry::from_bytes(b).map_err(e)?,
    };
    // Read in place with the GIL held: the replay usually stops within a
    // few samples (where the two detectors meet), a copy would read all.
    let f = crate::array::floats(x, "x")?;
    let c = chunk_carry(&f.as_slice(), &fresh, &prev, &o).map_err(e)?;
    Ok(PyBytes::new(py, &c.to_bytes()))
}

/// Stage 3: the block's true points (its stage-1 and stage-2 records) on an
/// empty stack, with the records of the exact merge.
#[pyfunction]
#[pyo3(signature = (points, carry, *, hysteresis=0.0, classes=None, residue="half", method="four-point"))]
#[allow(clippy::too_many_arguments)]
fn _rainflow_stack<'py>(
    py: Python<'py>,
    points: Vec<u8>,
    carry: Vec<u8>,
    hysteresis: f64,
    classes: ClassArg,
    residue: &str,
    method: &str,
) -> PyResult<Bound<'py, PyBytes>> {
    let o = options(hysteresis, classes, residue, method)?;
    let b = crate::array::compute(py, points.len() / 16, move || {
        let fresh = ChunkPoints::from_bytes(&points)?;
        let carry = Carry::from_bytes(&carry)?;
        Ok(chunk_stack(fresh, &carry, &o).to_bytes())
    })?
    .map_err(|e| py_err(e, false))?;
    Ok(PyBytes::new(py, &b))
}

/// Stage 4, on the driver: the cycles of the whole from the blocks' stage-3
/// records in order and the last block's carry.
#[pyfunction]
#[pyo3(signature = (stacks, carry, *, hysteresis=0.0, classes=None, residue="half", method="four-point"))]
#[allow(clippy::too_many_arguments)]
fn _rainflow_merge<'py>(
    py: Python<'py>,
    stacks: Vec<Vec<u8>>,
    carry: Vec<u8>,
    hysteresis: f64,
    classes: ClassArg,
    residue: &str,
    method: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let o = options(hysteresis, classes, residue, method)?;
    let size = stacks.iter().map(Vec::len).sum::<usize>() / 16;
    let cycles = crate::array::compute(py, size, move || {
        let stacks = stacks
            .iter()
            .map(|b| ChunkStack::from_bytes(b))
            .collect::<Result<Vec<_>, Error>>()?;
        merge_chunks(&o, &stacks, &Carry::from_bytes(&carry)?)
    })?
    .map_err(|e| py_err(e, false))?;
    structured(py, &cycles)
}

/// Registers the fatigue functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rainflow, m)?)?;
    m.add_function(wrap_pyfunction!(damage, m)?)?;
    m.add_function(wrap_pyfunction!(damage_equivalent_load, m)?)?;
    m.add_function(wrap_pyfunction!(level_crossings, m)?)?;
    m.add_function(wrap_pyfunction!(_rainflow_chunk, m)?)?;
    m.add_function(wrap_pyfunction!(_rainflow_points, m)?)?;
    m.add_function(wrap_pyfunction!(_rainflow_carry, m)?)?;
    m.add_function(wrap_pyfunction!(_rainflow_stack, m)?)?;
    m.add_function(wrap_pyfunction!(_rainflow_merge, m)?)?;
    Ok(())
}
