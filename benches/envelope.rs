//! Brute force vs the fast (upper-envelope) dilation, RWF and DEC, at windows
//! of 50, 300, 1000 and 3000 taps per side (dx chosen to give the window).
//!
//! `cargo bench --bench envelope` (add `-- --quick` for a smoke run).
use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use envsim::envelope::{CamParams, Envelope, Model, R0, brute};

/// A deterministic rough road: a sum of sines plus a hash-like jitter (m).
fn road(n: usize, dx: f64) -> Vec<f64> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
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
}

fn bench(c: &mut Criterion) {
    let n = 20_000;
    let cam = CamParams::tno(4000.0);
    for taps in [50usize, 300, 1000, 3000] {
        for (name, model, extent) in [
            ("rwf", Model::Rwf { radius: R0 }, R0),
            ("dec", Model::Dec(cam), cam.a_e),
        ] {
            // dx so that the half width is `taps` samples.
            let dx = extent / (taps as f64 + 0.5);
            let z = road(n, dx);
            let env = Envelope::new(model.clone(), dx).unwrap();
            assert_eq!(env.half_width(), taps);
            let mut g = c.benchmark_group(format!("{name}_taps"));
            g.throughput(Throughput::Elements(n as u64));
            g.sample_size(10);
            g.bench_with_input(BenchmarkId::new("fast", taps), &z, |b, z| {
                b.iter(|| env.apply(black_box(z)).unwrap())
            });
            g.bench_with_input(BenchmarkId::new("brute", taps), &z, |b, z| {
                b.iter(|| brute::apply_brute(&model, dx, black_box(z)).unwrap())
            });
            g.finish();
        }
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
