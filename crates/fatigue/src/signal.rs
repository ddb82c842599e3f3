//! Damage and damage-equivalent load of a signal in one pass, without a
//! cycle list: the fast path of `envsim.damage` and
//! `envsim.damage_equivalent_load`.

use crate::damage::{Exp, Resolved};
use crate::{Counter, Cycle, DamageModel, DelSum, Error, MeanCorrection, Options, finite};

/// What [`signal_damage`] returns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignalDamage {
    /// Palmgren–Miner damage (0 without a model).
    pub damage: f64,
    /// The damage-equivalent load, when a [`DelSum`] was given.
    pub del: Option<f64>,
    /// The number of cycles counted (half cycles count ½).
    pub cycles: f64,
}

/// The damage of `x` on `model` (if given) and its damage-equivalent load
/// (if `del` is given), counted with `opts`, in one streaming pass: the
/// cycles are summed as they close and never stored. Bit for bit
/// `damage(&rainflow(x, opts)?, model)` and
/// `damage_equivalent_load(&rainflow(x, opts)?, m, n_ref)`: the same terms
/// in the same order, with the S–N curve's exponents chosen once.
///
/// ```
/// use envsim_fatigue::{damage, rainflow, signal_damage, DamageModel, DelSum, Knee,
///     MeanCorrection, Options, SnCurve};
/// let x: Vec<f64> = (0..5000).map(|i| ((i * 7919) % 1013) as f64).collect();
/// let m = DamageModel { curve: SnCurve::new(5.0, 100.0, 1e6, Knee::Haibach).unwrap(),
///                       mean_correction: MeanCorrection::None };
/// let o = Options::default();
/// let s = signal_damage(&x, &o, Some(&m), Some(DelSum::new(5.0, 1e6).unwrap())).unwrap();
/// assert_eq!(s.damage, damage(&rainflow(&x, &o).unwrap(), &m).unwrap());
/// ```
pub fn signal_damage(
    x: &[f64],
    opts: &Options,
    model: Option<&DamageModel>,
    del: Option<DelSum>,
) -> Result<SignalDamage, Error> {
    match signal_damage_checked(x, opts, model, del, usize::MAX, &mut || true)? {
        Some(r) => Ok(r),
        None => unreachable!("the check never stops the pass"),
    }
}

/// [`signal_damage`] with `check` called after every `every` samples: the
/// pass stops, returning `Ok(None)`, the first time it returns `false` (an
/// interrupt: the Python binding checks for signals there). The result is
/// that of [`signal_damage`] bit for bit, whatever `every`.
pub fn signal_damage_checked(
    x: &[f64],
    opts: &Options,
    model: Option<&DamageModel>,
    del: Option<DelSum>,
    every: usize,
    check: &mut dyn FnMut() -> bool,
) -> Result<Option<SignalDamage>, Error> {
    let mut counter = Counter::new(opts)?;
    let curve = model.map(|m| (m.curve.resolved(), m.mean_correction));
    let mut sum = Sum {
        curve,
        del_exp: del.map(|s| Exp::of(s.m())),
        del,
        damage: 0.0,
        cycles: 0.0,
        err: None,
    };
    for part in x.chunks(every.max(1)) {
        counter.push_slice(part, &mut |c| sum.add(&c))?;
        if part.len() < x.len() && !check() {
            return Ok(None);
        }
    }
    counter.finish(&mut |c| sum.add(&c));
    if let Some(e) = sum.err {
        return Err(e);
    }
    Ok(Some(SignalDamage {
        damage: finite("damage", sum.damage)?,
        del: sum.del.map(|s| s.value()).transpose()?,
        cycles: sum.cycles,
    }))
}

struct Sum {
    curve: Option<(Resolved, MeanCorrection)>,
    del: Option<DelSum>,
    del_exp: Option<Exp>,
    damage: f64,
    cycles: f64,
    err: Option<Error>,
}

impl Sum {
    #[inline]
    fn add(&mut self, c: &Cycle) {
        if let Some((curve, corr)) = &self.curve {
            // As `DamageModel::add`.
            let sa = match corr {
                MeanCorrection::None => 0.5 * c.range(),
                other => match crate::equivalent_amplitude(c, *other) {
                    Ok(sa) => sa,
                    Err(e) => {
                        self.err.get_or_insert(e);
                        0.0
                    }
                },
            };
            self.damage += c.count * curve.damage_per_cycle(sa);
        }
        if let (Some(s), Some(e)) = (&mut self.del, self.del_exp) {
            s.add_raised(c.count, e.pow(c.range()));
        }
        self.cycles += c.count;
    }
}
