//! The study's configuration: every choice the seed paper leaves open, with
//! its default and unit.

use envsim_envelope::{CamSource, EnvelopeSpec, ModelKind};
use envsim_ringmodel::TyreParams;
use envsim_road::IsoClass;
use serde::{Deserialize, Serialize};

use super::Error;

/// The DEC cam parameterisation named `s`: `paper` (or `seed`), the seed
/// paper's own (its eqs. 8, 9, 13 at Fz = 2500 N, zeta = 0.7; `b_e`, `c_e`
/// from the TNO file: `a_e = 0.286 m`, `l_s = 0.0548 m`), or `tno` (or
/// `tir`), the MF-Swift `.tir` parameterisation of the TNO 205/60 R15 at the
/// vehicle's static load (`a_e = 1.4634 R0 = 0.459 m`, `l_s = 0.8328 · 2a`).
/// Case does not matter.
pub fn parse_cam(s: &str) -> Result<CamSource, Error> {
    match s.to_ascii_lowercase().as_str() {
        "paper" | "seed" => Ok(CamSource::Paper),
        "tno" | "tir" => Ok(CamSource::Tno),
        _ => Err(Error::Config {
            field: "cam",
            reason: format!("'{s}' is not a cam parameterisation (paper or tno)"),
        }),
    }
}

/// The integrator of the study's runs (fixed step `dx / V`; the exact
/// integrator does not apply: the runs have slopes and lift-off).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StudyIntegrator {
    /// Classic RK4 (explicit); refused beyond its stability limit.
    Rk4,
    /// Trapezoidal / Newmark average acceleration (A-stable), lift-off
    /// resolved inside the step.
    Implicit,
}

impl std::str::FromStr for StudyIntegrator {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s.to_ascii_lowercase().as_str() {
            "rk4" => Ok(StudyIntegrator::Rk4),
            "implicit" | "trapezoidal" | "newmark" => Ok(StudyIntegrator::Implicit),
            _ => Err(Error::Config {
                field: "integrator",
                reason: format!("'{s}' is not an integrator of the study (rk4 or implicit)"),
            }),
        }
    }
}

/// What the study runs, with documented defaults ([`StudyConfig::default`]).
///
/// The defaults reproduce the committed `docs/study` exactly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StudyConfig {
    /// Driving speed `V`, m/s (default 20 m/s = 72 km/h; the seed gives none).
    /// The road is sampled in time at `fs = V / dx`.
    pub speed: f64,
    /// Length of each ISO 8608 road, m (default 250 m: 12.5 s at 20 m/s).
    pub length: f64,
    /// Sample spacing of the ISO roads, m (default 5 mm: 63 samples under the
    /// rigid wheel's half width `R0`, `fs = 4 kHz` at 20 m/s).
    pub dx: f64,
    /// The ISO 8608 classes, in order (default B, D, F as in the seed).
    pub classes: Vec<IsoClass>,
    /// Seeds of the road phases: one for every class, or a single seed used for
    /// all (default `[1]`: the three roads then have the same shape and differ
    /// only in amplitude, ×4 from class to class, which isolates what depends on
    /// the amplitude: the envelopes' geometry and lift-off).
    pub seeds: Vec<u64>,
    /// Independent road realisations per class that every finding's verdict
    /// rests on (default 8; [`super::ensemble`]): the first is the road of
    /// [`StudyConfig::seeds`], the others have their own phase seeds.
    pub realisations: usize,
    /// The vehicle: a ring-model parameter set (default the `quarter-car`
    /// preset: a fixed axle on an ISO F road would be unphysical).
    pub vehicle: TyreParams,
    /// Road length at the start of each run excluded from every figure, m
    /// (default 10 m = 0.5 s at 20 m/s: the envelope's end effects, one
    /// window long, and the start-up transient of the tyre and wheel modes,
    /// 10 Hz and above, are gone by then).
    pub lead_in: f64,
    /// The integrator (default RK4, one step per road sample).
    pub integrator: StudyIntegrator,
    /// The DEC cam (default [`CamSource::Paper`], the seed's own, since the
    /// findings checked are the seed's; see [`parse_cam`]).
    pub cam: CamSource,
    /// Where the 0.5 m stretch of the time-domain figure starts, m from the
    /// road start (default 100 m).
    pub stretch_start: f64,
    /// Length of that stretch and of the windows the time-domain comparison
    /// counts, m (default 0.5 m, as the seed's figure 8).
    pub stretch_length: f64,
    /// Welch segment length in samples for the force PSD (default 4096: about
    /// 1 Hz resolution at 4 kHz; periodic Hann, 50 % overlap).
    pub nperseg: usize,
    /// Height of the verification step, m (default 10 mm).
    pub step_height: f64,
    /// Sample spacing of the verification roads (step and sines), m (default
    /// 1 mm, so that the shortest sine wavelength has 50 samples).
    pub verify_dx: f64,
    /// Amplitudes of the verification sine roads, m (default 1, 5 and 20 mm).
    pub sine_amplitudes: Vec<f64>,
    /// Wavelengths of the verification sine roads, m (default 41 values
    /// log-spaced from 0.05 to 10 m).
    pub sine_wavelengths: Vec<f64>,
    /// The `.tir` file whose tyre (with its bottoming) drives the ISO F road
    /// again ([`super::tir_runs`]; default `None`: the shipped file
    /// [`super::tir_runs::DEFAULT_TIR`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tir: Option<std::path::PathBuf>,
}

