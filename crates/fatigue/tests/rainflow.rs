//! Counting against the definitions: ASTM E1049-85's example, a brute-force
//! rainflow, ASTM vs four-point, residue conventions, chunked vs one pass.

mod common;

use common::*;
use envsim_fatigue::{
    Classes, Counter, Cycle, Error, Method, Options, Residue, ResidueMethod, rainflow,
    rainflow_par, turning_points,
};
use proptest::prelude::*;

const ASTM_EXAMPLE: [f64; 9] = [-2.0, 1.0, -3.0, 5.0, -1.0, 3.0, -4.0, 4.0, -2.0];

/// ASTM E1049-85 Fig. 6 / Table 4: range 9: 0.5, 8: 1.0, 6: 0.5, 4: 1.5, 3: 0.5.
fn astm_table(cycles: &[Cycle]) -> Vec<(f64, f64)> {
    let mut t: Vec<(f64, f64)> = Vec::new();
    for c in cycles {
        match t.iter_mut().find(|e| e.0 == c.range()) {
            Some(e) => e.1 += c.count,
            None => t.push((c.range(), c.count)),
        }
    }
    t.sort_by(|a, b| b.0.total_cmp(&a.0));
    t
}

#[test]
fn astm_worked_example_both_methods() {
    let published = vec![(9.0, 0.5), (8.0, 1.0), (6.0, 0.5), (4.0, 1.5), (3.0, 0.5)];
    for method in [Method::FourPoint, Method::Astm] {
        let o = Options {
            method,
            ..Default::default()
        };
        let c = rainflow(&ASTM_EXAMPLE, &o).unwrap();
        assert_eq!(astm_table(&c), published, "{method:?}");
        // The one full cycle: -1 (sample 4) to 3 (sample 5).
        let full: Vec<_> = c.iter().filter(|c| c.count == 1.0).collect();
        assert_eq!(full.len(), 1);
        assert_eq!((full[0].start, full[0].end, full[0].mean()), (4, 5, 1.0));
    }
}

#[test]
fn residue_none_and_repeated_on_the_example() {
    let none = rainflow(
        &ASTM_EXAMPLE,
        &Options {
            residue: ResidueMethod::None,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(astm_table(&none), vec![(4.0, 1.0)]);
    // Residue -2 1 -3 5 -4 4 -2, followed by itself: the four-point rule
    // closes (1,-3), (4,-2)+(-2,1) -> by hand: see the brute force.
    let rep = rainflow(
        &ASTM_EXAMPLE,
        &Options {
            residue: ResidueMethod::Repeated,
            ..Default::default()
        },
    )
    .unwrap();
    let res = [
        (-2.0, 0),
        (1.0, 1),
        (-3.0, 2),
        (5.0, 3),
        (-4.0, 6),
        (4.0, 7),
        (-2.0, 8),
    ];
    let twice: Vec<_> = res.iter().chain(res.iter()).copied().collect();
    let (expect, _) = brute_rainflow(&twice);
    assert_eq!(&rep[1..], &expect[..]);
    // Every residue range is now in a full cycle: 3 cycles of 3, 4+... total.
    assert_eq!(expect.iter().map(|c| c.count).sum::<f64>(), 3.0);
}

fn opts(
    h: f64,
    classes: Option<(usize, f64, f64)>,
    residue: ResidueMethod,
    method: Method,
) -> Options {
    Options {
        hysteresis: h,
        classes: classes.map(|(n, w, o)| Classes::new(n, w, o).unwrap()),
        residue,
        method,
    }
}

/// A signal: small integers (ties everywhere) or floats.
fn signal() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec((0i32..6).prop_map(f64::from), 0..60),
        prop::collection::vec(-10.0f64..10.0, 0..60),
    ]
}

