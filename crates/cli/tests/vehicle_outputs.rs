//! `envsim vehicle simulate --point` and `vehicle modes --damped`: the new
//! columns against the library run, the damped modes against
//! `Vehicle::damped_modes`, and the flags' errors.

mod common;

use common::{fails, ok, parse, tmp};
use envsim::car::{CarSource, VehicleSpec};
use envsim::setup::SimulationSpec;
use envsim::vehicle::{PointParams, VehicleParams};

/// A two-track CSV with a bump under the left wheels only.
fn road() -> String {
    let mut s = String::from("x,z_left,z_right\n");
    for i in 0..2000 {
        let x = i as f64 * 0.01;
        let l = if (3.0..3.5).contains(&x) {
            0.01 * (1.0 - (std::f64::consts::TAU * (x - 3.0) / 0.5).cos())
        } else {
            0.0
        };
        s.push_str(&format!("{x},{l},0\n"));
    }
    s
}

#[test]
fn points_are_columns_equal_to_the_library_run() {
    let file = tmp("road.csv", &road());
    let f = file.to_str().unwrap();
    let out = ok(
        &[
            "vehicle",
            "simulate",
            f,
            "--preset",
            "sedan",
            "--speed",
            "20",
            "--model",
            "scp",
            "--point",
            "floor:-0.2:0.37",
            "--point",
            "cg:0:0",
        ],
        None,
    );
    let (names, rows) = parse(&out);
    let spec = VehicleSpec {
        sim: SimulationSpec {
            speed: 20.0,
            envelope: Some(envsim::envelope::EnvelopeSpec::new(
                envsim::envelope::ModelKind::Scp,
            )),
            ..SimulationSpec::default()
        },
        points: vec![
            PointParams::new("floor", -0.2, 0.37),
            PointParams::new("cg", 0.0, 0.0),
        ],
        ..VehicleSpec::new(CarSource::Preset("sedan".into()))
    };
    let car = spec.resolve().unwrap();
    assert_eq!(names, car.column_names());
    let (x, l, r): (Vec<f64>, Vec<f64>, Vec<f64>) = {
        let text = road();
        let mut x = Vec::new();
        let mut l = Vec::new();
        let mut r = Vec::new();
        for line in text.lines().skip(1) {
            let v: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
            x.push(v[0]);
            l.push(v[1]);
            r.push(v[2]);
        }
        (x, l, r)
    };
    let lib = car.run_xz(&x, &l, &r).unwrap();
    assert_eq!(rows.len(), lib.columns[0].len());
    for (j, n) in names.iter().enumerate() {
        let col = lib.column(n).unwrap();
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(row[j], col[i], "{n} row {i}");
        }
    }
    let at = |n: &str| names.iter().position(|c| c == n).unwrap();
    for row in &rows {
        assert_eq!(row[at("a_cg")], row[at("a_body")]);
    }
    assert!(rows.iter().any(|r| r[at("phi_dd")].abs() > 0.1));
}

#[test]
fn point_flag_errors_name_the_flag() {
    let file = tmp("road.csv", &road());
    let f = file.to_str().unwrap();
    let base = [
        "vehicle", "simulate", f, "--preset", "sedan", "--speed", "20",
    ];
    for (p, needle) in [
        ("floor:1", "--point \"floor:1\": expected NAME:X:Y"),
        ("floor:a:0", "expected NAME:X:Y"),
        ("floor:0:0:1", "expected NAME:X:Y"),
        ("Floor:0:0", "--point point \"Floor\""),
        ("body:0:0", "is taken"),
        ("p:nan:0", "points.p.x"),
    ] {
        let mut args = base.to_vec();
        args.extend(["--point", p]);
        fails(&args, None, 2, needle);
    }
    let mut args = base.to_vec();
    args.extend(["--point", "p:0:0", "--point", "p:1:0"]);
    fails(&args, None, 2, "twice");
    // a TOML point with the flag's name: the file is the data (exit 1)
    let toml = format!(
        "{}\n[[points]]\nname = \"p\"\nx = 0.5\n",
        VehicleParams::sedan().to_toml_string()
    );
    let car = tmp("car.toml", &toml);
    fails(
        &[
            "vehicle",
            "simulate",
            f,
            "--params",
            car.to_str().unwrap(),
            "--speed",
            "20",
            "--point",
            "p:0:0",
        ],
        None,
        1,
        "twice",
    );
}

#[test]
fn damped_modes_are_the_librarys() {
    let car = envsim::vehicle::Vehicle::full(&VehicleParams::suv()).unwrap();
    let want = car.damped_modes().unwrap();
    let json = ok(
        &["vehicle", "modes", "--preset", "suv", "--damped", "--json"],
        None,
    );
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc["damped"], true);
    let modes = doc["modes"].as_array().unwrap();
    assert_eq!(modes.len(), want.len());
    for (m, w) in modes.iter().zip(&want) {
        assert_eq!(m["label"], w.label.as_str());
        for (k, v) in [
            ("freq_hz", w.freq_hz),
            ("damped_freq_hz", w.damped_freq_hz),
            ("damping_ratio", w.damping_ratio),
            ("re", w.re),
            ("im", w.im),
        ] {
            // serde_json's parser without float_roundtrip: within an ulp or two
            let got = m[k].as_f64().unwrap();
            assert!(
                (got - v).abs() <= 1e-14 * v.abs(),
                "{k} of {}: {got} vs {v}",
                w.label
            );
        }
    }
    // the table: one row per mode, with f_d; different from the undamped one
    let table = ok(&["vehicle", "modes", "--preset", "suv", "--damped"], None);
    assert!(table.contains("f_d [Hz]"), "{table}");
    assert_eq!(table.lines().count(), 2 + want.len());
    let bounce = table.lines().find(|l| l.starts_with("bounce")).unwrap();
    let f: Vec<f64> = bounce
        .split_whitespace()
        .skip(1)
        .map(|s| s.parse().unwrap())
        .collect();
    assert!((f[0] - want[0].freq_hz).abs() < 1e-3 && (f[1] - want[0].damped_freq_hz).abs() < 1e-3);
    let undamped = ok(&["vehicle", "modes", "--preset", "suv"], None);
    assert_ne!(table, undamped);
}
