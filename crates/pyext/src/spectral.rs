//! Bindings of this area (being built: see its issue).

use pyo3::prelude::*;

/// Adds this area's functions to the module.
pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}
