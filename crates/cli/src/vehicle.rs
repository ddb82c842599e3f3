//! `envsim vehicle simulate|modes|params`: the full car on the road. Glue
//! only: the flags fill an [`envsim::car::VehicleSpec`], which decides the
//! rest; this file reads the road (a `.crg` grid, or CSV rows streamed),
//! pushes it and writes CSV.

use std::io::Write;

use anyhow::{Context, Result, bail};

use envsim::car::{CarRow, CarSource, VehicleSpec};
use envsim::envelope::{EnvelopeSpec, ModelKind};
use envsim::setup::{SimulationSpec, Slope, TyreSource};
use envsim::vehicle::{PRESETS, PointParams, VehicleParams};

use crate::args::envelope::ModelArg;
use crate::args::inplane::InPlaneArgs;
use crate::args::run::{IntegratorChoice, SlopeChoice};
use crate::io::{CsvOut, ProfileOptions, ProfileReader};

const VEHICLE_EXAMPLES: &str = "\
Examples:
  envsim vehicle simulate examples/data/belgian_block.crg --preset sedan \\
    --speed 10 --v 0.2 -o out-car.csv
  envsim vehicle modes --preset sedan
  envsim vehicle params --preset suv > out-suv.toml";

const SIMULATE_EXAMPLES: &str = "\
Examples:
  envsim vehicle simulate examples/data/belgian_block.crg --preset sedan \\
    --speed 10 --v 0.2 -o out-car.csv
  envsim vehicle simulate examples/data/belgian_block.crg --preset suv \\
    --speed 15 --model dec3d --integrator implicit -o out-car3d.csv
  envsim road iso8608 --class D --tracks 2 --track-width 1.55 --length 100 \\
    --dx 0.02 --seed 1 | envsim vehicle simulate - --preset sedan --speed 20 \\
    --seat | envsim comfort - --column a_seat
  envsim vehicle simulate examples/data/belgian_block.crg --preset sedan \\
    --speed 10 --tir examples/data/tno_205_60r15.tir | envsim rainflow - \\
    --column fz_fl
  envsim road iso8608 --class D --tracks 2 --track-width 1.55 --length 100 \\
    --dx 0.02 --seed 1 | envsim vehicle simulate - --preset sedan --speed 20 \\
    --point driver_floor:-0.2:0.37 | envsim comfort - --column a_driver_floor
  envsim vehicle simulate examples/data/belgian_block.crg --preset sedan \\
    --speed 10 --in-plane --slip-model mf -o out-car-inplane.csv

Road: a .crg grid (wheels at v +- T/2, each path enveloped with --model
scp|rwf|dec along it, or dec3d across the tyre width) or a CSV with
x,z_left,z_right (x,z: identical tracks); the rear wheels follow the front
ones a wheelbase later. Output: one row per road sample from the one where
the rear axle is on the road's start: t,x (front axle), z_body, theta
(pitch, nose up), phi (roll, left up), a_body, theta_dd, phi_dd (pitch and
roll accelerations, rad/s^2), a_seat (0 without a seat), fz_fl,fz_fr,fz_rl,
fz_rr (road forces, N), travel_* (suspension, compression +), deflection_*
(tyre), w_* (the effective road under each wheel), then z_NAME, a_NAME of
each named body point (--point, [[points]]): z_body + x*theta + y*phi and
a_body + x*theta_dd + y*phi_dd, x ahead of and y left of the centre of mass.
With --in-plane, after w_*: fx_* (horizontal road force F_X, N, forward +),
slip_* (transient slip kappa'), omega_* (rim spin, rad/s), before the points.";

const MODES_EXAMPLES: &str = "\
Examples:
  envsim vehicle modes --preset sedan
  envsim vehicle modes --preset suv --seat --json
  envsim vehicle modes --preset sedan --damped
  envsim vehicle modes --preset sedan --in-plane --speed 20

Without --damped: the undamped modes (eigenvectors of K, M) with the modal
damping ratio of each. With --damped: the eigenvalues l of the damped state
matrix (one of each complex pair; each real one of an overdamped mode, with
f_d = 0): f_n = |l|/2pi, zeta = -Re l/|l|, f_d = Im l/2pi, labelled by the
same kinetic-energy rule.";

const PARAMS_EXAMPLES: &str = "\
Examples:
  envsim vehicle params --preset sedan
  envsim vehicle params --preset suv > out-suv.toml";

/// Arguments of `envsim vehicle`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = VEHICLE_EXAMPLES)]
pub struct VehicleArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: VehicleCommand,
}

/// The `vehicle` subcommands.
#[derive(Debug, clap::Subcommand)]
pub enum VehicleCommand {
    /// Drive the full car over a road (.crg grid or CSV x,z_left,z_right).
    Simulate(SimulateArgs),
    /// Modes of the linearised full car.
    Modes(ModesArgs),
    /// Print a car preset as TOML (a --params file to start from).
    Params(ParamsArgs),
}

