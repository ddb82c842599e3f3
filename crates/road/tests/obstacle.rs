//! Discrete obstacles: exact geometry at their edges.

use envsim_road::{Error, Obstacle, ObstacleParams, obstacle};

fn road(o: Obstacle, dx: f64, lead_in: f64, lead_out: f64) -> envsim_road::Profile {
    obstacle::generate(&ObstacleParams {
        obstacle: o,
        dx,
        lead_in,
        lead_out,
    })
    .unwrap()
}

#[test]
fn step_up_and_down() {
    let r = road(Obstacle::Step { height: 0.02 }, 0.01, 0.5, 0.3);
    assert_eq!(r.z.len(), 81);
    assert!(r.z[..50].iter().all(|&z| z == 0.0));
    assert!(r.z[50..].iter().all(|&z| z == 0.02));
    // Down: the sample on the face keeps the upper value (0).
    let d = road(Obstacle::Step { height: -0.02 }, 0.01, 0.5, 0.3);
    assert!(d.z[..=50].iter().all(|&z| z == 0.0));
    assert!(d.z[51..].iter().all(|&z| z == -0.02));
    assert_eq!(r.x(50), 0.5);
}

#[test]
fn cleat_top_is_closed_pothole_floor_is_open() {
    let c = road(
        Obstacle::Cleat {
            height: 0.01,
            length: 0.05,
        },
        0.001,
        1.0,
        1.0,
    );
    assert_eq!(c.z.len(), 2051);
    for (i, &z) in c.z.iter().enumerate() {
        let want = if (1000..=1050).contains(&i) {
            0.01
        } else {
            0.0
        };
        assert_eq!(z, want, "i={i}");
    }
    let p = road(
        Obstacle::Pothole {
            depth: 0.03,
            length: 0.2,
        },
        0.01,
        1.0,
        0.5,
    );
    for (i, &z) in p.z.iter().enumerate() {
        let want = if (101..120).contains(&i) { -0.03 } else { 0.0 };
        assert_eq!(z, want, "i={i}");
    }
}

#[test]
fn cleat_off_grid_edges() {
    // Edges between samples: samples inside get the height, outside 0.
    let c = road(
        Obstacle::Cleat {
            height: 0.01,
            length: 0.0125,
        },
        0.005,
        0.1025,
        0.1,
    );
    let top: Vec<usize> = (0..c.z.len()).filter(|&i| c.z[i] > 0.0).collect();
    assert_eq!(top, vec![21, 22, 23]); // x = 0.105, 0.110, 0.115 in [0.1025, 0.115]
}

#[test]
fn ramp_is_linear_then_plateau() {
    let r = road(
        Obstacle::Ramp {
            height: 0.1,
            length: 2.0,
        },
        0.1,
        1.0,
        1.0,
    );
    assert_eq!(r.z.len(), 41);
    assert!(r.z[..=10].iter().all(|&z| z == 0.0));
    for i in 10..=30 {
        let want = 0.1 * (i as f64 - 10.0) / 20.0;
        assert!((r.z[i] - want).abs() < 1e-15, "i={i}");
    }
    assert!(r.z[30..].iter().all(|&z| z == 0.1));
}

#[test]
fn sine_is_continuous_and_exact() {
    let o = Obstacle::Sine {
        amplitude: 0.02,
        wavelength: 0.4,
        cycles: 2.0,
    };
    let r = road(o, 0.01, 1.0, 1.0);
    assert_eq!(r.z.len(), 281);
    // Flat up to and including both ends of the sine (sin 0 = sin 4 pi = 0).
    assert!(r.z[..=100].iter().all(|&z| z == 0.0));
    assert!(r.z[180..].iter().all(|&z| z == 0.0));
    // Crests a quarter wave in, troughs at three quarters, zero at the half.
    for (i, want) in [
        (110, 0.02),
        (130, -0.02),
        (150, 0.02),
        (170, -0.02),
        (120, 0.0),
    ] {
        assert!((r.z[i] - want).abs() < 1e-15, "i={i}: {}", r.z[i]);
    }
    for i in 100..=180 {
        let x = i as f64 * 0.01 - 1.0;
        let want = 0.02 * (2.0 * std::f64::consts::PI * x / 0.4).sin();
        assert!((r.z[i] - want).abs() < 1e-15, "i={i}");
    }
    // A half cycle is a bump: never below 0, peak = amplitude.
    let b = road(
        Obstacle::Sine {
            amplitude: 0.05,
            wavelength: 1.0,
            cycles: 0.5,
        },
        0.01,
        0.2,
        0.2,
    );
    assert_eq!(b.z.len(), 91);
    assert!(b.z.iter().all(|&z| z >= 0.0));
    assert!((b.z[45] - 0.05).abs() < 1e-15);
}

#[test]
fn bad_parameters() {
    let bad = [
        (Obstacle::Step { height: 0.0 }, "height"),
        (
            Obstacle::Cleat {
                height: -0.01,
                length: 0.1,
            },
            "height",
        ),
        (
            Obstacle::Cleat {
                height: 0.01,
                length: 0.0,
            },
            "length",
        ),
        (
            Obstacle::Pothole {
                depth: 0.0,
                length: 0.1,
            },
            "depth",
        ),
        (
            Obstacle::Ramp {
                height: 0.1,
                length: f64::NAN,
            },
            "length",
        ),
        (
            Obstacle::Sine {
                amplitude: 0.1,
                wavelength: 1.0,
                cycles: 0.3,
            },
            "cycles",
        ),
    ];
    for (o, name) in bad {
        match obstacle::generate(&ObstacleParams::new(o, 0.01)) {
            Err(Error::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{o:?}: {other:?}"),
        }
    }
    let mut p = ObstacleParams::new(Obstacle::Step { height: 0.1 }, 0.0);
    assert!(obstacle::generate(&p).is_err());
    p.dx = 0.01;
    p.lead_in = -1.0;
    assert!(matches!(
        obstacle::generate(&p),
        Err(Error::InvalidParameter {
            name: "lead_in",
            ..
        })
    ));
}
