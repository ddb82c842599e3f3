//! Memory and time bounds, no panics, no misleading output, and CSV the way
//! measurements come — each with the real binary.

mod common;

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{bin, example, fails, ok, run, stderr, tmp};

/// Runs a shell command line with `$E` set to the binary.
fn sh(script: &str) -> std::process::Output {
    Command::new("sh")
        .arg("-c")
        .arg(script)
        .env("E", env!("CARGO_BIN_EXE_envsim"))
        .output()
        .unwrap()
}

/// One line on stderr, no panic.
fn one_line(o: &std::process::Output) -> String {
    let err = stderr(o);
    assert_eq!(err.lines().count(), 1, "{err:?}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

#[test]
fn endless_line_is_refused_naming_the_line() {
    let o = bin()
        .args(["filter", "/dev/zero", "--model", "scp"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = one_line(&o);
    assert!(
        err.contains("/dev/zero:1: line longer than 1048576 bytes"),
        "{err}"
    );
    // A long line after good ones is named by its number.
    let mut text = String::from("x,z\n0,0\n0.1,0\n");
    text.push_str(&"1".repeat(1 << 21));
    let p = tmp("long.csv", &text);
    let o = bin().arg("filter").arg(&p).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    assert!(
        one_line(&o).contains("long.csv:4: line longer"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn resample_across_a_huge_gap_is_refused_naming_both_x() {
    fails(
        &["filter", "-", "--resample", "0.001"],
        Some(b"x,z\n0,0\n0.001,0\n1e308,0\n"),
        1,
        "<stdin>:4: resampling from x = 0.001 to x = 1e308",
    );
    // Refused on the first interval: no interval is coarse enough for the
    // step, which is the command line's (exit 2 naming it).
    fails(
        &["classify", "-", "--resample", "1e-308"],
        Some(b"x,z\n0,0\n0.005,0\n0.01,0\n"),
        2,
        "--resample 1e-308: <stdin>:3: resampling from x = 0.0 to x = 0.005",
    );
}

#[test]
fn user_sizes_are_checked_before_allocating() {
    let road = example();
    let road = road.to_str().unwrap();
    for args in [
        vec![
            "psd",
            road,
            "--column",
            "z",
            "--spatial",
            "--nperseg",
            "1000000000",
        ],
        vec![
            "psd",
            road,
            "--column",
            "z",
            "--spatial",
            "--nfft",
            "18446744073709551615",
        ],
        vec![
            "road", "iso8608", "--class", "B", "--length", "1e9", "--dx", "0.001", "--seed", "1",
        ],
        vec!["road", "step", "--height", "0.01", "--dx", "1e-9"],
    ] {
        let o = bin().args(&args).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = one_line(&o);
        assert!(err.contains("limit") || err.contains("2^27"), "{err}");
        assert!(o.stdout.is_empty());
    }
}

#[test]
fn tiny_dt_is_refused_unless_forced() {
    let road = example();
    let o = bin()
        .arg("simulate")
        .arg(&road)
        .args(["--speed", "20", "--dt", "1e-12"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = one_line(&o);
    assert!(
        err.contains("--force") && err.contains("integration steps"),
        "{err}"
    );
    // More than 1e9 sub-steps for one sample: refused even from a pipe.
    let o = common::run(
        &["simulate", "-", "--speed", "1", "--dt", "1e-12"],
        Some(b"x,w\n0,0\n0.1,0\n0.2,0\n"),
    );
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    one_line(&o);
    // A run inside the budget is not affected.
    ok(
        &["simulate", "-", "--speed", "10", "--dt", "1e-6"],
        Some(b"x,w\n0,0\n0.01,0\n0.02,0\n"),
    );
}

#[test]
fn dt_budget_of_a_pipe_is_refused_up_front() {
    // 2e6 sub-steps per row (0.1 m at 1 m/s, dt 5e-8) from a pipe: an input
    // of unknown length counts as at least 1000 rows, so the run is refused
    // before its first step (it used to run until 1e9 steps were counted).
    let rows = b"x,w\n0,0\n0.1,0\n";
    let args = ["simulate", "-", "--speed", "1", "--dt", "5e-8"];
    let o = common::run(&args, Some(rows));
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let err = one_line(&o);
    for needle in [
        "--dt 5e-8: this run needs at least 2.000e9 integration steps",
        "per road sample",
        "unknown length counts as at least 1000 samples",
        "--force",
    ] {
        assert!(err.contains(needle), "{err} lacks {needle}");
    }
    assert!(o.stdout.is_empty(), "rows were written before the refusal");
    // --force runs it (4e6 steps).
    let out = ok(&[&args[..], &["--force"]].concat(), Some(rows));
    assert_eq!(out.lines().count(), 3, "{out}");
    // The same rows from a file, whose length is known: inside the budget.
    let file = tmp("two.csv", std::str::from_utf8(rows).unwrap());
    let o = bin()
        .arg("simulate")
        .arg(&file)
        .args(&args[2..])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(o.stdout, out.as_bytes());
    // --help states the rule.
    let help = ok(&["simulate", "--help"], None);
    let help = help.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(help.contains("unknown length"), "{help}");
    assert!(help.contains("1e6 sub-steps per row"), "{help}");
}

#[test]
fn huge_and_tiny_numbers_are_echoed_short() {
    for (args, number) in [
        (vec!["simulate", "-", "--speed=-1e308"], "-1e308"),
        (
            vec!["simulate", "-", "--speed", "1", "--dt=-1e-300"],
            "-1e-300",
        ),
        (
            vec!["simulate", "-", "--speed", "1", "--load=-1e308"],
            "-1e308",
        ),
        (
            vec!["filter", "-", "--model", "dec", "--a-e=-1e308"],
            "-1e308",
        ),
        (vec!["iri", "-", "--segment", "1e-300"], "1e-300"),
        (
            vec!["road", "cleat", "--height", "0.01", "--length=-1e308"],
            "-1e308",
        ),
        (
            vec!["road", "step", "--height", "0.01", "--dx=-1e-300"],
            "-1e-300",
        ),
        (
            vec!["filter", "-", "--model", "dec", "--dx=-1e308"],
            "-1e308",
        ),
        (
            vec!["filter", "-", "--model", "dec", "--resample=-1e-300"],
            "-1e-300",
        ),
        (
            vec!["filter", "-", "--model", "dec", "--x-scale=-1e308"],
            "-1e308",
        ),
        (
            vec!["filter", "-", "--model", "dec", "--z-scale=-1e-300"],
            "-1e-300",
        ),
        (vec!["modes", "--in-plane", "--load=-1e308"], "-1e308"),
    ] {
        let o = common::run(&args, Some(b"x,z\n0,0\n0.1,0\n0.2,0\n"));
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        let err = one_line(&o);
        assert!(err.contains(number), "{args:?}: {err}");
        assert!(err.len() < 300, "{args:?}: {} bytes: {err}", err.len());
    }
}

#[test]
fn huge_values_in_rows_and_windows_are_echoed_short() {
    // Row values in the spacing and ordering errors.
    for (input, want) in [
        (
            &b"x,z\n0,0\n1e308,0\n1,0\n"[..],
            ":4: x is not increasing (1.0 after 1e308)",
        ),
        (
            &b"x,z\n0,0\n0.001,0\n1e300,0\n"[..],
            ":4: spacing is not uniform (1e300 - 0.001 = 1e300 where the first spacing is 0.001)",
        ),
    ] {
        let o = common::run(&["filter", "-", "--model", "dec"], Some(input));
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        let err = one_line(&o);
        assert!(err.contains(want), "{err}");
    }
    // A window wider than the limit names the value, the spacing and the limit.
    let o = common::run(
        &["filter", "-", "--model", "dec", "--a-e", "1e308"],
        Some(b"x,z\n0,0\n0.001,0\n0.002,0\n"),
    );
    assert!(!o.status.success());
    let err = one_line(&o);
    assert!(
        err.contains("a_e = 1e308 m spans inf samples at dx = 0.001 m, more than the limit"),
        "{err}"
    );
    assert!(err.len() < 300, "{err}");
}

#[test]
fn slow_producer_sees_output_before_its_end() {
    slow_producer(&["filter", "-", "--model", "scp"], "x,z", "x,z,w,beta");
    slow_producer(
        &["simulate", "-", "--speed", "100"],
        "x,w",
        "t,x,w,beta,fz,f_axle,z_belt,v_belt,a_belt",
    );
}

/// Feeds `envsim args` a row every 0.3 s and checks that the header and
/// rows arrive before the input ends.
fn slow_producer(args: &[&str], input_header: &str, output_header: &str) {
    let mut child = common::piped(args);
    let mut stdin = child.stdin.take().unwrap();
    let stdout = child.stdout.take().unwrap();
    let (tx, rx) = std::sync::mpsc::channel();
    let reader = std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines() {
            let line = line.unwrap();
            let _ = tx.send((Instant::now(), line));
        }
    });
    writeln!(stdin, "{input_header}").unwrap();
    let mut sent_last = None;
    for i in 0..8 {
        writeln!(stdin, "{},0", i as f64 * 0.1).unwrap();
        stdin.flush().unwrap();
        sent_last = Some(Instant::now());
        std::thread::sleep(Duration::from_millis(300));
    }
    let end = sent_last.unwrap();
    // Before the producer ends, the header and rows have arrived.
    let mut early = Vec::new();
    while let Ok((t, line)) = rx.try_recv() {
        assert!(t <= end + Duration::from_millis(300));
        early.push(line);
    }
    drop(stdin);
    assert!(child.wait().unwrap().success(), "{args:?}");
    reader.join().unwrap();
    assert!(
        early.len() >= 5,
        "{args:?}: only {early:?} before the input ended"
    );
    assert_eq!(early[0], output_header);
}

#[test]
fn completions_into_a_closed_pipe_do_not_panic() {
    let mut child = bin()
        .args(["completions", "bash"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = sh("\"$E\" completions bash | head -1");
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).lines().count() == 1);
}

#[test]
fn full_stderr_does_not_panic() {
    let p = tmp("bad-full.csv", "x,z\n0,0\n1,abc\n");
    let o = sh(&format!("\"$E\" filter '{}' 2>/dev/full", p.display()));
    assert_eq!(o.status.code(), Some(1));
    let o = sh("\"$E\" filter --no-such-flag 2>/dev/full");
    assert_eq!(o.status.code(), Some(2));
    // A run with notes (the .tir mapping's) to a full stderr.
    let o = sh(&format!(
        "\"$E\" modes --tir '{}/../../examples/data/tno_205_60r15.tir' 2>/dev/full",
        env!("CARGO_MANIFEST_DIR")
    ));
    assert_eq!(o.status.code(), Some(0));
}

#[test]
fn closed_stdout_is_an_error() {
    let road = example();
    for cmd in [
        format!("\"$E\" filter '{}' >&-", road.display()),
        "\"$E\" modes >&-".to_string(),
        "\"$E\" road step --height 0.01 >&-".to_string(),
    ] {
        let o = sh(&cmd);
        assert_eq!(o.status.code(), Some(1), "{cmd}");
        assert!(one_line(&o).contains("standard output is closed"), "{cmd}");
    }
    // Output thrown away on purpose is not an error.
    assert_eq!(sh("\"$E\" modes >/dev/null").status.code(), Some(0));
}

#[test]
fn rows_must_have_the_header_field_count() {
    // A decimal-comma value in a comma file: three fields under a two-field header.
    let text = b"x,z\n0,0\n1.0,1,5\n2.0,0\n";
    fails(
        &["filter", "-", "--dx", "1"],
        Some(text),
        1,
        "<stdin>:3: the row has 3 fields where the header has 2; if the numbers use \
         decimal commas, give --delimiter ';'",
    );
    // Explicitly flexible: the extra field is ignored.
    ok(&["filter", "-", "--flexible", "--model", "scp"], Some(text));
    fails(
        &["filter", "-"],
        Some(b"x,z,q\n0,0,1\n1,0\n"),
        1,
        "<stdin>:3: missing field 'q'",
    );
}

#[test]
fn delimiters_are_detected_and_decimal_commas_read() {
    let comma = ok(
        &["filter", "-", "--model", "scp"],
        Some(b"x,z\n0,0\n0.5,1.5\n1,0\n"),
    );
    for text in [
        &b"x;z\n0;0\n0.5;1.5\n1;0\n"[..],
        b"x;z\n0;0\n0,5;1,5\n1;0\n",
        b"# comment; with a semicolon\nx\tz\n0\t0\n0.5\t1.5\n1\t0\n",
        b"x\tz\n0\t0\n0,5\t1,5\n1\t0\n",
    ] {
        assert_eq!(ok(&["filter", "-", "--model", "scp"], Some(text)), comma);
    }
    assert_eq!(
        ok(
            &["filter", "-", "--model", "scp", "--delimiter", "tab"],
            Some(b"x\tz\n0\t0\n0.5\t1.5\n1\t0\n")
        ),
        comma
    );
    fails(
        &["filter", "-", "--delimiter", "|"],
        Some(b"x|z\n"),
        2,
        "expected ','",
    );
}

#[test]
fn scales_convert_units() {
    let m = ok(
        &["filter", "-", "--model", "rwf"],
        Some(b"x,z\n0,0\n0.01,0.002\n0.02,0\n0.03,0.001\n"),
    );
    let mm = ok(
        &[
            "filter",
            "-",
            "--model",
            "rwf",
            "--x-scale",
            "0.001",
            "--z-scale",
            "0.001",
        ],
        Some(b"x,z\n0,0\n10,2\n20,0\n30,1\n"),
    );
    let parse = |s: &str| -> Vec<Vec<f64>> {
        s.lines()
            .skip(1)
            .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
            .collect()
    };
    let (a, b) = (parse(&m), parse(&mm));
    assert_eq!(a.len(), b.len());
    for (ra, rb) in a.iter().zip(&b) {
        for (va, vb) in ra.iter().zip(rb) {
            assert!((va - vb).abs() <= 1e-15, "{ra:?} vs {rb:?}");
        }
    }
    fails(
        &["filter", "-", "--z-scale", "0"],
        Some(b"x,z\n0,0\n1,0\n"),
        2,
        "--z-scale",
    );
}

#[test]
fn echoed_input_is_escaped_and_cut() {
    let o = run(&["filter", "-"], Some(b"x,\x1b[31mred\x07\nq,1\n"));
    assert_eq!(o.status.code(), Some(1));
    let err = one_line(&o);
    assert!(!err.contains('\x1b') && !err.contains('\x07'), "{err:?}");
    assert!(err.contains("\\u{1b}[31mred"), "{err}");
    let mut wide: Vec<u8> = (0..1_000_000)
        .flat_map(|i| format!("c{i},").into_bytes())
        .collect();
    wide.truncate(wide.len() - 1);
    wide.extend_from_slice(b"\n");
    let o = run(&["filter", "-"], Some(&wide));
    assert_eq!(o.status.code(), Some(1));
    let err = one_line(&o);
    assert!(err.len() < 400, "{} bytes", err.len());
    let o = run(&["filter", "-"], Some(b"x,z\n0,0\n1,\x1b]0;pwned\x07\n"));
    let err = one_line(&o);
    assert!(!err.contains('\x1b'), "{err:?}");
}

#[test]
fn semicolon_file_names_columns_properly() {
    // Auto-detected: the columns are found, no "(columns: x;z)".
    ok(
        &["classify", "-", "--dx", "0.01"],
        Some(&{
            let mut t = b"z\n".to_vec();
            for i in 0..5000 {
                t.extend_from_slice(format!("{}\n", ((i * 7919) % 101) as f64 * 1e-4).as_bytes());
            }
            t
        }),
    );
    let o = run(
        &["filter", "-", "--delimiter", ","],
        Some(b"x;z\n0;0\n1;0\n"),
    );
    let err = one_line(&o);
    assert!(err.contains("give --delimiter ';'"), "{err}");
}
