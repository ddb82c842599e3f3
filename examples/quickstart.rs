//! The README's Rust example: an ISO 8608 road through the DEC envelope into the
//! quarter car. Run with `cargo run --release --example quickstart`.

use envsim::envelope::{CamParams, Envelope, Model, R0};
use envsim::ringmodel::{Integrator, RoadSample, SimOptions, TyreParams, simulate};
use envsim::road::{Iso8608Params, IsoClass, iso8608};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let road = iso8608::generate(&Iso8608Params::class(IsoClass::D, 200.0, 0.005, 1))?;
    let dec = Envelope::new(Model::Dec(CamParams::tno(4000.0)), road.dx)?;
    let eff = dec.apply(&road.z)?; // Filtered { w, beta }
    let rwf = Envelope::new(Model::Rwf { radius: R0 }, road.dx)?; // exact O(N) dilation
    let w_rwf = rwf.apply(&road.z)?.w;
    let samples: Vec<RoadSample> = eff
        .w
        .iter()
        .zip(&eff.beta)
        .map(|(&w, &beta)| RoadSample { w, beta })
        .collect();
    let opts = SimOptions::new(road.dx, 20.0).with_integrator(Integrator::Implicit);
    let out = simulate(&TyreParams::quarter_car(), &samples, &opts)?;
    let fz = out.column("fz").ok_or("no fz column")?;
    let peak = fz.iter().cloned().fold(f64::MIN, f64::max);
    let max_rwf = w_rwf.iter().cloned().fold(f64::MIN, f64::max);
    println!(
        "{} samples, peak contact force {peak:.0} N, highest RWF effective road {max_rwf:.4} m",
        fz.len()
    );
    Ok(())
}
