//! Vehicle parameters (SPEC §14): plain serde structs, presets, TOML.

use envsim_ringmodel::{TopKind, TyreParams};
use serde::{Deserialize, Serialize};

use crate::Error;

/// The names of the presets.
pub const PRESETS: &[&str] = &["sedan", "suv"];

/// The sprung body (`[body]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyParams {
    /// Sprung mass `m`, kg.
    pub mass: f64,
    /// Pitch inertia `I_θ` about the centre of mass, kg·m².
    pub i_pitch: f64,
    /// Roll inertia `I_φ` about the centre of mass, kg·m².
    pub i_roll: f64,
    /// Distance of the front axle ahead of the centre of mass, m.
    pub a: f64,
    /// Distance of the rear axle behind the centre of mass, m.
    pub b: f64,
    /// Front track width `T_f`, m.
    pub track_front: f64,
    /// Rear track width `T_r`, m.
    pub track_rear: f64,
}

/// One axle's suspension, per wheel (`[front]`, `[rear]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleParams {
    /// Suspension spring at the wheel, N/m.
    pub spring: f64,
    /// Suspension damper at the wheel, N·s/m.
    pub damper: f64,
    /// Unsprung mass of one wheel above the tyre's own masses (wheel, hub,
    /// brake, upright, part of the links), kg.
    pub unsprung_mass: f64,
    /// Anti-roll bar as a stiffness on the left–right travel difference,
    /// N/m (energy `½ k (s_l − s_r)²`); 0: none.
    #[serde(default)]
    pub anti_roll: f64,
}

/// The seat (`[seat]`, optional): a mass on a spring–damper at a body point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeatParams {
    /// Position ahead of the centre of mass, m.
    pub x: f64,
    /// Position left of the centre of mass, m.
    #[serde(default)]
    pub y: f64,
    /// Seat-and-occupant mass, kg.
    pub mass: f64,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N·s/m.
    pub damping: f64,
}

/// A named body point (`[[points]]`): the run adds its vertical
/// displacement `z_<name>` and acceleration `a_<name>`
/// ([`crate::VehicleRow::at_point`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointParams {
    /// Name: a lower-case letter, then lower-case letters, digits or `_`
    /// (at most 32 characters; not `body` or `seat`, whose columns exist).
    pub name: String,
    /// Position ahead of the centre of mass, m.
    pub x: f64,
    /// Position left of the centre of mass, m.
    #[serde(default)]
    pub y: f64,
}

impl PointParams {
    /// A point.
    pub fn new(name: impl Into<String>, x: f64, y: f64) -> Self {
        PointParams {
            name: name.into(),
            x,
            y,
        }
    }

    /// Checks a list of points: each name ([`PointParams::name`]), no name
    /// twice, finite coordinates ([`Error::InvalidPoint`],
    /// [`Error::InvalidParameter`] with the key `points.<name>.x`).
    pub fn validate_all(points: &[PointParams]) -> Result<(), Error> {
        for (i, p) in points.iter().enumerate() {
            let bad = |reason: &'static str| Error::InvalidPoint {
                name: p.name.clone(),
                reason,
            };
            let mut chars = p.name.chars();
            if !chars.next().is_some_and(|c| c.is_ascii_lowercase())
                || !chars.all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
            {
                return Err(bad(
                    "a point name is a lower-case letter, then lower-case letters, digits or _",
                ));
            }
            if p.name.len() > 32 {
                return Err(bad("a point name has at most 32 characters"));
            }
            if p.name == "body" || p.name == "seat" {
                return Err(bad(
                    "is taken: the columns a_body and a_seat exist (choose another name)",
                ));
            }
            if points[..i].iter().any(|q| q.name == p.name) {
                return Err(bad("is given twice"));
            }
            for (axis, value) in [("x", p.x), ("y", p.y)] {
                if !value.is_finite() {
                    return Err(Error::InvalidParameter {
                        key: format!("points.{}.{axis}", p.name),
                        value,
                        reason: "must be finite",
                    });
                }
            }
        }
        Ok(())
    }
}

