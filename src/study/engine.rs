//! The calls into the library crates: the envelope → tyre chain
//! ([`crate::pipeline::RoadSimulation`]), spectra.

use envsim_envelope::{Envelope, ModelKind};
use envsim_ringmodel::{Integrator, SimOptions, TyreParams};
use envsim_spectral::{Spectrum, WelchConfig, welch};

use super::Error;
use super::config::StudyIntegrator;
use crate::pipeline::RoadSimulation;

/// The envelope models of the study, in the order of every table and figure.
pub const MODELS: [&str; 3] = ["scp", "rwf", "dec"];

/// The model called `name` (one of [`MODELS`]).
pub(crate) fn model_kind(name: &str) -> Result<ModelKind, Error> {
    Ok(name.parse::<ModelKind>()?)
}

/// A road through an envelope and the vehicle: the effective road and the
/// contact force, one value per road sample.
pub(crate) struct Drive {
    /// Effective height, m.
    pub w: Vec<f64>,
    /// Effective slope, -.
    pub beta: Vec<f64>,
    /// Contact force, N.
    pub fz: Vec<f64>,
    /// Axle force, N (the fatigue section counts it).
    pub f_axle: Vec<f64>,
}

/// The raw road `z` (spacing `envelope.dx()`) through `envelope` and
/// `vehicle` at `speed`, one step per road sample (`dt = dx / V`), with
/// `integrator`, starting at rest in static equilibrium on the first sample.
pub(crate) fn drive(
    envelope: &Envelope,
    vehicle: &TyreParams,
    z: &[f64],
    speed: f64,
    integrator: StudyIntegrator,
) -> Result<Drive, Error> {
    let dx = envelope.dx();
    let integrator = match integrator {
        StudyIntegrator::Rk4 => Integrator::Rk4,
        StudyIntegrator::Implicit => Integrator::Implicit,
    };
    let opts = SimOptions::new(dx, speed).with_integrator(integrator);
    let mut run = RoadSimulation::new(envelope, vehicle, &opts)?;
    let mut out = Drive {
        w: Vec::with_capacity(z.len()),
        beta: Vec::with_capacity(z.len()),
        fz: Vec::with_capacity(z.len()),
        f_axle: Vec::with_capacity(z.len()),
    };
    let mut put = |row: envsim_ringmodel::Row| {
        out.w.push(row.w);
        out.beta.push(row.beta);
        out.fz.push(row.fz);
        out.f_axle.push(row.f_axle);
    };
    for (i, &zi) in z.iter().enumerate() {
        if let Some(row) = run.push(i as f64 * dx, zi)? {
            put(row);
        }
    }
    for row in run.finish()? {
        put(row);
    }
    Ok(out)
}

/// Welch PSD of `x` at `fs` with `nperseg` (periodic Hann, 50 % overlap,
/// constant detrend, density: scipy's defaults).
pub(crate) fn psd(x: &[f64], fs: f64, nperseg: usize) -> Result<Spectrum, Error> {
    Ok(welch(
        x,
        fs,
        &WelchConfig {
            nperseg,
            ..WelchConfig::default()
        },
    )?)
}
