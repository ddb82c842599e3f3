//! Every option that takes a value, of every subcommand, given extreme
//! numbers (±1e308, 1e-308, NaN, ±inf) ends within a time bound in a clear
//! outcome: exit 0 with no NaN or inf in the output, or exit 1 (data) or 2
//! (usage) with a message; never a panic, an abort, a hang or a 300-digit
//! number. A number given to a numeric option that is refused is a usage
//! error (exit 2) naming the option, by the CLI's one rule
//! (`args::refused`); exit 1 is left only to a computation that overflowed
//! on the way ([`COMPUTED`]: an output not finite, an eigen-analysis that
//! failed, no equilibrium, an unstable step at the run's speed) and never
//! for NaN or ±inf, which no file gave. The options are read from each command's `--help` (clap's
//! command tree), subcommands recursively, so a new option or subcommand is
//! covered without editing this file (options whose value is a path,
//! `<OUT>`, `<FILE.tir>`, are left out); a subcommand without a base
//! invocation below fails the test.
//!
//! The second test gives `/dev/zero` to every input: each command's road
//! or signal and every option whose value is an input file (`<FILE…>`), under a
//! 4 GB memory cap: a refusal within the bound, never a read without one.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

mod common;

/// The values every option is given.
const VALUES: [&str; 6] = ["1e308", "-1e308", "1e-308", "nan", "inf", "-inf"];

/// Longest a run may take (a debug binary on a loaded 2-core machine).
const BOUND: Duration = Duration::from_secs(120);

fn envsim() -> &'static str {
    env!("CARGO_BIN_EXE_envsim")
}

fn data(name: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/data")
        .join(name)
        .display()
        .to_string()
}

/// A command path, its options that take a number (or a name), and its
/// options that take an input file.
type Commands = Vec<(Vec<String>, Vec<String>, Vec<String>)>;

/// The subcommand paths of `path` and the options of each that take a value
/// (numbers, and input files apart).
fn tree(path: &[String], out: &mut Commands) {
    let help = Command::new(envsim())
        .args(path)
        .arg("--help")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&help.stdout).to_string();
    let mut subs = Vec::new();
    let mut options = Vec::new();
    let mut files = Vec::new();
    let mut in_commands = false;
    for line in text.lines() {
        if line.starts_with("Commands:") {
            in_commands = true;
            continue;
        }
        if in_commands {
            match line.split_whitespace().next() {
                Some(name) if line.starts_with("  ") => {
                    if name != "help" {
                        subs.push(name.to_string());
                    }
                }
                _ => in_commands = false,
            }
            continue;
        }
        let t = line.trim_start();
        // "-s, --speed <SPEED>" or "--speed <SPEED>"
        let long = t.split(", ").last().unwrap_or(t);
        if let Some(rest) = long.strip_prefix("--")
            && let Some((name, value)) = rest.split_once(' ')
            && (value.starts_with('<') || value.starts_with("[<"))
            && line.starts_with("  ")
            && !is_path(value)
        {
            options.push(format!("--{name}"));
        } else if let Some(rest) = long.strip_prefix("--")
            && let Some((name, value)) = rest.split_once(' ')
            && value.trim_start_matches(['[', '<']).starts_with("FILE")
            && name != "output"
            && line.starts_with("  ")
        {
            files.push(format!("--{name}"));
        }
    }
    if subs.is_empty() {
        out.push((path.to_vec(), options, files));
    }
    for s in subs {
        let mut p = path.to_vec();
        p.push(s);
        tree(&p, out);
    }
}

/// Whether a value placeholder names a file or directory (`<OUT>`,
/// `<FILE.tir>`, `<OUT.svg>`, `<OUTPUT>`): a number there is only a name.
fn is_path(placeholder: &str) -> bool {
    let p = placeholder.trim_matches(|c| "[<>]".contains(c));
    p.starts_with("OUT") || p.starts_with("FILE") || p.contains("DIR") || p.contains('.')
}

