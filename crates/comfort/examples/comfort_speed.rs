//! Time of `comfort` (Wk + Wf, every metric) per sample, and of its parts,
//! on 10^7 samples at 1 kHz (the signal of benches/comfort_scipy.py).
//!
//! `cargo run --release -p envsim-comfort --example comfort_speed [-- N [once]]`
//! Times are on-CPU (the best of five), so other jobs on the machine count
//! less than in wall time. (`once`: one `comfort` call and nothing else, for
//! `valgrind --tool=callgrind`: instructions per sample).

use envsim_comfort::{Comfort, Filter, Metrics, Weighting};
use std::time::Instant;

/// Time this thread has been on a CPU, s (Linux: `/proc/thread-self/schedstat`),
/// so that other jobs on a shared machine count less; wall time elsewhere.
fn on_cpu() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    Some(s.split_whitespace().next()?.parse::<f64>().ok()? * 1e-9)
}

/// The best of five runs of `f`, s (on-CPU time where the OS tells it).
fn best<T>(mut f: impl FnMut() -> T) -> (f64, T) {
    let mut out = None;
    let mut t = f64::INFINITY;
    for _ in 0..5 {
        let (s, c) = (Instant::now(), on_cpu());
        let r = f();
        let wall = s.elapsed().as_secs_f64();
        t = t.min(on_cpu().zip(c).map_or(wall, |(b, a)| b - a));
        out = Some(r);
    }
    (t, out.unwrap_or_else(|| unreachable!()))
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10_000_000);
    let fs = 1000.0;
    // A deterministic pseudo-noise plus a 4 Hz sine.
    let mut s = 1u64;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let u = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            0.5 * (2.0 * std::f64::consts::PI * 4.0 * i as f64 / fs).sin() + 0.6 * u
        })
        .collect();
    let per = |t: f64| t * 1e9 / n as f64;
    if std::env::args().nth(2).as_deref() == Some("once") {
        let mut c = Comfort::new(Weighting::Wk, fs, 1.0).unwrap();
        c.push(&x).unwrap();
        println!("a_w {:?}", c.finish().unwrap().summary.a_w);
        return;
    }
    let (t, r) = best(|| {
        let mut c = Comfort::new(Weighting::Wk, fs, 1.0).unwrap();
        c.push(&x).unwrap();
        c.finish().unwrap()
    });
    println!(
        "comfort (Wk + Wf, all metrics): {:8.2} ms  {:6.2} ns/sample",
        t * 1e3,
        per(t)
    );
    for w in [Weighting::Wk, Weighting::Wf] {
        let (t, _) = best(|| {
            let mut y = x.clone();
            Filter::new(w, fs).unwrap().apply_in_place(&mut y);
            y
        });
        let k = Filter::new(w, fs).unwrap().sections().len();
        println!(
            "filter {w} ({k} sections):        {:8.2} ms  {:6.2} ns/sample",
            t * 1e3,
            per(t)
        );
    }
    // The latency floor: the last section of Wk alone, sample after sample
    // (each state update waits for the one before: y -> a1*y -> - -> + z1 ->
    // z0 -> + next y). The pipeline runs all 16 sections' recurrences side by
    // side, so one recurrence's time per sample is its floor.
    let wk = Filter::new(Weighting::Wk, fs).unwrap();
    let c = wk.sections()[wk.sections().len() - 1];
    let (t, _) = best(|| {
        let mut z = [0.0f64; 2];
        let mut s = 0.0;
        for &u in &x {
            let y = c.b[0] * u + z[0];
            z[0] = c.b[1] * u - c.a[1] * y + z[1];
            z[1] = c.b[2] * u - c.a[2] * y;
            s += y;
        }
        std::hint::black_box(s)
    });
    println!(
        "one section's recurrence alone:  {:8.2} ms  {:6.2} ns/sample (the latency floor)",
        t * 1e3,
        per(t)
    );
    let (t, _) = best(|| {
        let mut m = Metrics::new(fs, 1.0).unwrap();
        m.push_block(&x);
        m.summary().unwrap()
    });
    println!(
        "metrics only:                   {:8.2} ms  {:6.2} ns/sample",
        t * 1e3,
        per(t)
    );
    println!(
        "a_w {:?} vdv {:?} mtvv {:?} msdv {:?}",
        r.summary.a_w, r.summary.vdv, r.summary.mtvv_linear, r.msdv
    );
}