/// Smallest step height of the step test, m (1 µm: below it the step's
/// force spectrum underflows the figures' logarithmic axes).
pub const MIN_STEP_HEIGHT: f64 = 1e-6;

/// Most road realisations per class the study runs.
pub const MAX_REALISATIONS: usize = 1000;

impl Default for StudyConfig {
    fn default() -> Self {
        StudyConfig {
            speed: 20.0,
            length: 250.0,
            dx: 0.005,
            classes: vec![IsoClass::B, IsoClass::D, IsoClass::F],
            seeds: vec![1],
            realisations: 8,
            vehicle: TyreParams::quarter_car(),
            lead_in: 10.0,
            cam: CamSource::Paper,
            integrator: StudyIntegrator::Rk4,
            stretch_start: 100.0,
            stretch_length: 0.5,
            nperseg: 4096,
            step_height: 0.01,
            verify_dx: 0.001,
            sine_amplitudes: vec![0.001, 0.005, 0.02],
            sine_wavelengths: log_space(0.05, 10.0, 41),
            tir: None,
        }
    }
}

/// `n` values from `a` to `b` equally spaced in logarithm (`a`, `b` included),
/// each rounded to 4 significant digits so that they print as they are.
pub fn log_space(a: f64, b: f64, n: usize) -> Vec<f64> {
    if n < 2 {
        return vec![a];
    }
    (0..n)
        .map(|i| {
            let v = a * (b / a).powf(i as f64 / (n - 1) as f64);
            let e = v.log10().floor() - 3.0;
            (v / 10f64.powf(e)).round() * 10f64.powf(e)
        })
        .collect()
}

impl StudyConfig {
    /// The envelope of `model` in the study with the cam `cam`: RWF with the
    /// TNO free radius R0 = 0.3135 m; DEC with its cam at the vehicle's
    /// static load `static_load` (N) by the set-up's one rule
    /// ([`crate::setup::cam_at_load`]: the TNO cam at the static load, the
    /// paper cam at its own 2500 N — the study gives no load of its own).
    pub fn envelope_spec(model: ModelKind, cam: CamSource, static_load: f64) -> EnvelopeSpec {
        let spec = EnvelopeSpec {
            cam: (model == ModelKind::Dec).then_some(cam),
            ..EnvelopeSpec::new(model)
        };
        crate::setup::cam_at_load(spec, static_load, None)
    }

    /// The set-up of one ISO road run of the study: the vehicle, `model`
    /// with the configured cam, a raw road, the speed and integrator (one
    /// step per road sample). [`crate::setup::SimulationSpec::resolve`]
    /// turns it into what runs; the CLI's `simulate` and Python's
    /// `simulate` with the same set-up give the same numbers.
    pub fn simulation_spec(&self, model: ModelKind) -> crate::setup::SimulationSpec {
        crate::setup::SimulationSpec {
            tyre: crate::setup::TyreSource::Params(Box::new(self.vehicle.clone())),
            envelope: Some(EnvelopeSpec {
                cam: (model == ModelKind::Dec).then_some(self.cam),
                ..EnvelopeSpec::new(model)
            }),
            speed: self.speed,
            integrator: match self.integrator {
                StudyIntegrator::Rk4 => envsim_ringmodel::Integrator::Rk4,
                StudyIntegrator::Implicit => envsim_ringmodel::Integrator::Implicit,
            },
            ..crate::setup::SimulationSpec::default()
        }
    }

