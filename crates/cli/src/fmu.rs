//! `envsim fmu`: packs the tyre on a road as an FMI 2.0 co-simulation FMU.
//! Glue only: the description comes from `envsim_fmu::vars` (the one
//! table), the archive from `envsim_fmu::pack`; the road and the tyre are
//! checked by initialising an instance of the FMU before anything is written.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::ValueEnum;
use envsim_fmu::vars::{Value, index, model_description};

use crate::io::OutFile;

const FMU_EXAMPLES: &str = "\
Examples:
  envsim fmu --road examples/data/road.csv --model dec \\
    --tir examples/data/tno_205_60r15.tir -o out-tyre.fmu
  envsim fmu --road examples/data/belgian_block.crg --v 0.5 --model dec3d \\
    --preset tno-205-60-r15 -o out-belgian.fmu
  envsim fmu --road examples/data/road.rdf --model scp \\
    --params examples/data/tno-205-60-r15.toml -o out-rdf.fmu
  envsim fmu --road examples/data/road.csv --in-plane --integrator implicit \\
    --tir examples/data/tno_205_60r15.tir -o out-inplane.fmu

The FMU (FMI 2.0 co-simulation, linux64) holds modelDescription.xml, the
binary binaries/linux64/envsim_fmu.so and the road and tyre files in
resources/. Parameters road, v_lateral, model, tyre, integrator, in_plane;
inputs x, vx, z, vz, omega (wheel centre: position along the road, its
rate, height above the road's datum, its rate; spin rate); outputs fz, fx,
my, w, beta, deflection, contact; z_static the wheel centre's height at
rest, omega_free its free-rolling spin (in-plane ring). --in-plane and
--integrator set the start values of in_plane and integrator (a host may
still change them before initialisation). See docs/fmu.md.";

/// The envelope models the FMU runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FmuModel {
    /// Single contact point.
    Scp,
    /// Rolling wheel filter.
    Rwf,
    /// Double elliptical cam.
    Dec,
    /// Tandem cams across the tyre's width (a .crg grid road).
    Dec3d,
}

/// The integrators the FMU runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FmuIntegrator {
    /// Classic RK4, sub-stepped within its stable step.
    Rk4,
    /// The trapezoidal rule (one step per communication step).
    Implicit,
}

/// Arguments of `envsim fmu`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = FMU_EXAMPLES)]
pub struct FmuArgs {
    /// The road (CSV with x,z columns, .crg, .rdf), packed in resources/.
    #[arg(long, value_name = "FILE")]
    pub road: String,
    /// Lateral position of the wheel on a .crg or .rdf road, m (the FMU's
    /// v_lateral start value).
    #[arg(
        long,
        value_name = "V",
        allow_negative_numbers = true,
        default_value_t = 0.0
    )]
    pub v: f64,
    /// The envelope model.
    #[arg(long, value_enum, default_value = "dec")]
    pub model: FmuModel,
    /// MF-Tyre/MF-Swift property file, packed in resources/.
    #[arg(long, value_name = "FILE.tir", conflicts_with_all = ["params", "preset"])]
    pub tir: Option<String>,
    /// Tyre parameter file (TOML), packed in resources/.
    #[arg(long, value_name = "FILE.toml", conflicts_with = "preset")]
    pub params: Option<String>,
    /// Parameter preset (default tno-205-60-r15; a fixed axle).
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// The in-plane ring (fx, my; the host drives the wheel's spin omega):
    /// the start value of in_plane.
    #[arg(long)]
    pub in_plane: bool,
    /// Integrator of the belt states: the start value of integrator.
    #[arg(long, value_enum, default_value = "rk4")]
    pub integrator: FmuIntegrator,
    /// The FMU's binary (default: libenvsim_fmu.so beside this program, as
    /// `cargo build -p envsim-fmu` leaves it).
    #[arg(long, value_name = "FILE.so")]
    pub lib: Option<String>,
    /// The .fmu to write.
    #[arg(short, long, value_name = "FILE.fmu")]
    pub output: String,
}

/// The library beside the running program (`target/<profile>/`, or its
/// `deps/` where cargo builds a dependency's cdylib).
fn default_lib() -> Result<PathBuf> {
    let exe = std::env::current_exe().context("cannot find this program's path")?;
    let dir = exe.parent().context("this program has no directory")?;
    let name = "libenvsim_fmu.so";
    [dir.join(name), dir.join("deps").join(name)]
        .into_iter()
        .find(|p| p.is_file())
        .ok_or_else(|| {
            crate::UsageError(format!(
                "no {name} beside {}: build it (cargo build -p envsim-fmu) or give --lib",
                exe.display()
            ))
            .into()
        })
}

/// The file's name in resources/.
fn resource_name(path: &str) -> Result<String> {
    Path::new(path)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .with_context(|| format!("{path}: not a file name"))
}

/// An FMU error as the CLI reports it: a set-up error as the library's own
/// (its usage kinds are told apart in `main`), a bad parameter a usage error.
fn translate(e: envsim_fmu::Error) -> anyhow::Error {
    match e {
        envsim_fmu::Error::Setup(e) => e.into(),
        envsim_fmu::Error::Parameter { name, reason } => {
            let flag = match name {
                "tyre" => "--tir/--params/--preset".to_string(),
                "v_lateral" => "--v".to_string(),
                other => format!("--{other}"),
            };
            crate::UsageError(format!("{flag}: {reason}")).into()
        }
        // The one real the command line sets (`--v`): a usage value.
        envsim_fmu::Error::Input {
            name: "v_lateral",
            value,
            ..
        } => crate::UsageError(format!("--v {value:?}: must be a finite number")).into(),
        e => e.into(),
    }
}