/// Small integers held for a few samples each: plateaus, and equal
/// turning points, wherever a chunk boundary falls.
fn plateaus() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec((0i32..4, 1usize..5), 0..30).prop_map(|runs| {
        runs.into_iter()
            .flat_map(|(v, n)| std::iter::repeat_n(f64::from(v), n))
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// Turning points and cycles equal the brute force, indices and order
    /// included, with and without hysteresis and classes.
    #[test]
    fn equals_brute_force(x in signal(), h in prop_oneof![Just(0.0), 0.0f64..3.0], classed in any::<bool>()) {
        let classes = classed.then_some((24usize, 1.25, -15.0));
        let o = opts(h, classes, ResidueMethod::Half, Method::FourPoint);
        let tp = brute_turning(&x, h, classes);
        let got: Vec<_> = turning_points(&x, &o).unwrap().iter().map(|p| (p.value, p.index)).collect();
        prop_assert_eq!(&got, &tp);
        let (mut expect, res) = brute_rainflow(&tp);
        expect.extend(halves(&res));
        prop_assert_eq!(rainflow(&x, &o).unwrap(), expect);
    }

    /// The ASTM three-point method closes the same cycles as the four-point
    /// rule and counts the same half cycles (signals without ties).
    #[test]
    fn astm_closes_the_same_cycles(x in prop::collection::vec(-10.0f64..10.0, 0..80), h in 0.0f64..1.0) {
        let four = rainflow(&x, &opts(h, None, ResidueMethod::Half, Method::FourPoint)).unwrap();
        let astm = rainflow(&x, &opts(h, None, ResidueMethod::Half, Method::Astm)).unwrap();
        prop_assert_eq!(with_indices(&four), with_indices(&astm));
        let four = rainflow(&x, &opts(h, None, ResidueMethod::None, Method::FourPoint)).unwrap();
        let astm = rainflow(&x, &opts(h, None, ResidueMethod::None, Method::Astm)).unwrap();
        prop_assert_eq!(four, astm);
    }

    /// Chunk-parallel counting (turning points and the four-point stack in
    /// chunks) is the single pass, bit for bit, in order: every chunk size,
    /// ties, plateaus across the chunk boundaries, gate, classes, every
    /// residue method.
    #[test]
    fn parallel_equals_one_pass(x in prop_oneof![signal(), plateaus()], h in prop_oneof![Just(0.0), 0.0f64..3.0],
                                classed in any::<bool>(), astm in any::<bool>(), res in 0u8..3) {
        let classes = classed.then_some((24usize, 1.25, -15.0));
        let method = if astm { Method::Astm } else { Method::FourPoint };
        let residue = match res {
            0 => ResidueMethod::None,
            1 if !astm => ResidueMethod::Repeated,
            _ => ResidueMethod::Half,
        };
        let o = opts(h, classes, residue, method);
        let one = rainflow(&x, &o).unwrap();
        for chunk in 1..=x.len().max(1) {
            prop_assert_eq!(&rainflow_par(&x, &o, chunk).unwrap(), &one, "chunk {}", chunk);
        }
    }

    /// The merge: cycles(A++B) = cycles(A) ∪ cycles(B) ∪ cycles(res(A)++res(B)),
    /// residue(A++B) the residue of the last. As values always; with indices
    /// on signals without equal values.
    #[test]
    fn merge_is_exact(x in signal()) {
        let o = opts(0.0, None, ResidueMethod::None, Method::FourPoint);
        let (mut whole, whole_res) = count(&x, 0, &o);
        let ties = {
            let mut v: Vec<u64> = x.iter().map(|v| v.to_bits()).collect();
            v.sort();
            v.windows(2).any(|w| w[0] == w[1])
        };
        for m in 0..=x.len() {
            let (mut cy, ra) = count(&x[..m], 0, &o);
            let (cb, rb) = count(&x[m..], m as u64, &o);
            cy.extend(cb);
            let r = ra.merge(&rb, &mut |c| cy.push(c));
            let pv = |r: &Residue| r.points().iter().map(|p| p.value).collect::<Vec<_>>();
            prop_assert_eq!(pv(&r), pv(&whole_res));
            prop_assert_eq!(values(&cy), values(&whole));
            if !ties {
                prop_assert_eq!(with_indices(&cy), with_indices(&whole));
                prop_assert_eq!(r.points(), whole_res.points());
            }
        }
        whole.clear();
    }
}

fn count(x: &[f64], first: u64, o: &Options) -> (Vec<Cycle>, Residue) {
    let mut c = Counter::new(o).unwrap().with_first_index(first);
    let mut out = Vec::new();
    for &v in x {
        c.push(v, &mut |cy| out.push(cy)).unwrap();
    }
    let r = c.finish(&mut |cy| out.push(cy));
    (out, r)
}

/// A count carried across chunks by its state (what `envsim.dask.rainflow`
/// does) is the one pass, for every chunk size.
#[test]
fn resumed_state_equals_one_pass() {
    let x = random_walk(200, 3);
    for (h, residue, method) in [
        (0.0, ResidueMethod::Half, Method::FourPoint),
        (0.2, ResidueMethod::Repeated, Method::FourPoint),
        (0.1, ResidueMethod::Half, Method::Astm),
    ] {
        let o = opts(h, None, residue, method);
        let one = rainflow(&x, &o).unwrap();
        for chunk in 1..=x.len() {
            let mut out = Vec::new();
            let mut state = Counter::new(&o).unwrap().state();
            for part in x.chunks(chunk) {
                let mut c = Counter::resume(&o, state).unwrap();
                for &v in part {
                    c.push(v, &mut |cy| out.push(cy)).unwrap();
                }
                state = c.state();
            }
            Counter::resume(&o, state)
                .unwrap()
                .finish(&mut |cy| out.push(cy));
            assert_eq!(out, one, "chunk {chunk}");
        }
    }
}

#[test]
fn chunked_equals_one_pass_on_random_walks() {
    for seed in 0..4 {
        let x = random_walk(300, seed);
        for h in [0.0, 0.3] {
            let o = opts(h, None, ResidueMethod::Half, Method::FourPoint);
            let one = rainflow(&x, &o).unwrap();
            for chunk in 1..=x.len() {
                assert_eq!(
                    rainflow_par(&x, &o, chunk).unwrap(),
                    one,
                    "seed {seed} h {h} chunk {chunk}"
                );
            }
        }
    }
}

/// On a random walk the residue carries most of the damage: `half` counts
/// each residue range ½, `repeated` the cycles the residue closes with
/// itself. Both numbers from their definitions.
#[test]
fn residue_half_and_repeated_by_definition() {
    let x = random_walk(20_000, 7);
    let o = |residue| opts(0.0, None, residue, Method::FourPoint);
    let (full, res) = count(&x, 0, &o(ResidueMethod::None));
    let rp: Vec<(f64, u64)> = res.points().iter().map(|p| (p.value, p.index)).collect();
    assert!(
        rp.len() > 10,
        "a random walk has a long residue ({})",
        rp.len()
    );
    let half = rainflow(&x, &o(ResidueMethod::Half)).unwrap();
    let mut expect = full.clone();
    expect.extend(halves(&rp));
    assert_eq!(half, expect);
    let rep = rainflow(&x, &o(ResidueMethod::Repeated)).unwrap();
    let twice: Vec<_> = rp.iter().chain(rp.iter()).copied().collect();
    let (closed, left) = brute_rainflow(&twice);
    let mut expect = full.clone();
    expect.extend(closed.iter().copied());
    assert_eq!(rep, expect);
    // The residue of the residue followed by itself is the residue again
    // (values), so repeated closes (len - 1) / 2 cycles where half counts
    // len - 1 halves: the same number of cycles, paired differently.
    let lv: Vec<f64> = left.iter().map(|p| p.0).collect();
    let rv: Vec<f64> = rp.iter().map(|p| p.0).collect();
    assert_eq!(&lv[lv.len() - rv.len()..], &rv[..]);
    // The residue's share of the damage (k = 5): most of it, and repeated
    // (largest peaks paired with deepest valleys) more than half.
    let d = |c: &[Cycle]| c.iter().map(|c| c.count * c.range().powi(5)).sum::<f64>();
    let d_full = d(&full);
    let d_half = d(&half) - d_full;
    let d_rep = d(&rep) - d_full;
    assert!(d_half > d_full, "residue {d_half} vs closed {d_full}");
    assert!(d_rep > d_half);
}

#[test]
fn empty_constant_and_bad_input() {
    let o = Options::default();
    assert!(rainflow(&[], &o).unwrap().is_empty());
    assert!(rainflow(&[3.0; 100], &o).unwrap().is_empty());
    assert!(rainflow(&[3.0], &o).unwrap().is_empty());
    match rainflow(&[0.0, f64::INFINITY], &o) {
        Err(Error::NotFinite { index: 1, value }) => assert_eq!(value, f64::INFINITY),
        other => panic!("{other:?}"),
    }
    match rainflow(&[0.0, 1.0, f64::NAN], &o) {
        Err(e @ Error::NotFinite { index: 2, .. }) => assert!(e.to_string().contains("sample 2")),
        other => panic!("{other:?}"),
    }
    let c = Options {
        classes: Some(Classes::new(4, 1.0, 0.0).unwrap()),
        ..Default::default()
    };
    match rainflow(&[0.5, 3.9, 4.0], &c) {
        Err(
            e @ Error::OutsideClasses {
                index: 2,
                value: 4.0,
                lower: 0.0,
                upper: 4.0,
            },
        ) => {
            assert_eq!(
                e.to_string(),
                "sample 2 = 4.0 is outside the classes [0.0, 4.0)"
            )
        }
        other => panic!("{other:?}"),
    }
    for (o, name) in [
        (
            Options {
                hysteresis: -1.0,
                ..Default::default()
            },
            "hysteresis",
        ),
        (
            Options {
                hysteresis: f64::NAN,
                ..Default::default()
            },
            "hysteresis",
        ),
    ] {
        match rainflow(&[0.0], &o) {
            Err(Error::Parameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{other:?}"),
        }
    }
    for (n, w, off, name) in [
        (0, 1.0, 0.0, "class_count"),
        (3, 0.0, 0.0, "class_width"),
        (3, -1.0, 0.0, "class_width"),
        (3, 1.0, f64::NAN, "class_offset"),
    ] {
        match Classes::new(n, w, off) {
            Err(Error::Parameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{other:?}"),
        }
    }
    let bad = Options {
        method: Method::Astm,
        residue: ResidueMethod::Repeated,
        ..Default::default()
    };
    assert_eq!(rainflow(&[0.0], &bad), Err(Error::RepeatedWithAstm));
    match rainflow_par(&[0.0, 1.0, f64::NAN, f64::NAN], &o, 1) {
        Err(Error::NotFinite { index: 2, .. }) => {}
        other => panic!("{other:?}"),
    }
}
