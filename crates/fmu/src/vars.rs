//! The one table of the FMU's variables ([`VARIABLES`], SPEC §15) and the
//! `modelDescription.xml` generated from it ([`model_description`]): the
//! instance reads and writes its values by the table's value references,
//! so there is no second list to keep in step.

use crate::Error;

/// The type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// `fmi2Real`.
    Real,
    /// `fmi2Integer`.
    Integer,
    /// `fmi2Boolean`.
    Boolean,
    /// `fmi2String`.
    String,
}

impl Kind {
    /// The element name in the description (`Real`, `Integer`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
            Kind::Boolean => "Boolean",
            Kind::String => "String",
        }
    }
}

/// The causality of a variable (FMI 2.0 §2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the host before initialisation, fixed afterwards.
    Parameter,
    /// Computed at initialisation from the parameters and initial inputs.
    CalculatedParameter,
    /// Set by the host at every communication point.
    Input,
    /// Computed by the FMU.
    Output,
}

impl Causality {
    /// The attribute value (`parameter`, `input`, ...).
    pub fn name(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// A start value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A real.
    Real(f64),
    /// An integer.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// A string.
    String(String),
}

impl Value {
    pub(crate) fn kind(&self) -> Kind {
        match self {
            Value::Real(_) => Kind::Real,
            Value::Integer(_) => Kind::Integer,
            Value::Boolean(_) => Kind::Boolean,
            Value::String(_) => Kind::String,
        }
    }
}

/// A start value in the table (`'static`, so the table is a constant).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Start {
    /// A real.
    Real(f64),
    /// A Boolean.
    Boolean(bool),
    /// A string.
    String(&'static str),
    /// No start value (outputs and calculated parameters: computed).
    Computed,
}

/// One variable of the FMU; its value reference is its index in [`VARIABLES`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    /// The name (SPEC §15).
    pub name: &'static str,
    /// Its type.
    pub kind: Kind,
    /// Its causality.
    pub causality: Causality,
    /// The SI unit (`None`: dimensionless or not a real).
    pub unit: Option<&'static str>,
    /// The start value.
    pub start: Start,
    /// What it is.
    pub description: &'static str,
}

const fn v(
    name: &'static str,
    kind: Kind,
    causality: Causality,
    unit: Option<&'static str>,
    start: Start,
    description: &'static str,
) -> Variable {
    Variable {
        name,
        kind,
        causality,
        unit,
        start,
        description,
    }
}

use Causality::{CalculatedParameter as Calc, Input, Output, Parameter};
use Kind::{Boolean, Integer, Real, String as Str};

