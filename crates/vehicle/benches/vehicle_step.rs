//! Cost of one RK4 step: the full car on four rigid-ring tyres (body heave,
//! pitch, roll, four unsprung masses, four belts, anti-roll bars) against
//! the quarter car of `envsim-ringmodel` (body, rim, belt), each as a
//! streaming push that returns its output row (criterion's throughput is
//! steps per second). Issue 21's target: the full car at most 6× the
//! quarter car per step.
//!
//! `cargo bench -p envsim-vehicle --bench vehicle_step` (`-- --quick` for a
//! smoke run).
use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use envsim_ringmodel::{Model, RoadSample, SimOptions, Simulator, TyreParams};
use envsim_vehicle::{Vehicle, VehicleParams, VehicleSim};

/// An in-contact road, 3 mm, with its slope, sampled every `dx` (m).
fn road(n: usize, dx: f64, lag: f64) -> Vec<RoadSample> {
    (0..n)
        .map(|i| {
            let x = (i as f64 * dx - lag).max(0.0);
            RoadSample {
                w: 3e-3 * ((x * 4.8).sin() + 0.6 * (x * 17.0).sin()),
                beta: 3e-3 * (4.8 * (x * 4.8).cos() + 0.6 * 17.0 * (x * 17.0).cos()),
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let n = 100_000;
    let speed = 20.0;
    let dt = 1e-4;
    let dx = speed * dt;
    let p = VehicleParams::sedan();
    let l = p.body.a + p.body.b;
    let front = road(n, dx, 0.0);
    let rear = road(n, dx, l);
    let wheels: Vec<[RoadSample; 4]> = (0..n)
        .map(|i| [front[i], front[i], rear[i], rear[i]])
        .collect();
    let mut g = c.benchmark_group("vehicle_rk4_step");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    let car = Vehicle::full(&p).unwrap();
    g.bench_function("full_car_4_ring_tyres", |b| {
        b.iter(|| {
            let mut sim = VehicleSim::new(car.clone(), dt).unwrap();
            let mut acc = 0.0;
            for s in &wheels {
                acc += sim.push(s).unwrap().fz[0];
            }
            black_box(acc)
        })
    });
    let quarter = Model::new(&TyreParams::quarter_car()).unwrap();
    let opts = SimOptions::new(dx, speed);
    g.bench_function("quarter_car", |b| {
        b.iter(|| {
            let mut sim = Simulator::new(quarter.clone(), &opts).unwrap();
            let mut acc = 0.0;
            for s in &front {
                acc += sim.push(*s).unwrap().fz;
            }
            black_box(acc)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
