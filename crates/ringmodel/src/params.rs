//! Parameters of the vertical chain: plain serde structs, named presets, TOML.
//!
//! A parameter set describes the chain top to bottom:
//!
//! ```text
//!   [top: fixed axle | free]
//!     link 0 (k, c of mass[0])   -- only with a fixed top
//!   mass[0]
//!     link 1 (k, c of mass[1])
//!   mass[1]
//!     ...
//!   mass[n-1]
//!     contact link (contact.k, contact.k_cr, contact.c): pushes, never pulls
//!   road w(t)
//! ```
//!
//! Each `[[mass]]` entry carries the spring–damper link *above* it. With a
//! free top (quarter car) the first mass has no link above it and its `k`, `c`
//! must be zero (or left out).

use serde::{Deserialize, Serialize};

use crate::Error;
use crate::law::VerticalLaw;

/// Most masses a chain may have (the state is kept in fixed-size arrays).
pub const MAX_MASSES: usize = 6;

/// Gravity used by the presets, m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

/// The names of the presets, the default first.
pub const PRESETS: &[&str] = &["tno-205-60-r15", "quarter-car", "seed"];

/// TNO 205/60 R15 (MF-Swift 6.2 example property file, public) figures used by
/// the presets.
pub mod tno {
    /// Belt mass `BELT_MASS`, kg.
    pub const BELT_MASS: f64 = 7.698;
    /// Total tyre mass `MASS`, kg.
    pub const TYRE_MASS: f64 = 9.3;
    /// Vertical stiffness `VERTICAL_STIFFNESS` (`Cz`), N/m.
    pub const VERTICAL_STIFFNESS: f64 = 209_651.5;
    /// Vertical damping `VERTICAL_DAMPING`, N·s/m.
    pub const VERTICAL_DAMPING: f64 = 50.0;
    /// Belt vertical (in-plane translational) mode with the rim held, `FREQ_LONG`, Hz.
    pub const FREQ_LONG: f64 = 76.63;
    /// Damping ratio of that mode, `DAMP_LONG`.
    pub const DAMP_LONG: f64 = 0.04881;
    /// Nominal wheel load `FNOMIN`, N.
    pub const FNOMIN: f64 = crate::law::DEFAULT_FNOMIN;

    /// Sidewall stiffness `k_bz = m_b (2π FREQ_LONG)²`, N/m (≈ 1.785e6).
    pub fn sidewall_stiffness() -> f64 {
        let w = 2.0 * std::f64::consts::PI * FREQ_LONG;
        BELT_MASS * w * w
    }

    /// Sidewall damping `c_bz = 2 DAMP_LONG sqrt(k_bz m_b)`, N·s/m (≈ 362).
    pub fn sidewall_damping() -> f64 {
        2.0 * DAMP_LONG * (sidewall_stiffness() * BELT_MASS).sqrt()
    }

    /// Residual stiffness `k_vr = 1 / (1/Cz − 1/k_bz)`, N/m (≈ 2.38e5): in series
    /// with the sidewall it gives the tyre's total vertical stiffness `Cz`.
    pub fn residual_stiffness() -> f64 {
        1.0 / (1.0 / VERTICAL_STIFFNESS - 1.0 / sidewall_stiffness())
    }
}

/// How the top of the chain is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TopKind {
    /// An axle held at a fixed height (cleat or drum test rig). The static
    /// wheel load is the parameter [`TopParams::static_load`].
    Fixed,
    /// A free sprung mass (quarter car): the first mass has nothing above it
    /// and the static load is the total weight of the chain.
    Free,
}

/// The top of the chain (`[top]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TopParams {
    /// `kind = "fixed"` or `"free"`.
    pub kind: TopKind,
    /// Static wheel load with a fixed top, N (the contact force at rest on a
    /// flat road). Required with `kind = "fixed"`, not allowed with `"free"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub static_load: Option<f64>,
}

/// One point mass and the link above it (`[[mass]]` array of tables).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassParams {
    /// Short stable name, used in output columns (`z_<name>`): lower-case
    /// letters, digits and `_`, e.g. `body`, `rim`, `belt`, `tread`.
    pub name: String,
    /// Mass, kg (> 0).
    pub mass: f64,
    /// Stiffness of the link above this mass, N/m (≥ 0; 0 for the first mass
    /// of a free top).
    #[serde(default)]
    pub k: f64,
    /// Damping of the link above this mass, N·s/m (≥ 0; 0 for the first mass
    /// of a free top).
    #[serde(default)]
    pub c: f64,
}

