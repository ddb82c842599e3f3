//! `envsim vehicle` and `road iso8608 --tracks 2`: the parameter file round
//! trip, the pipes into comfort and rainflow, a CSV road == the same tracks
//! in memory, errors naming file and line.

mod common;

use common::{data, ok, outcome as run};
use envsim::car::{CarSource, VehicleSpec};
use envsim::road::{Iso8608Params, IsoClass, tracks};
use envsim::setup::SimulationSpec;

/// A fresh path for `name` in this test's scratch directory (no file yet).
fn tmp(name: &str) -> String {
    let p = common::tmp(name, "");
    std::fs::remove_file(&p).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn params_prints_a_file_that_params_reads_back_identically() {
    for preset in ["sedan", "suv"] {
        let toml = ok(&["vehicle", "params", "--preset", preset], None);
        let path = tmp(&format!("{preset}.toml"));
        std::fs::write(&path, &toml).unwrap();
        let p = envsim::vehicle::VehicleParams::from_toml_str(&toml).unwrap();
        assert_eq!(p, envsim::vehicle::VehicleParams::preset(preset).unwrap());
        assert_eq!(
            ok(&["vehicle", "modes", "--params", &path, "--json"], None),
            ok(&["vehicle", "modes", "--preset", preset, "--json"], None)
        );
        let road = data("road.csv");
        assert_eq!(
            ok(
                &[
                    "vehicle", "simulate", &road, "--params", &path, "--speed", "20"
                ],
                None
            ),
            ok(
                &[
                    "vehicle", "simulate", &road, "--preset", preset, "--speed", "20"
                ],
                None
            )
        );
    }
    // A bad key in the file: data (exit 1), naming the file and the line.
    let path = tmp("bad.toml");
    let toml = ok(&["vehicle", "params"], None).replace("spring = 28000.0", "sprung = 28000.0");
    std::fs::write(&path, toml).unwrap();
    let (code, _, err) = run(&["vehicle", "modes", "--params", &path], None);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("bad.toml") && err.contains("line"), "{err}");
}

#[test]
fn the_outputs_pipe_into_comfort_and_rainflow() {
    let car = common::sedan_seat_on_iso_d("80");
    let comfort = ok(
        &["comfort", "-", "--column", "a_seat", "--json"],
        Some(car.as_bytes()),
    );
    let j: serde_json::Value = serde_json::from_str(&comfort).unwrap();
    let aw = j["a_w"].as_f64().unwrap();
    assert!(aw > 0.05 && aw < 10.0, "a_w {aw}");
    let crg = ok(
        &[
            "vehicle",
            "simulate",
            &data("belgian_block.crg"),
            "--preset",
            "sedan",
            "--speed",
            "10",
        ],
        None,
    );
    let rf = ok(
        &["rainflow", "-", "--column", "fz_fl"],
        Some(crg.as_bytes()),
    );
    assert!(rf.lines().count() > 10, "{rf}");
}

#[test]
fn a_csv_road_is_the_same_tracks_in_memory() {
    let p = Iso8608Params::class(IsoClass::C, 60.0, 0.02, 5);
    let (l, r) = tracks::generate_tracks(&p, 1.5).unwrap();
    let csv = ok(
        &[
            "road",
            "iso8608",
            "--class",
            "C",
            "--tracks",
            "2",
            "--track-width",
            "1.5",
            "--length",
            "60",
            "--dx",
            "0.02",
            "--seed",
            "5",
        ],
        None,
    );
    let out = ok(
        &[
            "vehicle", "simulate", "-", "--preset", "sedan", "--speed", "20",
        ],
        Some(csv.as_bytes()),
    );
    let spec = VehicleSpec {
        sim: SimulationSpec {
            speed: 20.0,
            ..SimulationSpec::default()
        },
        ..VehicleSpec::new(CarSource::Preset("sedan".into()))
    };
    let x = l.xs();
    let mem = spec.resolve().unwrap().run_xz(&x, &l.z, &r.z).unwrap();
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0].split(',').collect::<Vec<_>>(), mem.names);
    assert_eq!(lines.len() - 1, mem.columns[0].len());
    for (i, line) in lines[1..].iter().enumerate() {
        for (j, v) in line.split(',').enumerate() {
            let v: f64 = v.parse().unwrap();
            assert_eq!(v, mem.columns[j][i], "row {i} column {}", mem.names[j]);
        }
    }
}

#[test]
fn bad_roads_name_the_file_and_line() {
    let mut csv = String::from("x,z_left,z_right\n");
    for i in 0..600 {
        let z = if i == 400 {
            "nan".to_string()
        } else {
            "0.0".to_string()
        };
        csv.push_str(&format!("{},0.0,{z}\n", i as f64 * 0.01));
    }
    let path = tmp("nan.csv");
    std::fs::write(&path, &csv).unwrap();
    let out_path = tmp("out-nan.csv");
    let (code, _, err) = run(
        &[
            "vehicle", "simulate", &path, "--preset", "sedan", "--speed", "20", "-o", &out_path,
        ],
        None,
    );
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("nan.csv:402") && err.contains("z_right"),
        "{err}"
    );
    // the atomic writer leaves no partial output behind
    assert!(!std::path::Path::new(&out_path).exists());
    // --v on two tracks, dec3d on a CSV, a seat twice: usage (2) naming the flag
    for (args, flag) in [
        (vec!["--v", "0.2"], "--v"),
        (vec!["--model", "dec3d"], "--model"),
        (vec!["--integrator", "exact"], "--integrator"),
        (vec!["--track-width", "-1"], "--track-width"),
    ] {
        let mut a = vec![
            "vehicle",
            "simulate",
            data_road(),
            "--preset",
            "sedan",
            "--speed",
            "20",
        ];
        a.extend(args);
        let (code, _, err) = run(&a, None);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(flag), "{a:?}: {err}");
    }
    let (code, _, err) = run(&["vehicle", "modes", "--preset", "van"], None);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = run(
        &[
            "road",
            "iso8608",
            "--class",
            "C",
            "--length",
            "10",
            "--dx",
            "0.01",
            "--track-width",
            "1",
        ],
        None,
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--tracks 2"), "{err}");
}

fn data_road() -> &'static str {
    concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/data/road.csv")
}