    /// A smaller study with the same structure (for tests and quick looks):
    /// 60 m roads, 8 sine wavelengths, 2 amplitudes, `nperseg` 1024.
    pub fn reduced() -> StudyConfig {
        StudyConfig {
            length: 60.0,
            stretch_start: 30.0,
            lead_in: 5.0,
            nperseg: 1024,
            sine_amplitudes: vec![0.002, 0.02],
            sine_wavelengths: log_space(0.05, 5.0, 8),
            ..StudyConfig::default()
        }
    }

    /// The seed used for the `i`-th class.
    pub fn seed_of(&self, i: usize) -> u64 {
        if self.seeds.len() == 1 {
            self.seeds[0]
        } else {
            self.seeds[i]
        }
    }

    /// Sampling frequency of the ISO runs, `V / dx`, Hz.
    pub fn fs(&self) -> f64 {
        self.speed / self.dx
    }

    /// Checks every field; the error names the field and the problem.
    pub fn validate(&self) -> Result<(), Error> {
        let pos = |field: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(Error::Config {
                    field,
                    reason: format!("{v:?} must be finite and positive"),
                })
            }
        };
        pos("speed", self.speed)?;
        pos("length", self.length)?;
        pos("dx", self.dx)?;
        pos("stretch_length", self.stretch_length)?;
        pos("step_height", self.step_height)?;
        if self.step_height < MIN_STEP_HEIGHT {
            return Err(Error::Config {
                field: "step_height",
                reason: format!(
                    "{:?} m is below {MIN_STEP_HEIGHT:?} m: the step's force spectrum would underflow the figures' log axes",
                    self.step_height
                ),
            });
        }
        let intervals = self.length / self.dx;
        if !(2.0..=envsim_road::MAX_SAMPLES as f64 - 1.0).contains(&intervals) {
            return Err(Error::Config {
                field: "length",
                reason: format!(
                    "length/dx = {intervals:?} must be between 2 and 2^27 - 1 samples (about 1 GiB per array)"
                ),
            });
        }
        pos("verify_dx", self.verify_dx)?;
        if !(self.lead_in.is_finite() && self.lead_in >= 0.0) {
            return Err(Error::Config {
                field: "lead_in",
                reason: format!("{:?} must be finite and >= 0", self.lead_in),
            });
        }
        if self.classes.is_empty() {
            return Err(Error::Config {
                field: "classes",
                reason: "at least one ISO 8608 class is needed".into(),
            });
        }
        if !(self.seeds.len() == 1 || self.seeds.len() == self.classes.len()) {
            return Err(Error::Config {
                field: "seeds",
                reason: format!(
                    "give one seed for all classes or one per class ({} classes, {} seeds)",
                    self.classes.len(),
                    self.seeds.len()
                ),
            });
        }
        if !(1..=MAX_REALISATIONS).contains(&self.realisations) {
            return Err(Error::Config {
                field: "realisations",
                reason: format!(
                    "{} must be between 1 and {MAX_REALISATIONS}",
                    self.realisations
                ),
            });
        }
        for &a in &self.sine_amplitudes {
            pos("sine_amplitudes", a)?;
        }
        for &l in &self.sine_wavelengths {
            pos("sine_wavelengths", l)?;
        }
        if self.sine_amplitudes.is_empty() || self.sine_wavelengths.is_empty() {
            return Err(Error::Config {
                field: "sine_wavelengths",
                reason: "at least one sine amplitude and one wavelength are needed".into(),
            });
        }
        let fs = self.fs();
        if fs / 2.0 <= 120.0 {
            return Err(Error::Config {
                field: "dx",
                reason: format!(
                    "speed/dx = {fs:?} Hz: the force must be sampled above 240 Hz to see the tyre mode and the 60-100 Hz band"
                ),
            });
        }
        if self.lead_in >= self.length {
            return Err(Error::Config {
                field: "lead_in",
                reason: format!(
                    "{:?} m must be below the road length {:?} m",
                    self.lead_in, self.length
                ),
            });
        }
        let analysed = self.length - self.lead_in;
        let n = (analysed / self.dx) as usize;
        if self.nperseg < 16 || self.nperseg > n {
            return Err(Error::Config {
                field: "nperseg",
                reason: format!(
                    "{} must be between 16 and the {n} samples analysed per road (length - lead_in)",
                    self.nperseg
                ),
            });
        }
        if fs / self.nperseg as f64 > 5.0 {
            return Err(Error::Config {
                field: "nperseg",
                reason: format!(
                    "frequency resolution {:?} Hz is coarser than 5 Hz: the 10-19 Hz band needs finer bins",
                    fs / self.nperseg as f64
                ),
            });
        }
        if !self.stretch_start.is_finite() {
            return Err(Error::Config {
                field: "stretch_start",
                reason: format!("{:?} must be finite", self.stretch_start),
            });
        }
        if self.stretch_start < self.lead_in
            || self.stretch_start + self.stretch_length > self.length
        {
            return Err(Error::Config {
                field: "stretch_start",
                reason: format!(
                    "the stretch [{:?}, {:?}] m must lie within [lead_in, length] = [{:?}, {:?}] m",
                    self.stretch_start,
                    self.stretch_start + self.stretch_length,
                    self.lead_in,
                    self.length
                ),
            });
        }
        self.vehicle.validate().map_err(Error::Ring)?;
        Ok(())
    }
}

