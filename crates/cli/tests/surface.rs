//! The user-facing surface of the binary: `--help` examples that paste into a
//! shell and run cleanly, `--quiet`, singular/plural, error message order.
//!
//! # The rule for `--help` examples
//!
//! Every command and sub-command clap knows (found here by walking the
//! `Commands:` lists of `envsim --help` down the tree, so a new one is held
//! to the rule without being listed; only clap's own `help` is left out):
//!
//! * its `--help` ends with an `Examples:` section of at least one example,
//!   each starting with `envsim ` (lines ending in `\` continue), every line
//!   indented and at most 80 columns;
//! * each example runs as printed (`bash -o pipefail -c`) with exit 0 and
//!   nothing on stderr (but for two notes: a `--tir` example's list of the
//!   defaults a tyre file left out, and the study's summary of the files it
//!   wrote), the examples of one command in order in one directory;
//! * it reads only shipped files, `examples/data/...` (the directory runs on
//!   a copy of them), and writes only to stdout or to names starting with
//!   [`SCRATCH`] (`out-*`, which `.gitignore` covers): after the examples
//!   ran, the copy is unchanged and nothing but `out-*` is beside it.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use common::{bin, succeeded};

/// The prefix of every file or directory a help example may write.
const SCRATCH: &str = "out-";

/// The help text of `envsim <path> --help`.
fn help(path: &[String]) -> String {
    let out = bin().args(path).arg("--help").output().unwrap();
    assert!(out.status.success(), "envsim {path:?} --help failed");
    String::from_utf8(out.stdout).unwrap()
}

/// Every command path below `envsim` (`["filter"]`, `["road", "step"]`, ...),
/// and `[]` for `envsim` itself, from the `Commands:` lists of the help.
fn command_tree() -> Vec<Vec<String>> {
    let mut all = Vec::new();
    let mut todo = vec![Vec::new()];
    while let Some(path) = todo.pop() {
        let text = help(&path);
        let subs = text
            .lines()
            .skip_while(|l| *l != "Commands:")
            .skip(1)
            .take_while(|l| l.starts_with("  "))
            .filter_map(|l| l.split_whitespace().next())
            .filter(|name| *name != "help");
        for name in subs {
            let mut p = path.clone();
            p.push(name.to_string());
            todo.push(p);
        }
        all.push(path);
    }
    all.sort();
    all
}

/// The examples of `envsim <path> --help`: the lines after `Examples:` up to
/// the first blank line, continuation lines (ending in `\`) joined.
fn examples(path: &[String]) -> (Vec<String>, Vec<String>) {
    let text = help(path);
    let mut lines = text.lines().skip_while(|l| *l != "Examples:");
    assert_eq!(
        lines.next(),
        Some("Examples:"),
        "envsim {} --help has no examples",
        path.join(" ")
    );
    let physical: Vec<String> = lines
        .take_while(|l| !l.trim().is_empty())
        .map(str::to_string)
        .collect();
    let mut joined = Vec::new();
    let mut cur = String::new();
    for l in &physical {
        let t = l.trim();
        if let Some(head) = t.strip_suffix('\\') {
            cur.push_str(head);
        } else {
            cur.push_str(t);
            joined.push(std::mem::take(&mut cur));
        }
    }
    assert!(
        cur.is_empty(),
        "envsim {}: the last example ends in a backslash",
        path.join(" ")
    );
    (physical, joined)
}

#[test]
fn the_command_tree_is_walked_down_to_the_road_kinds() {
    let tree = command_tree();
    let has = |p: &[&str]| tree.iter().any(|t| t == p);
    assert!(has(&[]) && has(&["filter"]) && has(&["completions"]) && has(&["info"]));
    assert!(
        has(&["road", "iso8608"]) && has(&["road", "pothole"]),
        "{tree:?}"
    );
    assert!(!tree.iter().any(|t| t.iter().any(|n| n == "help")));
}