/// The car: a preset or a parameter file, and what changes it.
#[derive(Debug, clap::Args)]
pub struct CarArgs {
    /// Car preset: sedan, suv.
    #[arg(long, value_name = "NAME", required_unless_present = "params")]
    pub preset: Option<String>,
    /// Car parameter file (TOML; start from `envsim vehicle params`).
    #[arg(long, value_name = "FILE.toml", conflicts_with = "preset")]
    pub params: Option<String>,
    /// MF-Tyre/MF-Swift property file: the tyre of every wheel (its ring
    /// model and envelope geometry) instead of the car's [tyre].
    #[arg(long, value_name = "FILE.tir")]
    pub tir: Option<String>,
    /// Both track widths of the car, m [default: the car's own].
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub track_width: Option<f64>,
    /// Add the default driver seat (75 kg, 4 Hz, 30 % damping, 1.3 m behind
    /// the front axle, 0.37 m left) to a car without a [seat].
    #[arg(long)]
    pub seat: bool,
}

impl CarArgs {
    fn spec(&self, sim: SimulationSpec) -> VehicleSpec {
        VehicleSpec {
            car: match (&self.preset, &self.params) {
                (_, Some(p)) => CarSource::Toml(p.into()),
                (Some(n), None) => CarSource::Preset(n.clone()),
                (None, None) => CarSource::Preset(String::new()),
            },
            sim: SimulationSpec {
                tyre: self
                    .tir
                    .as_ref()
                    .map_or_else(TyreSource::default, |t| TyreSource::Tir(t.into())),
                ..sim
            },
            v: 0.0,
            track_width: self.track_width,
            seat: self.seat,
            points: Vec::new(),
        }
    }
}

/// Arguments of `envsim vehicle simulate`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = SIMULATE_EXAMPLES)]
pub struct SimulateArgs {
    /// The road: a .crg file, or CSV (`-`: standard input).
    #[arg(default_value = "-")]
    pub road: String,
    #[command(flatten)]
    pub car: CarArgs,
    /// Speed V, m/s (> 0).
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    pub speed: f64,
    /// Lateral position of the car's centre line on a .crg road, m (> 0 left).
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    pub v: Option<f64>,
    /// Envelope model of every wheel path (dec3d: a .crg road only).
    #[arg(long, value_enum, default_value = "dec")]
    pub model: ModelArg,
    /// Integrator (rk4 or implicit).
    #[arg(long, value_enum, default_value = "rk4")]
    pub integrator: IntegratorChoice,
    /// Largest integration step, s (default dx/V; the step divides dx/V).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// The slope the tyres see: central (the envelope's) or none (beta = 0).
    #[arg(long, value_enum, default_value = "central")]
    pub slope: SlopeChoice,
    /// A named body point NAME:X:Y (m ahead of, m left of the centre of
    /// mass; repeatable): adds the columns z_NAME and a_NAME.
    #[arg(long, value_name = "NAME:X:Y", allow_hyphen_values = true)]
    pub point: Vec<String>,
    /// The in-plane rigid ring on every wheel (belt fore-aft and wind-up,
    /// free-rolling rim, longitudinal slip; --tir: the file's mapping):
    /// adds the columns fx_*, slip_*, omega_* (--quarter-car is refused:
    /// the car is its own).
    #[arg(long)]
    pub in_plane: bool,
    #[command(flatten)]
    pub in_plane_opts: InPlaneArgs,
    /// Output CSV (default standard output).
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<String>,
}

/// Arguments of `envsim vehicle modes`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = MODES_EXAMPLES)]
pub struct ModesArgs {
    #[command(flatten)]
    pub car: CarArgs,
    /// JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The damped modes (eigenvalues of the state matrix) instead of the
    /// undamped ones with their modal damping.
    #[arg(long)]
    pub damped: bool,
    /// The in-plane ring on every wheel, free rolling at --speed: the damped
    /// modes (as --damped) with the belt's in-plane ones (belt fore-aft,
    /// belt wind-up, rim spin of each axle).
    #[arg(long)]
    pub in_plane: bool,
    /// Forward speed of the in-plane ring's free rolling, m/s.
    #[arg(
        long,
        value_name = "V",
        default_value_t = 10.0,
        requires = "in_plane",
        allow_negative_numbers = true
    )]
    pub speed: f64,
    #[command(flatten)]
    pub in_plane_opts: InPlaneArgs,
}

/// Arguments of `envsim vehicle params`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = PARAMS_EXAMPLES)]
pub struct ParamsArgs {
    /// The preset: sedan, suv.
    #[arg(long, value_name = "NAME", default_value = "sedan")]
    pub preset: String,
}