/// The lowest link, between the last mass and the road (`[contact]` table).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParams {
    /// Vertical (radial) residual stiffness `k_vr`, N/m (> 0).
    pub k: f64,
    /// Circumferential residual stiffness `k_cr`, N/m (≥ 0). With road slope
    /// `α = atan(β)` the link stiffness is `k cos²α + k_cr sin²α`. Defaults to
    /// `k` (an isotropic residual spring: the slope then only tilts the force).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_cr: Option<f64>,
    /// Damping of the link, N·s/m (≥ 0).
    #[serde(default)]
    pub c: f64,
}

/// A complete parameter set of the vertical chain model.
///
/// Read from TOML with [`TyreParams::from_toml_str`] (unknown keys are
/// refused), written with [`TyreParams::to_toml_string`]. Validate with
/// [`TyreParams::validate`] (building a [`crate::Model`] does it).
///
/// ```
/// use envsim_ringmodel::TyreParams;
/// let p = TyreParams::tno_205_60_r15();
/// let text = p.to_toml_string();
/// let back = TyreParams::from_toml_str(&text).unwrap();
/// assert_eq!(p, back);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TyreParams {
    /// Free-text name of the set (informational).
    #[serde(default)]
    pub name: String,
    /// Gravitational acceleration, m/s² (≥ 0). Default 9.81.
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    /// How the top of the chain is held.
    pub top: TopParams,
    /// The masses, top to bottom (1 to [`MAX_MASSES`]).
    #[serde(rename = "mass")]
    pub masses: Vec<MassParams>,
    /// The contact (lowest) link.
    pub contact: ContactParams,
    /// The MF 6.1/6.2 vertical law of the contact spring (`[vertical]`
    /// table; absent: the linear spring `contact.k`). See [`VerticalLaw`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical: Option<VerticalLaw>,
}

fn default_gravity() -> f64 {
    STANDARD_GRAVITY
}

impl Default for TyreParams {
    fn default() -> Self {
        Self::tno_205_60_r15()
    }
}

/// The TNO 205/60 R15 belt on its sidewall (see [`tno`]).
fn tno_belt() -> MassParams {
    MassParams {
        name: "belt".into(),
        mass: tno::BELT_MASS,
        k: tno::sidewall_stiffness(),
        c: tno::sidewall_damping(),
    }
}

/// The TNO 205/60 R15 residual (belt-road) spring and damper (see [`tno`]).
fn tno_contact() -> ContactParams {
    ContactParams {
        k: tno::residual_stiffness(),
        k_cr: None,
        c: tno::VERTICAL_DAMPING,
    }
}

impl TyreParams {
    /// Preset `tno-205-60-r15` (the default): the rim held at a fixed axle
    /// height (a test rig), the belt on the sidewall, the residual spring to the
    /// road; static load `FNOMIN` = 4000 N.
    ///
    /// From the public TNO 205/60 R15 MF-Swift 6.2 example file: belt mass
    /// 7.698 kg; `k_bz = m_b (2π·76.63 Hz)² ≈ 1.785e6 N/m`,
    /// `c_bz = 2·0.04881·sqrt(k_bz m_b) ≈ 362 N·s/m` (the belt mode with the
    /// rim held, `FREQ_LONG`/`DAMP_LONG`); `k_vr = 1/(1/Cz − 1/k_bz) ≈ 2.38e5
    /// N/m` with `Cz = 209651.5 N/m` so the series stiffness is `Cz`; contact
    /// damping `VERTICAL_DAMPING` = 50 N·s/m. In contact the belt mode is at
    /// ≈ 81.6 Hz (the sidewall and the residual spring act in parallel on
    /// the belt).
    pub fn tno_205_60_r15() -> Self {
        TyreParams {
            name: "tno-205-60-r15".into(),
            gravity: STANDARD_GRAVITY,
            top: TopParams {
                kind: TopKind::Fixed,
                static_load: Some(tno::FNOMIN),
            },
            masses: vec![tno_belt()],
            contact: tno_contact(),
            vertical: None,
        }
    }

