//! Helpers shared by the CLI integration tests: the binary, the example road,
//! temporary input files and the parsing of CSV output.

// Each test file is its own crate and uses only some of these.
#![allow(dead_code)]

use std::io::Write;
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};

/// The `envsim` binary under test.
pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_envsim"))
}

/// `examples/data/road.csv`.
pub fn example() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/data/road.csv")
}

/// The `x` and `z` columns of [`example`].
pub fn example_xz() -> (Vec<f64>, Vec<f64>) {
    let text = std::fs::read_to_string(example()).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('x'))
        .map(|l| {
            let mut it = l.split(',').map(|f| f.parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .unzip()
}

/// Writes `text` to a file `name` in this test process's scratch directory,
/// under Cargo's `target/tmp` (not the system's temporary directory, which a
/// test run leaves as it found it); the directories of earlier, finished
/// test processes are removed first.
pub fn tmp(name: &str, text: &str) -> PathBuf {
    // One directory per call: tests run in parallel threads of one process
    // and may use the same file name.
    static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    static SWEEP: std::sync::Once = std::sync::Once::new();
    let base = PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    SWEEP.call_once(|| {
        for e in std::fs::read_dir(&base).into_iter().flatten().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(pid) = name.strip_prefix("envsim-cli-test-")
                && !std::path::Path::new("/proc").join(pid).exists()
            {
                let _ = std::fs::remove_dir_all(e.path());
            }
        }
    });
    let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = base
        .join(format!("envsim-cli-test-{}", std::process::id()))
        .join(n.to_string());
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Starts `envsim args` with its standard input and output on pipes (to
/// feed and read while it runs) and its standard error discarded.
pub fn piped(args: &[&str]) -> std::process::Child {
    bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// Runs `envsim args` with `stdin` (or an empty standard input) and returns
/// its output, and whether all of `stdin` could be written.
pub fn spawn(args: &[&str], stdin: Option<&[u8]>) -> (Output, std::io::Result<()>) {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("envsim runs");
    // Feed stdin from a thread while the output is read, so that a child that
    // writes before it has read everything cannot deadlock on a full pipe.
    let mut si = child.stdin.take().unwrap();
    let data = stdin.map(<[u8]>::to_vec);
    let feeder = std::thread::spawn(move || match data {
        Some(d) => si.write_all(&d),
        None => Ok(()),
    });
    let out = child.wait_with_output().unwrap();
    let fed = feeder.join().unwrap();
    (out, fed)
}

/// Runs `envsim args` with `stdin` (or an empty standard input). A child that
/// exits before it has read all of `stdin` is not an error here.
pub fn run(args: &[&str], stdin: Option<&[u8]>) -> Output {
    spawn(args, stdin).0
}

/// Runs `envsim args`, asserts that it succeeded after reading all of `stdin`,
/// and returns its standard output.
pub fn ok(args: &[&str], stdin: Option<&[u8]>) -> String {
    let (out, fed) = spawn(args, stdin);
    assert!(
        out.status.success(),
        "envsim {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    fed.expect("envsim reads all of its standard input");
    String::from_utf8(out.stdout).unwrap()
}

/// Asserts that `envsim args` exits with `code` and a message containing
/// `needle`, without a panic.
pub fn fails(args: &[&str], stdin: Option<&[u8]>, code: i32, needle: &str) {
    let out = run(args, stdin);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "envsim {args:?}: {err}");
    assert!(
        err.contains(needle),
        "envsim {args:?}: {err:?} lacks {needle:?}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

/// Standard error as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Header and numeric rows of a CSV output.
pub fn parse(out: &(impl AsRef<[u8]> + ?Sized)) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::str::from_utf8(out.as_ref()).unwrap();
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|f| f.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

/// A file of `examples/data` (its path as text).
pub fn data(name: &str) -> String {
    format!("{}/../../examples/data/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// Runs `envsim args` with `stdin`: (exit code, -1 for a signal; stdout;
/// stderr), as text.
pub fn outcome(args: &[&str], stdin: Option<&[u8]>) -> (i32, String, String) {
    let o = run(args, stdin);
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8(o.stdout).unwrap(),
        String::from_utf8(o.stderr).unwrap(),
    )
}

/// Asserts that a finished run succeeded, showing its stderr if not.
pub fn succeeded(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// The CSV of `envsim vehicle simulate - --preset sedan --speed 20 --seat`
/// on the two tracks of an ISO 8608 class D road (`--track-width 1.55
/// --dx 0.02 --seed 1`) of `length` metres: the first stages of the
/// one-liner in `envsim vehicle simulate --help`.
pub fn sedan_seat_on_iso_d(length: &str) -> String {
    let road = ok(
        &[
            "road",
            "iso8608",
            "--class",
            "D",
            "--tracks",
            "2",
            "--track-width",
            "1.55",
            "--length",
            length,
            "--dx",
            "0.02",
            "--seed",
            "1",
        ],
        None,
    );
    ok(
        &[
            "vehicle", "simulate", "-", "--preset", "sedan", "--speed", "20", "--seat",
        ],
        Some(road.as_bytes()),
    )
}
