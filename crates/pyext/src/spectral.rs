//! Python bindings of `envsim::spectral`: `welch`, `csd`, `coherence`,
//! `periodogram`, `frf_h1`, `band_rms`, `third_octave_bands`. Glue only.

use envsim::spectral::{
    self as sp, Average, Detrend, PeriodogramConfig, Scaling, Welch, WelchConfig, Window,
};
use numpy::{Complex64, IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyString, PyTuple};

use crate::error::{SpectralError, bad_input};

/// A Rust-owned copy of the 1-D array argument `name` (see `crate::array`).
pub(crate) fn slice(a: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    Ok(crate::array::floats(a, name)?.into_vec())
}

/// scipy's `window` argument: a name (`"hann"`), a `(name, parameter)` tuple
/// (`("tukey", 0.25)`, `("kaiser", 8.0)`, `("gaussian", 7.0)`) or an array of
/// coefficients (one per segment sample); `None` is `default`.
fn parse_window(w: Option<&Bound<'_, PyAny>>, default: Window) -> PyResult<Window> {
    let Some(w) = w.filter(|w| !w.is_none()) else {
        return Ok(default);
    };
    let spectral = |e| -> PyErr { SpectralError(e).into() };
    if let Ok(s) = w.cast::<PyString>() {
        return s.to_str()?.parse::<Window>().map_err(spectral);
    }
    if let Ok(t) = w.cast::<PyTuple>() {
        let name: String = t
            .get_item(0)
            .and_then(|n| n.extract())
            .map_err(|_| bad_input("a window tuple is (name, parameter), e.g. ('tukey', 0.25)"))?;
        return match t.len() {
            1 => name.parse::<Window>().map_err(spectral),
            2 => {
                let param: f64 = t.get_item(1)?.extract().map_err(|_| {
                    bad_input(format!("the parameter of window {name:?} must be a number"))
                })?;
                Window::with_param(&name, param).map_err(spectral)
            }
            n => Err(bad_input(format!(
                "a window tuple is (name, parameter); got {n} items"
            ))),
        };
    }
    Ok(Window::Custom(slice(w, "window").map_err(|e| {
        bad_input(format!(
            "window must be a name, a (name, parameter) tuple or an array ({e})"
        ))
    })?))
}

fn parse_average(a: &str) -> PyResult<Average> {
    a.parse::<Average>().map_err(|e| SpectralError(e).into())
}

fn parse_scaling(s: &str) -> PyResult<Scaling> {
    s.parse::<Scaling>().map_err(|e| SpectralError(e).into())
}

/// scipy's `detrend` argument: `"constant"`, `"linear"`, `"none"` or `False`.
fn parse_detrend(d: Option<&Bound<'_, PyAny>>) -> PyResult<Detrend> {
    let Some(d) = d else {
        return Ok(Detrend::Constant);
    };
    if d.is_instance_of::<PyBool>() {
        return if d.extract::<bool>()? {
            Err(bad_input(
                "detrend=True is ambiguous: use 'constant', 'linear' or False",
            ))
        } else {
            Ok(Detrend::None)
        };
    }
    let s: String = d
        .extract()
        .map_err(|_| bad_input("detrend must be 'constant', 'linear', 'none' or False"))?;
    s.parse::<Detrend>().map_err(|e| SpectralError(e).into())
}

#[allow(clippy::too_many_arguments)]
fn config(
    nperseg: Option<usize>,
    noverlap: Option<usize>,
    nfft: Option<usize>,
    window: Option<&Bound<'_, PyAny>>,
    detrend: Option<&Bound<'_, PyAny>>,
    scaling: &str,
    average: &str,
) -> PyResult<WelchConfig> {
    let window = parse_window(window, Window::Hann)?;
    // scipy: with an array window and no nperseg, nperseg is the window's length.
    let nperseg = match (&window, nperseg) {
        (_, Some(n)) => n,
        (Window::Custom(w), None) => w.len(),
        (_, None) => 256,
    };
    Ok(WelchConfig {
        nperseg,
        noverlap,
        nfft,
        window,
        detrend: parse_detrend(detrend)?,
        scaling: parse_scaling(scaling)?,
        average: parse_average(average)?,
    })
}

