//! Python bindings of envsim: the extension module `envsim._envsim`.
//!
//! Glue only: numpy arrays in, library calls with the GIL released, numpy
//! arrays out. Errors of the library crates surface as `envsim.EnvsimError`
//! (a `ValueError`); a file that cannot be read as an `OSError` subclass
//! (`FileNotFoundError`, ..., or `envsim.EnvsimFileError`).

mod array;
mod comfort;
mod envelope;
mod error;
mod fatigue;
mod formats;
mod inplane;
mod iri;
mod ring;
mod road;
mod scale;
mod spectral;
mod study;
mod vehicle;
mod width3d;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _envsim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("EnvsimError", m.py().get_type::<error::EnvsimError>())?;
    m.add(
        "EnvsimFileError",
        m.py().get_type::<error::EnvsimFileError>(),
    )?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    envelope::register(m)?;
    ring::register(m)?;
    inplane::register(m)?;
    spectral::register(m)?;
    road::register(m)?;
    study::register(m)?;
    formats::register(m)?;
    iri::register(m)?;
    scale::register(m)?;
    width3d::register(m)?;
    fatigue::register(m)?;
    comfort::register(m)?;
    vehicle::register(m)?;
    Ok(())
}
