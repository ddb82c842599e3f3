//! `envsim filter` end to end: the real binary against the library, streaming
//! from stdin, every bad-input case, usage errors and a closed pipe.

use std::io::{BufRead, BufReader};
use std::process::Stdio;

use envsim::envelope::{CamParams, Envelope, Model, R0};

mod common;
use common::{bin, example, example_xz, ok, tmp};

/// Parses `x,z,w,beta` output (skipping the header) into columns.
fn parse(out: &(impl AsRef<[u8]> + ?Sized)) -> (Vec<String>, Vec<[f64; 4]>) {
    let (header, rows) = common::parse(out);
    let rows = rows.iter().map(|v| [v[0], v[1], v[2], v[3]]).collect();
    (header, rows)
}

#[test]
fn matches_the_library_for_every_model() {
    let (x, z) = example_xz();
    let dx = 0.005;
    let path = example();
    let path = path.to_str().unwrap();
    for (args, model) in [
        (vec!["--model", "scp"], Model::Scp),
        (vec!["--model", "rwf"], Model::Rwf { radius: R0 }),
        (
            vec!["--model", "rwf", "--radius", "0.25"],
            Model::Rwf { radius: 0.25 },
        ),
        (vec!["--model", "dec"], Model::Dec(CamParams::tno(4000.0))),
        (
            vec!["--model", "dec", "--load", "2500"],
            Model::Dec(CamParams::tno(2500.0)),
        ),
        (
            vec!["--model", "dec", "--contact-length", "paper"],
            Model::Dec(CamParams::paper()),
        ),
        (
            vec![
                "--model", "dec", "--a-e", "0.3", "--b-e", "0.2", "--c-e", "2", "--l-s", "0",
            ],
            Model::Dec(CamParams {
                a_e: 0.3,
                b_e: 0.2,
                c_e: 2.0,
                l_s: 0.0,
            }),
        ),
    ] {
        let mut all = vec!["filter", path];
        all.extend(&args);
        let (header, rows) = parse(&ok(&all, None));
        assert_eq!(header, ["x", "z", "w", "beta"]);
        let want = Envelope::new(model, dx).unwrap().apply(&z).unwrap();
        assert_eq!(rows.len(), z.len(), "{args:?}");
        for (i, r) in rows.iter().enumerate() {
            assert_eq!(r[0], x[i]);
            assert_eq!(r[1], z[i]);
            // Shortest round-trip formatting: the numbers read back exactly.
            assert_eq!(r[2].to_bits(), want.w[i].to_bits(), "{args:?} w[{i}]");
            assert_eq!(r[3].to_bits(), want.beta[i].to_bits(), "{args:?} beta[{i}]");
        }
    }
}

#[test]
fn stdin_streaming_equals_file_input_and_default_is_dec() {
    let data = std::fs::read(example()).unwrap();
    let from_stdin = ok(&["filter", "-"], Some(&data));
    let from_stdin_implicit = ok(&["filter"], Some(&data));
    let from_file = ok(
        &["filter", example().to_str().unwrap(), "--model", "dec"],
        None,
    );
    assert_eq!(from_stdin, from_file);
    assert_eq!(from_stdin_implicit, from_file);
}

#[test]
fn headerless_single_column_with_dx_and_output_file() {
    let (_, z) = example_xz();
    let text: String = z.iter().map(|v| format!("{v}\n")).collect();
    let p = tmp("single.txt", &text);
    let out = std::env::temp_dir().join(format!("envsim-filter-out-{}.csv", std::process::id()));
    ok(
        &[
            "filter",
            p.to_str().unwrap(),
            "--dx",
            "0.005",
            "--model",
            "rwf",
            "-o",
            out.to_str().unwrap(),
        ],
        None,
    );
    let (_, rows) = parse(&std::fs::read(&out).unwrap());
    let want = Envelope::new(Model::Rwf { radius: R0 }, 0.005)
        .unwrap()
        .apply(&z)
        .unwrap();
    assert_eq!(rows.len(), z.len());
    for (i, r) in rows.iter().enumerate() {
        assert!((r[0] - i as f64 * 0.005).abs() < 1e-12);
        assert_eq!(r[2], want.w[i]);
    }
    std::fs::remove_file(out).unwrap();
}

#[test]
fn named_columns_and_resampling() {
    let p = tmp(
        "named.csv",
        "# survey\nDist,speed,Height\n0,1,0\n0.5,1,0.01\n2,1,0.04\n3,1,0.04\n",
    );
    let out = ok(
        &[
            "filter",
            p.to_str().unwrap(),
            "--x-col",
            "dist",
            "--z-col",
            "height",
            "--resample",
            "0.5",
            "--model",
            "scp",
        ],
        None,
    );
    let (_, rows) = parse(&out);
    let xs: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    let zs: Vec<f64> = rows.iter().map(|r| r[1]).collect();
    assert_eq!(xs, [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]);
    let want = [0.0, 0.01, 0.02, 0.03, 0.04, 0.04, 0.04];
    for (a, b) in zs.iter().zip(want) {
        assert!((a - b).abs() < 1e-12, "{zs:?}");
    }
    // SCP: w = z, beta the central difference.
    assert_eq!(rows[3][2], rows[3][1]);
    assert!((rows[3][3] - (0.04 - 0.02) / 1.0).abs() < 1e-12);
}

