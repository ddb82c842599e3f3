//! The table of `tests/flags.rs`: the fixture files, the base run of each
//! (sub)command (per model), and one row per flag.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_envsim"))
}

fn data(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/data")
        .join(name)
        .to_str()
        .unwrap()
        .to_string()
}

/// How a row is checked.
#[derive(Clone, Copy)]
pub enum Expect {
    /// The result changes, or the run exits 2 naming the flag.
    Changes,
    /// The result is unchanged by design (the reason), exit 0.
    Same(&'static str),
    /// Only changes a run refused for its size (`--force`): with a step
    /// budget exceeded, the run without it exits 2 at once and the run
    /// with it is still running after a second.
    Force,
}

/// One row: the flag, its value, the flags it is paired with, an input
/// replacing the base's, and the expectation.
#[derive(Clone)]
pub struct Row {
    pub value: Option<String>,
    pub with: Vec<String>,
    pub input: Option<String>,
    pub expect: Expect,
}

pub fn row(value: Option<&str>) -> Row {
    Row {
        value: value.map(str::to_string),
        with: Vec::new(),
        input: None,
        expect: Expect::Changes,
    }
}

impl Row {
    fn with(mut self, w: &[&str]) -> Row {
        self.with = w.iter().map(|s| s.to_string()).collect();
        self
    }
    fn input(mut self, i: &str) -> Row {
        self.input = Some(i.to_string());
        self
    }
    fn same(mut self, why: &'static str) -> Row {
        self.expect = Expect::Same(why);
        self
    }
}

/// The fixture files of the table, in `dir`.
pub struct Files {
    road: String,
    crg: String,
    long_crg: String,
    tir: String,
    sim: String,
    fz: String,
    eff: String,
    heights: String,
    pos: String,
    h: String,
    ragged: String,
    acc: String,
    car: String,
}

pub fn files(dir: &Path) -> Files {
    let put = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let road = data("road.csv");
    let text = std::fs::read_to_string(&road).unwrap();
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .collect();
    let table = |head: &str| {
        let mut t = format!("{head}\n");
        for r in &rows {
            t.push_str(r);
            t.push('\n');
        }
        t
    };
    let small = put("road.csv", &table("x,z"));
    let ragged = {
        let mut lines: Vec<String> = table("x,z").lines().map(str::to_string).collect();
        lines[3].push_str(",7");
        put("ragged.csv", &(lines.join("\n") + "\n"))
    };
    let heights: String = rows
        .iter()
        .map(|r| format!("{}\n", r.split(',').nth(1).unwrap()))
        .collect();
    let run = |args: &[&str]| {
        let o = bin().args(args).output().unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8(o.stdout).unwrap()
    };
    // A tyre other than the default (the shipped file is the default's
    // source): another radius, tread width and belt mass.
    let tir = std::fs::read_to_string(data("tno_205_60r15.tir")).unwrap();
    let tir: String = tir
        .lines()
        .map(|l| {
            let key = l.split('=').next().unwrap_or("").trim();
            match key {
                "UNLOADED_RADIUS" => "UNLOADED_RADIUS = 0.33".to_string(),
                "WIDTH" => "WIDTH = 0.18".to_string(),
                "BELT_MASS" => "BELT_MASS = 8.5".to_string(),
                _ => l.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    // A grid road long enough for the IRI and ISO classification: the
    // road's heights on three long sections, each scaled differently.
    let zs: Vec<f64> = rows
        .iter()
        .map(|r| r.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    let v = vec![-1.0, 0.0, 1.0];
    let z: Vec<f64> = zs.iter().flat_map(|&z| [z, 2.0 * z, 3.0 * z]).collect();
    let grid = envsim::formats::CrgGrid::new(0.0, 0.005, v, z).unwrap();
    let long_crg = dir.join("long.crg");
    envsim::formats::write_crg(&long_crg, &grid, envsim::formats::Encoding::LDFI).unwrap();
    let sim = run(&["simulate", &small, "--speed", "20"]);
    let fz: String = std::iter::once("fz\n".to_string())
        .chain(
            sim.lines()
                .skip(1)
                .map(|l| format!("{}\n", l.split(',').nth(4).unwrap())),
        )
        .collect();
    let eff = run(&["filter", &small]);
    // Accelerations long enough for the comfort metrics and the weighted
    // spectra (10 s at 512 Hz), with a second column and a second time
    // column at another rate.
    let acc: String = std::iter::once("t,a,b,t2\n".to_string())
        .chain((0..5120).map(|i| {
            let t = i as f64 / 512.0;
            let a = (std::f64::consts::TAU * 3.0 * t).sin()
                + 0.5 * (std::f64::consts::TAU * 12.0 * t).sin();
            let b = 0.3 * (std::f64::consts::TAU * 5.0 * t).sin();
            format!("{t},{a},{b},{}\n", t / 2.0)
        }))
        .collect();
    let mut car = envsim::vehicle::VehicleParams::sedan();
    car.body.mass = 1500.0;
    Files {
        car: put("car.toml", &car.to_toml_string()),
        acc: put("acc.csv", &acc),
        sim: put("sim.csv", &sim),
        fz: put("fz.csv", &fz),
        tir: put("other.tir", &(tir + "\n")),
        eff: put("eff.csv", &eff),
        heights: put("heights.txt", &heights),
        pos: put("pos.csv", &table("pos,z")),
        h: put("h.csv", &table("x,h")),
        ragged,
        road: small,
        crg: data("belgian_block.crg"),
        long_crg: long_crg.to_str().unwrap().to_string(),
    }
}

/// The rows of the flags shared by the commands reading a road profile.
fn road_input_rows(f: &Files) -> Vec<(&'static str, Row)> {
    vec![
        ("x-col", row(Some("pos")).input(&f.pos)),
        ("z-col", row(Some("h")).input(&f.h)),
        ("dx", row(Some("0.01")).input(&f.heights)),
        ("resample", row(Some("0.01"))),
        ("delimiter", row(Some("tab"))),
        ("x-scale", row(Some("0.5"))),
        ("z-scale", row(Some("2"))),
        ("flexible", row(None).input(&f.ragged)),
        ("format", row(Some("rdf"))),
        ("v", row(Some("0.5")).input(&f.long_crg)),
        // The x range of an .rdf road (crates/cli/tests/field_files.rs checks
        // its effect); on this CSV road: exit 2 naming the flags.
        ("from", row(Some("1"))),
        ("to", row(Some("10"))),
    ]
}

/// The envelope flags.
fn envelope_rows() -> Vec<(&'static str, Row)> {
    vec![
        ("radius", row(Some("0.25"))),
        ("contact-length", row(Some("paper"))),
        (
            "zeta",
            row(Some("0.5")).with(&["--contact-length", "paper"]),
        ),
        ("a-e", row(Some("0.4"))),
        ("b-e", row(Some("0.25"))),
        ("c-e", row(Some("1.8"))),
        ("l-s", row(Some("0.08"))),
        ("n-width", row(Some("4"))),
        ("width", row(Some("0.15"))),
        ("track", row(Some("1.5"))),
    ]
}

/// The in-plane flags (each paired with `--in-plane` and a tyre file).
fn in_plane_rows(f: &Files) -> Vec<(&'static str, Row)> {
    let ip = |v: Option<&str>, extra: &[&str]| {
        let mut w = vec!["--in-plane", "--tir", f.tir.as_str()];
        w.extend_from_slice(extra);
        row(v).with(&w)
    };
    vec![
        ("in-plane", row(None)),
        ("slip-model", ip(Some("mf"), &[])),
        ("rolling-radius", ip(Some("constant"), &[])),
        ("quarter-car", ip(None, &[])),
        ("axle-compliance", ip(None, &["--quarter-car"])),
        ("axle-k", ip(Some("2e5"), &["--quarter-car"])),
        ("axle-c", ip(Some("900"), &["--quarter-car"])),
    ]
}

/// The in-plane flags of a car (each paired with `--in-plane`;
/// `--quarter-car` is refused: the car is its own).
fn car_in_plane_rows() -> Vec<(&'static str, Row)> {
    let ip = |v: Option<&str>| row(v).with(&["--in-plane"]);
    vec![
        ("in-plane", row(None)),
        ("slip-model", ip(Some("mf"))),
        ("rolling-radius", ip(Some("constant"))),
        ("quarter-car", ip(None)),
        ("axle-compliance", ip(None)),
        ("axle-k", ip(Some("2e5"))),
        ("axle-c", ip(Some("900"))),
    ]
}

/// The tyre flags.
fn tyre_rows(f: &Files) -> Vec<(&'static str, Row)> {
    vec![
        ("params", row(Some(&data("quarter-car.toml")))),
        ("tir", row(Some(&f.tir))),
        ("preset", row(Some("seed"))),
        ("load", row(Some("3000"))),
    ]
}

/// A command's base runs (one per model where it has models) and its rows.
pub struct Table {
    /// (model or "", base arguments after the command: input first).
    pub bases: Vec<(&'static str, Vec<String>)>,
    pub rows: BTreeMap<&'static str, Row>,
}

pub fn table(cmd: &str, f: &Files) -> Option<Table> {
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let models = |extra: &[&str]| {
        ["scp", "rwf", "dec", "dec3d"]
            .into_iter()
            .map(|m| {
                let input = if m == "dec3d" { &f.crg } else { &f.road };
                let mut b = vec![input.clone(), "--model".into(), m.into()];
                b.extend(s(extra));
                (m, b)
            })
            .collect::<Vec<_>>()
    };
    let mut rows: Vec<(&'static str, Row)> = Vec::new();
    let bases = match cmd {
        "filter" => {
            rows.extend(road_input_rows(f));
            rows.extend(envelope_rows());
            rows.extend([
                ("load", row(Some("3000"))),
                (
                    "threads",
                    row(Some("2"))
                        .same("the blocks are byte-identical to one thread (tests/threads.rs)"),
                ),
                (
                    "block",
                    row(Some("100"))
                        .with(&["--threads", "2"])
                        .same("the blocks are byte-identical to one thread (tests/threads.rs)"),
                ),
                ("output", row(Some("out.csv"))),
                ("plot", row(Some("fig.svg"))),
                ("tir", row(Some(&f.tir))),
            ]);
            models(&[])
        }
        "simulate" => {
            rows.extend(road_input_rows(f));
            rows.extend(envelope_rows());
            rows.extend(tyre_rows(f));
            rows.extend(in_plane_rows(f));
            rows.extend([
                ("speed", row(Some("15"))),
                ("dt", row(Some("1e-4"))),
                (
                    "force",
                    Row {
                        expect: Expect::Force,
                        ..row(None)
                    },
                ),
                ("integrator", row(Some("implicit"))),
                ("slope", row(Some("none"))),
                ("no-slope", row(None)),
                ("plot", row(Some("fig.svg"))),
                ("dynamic-contact", row(None)),
                ("output", row(Some("out.csv"))),
            ]);
            models(&["--speed", "20"])
        }
        "modes" => {
            rows.extend(tyre_rows(f));
            rows.extend(in_plane_rows(f));
            rows.extend([
                ("json", row(None)),
                ("speed", row(Some("20")).with(&["--in-plane"])),
            ]);
            vec![("", vec![])]
        }
        "params" => {
            rows.extend([
                ("preset", row(Some("seed"))),
                ("list", row(None)),
                ("tir", row(Some(&f.tir))),
            ]);
            vec![("", vec![])]
        }
        "psd" => {
            rows.extend([
                ("column", row(Some("w"))),
                (
                    "fs",
                    row(Some("1000")).input(&f.eff).with(&["--column", "w"]),
                ),
                ("spatial", row(None)),
                ("x-col", row(Some("t")).with(&["--spatial"])),
                ("dx", row(Some("0.01")).input(&f.fz).with(&["--spatial"])),
                ("t-col", row(Some("x"))),
                ("nperseg", row(Some("128"))),
                ("noverlap", row(Some("16"))),
                ("nfft", row(Some("1024"))),
                ("window", row(Some("hamming"))),
                ("detrend", row(Some("linear"))),
                ("scaling", row(Some("spectrum"))),
                ("average", row(Some("median"))),
                ("third-octave", row(None)),
                ("output", row(Some("out.csv"))),
                ("plot", row(Some("fig.svg"))),
            ]);
            vec![("", s(&[&f.sim, "--column", "fz"]))]
        }
        "classify" | "iri" => {
            rows.extend(road_input_rows(f));
            rows.extend([("json", row(None)), ("plot", row(Some("fig.svg")))]);
            if cmd == "classify" {
                rows.push(("nperseg", row(Some("64"))));
            } else {
                rows.extend([
                    ("segment", row(Some("1"))),
                    ("envelope", row(Some("dec"))),
                    ("track", row(Some("1.5")).input(&f.long_crg)),
                ]);
            }
            vec![("", s(&[&f.road]))]
        }
        "rainflow" | "damage" => {
            let classes = [
                "--classes",
                "100",
                "--class-width",
                "1000",
                "--class-offset",
                "-50000",
            ];
            rows.extend([
                ("column", row(Some("f_axle"))),
                ("hysteresis", row(Some("100"))),
                ("classes", row(Some("100")).with(&classes[2..])),
                (
                    "class-width",
                    row(Some("2000")).with(&["--classes", "100", "--class-offset", "-50000"]),
                ),
                (
                    "class-offset",
                    row(Some("-50500")).with(&["--classes", "100", "--class-width", "1000"]),
                ),
                ("residue", row(Some("none"))),
                ("plot", row(Some("fig.svg"))),
            ]);
            if cmd == "rainflow" {
                rows.extend([
                    ("method", row(Some("astm"))),
                    ("matrix", row(Some("from-to")).with(&classes)),
                    ("output", row(Some("out.csv"))),
                ]);
                vec![("", s(&[&f.sim, "--column", "fz"]))]
            } else {
                rows.extend([
                    (
                        "method",
                        row(Some("astm")).same(
                            "ASTM's three-point method closes the same cycles as the four-point one \
                             (SPEC §12; crates/fatigue tests), so the damage is the same",
                        ),
                    ),
                    ("k", row(Some("8"))),
                    ("sd", row(Some("500"))),
                    ("nd", row(Some("2e6"))),
                    ("knee", row(Some("haibach"))),
                    (
                        "mean-correction",
                        row(Some("goodman")).with(&["--su", "1e5"]),
                    ),
                    (
                        "su",
                        row(Some("2e5")).with(&["--mean-correction", "goodman"]),
                    ),
                    ("del-m", row(Some("4")).with(&["--del-n", "1e6"])),
                    ("del-n", row(Some("2e6")).with(&["--del-m", "4"])),
                    ("json", row(None)),
                ]);
                vec![(
                    "",
                    s(&[
                        &f.sim, "--column", "fz", "--k", "5", "--sd", "1000", "--nd", "1e6",
                    ]),
                )]
            }
        }
        "comfort" | "weight" => {
            rows.extend([
                ("column", row(Some("b"))),
                ("fs", row(Some("1000"))),
                ("t-col", row(Some("t2"))),
                ("weighting", row(Some("wd"))),
                ("plot", row(Some("fig.svg"))),
            ]);
            if cmd == "comfort" {
                rows.extend([
                    ("axis", row(Some("x"))),
                    ("tau", row(Some("0.5"))),
                    ("json", row(None)),
                    ("running", row(Some("run.csv"))),
                ]);
                vec![("", s(&[&f.acc, "--column", "a"]))]
            } else {
                rows.push(("output", row(Some("out.csv"))));
                vec![("", s(&[&f.acc, "--column", "a", "--weighting", "wk"]))]
            }
        }
        "fmu" => {
            let toml = data("tno-205-60-r15.toml");
            rows.extend([
                ("road", row(Some(&f.crg))),
                ("v", row(Some("0.5")).with(&["--road", &f.crg])),
                ("tir", row(Some(&f.tir))),
                ("params", row(Some(&toml))),
                ("preset", row(Some("seed"))),
                ("in-plane", row(None)),
                ("integrator", row(Some("implicit"))),
                ("lib", row(Some(&f.tir))),
                ("output", row(Some("other.fmu"))),
            ]);
            vec![("", s(&["--road", &f.road, "--output", "out.fmu"]))]
        }
        "info" => {
            rows.extend([("json", row(None)), ("format", row(Some("crg")))]);
            vec![("", s(&[&f.road]))]
        }
        "road iso8608" => {
            rows.extend([
                ("class", row(Some("B"))),
                ("gd-n0", row(Some("1e-5"))),
                ("waviness", row(Some("2.5"))),
                ("length", row(Some("6"))),
                ("dx", row(Some("0.02"))),
                ("seed", row(Some("2"))),
                ("n-min", row(Some("1.0"))),
                ("n-max", row(Some("5"))),
                ("tracks", row(Some("2")).with(&["--track-width", "1.5"])),
                ("track-width", row(Some("1.5")).with(&["--tracks", "2"])),
                ("output", row(Some("out.csv"))),
            ]);
            vec![(
                "",
                s(&[
                    "--class", "D", "--length", "5", "--dx", "0.01", "--seed", "1",
                ]),
            )]
        }
        "road step" | "road cleat" | "road ramp" | "road sine" | "road pothole" => {
            rows.extend([
                ("height", row(Some("0.03"))),
                ("depth", row(Some("0.03"))),
                ("amplitude", row(Some("0.03"))),
                ("length", row(Some("0.3"))),
                ("wavelength", row(Some("0.7"))),
                ("cycles", row(Some("2"))),
                ("dx", row(Some("0.002"))),
                ("lead-in", row(Some("0.5"))),
                ("lead-out", row(Some("0.5"))),
                ("output", row(Some("out.csv"))),
            ]);
            let first = match cmd {
                "road sine" => ["--amplitude", "0.01"],
                "road pothole" => ["--depth", "0.01"],
                _ => ["--height", "0.01"],
            };
            vec![("", s(&first))]
        }
        "vehicle simulate" => {
            rows.extend([
                ("preset", row(Some("suv"))),
                ("params", row(Some(&f.car))),
                ("tir", row(Some(&f.tir))),
                ("track-width", row(Some("1.2")).input(&f.crg)),
                ("seat", row(None)),
                ("speed", row(Some("15"))),
                ("v", row(Some("0.2")).input(&f.crg)),
                ("integrator", row(Some("implicit"))),
                ("dt", row(Some("1e-4"))),
                ("slope", row(Some("none"))),
                ("point", row(Some("floor:-0.2:0.37"))),
                ("output", row(Some("out.csv"))),
            ]);
            rows.extend(car_in_plane_rows());
            models(&["--preset", "sedan", "--speed", "20"])
        }
        "vehicle modes" => {
            rows.extend([
                ("preset", row(Some("suv"))),
                ("params", row(Some(&f.car))),
                ("tir", row(Some(&f.tir))),
                ("track-width", row(Some("1.2"))),
                ("seat", row(None)),
                ("json", row(None)),
                ("damped", row(None)),
                ("speed", row(Some("20")).with(&["--in-plane"])),
            ]);
            rows.extend(car_in_plane_rows());
            vec![("", s(&["--preset", "sedan"]))]
        }
        "vehicle params" => {
            rows.push(("preset", row(Some("suv"))));
            vec![("", vec![])]
        }
        "completions" => vec![("", s(&["bash"]))],
        _ => return None,
    };
    Some(Table {
        bases,
        rows: rows.into_iter().collect(),
    })
}

/// Flags no row checks, each with the reason.
pub fn unchecked(cmd: &str, flag: &str) -> Option<&'static str> {
    match (cmd, flag) {
        (_, "quiet") => Some("global: silences notes on stderr only (tests/surface.rs)"),
        (_, "model") => Some("the model axis of the table itself"),
        ("study", _) => Some(
            "each study run takes minutes; its options are checked by src/study's validation \
             and crates/cli/tests/study_out.rs",
        ),
        _ => None,
    }
}
