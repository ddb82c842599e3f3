//! Helpers shared by the FMU's integration tests: the example road, the
//! value references, and an instance initialised on a road at rest.

// Each test file is its own crate and uses only some of these.
#![allow(dead_code)]

use envsim_fmu::Instance;
use envsim_fmu::vars::{Kind, Value, index};

/// `examples/data/road.csv`.
pub const ROAD: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/data/road.csv");
/// The tests' forward speed, m/s.
pub const V: f64 = 20.0;

/// The value reference of variable `name`.
pub fn vr(name: &str) -> u32 {
    index(name) as u32
}

/// The real variable `name` of `f`.
pub fn real(f: &mut Instance, name: &str) -> f64 {
    match f.get(vr(name), Kind::Real).unwrap() {
        Value::Real(r) => *r,
        v => panic!("{name}: {v:?}"),
    }
}

/// The heights of [`ROAD`] (x,z after '#' comments), read here on their
/// own, and its spacing.
pub fn road_z() -> (f64, Vec<f64>) {
    let text = std::fs::read_to_string(ROAD).unwrap();
    let (x, z): (Vec<f64>, Vec<f64>) = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('x'))
        .map(|l| l.split_once(',').unwrap())
        .map(|(x, z)| (x.parse::<f64>().unwrap(), z.parse::<f64>().unwrap()))
        .unzip();
    (x[1] - x[0], z)
}

/// An instance on `road` with the parameters `set` (in that order),
/// initialised, its wheel centre at the static height `z_static`.
pub fn on_road(road: &str, set: &[(&str, Value)]) -> Instance {
    let mut f = Instance::new(None);
    f.set(vr("road"), Value::String(road.into())).unwrap();
    for (name, v) in set {
        f.set(vr(name), v.clone()).unwrap();
    }
    f.enter_initialization().unwrap();
    f.exit_initialization().unwrap();
    let z0 = real(&mut f, "z_static");
    f.set(vr("z"), Value::Real(z0)).unwrap();
    f
}

/// [`on_road`] on [`ROAD`] with the rim at `spin` times its free-rolling
/// spin `omega_free`.
pub fn rolling(set: &[(&str, Value)], spin: f64) -> Instance {
    let mut f = on_road(ROAD, set);
    let omega = real(&mut f, "omega_free");
    f.set(vr("omega"), Value::Real(spin * omega)).unwrap();
    f
}

/// `|a − b|` relative to `|b|`, absolute below 1.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1.0)
}