/// Runs with a file and expects exit 1 and one line naming the file and line.
fn expect_data_error(name: &str, text: &str, extra: &[&str], needles: &[&str]) {
    let p = tmp(name, text);
    let mut args = vec!["filter", p.to_str().unwrap()];
    args.extend(extra);
    let out = bin().args(&args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{name}: {err}");
    assert!(err.starts_with("envsim: error: "), "{name}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{name}: one line expected: {err}"
    );
    assert!(!err.contains("panicked"), "{name}: {err}");
    for n in needles {
        assert!(err.contains(n), "{name}: '{n}' not in: {err}");
    }
}

#[test]
fn bad_input_is_one_clear_line_and_exit_1() {
    expect_data_error(
        "notinc.csv",
        "x,z\n0,0\n0.1,0\n0.1,1\n",
        &[],
        &["notinc.csv:4", "increas"],
    );
    expect_data_error(
        "nonuni.csv",
        "x,z\n0,0\n0.1,0\n0.2,0\n0.35,1\n",
        &[],
        &["nonuni.csv:5", "spacing"],
    );
    expect_data_error(
        "nonnum.csv",
        "x,z\n0,0\n0.1,abc\n0.2,0\n",
        &[],
        &["nonnum.csv:3", "abc"],
    );
    expect_data_error(
        "nan.csv",
        "x,z\n0,0\n0.1,NaN\n0.2,0\n",
        &[],
        &["nan.csv:3", "not finite"],
    );
    expect_data_error(
        "inf.csv",
        "x,z\n0,0\n0.1,0\n0.2,inf\n",
        &[],
        &["inf.csv:4", "not finite"],
    );
    expect_data_error(
        "nocol.csv",
        "x,height\n0,0\n0.1,0\n",
        &[],
        &["nocol.csv:1", "'z'"],
    );
    expect_data_error("empty.csv", "", &[], &["empty.csv", "empty"]);
    expect_data_error(
        "onlycomments.csv",
        "# nothing\n",
        &[],
        &["onlycomments.csv", "empty"],
    );
    expect_data_error(
        "short.csv",
        "x,z\n0,0\n",
        &[],
        &["short.csv:2", "one data row"],
    );
    expect_data_error(
        "short1.txt",
        "0.5\n",
        &["--dx", "0.1"],
        &["short1.txt", "too short"],
    );
    let out = bin()
        .args(["filter", "/nonexistent/road.csv"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/road.csv"), "{err}");
}

#[test]
fn failed_run_leaves_no_output_file() {
    let p = tmp("late-error.csv", &{
        let mut s = String::from("x,z\n");
        for i in 0..5000 {
            s.push_str(&format!(
                "{},{}\n",
                i as f64 * 0.001,
                if i == 4000 {
                    "oops".into()
                } else {
                    "0".to_string()
                }
            ));
        }
        s
    });
    let out_path =
        std::env::temp_dir().join(format!("envsim-filter-fail-{}.csv", std::process::id()));
    let out = bin()
        .args([
            "filter",
            p.to_str().unwrap(),
            "--model",
            "rwf",
            "-o",
            out_path.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("late-error.csv:4002"));
    assert!(!out_path.exists());
    let dir = out_path.parent().unwrap();
    let stem = out_path.file_name().unwrap().to_str().unwrap().to_string();
    let leftovers = std::fs::read_dir(dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_str()
                .unwrap()
                .starts_with(&stem)
        })
        .count();
    assert_eq!(leftovers, 0, "a partial file was left behind");
}

#[test]
fn usage_errors_exit_2() {
    let path = example();
    let path = path.to_str().unwrap();
    for args in [
        vec!["filter", path, "--model", "rwf", "--radius", "-1"],
        vec!["filter", path, "--model", "rwf", "--load", "3000"],
        vec!["filter", path, "--model", "dec", "--c-e", "0.5"],
        vec!["filter", path, "--model", "dec", "--radius", "0.3"],
        vec!["filter", path, "--model", "bogus"],
        vec!["filter", path, "--dx", "-1"],
    ] {
        let out = bin().args(&args).output().unwrap();
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(out.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn help_shows_defaults_and_examples() {
    let out = bin().args(["filter", "--help"]).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    for n in [
        "[default: dec]",
        "0.3135",
        "4000",
        "Examples:",
        "--contact-length",
        "--resample",
    ] {
        assert!(text.contains(n), "'{n}' not in --help");
    }
}

#[test]
fn closed_pipe_ends_quietly_with_exit_0() {
    // 200 000 rows: far more than the pipe buffer, so the writer hits EPIPE.
    let mut data = String::from("x,z\n");
    for i in 0..200_000 {
        data.push_str(&format!(
            "{},{}\n",
            i as f64 * 0.001,
            ((i % 97) as f64) * 1e-4
        ));
    }
    let p = tmp("long.csv", &data);
    let mut child = bin()
        .args(["filter", p.to_str().unwrap(), "--model", "rwf"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    {
        let stdout = child.stdout.take().unwrap();
        let mut lines = BufReader::new(stdout).lines();
        for _ in 0..5 {
            lines.next().unwrap().unwrap();
        }
        // Dropping the reader closes the pipe.
    }
    let out = child.wait_with_output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