/// The arguments that make `path` a valid run on small shipped inputs.
fn base(path: &[String], road: &str, dir: &Path) -> Option<Vec<Vec<String>>> {
    let p: Vec<&str> = path.iter().map(String::as_str).collect();
    let s = |v: &[&str]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>();
    let tir = data("tno_205_60r15.tir");
    let out = dir.join("study").display().to_string();
    let sim = dir.join("sim.csv").display().to_string();
    let fmu = dir.join("tyre.fmu").display().to_string();
    Some(match p.as_slice() {
        ["filter"] => vec![s(&["filter", road])],
        ["simulate"] => vec![
            s(&["simulate", road, "--speed", "10"]),
            s(&[
                "simulate",
                road,
                "--speed",
                "10",
                "--in-plane",
                "--tir",
                &tir,
                "--dt",
                "2e-4",
            ]),
        ],
        ["modes"] => vec![s(&["modes"]), s(&["modes", "--in-plane"])],
        ["params"] => vec![s(&["params"])],
        ["psd"] => vec![s(&["psd", road, "--column", "z", "--spatial"])],
        ["road", "iso8608"] => vec![
            s(&[
                "road", "iso8608", "--length", "20", "--dx", "0.05", "--class", "C",
            ]),
            s(
                &"road iso8608 --length 20 --dx 0.05 --class C --tracks 2 --track-width 1.5"
                    .split(' ')
                    .collect::<Vec<_>>(),
            ),
        ],
        ["road", "step"] => vec![s(&["road", "step", "--height", "0.01"])],
        ["road", "cleat"] => vec![s(&[
            "road", "cleat", "--height", "0.01", "--length", "0.05",
        ])],
        ["road", "sine"] => vec![s(&[
            "road",
            "sine",
            "--amplitude",
            "0.01",
            "--wavelength",
            "0.5",
        ])],
        ["road", "ramp"] => vec![s(&["road", "ramp", "--height", "0.01", "--length", "0.2"])],
        ["road", "pothole"] => vec![s(&[
            "road", "pothole", "--depth", "0.01", "--length", "0.2",
        ])],
        ["classify"] => vec![s(&["classify", road])],
        ["iri"] => vec![s(&["iri", road])],
        // (one realisation: an accepted value runs the whole study)
        ["study"] => vec![s(&[
            "study",
            "--reduced",
            "--realisations",
            "1",
            "-q",
            "--out",
            &out,
        ])],
        ["info"] => vec![s(&["info", road]), s(&["info", &tir])],
        ["completions"] => vec![s(&["completions", "bash"])],
        ["rainflow"] => vec![s(&["rainflow", road, "--column", "z"])],
        ["damage"] => vec![s(&[
            "damage", road, "--column", "z", "--k", "5", "--sd", "1", "--nd", "1e6",
        ])],
        ["comfort"] => vec![s(&["comfort", &sim, "--column", "a_belt"])],
        ["weight"] => vec![s(&[
            "weight",
            &sim,
            "--column",
            "a_belt",
            "--weighting",
            "wk",
        ])],
        ["fmu"] => vec![s(&["fmu", "--road", road, "-o", &fmu])],
        ["vehicle", "simulate"] => vec![s(&[
            "vehicle", "simulate", road, "--preset", "sedan", "--speed", "20",
        ])],
        ["vehicle", "modes"] => vec![s(&["vehicle", "modes", "--preset", "sedan"])],
        ["vehicle", "params"] => vec![s(&["vehicle", "params"])],
        _ => return None,
    })
}

/// `base` with `option=value` in place of the option's own value, if the
/// base gives it (one argument `--option=value`, so that a value such as
/// `-1e308` is never taken for a flag), else added at the end.
fn with(base: &[String], option: &str, value: &str) -> Vec<String> {
    let mut a = base.to_vec();
    if let Some(i) = a.iter().position(|x| x == option) {
        a.drain(i..i + 2);
    }
    a.push(format!("{option}={value}"));
    a
}

/// Runs `args` in `dir` within [`BOUND`]; `(exit code, stdout, stderr)`.
fn run(args: &[String], dir: &Path) -> (Option<i32>, String, String) {
    run_in(Command::new(envsim()), args, dir)
}

/// [`run`] with the address space capped at 4 GB (`ulimit -v`): a read
/// without a bound ends in "out of memory" there instead of taking the
/// machine's memory.
fn run_capped(args: &[String], dir: &Path) -> (Option<i32>, String, String) {
    let mut sh = Command::new("sh");
    sh.args(["-c", "ulimit -v 4000000; exec \"$0\" \"$@\"", envsim()]);
    run_in(sh, args, dir)
}