/// The tyre of every wheel (`[tyre]`): a preset of `envsim-ringmodel`, a
/// parameter table as there, or a `.tir` file (mapped by the facade).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged, try_from = "toml::Table")]
pub enum TyreSpec {
    /// `preset = "tno-205-60-r15"`.
    Preset {
        /// The preset name.
        preset: String,
    },
    /// `tir = "FILE"` (resolved by the facade, not by this crate).
    Tir {
        /// The file.
        tir: String,
    },
    /// A full `envsim-ringmodel` table (fixed top: the tyre on its rim).
    Table(Box<TyreParams>),
}

impl TryFrom<toml::Table> for TyreSpec {
    type Error = String;

    /// `preset` or `tir` alone, else a tyre table, its error naming the key
    /// under `tyre.`.
    fn try_from(t: toml::Table) -> Result<Self, String> {
        let only = |key: &str| -> Result<String, String> {
            if t.len() != 1 {
                return Err(format!("[tyre] with `{key}` takes no other key"));
            }
            match &t[key] {
                toml::Value::String(s) => Ok(s.clone()),
                _ => Err(format!("tyre.{key}: expected a string")),
            }
        };
        if t.contains_key("preset") {
            return Ok(TyreSpec::Preset {
                preset: only("preset")?,
            });
        }
        if t.contains_key("tir") {
            return Ok(TyreSpec::Tir { tir: only("tir")? });
        }
        TyreParams::deserialize(t)
            .map(|p| TyreSpec::Table(Box::new(p)))
            .map_err(|e| format!("tyre: {}", e.message().replace('\n', " ")))
    }
}

/// A complete vehicle parameter set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    /// Free-text name.
    #[serde(default)]
    pub name: String,
    /// The body.
    pub body: BodyParams,
    /// The front suspension.
    pub front: AxleParams,
    /// The rear suspension.
    pub rear: AxleParams,
    /// The seat (none when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seat: Option<SeatParams>,
    /// The tyre.
    pub tyre: TyreSpec,
    /// Named body points (`[[points]]`; none when absent).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub points: Vec<PointParams>,
}

impl VehicleParams {
    /// Preset `sedan`: a mid-size passenger car, with values chosen to give
    /// the published typical ranges — body natural frequency 1–1.5 Hz for
    /// comfort (Audi self-study programme 242, "Definitions"), body heave
    /// ≈ 1.75 Hz and wheel hop 10–15 Hz measured on cars (TRL report SR12,
    /// trl.co.uk/reports/SR12 UC): sprung mass 1300 kg,
    /// `a` = 1.1 m, `b` = 1.6 m (front-heavy, L = 2.7 m), `I_θ` = 1800 kg·m²,
    /// `I_φ` = 450 kg·m², tracks 1.55/1.54 m; springs 28/24 kN/m, dampers
    /// 2.2/2.0 kN·s/m per wheel; unsprung 35/32 kg plus the tyre's belt; bars
    /// 12/4 kN/m; the TNO 205/60 R15 tyre. Choices, not a measured car.
    pub fn sedan() -> Self {
        VehicleParams {
            name: "sedan".into(),
            body: BodyParams {
                mass: 1300.0,
                i_pitch: 1800.0,
                i_roll: 450.0,
                a: 1.1,
                b: 1.6,
                track_front: 1.55,
                track_rear: 1.54,
            },
            front: AxleParams {
                spring: 28_000.0,
                damper: 2_200.0,
                unsprung_mass: 35.0,
                anti_roll: 12_000.0,
            },
            rear: AxleParams {
                spring: 24_000.0,
                damper: 2_000.0,
                unsprung_mass: 32.0,
                anti_roll: 4_000.0,
            },
            seat: None,
            tyre: TyreSpec::Preset {
                preset: "tno-205-60-r15".into(),
            },
            points: Vec::new(),
        }
    }

    /// Preset `suv`: a heavier, taller car (same sources and caveat as
    /// [`VehicleParams::sedan`]): 2000 kg, `a` = 1.35 m, `b` = 1.5 m,
    /// `I_θ` = 3600, `I_φ` = 900 kg·m², tracks 1.65 m; springs 45/42 kN/m,
    /// dampers 3.5/3.2 kN·s/m; unsprung 55/52 kg; bars 20/8 kN/m; TNO tyre.
    pub fn suv() -> Self {
        VehicleParams {
            name: "suv".into(),
            body: BodyParams {
                mass: 2000.0,
                i_pitch: 3600.0,
                i_roll: 900.0,
                a: 1.35,
                b: 1.5,
                track_front: 1.65,
                track_rear: 1.65,
            },
            front: AxleParams {
                spring: 45_000.0,
                damper: 3_500.0,
                unsprung_mass: 55.0,
                anti_roll: 20_000.0,
            },
            rear: AxleParams {
                spring: 42_000.0,
                damper: 3_200.0,
                unsprung_mass: 52.0,
                anti_roll: 8_000.0,
            },
            seat: None,
            tyre: TyreSpec::Preset {
                preset: "tno-205-60-r15".into(),
            },
            points: Vec::new(),
        }
    }

