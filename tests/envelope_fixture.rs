//! The envelope filters through the facade on the bundled road
//! (examples/data/road.csv): fast == brute force bit for bit, streaming ==
//! batch, and the physical expectations on the cleat.

use envsim::envelope::{CamParams, Envelope, Model, R0, brute};

fn road() -> (f64, Vec<f64>) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/data/road.csv");
    let text = std::fs::read_to_string(path).unwrap();
    let rows: Vec<(f64, f64)> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('x'))
        .map(|l| {
            let (x, z) = l.split_once(',').unwrap();
            (x.parse().unwrap(), z.parse().unwrap())
        })
        .collect();
    let dx = rows[1].0 - rows[0].0;
    (dx, rows.into_iter().map(|r| r.1).collect())
}

fn models() -> Vec<Model> {
    vec![
        Model::Scp,
        Model::Rwf { radius: R0 },
        Model::Rwf { radius: 0.05 },
        Model::Dec(CamParams::tno(4000.0)),
        Model::Dec(CamParams::tno(1500.0)),
        Model::Dec(CamParams::paper()),
        Model::Dec(CamParams {
            c_e: 1.0,
            ..CamParams::tno(4000.0)
        }),
    ]
}

#[test]
fn fast_equals_brute_force_on_the_bundled_road() {
    let (dx, z) = road();
    assert!(z.len() > 3000);
    for m in models() {
        let fast = Envelope::new(m.clone(), dx).unwrap().apply(&z).unwrap();
        let slow = brute::apply_brute(&m, dx, &z).unwrap();
        assert_eq!(fast, slow, "{m:?}");
    }
}

#[test]
fn streaming_in_any_chunking_equals_apply() {
    let (dx, z) = road();
    for m in models() {
        let env = Envelope::new(m.clone(), dx).unwrap();
        let batch = env.apply(&z).unwrap();
        let mut s = env.stream();
        let mut out = Vec::with_capacity(z.len());
        for chunk in z.chunks(97) {
            for &v in chunk {
                out.extend(s.push(v).unwrap());
            }
        }
        out.extend(s.finish());
        let (w, beta): (Vec<f64>, Vec<f64>) = out.into_iter().unzip();
        assert_eq!(w, batch.w, "{m:?}");
        assert_eq!(beta, batch.beta, "{m:?}");
    }
}

#[test]
fn the_cleat_is_bridged_and_rounded() {
    let (dx, z) = road();
    // The 10 mm x 50 mm cleat at x = 12 m.
    let i0 = (12.0 / dx).round() as usize;
    let cleat_top = z[i0..i0 + 10].iter().cloned().fold(f64::MIN, f64::max);
    let scp = Envelope::new(Model::Scp, dx).unwrap().apply(&z).unwrap();
    let rwf = Envelope::new(Model::Rwf { radius: R0 }, dx)
        .unwrap()
        .apply(&z)
        .unwrap();
    let dec = Envelope::new(Model::Dec(CamParams::tno(4000.0)), dx)
        .unwrap()
        .apply(&z)
        .unwrap();
    let win = i0 - 60..i0 + 70;
    let peak = |v: &[f64]| v[win.clone()].iter().cloned().fold(f64::MIN, f64::max);
    let steep = |v: &[f64]| v[win.clone()].iter().map(|b| b.abs()).fold(0.0, f64::max);
    // The rigid wheel rides over the top of the cleat; the cam averages two
    // contact points and stays lower; SCP has the sharpest slope.
    assert!((peak(&rwf.w) - cleat_top).abs() < 1e-12);
    assert!(peak(&dec.w) < peak(&rwf.w));
    assert!(steep(&scp.beta) > steep(&rwf.beta));
    assert!(steep(&rwf.beta) > 0.0 && steep(&dec.beta) > 0.0);
}