/// Samples per chunk streamed through the GIL boundary by [`welch`] (256 KiB
/// of float64: small enough to stay in the core's cache between the copy and
/// the segments' transforms). At most [`STREAM_SEGMENTS`] segment starts per
/// chunk, so that heavy overlap (many transforms per sample) still checks
/// for Ctrl-C every few milliseconds.
const STREAM_CHUNK: usize = 1 << 15;

/// Segment starts per chunk at most (see [`STREAM_CHUNK`]).
const STREAM_SEGMENTS: usize = 16;

type F64Array<'py> = Bound<'py, PyArray1<f64>>;

/// `(f, values)` of a real spectrum (the vectors are moved, not copied).
fn freq_values(py: Python<'_>, s: sp::Spectrum) -> (F64Array<'_>, F64Array<'_>) {
    (s.freq.into_pyarray(py), s.values.into_pyarray(py))
}

/// Complex values as a complex128 array.
fn complex_array<'py>(py: Python<'py>, v: &[sp::Complex64]) -> Bound<'py, PyArray1<Complex64>> {
    let v: Vec<Complex64> = v.iter().map(|c| Complex64::new(c.re, c.im)).collect();
    v.into_pyarray(py)
}

/// Welch power spectral density, as `scipy.signal.welch` (one-sided).
///
/// Returns `(f, pxx)`. scipy's arguments in scipy's order (`average`
/// keyword-only: scipy has `axis` before it, which `envsim.welch` adds).
/// `window`: a name, a `(name, parameter)` tuple or an array (`None`:
/// "hann"); `detrend` `None` is "constant"; `return_onesided=False` gives
/// the two-sided spectrum in `numpy.fft.fftfreq` order; `average`: "mean"
/// or "median" (bias-corrected as scipy). Unlike scipy, `nperseg` larger
/// than `len(x)` raises `EnvsimError` instead of shrinking with a warning.
#[pyfunction]
#[pyo3(
    signature = (x, fs=1.0, window=None, nperseg=None, noverlap=None, nfft=None, detrend=None, return_onesided=true, scaling="density", *, average="mean"),
    text_signature = "(x, fs=1.0, window='hann_periodic', nperseg=None, noverlap=None, nfft=None, detrend='constant', return_onesided=True, scaling='density', *, average='mean')"
)]
#[allow(clippy::too_many_arguments)]
fn welch<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    window: Option<&Bound<'py, PyAny>>,
    nperseg: Option<usize>,
    noverlap: Option<usize>,
    nfft: Option<usize>,
    detrend: Option<&Bound<'py, PyAny>>,
    return_onesided: bool,
    scaling: &str,
    average: &str,
) -> PyResult<(F64Array<'py>, F64Array<'py>)> {
    let cfg = config(nperseg, noverlap, nfft, window, detrend, scaling, average)?;
    // Converted (or its borrow released) before the GIL is released.
    let xs = crate::array::floats(x, "x")?.chunked();
    let w = py.detach(|| Welch::new(fs, &cfg)).map_err(SpectralError)?;
    // `Welch::psd` is this stream fed the whole slice: the same bits.
    let mut s = w.stream();
    let chunk = STREAM_CHUNK.min(STREAM_SEGMENTS * w.step());
    xs.for_each(py, "x", chunk, |part| s.extend(part))?
        .map_err(SpectralError)?;
    // The median sorts every bin's segments: a long call, interruptible.
    let work = if cfg.average == Average::Median {
        s.segments() * w.n_freqs()
    } else {
        0
    };
    let p = crate::array::compute(py, work, move || {
        let p = s.finish()?;
        Ok::<_, sp::Error>(if return_onesided {
            p
        } else {
            p.two_sided(w.nfft())
        })
    })?
    .map_err(SpectralError)?;
    Ok(freq_values(py, p))
}