/// Runs `envsim fmu`.
pub fn run(a: FmuArgs) -> Result<()> {
    if !cfg!(all(target_os = "linux", target_arch = "x86_64")) {
        return Err(crate::UsageError(
            "envsim fmu packs a linux64 binary: run it on x86_64 Linux".into(),
        )
        .into());
    }
    let model = match a.model {
        FmuModel::Scp => "scp",
        FmuModel::Rwf => "rwf",
        FmuModel::Dec => "dec",
        FmuModel::Dec3d => "dec3d",
    };
    let mut resources = Vec::new();
    // The files are named here and read only after the check below has read
    // them through the library's bounded readers (a `/dev/zero` is refused
    // there, before this reads a byte of it).
    let mut inputs: Vec<&str> = Vec::new();
    let mut pack = |path: &'_ str| -> Result<String> {
        let name = resource_name(path)?;
        resources.push((name.clone(), Vec::new()));
        Ok(name)
    };
    let road = pack(&a.road)?;
    inputs.push(&a.road);
    let tyre = match (&a.tir, &a.params, &a.preset) {
        (Some(f), _, _) | (_, Some(f), _) => {
            // The FMU tells a tyre file from a preset name by its extension.
            let (flag, ext) = if a.tir.is_some() {
                ("--tir", ".tir")
            } else {
                ("--params", ".toml")
            };
            if !f.to_ascii_lowercase().ends_with(ext) {
                return Err(crate::UsageError(format!(
                    "{flag} {f:?}: the FMU tells a tyre file by its name, which must end in {ext}"
                ))
                .into());
            }
            inputs.push(f);
            pack(f)?
        }
        (_, _, Some(name)) => name.clone(),
        _ => "tno-205-60-r15".to_string(),
    };
    if resources.len() == 2 && resources[0].0 == resources[1].0 {
        return Err(crate::UsageError(format!(
            "the road and the tyre file have the same name {:?}: rename one",
            resources[0].0
        ))
        .into());
    }
    if let Some((n, _)) = resources
        .iter()
        .find(|(n, _)| n == envsim_fmu::vars::STARTS_FILE)
    {
        return Err(crate::UsageError(format!(
            "{n:?} is the name of the FMU's own start-value file: rename the input"
        ))
        .into());
    }
    let starts = [
        ("road", Value::String(road)),
        ("v_lateral", Value::Real(a.v)),
        ("model", Value::String(model.into())),
        ("tyre", Value::String(tyre)),
        ("in_plane", Value::Boolean(a.in_plane)),
        (
            "integrator",
            Value::String(
                match a.integrator {
                    FmuIntegrator::Rk4 => "rk4",
                    FmuIntegrator::Implicit => "implicit",
                }
                .into(),
            ),
        ),
    ];
    // The FMU must initialise: the files read, the tyre at rest at the
    // road's start (the checks the host's fmi2ExitInitializationMode runs),
    // here on the files given.
    let abs = |p: &str| -> Result<String> {
        Ok(std::path::absolute(p)
            .with_context(|| format!("cannot read {p}"))?
            .to_string_lossy()
            .into_owned())
    };
    let mut check = envsim_fmu::Instance::new(None);
    for (name, value) in &starts {
        let value = match (*name, value) {
            ("road", _) => Value::String(abs(&a.road)?),
            ("tyre", _) if a.tir.is_some() || a.params.is_some() => Value::String(abs(a
                .tir
                .as_deref()
                .or(a.params.as_deref())
                .unwrap_or_default())?),
            _ => value.clone(),
        };
        check.set(index(name) as u32, value).map_err(translate)?;
    }
    let x0 = envsim_fmu::road::read_profile(Path::new(&a.road), a.v)
        .map_err(translate)?
        .x0;
    check
        .set(index("x") as u32, Value::Real(x0))
        .map_err(translate)?;
    check.enter_initialization().map_err(translate)?;
    check.exit_initialization().map_err(translate)?;
    for ((_, data), path) in resources.iter_mut().zip(&inputs) {
        *data = std::fs::read(path).with_context(|| format!("cannot read {path}"))?;
    }
    let description = model_description(&starts).map_err(translate)?;
    let names = envsim_fmu::vars::starts_file(&starts).map_err(translate)?;
    resources.push((
        envsim_fmu::vars::STARTS_FILE.to_string(),
        names.into_bytes(),
    ));
    let lib_path = match &a.lib {
        Some(p) => PathBuf::from(p),
        None => default_lib()?,
    };
    // (a regular file has the size it has: a device such as /dev/zero
    // would be read without end)
    if !std::fs::metadata(&lib_path).is_ok_and(|m| m.is_file()) {
        return Err(crate::UsageError(format!(
            "--lib {:?}: not a regular file (the FMU's shared library, libenvsim_fmu.so)",
            lib_path.display().to_string()
        ))
        .into());
    }
    let lib =
        std::fs::read(&lib_path).with_context(|| format!("cannot read {}", lib_path.display()))?;
    let bytes = envsim_fmu::pack::fmu(&description, lib, resources)
        .context("the FMU would pass zip's 4 GiB")?;
    let mut inputs = vec![a.road.as_str()];
    inputs.extend(a.tir.as_deref().or(a.params.as_deref()));
    let mut out = OutFile::create(Some(&a.output), &inputs)?;
    std::io::Write::write_all(&mut out, &bytes)
        .with_context(|| format!("cannot write {}", a.output))?;
    out.commit()
}
