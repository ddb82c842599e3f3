//! Welch PSD (slice and streaming), CSD and ISO 8608 synthesis/classification.
//!
//! `cargo bench --bench spectral` (add `-- --quick` for a smoke run).
use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use envsim::road::{Iso8608Params, IsoClass, classify, iso8608};
use envsim::spectral::{Welch, WelchConfig};

/// Deterministic white-ish noise (xorshift), no RNG dependency.
fn noise(n: usize) -> Vec<f64> {
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let n = 1_000_000;
    let x = noise(n);
    let y: Vec<f64> = x
        .windows(2)
        .map(|w| w[0] + 0.5 * w[1])
        .chain([0.0])
        .collect();
    let mut g = c.benchmark_group("welch_1e6");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    for nperseg in [256usize, 4096] {
        let w = Welch::new(
            1.0,
            &WelchConfig {
                nperseg,
                ..Default::default()
            },
        )
        .unwrap();
        g.bench_with_input(BenchmarkId::new("psd", nperseg), &nperseg, |b, _| {
            b.iter(|| black_box(w.psd(black_box(&x)).unwrap()))
        });
        g.bench_with_input(BenchmarkId::new("stream", nperseg), &nperseg, |b, _| {
            b.iter(|| {
                let mut s = w.stream();
                s.extend(black_box(&x)).unwrap();
                black_box(s.finish().unwrap())
            })
        });
        g.bench_with_input(BenchmarkId::new("csd", nperseg), &nperseg, |b, _| {
            b.iter(|| black_box(w.csd(black_box(&x), black_box(&y)).unwrap()))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("iso8608");
    g.sample_size(10);
    for (length, dx) in [(1000.0, 0.05), (1000.0, 0.005)] {
        let p = Iso8608Params::class(IsoClass::D, length, dx, 1);
        let samples = (length / dx) as u64 + 1;
        g.throughput(Throughput::Elements(samples));
        g.bench_with_input(BenchmarkId::new("generate", samples), &p, |b, p| {
            b.iter(|| black_box(iso8608::generate(black_box(p)).unwrap()))
        });
        let road = iso8608::generate(&p).unwrap();
        g.bench_with_input(BenchmarkId::new("classify", samples), &road, |b, r| {
            b.iter(|| black_box(classify(black_box(&r.z), r.dx).unwrap()))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