    /// A preset by name ([`PRESETS`]).
    pub fn preset(name: &str) -> Result<Self, Error> {
        match name {
            "sedan" => Ok(Self::sedan()),
            "suv" => Ok(Self::suv()),
            _ => Err(Error::UnknownPreset { name: name.into() }),
        }
    }

    /// Reads TOML (unknown keys refused); the error names line and column.
    pub fn from_toml_str(text: &str) -> Result<Self, Error> {
        toml::from_str(text).map_err(|e| {
            let (line, column) = match e.span() {
                Some(sp) => {
                    let before = &text[..sp.start.min(text.len())];
                    let line = before.matches('\n').count() + 1;
                    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
                    (line, col)
                }
                None => (0, 0),
            };
            Error::Toml {
                line,
                column,
                message: e.message().replace('\n', " "),
            }
        })
    }

    /// Writes TOML.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("vehicle parameters serialise")
    }

    /// The tyre parameters of the spec (a preset or a table).
    pub fn tyre_params(&self) -> Result<TyreParams, Error> {
        match &self.tyre {
            TyreSpec::Preset { preset } => TyreParams::preset(preset).map_err(|e| Error::Tyre {
                wheel: "tyre.preset".into(),
                source: e,
            }),
            TyreSpec::Tir { tir } => Err(Error::TirHere { file: tir.clone() }),
            TyreSpec::Table(p) => {
                if p.top.kind != TopKind::Fixed {
                    return Err(Error::InvalidParameter {
                        key: "tyre.top.kind".into(),
                        value: f64::NAN,
                        reason: "the tyre of a vehicle hangs below its suspension: use kind = \"fixed\" (the tyre on its rim)",
                    });
                }
                Ok((**p).clone())
            }
        }
    }

    /// Checks every number, naming the key.
    pub fn validate(&self) -> Result<(), Error> {
        let b = &self.body;
        let pos = [
            ("body.mass", b.mass),
            ("body.i_pitch", b.i_pitch),
            ("body.i_roll", b.i_roll),
            ("body.a", b.a),
            ("body.b", b.b),
            ("body.track_front", b.track_front),
            ("body.track_rear", b.track_rear),
            ("front.spring", self.front.spring),
            ("front.unsprung_mass", self.front.unsprung_mass),
            ("rear.spring", self.rear.spring),
            ("rear.unsprung_mass", self.rear.unsprung_mass),
        ];
        for (key, value) in pos {
            if !(value.is_finite() && value > 0.0) {
                return Err(Error::InvalidParameter {
                    key: key.into(),
                    value,
                    reason: "must be a finite number > 0",
                });
            }
        }
        let nonneg = [
            ("front.damper", self.front.damper),
            ("front.anti_roll", self.front.anti_roll),
            ("rear.damper", self.rear.damper),
            ("rear.anti_roll", self.rear.anti_roll),
        ];
        for (key, value) in nonneg {
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::InvalidParameter {
                    key: key.into(),
                    value,
                    reason: "must be a finite number >= 0",
                });
            }
        }
        if let Some(s) = &self.seat {
            for (key, value, min) in [
                ("seat.mass", s.mass, f64::MIN_POSITIVE),
                ("seat.stiffness", s.stiffness, f64::MIN_POSITIVE),
                ("seat.damping", s.damping, 0.0),
            ] {
                if !(value.is_finite() && value >= min) {
                    return Err(Error::InvalidParameter {
                        key: key.into(),
                        value,
                        reason: "must be a finite number (> 0; damping >= 0)",
                    });
                }
            }
            for (key, value) in [("seat.x", s.x), ("seat.y", s.y)] {
                if !value.is_finite() {
                    return Err(Error::InvalidParameter {
                        key: key.into(),
                        value,
                        reason: "must be finite",
                    });
                }
            }
        }
        PointParams::validate_all(&self.points)
    }
}
