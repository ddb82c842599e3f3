//! `envsim road iso8608|step|cleat|sine|ramp|pothole`: write a road profile as
//! `x,z` CSV. Glue only: the profiles come from `envsim::road`.

use anyhow::Result;
use envsim::road::{
    Iso8608Params, IsoClass, Obstacle, ObstacleParams, Profile, Roughness, iso8608, obstacle,
};

use crate::UsageError;
use crate::io::CsvOut;

const ROAD_EXAMPLES: &str = "\
Examples:
  envsim road iso8608 --class D --length 200 --dx 0.005 --seed 1 \\
    -o out-road-d.csv
  envsim road iso8608 --gd-n0 300e-6 --waviness 2.5 --length 1000 --dx 0.05 \\
    --seed 7
  envsim road cleat --height 0.01 --length 0.02 --dx 0.001 --lead-in 2
  envsim road step --height -0.02 --dx 0.001
  envsim road sine --amplitude 0.01 --wavelength 0.5 --cycles 3
  envsim road iso8608 --class B --length 100 --dx 0.01 --seed 1 \\
    | envsim filter - --model dec | envsim simulate - --speed 20 \\
    | envsim psd - --column fz

Output: x,z (m), x from 0 in steps of dx. ISO 8608: Gd(n) = Gd(n0) (n/n0)^-w,
n0 = 0.1 cycles/m, classes A..H at their geometric means (16, 64, ... 262144 x
1e-6 m^3), harmonics n_k = k/L in [n-min, n-max] (capped below Nyquist 1/(2dx)),
amplitudes sqrt(2 Gd(n_k)/L), phases from ChaCha20 seeded with --seed; the road
is L-periodic and its last row (x = L) repeats the first. Obstacles start at
x = lead-in; a sample on a vertical face takes the upper height.";

const ISO8608_EXAMPLES: &str = "\
Examples:
  envsim road iso8608 --class D --length 200 --dx 0.005 --seed 1 \\
    -o out-road-d.csv
  envsim road iso8608 --gd-n0 300e-6 --waviness 2.5 --length 1000 --dx 0.05 \\
    --seed 7 --n-min 0.05 --n-max 5
  envsim road iso8608 --class D --tracks 2 --track-width 1.5 --length 200 \\
    --dx 0.01 --seed 1 -o out-road-d2.csv";

const STEP_EXAMPLES: &str = "\
Examples:
  envsim road step --height -0.02 --dx 0.001
  envsim road step --height 0.01 --lead-in 2 | envsim filter - --model rwf";

const CLEAT_EXAMPLES: &str = "\
Examples:
  envsim road cleat --height 0.01 --length 0.02 --dx 0.001 --lead-in 2
  envsim road cleat --height 0.02 --length 0.05 -o out-cleat.csv";

const SINE_EXAMPLES: &str = "\
Examples:
  envsim road sine --amplitude 0.01 --wavelength 0.5 --cycles 3
  envsim road sine --amplitude 0.02 --wavelength 1 --cycles 0.5   # a bump";

const RAMP_EXAMPLES: &str = "\
Examples:
  envsim road ramp --height 0.05 --length 2
  envsim road ramp --height -0.05 --length 1 --lead-out 3         # down";

const POTHOLE_EXAMPLES: &str = "\
Examples:
  envsim road pothole --depth 0.03 --length 0.3
  envsim road pothole --depth 0.05 --length 0.5 --dx 0.002 \\
    | envsim simulate - --model dec --speed 10";

/// Arguments of `envsim road`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = ROAD_EXAMPLES)]
pub struct RoadArgs {
    /// Which road.
    #[command(subcommand)]
    pub kind: RoadKind,
}

/// Options shared by the obstacles.
#[derive(Debug, clap::Args)]
pub struct ObstacleCommon {
    /// Sample spacing, m.
    #[arg(long, default_value_t = 0.001)]
    pub dx: f64,
    /// Flat road before the obstacle, m.
    #[arg(long, default_value_t = 1.0)]
    pub lead_in: f64,
    /// Flat road after the obstacle, m.
    #[arg(long, default_value_t = 1.0)]
    pub lead_out: f64,
    /// Output CSV (default: standard output).
    #[arg(long, short = 'o')]
    pub output: Option<String>,
}

