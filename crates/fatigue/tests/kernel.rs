//! The block kernel (`Counter::push_slice`, `signal_damage`) against the
//! per-sample counter it replaces: the same cycles, order, state and
//! errors, bit for bit, on signals longer than a block (2048 samples),
//! split anywhere.

mod common;

use common::random_walk;
use envsim_fatigue::{
    Classes, Counter, Cycle, DamageModel, DelSum, Knee, MeanCorrection, Method, Options,
    ResidueMethod, SnCurve, damage, damage_equivalent_load, rainflow, signal_damage,
};
use proptest::prelude::*;

/// Long signals: small integers (plateaus and ties everywhere), floats, or
/// a random walk.
fn signal() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec((0i32..6).prop_map(f64::from), 0..6000),
        prop::collection::vec(-10.0f64..10.0, 0..6000),
        (0usize..7000, any::<u64>()).prop_map(|(n, s)| random_walk(n, s)),
    ]
}

fn options(h: f64, classed: bool, residue: ResidueMethod) -> Options {
    Options {
        hysteresis: h,
        // Covers the integers, the floats and (scaled below) the walks.
        classes: classed.then(|| Classes::new(40, 0.75, -15.0).unwrap()),
        residue,
        method: Method::FourPoint,
    }
}

type Outcome = (
    Vec<Cycle>,
    Option<envsim_fatigue::Error>,
    envsim_fatigue::CounterState,
);

fn per_sample(x: &[f64], o: &Options) -> Outcome {
    let mut c = Counter::new(o).unwrap();
    let mut out = Vec::new();
    for &v in x {
        if let Err(e) = c.push(v, &mut |cy| out.push(cy)) {
            return (out, Some(e), c.state());
        }
    }
    let st = c.state();
    c.finish(&mut |cy| out.push(cy));
    (out, None, st)
}

fn sliced(x: &[f64], o: &Options, cuts: &[usize]) -> Outcome {
    let mut c = Counter::new(o).unwrap();
    let mut out = Vec::new();
    let mut at = 0;
    let mut bounds: Vec<usize> = cuts.iter().map(|&k| k % (x.len() + 1)).collect();
    bounds.sort();
    bounds.push(x.len());
    for b in bounds {
        if let Err(e) = c.push_slice(&x[at..b], &mut |cy| out.push(cy)) {
            return (out, Some(e), c.state());
        }
        at = b;
    }
    let st = c.state();
    c.finish(&mut |cy| out.push(cy));
    (out, None, st)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// `push_slice` over any split is `push` sample by sample: cycles,
    /// order, the state after, and the error of a bad sample (with the
    /// cycles counted before it).
    #[test]
    fn push_slice_is_push(x in signal(), h in prop_oneof![Just(0.0), 0.0f64..2.0],
                          classed in any::<bool>(), rep in any::<bool>(),
                          cuts in prop::collection::vec(any::<usize>(), 0..4),
                          bad in prop::option::of((any::<usize>(), prop_oneof![
                              Just(f64::NAN), Just(f64::INFINITY), Just(-1e3)]))) {
        let mut x = x;
        if classed {
            // Into the classes [-15, 15).
            for v in &mut x {
                *v = v.clamp(-14.9, 14.9);
            }
        }
        if let Some((at, v)) = bad && !x.is_empty() {
            let n = x.len();
            x[at % n] = v;
        }
        let residue = if rep { ResidueMethod::Repeated } else { ResidueMethod::Half };
        let o = options(h, classed, residue);
        let want = per_sample(&x, &o);
        let got = sliced(&x, &o, &cuts);
        prop_assert_eq!(&got.0, &want.0);
        // Debug text: a NaN value is not equal to itself.
        prop_assert_eq!(format!("{:?}", got.1), format!("{:?}", want.1));
        prop_assert_eq!(&got.2, &want.2);
    }

    /// `signal_damage` is `damage(&rainflow(..))` and
    /// `damage_equivalent_load(&rainflow(..))` bit for bit, for the three
    /// knees, whole and fractional slopes, with and without a mean-stress
    /// correction.
    #[test]
    fn signal_damage_is_damage_of_the_cycles(x in signal(), knee in 0usize..3,
                                            k in prop_oneof![Just(5.0), Just(8.0), 1.5f64..9.0],
                                            corr in 0usize..3, h in prop_oneof![Just(0.0), 0.0f64..2.0]) {
        let knee = [Knee::Elementary, Knee::Original, Knee::Haibach][knee];
        let mean_correction = [MeanCorrection::None, MeanCorrection::Swt,
                               MeanCorrection::Gerber { su: 1e4 }][corr];
        let m = DamageModel { curve: SnCurve::new(k, 3.0, 2e6, knee).unwrap(), mean_correction };
        let o = options(h, false, ResidueMethod::Half);
        let cycles = rainflow(&x, &o).unwrap();
        let s = signal_damage(&x, &o, Some(&m), Some(DelSum::new(k, 1e6).unwrap())).unwrap();
        prop_assert_eq!(s.damage.to_bits(), damage(&cycles, &m).unwrap().to_bits());
        prop_assert_eq!(s.del.unwrap().to_bits(),
                        damage_equivalent_load(&cycles, k, 1e6).unwrap().to_bits());
        prop_assert_eq!(s.cycles, cycles.iter().map(|c| c.count).sum::<f64>());
    }
}

/// A mean beyond the ultimate strength is the error `damage` gives.
#[test]
fn signal_damage_reports_the_mean_at_su() {
    let x = [0.0, 500.0, 100.0, 600.0, 0.0];
    let m = DamageModel {
        curve: SnCurve::new(5.0, 10.0, 1e6, Knee::Elementary).unwrap(),
        mean_correction: MeanCorrection::Goodman { su: 200.0 },
    };
    let o = Options::default();
    let want = damage(&rainflow(&x, &o).unwrap(), &m).unwrap_err();
    assert_eq!(signal_damage(&x, &o, Some(&m), None).unwrap_err(), want);
}
