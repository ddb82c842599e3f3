//! `BlockStream` (the stream on the batch kernel) equals `Envelope::apply`
//! bit for bit whatever the block and the chunk sizes, lags the input by at
//! most its latency, and keeps the stream's errors (proptest).

use envsim_envelope::{Envelope, Error, Model};
use proptest::prelude::*;

mod common;
use common::model;

fn road() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec(-0.05f64..0.05, 2..700),
        // Steps and flats, where ties between candidates are the rule.
        prop::collection::vec(prop::sample::select(vec![0.0, 0.01, 0.02, -0.01]), 2..700),
    ]
}

fn bits(v: impl Iterator<Item = f64>) -> Vec<u64> {
    v.map(f64::to_bits).collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256)
    ))]

    #[test]
    fn block_stream_equals_apply(
        z in road(),
        model in model(),
        dx in 0.001f64..0.02,
        block in 1usize..800,
        chunks in prop::collection::vec(1usize..800, 1..6),
    ) {
        let env = Envelope::new(model, dx).unwrap();
        let whole = env.apply(&z).unwrap();
        let mut s = env.block_stream(block).unwrap();
        prop_assert_eq!(s.latency(), block + env.halo() - 1);
        let mut out = Vec::new();
        let (mut at, mut k) = (0, 0);
        while at < z.len() {
            let n = chunks[k % chunks.len()].min(z.len() - at);
            s.push_chunk(&z[at..at + n], &mut out).unwrap();
            at += n;
            k += 1;
            prop_assert_eq!(s.pushed(), at);
            // Never ahead of the input, never more than the latency behind.
            prop_assert!(out.len() <= at && at - out.len() <= s.latency());
        }
        out.extend(s.finish());
        prop_assert_eq!(bits(out.iter().map(|o| o.0)), bits(whole.w.iter().copied()), "w");
        prop_assert_eq!(bits(out.iter().map(|o| o.1)), bits(whole.beta.iter().copied()), "beta");
    }
}

#[test]
fn one_sample_and_none() {
    let env = Envelope::new(Model::Rwf { radius: 0.05 }, 0.01).unwrap();
    let mut s = env.block_stream(8).unwrap();
    assert!(s.finish().is_empty());
    let mut s = env.block_stream(8).unwrap();
    let mut out = Vec::new();
    s.push_chunk(&[0.02], &mut out).unwrap();
    assert!(out.is_empty());
    // As `Stream`: a single sample comes out as itself with slope 0.
    assert_eq!(s.finish(), vec![(0.02, 0.0)]);
    assert!(s.finish().is_empty());
    assert!(matches!(
        env.block_stream(0),
        Err(Error::InvalidParameter { name: "block", .. })
    ));
}

#[test]
fn errors_name_the_stream_wide_index_and_keep_what_came_before() {
    let env = Envelope::new(Model::Rwf { radius: 0.05 }, 0.01).unwrap();
    let z: Vec<f64> = (0..100).map(|i| (i % 9) as f64 * 1e-3).collect();
    let mut s = env.block_stream(10).unwrap();
    let mut out = Vec::new();
    s.push_chunk(&z[..40], &mut out).unwrap();
    let bad = [z[40], z[41], f64::NAN, z[42]];
    let e = s.push_chunk(&bad, &mut out).unwrap_err();
    assert!(matches!(e, Error::NonFinite { index: 42, value } if value.is_nan()));
    assert_eq!(s.pushed(), 42);
    s.push_chunk(&z[42..], &mut out).unwrap();
    out.extend(s.finish());
    let whole = env.apply(&z).unwrap();
    assert!(out.iter().map(|o| o.0).eq(whole.w.iter().copied()));
    let mut done = env.block_stream(10).unwrap();
    done.finish();
    assert!(matches!(
        done.push_chunk(&[0.0], &mut out),
        Err(Error::InvalidParameter { name: "stream", .. })
    ));
}
