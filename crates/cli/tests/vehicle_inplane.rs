//! `envsim vehicle simulate|modes --in-plane`: the columns, the CSV equal to
//! the library's run, the in-plane options refused or used, a NaN road named
//! by file and line.

mod common;

use common::{data, ok, outcome as run};
use envsim::car::{CarSource, VehicleSpec};
use envsim::setup::{InPlaneSpec, SimulationSpec};

/// `envsim vehicle simulate ROAD --preset sedan --speed 20` and `extra`.
fn sedan<'a>(road: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "vehicle", "simulate", road, "--preset", "sedan", "--speed", "20",
    ];
    a.extend_from_slice(extra);
    a
}

#[test]
fn the_csv_is_the_library_run_with_the_in_plane_columns() {
    let road = data("road.csv");
    let out = ok(&sedan(&road, &["--in-plane", "--slip-model", "mf"]), None);
    let lines: Vec<&str> = out.lines().collect();
    let head: Vec<&str> = lines[0].split(',').collect();
    for w in ["fl", "fr", "rl", "rr"] {
        for c in ["fx", "slip", "omega"] {
            assert!(
                head.contains(&format!("{c}_{w}").as_str()),
                "{c}_{w}: {head:?}"
            );
        }
    }
    // the same run through the library, column for column
    let spec = VehicleSpec {
        sim: SimulationSpec {
            speed: 20.0,
            in_plane: Some(InPlaneSpec {
                slip_model: Some(envsim::ringmodel::SlipModel::Mf),
                ..InPlaneSpec::default()
            }),
            ..SimulationSpec::default()
        },
        ..VehicleSpec::new(CarSource::Preset("sedan".into()))
    };
    let car = spec.resolve().unwrap();
    let text = std::fs::read_to_string(&road).unwrap();
    let mut rows = text.lines().filter(|l| !l.starts_with('#'));
    let (mut x, mut z) = (Vec::new(), Vec::new());
    let zi = rows
        .next()
        .unwrap()
        .split(',')
        .position(|c| c == "z")
        .unwrap();
    for l in rows {
        let v: Vec<f64> = l.split(',').map(|s| s.parse().unwrap()).collect();
        x.push(v[0]);
        z.push(v[zi]);
    }
    let mem = car.run_xz(&x, &z, &z).unwrap();
    assert_eq!(mem.names, head);
    assert_eq!(lines.len() - 1, mem.columns[0].len());
    let mut peak = 0.0f64;
    let fx = head.iter().position(|c| *c == "fx_fl").unwrap();
    for (i, line) in lines[1..].iter().enumerate() {
        for (j, v) in line.split(',').enumerate() {
            let v: f64 = v.parse().unwrap();
            assert_eq!(v, mem.columns[j][i], "row {i} column {}", mem.names[j]);
        }
        peak = peak.max(mem.columns[fx][i].abs());
    }
    assert!(peak > 1.0, "the road loads the tyres fore-aft: {peak}");
}

#[test]
fn quarter_car_is_refused_and_a_nan_road_names_file_and_line() {
    let road = data("road.csv");
    let (code, _, err) = run(&sedan(&road, &["--in-plane", "--quarter-car"]), None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--quarter-car"), "{err}");
    let (code, _, err) = run(&sedan(&road, &["--slip-model", "mf"]), None);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--in-plane"), "{err}");
    let mut csv = String::from("x,z_left,z_right\n");
    for i in 0..600 {
        let z = if i == 400 { "nan" } else { "0.0" };
        csv.push_str(&format!("{},0.0,{z}\n", i as f64 * 0.01));
    }
    let path = common::tmp("nan-inplane.csv", &csv);
    let path = path.to_str().unwrap();
    let (code, _, err) = run(&sedan(path, &["--in-plane"]), None);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("nan-inplane.csv:402") && err.contains("z_right"),
        "{err}"
    );
}

#[test]
fn modes_list_the_belt_in_plane_modes() {
    let out = ok(
        &[
            "vehicle",
            "modes",
            "--preset",
            "sedan",
            "--in-plane",
            "--speed",
            "20",
            "--json",
        ],
        None,
    );
    let doc: serde_json::Value = serde_json::from_str(&out).unwrap();
    let labels: Vec<&str> = doc["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["label"].as_str().unwrap())
        .collect();
    for l in [
        "bounce",
        "tyre belt fore-aft front",
        "tyre belt wind-up rear",
        "tyre rim spin front",
    ] {
        assert!(labels.contains(&l), "{l}: {labels:?}");
    }
    assert_eq!(doc["in_plane"], true);
    let vertical = ok(
        &[
            "vehicle", "modes", "--preset", "sedan", "--damped", "--json",
        ],
        None,
    );
    let v: serde_json::Value = serde_json::from_str(&vertical).unwrap();
    assert_eq!(labels.len(), v["modes"].as_array().unwrap().len() + 12);
}
