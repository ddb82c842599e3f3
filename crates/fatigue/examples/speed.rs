//! Time per sample of turning points + four-point rainflow + damage on a
//! random walk, one thread (the kernel the benchmark against rfcnt and
//! fatpack times), the same through the per-sample [`Counter::push`], and a
//! pass that only reads the samples (the lower bound of any count).
//!
//! `cargo run --release -p envsim-fatigue --example speed [-- N [c|par]]`
//! (`c`: 100 classes; `profile`: only `signal_damage` on 100 classes, 20 times; `par`: `rainflow` against `rainflow_par`);
//! under callgrind: `valgrind --tool=callgrind target/release/examples/speed 1000000`
//! counts instructions per sample.
use std::hint::black_box;
use std::time::Instant;

use envsim_fatigue::{
    Classes, Counter, Cycle, DamageModel, Knee, MeanCorrection, Options, SnCurve, rainflow,
    rainflow_par, signal_damage,
};

/// A random walk of uniform steps (xorshift; no RNG dependency).
fn walk(n: usize) -> Vec<f64> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut x = 0.0;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            x += (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            x
        })
        .collect()
}

#[inline(never)]
fn per_sample(x: &[f64], opts: &Options, model: &DamageModel) -> f64 {
    let mut c = Counter::new(opts).unwrap();
    let mut d = 0.0;
    let mut each = |cy: Cycle| model.add(&mut d, &cy).unwrap();
    for &v in x {
        c.push(v, &mut each).unwrap();
    }
    c.finish(&mut each);
    d
}

#[inline(never)]
fn sliced(x: &[f64], opts: &Options, model: &DamageModel) -> f64 {
    signal_damage(x, opts, Some(model), None).unwrap().damage
}

/// The lower bound: one pass that only reads the samples (a sum in eight
/// independent lanes, so that neither the adds' latency nor a branch limits
/// it: what streaming the signal through the core costs).
#[inline(never)]
fn read_only(x: &[f64]) -> f64 {
    let mut acc = [0.0f64; 8];
    let mut it = x.chunks_exact(8);
    for c in &mut it {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += v;
        }
    }
    acc.iter().sum::<f64>() + it.remainder().iter().sum::<f64>()
}

/// `rainflow` against `rainflow_par` (on rayon's threads: set
/// `RAYON_NUM_THREADS`), on the walk and on its integer rounding (ties
/// everywhere): best of five wall times, and whether they agree bit for bit.
fn par(n: usize) {
    let best = |f: &dyn Fn() -> usize| {
        (0..5)
            .map(|_| {
                let t = Instant::now();
                black_box(f());
                t.elapsed().as_secs_f64() * 1e9 / n as f64
            })
            .fold(f64::INFINITY, f64::min)
    };
    let ints: Vec<f64> = walk(n).iter().map(|v| (4.0 * v).round()).collect();
    let o = Options::default();
    for (name, x) in [("floats", walk(n)), ("integers", ints)] {
        let one = best(&|| rainflow(&x, &o).unwrap().len());
        let par = best(&|| rainflow_par(&x, &o, 0).unwrap().len());
        let same = rainflow(&x, &o).unwrap() == rainflow_par(&x, &o, 0).unwrap();
        println!(
            "{name}: rainflow {one:.1} ns/sample, rainflow_par {par:.1} ns/sample on {} threads, equal: {same}",
            rayon::current_num_threads()
        );
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(10_000_000, |s| s.parse().unwrap());
    let mode = args.next();
    if mode.as_deref() == Some("par") {
        return par(n);
    }
    let classed = mode.is_some();
    let x = walk(n);
    let (lo, hi) = x
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    let w = (hi - lo) / 98.0;
    let opts = Options {
        classes: classed.then(|| Classes::new(100, w, lo - w).unwrap()),
        ..Default::default()
    };
    let model = DamageModel {
        curve: SnCurve::new(5.0, 10.0 * w, 1e6, Knee::Elementary).unwrap(),
        mean_correction: MeanCorrection::None,
    };
    let time = |f: &dyn Fn() -> f64| {
        let t = Instant::now();
        let d = black_box(f());
        (t.elapsed().as_secs_f64() / n as f64 * 1e9, d)
    };
    if mode.as_deref() == Some("profile") {
        // Only the sliced pass, 20 times (for a profiler).
        let (t, _) = time(&|| (0..20).map(|_| sliced(black_box(&x), &opts, &model)).sum());
        return println!("signal_damage {:.2} ns/sample", t / 20.0);
    }
    let (t1, d1) = time(&|| per_sample(black_box(&x), &opts, &model));
    let (t2, d2) = time(&|| sliced(black_box(&x), &opts, &model));
    let (t0, _) = time(&|| read_only(black_box(&x)));
    println!(
        "{n} samples, classes {classed}: Counter::push {t1:.2} ns/sample, signal_damage {t2:.2} ns/sample, damage {d1:e} {d2:e}; reading the samples only {t0:.2} ns/sample: signal_damage costs {:.1}x that",
        t2 / t0
    );
    assert_eq!(d1.to_bits(), d2.to_bits());
}