fn run_in(mut cmd: Command, args: &[String], dir: &Path) -> (Option<i32>, String, String) {
    let mut child = cmd
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (mut so, mut se) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let t_out = std::thread::spawn(move || {
        let mut b = Vec::new();
        let _ = so.read_to_end(&mut b);
        b
    });
    let t_err = std::thread::spawn(move || {
        let mut b = Vec::new();
        let _ = se.read_to_end(&mut b);
        b
    });
    let start = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if start.elapsed() > BOUND {
            let _ = child.kill();
            let _ = child.wait();
            panic!("`envsim {}` did not end within {BOUND:?}", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = String::from_utf8_lossy(&t_out.join().unwrap()).to_string();
    let err = String::from_utf8_lossy(&t_err.join().unwrap()).to_string();
    (status.code(), out, err)
}

/// The refusals that are a computation's, not a value's: exit 1 with these
/// words is a result that overflowed (or an equilibrium or a stable step
/// that does not exist) for this input and these options together.
const COMPUTED: [&str; 7] = [
    "overflowed",
    "not finite",
    "not a finite number",
    "eigen-analysis",
    "no static equilibrium",
    "stability limit",
    "flat (constant)",
];

/// Whether `option` takes a column name (which a file may lack: exit 1 is
/// right there) rather than a number.
fn names_a_column(option: &str) -> bool {
    option.ends_with("-col") || option == "--column"
}

/// One case: a base invocation with `option=value` in place of its own.
struct Case {
    option: String,
    value: &'static str,
    args: Vec<String>,
}

/// Problems with one case's outcome, if any. `applies` tells whether the
/// option is usable with the case's base at all (an ordinary value is not
/// refused with exit 2); only then must a refusal name it.
fn judge(
    case: &Case,
    (code, out, err): &(Option<i32>, String, String),
    applies: impl FnOnce() -> bool,
) -> Option<String> {
    let args = &case.args;
    let cmd = format!("envsim {}", args.join(" "));
    // (in the messages, and in a report on standard output)
    let long_number = [err, out].iter().any(|text| {
        text.split(|c: char| !c.is_ascii_digit())
            .any(|digits| digits.len() > 40)
    });
    if err.contains("panicked") || err.contains("RUST_BACKTRACE") {
        return Some(format!("{cmd}: panicked: {err}"));
    }
    if long_number {
        return Some(format!("{cmd}: a number echoed in full: {err}"));
    }
    match code {
        Some(0) => {
            let bad = out
                .split(|c: char| c == ',' || c.is_whitespace() || c == ';')
                .any(|t| matches!(t, "NaN" | "nan" | "inf" | "-inf" | "+inf" | "NaN\r"));
            bad.then(|| format!("{cmd}: exit 0 with NaN or inf in the output"))
        }
        _ if err.trim().is_empty() => Some(format!("{cmd}: exit {code:?} without a message")),
        Some(1) if names_a_column(&case.option) => None,
        Some(1) if matches!(case.value, "nan" | "inf" | "-inf") => Some(format!(
            "{cmd}: exit 1 (data) for a value only the command line can give: {err}"
        )),
        Some(1) => (!COMPUTED.iter().any(|w| err.contains(w))).then(|| {
            format!("{cmd}: exit 1 (data) for a value the command line gave, not exit 2: {err}")
        }),
        // (an overflow of a result no flag alone is to blame for is named
        // as such)
        Some(2) => {
            (!err.contains(&case.option) && !COMPUTED.iter().any(|w| err.contains(w)) && applies())
                .then(|| format!("{cmd}: exit 2 without naming {}: {err}", case.option))
        }
        other => Some(format!("{cmd}: exit {other:?}: {err}")),
    }
}

/// The test's inputs in `dir`: a 20 m road (returned) and `sim.csv`, the
/// tyre's response on it for the comfort commands.
fn inputs(dir: &Path) -> String {
    // 400 rows every 5 cm (20 m: long enough for the IRI's 11 m lead-in).
    let mut text = String::from("x,z\n");
    for i in 0..400 {
        let x = i as f64 * 0.05;
        text.push_str(&format!("{x:?},{:?}\n", 0.003 * (x * 1.3).sin()));
    }
    let road = dir.join("road.csv");
    std::fs::write(&road, text).unwrap();
    let road = road.display().to_string();
    // An acceleration signal (the tyre's response) for the comfort commands.
    let sim = Command::new(envsim())
        .args(["simulate", &road, "--speed", "10"])
        .output()
        .unwrap();
    assert!(sim.status.success());
    std::fs::write(dir.join("sim.csv"), sim.stdout).unwrap();
    road
}

#[test]
fn every_option_with_extreme_numbers_ends_clearly() {
    let dir = tempfile::tempdir().unwrap();
    let road = inputs(dir.path());
    let mut commands = Vec::new();
    tree(&[], &mut commands);
    assert!(commands.len() >= 10, "{commands:?}");
    let mut cases = Vec::new();
    for (path, options, _) in &commands {
        let bases = base(path, &road, dir.path())
            .unwrap_or_else(|| panic!("no base invocation for `envsim {}`", path.join(" ")));
        for b in &bases {
            // The base itself must succeed, or the options would only be
            // refused for another reason.
            let r = run(b, dir.path());
            assert_eq!(r.0, Some(0), "base `envsim {}`: {}", b.join(" "), r.2);
            for o in options {
                for v in VALUES {
                    cases.push(Case {
                        option: o.clone(),
                        value: v,
                        args: with(b, o, v),
                    });
                }
            }
        }
    }
    run_all(&cases, |case| {
        let r = run(&case.args, dir.path());
        // (the base with the option at 1: refused too when the option does
        // not apply to this base)
        let base = &case.args[..case.args.len() - 1];
        let applies = || run(&with(base, &case.option, "1"), dir.path()).0 != Some(2);
        judge(case, &r, applies)
    });
}

/// Runs `problem` on every case, four at a time, and asserts that none
/// gave a problem (all of them listed if some did).
fn run_all<C: Sync>(cases: &[C], problem: impl Fn(&C) -> Option<String> + Sync) {
    let problems = Mutex::new(Vec::new());
    let next = Mutex::new(cases.iter());
    std::thread::scope(|s| {
        for _ in 0..4 {
            s.spawn(|| {
                loop {
                    let Some(case) = next.lock().unwrap().next() else {
                        break;
                    };
                    if let Some(p) = problem(case) {
                        problems.lock().unwrap().push(p);
                    }
                }
            });
        }
    });
    let problems = problems.into_inner().unwrap();
    assert!(
        problems.is_empty(),
        "{} of {} runs:\n{}",
        problems.len(),
        cases.len(),
        problems.join("\n")
    );
}

/// What `envsim args` did with `/dev/zero` as an input, if it is a problem:
/// the refusal must be an exit 1 or 2 with one short message, within
/// [`BOUND`] and under the memory cap (no read without a bound, no panic).
fn judge_zero(args: &[String], r: &(Option<i32>, String, String)) -> Option<String> {
    let cmd = format!("envsim {}", args.join(" "));
    let err = &r.2;
    if !matches!(r.0, Some(1) | Some(2)) {
        return Some(format!("{cmd}: exit {:?}: {err}", r.0));
    }
    if err.trim().is_empty() || err.len() > 4096 {
        return Some(format!("{cmd}: a message of {} bytes", err.len()));
    }
    ["panicked", "out of memory", "memory allocation"]
        .iter()
        .find(|w| err.contains(*w))
        .map(|w| format!("{cmd}: {w}: {err}"))
}

#[test]
fn every_file_input_is_read_with_a_bound() {
    let dir = tempfile::tempdir().unwrap();
    let road = inputs(dir.path());
    let sim = dir.path().join("sim.csv").display().to_string();
    let mut commands = Vec::new();
    tree(&[], &mut commands);
    let mut cases: Vec<Vec<String>> = Vec::new();
    let zero = "/dev/zero".to_string();
    for (path, _, files) in &commands {
        let bases = base(path, &road, dir.path())
            .unwrap_or_else(|| panic!("no base invocation for `envsim {}`", path.join(" ")));
        for b in &bases {
            // the road (or signal) the base reads, positional or by flag
            if b.iter().any(|a| *a == road || *a == sim) {
                cases.push(
                    b.iter()
                        .map(|a| {
                            if *a == road || *a == sim {
                                zero.clone()
                            } else {
                                a.clone()
                            }
                        })
                        .collect(),
                );
            }
            for f in files {
                cases.push(with(b, f, &zero));
            }
        }
    }
    cases.sort();
    cases.dedup();
    // (every file option of `simulate`, `fmu`, `vehicle`, … and every
    // command that reads a road)
    assert!(cases.len() >= 20, "{cases:?}");
    run_all(&cases, |args| {
        judge_zero(args, &run_capped(args, dir.path()))
    });
}
