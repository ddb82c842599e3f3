//! `envsim rainflow` and `envsim damage`: the library's numbers through CSV,
//! errors naming file:line or the flag, the `--help` examples.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{bin, tmp};
use envsim::fatigue::{
    Classes, DamageModel, Knee, MeanCorrection, Options, ResidueMethod, SnCurve, damage,
    damage_equivalent_load, rainflow,
};

/// Runs a command line given as words, `{P}` standing for `path`.
fn runw(path: &dyn AsRef<std::ffi::OsStr>, line: &str) -> (i32, String, String) {
    let p = path.as_ref().to_str().unwrap();
    let words: Vec<String> = line
        .split_whitespace()
        .map(|w| w.replace("{P}", p))
        .collect();
    let a: Vec<&str> = words.iter().map(String::as_str).collect();
    run(&a)
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// A random-walk signal as a CSV with a `t` and an `fz` column.
fn signal(n: usize) -> (Vec<f64>, PathBuf) {
    let mut s: u64 = 0x2545_F491_4F6C_DD1D;
    let mut x = 0.0;
    let v: Vec<f64> = (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            x += (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            x
        })
        .collect();
    let mut text = String::from("t,fz\n");
    for (i, y) in v.iter().enumerate() {
        text.push_str(&format!("{},{y:?}\n", i as f64 * 0.01));
    }
    let p = tmp("walk.csv", &text);
    (v, p)
}

#[test]
fn cycles_csv_is_the_library_count() {
    let (v, p) = signal(3000);
    let path = p.to_str().unwrap();
    for (flags, o) in [
        (vec![], Options::default()),
        (
            vec!["--hysteresis", "0.7", "--residue", "repeated"],
            Options {
                hysteresis: 0.7,
                residue: ResidueMethod::Repeated,
                ..Default::default()
            },
        ),
        (
            vec![
                "--classes",
                "40",
                "--class-width",
                "1",
                "--class-offset",
                "-20",
                "--method",
                "astm",
            ],
            Options {
                classes: Some(Classes::new(40, 1.0, -20.0).unwrap()),
                method: envsim::fatigue::Method::Astm,
                ..Default::default()
            },
        ),
    ] {
        let mut args = vec!["rainflow", path, "--column", "fz"];
        args.extend(flags.iter().copied());
        let (code, out, err) = run(&args);
        assert_eq!(code, 0, "{err}");
        let expect = rainflow(&v, &o).unwrap();
        let mut lines = out.lines();
        assert_eq!(lines.next(), Some("range,mean,count,start,end"));
        let got: Vec<&str> = lines.collect();
        assert_eq!(got.len(), expect.len());
        for (l, c) in got.iter().zip(&expect) {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f[0].parse::<f64>().unwrap(), c.range());
            assert_eq!(f[1].parse::<f64>().unwrap(), c.mean());
            assert_eq!(f[2].parse::<f64>().unwrap(), c.count);
            assert_eq!(f[3].parse::<u64>().unwrap(), c.start);
            assert_eq!(f[4].parse::<u64>().unwrap(), c.end);
        }
    }
}

#[test]
fn damage_and_del_are_the_library_numbers() {
    let (v, p) = signal(2000);
    let (code, out, err) = runw(
        &p,
        "damage {P} --column fz --k 5 --sd 2 --nd 1e6 --knee haibach --mean-correction goodman --su 100 --del-m 4 --del-n 1e5 --json",
    );
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value = serde_json::from_str(&out).unwrap();
    let cy = rainflow(&v, &Options::default()).unwrap();
    let m = DamageModel {
        curve: SnCurve::new(5.0, 2.0, 1e6, Knee::Haibach).unwrap(),
        mean_correction: MeanCorrection::Goodman { su: 100.0 },
    };
    assert_eq!(j["damage"].as_f64().unwrap(), damage(&cy, &m).unwrap());
    assert_eq!(
        j["del"].as_f64().unwrap(),
        damage_equivalent_load(&cy, 4.0, 1e5).unwrap()
    );
    assert_eq!(
        j["cycles"].as_f64().unwrap(),
        cy.iter().map(|c| c.count).sum::<f64>()
    );
    let (code, table, _) = runw(&p, "damage {P} -c fz --k 5 --sd 2 --nd 1e6");
    assert_eq!(code, 0);
    assert!(table.starts_with("damage  "), "{table}");
}