#[test]
fn every_help_example_fits_80_columns_and_starts_with_envsim() {
    for path in command_tree() {
        let cmd = path.join(" ");
        let (physical, joined) = examples(&path);
        assert!(!joined.is_empty(), "envsim {cmd} --help: no examples");
        for l in &physical {
            assert!(
                l.chars().count() <= 80,
                "envsim {cmd} --help: {} columns: {l}",
                l.chars().count()
            );
            assert!(
                l.starts_with("  "),
                "envsim {cmd} --help: not indented: {l}"
            );
        }
        for e in &joined {
            assert!(e.starts_with("envsim "), "envsim {cmd} --help: {e}");
        }
    }
}

/// Every file under `dir` (relative path -> contents).
fn files(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_path_buf();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// A scratch directory holding a copy of the shipped `examples/data`, so
/// that the examples' relative paths resolve and what they write is seen.
fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("envsim-help-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let data = dir.join("examples/data");
    std::fs::create_dir_all(&data).unwrap();
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/data");
    for e in std::fs::read_dir(shipped).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() {
            std::fs::copy(&p, data.join(p.file_name().unwrap())).unwrap();
        }
    }
    dir
}

#[test]
fn gitignore_covers_the_scratch_names() {
    let gitignore = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../.gitignore");
    let text = std::fs::read_to_string(gitignore).unwrap();
    assert!(
        text.lines().any(|l| l.trim() == format!("{SCRATCH}*")),
        ".gitignore does not list {SCRATCH}*"
    );
}