/// Parses a list of ISO 8608 class letters: `"B,D,F"`, `"BDF"` or `"b d f"`.
///
/// ```
/// use envsim::study::config::parse_classes;
/// use envsim::road::IsoClass;
/// assert_eq!(parse_classes("B,d F").unwrap(), vec![IsoClass::B, IsoClass::D, IsoClass::F]);
/// assert!(parse_classes("B,X").is_err());
/// ```
pub fn parse_classes(text: &str) -> Result<Vec<IsoClass>, Error> {
    let mut out = Vec::new();
    for ch in text.chars().filter(|c| !c.is_whitespace() && *c != ',') {
        let c: IsoClass = ch.to_string().parse().map_err(|_| Error::Config {
            field: "classes",
            reason: format!("'{ch}' is not an ISO 8608 class (A to H)"),
        })?;
        out.push(c);
    }
    if out.is_empty() {
        return Err(Error::Config {
            field: "classes",
            reason: format!("no class letter in '{text}'"),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_log_space_is_rounded() {
        StudyConfig::default().validate().unwrap();
        StudyConfig::reduced().validate().unwrap();
        let v = log_space(0.05, 10.0, 25);
        assert_eq!(v.len(), 25);
        assert_eq!(v[0], 0.05);
        assert_eq!(v[24], 10.0);
        assert!(v.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn bad_fields_are_named() {
        let c = StudyConfig {
            speed: -1.0,
            ..StudyConfig::default()
        };
        assert!(matches!(
            c.validate(),
            Err(Error::Config { field: "speed", .. })
        ));
        let c = StudyConfig {
            seeds: vec![1, 2],
            ..StudyConfig::default()
        };
        assert!(matches!(
            c.validate(),
            Err(Error::Config { field: "seeds", .. })
        ));
        let c = StudyConfig {
            dx: 0.1,
            ..StudyConfig::default()
        };
        assert!(matches!(
            c.validate(),
            Err(Error::Config { field: "dx", .. })
        ));
    }

    /// Every float field refuses NaN and ±inf by name (`stretch_start` let
    /// NaN through: the comparisons with NaN are all false), and the
    /// echoed value is short.
    #[test]
    fn every_float_field_refuses_non_finite_values() {
        type Set = fn(&mut StudyConfig, f64);
        let fields: [(&str, Set); 8] = [
            ("speed", |c, v| c.speed = v),
            ("length", |c, v| c.length = v),
            ("dx", |c, v| c.dx = v),
            ("lead_in", |c, v| c.lead_in = v),
            ("stretch_start", |c, v| c.stretch_start = v),
            ("stretch_length", |c, v| c.stretch_length = v),
            ("step_height", |c, v| c.step_height = v),
            ("verify_dx", |c, v| c.verify_dx = v),
        ];
        for (name, set) in fields {
            for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut c = StudyConfig::reduced();
                set(&mut c, v);
                let e = c.validate().expect_err(name);
                assert!(matches!(e, Error::Config { .. }), "{name} = {v:?}: {e}");
                assert!(e.to_string().len() < 300, "{name} = {v:?}: {e}");
            }
        }
    }

    #[test]
    fn thread_counts_are_checked_in_one_place_and_empty_out_is_refused() {
        for n in [0usize, 1025, 1 << 40, usize::MAX] {
            let e = crate::study::thread_pool(Some(n)).unwrap_err();
            assert!(
                matches!(
                    e,
                    Error::Config {
                        field: "threads",
                        ..
                    }
                ),
                "{n}: {e}"
            );
        }
        assert_eq!(
            crate::study::thread_pool(Some(3))
                .unwrap()
                .current_num_threads(),
            3
        );
        let e = crate::study::run(
            &StudyConfig::reduced(),
            std::path::Path::new(""),
            &[],
            &mut |_| {},
        )
        .unwrap_err();
        assert!(matches!(e, Error::Config { field: "out", .. }), "{e}");
    }
}

#[cfg(test)]
#[path = "realisations_tests.rs"]
mod realisations_tests;
