//! `envsim simulate`: the tyre model over a road. Glue only: the flags
//! fill an [`envsim::setup::SimulationSpec`], which decides the rest and
//! resolves into the runner (2-D road, effective road, grid road; vertical
//! or in-plane); this file reads rows, pushes them and writes CSV.

use anyhow::{Context, Result};

use envsim::envelope::ModelKind;
use envsim::plots::simulate_figure;
use envsim::setup::{RoadKind, Runner, SimulationSpec, Slope, Trace};

use crate::args::envelope::EnvelopeArgs;
use crate::args::inplane::InPlaneArgs;
use crate::args::plot::PlotArg;
use crate::args::run::{IntegratorChoice, SlopeChoice};
use crate::args::tyre::ParamSource;
use crate::budget::StepBudget;
use crate::io::{CsvOut, ProfileReader, RoadInput};

const SIMULATE_EXAMPLES: &str = "\
Examples:
  envsim simulate examples/data/road.csv --model dec --speed 20
  envsim road cleat --height 0.02 --length 0.05 \\
    | envsim simulate - --model rwf --speed 10 --integrator implicit
  envsim filter examples/data/road.csv --model dec \\
    | envsim simulate - --speed 20 --preset quarter-car -o out-sim.csv
  envsim simulate examples/data/road.csv --model scp --speed 30 --dt 1e-5 \\
    --params examples/data/tno-205-60-r15.toml
  envsim simulate examples/data/road.csv --model dec --contact-length paper \\
    --preset seed --speed 20
  envsim simulate examples/data/road.csv --model dec --dynamic-contact \\
    --speed 20
  envsim simulate examples/data/road.csv --model scp --slope none --speed 20

Input: a raw road (x,z columns; filtered on the fly with --model) or an
effective road (a 'w' column and optionally 'beta', as `envsim filter`
writes); the header decides. Output: t,x,w,beta,fz,f_axle, then
z_<mass>,v_<mass>,a_<mass> per mass, one row per road sample. z_<mass> is the
displacement from the static equilibrium at the initial road height (positive
up); fz is the vertical contact force; f_axle the force in the top link (axle
or suspension), compression positive.";

/// Arguments of `envsim simulate`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = SIMULATE_EXAMPLES)]
pub struct SimulateArgs {
    /// The road profile to read.
    #[command(flatten)]
    pub road: RoadInput,
    /// Speed V, m/s (> 0): the road is read at x = V t.
    #[arg(long, value_name = "V", allow_negative_numbers = true)]
    pub speed: f64,
    /// Largest integration step, s (default dx/V). The step used divides the
    /// sample period dx/V, so the output stays one row per road sample.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Run even when it needs more than 1e9 integration steps (rows x sub-steps
    /// per row; a file's rows estimated from its size; an input of unknown
    /// length counts as 1000 rows, so more than 1e6 sub-steps per row are
    /// refused up front; then counted while running, same message).
    #[arg(long)]
    pub force: bool,
    /// Integrator.
    #[arg(long, value_enum, default_value = "rk4")]
    pub integrator: IntegratorChoice,
    #[command(flatten)]
    pub source: ParamSource,
    /// The envelope model of a raw road (refused for an effective road) and
    /// its options; the DEC cam's load is the tyre's static load (--load).
    #[command(flatten)]
    pub envelope: EnvelopeArgs,
    /// The slope beta the model sees: central (default) is the envelope's own
    /// slope (the central difference of the road for SCP, of the effective
    /// road for RWF, the two cams' difference for DEC); none drives the model
    /// with beta = 0 (the column is still written). On a discontinuous road
    /// SCP's central difference grows as 1/dx: its force minimum is then
    /// grid-dependent (see docs/ringmodel.md).
    #[arg(long, value_enum, default_value = "central")]
    pub slope: SlopeChoice,
    /// The same as --slope none.
    #[arg(long, conflicts_with = "slope")]
    pub no_slope: bool,
    /// The figure (contact force and contact deflection over x). It holds
    /// three columns in memory (24 bytes per row).
    #[command(flatten)]
    pub plot: PlotArg,
    /// DEC only: the cam distance l_s follows the instantaneous contact force,
    /// l_s = ELLIPS_SHIFT 2a(Fz) (or the paper's 2 zeta a(Fz)), read from the
    /// previous road sample; only the two cam read points move.
    #[arg(long)]
    pub dynamic_contact: bool,
    /// Output CSV (default standard output).
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<String>,
    /// The in-plane rigid ring (fore-aft, wind-up, longitudinal slip) from
    /// `--tir FILE`; extra columns fx,f_axle_x,x_b,theta_b,omega,slip,r_e.
    #[arg(long)]
    pub in_plane: bool,
    #[command(flatten)]
    pub in_plane_opts: InPlaneArgs,
}

impl SimulateArgs {
    /// The set-up the flags describe; the road kind is the file's to decide.
    fn spec(&self) -> SimulationSpec {
        let envelope = self.envelope.given();
        let grid = envelope
            .as_ref()
            .is_some_and(|e| e.model == ModelKind::Dec3d);
        SimulationSpec {
            tyre: self.source.tyre(),
            load: self.source.load,
            envelope,
            road: if grid {
                RoadKind::Grid {
                    v: self.road.v.unwrap_or(0.0),
                }
            } else {
                RoadKind::Raw
            },
            slope: if self.no_slope {
                Slope::None
            } else {
                self.slope.into()
            },
            dynamic_contact: self.dynamic_contact,
            in_plane: self.in_plane_opts.spec(self.in_plane),
            speed: self.speed,
            dt: self.dt,
            integrator: self.integrator.into(),
        }
    }
}