/// The FMU's variables (value reference = index): parameters, inputs,
/// outputs, SPEC §15; axes: x forward along the road, z up.
pub const VARIABLES: &[Variable] = &[
    v(
        "road",
        Str,
        Parameter,
        None,
        Start::String(""),
        "road file: a name in resources/ or an absolute path (.csv with x,z columns, .crg, .rdf)",
    ),
    v(
        "v_lateral",
        Real,
        Parameter,
        Some("m"),
        Start::Real(0.0),
        "lateral position of the wheel on a .crg or .rdf road (> 0 left)",
    ),
    v(
        "model",
        Str,
        Parameter,
        None,
        Start::String("dec"),
        "envelope model: scp, rwf, dec, or dec3d on a .crg grid road",
    ),
    v(
        "tyre",
        Str,
        Parameter,
        None,
        Start::String("tno-205-60-r15"),
        "tyre: a .tir or TOML file (in resources/ or absolute) or a preset name",
    ),
    v(
        "integrator",
        Str,
        Parameter,
        None,
        Start::String("rk4"),
        "integrator of the belt states: rk4 or implicit (trapezoidal)",
    ),
    v(
        "in_plane",
        Boolean,
        Parameter,
        None,
        Start::Boolean(false),
        "the in-plane ring: fx, my, omega (false: the vertical ring)",
    ),
    v(
        "x",
        Real,
        Input,
        Some("m"),
        Start::Real(0.0),
        "wheel centre position along the road (the road's own x)",
    ),
    v(
        "vx",
        Real,
        Input,
        Some("m/s"),
        Start::Real(0.0),
        "wheel centre forward velocity (the in-plane ring's speed V: >= 0, read each step)",
    ),
    v(
        "z",
        Real,
        Input,
        Some("m"),
        Start::Real(0.0),
        "wheel centre height above the road's datum (z_static: at rest)",
    ),
    v(
        "vz",
        Real,
        Input,
        Some("m/s"),
        Start::Real(0.0),
        "wheel centre vertical velocity (up)",
    ),
    v(
        "omega",
        Real,
        Input,
        Some("rad/s"),
        Start::Real(0.0),
        "spin rate of the rim, positive rolling forward (drives the in-plane ring's rim; the vertical ring does not read it)",
    ),
    v(
        "fz",
        Real,
        Output,
        Some("N"),
        Start::Computed,
        "vertical force of the tyre on the wheel centre, up (a fixed-axle run's f_axle)",
    ),
    v(
        "fx",
        Real,
        Output,
        Some("N"),
        Start::Computed,
        "longitudinal force of the tyre on the wheel centre, forward (the in-plane run's f_axle_x; 0 for the vertical ring)",
    ),
    v(
        "my",
        Real,
        Output,
        Some("N.m"),
        Start::Computed,
        "spin moment of the tyre on the rim, positive spinning it forward (the sidewall's wind-up torque; 0 for the vertical ring)",
    ),
    v(
        "w",
        Real,
        Output,
        Some("m"),
        Start::Computed,
        "effective road height under the wheel",
    ),
    v(
        "beta",
        Real,
        Output,
        None,
        Start::Computed,
        "effective road slope dw/dx under the wheel",
    ),
    v(
        "deflection",
        Real,
        Output,
        Some("m"),
        Start::Computed,
        "tyre deflection: effective road plus unloaded radius minus rim centre height",
    ),
    v(
        "contact",
        Integer,
        Output,
        None,
        Start::Computed,
        "1 while the tyre touches the road, 0 in the air",
    ),
    v(
        "z_static",
        Real,
        Calc,
        Some("m"),
        Start::Computed,
        "static ride height: the wheel centre height at rest at the initial x",
    ),
    v(
        "omega_free",
        Real,
        Calc,
        Some("rad/s"),
        Start::Computed,
        "free-rolling spin rate at the initial x and vx (in-plane ring; 0 for the vertical ring)",
    ),
];

/// The value reference of `name` in [`VARIABLES`] (a compile-time constant).
pub const fn index(name: &str) -> usize {
    let mut i = 0;
    while i < VARIABLES.len() {
        let a = VARIABLES[i].name.as_bytes();
        let b = name.as_bytes();
        if a.len() == b.len() {
            let mut j = 0;
            while j < a.len() && a[j] == b[j] {
                j += 1;
            }
            if j == a.len() {
                return i;
            }
        }
        i += 1;
    }
    panic!("no such variable")
}

/// The variable table as Markdown (docs/fmu.md's "Interface" table, a
/// test keeps the page equal to it): name, causality, type and unit, what it is.
pub fn markdown_table() -> String {
    let mut out = String::from("| name | causality | type, unit | meaning |\n|---|---|---|---|\n");
    for v in VARIABLES {
        let ty = match v.unit {
            Some(u) => format!("{}, {u}", v.kind.name()),
            None => v.kind.name().to_string(),
        };
        out.push_str(&format!(
            "| `{}` | {} | {ty} | {} |\n",
            v.name,
            v.causality.name(),
            v.description
        ));
    }
    out
}

/// The model identifier: the binary is `binaries/linux64/envsim_fmu.so`.
pub const MODEL_IDENTIFIER: &str = "envsim_fmu";