/// The road kinds.
#[derive(Debug, clap::Subcommand)]
pub enum RoadKind {
    /// ISO 8608 random road (class A..H or any Gd(n0)).
    ///
    /// Memory: O(N) in the number of samples N = length/dx + 1, about 32 bytes
    /// each (one inverse FFT over the whole road: 5e7 samples need about
    /// 1.6 GB). A road that needs more than the available memory
    /// (MemAvailable of /proc/meminfo) is refused with exit code 2 and the
    /// memory it would need (use a shorter --length or a coarser --dx).
    #[command(after_long_help = ISO8608_EXAMPLES)]
    Iso8608 {
        /// ISO class A..H (at its geometric mean Gd(n0)).
        #[arg(
            long = "class",
            required_unless_present = "gd_n0",
            conflicts_with = "gd_n0"
        )]
        class: Option<String>,
        /// Any Gd(n0) in m^3 instead of a class (e.g. 300e-6).
        #[arg(long)]
        gd_n0: Option<f64>,
        /// Waviness w (ISO: 2).
        #[arg(long, default_value_t = 2.0)]
        waviness: f64,
        /// Road length, m (rounded to a whole number of dx).
        #[arg(long)]
        length: f64,
        /// Sample spacing, m.
        #[arg(long)]
        dx: f64,
        /// Seed of the phase generator (the same seed gives the same road).
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Lowest spatial frequency, cycles/m.
        #[arg(long, default_value_t = iso8608::N_MIN_DEFAULT)]
        n_min: f64,
        /// Highest spatial frequency, cycles/m (capped below Nyquist).
        #[arg(long, default_value_t = iso8608::N_MAX_DEFAULT)]
        n_max: f64,
        /// 2: two parallel tracks x,z_left,z_right, --track-width apart, with
        /// the left/right coherence of an isotropic road (see docs/vehicle.md);
        /// the left track is the one-track road of the same seed.
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=2))]
        tracks: u8,
        /// Distance between the two tracks, m (with --tracks 2).
        #[arg(long, value_name = "T", allow_negative_numbers = true)]
        track_width: Option<f64>,
        /// Output CSV (default: standard output).
        #[arg(long, short = 'o')]
        output: Option<String>,
    },
    /// A step up (positive height) or down (negative) at x = lead-in.
    #[command(after_long_help = STEP_EXAMPLES)]
    Step {
        /// Signed height change, m.
        #[arg(long, allow_hyphen_values = true)]
        height: f64,
        #[command(flatten)]
        common: ObstacleCommon,
    },
    /// A rectangular cleat.
    #[command(after_long_help = CLEAT_EXAMPLES)]
    Cleat {
        /// Height, m.
        #[arg(long, allow_hyphen_values = true)]
        height: f64,
        /// Length along the road, m.
        #[arg(long)]
        length: f64,
        #[command(flatten)]
        common: ObstacleCommon,
    },
    /// A sine wave of whole or half cycles (a half cycle is a bump).
    #[command(after_long_help = SINE_EXAMPLES)]
    Sine {
        /// Amplitude, m (negative: dip first).
        #[arg(long, allow_hyphen_values = true)]
        amplitude: f64,
        /// Wavelength, m.
        #[arg(long)]
        wavelength: f64,
        /// Number of cycles, a multiple of 0.5.
        #[arg(long, default_value_t = 1.0)]
        cycles: f64,
        #[command(flatten)]
        common: ObstacleCommon,
    },
    /// A linear ramp to a plateau.
    #[command(after_long_help = RAMP_EXAMPLES)]
    Ramp {
        /// Signed height gained over the ramp, m.
        #[arg(long, allow_hyphen_values = true)]
        height: f64,
        /// Horizontal length of the ramp, m.
        #[arg(long)]
        length: f64,
        #[command(flatten)]
        common: ObstacleCommon,
    },
    /// A rectangular pothole.
    #[command(after_long_help = POTHOLE_EXAMPLES)]
    Pothole {
        /// Depth, m (positive).
        #[arg(long, allow_hyphen_values = true)]
        depth: f64,
        /// Length along the road, m.
        #[arg(long)]
        length: f64,
        #[command(flatten)]
        common: ObstacleCommon,
    },
}