#[test]
fn matrices_sum_to_the_cycle_count() {
    let (v, p) = signal(2000);
    let c = Classes::new(40, 1.0, -20.0).unwrap();
    let o = Options {
        classes: Some(c),
        ..Default::default()
    };
    let total: f64 = rainflow(&v, &o).unwrap().iter().map(|c| c.count).sum();
    for kind in ["from-to", "range-mean", "range-pair"] {
        let (code, out, err) = run(&[
            "rainflow",
            p.to_str().unwrap(),
            "-c",
            "fz",
            "--classes",
            "40",
            "--class-width",
            "1",
            "--class-offset",
            "-20",
            "--matrix",
            kind,
        ]);
        assert_eq!(code, 0, "{err}");
        let sum: f64 = out
            .lines()
            .skip(1)
            .map(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap())
            .sum();
        assert_eq!(sum, total, "{kind}");
    }
}

/// `--matrix level-crossing` against a brute force on the samples: the
/// classed signal crosses level `b` upwards between samples `i` and `i+1`
/// where `c[i] < b < c[i+1]` (the samples between turning points are
/// monotone, so the turning points cross the same levels).
#[test]
fn level_crossings_are_the_brute_force() {
    let (v, p) = signal(2000);
    let c: Vec<f64> = v.iter().map(|x| -20.0 + (x + 20.0).floor() + 0.5).collect();
    let words = "rainflow {P} -c fz --classes 40 --class-width 1 --class-offset -20 --matrix level-crossing";
    let (code, out, err) = runw(&p, words);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<(f64, f64)> = out
        .lines()
        .skip(1)
        .map(|l| {
            let (a, b) = l.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect();
    assert_eq!(out.lines().next(), Some("level,count"));
    assert_eq!(rows.len(), 39);
    let mut any = 0.0;
    for (j, &(level, n)) in rows.iter().enumerate() {
        let b = -20.0 + (j + 1) as f64;
        assert_eq!(level, b);
        let brute = c.windows(2).filter(|w| w[0] < b && b < w[1]).count() as f64;
        assert_eq!(n, brute, "level {b}");
        any += n;
    }
    assert!(any > 100.0, "the walk crosses levels: {any}");
    for flag in ["--residue none", "--method astm"] {
        let (code, _, err) = runw(&p, &format!("{words} {flag}"));
        assert_eq!(code, 2, "{flag}: {err}");
        assert!(err.contains(flag.split(' ').next().unwrap()), "{err}");
    }
    let (code, _, err) = runw(&p, "rainflow {P} -c fz --matrix level-crossing");
    assert_eq!(code, 2, "{err}");
}

#[test]
fn bad_data_names_the_line_and_nothing_is_half_written() {
    let p = tmp("bad.csv", "# a comment\nt,fz\n0,1\n0.1,3\n0.2,nan\n");
    let (code, _, err) = runw(&p, "rainflow {P} -c fz");
    assert_eq!(code, 1);
    assert!(err.contains("bad.csv:5"), "{err}");
    let p = tmp("wide.csv", "fz\n1\n2\n30\n");
    let out = p.with_file_name("cycles.csv");
    let (code, _, err) = run(&[
        "rainflow",
        p.to_str().unwrap(),
        "-c",
        "fz",
        "--classes",
        "10",
        "--class-width",
        "1",
        "--class-offset",
        "0",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(
        err.contains("wide.csv:4") && err.contains("30.0") && err.contains("[0.0, 10.0)"),
        "{err}"
    );
    assert!(!out.exists(), "a failed run leaves no output");
}

#[test]
fn empty_and_constant_signals_have_no_cycles() {
    for text in ["fz\n", "fz\n2\n2\n2\n"] {
        let p = tmp("flat.csv", text);
        let (code, out, err) = runw(&p, "rainflow {P} -c fz");
        assert_eq!(
            (code, out.as_str()),
            (0, "range,mean,count,start,end\n"),
            "{err}"
        );
        let (code, out, _) = runw(&p, "damage {P} -c fz --k 5 --sd 1 --nd 1 --json");
        assert_eq!(code, 0);
        assert!(out.contains("\"damage\":0.0"), "{out}");
    }
}

#[test]
fn bad_options_are_usage_errors_naming_the_flag() {
    let (_, p) = signal(10);
    let r = "rainflow {P} -c fz";
    let d = "damage {P} -c fz --k 5 --sd 1 --nd 1";
    for (extra, cmd, flag) in [
        ("--hysteresis -1", r, "--hysteresis"),
        ("--matrix from-to", r, "--matrix"),
        ("--residue all", r, "--residue"),
        ("--method astm --residue repeated", r, "--residue repeated"),
        (
            "--classes 0 --class-width 1 --class-offset 0",
            r,
            "--classes",
        ),
        (
            "--classes 3 --class-width 0 --class-offset 0",
            r,
            "--class-width",
        ),
        ("--k 0", d, "--k"),
        ("--sd -1", d, "--sd"),
        ("--nd 0", d, "--nd"),
        ("--knee steep", d, "--knee"),
        ("--mean-correction goodman", d, "--su"),
        ("--su 3", d, "--su"),
        ("--del-m 0 --del-n 1", d, "--del-m"),
        ("--del-m 3 --del-n -1", d, "--del-n"),
        // clap: a class flag alone, --del-m without --del-n.
        ("--classes 3", r, "--class"),
        ("--del-m 3", d, "--del-n"),
    ] {
        let line = format!("{cmd} {extra}");
        let (code, _, err) = runw(&p, &line);
        assert_eq!(code, 2, "{line}: {err}");
        assert!(err.contains(flag), "{line}: {err}");
    }
}

/// The `--help` examples of both commands run as printed from a directory
/// holding `examples/`, write nothing to stderr and no file.
#[test]
fn help_examples_run_and_write_only_stdout() {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_envsim"));
    let path = format!(
        "{}:{}",
        exe.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("envsim-fatigue-help-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    std::os::unix::fs::symlink(examples.canonicalize().unwrap(), dir.join("examples")).unwrap();
    for sub in ["rainflow", "damage"] {
        let help = String::from_utf8(bin().args([sub, "--help"]).output().unwrap().stdout).unwrap();
        let mut lines = help.lines().skip_while(|l| *l != "Examples:").skip(1);
        let mut cmds = Vec::new();
        let mut cur = String::new();
        for l in lines.by_ref().take_while(|l| !l.trim().is_empty()) {
            assert!(l.len() <= 80 && l.starts_with("  "), "{l}");
            match l.trim().strip_suffix('\\') {
                Some(h) => cur.push_str(h),
                None => {
                    cur.push_str(l.trim());
                    cmds.push(std::mem::take(&mut cur));
                }
            }
        }
        assert!(cmds.len() >= 2, "{sub}");
        for c in &cmds {
            let out = Command::new("bash")
                .args(["-o", "pipefail", "-c", c])
                .env("PATH", &path)
                .current_dir(&dir)
                .output()
                .unwrap();
            assert!(
                out.status.success() && out.stderr.is_empty(),
                "{c}\n{}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert!(out.stdout.len() > 20, "{c}");
        }
    }
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left.len(), 1, "the examples wrote files: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