    /// Preset `quarter-car`: a quarter body (370 kg) on a suspension (22 kN/m,
    /// 1.5 kN·s/m), the rim/unsprung mass (30 kg: wheel, hub, brake, upright and
    /// half the links), and the TNO 205/60 R15 tyre of
    /// [`TyreParams::tno_205_60_r15`] (belt on the sidewall, residual spring).
    ///
    /// Suspension values are mid-range of those in common use (15–30 kN/m,
    /// 1–3 kN·s/m); the body mass is chosen so that the static wheel load,
    /// `(370 + 30 + 7.698) kg · 9.81 m/s² ≈ 3999.5 N`, is the tyre's
    /// nominal load `FNOMIN`.
    pub fn quarter_car() -> Self {
        TyreParams {
            name: "quarter-car".into(),
            gravity: STANDARD_GRAVITY,
            top: TopParams {
                kind: TopKind::Free,
                static_load: None,
            },
            masses: vec![
                MassParams {
                    name: "body".into(),
                    mass: 370.0,
                    k: 0.0,
                    c: 0.0,
                },
                MassParams {
                    name: "rim".into(),
                    mass: 30.0,
                    k: 22_000.0,
                    c: 1_500.0,
                },
                tno_belt(),
            ],
            contact: tno_contact(),
            vertical: None,
        }
    }

    /// Preset `seed`: the seed paper's structure (Zetola & Marczak, eqs. 2–4):
    /// below a fixed car, the wheel on the axle link (`k_zaxis`), the rigid
    /// ring (belt) on the sidewall (`k_ztire`), the tread on the residual
    /// spring (`k_vr`, `c_vr`), and the tread–road contact carrying the slope
    /// coupling (`k cos²α + k_cr sin²α`, force `F cos α`). Static load 2500 N
    /// (the paper's eq. 8 load).
    ///
    /// The paper prints no numbers; these are documented choices that give
    /// its first mode, 77.7 Hz (here ≈ 77.7 Hz, see `envsim modes --preset
    /// seed`): the TNO tyre mass split into the bead/sidewall part on the wheel
    /// side (9.3 − 7.698 = 1.602 kg) added to a 12 kg wheel, a 7.198 kg ring
    /// and a 0.5 kg tread block; a stiff axle link (hub bearing and upright,
    /// 1.0e7 N/m, 500 N·s/m); the TNO sidewall damping; the TNO residual
    /// spring and damping between ring and tread; a stiff tread–road contact
    /// (tread rubber, 2.0e6 N/m, 100 N·s/m) with `k_cr` = 1.0e6 N/m; the
    /// sidewall stiffness tuned to place the first mode at 77.7 Hz.
    pub fn seed() -> Self {
        TyreParams {
            name: "seed".into(),
            gravity: STANDARD_GRAVITY,
            top: TopParams {
                kind: TopKind::Fixed,
                static_load: Some(2500.0),
            },
            masses: vec![
                MassParams {
                    name: "wheel".into(),
                    mass: 12.0 + (tno::TYRE_MASS - tno::BELT_MASS),
                    k: 1.0e7,
                    c: 500.0,
                },
                MassParams {
                    name: "ring".into(),
                    mass: 7.198,
                    k: SEED_SIDEWALL_K,
                    c: tno::sidewall_damping(),
                },
                MassParams {
                    name: "tread".into(),
                    mass: 0.5,
                    k: tno::residual_stiffness(),
                    c: tno::VERTICAL_DAMPING,
                },
            ],
            contact: ContactParams {
                k: 2.0e6,
                k_cr: Some(1.0e6),
                c: 100.0,
            },
            vertical: None,
        }
    }

    /// A preset by name (see [`PRESETS`]).
    ///
    /// ```
    /// let p = envsim_ringmodel::TyreParams::preset("quarter-car").unwrap();
    /// assert_eq!(p.masses.len(), 3);
    /// assert!(envsim_ringmodel::TyreParams::preset("nope").is_err());
    /// ```
    pub fn preset(name: &str) -> Result<Self, Error> {
        match name {
            "tno-205-60-r15" | "tno" | "default" => Ok(Self::tno_205_60_r15()),
            "quarter-car" => Ok(Self::quarter_car()),
            "seed" => Ok(Self::seed()),
            _ => Err(Error::UnknownPreset {
                name: name.to_string(),
            }),
        }
    }

    /// The largest parameter file read, bytes (1 MiB; a parameter set is a
    /// few hundred bytes): a larger file, or a stream such as `/dev/zero`
    /// that goes on past it, is refused before more is read.
    pub const MAX_FILE_BYTES: u64 = 1 << 20;