/// Cross spectral density `Pxy = mean(conj(X) Y)`, as `scipy.signal.csd`.
///
/// Returns `(f, pxy)` with `pxy` complex128.
#[pyfunction]
#[pyo3(
    signature = (x, y, fs=1.0, window=None, nperseg=None, noverlap=None, nfft=None, detrend=None, return_onesided=true, scaling="density", *, average="mean"),
    text_signature = "(x, y, fs=1.0, window='hann_periodic', nperseg=None, noverlap=None, nfft=None, detrend='constant', return_onesided=True, scaling='density', *, average='mean')"
)]
#[allow(clippy::too_many_arguments)]
fn csd<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    y: &Bound<'py, PyAny>,
    fs: f64,
    window: Option<&Bound<'py, PyAny>>,
    nperseg: Option<usize>,
    noverlap: Option<usize>,
    nfft: Option<usize>,
    detrend: Option<&Bound<'py, PyAny>>,
    return_onesided: bool,
    scaling: &str,
    average: &str,
) -> PyResult<(F64Array<'py>, Bound<'py, PyArray1<Complex64>>)> {
    let cfg = config(nperseg, noverlap, nfft, window, detrend, scaling, average)?;
    let (xs, ys) = (slice(x, "x")?, slice(y, "y")?);
    let p = crate::array::compute(py, xs.len(), move || {
        let w = Welch::new(fs, &cfg)?;
        let p = w.csd(&xs, &ys)?;
        Ok::<_, sp::Error>(if return_onesided {
            p
        } else {
            p.two_sided(w.nfft())
        })
    })?
    .map_err(SpectralError)?;
    let v = complex_array(py, &p.values);
    Ok((p.freq.into_pyarray(py), v))
}

/// Magnitude-squared coherence `|Pxy|^2 / (Pxx Pyy)`, as
/// `scipy.signal.coherence`. Returns `(f, cxy)`; 0 where `Pxx Pyy = 0`.
#[pyfunction]
#[pyo3(
    signature = (x, y, fs=1.0, window=None, nperseg=None, noverlap=None, nfft=None, detrend=None),
    text_signature = "(x, y, fs=1.0, window='hann_periodic', nperseg=None, noverlap=None, nfft=None, detrend='constant')"
)]
#[allow(clippy::too_many_arguments)]
fn coherence<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    y: &Bound<'py, PyAny>,
    fs: f64,
    window: Option<&Bound<'py, PyAny>>,
    nperseg: Option<usize>,
    noverlap: Option<usize>,
    nfft: Option<usize>,
    detrend: Option<&Bound<'py, PyAny>>,
) -> PyResult<(F64Array<'py>, F64Array<'py>)> {
    let cfg = config(nperseg, noverlap, nfft, window, detrend, "density", "mean")?;
    let (xs, ys) = (slice(x, "x")?, slice(y, "y")?);
    let p = crate::array::compute(py, xs.len(), move || {
        Welch::new(fs, &cfg)?.coherence(&xs, &ys)
    })?
    .map_err(SpectralError)?;
    Ok(freq_values(py, p))
}

/// FRF estimate `H1 = Pxy / Pxx` (input `x`, output `y`) and the coherence.
/// Returns `(f, h1, cxy)` with `h1` complex128.
#[pyfunction]
#[pyo3(
    signature = (x, y, fs=1.0, window=None, nperseg=None, noverlap=None, nfft=None, detrend=None),
    text_signature = "(x, y, fs=1.0, window='hann_periodic', nperseg=None, noverlap=None, nfft=None, detrend='constant')"
)]
#[allow(clippy::too_many_arguments)]
fn frf_h1<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    y: &Bound<'py, PyAny>,
    fs: f64,
    window: Option<&Bound<'py, PyAny>>,
    nperseg: Option<usize>,
    noverlap: Option<usize>,
    nfft: Option<usize>,
    detrend: Option<&Bound<'py, PyAny>>,
) -> PyResult<(
    F64Array<'py>,
    Bound<'py, PyArray1<Complex64>>,
    F64Array<'py>,
)> {
    let cfg = config(nperseg, noverlap, nfft, window, detrend, "density", "mean")?;
    let (xs, ys) = (slice(x, "x")?, slice(y, "y")?);
    let r = crate::array::compute(py, xs.len(), move || Welch::new(fs, &cfg)?.frf_h1(&xs, &ys))?
        .map_err(SpectralError)?;
    let h = complex_array(py, &r.h1);
    Ok((r.freq.into_pyarray(py), h, r.coherence.into_pyarray(py)))
}

