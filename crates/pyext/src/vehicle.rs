//! Bindings of the car on the road: `vehicle_simulate`, `vehicle_modes`,
//! `vehicle_params`. Glue only: every choice is `envsim::car`'s.

use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString, PyTuple};

use envsim::car::{CarSource, Error, VehicleSpec};
use envsim::envelope::{EnvelopeSpec, ModelKind};
use envsim::setup::{SimulationSpec, Slope, TyreSource};
use envsim::vehicle::{PointParams, VehicleParams};

use crate::error::{FormatsError, RingError, bad_input};
use crate::ring::SetupError;

/// An error of the car in the binding's keyword names.
struct CarError(Error);

impl From<CarError> for PyErr {
    fn from(e: CarError) -> PyErr {
        let kw = |field: &str| -> String {
            match field {
                "sim.tyre" => "tir".into(),
                "sim.envelope.model" | "sim.envelope" => "model".into(),
                "params" => "params".into(),
                f => match f.strip_prefix("sim.in_plane.") {
                    Some(key) => format!("in_plane_options[{key:?}]"),
                    None => f.strip_prefix("sim.").unwrap_or(f).to_string(),
                },
            }
        };
        match e.0 {
            Error::Field { field, reason } => bad_input(format!("{} {reason}", kw(field))),
            Error::Setup(e) => SetupError(e).into(),
            Error::Formats(e) => FormatsError(e).into(),
            Error::Envelope(e) => crate::error::EnvelopeError(e).into(),
            Error::Vehicle(envsim::vehicle::Error::Tyre { wheel, source }) => {
                let e: PyErr = RingError(source).into();
                bad_input(format!("wheel {wheel}: {e}"))
            }
            other => bad_input(other.to_string()),
        }
    }
}

/// The car of `preset=` or `params=` (a preset name, a TOML path, a dict).
fn car_source(preset: Option<&str>, params: Option<&Bound<'_, PyAny>>) -> PyResult<CarSource> {
    let params = params.filter(|p| !p.is_none());
    match (preset, params) {
        (Some(_), Some(_)) => Err(bad_input("preset and params both given: pass one of them")),
        (None, None) => Err(bad_input("give the car: preset=\"sedan\" or params=")),
        (Some(p), None) => Ok(CarSource::Preset(p.to_string())),
        (None, Some(obj)) => {
            if let Ok(s) = obj.cast::<PyString>() {
                let s: String = s.extract()?;
                return Ok(if s.ends_with(".toml") {
                    CarSource::Toml(s.into())
                } else {
                    CarSource::Preset(s)
                });
            }
            if obj.cast::<PyDict>().is_ok() {
                let json = obj.py().import("json")?.call_method1("dumps", (obj,))?;
                let text: String = json.extract()?;
                let p: VehicleParams = serde_json::from_str(&text)
                    .map_err(|e| bad_input(format!("params dict: {e}")))?;
                return Ok(CarSource::Params(Box::new(p)));
            }
            let os = obj.py().import("os")?;
            match os.call_method1("fspath", (obj,)) {
                Ok(path) => Ok(CarSource::Toml(path.str()?.extract::<String>()?.into())),
                Err(_) => Err(bad_input(
                    "params must be None, a preset name, a path to a TOML file, or a dict",
                )),
            }
        }
    }
}

/// The car of a run: `preset=`/`params=`, `tir=`, `track_width=`, `seat=`
/// (the run's own fields at their defaults).
fn car_spec(
    preset: Option<&str>,
    params: Option<&Bound<'_, PyAny>>,
    tir: Option<std::path::PathBuf>,
    track_width: Option<f64>,
    seat: bool,
) -> PyResult<VehicleSpec> {
    let mut s = VehicleSpec::new(car_source(preset, params)?);
    s.sim.tyre = tir.map_or_else(TyreSource::default, TyreSource::Tir);
    s.track_width = track_width;
    s.seat = seat;
    Ok(s)
}

