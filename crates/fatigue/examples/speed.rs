//! Time per sample of turning points + four-point rainflow + damage on a
//! random walk, one thread (the kernel the benchmark against rfcnt and
//! fatpack times), and the same through the per-sample [`Counter::push`].
//!
//! `cargo run --release -p envsim-fatigue --example speed [-- N [classes]]`;
//! under callgrind: `valgrind --tool=callgrind target/release/examples/speed 1000000`
//! counts instructions per sample.
use std::hint::black_box;
use std::time::Instant;

use envsim_fatigue::{
    Classes, Counter, Cycle, DamageModel, Knee, MeanCorrection, Options, SnCurve, signal_damage,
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

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().map_or(10_000_000, |s| s.parse().unwrap());
    let classed = args.next().is_some();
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
    let (t1, d1) = time(&|| per_sample(black_box(&x), &opts, &model));
    let (t2, d2) = time(&|| sliced(black_box(&x), &opts, &model));
    println!(
        "{n} samples, classes {classed}: Counter::push {t1:.2} ns/sample, signal_damage {t2:.2} ns/sample, damage {d1:e} {d2:e}"
    );
    assert_eq!(d1.to_bits(), d2.to_bits());
}