    /// Parses a TOML parameter file and validates it. Unknown keys, missing
    /// keys and wrong types are refused with the TOML parser's message (it
    /// names the key, line and column); out-of-range values with
    /// [`Error::InvalidParameter`] naming the key.
    pub fn from_toml_str(text: &str) -> Result<Self, Error> {
        let p: TyreParams = toml::from_str(text).map_err(|e| {
            let at = e.span().map_or(0, |s| s.start).min(text.len());
            let before = text.get(..at).unwrap_or(text);
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            // One line: the parser's message without its source excerpt,
            // control characters escaped, at most ~200 bytes.
            let mut message: String = e
                .message()
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ")
                .chars()
                .map(|c| if c.is_control() { '?' } else { c })
                .take(200)
                .collect();
            if message.is_empty() {
                message = "cannot read".to_string();
            }
            // The line at fault names the key: `(at: mass = "heavy")`.
            let src: String = text.lines().nth(line - 1).unwrap_or("").trim().to_string();
            if !src.is_empty() {
                message = format!("{message} (at {})", envsim_formats::quote(&src));
            }
            Error::Toml {
                line,
                column,
                message,
            }
        })?;
        p.validate()?;
        Ok(p)
    }

    /// Reads and validates a TOML parameter file (see
    /// [`TyreParams::from_toml_str`]). A file that cannot be read gives
    /// [`Error::ReadFile`] (with the I/O error's kind, so callers can tell a
    /// missing file apart); invalid content gives [`Error::InFile`] naming the
    /// path around the parser's or the validation's error.
    ///
    /// ```
    /// use envsim_ringmodel::{Error, TyreParams};
    /// let e = TyreParams::from_toml_path("no/such/file.toml").unwrap_err();
    /// assert!(matches!(e, Error::ReadFile { kind: std::io::ErrorKind::NotFound, .. }));
    /// ```
    pub fn from_toml_path(path: impl AsRef<std::path::Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        let text = read_parameter_file(path).map_err(|e| Error::ReadFile {
            path: path.to_path_buf(),
            kind: e.kind(),
            os_code: e.raw_os_error(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text).map_err(|e| Error::InFile {
            path: path.to_path_buf(),
            error: Box::new(e),
        })
    }

    /// The parameter set as TOML (reads back with [`TyreParams::from_toml_str`]
    /// to the same values).
    pub fn to_toml_string(&self) -> String {
        // Serialising plain structs of numbers and strings cannot fail.
        toml::to_string(self).unwrap_or_default()
    }

    /// The static contact force on a flat road, N: the fixed top's
    /// `static_load`, or the total weight with a free top.
    pub fn static_load(&self) -> f64 {
        match self.top.kind {
            TopKind::Fixed => self.top.static_load.unwrap_or(f64::NAN),
            TopKind::Free => self.gravity * self.masses.iter().map(|m| m.mass).sum::<f64>(),
        }
    }

    /// The circumferential residual stiffness in use (`k_cr`, or `k` when not given).
    pub fn k_cr(&self) -> f64 {
        self.contact.k_cr.unwrap_or(self.contact.k)
    }

    /// The rim node of the chain (`None`: the fixed axle), by
    /// [`crate::VerticalLaw::rim`] or its default.
    pub(crate) fn rim_node(&self) -> Result<Option<usize>, Error> {
        let params = self;
        let masses = &params.masses;
        let fixed = params.top.kind == TopKind::Fixed;
        let named = |name: &str| masses.iter().position(|m| m.name == name);
        let given = params.vertical.as_ref().and_then(|v| v.rim.as_deref());
        match given {
            Some(name) => match named(name) {
                Some(i) => Ok(Some(i)),
                None if name == "axle" && fixed => Ok(None),
                None => Err(Error::InvalidParameter {
                    key: "vertical.rim".into(),
                    value: f64::NAN,
                    reason: "names no mass of the chain (nor \"axle\" with a fixed top)",
                }),
            },
            None => Ok(named("rim").or_else(|| named("wheel")).or({
                let n = masses.len();
                if n >= 2 {
                    Some(n - 2)
                } else if fixed {
                    None
                } else {
                    Some(0)
                }
            })),
        }
    }

    /// Compliance of the links between the rim node and the contact link
    /// (the sidewall in series), m/N (`rim`: [`TyreParams::rim_node`]).
    pub(crate) fn sidewall_compliance(&self, rim: Option<usize>) -> f64 {
        let first = rim.map_or(0, |r| r + 1);
        self.masses[first..].iter().map(|m| 1.0 / m.k).sum()
    }

    /// Checks every value; the error names the key (`mass[1].k`, `contact.c`, ...).
    pub fn validate(&self) -> Result<(), Error> {
        fn check(key: String, value: f64, positive: bool) -> Result<(), Error> {
            if !value.is_finite() {
                return Err(Error::InvalidParameter {
                    key,
                    value,
                    reason: "must be finite",
                });
            }
            if positive && value <= 0.0 {
                return Err(Error::InvalidParameter {
                    key,
                    value,
                    reason: "must be > 0",
                });
            }
            if value < 0.0 {
                return Err(Error::InvalidParameter {
                    key,
                    value,
                    reason: "must be >= 0",
                });
            }
            Ok(())
        }
        check("gravity".into(), self.gravity, false)?;
        let n = self.masses.len();
        if n == 0 || n > MAX_MASSES {
            return Err(Error::InvalidParameter {
                key: "mass".into(),
                value: n as f64,
                reason: "the chain needs between 1 and 6 masses",
            });
        }
        match self.top.kind {
            TopKind::Fixed => match self.top.static_load {
                Some(f) => check("top.static_load".into(), f, true)?,
                None => {
                    return Err(Error::InvalidParameter {
                        key: "top.static_load".into(),
                        value: f64::NAN,
                        reason: "is required with kind = \"fixed\"",
                    });
                }
            },
            TopKind::Free => {
                if let Some(f) = self.top.static_load {
                    return Err(Error::InvalidParameter {
                        key: "top.static_load".into(),
                        value: f,
                        reason: "is not allowed with kind = \"free\" (the load is the total weight)",
                    });
                }
                if self.gravity <= 0.0 {
                    return Err(Error::InvalidParameter {
                        key: "gravity".into(),
                        value: self.gravity,
                        reason: "must be > 0 with a free top (it sets the static load)",
                    });
                }
            }
        }
        for (i, m) in self.masses.iter().enumerate() {
            let ok_name = !m.name.is_empty()
                && m.name.len() <= 32
                && m.name
                    .bytes()
                    .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_');
            if !ok_name {
                return Err(Error::InvalidName {
                    key: format!("mass[{i}].name"),
                    name: m.name.clone(),
                });
            }
            if self.masses[..i].iter().any(|o| o.name == m.name) {
                return Err(Error::DuplicateName {
                    key: format!("mass[{i}].name"),
                    name: m.name.clone(),
                });
            }
            check(format!("mass[{i}].mass"), m.mass, true)?;
            check(format!("mass[{i}].k"), m.k, false)?;
            check(format!("mass[{i}].c"), m.c, false)?;
            if i == 0 && self.top.kind == TopKind::Free && (m.k != 0.0 || m.c != 0.0) {
                return Err(Error::InvalidParameter {
                    key: if m.k != 0.0 {
                        "mass[0].k".into()
                    } else {
                        "mass[0].c".into()
                    },
                    value: if m.k != 0.0 { m.k } else { m.c },
                    reason: "must be 0: with a free top the first mass has no link above it",
                });
            }
            if i > 0 && m.k == 0.0 {
                return Err(Error::InvalidParameter {
                    key: format!("mass[{i}].k"),
                    value: m.k,
                    reason: "must be > 0: the chain would come apart",
                });
            }
        }
        check("contact.k".into(), self.contact.k, true)?;
        if let Some(kcr) = self.contact.k_cr {
            check("contact.k_cr".into(), kcr, false)?;
        }
        check("contact.c".into(), self.contact.c, false)?;
        if let Some(v) = &self.vertical {
            // the law's Cz: the tyre's series stiffness, rim to road
            let q = self.sidewall_compliance(self.rim_node()?);
            let cz = if q == 0.0 {
                self.contact.k
            } else {
                1.0 / (q + 1.0 / self.contact.k)
            };
            v.validate(cz)?;
        }
        Ok(())
    }
}

/// Sidewall stiffness of the `seed` preset, N/m, tuned so that its first
/// in-contact mode sits at the paper's 77.7 Hz.
const SEED_SIDEWALL_K: f64 = 1.932e6;

/// The whole of a parameter file (TOML) of at most
/// [`TyreParams::MAX_FILE_BYTES`] bytes, as UTF-8: a larger file, or a stream
/// such as `/dev/zero` that goes on past it, is refused
/// ([`std::io::ErrorKind::FileTooLarge`]) before more is read. The one bound
/// of every TOML parameter file envsim reads (the tyre's, the vehicle's).
pub fn read_parameter_file(path: &std::path::Path) -> std::io::Result<String> {
    use std::io::Read;
    let max = TyreParams::MAX_FILE_BYTES;
    let too_large = || {
        std::io::Error::new(
            std::io::ErrorKind::FileTooLarge,
            format!("larger than {max} bytes (the most read for a parameter file)"),
        )
    };
    let f = std::fs::File::open(path)?;
    if f.metadata().is_ok_and(|m| m.is_file() && m.len() > max) {
        return Err(too_large());
    }
    let mut bytes = Vec::new();
    f.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(too_large());
    }
    String::from_utf8(bytes).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}