/// `points={"name": (x, y)}` (the names are checked by the car).
fn points_arg(points: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<PointParams>> {
    let Some(d) = points else {
        return Ok(Vec::new());
    };
    d.iter()
        .map(|(k, v)| {
            let name: String = k
                .extract()
                .map_err(|_| bad_input("points: the keys are point names (str)"))?;
            let (x, y): (f64, f64) = v.extract().map_err(|_| {
                bad_input(format!(
                    "points[{name:?}]: expected (x, y), m ahead of and left of the centre of mass"
                ))
            })?;
            Ok(PointParams::new(name, x, y))
        })
        .collect()
}

/// The road argument: a path (an OpenCRG file) or `(x, z_left, z_right)`.
enum Road {
    Crg(std::path::PathBuf),
    Tracks(Vec<f64>, Vec<f64>, Vec<f64>),
}

fn road_arg(road: &Bound<'_, PyAny>) -> PyResult<Road> {
    if road.cast::<PyTuple>().is_ok() || road.cast::<PyList>().is_ok() {
        let items: Vec<Bound<'_, PyAny>> = road.try_iter()?.collect::<PyResult<_>>()?;
        if items.len() != 3 {
            return Err(bad_input(format!(
                "road: a sequence of three arrays (x, z_left, z_right), got {} items",
                items.len()
            )));
        }
        let x = crate::array::floats(&items[0], "road[0] (x)")?.into_vec();
        let l = crate::array::floats(&items[1], "road[1] (z_left)")?.into_vec();
        let r = crate::array::floats(&items[2], "road[2] (z_right)")?.into_vec();
        return Ok(Road::Tracks(x, l, r));
    }
    let os = road.py().import("os")?;
    match os.call_method1("fspath", (road,)) {
        Ok(p) => Ok(Road::Crg(p.str()?.extract::<String>()?.into())),
        Err(_) => Err(bad_input(
            "road must be a path to an OpenCRG file or a tuple (x, z_left, z_right)",
        )),
    }
}

/// Drives the full car over `road` at `speed` (m/s): a path to an OpenCRG
/// file (the wheels at `v ± T/2`, each path through `model`: "scp", "rwf",
/// "dec", or "dec3d" across the tyre width), or `(x, z_left, z_right)`
/// arrays (two tracks, x uniform). The car: `preset` ("sedan", "suv") or
/// `params` (a TOML path or a dict as `vehicle_params` returns); `tir` a
/// `.tir` tyre for every wheel; `seat=True` adds the default driver seat.
/// `points={"name": (x, y)}` adds named body points (m ahead of and left of
/// the centre of mass): the columns `z_<name>`, `a_<name>`.
/// `in_plane=True`: the in-plane ring on every wheel (`vehicle simulate
/// --in-plane`), `in_plane_options` as `simulate`'s (`slip_model`,
/// `rolling_radius`, `axle_compliance`, `axle_k`, `axle_c`; `quarter_car`
/// is refused): the columns `fx_*`, `slip_*`, `omega_*` after `w_*`.
/// Returns a dict of float64 arrays with the CLI's `vehicle simulate`
/// columns (`t, x, z_body, theta, phi, a_body, theta_dd, phi_dd, a_seat,
/// fz_*, travel_*, deflection_*, w_*`, then each point's); the first row
/// has the rear axle on the road's start.
#[pyfunction]
#[pyo3(signature = (road, *, preset=None, params=None, speed, model="dec", v=0.0, tir=None, integrator="rk4", dt=None, slope="central", track_width=None, seat=false, points=None, in_plane=false, in_plane_options=None))]
#[allow(clippy::too_many_arguments)]
fn vehicle_simulate<'py>(
    py: Python<'py>,
    road: &Bound<'py, PyAny>,
    preset: Option<&str>,
    params: Option<&Bound<'py, PyAny>>,
    speed: f64,
    model: &str,
    v: f64,
    tir: Option<std::path::PathBuf>,
    integrator: &str,
    dt: Option<f64>,
    slope: &str,
    track_width: Option<f64>,
    seat: bool,
    points: Option<&Bound<'py, PyDict>>,
    in_plane: bool,
    in_plane_options: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut spec = car_spec(preset, params, tir, track_width, seat)?;
    let model: ModelKind = model.parse().map_err(crate::error::EnvelopeError)?;
    spec.sim = SimulationSpec {
        tyre: spec.sim.tyre,
        envelope: Some(EnvelopeSpec::new(model)),
        slope: slope.parse::<Slope>().map_err(SetupError)?,
        speed,
        dt,
        integrator: integrator.parse().map_err(RingError::from)?,
        in_plane: crate::inplane::spec(in_plane, in_plane_options.as_ref())?,
        ..SimulationSpec::default()
    };
    spec.v = v;
    spec.points = points_arg(points)?;
    let road = road_arg(road)?;
    let out = crate::array::compute(py, usize::MAX, move || -> Result<_, Box<Error>> {
        let car = spec.resolve()?;
        Ok(match road {
            Road::Crg(path) => {
                car.run_crg(&envsim::formats::read_crg(&path).map_err(Error::from)?)?
            }
            Road::Tracks(x, l, r) => car.run_xz(&x, &l, &r)?,
        })
    })?
    .map_err(|e| CarError(*e))?;
    let d = PyDict::new(py);
    for (name, col) in out.names.into_iter().zip(out.columns) {
        crate::array::finite(&name, &col)?;
        d.set_item(name, col.into_pyarray(py))?;
    }
    Ok(d)
}

