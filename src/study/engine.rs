//! The calls into the library crates: envelope, ring model, spectra, roads.

use envsim_envelope::{CamParams, Envelope, Filtered, Model, R0};
use envsim_ringmodel::{
    Integrator, Model as RingModel, RoadSample, SimOptions, Simulator, TyreParams,
};
use envsim_spectral::{Spectrum, WelchConfig, welch};

use super::Error;
use super::config::{CamChoice, StudyIntegrator};

/// The envelope models of the study, in the order of every table and figure.
pub const MODELS: [&str; 3] = ["scp", "rwf", "dec"];

/// The envelope model `name` (`scp`, `rwf`, `dec`) for a wheel load
/// `static_load` (N): RWF with the TNO free radius `R0 = 0.3135 m`, DEC with
/// the cam `cam` ([`CamParams::paper`], or the TNO 205/60 R15 MF-Swift cam at
/// that load, [`CamParams::tno`]).
pub fn envelope_model(name: &str, static_load: f64, cam: CamChoice) -> Model {
    match name {
        "rwf" => Model::Rwf { radius: R0 },
        "dec" => Model::Dec(cam_params(static_load, cam)),
        _ => Model::Scp,
    }
}

/// The DEC cam of the study.
pub fn cam_params(static_load: f64, cam: CamChoice) -> CamParams {
    match cam {
        CamChoice::Paper => CamParams::paper(),
        CamChoice::Tno => CamParams::tno(static_load),
    }
}

/// The effective road of `z` (spacing `dx`) through `model`.
pub(crate) fn filter(model: &Model, z: &[f64], dx: f64) -> Result<Filtered, Error> {
    Ok(Envelope::new(model.clone(), dx)?.apply(z)?)
}

/// The contact force of `vehicle` driven over the effective road `(w, beta)`
/// (spacing `dx`) at `speed`, one sample per road sample (`dt = dx / V`),
/// with `integrator`, starting at rest in static equilibrium on the first sample.
pub(crate) fn simulate(
    vehicle: &TyreParams,
    w: &[f64],
    beta: &[f64],
    dx: f64,
    speed: f64,
    integrator: StudyIntegrator,
) -> Result<Vec<f64>, Error> {
    let model = RingModel::new(vehicle)?;
    let integrator = match integrator {
        StudyIntegrator::Rk4 => Integrator::Rk4,
        StudyIntegrator::Implicit => Integrator::Implicit,
    };
    let opts = SimOptions::new(dx, speed).with_integrator(integrator);
    let mut sim = Simulator::new(model, &opts)?;
    let mut fz = Vec::with_capacity(w.len());
    for (&w, &beta) in w.iter().zip(beta) {
        fz.push(sim.push(RoadSample { w, beta })?.fz);
    }
    Ok(fz)
}

/// The static contact force of `vehicle`, N.
pub(crate) fn static_load(vehicle: &TyreParams) -> f64 {
    vehicle.static_load()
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
