//! `envsim comfort` and `envsim weight`: the library's numbers through CSV,
//! chunked reading equal to one pass, exit codes (the `--help` examples run
//! in tests/surface.rs).

mod common;

use common::{bin, ok, parse, succeeded, tmp};
use envsim::comfort::{Weighting, comfort, weight};

/// A 30 s signal at 500 Hz (15 000 rows: several of the CLI's 4096-row chunks).
fn signal() -> (Vec<f64>, String) {
    let fs = 500.0;
    let x: Vec<f64> = (0..15_000)
        .map(|i| {
            let t = i as f64 / fs;
            0.8 * (2.0 * std::f64::consts::PI * 4.7 * t).sin()
                + 0.3 * (2.0 * std::f64::consts::PI * 31.0 * t).cos()
        })
        .collect();
    let mut csv = String::from("t,a\n");
    for (i, v) in x.iter().enumerate() {
        csv.push_str(&format!("{},{}\n", i as f64 / fs, v));
    }
    (x, csv)
}

fn json(out: &std::process::Output) -> serde_json::Value {
    succeeded(out);
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_cli_reports_the_library_result_of_the_whole_array() {
    let (x, csv) = signal();
    let path = tmp("sig.csv", &csv);
    let lib = comfort(&x, 500.0, Weighting::Wk, 1.0).unwrap();
    for args in [vec!["--fs", "500"], vec![]] {
        let out = bin()
            .arg("comfort")
            .arg(&path)
            .args(["--column", "a", "--json"])
            .args(&args)
            .output()
            .unwrap();
        let v = json(&out);
        assert_eq!(v["a_w"].as_f64().unwrap(), lib.summary.a_w);
        assert_eq!(v["vdv"].as_f64().unwrap(), lib.summary.vdv);
        assert_eq!(v["mtvv_linear"].as_f64().unwrap(), lib.summary.mtvv_linear);
        assert_eq!(
            v["mtvv_exponential"].as_f64().unwrap(),
            lib.summary.mtvv_exponential
        );
        assert_eq!(v["msdv"].as_f64().unwrap(), lib.msdv);
        assert_eq!(v["comfort"], lib.comfort);
        assert_eq!(v["weighting"], "Wk");
        // The keys in report order: the library's list, then the axis
        // (the Python dict's order; tests/python/test_comfort.py).
        let text = String::from_utf8(out.stdout.clone()).unwrap();
        let keys: Vec<&str> = text
            .lines()
            .filter_map(|l| l.trim().strip_prefix('"')?.split('"').next())
            .collect();
        let mut want: Vec<&str> = lib.fields().iter().map(|(k, _)| *k).collect();
        want.push("axis");
        assert_eq!(keys, want);
        assert_eq!(
            &want[..13],
            [
                "a_w",
                "vdv",
                "mtvv_linear",
                "mtvv_exponential",
                "crest_factor",
                "mtvv_ratio",
                "vdv_ratio",
                "comfort",
                "msdv",
                "duration",
                "fs",
                "weighting",
                "tau",
            ]
        );
        // The table: the same keys, the same order.
        let table = bin()
            .arg("comfort")
            .arg(&path)
            .args(["--column", "a"])
            .args(&args)
            .output()
            .unwrap();
        let rows: Vec<String> = String::from_utf8(table.stdout)
            .unwrap()
            .lines()
            .filter_map(|l| Some(l.split(':').next()?.to_string()))
            .collect();
        assert_eq!(rows, want[..want.len() - 1]);
    }
    // --axis x: Wd and the factor 1.4 on A(8).
    let out = bin()
        .arg("comfort")
        .arg(&path)
        .args(["--column", "a", "--json", "--axis", "x"])
        .output()
        .unwrap();
    let v = json(&out);
    let wd = comfort(&x, 500.0, Weighting::Wd, 1.0).unwrap();
    assert_eq!(v["weighting"], "Wd");
    assert_eq!(v["a8"].as_f64().unwrap(), 1.4 * wd.summary.a_w);
    // --tau changes the running r.m.s.
    let out = bin()
        .arg("comfort")
        .arg(&path)
        .args(["--column", "a", "--json", "--tau", "0.125"])
        .output()
        .unwrap();
    let short = comfort(&x, 500.0, Weighting::Wk, 0.125).unwrap();
    assert_eq!(
        json(&out)["mtvv_exponential"].as_f64().unwrap(),
        short.summary.mtvv_exponential
    );
}

#[test]
fn weight_and_running_write_the_library_signals() {
    let (x, csv) = signal();
    let path = tmp("sig.csv", &csv);
    let out = bin()
        .arg("weight")
        .arg(&path)
        .args(["--column", "a", "--weighting", "wd"])
        .output()
        .unwrap();
    succeeded(&out);
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,a_w"));
    let y: Vec<f64> = lines
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(y, weight(&x, 500.0, Weighting::Wd).unwrap());

    let running = path.with_file_name("running.csv");
    let out = bin()
        .arg("comfort")
        .arg(&path)
        .args(["--column", "a", "--json", "--running"])
        .arg(&running)
        .output()
        .unwrap();
    let v = json(&out);
    let text = std::fs::read_to_string(&running).unwrap();
    let vals: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
        .collect();
    assert_eq!(vals.len(), x.len());
    let max = vals.iter().fold(0.0f64, |m, v| m.max(*v));
    assert_eq!(max, v["mtvv_linear"].as_f64().unwrap());
}

#[test]
fn bad_input_and_flags_are_errors_with_the_right_exit_code() {
    let (_, csv) = signal();
    let path = tmp("sig.csv", &csv);
    let run = |args: &[&str]| bin().arg("comfort").arg(&path).args(args).output().unwrap();
    for (args, code, says) in [
        (
            vec!["--column", "a", "--weighting", "wq"],
            2,
            "valid weightings: Wk, Wd, Wf, Wc, We, Wj, Wb, Wm",
        ),
        (
            vec!["--column", "a", "--fs", "100"],
            2,
            "the lowest usable fs is 178.2",
        ),
        (vec!["--column", "a", "--fs", "0"], 2, "--fs"),
        (vec!["--column", "a", "--tau", "0"], 2, "--tau"),
        (
            vec!["--column", "a", "--axis", "w"],
            2,
            "valid axes: x, y, z",
        ),
        (
            vec!["--column", "a", "--tau", "40"],
            1,
            "shorter than the integration time",
        ),
    ] {
        let out = run(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    let bad = tmp("nan.csv", "t,a\n0,0\n0.002,1\n0.004,nan\n0.006,0\n");
    let out = bin()
        .arg("comfort")
        .arg(&bad)
        .args(["--column", "a"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("nan.csv:4"), "{err}");
}

#[test]
fn the_seat_of_the_car_goes_straight_into_comfort() {
    // The one-liner of `envsim vehicle simulate --help`, stage by stage.
    let car = common::sedan_seat_on_iso_d("100");
    let out = ok(
        &["comfort", "-", "--column", "a_seat", "--json"],
        Some(car.as_bytes()),
    );
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    // The oracle: the library on the a_seat column, fs from t (dx/V = 1 ms).
    let (header, rows) = parse(&car);
    let col = header.iter().position(|h| h == "a_seat").unwrap();
    let a_seat: Vec<f64> = rows.iter().map(|r| r[col]).collect();
    let fs = v["fs"].as_f64().unwrap();
    assert!((fs / 1000.0 - 1.0).abs() < 1e-9, "{fs}");
    let lib = comfort(&a_seat, fs, Weighting::Wk, 1.0).unwrap();
    assert_eq!(v["a_w"].as_f64().unwrap(), lib.summary.a_w);
    assert_eq!(v["vdv"].as_f64().unwrap(), lib.summary.vdv);
    assert_eq!(v["msdv"].as_f64().unwrap(), lib.msdv);
    assert_eq!(v["comfort"], lib.comfort);
    // A seat that moves: ISO D at 20 m/s is felt.
    assert!(lib.summary.a_w > 0.05, "{}", lib.summary.a_w);
}
