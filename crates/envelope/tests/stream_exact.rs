//! The streaming and the whole-array 2-D envelope give the same bits, for
//! every model (SCP, RWF, DEC with and without the tandem cam shift), in `w`
//! and in `beta`: `Stream::push` one sample at a time, `Stream::push_chunk`
//! in chunks of any size, `Envelope::apply`, `apply_par_blocks` with any
//! block and `apply_span` over any window with its halo. On an ISO 8608
//! class D road and on a cleat (the roads of the command-line comparison), and
//! on random roads (proptest).

use envsim_envelope::{CamParams, Envelope, Filtered, Model};
use envsim_road::{Iso8608Params, IsoClass, Obstacle, ObstacleParams, iso8608, obstacle};
use proptest::prelude::*;

mod common;
use common::model;

fn bits(w: &[f64], beta: &[f64]) -> Vec<(u64, u64)> {
    w.iter()
        .zip(beta)
        .map(|(a, b)| (a.to_bits(), b.to_bits()))
        .collect()
}

fn models() -> Vec<Model> {
    let mut short = CamParams::tno(4000.0);
    short.l_s = 0.0; // DEC without the cam shift: the central slope
    vec![
        Model::Scp,
        Model::Rwf { radius: 0.3135 },
        Model::Dec(CamParams::tno(4000.0)),
        Model::Dec(CamParams::tno(2500.0)),
        Model::Dec(short),
    ]
}

/// Every way of filtering `z` equals `apply`, bit for bit; `chunks` and
/// `blocks` are cycled through as chunk sizes and block sizes, `span` is a
/// window `[lo, hi)` of outputs.
fn all_paths_agree(
    env: &Envelope,
    z: &[f64],
    chunks: &[usize],
    block: usize,
    span: (usize, usize),
) -> Result<(), TestCaseError> {
    let whole: Filtered = env.apply(z).unwrap();
    let want = bits(&whole.w, &whole.beta);
    let name = format!("{:?} dx {} n {}", env.model(), env.dx(), z.len());

    // One sample at a time.
    let mut s = env.stream();
    let mut one = Vec::new();
    for &zi in z {
        one.extend(s.push(zi).unwrap());
    }
    one.extend(s.finish());
    let (w, b): (Vec<f64>, Vec<f64>) = one.into_iter().unzip();
    prop_assert_eq!(bits(&w, &b), want.clone(), "push: {}", &name);

    // Chunks of varying size.
    let mut s = env.stream();
    let mut out = Vec::new();
    let (mut at, mut k) = (0, 0);
    while at < z.len() {
        let n = chunks[k % chunks.len()].clamp(1, z.len() - at);
        s.push_chunk(&z[at..at + n], &mut out).unwrap();
        at += n;
        k += 1;
    }
    out.extend(s.finish());
    let (w, b): (Vec<f64>, Vec<f64>) = out.into_iter().unzip();
    prop_assert_eq!(bits(&w, &b), want.clone(), "push_chunk: {}", &name);

    // Blocks (the command line's and the Python binding's parallel path).
    let par = env.apply_par_blocks(z, block.max(1)).unwrap();
    prop_assert_eq!(
        bits(&par.w, &par.beta),
        want.clone(),
        "blocks of {}: {}",
        block,
        &name
    );

    // A window of outputs from the road around it.
    let (lo, hi) = (span.0.min(z.len() - 1), span.1.min(z.len()));
    if lo < hi {
        let h = env.halo();
        let (a, e) = (lo.saturating_sub(h), (hi + h).min(z.len()));
        if e - a >= 2 {
            let (mut w, mut b) = (vec![0.0; hi - lo], vec![0.0; hi - lo]);
            env.apply_span(&z[a..e], lo - a, &mut w, &mut b).unwrap();
            prop_assert_eq!(
                bits(&w, &b),
                want[lo..hi].to_vec(),
                "span {}..{}: {}",
                lo,
                hi,
                &name
            );
        }
    }
    Ok(())
}

#[test]
fn iso_d_road_and_cleat_are_bit_identical_on_every_path() {
    let iso = iso8608::generate(&Iso8608Params::class(IsoClass::D, 60.0, 0.005, 1)).unwrap();
    let cleat = obstacle::generate(&ObstacleParams::new(
        Obstacle::Cleat {
            height: 0.01,
            length: 0.02,
        },
        0.001,
    ))
    .unwrap();
    for road in [&iso, &cleat] {
        for model in models() {
            let env = Envelope::new(model, road.dx).unwrap();
            let n = road.z.len();
            for (chunks, block) in [(vec![1], 1), (vec![7, 1, 4096], 333), (vec![n], 1 << 16)] {
                all_paths_agree(&env, &road.z, &chunks, block, (n / 3, n / 3 + 500)).unwrap();
            }
        }
    }
}

fn road() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec(-0.05f64..0.05, 2..600),
        // Steps and cleats on a grid of levels (ties).
        prop::collection::vec((-3i32..4).prop_map(|v| v as f64 * 0.01), 2..600),
        // A large offset with tiny relief: rounding decides.
        (prop::collection::vec(-1e-6f64..1e-6, 2..400), 1e2f64..1e4)
            .prop_map(|(v, c)| v.into_iter().map(|e| c + e).collect()),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(256)
    ))]

    #[test]
    fn stream_chunks_blocks_and_spans_equal_apply(
        z in road(),
        model in model(),
        dx in 0.001f64..0.02,
        chunks in prop::collection::vec(1usize..300, 1..6),
        block in 1usize..500,
        span in (0usize..600, 0usize..600),
    ) {
        let env = Envelope::new(model, dx).unwrap();
        all_paths_agree(&env, &z, &chunks, block, span)?;
    }
}