/// A road-parameter error is a usage error (exit 2): the values came from
/// flags. The library's error stays in the chain, so `main`'s one rule
/// (`args::refused`) leads the message with the flag it names.
fn usage_err(what: &str, e: envsim::road::Error) -> anyhow::Error {
    let msg = format!("road {what}: {e}");
    anyhow::Error::new(e).context(UsageError(msg))
}

fn write(profile: &Profile, output: Option<&str>) -> Result<()> {
    let mut out = CsvOut::create(output, &[], &["x", "z"])?;
    for (i, z) in profile.z.iter().enumerate() {
        out.row(&[profile.x(i), *z])?;
    }
    out.finish()
}

fn obstacle_road(what: &str, obstacle: Obstacle, c: &ObstacleCommon) -> Result<()> {
    let p = ObstacleParams {
        obstacle,
        dx: c.dx,
        lead_in: c.lead_in,
        lead_out: c.lead_out,
    };
    let profile = obstacle::generate(&p).map_err(|e| usage_err(what, e))?;
    write(&profile, c.output.as_deref())
}

/// Runs `envsim road`.
pub fn run_road(args: RoadArgs) -> Result<()> {
    match args.kind {
        RoadKind::Iso8608 {
            class,
            gd_n0,
            waviness,
            length,
            dx,
            seed,
            n_min,
            n_max,
            tracks,
            track_width,
            output,
        } => {
            let width = match (tracks, track_width) {
                (1, None) => None,
                (1, Some(_)) => {
                    return Err(UsageError(
                        "road iso8608: --track-width applies to --tracks 2".into(),
                    )
                    .into());
                }
                (_, w) => Some(w.ok_or_else(|| {
                    UsageError("road iso8608: --tracks 2 needs --track-width T (m)".into())
                })?),
            };
            let roughness = match (class, gd_n0) {
                (Some(c), _) => Roughness::Class(
                    c.parse::<IsoClass>()
                        .map_err(|e| usage_err("iso8608 --class", e))?,
                ),
                (None, Some(g)) => Roughness::GdN0(g),
                (None, None) => {
                    return Err(UsageError("road iso8608: give --class or --gd-n0".into()).into());
                }
            };
            let p = Iso8608Params {
                roughness,
                waviness,
                length,
                dx,
                seed,
                n_min,
                n_max,
            };
            let needed =
                iso8608::bytes_needed(&p).map_err(|e| usage_err("iso8608", e))? * u64::from(tracks);
            if let Some(available) = crate::meminfo::available_bytes()
                && needed > available
            {
                return Err(UsageError(format!(
                    "road iso8608: {} samples need about {} of memory (one FFT over \
                     the whole road), more than the {} available; use a shorter \
                     --length or a larger --dx",
                    (length / dx).round() + 1.0,
                    crate::meminfo::megabytes(needed),
                    crate::meminfo::megabytes(available)
                ))
                .into());
            }
            if let Some(w) = width {
                let (l, r) = envsim::road::tracks::generate_tracks(&p, w)
                    .map_err(|e| usage_err("iso8608", e))?;
                let mut out = CsvOut::create(output.as_deref(), &[], &["x", "z_left", "z_right"])?;
                for (i, (zl, zr)) in l.z.iter().zip(&r.z).enumerate() {
                    out.row(&[l.x(i), *zl, *zr])?;
                }
                return out.finish();
            }
            let profile = iso8608::generate(&p).map_err(|e| usage_err("iso8608", e))?;
            write(&profile, output.as_deref())
        }
        RoadKind::Step { height, common } => {
            obstacle_road("step", Obstacle::Step { height }, &common)
        }
        RoadKind::Cleat {
            height,
            length,
            common,
        } => obstacle_road("cleat", Obstacle::Cleat { height, length }, &common),
        RoadKind::Sine {
            amplitude,
            wavelength,
            cycles,
            common,
        } => obstacle_road(
            "sine",
            Obstacle::Sine {
                amplitude,
                wavelength,
                cycles,
            },
            &common,
        ),
        RoadKind::Ramp {
            height,
            length,
            common,
        } => obstacle_road("ramp", Obstacle::Ramp { height, length }, &common),
        RoadKind::Pothole {
            depth,
            length,
            common,
        } => obstacle_road("pothole", Obstacle::Pothole { depth, length }, &common),
    }
}