#[test]
fn every_help_example_runs_and_writes_only_scratch_files() {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_envsim"));
    let path = format!(
        "{}:{}",
        exe.parent().unwrap().display(),
        std::env::var("PATH").unwrap_or_default()
    );
    for cmd in command_tree() {
        let name = if cmd.is_empty() {
            "envsim".to_string()
        } else {
            cmd.join("-")
        };
        let dir = scratch(&name);
        let before = files(&dir);
        let (_, joined) = examples(&cmd);
        for e in &joined {
            let out = Command::new("bash")
                .args(["-o", "pipefail", "-c", e])
                .env("PATH", &path)
                .current_dir(&dir)
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "envsim {} --help example failed: {e}\n{}",
                cmd.join(" "),
                String::from_utf8_lossy(&out.stderr)
            );
            // Two notes are on stderr by design: a tyre file's defaults
            // (every default used is named) and the study's summary of what
            // it wrote. Nothing else is allowed there.
            let err = String::from_utf8_lossy(&out.stderr);
            let allowed = |l: &str| {
                (e.contains("--tir ") && l.starts_with("envsim: note: "))
                    || (e.starts_with("envsim study ")
                        && l.starts_with("envsim: note: study: wrote "))
            };
            assert!(
                err.lines().all(allowed),
                "envsim {} --help example wrote to stderr: {e}\n{err}",
                cmd.join(" ")
            );
        }
        for (file, data) in files(&dir) {
            match before.get(&file) {
                Some(old) => assert!(
                    *old == data,
                    "envsim {} --help examples changed the shipped {}",
                    cmd.join(" "),
                    file.display()
                ),
                None => assert!(
                    file.components()
                        .next()
                        .unwrap()
                        .as_os_str()
                        .to_string_lossy()
                        .starts_with(SCRATCH),
                    "envsim {} --help examples wrote {}: not a {SCRATCH}* scratch name",
                    cmd.join(" "),
                    file.display()
                ),
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn a_window_with_a_parameter_is_name_colon_value_as_scipy_tuples() {
    let road = common::example();
    let psd = |window: &str| {
        let out = bin()
            .args(["psd", road.to_str().unwrap(), "--column", "z", "--spatial"])
            .args(["--window", window])
            .output()
            .unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    // scipy: tukey with alpha 0 is the boxcar, with alpha 1 the Hann window.
    assert_eq!(psd("tukey:0").1, psd("boxcar").1);
    assert_eq!(psd("tukey:1").1, psd("hann").1);
    let quarter = psd("tukey:0.25");
    assert_eq!(quarter.0, Some(0));
    assert_ne!(quarter.1, psd("hann").1);
    assert_ne!(quarter.1, psd("boxcar").1);
    assert_eq!(psd("kaiser:8").0, Some(0));
    for bad in ["tukey", "hann:0.5", "gaussian:0", "tukey:x", "kaiser:nan"] {
        let (code, _, err) = psd(bad);
        assert_eq!(code, Some(2), "--window {bad}: {err}");
        assert!(err.starts_with("envsim: error: --window"), "{err}");
    }
}

#[test]
fn a_mistyped_value_gets_the_nearest_suggestion_and_the_prefix() {
    let road = common::example();
    let out = bin()
        .args(["filter", road.to_str().unwrap(), "--model", "dce"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with("envsim: error: invalid value 'dce'"),
        "{err}"
    );
    assert!(err.contains("did you mean 'dec'?"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    // Other refusals keep clap's text after the same prefix.
    let out = bin().args(["filter", "--modle", "dec"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.starts_with("envsim: error: unexpected argument '--modle'"),
        "{err}"
    );
}

#[test]
fn psd_hints_at_the_time_column_only_when_that_is_missing() {
    let sim = common::tmp("sim.csv", "t,fz\n0,1\n0.01,2\n0.02,1\n0.03,3\n");
    let run = |args: &[&str]| {
        let out = bin().arg("psd").arg(&sim).args(args).output().unwrap();
        assert_eq!(out.status.code(), Some(1));
        String::from_utf8(out.stderr).unwrap()
    };
    let err = run(&["--column", "fzz", "--nperseg", "2"]);
    assert!(
        err.contains("no column named 'fzz'") && !err.contains("--fs"),
        "{err}"
    );
    let err = run(&["--column", "fz", "--t-col", "time", "--nperseg", "2"]);
    assert!(
        err.contains("no column named 'time'") && err.contains("--fs HZ"),
        "{err}"
    );
}

#[test]
fn notes_go_to_stderr_and_quiet_silences_them() {
    let tir = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/data/tno_205_60r15.tir"
    );
    let args = ["modes", "--tir", tir];
    let loud = bin().args(args).output().unwrap();
    assert!(loud.status.success());
    let err = String::from_utf8(loud.stderr).unwrap();
    assert!(
        err.contains("envsim: note:") && err.contains("GRAVITY is not used"),
        "{err}"
    );
    for q in ["--quiet", "-q"] {
        // The flag is global: before or after the subcommand.
        for before in [true, false] {
            let mut cmd = bin();
            if before {
                cmd.arg(q).args(args);
            } else {
                cmd.args(args).arg(q);
            }
            let quiet = cmd.output().unwrap();
            assert!(quiet.status.success());
            assert!(
                quiet.stderr.is_empty(),
                "{}",
                String::from_utf8_lossy(&quiet.stderr)
            );
            assert_eq!(quiet.stdout, loud.stdout, "--quiet changes no data");
        }
    }
    // Errors are still printed with --quiet.
    let bad = bin()
        .args(["--quiet", "filter", "/nonexistent/road.csv"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("/nonexistent/road.csv"));
}

#[test]
fn study_summary_is_a_note_that_quiet_silences() {
    let dir = std::env::temp_dir().join(format!("envsim-quiet-study-{}", std::process::id()));
    let out = bin()
        .args([
            "study",
            "--reduced",
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    succeeded(&out);
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("report.md").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn modes_says_mass_for_one_mass_and_masses_for_more() {
    let one = common::tmp(
        "one-mass.toml",
        "[top]\nkind = \"fixed\"\nstatic_load = 4000.0\n\n[[mass]]\nname = \"belt\"\n\
         mass = 7.7\nk = 1.7e6\nc = 300.0\n\n[contact]\nk = 2.4e5\nc = 50.0\n",
    );
    let out = bin()
        .args(["modes", "--params", one.to_str().unwrap()])
        .output()
        .unwrap();
    succeeded(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains(": 1 mass (belt)"), "{text}");
    let out = bin()
        .args(["modes", "--preset", "quarter-car"])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains(": 3 masses ("), "{text}");
}

#[test]
fn psd_names_the_missing_column_first() {
    let road = common::example();
    for extra in [&["--spatial"][..], &["--fs", "100"][..]] {
        let out = bin()
            .args(["psd", road.to_str().unwrap(), "--column", "q"])
            .args(extra)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8(out.stderr).unwrap();
        let first = err.trim_start_matches("envsim: error: ");
        assert!(first.contains("no column named 'q'"), "{err}");
        // The file and the missing column come before any explanation.
        let col = first.find("no column named 'q'").unwrap();
        let file = first.find("road.csv").unwrap();
        assert!(file < col, "{err}");
        assert!(!first[..col].contains("--spatial"), "{err}");
    }
}

/// The text elements of an SVG document.
/// Asserts that every one of `needles` is the text of an element of `texts`.
fn has_texts(texts: &[String], needles: &[&str]) {
    for needle in needles {
        assert!(
            texts.iter().any(|t| t == needle),
            "{needle} not in {texts:?}"
        );
    }
}

fn svg_texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split('>').nth(1))
        .map(|t| t.split('<').next().unwrap_or("").trim().to_string())
        .collect()
}

#[test]
fn psd_and_classify_draw_their_figures() {
    let dir = scratch("plot");
    let road = common::example();
    let svg = dir.join("psd.svg");
    let out = bin()
        .args([
            "psd",
            road.to_str().unwrap(),
            "--column",
            "z",
            "--spatial",
            "--nperseg",
            "512",
        ])
        .args(["--plot", svg.to_str().unwrap()])
        .output()
        .unwrap();
    succeeded(&out);
    // The CSV still goes to stdout, unchanged by --plot.
    let plain = bin()
        .args([
            "psd",
            road.to_str().unwrap(),
            "--column",
            "z",
            "--spatial",
            "--nperseg",
            "512",
        ])
        .output()
        .unwrap();
    assert_eq!(out.stdout, plain.stdout);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"));
    let texts = svg_texts(&text);
    // (0.011 cycles/m is below this 20 m profile's first bin: not marked.)
    has_texts(
        &texts,
        &[
            "Welch PSD of z",
            "spatial frequency [cycles/m]",
            "ISO 8608 fit band to 2.83 c/m",
            "PSD of z [m³]",
        ],
    );

    let svg = dir.join("class.svg");
    let out = bin()
        .args([
            "classify",
            road.to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    succeeded(&out);
    let class = String::from_utf8(out.stdout).unwrap();
    let letter = class
        .lines()
        .next()
        .unwrap()
        .trim_start_matches("class: ")
        .to_string();
    let texts = svg_texts(&std::fs::read_to_string(&svg).unwrap());
    assert!(
        texts
            .iter()
            .any(|t| t.starts_with(&format!("ISO 8608: class {letter}"))),
        "{texts:?}"
    );
    assert!(
        texts.contains(&format!("class {letter}")),
        "the class named between its bands: {texts:?}"
    );

    // An unwritable figure path is a data error naming the file.
    let out = bin()
        .args([
            "classify",
            road.to_str().unwrap(),
            "--plot",
            "/nonexistent/dir/c.svg",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("/nonexistent/dir/c.svg") && err.lines().count() == 1,
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn filter_and_simulate_draw_their_figures() {
    let dir = scratch("plot2");
    let road = common::example();
    let svg = dir.join("f.svg");
    let out = bin()
        .args(["filter", road.to_str().unwrap(), "--model", "rwf"])
        .args(["--plot", svg.to_str().unwrap()])
        .output()
        .unwrap();
    succeeded(&out);
    let plain = bin()
        .args(["filter", road.to_str().unwrap(), "--model", "rwf"])
        .output()
        .unwrap();
    assert_eq!(out.stdout, plain.stdout, "--plot changes no data");
    let texts = svg_texts(&std::fs::read_to_string(&svg).unwrap());
    has_texts(
        &texts,
        &[
            "Road and effective road (rwf)",
            "effective road w (rwf)",
            "beta (rwf)",
        ],
    );

    let svg = dir.join("s.svg");
    let out = bin()
        .args(["simulate", road.to_str().unwrap(), "--speed", "20"])
        .args(["--preset", "quarter-car", "--plot", svg.to_str().unwrap()])
        .output()
        .unwrap();
    succeeded(&out);
    let texts = svg_texts(&std::fs::read_to_string(&svg).unwrap());
    has_texts(&texts, &["fz [N]", "deflection [mm]", "contact force fz"]);
    let _ = std::fs::remove_dir_all(&dir);
}