/// `envsim vehicle`.
pub fn run(args: VehicleArgs) -> Result<()> {
    match args.command {
        VehicleCommand::Simulate(a) => simulate(a),
        VehicleCommand::Modes(a) => modes(a),
        VehicleCommand::Params(a) => params(a),
    }
}

fn simulate(args: SimulateArgs) -> Result<()> {
    let sim = SimulationSpec {
        envelope: Some(EnvelopeSpec::new(ModelKind::from(args.model))),
        slope: Slope::from(args.slope),
        speed: args.speed,
        dt: args.dt,
        integrator: args.integrator.into(),
        in_plane: args.in_plane_opts.spec(args.in_plane),
        ..SimulationSpec::default()
    };
    let points = args
        .point
        .iter()
        .map(|p| point_arg(p))
        .collect::<Result<Vec<_>, _>>()?;
    let spec = VehicleSpec {
        v: args.v.unwrap_or(0.0),
        points,
        ..args.car.spec(sim)
    };
    let car = spec.resolve()?;
    for n in &car.notes {
        crate::note(format_args!("{n}"));
    }
    let name = crate::io::display_name(&args.road);
    // The output is opened with the first row (or at the end): an error
    // found before it leaves no header behind.
    let open = || CsvOut::create(args.output.as_deref(), &[&args.road], &car.column_names());
    let mut out: Option<CsvOut> = None;
    let mut buf = Vec::with_capacity(32);
    let mut put = |row: &CarRow, out: &mut Option<CsvOut>| -> Result<()> {
        buf.clear();
        row.write_values(&mut buf);
        if out.is_none() {
            *out = Some(open()?);
        }
        out.as_mut().expect("opened").row(&buf)
    };
    let finish = |out: Option<CsvOut>| -> Result<()> {
        match out {
            Some(o) => o.finish(),
            None => open()?.finish(),
        }
    };
    if args.road != "-" && args.road.to_ascii_lowercase().ends_with(".crg") {
        let road = envsim::formats::read_crg(&args.road)?;
        car.run_crg_each(&road, |row| -> Result<()> { put(row, &mut out) })
            .with_context(|| name.clone())?;
        return finish(out);
    }
    let opts = ProfileOptions {
        optional_cols: 3,
        ..ProfileOptions::columns(
            None,
            vec!["z_left".into(), "z_right".into(), "z".into()],
            None,
        )
    };
    let mut reader = ProfileReader::open(&args.road, &opts)?;
    let tracks = match (reader.present(0), reader.present(1), reader.present(2)) {
        (true, true, _) => true,
        (false, false, true) => false,
        _ => bail!(
            "{name}: the columns x,z_left,z_right (or x,z for identical tracks) are needed{}",
            reader
                .header()
                .map(|h| format!(" (columns: {})", h.join(", ")))
                .unwrap_or_default()
        ),
    };
    let mut run = car
        .tracks_run(reader.dx(), reader.x0())
        .with_context(|| name.clone())?;
    let mut rows = 0usize;
    while let Some(r) = reader.next_row()? {
        let (l, rr) = if tracks {
            (r.v[0], r.v[1])
        } else {
            (r.v[2], r.v[2])
        };
        rows += 1;
        if let Some(row) = run
            .push_tracks(r.x, l, rr)
            .with_context(|| format!("{name}:{}", r.line))?
        {
            put(&row, &mut out)?;
        }
    }
    car.enough(&run, rows, reader.dx())
        .with_context(|| name.clone())?;
    for row in run.finish().with_context(|| name.clone())? {
        put(&row, &mut out)?;
    }
    finish(out)
}

/// `NAME:X:Y` of `--point` (the name is checked by the car).
fn point_arg(text: &str) -> Result<PointParams, crate::UsageError> {
    let bad = || {
        crate::UsageError(format!(
            "--point {text:?}: expected NAME:X:Y (m ahead of, m left of the centre of mass), e.g. driver_floor:-0.2:0.37"
        ))
    };
    let mut parts = text.split(':');
    let (Some(name), Some(x), Some(y), None) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        return Err(bad());
    };
    let num = |s: &str| s.trim().parse::<f64>().map_err(|_| bad());
    Ok(PointParams::new(name, num(x)?, num(y)?))
}