/// The FMU's GUID: a hash of the table (names, types, causalities, units)
/// and the crate version, so a description and a binary from different
/// tables do not load together.
pub fn guid() -> String {
    // FNV-1a, 64 bits, twice with different offsets: 128 bits.
    let mut text = String::from(env!("CARGO_PKG_VERSION"));
    for var in VARIABLES {
        text.push_str(&format!(
            "|{}:{}:{}:{}",
            var.name,
            var.kind.name(),
            var.causality.name(),
            var.unit.unwrap_or("")
        ));
    }
    let fnv = |offset: u64| {
        text.bytes().fold(offset, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        })
    };
    let (a, b) = (fnv(0xcbf2_9ce4_8422_2325), fnv(0x6c62_272e_07bb_0142));
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// The units the table uses, with their SI base-unit exponents.
const UNITS: &[(&str, &str)] = &[
    ("m", r#"m="1""#),
    ("m/s", r#"m="1" s="-1""#),
    ("rad/s", r#"s="-1" rad="1""#),
    ("N", r#"kg="1" m="1" s="-2""#),
    ("N.m", r#"kg="1" m="2" s="-2""#),
];

/// Escapes text for an XML attribute.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

/// The `modelDescription.xml` of the FMU, from [`VARIABLES`], with the
/// start values of the table or of `starts` (parameters only, by name;
/// e.g. `road` set to the file packed in `resources/`). A name that is not
/// a parameter, or a value of another type, is [`Error::Parameter`].
///
/// ```
/// use envsim_fmu::vars::{Value, model_description};
/// let xml = model_description(&[("model", Value::String("rwf".into()))]).unwrap();
/// assert!(xml.contains(r#"<ScalarVariable name="model" valueReference="2""#));
/// assert!(xml.contains(r#"<String start="rwf"/>"#));
/// assert!(model_description(&[("fz", Value::Real(1.0))]).is_err());
/// ```
pub fn model_description(starts: &[(&str, Value)]) -> Result<String, Error> {
    for (name, value) in starts {
        let var = VARIABLES.iter().find(|v| v.name == *name);
        match var {
            Some(var) if var.causality == Causality::Parameter && var.kind == value.kind() => {
                if let Value::Real(r) = value
                    && !r.is_finite()
                {
                    return Err(Error::Parameter {
                        name: var.name,
                        reason: format!("must be finite, got {r:?}"),
                    });
                }
            }
            _ => {
                return Err(Error::Parameter {
                    name: "starts",
                    reason: format!("{name:?} is not a {} parameter", value.kind().name()),
                });
            }
        }
    }
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    x.push_str(&format!(
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"envsim tyre\" guid=\"{}\" \
         description=\"The rigid-ring tyre on an enveloped road (envsim)\" \
         generationTool=\"envsim {}\" variableNamingConvention=\"flat\" \
         numberOfEventIndicators=\"0\">\n",
        guid(),
        env!("CARGO_PKG_VERSION")
    ));
    x.push_str(&format!(
        "  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" \
         canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUstate=\"true\" \
         canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>\n"
    ));
    x.push_str("  <UnitDefinitions>\n");
    for (name, base) in UNITS {
        x.push_str(&format!(
            "    <Unit name=\"{}\"><BaseUnit {base}/></Unit>\n",
            escape(name)
        ));
    }
    x.push_str("  </UnitDefinitions>\n  <ModelVariables>\n");
    for (vr, var) in VARIABLES.iter().enumerate() {
        let variability = match (var.causality, var.kind) {
            (Causality::Parameter | Causality::CalculatedParameter, _) => "fixed",
            (_, Kind::Real) => "continuous",
            _ => "discrete",
        };
        let initial = match var.causality {
            Causality::Parameter => " initial=\"exact\"",
            Causality::CalculatedParameter => " initial=\"calculated\"",
            _ => "",
        };
        x.push_str(&format!(
            "    <ScalarVariable name=\"{}\" valueReference=\"{vr}\" description=\"{}\" \
             causality=\"{}\" variability=\"{variability}\"{initial}>\n      <{}",
            escape(var.name),
            escape(var.description),
            var.causality.name(),
            var.kind.name()
        ));
        if let Some(u) = var.unit {
            x.push_str(&format!(" unit=\"{}\"", escape(u)));
        }
        let given = starts.iter().find(|(n, _)| *n == var.name).map(|(_, v)| v);
        let start = match (given, var.start) {
            (Some(Value::Real(r)), _) => Some(format!("{r:?}")),
            (Some(Value::Integer(i)), _) => Some(i.to_string()),
            (Some(Value::Boolean(b)), _) => Some(b.to_string()),
            (Some(Value::String(s)), _) => Some(escape(s)),
            (None, Start::Real(r)) => Some(format!("{r:?}")),
            (None, Start::Boolean(b)) => Some(b.to_string()),
            (None, Start::String(s)) => Some(escape(s)),
            (None, Start::Computed) => None,
        };
        if let Some(s) = start {
            x.push_str(&format!(" start=\"{s}\""));
        }
        x.push_str("/>\n    </ScalarVariable>\n");
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
    let one_based = |c: Causality| {
        VARIABLES
            .iter()
            .enumerate()
            .filter(move |(_, v)| v.causality == c)
            .map(|(i, _)| i + 1)
    };
    for i in one_based(Causality::Output) {
        x.push_str(&format!("      <Unknown index=\"{i}\"/>\n"));
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    let mut initial: Vec<usize> = one_based(Causality::Output)
        .chain(one_based(Causality::CalculatedParameter))
        .collect();
    initial.sort_unstable();
    for i in initial {
        x.push_str(&format!("      <Unknown index=\"{i}\"/>\n"));
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
    Ok(x)
}

/// The file in `resources/` that holds the packed FMU's start values (the
/// same as its description's): an instance starts from them.
pub const STARTS_FILE: &str = "envsim_fmu.starts";

/// The text of [`STARTS_FILE`]: one `name=value` line per start given
/// (checked as [`model_description`] checks them; `\\` and `\n` escaped).
pub fn starts_file(starts: &[(&str, Value)]) -> Result<String, Error> {
    model_description(starts)?;
    let mut out = String::new();
    for (name, value) in starts {
        let v = match value {
            Value::Real(r) => format!("{r:?}"),
            Value::Integer(i) => i.to_string(),
            Value::Boolean(b) => b.to_string(),
            Value::String(s) => s.replace('\\', "\\\\").replace('\n', "\\n"),
        };
        out.push_str(&format!("{name}={v}\n"));
    }
    Ok(out)
}

/// The start values of a [`STARTS_FILE`] text, by value reference; a line
/// that is not a parameter of the table with a value of its type is
/// [`Error::Parameter`].
pub fn parse_starts(text: &str) -> Result<Vec<(usize, Value)>, Error> {
    let bad = |line: &str| Error::Parameter {
        name: "starts",
        reason: format!("{STARTS_FILE}: {line:?} is not name=value of a parameter"),
    };
    let mut out = Vec::new();
    for line in text.lines().filter(|l| !l.is_empty()) {
        let (name, v) = line.split_once('=').ok_or_else(|| bad(line))?;
        let (i, var) = VARIABLES
            .iter()
            .enumerate()
            .find(|(_, x)| x.name == name && x.causality == Causality::Parameter)
            .ok_or_else(|| bad(line))?;
        let value = match var.kind {
            Kind::Real => Value::Real(v.parse().map_err(|_| bad(line))?),
            Kind::Integer => Value::Integer(v.parse().map_err(|_| bad(line))?),
            Kind::Boolean => Value::Boolean(v.parse().map_err(|_| bad(line))?),
            Kind::String => {
                let mut s = String::with_capacity(v.len());
                let mut chars = v.chars();
                while let Some(c) = chars.next() {
                    match (c, c == '\\') {
                        (_, true) => match chars.next() {
                            Some('n') => s.push('\n'),
                            Some('\\') => s.push('\\'),
                            _ => return Err(bad(line)),
                        },
                        (c, false) => s.push(c),
                    }
                }
                Value::String(s)
            }
        };
        out.push((i, value));
    }
    Ok(out)
}