/// The modes of the linearised full car (`vehicle modes`): a dict with
/// `label` (list of str: bounce, pitch, roll, hop ..., seat, tyre ...),
/// `freq_hz` and `damping_ratio` (float64 arrays, the modal damping of the
/// undamped mode). `damped=True`: the eigenvalues `λ` of the damped state
/// matrix (`vehicle modes --damped`), `freq_hz = |λ|/2π`, `damping_ratio =
/// −Re λ/|λ|`, and `damped_freq_hz = Im λ/2π`, `re`, `im` (one of each
/// complex pair; both real ones of an overdamped mode). `in_plane=True`
/// (`vehicle modes --in-plane`): the damped modes of the car with the
/// in-plane ring free rolling at `speed` (m/s), the belt's in-plane modes
/// too; `in_plane_options` as `vehicle_simulate`'s.
#[pyfunction]
#[pyo3(signature = (*, preset=None, params=None, tir=None, track_width=None, seat=false, damped=false, in_plane=false, speed=10.0, in_plane_options=None))]
#[allow(clippy::too_many_arguments)]
fn vehicle_modes<'py>(
    py: Python<'py>,
    preset: Option<&str>,
    params: Option<&Bound<'py, PyAny>>,
    tir: Option<std::path::PathBuf>,
    track_width: Option<f64>,
    seat: bool,
    damped: bool,
    in_plane: bool,
    speed: f64,
    in_plane_options: Option<Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let mut s = car_spec(preset, params, tir, track_width, seat)?;
    s.sim.in_plane = crate::inplane::spec(in_plane, in_plane_options.as_ref())?;
    s.sim.speed = speed;
    let (car, _) = s.vehicle().map_err(CarError)?;
    let d = PyDict::new(py);
    if damped || in_plane {
        let modes = car.damped_modes().map_err(|e| CarError(e.into()))?;
        let col = |f: fn(&envsim::vehicle::DampedMode) -> f64| {
            modes.iter().map(f).collect::<Vec<_>>().into_pyarray(py)
        };
        let labels: Vec<String> = modes.iter().map(|m| m.label.clone()).collect();
        d.set_item("label", labels)?;
        d.set_item("freq_hz", col(|m| m.freq_hz))?;
        d.set_item("damping_ratio", col(|m| m.damping_ratio))?;
        d.set_item("damped_freq_hz", col(|m| m.damped_freq_hz))?;
        d.set_item("re", col(|m| m.re))?;
        d.set_item("im", col(|m| m.im))?;
        return Ok(d);
    }
    let modes = car.modes().map_err(|e| CarError(e.into()))?;
    let labels: Vec<String> = modes.iter().map(|m| m.label.clone()).collect();
    d.set_item("label", labels)?;
    d.set_item(
        "freq_hz",
        modes
            .iter()
            .map(|m| m.freq_hz)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "damping_ratio",
        modes
            .iter()
            .map(|m| m.damping_ratio)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    Ok(d)
}

/// A car preset as a dict (the TOML's structure, `vehicle params`), to
/// modify and pass as `params=`.
#[pyfunction]
#[pyo3(signature = (preset="sedan"))]
fn vehicle_params<'py>(py: Python<'py>, preset: &str) -> PyResult<Bound<'py, PyAny>> {
    let p = VehicleParams::preset(preset).map_err(|e| CarError(e.into()))?;
    let text = serde_json::to_string(&p).map_err(|e| bad_input(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Adds this area's functions to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(vehicle_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_modes, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle_params, m)?)?;
    Ok(())
}
