//! The car's output columns: the pitch and roll accelerations beside the
//! heave acceleration, and the named body points (from the spec and from
//! the TOML), through the facade `envsim::car`.

use envsim::car::{CarSource, Error, VehicleSpec};
use envsim::setup::SimulationSpec;
use envsim::vehicle::{PointParams, VehicleParams};

fn spec(points: Vec<PointParams>) -> VehicleSpec {
    VehicleSpec {
        sim: SimulationSpec {
            speed: 20.0,
            ..SimulationSpec::default()
        },
        points,
        ..VehicleSpec::new(CarSource::Preset("sedan".into()))
    }
}

/// Two tracks with bumps at different places (pitch and roll move).
fn tracks() -> (Vec<f64>, Vec<f64>) {
    let bump = |x: f64, x0: f64| {
        if (x0..x0 + 0.6).contains(&x) {
            0.01 * (1.0 - (std::f64::consts::TAU * (x - x0) / 0.6).cos())
        } else {
            0.0
        }
    };
    let x: Vec<f64> = (0..1500).map(|i| i as f64 * 0.01).collect();
    (
        x.iter().map(|&x| bump(x, 4.0)).collect(),
        x.iter().map(|&x| bump(x, 5.0)).collect(),
    )
}

#[test]
fn points_are_columns_of_the_body_motion() {
    let p = VehicleParams::sedan();
    let (a, t) = (p.body.a, p.body.track_front);
    let car = spec(vec![
        PointParams::new("cg", 0.0, 0.0),
        PointParams::new("front_left", a, 0.5 * t),
    ])
    .resolve()
    .unwrap();
    let (l, r) = tracks();
    let out = car.run_tracks(0.0, 0.01, &l, &r).unwrap();
    let names = car.column_names();
    assert_eq!(out.names, names);
    let pos = |n: &str| names.iter().position(|c| c == n).unwrap();
    assert_eq!(
        names[pos("a_body")..pos("a_seat")],
        ["a_body", "theta_dd", "phi_dd"]
    );
    assert_eq!(
        names[names.len() - 4..],
        ["z_cg", "a_cg", "z_front_left", "a_front_left"]
    );
    let col = |n: &str| out.column(n).unwrap();
    // the centre of mass: the heave columns exactly
    assert_eq!(col("z_cg"), col("z_body"));
    assert_eq!(col("a_cg"), col("a_body"));
    // the front-left point: the body's motion there, from the columns
    for i in 0..col("t").len() {
        let z = col("z_body")[i] + a * col("theta")[i] + 0.5 * t * col("phi")[i];
        let acc = col("a_body")[i] + a * col("theta_dd")[i] + 0.5 * t * col("phi_dd")[i];
        assert!((col("z_front_left")[i] - z).abs() <= 1e-15, "row {i}");
        assert!((col("a_front_left")[i] - acc).abs() <= 1e-12, "row {i}");
    }
    let peak = |n: &str| col(n).iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(peak("theta_dd") > 0.1 && peak("phi_dd") > 0.1);
    // without points: the columns of CarRow::names, the same values
    let plain = spec(Vec::new()).resolve().unwrap();
    let out0 = plain.run_tracks(0.0, 0.01, &l, &r).unwrap();
    assert_eq!(out0.names, envsim::car::CarRow::names());
    for n in &out0.names {
        assert_eq!(out0.column(n), out.column(n), "{n}");
    }
}

#[test]
fn points_are_refused_by_the_field_or_the_file() {
    let e = spec(vec![PointParams::new("Driver", 0.0, 0.0)])
        .resolve()
        .unwrap_err();
    assert!(
        matches!(&e, Error::Field { field: "points", reason } if reason.contains("\"Driver\"")),
        "{e}"
    );
    assert!(e.is_usage());
    // a TOML point and the same name from the spec: twice
    let dir = std::env::temp_dir().join(format!("envsim-car-points-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("car.toml");
    let text = format!(
        "{}\n[[points]]\nname = \"floor\"\nx = -0.2\ny = 0.37\n",
        VehicleParams::sedan().to_toml_string()
    );
    std::fs::write(&file, text).unwrap();
    let toml = |points| VehicleSpec {
        car: CarSource::Toml(file.clone()),
        ..spec(points)
    };
    let car = toml(Vec::new()).resolve().unwrap();
    assert!(car.column_names().contains(&"a_floor".to_string()));
    let e = toml(vec![PointParams::new("floor", 0.0, 0.0)])
        .resolve()
        .unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn two_tracks_run_the_rear_envelopes_once_with_the_same_result() {
    // scp and rwf: the rear wheels' envelopes are the front ones', so a run
    // on two tracks feeds the front filters' output to the rear queues; the
    // same heights pushed as four paths (every filter run) give the same
    // rows bit for bit, as does a run that switches from tracks to paths.
    let (l, r) = tracks();
    for model in [
        envsim::envelope::ModelKind::Scp,
        envsim::envelope::ModelKind::Rwf,
        envsim::envelope::ModelKind::Dec,
    ] {
        let car = VehicleSpec {
            sim: SimulationSpec {
                envelope: Some(envsim::envelope::EnvelopeSpec::new(model)),
                ..spec(Vec::new()).sim
            },
            ..spec(Vec::new())
        }
        .resolve()
        .unwrap();
        let rows = |switch: Option<usize>| {
            let mut run = car.tracks_run(0.01, 0.0).unwrap();
            let mut out = Vec::new();
            for i in 0..l.len() {
                let x = i as f64 * 0.01;
                let row = match switch {
                    Some(k) if i >= k => run.push_paths(x, [l[i], r[i], l[i], r[i]]),
                    _ => run.push_tracks(x, l[i], r[i]),
                };
                out.extend(row.unwrap());
            }
            out.extend(run.finish().unwrap());
            out
        };
        let tracks_only = rows(None);
        assert_eq!(tracks_only.len(), l.len() - 270, "{model:?}");
        for switch in [0, 1, 700] {
            let other = rows(Some(switch));
            let first_diff = other.iter().zip(&tracks_only).position(|(a, b)| a != b);
            assert!(
                other.len() == tracks_only.len() && first_diff.is_none(),
                "{model:?} switch at {switch}: rows differ from {first_diff:?}"
            );
        }
        let peak = tracks_only.iter().fold(0.0f64, |m, r| m.max(r.w[2].abs()));
        assert!(peak > 0.01, "the rear wheels see the bumps: {peak}");
    }
}
