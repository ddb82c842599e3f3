//! Rough timing of the filters (ns per sample, best of 3), against the copy of
//! the bytes SCP reads and writes, for development:
//! `cargo run --release -p envsim-envelope --example timing -- [N] [DX] [FILE]`.
//! With FILE (raw little-endian f64, as numpy's `z.tofile(FILE)` writes) the
//! profile is read from it, so that the Python call can be timed on the same
//! array (`benches/scipy_cmp/envelope.py`); each line also gives the sum of
//! `w` (`{:?}`) to show that both computed the same numbers. `TIMING_MODELS`
//! (e.g. `rwf,dec`) runs only those models, once each (for callgrind:
//! `TIMING_MODELS=rwf valgrind --tool=callgrind target/release/examples/timing 100000`);
//! `TIMING_WINDOWS=50,3000` times RWF and DEC at those taps per side. The
//! `-into` lines run `apply_into` on two buffers the caller owns and has
//! touched before, against `copy-into` (the same copy into them): the work
//! without the first-touch page faults of new arrays (`faults`: those of the best run).
//! Each model has two lines: `apply(&z)`, and `<model>+copy`, a copy of `z`
//! then `apply_vec` on it, which is what the Python call does.
use std::time::Instant;

use envsim_envelope::{CamParams, Envelope, Model, R0};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args
        .get(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let dx: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.001);
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    let from_file = args.get(3).map(|path| {
        let bytes = std::fs::read(path).expect("the profile file");
        bytes
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect::<Vec<f64>>()
    });
    let n = from_file.as_ref().map_or(n, Vec::len);
    let z: Vec<f64> = from_file.unwrap_or_else(|| {
        (0..n)
            .map(|i| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                let x = i as f64 * dx;
                let jitter = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                0.01 * (x * 2.1).sin() + 0.004 * (x * 13.7).sin() + 0.001 * jitter
            })
            .collect()
    });
    // What SCP cannot go below: new output arrays (as `apply` makes them)
    // filled from the profile, the bytes it reads and writes.
    let (mut best, mut faults) = (f64::INFINITY, 0);
    for _ in 0..3 {
        let (f0, t) = (minor_faults(), Instant::now());
        let (w, beta) = (z.to_vec(), z.to_vec());
        std::hint::black_box((&w, &beta));
        let (dt, df) = (t.elapsed().as_secs_f64(), minor_faults() - f0);
        (best, faults) = if dt < best { (dt, df) } else { (best, faults) };
    }
    let copy = best / n as f64 * 1e9;
    println!("copy (2 new arrays from z) {copy:8.1} ns/sample faults {faults}");
    // The same copy into two arrays the caller owns and has touched before
    // (no page is faulted in while timed): what `apply_into` on reused
    // buffers cannot go below.
    let (mut w0, mut b0) = (z.to_vec(), z.to_vec());
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let t = Instant::now();
        w0.copy_from_slice(&z);
        b0.copy_from_slice(&z);
        std::hint::black_box((&w0, &b0));
        best = best.min(t.elapsed().as_secs_f64());
    }
    let copy_into = best / n as f64 * 1e9;
    println!("copy-into (2 touched arrays from z) {copy_into:8.1} ns/sample");
    let mut models = vec![
        Model::Scp,
        Model::Rwf { radius: R0 },
        Model::Dec(CamParams::tno(4000.0)),
    ];
    // `TIMING_WINDOWS=50,3000`: RWF and DEC with those taps per side
    // instead (radius / a_e = (taps + 0.5) dx, the window flatness of
    // `benches/scipy_cmp/envelope.py`).
    if let Ok(list) = std::env::var("TIMING_WINDOWS") {
        models.clear();
        for taps in list.split(',').filter_map(|t| t.parse::<f64>().ok()) {
            let extent = (taps + 0.5) * dx;
            models.push(Model::Rwf { radius: extent });
            models.push(Model::Dec(CamParams {
                a_e: extent,
                ..CamParams::tno(4000.0)
            }));
        }
    }
    for model in models {
        let only = std::env::var("TIMING_MODELS").ok();
        if only
            .as_deref()
            .is_some_and(|o| !o.split(',').any(|m| m == model.name()))
        {
            continue;
        }
        let env = Envelope::new(model.clone(), dx).unwrap();
        let (mut best, mut sum, mut faults) = (f64::INFINITY, 0.0, 0);
        for _ in 0..if only.is_some() { 1 } else { 3 } {
            let (f0, t) = (minor_faults(), Instant::now());
            let out = env.apply(&z).unwrap();
            std::hint::black_box(&out);
            let (dt, df) = (t.elapsed().as_secs_f64(), minor_faults() - f0);
            (best, faults) = if dt < best { (dt, df) } else { (best, faults) };
            sum = out.w.iter().sum::<f64>();
        }
        let ns = best / n as f64 * 1e9;
        println!(
            "{:4} W={:5} {:8.1} ns/sample ({:.1}x the copy) faults {faults} sum(w) {sum:?}",
            model.name(),
            env.half_width(),
            ns,
            ns / copy
        );
        // `apply_into` on the caller's buffers, touched before (the same
        // ones each time): the filter without the page faults of new arrays.
        let mut best = f64::INFINITY;
        for _ in 0..if only.is_some() { 1 } else { 3 } {
            let (f0, t) = (minor_faults(), Instant::now());
            env.apply_into(&z, &mut w0, &mut b0).unwrap();
            std::hint::black_box((&w0, &b0));
            let (dt, df) = (t.elapsed().as_secs_f64(), minor_faults() - f0);
            (best, faults) = if dt < best { (dt, df) } else { (best, faults) };
            sum = w0.iter().sum::<f64>();
        }
        let ns = best / n as f64 * 1e9;
        println!(
            "{}-into W={:5} {:8.1} ns/sample ({:.1}x the copy-into) faults {faults} sum(w) {sum:?}",
            model.name(),
            env.half_width(),
            ns,
            ns / copy_into
        );
        // What the Python call does: one copy of the caller's array (the
        // boundary rule), then `apply_vec` on it (SCP keeps it as `w`).
        let mut best = f64::INFINITY;
        for _ in 0..if only.is_some() { 1 } else { 3 } {
            let t = Instant::now();
            let out = env.apply_vec(z.to_vec()).unwrap();
            std::hint::black_box(&out);
            best = best.min(t.elapsed().as_secs_f64());
            sum = out.w.iter().sum::<f64>();
        }
        let ns = best / n as f64 * 1e9;
        println!(
            "{}+copy W={:5} {:8.1} ns/sample ({:.1}x the copy) sum(w) {sum:?}",
            model.name(),
            env.half_width(),
            ns,
            ns / copy
        );
    }
}

/// Minor page faults of this process so far (`/proc/self/stat`, field 10;
/// 0 where there is no such file).
fn minor_faults() -> u64 {
    std::fs::read_to_string("/proc/self/stat")
        .ok()
        .and_then(|s| {
            // Fields after the command name (which may hold spaces).
            let rest = s.rsplit_once(')')?.1;
            rest.split_whitespace().nth(7)?.parse().ok()
        })
        .unwrap_or(0)
}
