//! Rigid-ring model: time per integration step for each integrator and preset
//! (criterion reports the throughput in steps per second; ns per step is its
//! inverse), plus the streaming raw-road pipeline (DEC envelope + model).
//!
//! `cargo bench --bench ring` (add `-- --quick` for a smoke run).
use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use envsim::envelope::{CamParams, Envelope, Model as EnvModel};
use envsim::pipeline::RoadSimulation;
use envsim::ringmodel::{Integrator, Model, RoadSample, SimOptions, Simulator, TyreParams};

/// A smooth in-contact road: two sines, 0.2 mm (m).
fn road(n: usize, dx: f64) -> Vec<RoadSample> {
    (0..n)
        .map(|i| {
            let x = i as f64 * dx;
            RoadSample {
                w: 2e-4 * ((x * 8.0).sin() + 0.5 * (x * 45.0).sin()),
                beta: 0.0,
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let n = 100_000;
    let dx = 0.001;
    let speed = 20.0; // dt = 50 µs
    let r = road(n, dx);
    let mut g = c.benchmark_group("ring_step");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    for preset in ["tno-205-60-r15", "quarter-car", "seed"] {
        let params = TyreParams::preset(preset).unwrap();
        for integ in Integrator::ALL {
            let opts = SimOptions::new(dx, speed).with_integrator(integ);
            let model = Model::new(&params).unwrap();
            g.bench_with_input(BenchmarkId::new(integ.name(), preset), &r, |b, r| {
                b.iter(|| {
                    let mut sim = Simulator::new(model.clone(), &opts).unwrap();
                    let mut acc = 0.0;
                    for s in r {
                        acc += sim.push(*s).unwrap().fz;
                    }
                    black_box(acc)
                })
            });
        }
    }
    g.finish();

    // raw road -> DEC envelope stream -> model (implicit), per road sample
    let z: Vec<f64> = r.iter().map(|s| s.w).collect();
    let env = Envelope::new(EnvModel::Dec(CamParams::tno(4000.0)), dx).unwrap();
    let params = TyreParams::tno_205_60_r15();
    let mut g = c.benchmark_group("ring_pipeline");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    for integ in [Integrator::Rk4, Integrator::Implicit] {
        let opts = SimOptions::new(dx, speed).with_integrator(integ);
        g.bench_with_input(BenchmarkId::new("dec", integ.name()), &z, |b, z| {
            b.iter(|| {
                let mut run = RoadSimulation::new(&env, &params, &opts).unwrap();
                let mut acc = 0.0;
                for (i, &zi) in z.iter().enumerate() {
                    if let Some(row) = run.push(i as f64 * dx, zi).unwrap() {
                        acc += row.fz;
                    }
                }
                for row in run.finish().unwrap() {
                    acc += row.fz;
                }
                black_box(acc)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