/// `envsim simulate`.
pub fn run(args: SimulateArgs) -> Result<()> {
    crate::args::grid::check_input(&args.road)?;
    crate::io::own_progress(args.output.as_deref()); // a bar of steps (crate::budget)
    let mut spec = args.spec();
    spec.check()?;
    if let RoadKind::Grid { .. } = spec.road {
        return grid(&args, &spec);
    }
    let z_name = args.road.z_col.clone().unwrap_or_else(|| "z".to_string());
    let popts = args
        .road
        .options(vec![z_name.clone(), "w".into(), "beta".into()], 3);
    let mut reader = ProfileReader::open(&args.road.input, &popts)?;
    let name = reader.name().to_string();
    let has_w = reader.header().is_some() && reader.present(1);
    spec.road = RoadKind::of_columns(has_w, reader.present(0), &z_name).with_context(|| {
        format!(
            "{name}{}",
            reader
                .header()
                .map(|h| format!(" (columns: {})", h.join(", ")))
                .unwrap_or_default()
        )
    })?;
    let res = spec.resolve()?;
    for n in &res.notes {
        crate::note(format_args!("{n}"));
    }
    let runner = res
        .runner(reader.dx(), reader.x0())
        .with_context(|| name.clone())?;
    let per_sample = res
        .steps_per_sample(reader.dx())
        .with_context(|| name.clone())?;
    let budget =
        crate::budget::for_input(&args.road.input, &reader, per_sample, args.dt, args.force)?;
    // The envelope's window delays the output rows (and their steps).
    let lagged = spec.road == RoadKind::Raw && spec.in_plane.is_none();
    let budget = if lagged { budget.by_output() } else { budget };
    let effective = spec.road == RoadKind::Effective;
    let mut rows = Rows::new(runner, &args, budget, lagged)?;
    while let Some(r) = reader.next_row()? {
        let values = if effective {
            [r.v[1], if reader.present(2) { r.v[2] } else { 0.0 }]
        } else {
            [r.v[0], 0.0]
        };
        rows.push(r.x, &values[..if effective { 2 } else { 1 }])
            .with_context(|| format!("{name}:{}", r.line))?;
    }
    rows.finish(&name, &args)
}

/// `envsim simulate road.crg --model dec3d`: the tyre driven with `w` and
/// `beta_y` of the lanes; the columns of `simulate`, then `beta_x` and `kappa`.
fn grid(args: &SimulateArgs, spec: &SimulationSpec) -> Result<()> {
    let road = crate::args::grid::open(&args.road)?;
    let name = args.road.input.clone();
    let res = spec.resolve()?;
    for n in &res.notes {
        crate::note(format_args!("{n}"));
    }
    let (u0, du) = (road.grid.u0, road.grid.du);
    let per_sample = res.steps_per_sample(du).with_context(|| name.clone())?;
    let budget = StepBudget::new(per_sample, Some(road.nu() as u64), args.dt, args.force)?;
    let runner = res
        .grid_runner(du, u0, road.v())
        .with_context(|| name.clone())?;
    let mut rows = Rows::new(runner, args, budget.by_output(), true)?;
    let filled = road.filled()?;
    let mut cells = Vec::with_capacity(road.nv());
    for i in 0..road.nu() {
        envsim::pipeline3d::crg_row(&road, filled, i, &mut cells);
        rows.push(u0 + i as f64 * du, &cells)
            .with_context(|| name.clone())?;
    }
    rows.finish(&name, args)
}

/// The rows of a run on their way out: CSV, the step budget, the figure's trace.
struct Rows {
    runner: Runner,
    out: CsvOut,
    budget: StepBudget,
    lagged: bool,
    trace: Option<Trace>,
}

impl Rows {
    fn new(runner: Runner, args: &SimulateArgs, budget: StepBudget, lagged: bool) -> Result<Rows> {
        let out = CsvOut::create(
            args.output.as_deref(),
            &[&args.road.input],
            runner.columns(),
        )?;
        let trace = args
            .plot
            .plot
            .as_ref()
            .and_then(|_| Trace::new(runner.columns()));
        Ok(Rows {
            runner,
            out,
            budget,
            lagged,
            trace,
        })
    }

    fn push(&mut self, x: f64, values: &[f64]) -> Result<()> {
        self.budget.take()?;
        if let Some(row) = self.runner.push(x, values)? {
            if let Some(t) = &mut self.trace {
                t.push(row);
            }
            self.out.row(row)?;
            if self.lagged {
                self.budget.advance();
            }
        }
        Ok(())
    }

    fn finish(mut self, name: &str, args: &SimulateArgs) -> Result<()> {
        for row in self.runner.finish().with_context(|| name.to_string())? {
            if let Some(t) = &mut self.trace {
                t.push(&row);
            }
            self.out.row(&row)?;
            if self.lagged {
                self.budget.advance();
            }
        }
        self.out.finish()?;
        let trace = self.trace.unwrap_or_default();
        args.plot
            .write(|| simulate_figure(&trace.x, &trace.fz, &trace.deflection))
    }
}
