//! Fast == brute force, bit for bit, and streaming == batch (proptest).

use envsim_envelope::{CamParams, Envelope, Filtered, Model, brute};
use proptest::prelude::*;

fn bits(f: &Filtered) -> (Vec<u64>, Vec<u64>) {
    (
        f.w.iter().map(|v| v.to_bits()).collect(),
        f.beta.iter().map(|v| v.to_bits()).collect(),
    )
}

fn streamed(env: &Envelope, z: &[f64]) -> Filtered {
    let mut s = env.stream();
    let mut out = Vec::new();
    for (i, &zi) in z.iter().enumerate() {
        let r = s.push(zi).unwrap();
        if i < env.latency() {
            assert!(r.is_none(), "output before the latency");
        } else {
            assert!(r.is_some(), "no output after the latency");
        }
        out.extend(r);
    }
    let rest = s.finish();
    assert!(rest.len() <= env.latency() + 1);
    out.extend(rest);
    let (w, beta) = out.into_iter().unzip();
    Filtered { w, beta }
}

/// Roads with steps, spikes, ramps and noise, on a coarse grid of levels so
/// that ties happen, plus plain random values.
fn road() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec(-0.05f64..0.05, 2..400),
        prop::collection::vec((-4i32..4).prop_map(|v| v as f64 * 0.01), 2..400),
        // Large offsets with tiny relief: rounding of the sums decides.
        (prop::collection::vec(-1e-6f64..1e-6, 2..300), 1e2f64..1e5)
            .prop_map(|(v, c)| v.into_iter().map(|e| c + e).collect()),
        (2usize..400, -0.2f64..0.2, 0.0f64..0.01).prop_map(|(n, slope, noise)| {
            (0..n)
                .map(|i| slope * i as f64 * 1e-3 + noise * (((i * 7919) % 13) as f64 - 6.0))
                .collect()
        }),
    ]
}

fn check(model: Model, dx: f64, z: &[f64]) -> Result<(), TestCaseError> {
    let env = Envelope::new(model.clone(), dx).unwrap();
    let fast = env.apply(z).unwrap();
    let slow = brute::apply_brute(&model, dx, z).unwrap();
    prop_assert_eq!(
        bits(&fast),
        bits(&slow),
        "fast != brute for {:?} dx {}",
        model,
        dx
    );
    let st = streamed(&env, z);
    prop_assert_eq!(
        bits(&fast),
        bits(&st),
        "stream != apply for {:?} dx {}",
        model,
        dx
    );
    Ok(())
}

/// 256 cases by default; `PROPTEST_CASES=N` for a longer soak.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn rwf_fast_equals_brute(z in road(), radius in 0.0005f64..0.4, dx in 0.0005f64..0.02) {
        check(Model::Rwf { radius }, dx, &z)?;
    }

    #[test]
    fn dec_fast_equals_brute(
        z in road(),
        a_e in 0.001f64..0.5,
        b_e in 0.001f64..0.4,
        c_e in prop_oneof![Just(1.0f64), 1.0f64..6.0],
        l_s in prop_oneof![Just(0.0f64), 0.0f64..0.3],
        dx in 0.0005f64..0.02,
    ) {
        check(Model::Dec(CamParams { a_e, b_e, c_e, l_s }), dx, &z)?;
    }

    #[test]
    fn scp_stream_equals_apply(z in road(), dx in 0.0005f64..0.02) {
        check(Model::Scp, dx, &z)?;
    }
}
