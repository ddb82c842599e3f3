//! The streaming pipeline (raw road -> envelope stream -> tyre model) against
//! the batch composition (envelope `apply`, then `ringmodel::simulate`).

use envsim::envelope::{CamParams, Envelope, Model as EnvModel, R0};
use envsim::pipeline::{Error, RoadSimulation, simulate_road};
use envsim::ringmodel::{Integrator, RoadSample, SimOptions, TyreParams, simulate};

fn rough(n: usize, dx: f64) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let x = i as f64 * dx;
            0.004 * (x * 3.1).sin()
                + 0.002 * (x * 17.0).sin()
                + if (1.0..1.03).contains(&x) { 0.01 } else { 0.0 }
        })
        .collect()
}

#[test]
fn streaming_equals_batch_for_every_envelope() {
    let dx = 0.002;
    let z = rough(2500, dx);
    for env_model in [
        EnvModel::Scp,
        EnvModel::Rwf { radius: R0 },
        EnvModel::Dec(CamParams::tno(4000.0)),
    ] {
        let env = Envelope::new(env_model.clone(), dx).unwrap();
        let filtered = env.apply(&z).unwrap();
        let road: Vec<RoadSample> = filtered
            .w
            .iter()
            .zip(&filtered.beta)
            .map(|(&w, &beta)| RoadSample { w, beta })
            .collect();
        for params in [TyreParams::tno_205_60_r15(), TyreParams::quarter_car()] {
            for integ in [Integrator::Rk4, Integrator::Implicit] {
                let opts = SimOptions::new(dx, 15.0).with_integrator(integ);
                let batch = simulate(&params, &road, &opts).unwrap();
                let streamed = simulate_road(&z, &env, &params, &opts, true).unwrap();
                assert_eq!(
                    batch,
                    streamed,
                    "{} {} {integ}",
                    env_model.name(),
                    params.name
                );

                // rows come out exactly the envelope's latency behind
                let mut run = RoadSimulation::new(&env, &params, &opts).unwrap();
                let mut got = 0usize;
                for (i, &zi) in z.iter().enumerate() {
                    if run.push(i as f64 * dx, zi).unwrap().is_some() {
                        got += 1;
                    }
                    assert_eq!(got, (i + 1).saturating_sub(env.latency()));
                }
                got += run.finish().unwrap().len();
                assert_eq!(got, z.len());
            }
        }
    }
}

#[test]
fn no_slope_is_the_linear_case_and_exact_agrees() {
    let dx = 0.002;
    let z = rough(2000, dx);
    let env = Envelope::new(EnvModel::Rwf { radius: R0 }, dx).unwrap();
    let p = TyreParams::tno_205_60_r15();
    let opts = SimOptions::new(dx, 15.0);
    // with the slope the exact integrator refuses
    let e =
        simulate_road(&z, &env, &p, &opts.with_integrator(Integrator::Exact), true).unwrap_err();
    assert!(matches!(e, Error::Ring(_)), "{e}");
    let exact = simulate_road(
        &z,
        &env,
        &p,
        &opts.with_integrator(Integrator::Exact),
        false,
    )
    .unwrap();
    let rk4 = simulate_road(&z, &env, &p, &opts.with_dt(Some(dx / 15.0 / 4.0)), false).unwrap();
    let (a, b) = (exact.column("fz").unwrap(), rk4.column("fz").unwrap());
    let scale = a.iter().map(|f| (f - 4000.0).abs()).fold(0.0, f64::max);
    let diff = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(diff < 1e-4 * scale, "{diff} of {scale}");
    // rows report the envelope's beta even when the model ignores it
    let beta = exact.column("beta").unwrap();
    assert!(beta.iter().any(|&b| b != 0.0));
}

#[test]
fn mismatched_dx_and_short_roads_are_errors() {
    let env = Envelope::new(EnvModel::Scp, 0.001).unwrap();
    let p = TyreParams::default();
    let e = RoadSimulation::new(&env, &p, &SimOptions::new(0.002, 10.0)).unwrap_err();
    assert!(matches!(e, Error::DxMismatch { .. }));
    let e = simulate_road(&[0.0], &env, &p, &SimOptions::new(0.001, 10.0), true).unwrap_err();
    assert!(matches!(e, Error::TooShort { len: 1 }));
}