/// Periodogram (one segment of the whole signal), as
/// `scipy.signal.periodogram` (default window boxcar). Returns `(f, pxx)`.
#[pyfunction]
#[pyo3(
    signature = (x, fs=1.0, window=None, nfft=None, detrend=None, return_onesided=true, scaling="density"),
    text_signature = "(x, fs=1.0, window='boxcar', nfft=None, detrend='constant', return_onesided=True, scaling='density')"
)]
#[allow(clippy::too_many_arguments)]
fn periodogram<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    fs: f64,
    window: Option<&Bound<'py, PyAny>>,
    nfft: Option<usize>,
    detrend: Option<&Bound<'py, PyAny>>,
    return_onesided: bool,
    scaling: &str,
) -> PyResult<(F64Array<'py>, F64Array<'py>)> {
    let cfg = PeriodogramConfig {
        window: parse_window(window, Window::Boxcar)?,
        nfft,
        detrend: parse_detrend(detrend)?,
        scaling: parse_scaling(scaling)?,
    };
    let xs = slice(x, "x")?;
    let p = crate::array::compute(py, xs.len(), move || {
        let n = cfg.nfft.unwrap_or(xs.len());
        let p = sp::periodogram(&xs, fs, &cfg)?;
        Ok::<_, sp::Error>(if return_onesided { p } else { p.two_sided(n) })
    })?
    .map_err(SpectralError)?;
    Ok(freq_values(py, p))
}

/// RMS in the band `[lo, hi]`: `sqrt` of the integral of the PSD (trapezoids
/// of the linearly interpolated PSD, partial bins included).
#[pyfunction]
#[pyo3(signature = (f, psd, lo, hi))]
fn band_rms(f: &Bound<'_, PyAny>, psd: &Bound<'_, PyAny>, lo: f64, hi: f64) -> PyResult<f64> {
    sp::band_rms(&slice(f, "f")?, &slice(psd, "psd")?, lo, hi).map_err(|e| SpectralError(e).into())
}

/// One-third-octave bands (base 10, exact centres `10^(m/10)`) of a PSD.
/// Returns `(centre, lower, upper, mean_square)` arrays.
#[pyfunction]
#[pyo3(signature = (f, psd))]
#[allow(clippy::type_complexity)]
fn third_octave_bands<'py>(
    py: Python<'py>,
    f: &Bound<'py, PyAny>,
    psd: &Bound<'py, PyAny>,
) -> PyResult<(F64Array<'py>, F64Array<'py>, F64Array<'py>, F64Array<'py>)> {
    let bands =
        sp::third_octave_bands(&slice(f, "f")?, &slice(psd, "psd")?).map_err(SpectralError)?;
    let col = |g: fn(&sp::Band) -> f64| bands.iter().map(g).collect::<Vec<f64>>();
    Ok((
        col(|b| b.centre).into_pyarray(py),
        col(|b| b.lower).into_pyarray(py),
        col(|b| b.upper).into_pyarray(py),
        col(|b| b.mean_square).into_pyarray(py),
    ))
}

/// Adds this area's functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(welch, m)?)?;
    m.add_function(wrap_pyfunction!(csd, m)?)?;
    m.add_function(wrap_pyfunction!(coherence, m)?)?;
    m.add_function(wrap_pyfunction!(frf_h1, m)?)?;
    m.add_function(wrap_pyfunction!(periodogram, m)?)?;
    m.add_function(wrap_pyfunction!(band_rms, m)?)?;
    m.add_function(wrap_pyfunction!(third_octave_bands, m)?)?;
    Ok(())
}