fn modes(args: ModesArgs) -> Result<()> {
    let spec = args.car.spec(SimulationSpec {
        speed: args.speed,
        in_plane: args.in_plane_opts.spec(args.in_plane),
        ..SimulationSpec::default()
    });
    let (car, notes) = spec.vehicle()?;
    let damped = args.damped || args.in_plane;
    for n in &notes {
        crate::note(format_args!("{n}"));
    }
    let limit = car.rk4_step_limit()?;
    // (JSON key, table heading or "" for JSON only, width, decimals)
    type Col = (&'static str, &'static str, usize, usize);
    type Rows = Vec<(String, Vec<f64>)>;
    let (what, cols, rows): (&str, &[Col], Rows) = if damped {
        let rows = car
            .damped_modes()?
            .into_iter()
            .map(|m| {
                let v = vec![m.freq_hz, m.damped_freq_hz, m.damping_ratio, m.re, m.im];
                (m.label, v)
            })
            .collect();
        let cols: &[Col] = &[
            ("freq_hz", "f_n [Hz]", 10, 3),
            ("damped_freq_hz", "f_d [Hz]", 10, 3),
            ("damping_ratio", "zeta", 8, 4),
            ("re", "", 0, 0),
            ("im", "", 0, 0),
        ];
        ("damped modes", cols, rows)
    } else {
        let rows = car
            .modes()?
            .into_iter()
            .map(|m| (m.label, vec![m.freq_hz, m.damping_ratio]))
            .collect();
        let cols: &[Col] = &[
            ("freq_hz", "f_n [Hz]", 10, 3),
            ("damping_ratio", "zeta", 8, 4),
        ];
        ("modes", cols, rows)
    };
    let mut out = crate::io::out::stdout()?;
    let name = &car.params().name;
    if args.json {
        let list: Vec<serde_json::Value> = rows
            .iter()
            .map(|(label, v)| {
                let mut m = serde_json::Map::new();
                m.insert("label".into(), label.as_str().into());
                for (c, x) in cols.iter().zip(v) {
                    m.insert(c.0.into(), (*x).into());
                }
                serde_json::Value::Object(m)
            })
            .collect();
        let mut doc = serde_json::json!({
            "name": name,
            "rk4_dt_limit_s": limit,
            "modes": list,
        });
        if damped {
            doc["damped"] = true.into();
        }
        if args.in_plane {
            doc["in_plane"] = true.into();
            doc["speed"] = args.speed.into();
        }
        writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
        return Ok(());
    }
    writeln!(
        out,
        "{}: full car, {} {what}, RK4 step limit {:.3e} s",
        if name.is_empty() { "custom" } else { name },
        rows.len(),
        limit
    )?;
    let shown = || cols.iter().enumerate().filter(|(_, c)| !c.1.is_empty());
    let mut line = format!("{:<32}", "mode");
    for (_, c) in shown() {
        line += &format!(" {:>w$}", c.1, w = c.2);
    }
    writeln!(out, "{line}")?;
    for (label, v) in &rows {
        let mut line = format!("{label:<32}");
        for (j, c) in shown() {
            line += &format!(" {:>w$.d$}", v[j], w = c.2, d = c.3);
        }
        writeln!(out, "{line}")?;
    }
    Ok(())
}

fn params(args: ParamsArgs) -> Result<()> {
    let p = VehicleParams::preset(&args.preset)
        .map_err(|e| crate::UsageError(format!("--preset: {e} ({})", PRESETS.join(", "))))?;
    let mut out = crate::io::out::stdout()?;
    write!(out, "{}", p.to_toml_string())?;
    Ok(())
}

/// The flag of a field of [`VehicleSpec`].
fn flag_of(field: &str) -> &str {
    match field {
        "sim.tyre" => "--tir",
        "sim.envelope" | "sim.envelope.model" => "--model",
        "sim.integrator" => "--integrator",
        "v" => "--v",
        "track_width" => "--track-width",
        "seat" => "--seat",
        "points" => "--point",
        "dx" => "--dx",
        f => crate::args::flags::of_field(f.strip_prefix("sim.").unwrap_or(f)).unwrap_or(f),
    }
}

/// The verdict on a car error (usage: a field; the rest by its source), or
/// `None` to let the caller look into the error it wraps.
pub(crate) fn verdict(e: &envsim::car::Error) -> Option<crate::Verdict> {
    use envsim::car::Error as E;
    match e {
        E::Field { field, reason } => Some(crate::Verdict::Usage(format!(
            "{} {reason}",
            flag_of(field)
        ))),
        E::Vehicle(v) => Some(verdict_vehicle(v)),
        E::Setup(_) | E::Envelope(_) => None,
        _ => Some(crate::Verdict::Data(None)),
    }
}

/// The verdict on a vehicle-model error: a preset name, a run option (usage).
pub(crate) fn verdict_vehicle(e: &envsim::vehicle::Error) -> crate::Verdict {
    use envsim::vehicle::Error as V;
    match e {
        V::UnknownPreset { .. } => crate::Verdict::Usage(format!("--preset: {e}")),
        V::InvalidOption {
            name,
            value,
            reason,
        } => crate::Verdict::Usage(format!("--{name} {value:?}: {reason}")),
        V::Rk4Unstable { .. } => {
            crate::Verdict::Data(Some("--dt S below the limit, or --integrator implicit"))
        }
        _ => crate::Verdict::Data(None),
    }
}
