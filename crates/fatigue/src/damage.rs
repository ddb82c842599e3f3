//! Palmgren–Miner damage on a Basquin S–N curve, and the damage-equivalent load.

use crate::{Cycle, Error};

/// How the S–N curve continues below the knee `S_D`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Knee {
    /// One slope `k` throughout (Miner elementary).
    #[default]
    Elementary,
    /// No damage below `S_D` (Miner original).
    Original,
    /// Slope `2k - 1` below `S_D` (Haibach).
    Haibach,
}

impl std::str::FromStr for Knee {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        match s {
            "elementary" => Ok(Knee::Elementary),
            "original" => Ok(Knee::Original),
            "haibach" => Ok(Knee::Haibach),
            _ => Err(Error::UnknownName {
                name: "knee",
                value: s.to_string(),
                expected: "elementary, original or haibach",
            }),
        }
    }
}

/// A Basquin S–N (Wöhler) curve on the amplitude: `N(S_a) = N_D (S_a/S_D)^(-k)`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SnCurve {
    k: f64,
    sd: f64,
    nd: f64,
    knee: Knee,
}

fn positive(name: &'static str, v: f64) -> Result<f64, Error> {
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(Error::Parameter {
            name,
            value: v,
            expected: "positive and finite",
        })
    }
}

impl SnCurve {
    /// A validated curve: slope `k > 0`, knee amplitude `sd > 0`, cycles at the
    /// knee `nd > 0`, all finite.
    ///
    /// ```
    /// use envsim_fatigue::{Knee, SnCurve};
    /// let c = SnCurve::new(5.0, 100.0, 1e6, Knee::Elementary).unwrap();
    /// assert_eq!(c.cycles_to_failure(200.0), 1e6 / 32.0);
    /// assert!(SnCurve::new(0.0, 100.0, 1e6, Knee::Elementary).is_err());
    /// ```
    pub fn new(k: f64, sd: f64, nd: f64, knee: Knee) -> Result<SnCurve, Error> {
        Ok(SnCurve {
            k: positive("k", k)?,
            sd: positive("sd", sd)?,
            nd: positive("nd", nd)?,
            knee,
        })
    }

    /// The slope `k`.
    pub fn k(&self) -> f64 {
        self.k
    }

    /// The damage `1/N(S_a)` of one cycle of amplitude `sa` (0 for `sa = 0`).
    #[inline]
    pub fn damage_per_cycle(&self, sa: f64) -> f64 {
        let q = sa / self.sd;
        let e = if q >= 1.0 {
            self.k
        } else {
            match self.knee {
                Knee::Elementary => self.k,
                Knee::Original => return 0.0,
                Knee::Haibach => 2.0 * self.k - 1.0,
            }
        };
        pow(q, e) / self.nd
    }

    /// Cycles to failure `N(S_a)` (infinite where a cycle does no damage).
    pub fn cycles_to_failure(&self, sa: f64) -> f64 {
        1.0 / self.damage_per_cycle(sa)
    }

    /// The curve with its exponents resolved once, for a long sum.
    pub(crate) fn resolved(&self) -> Resolved {
        Resolved {
            sd: self.sd,
            nd: self.nd,
            above: Exp::of(self.k),
            below: match self.knee {
                Knee::Elementary => Some(Exp::of(self.k)),
                Knee::Original => None,
                Knee::Haibach => Some(Exp::of(2.0 * self.k - 1.0)),
            },
        }
    }
}

/// An [`SnCurve`] whose exponents are chosen once: the same damage per
/// cycle as [`SnCurve::damage_per_cycle`], bit for bit, without deciding
/// the knee and the kind of power again at every cycle.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Resolved {
    sd: f64,
    nd: f64,
    above: Exp,
    /// Below the knee; `None`: no damage (original).
    below: Option<Exp>,
}

impl Resolved {
    /// As [`SnCurve::damage_per_cycle`].
    #[inline]
    pub(crate) fn damage_per_cycle(&self, sa: f64) -> f64 {
        let q = sa / self.sd;
        let e = if q >= 1.0 {
            self.above
        } else {
            match self.below {
                Some(e) => e,
                None => return 0.0,
            }
        };
        e.pow(q) / self.nd
    }
}

/// `q^e`, by repeated squaring for whole exponents (`k = 5`: three
/// multiplications), else `powf`.
#[inline]
fn pow(q: f64, e: f64) -> f64 {
    Exp::of(e).pow(q)
}

/// An exponent with the way to raise to it chosen once (see [`pow`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Exp {
    /// A whole number of at most 64: repeated squaring.
    Int(i32),
    /// Otherwise: `powf`.
    Real(f64),
}

impl Exp {
    /// The choice for `e`.
    #[inline]
    pub(crate) fn of(e: f64) -> Exp {
        // `e as i32` truncates (saturating), so the test is "e is a whole
        // number of at most 64" without a call to `trunc`.
        let n = e as i32;
        if n as f64 == e && n.unsigned_abs() <= 64 {
            Exp::Int(n)
        } else {
            Exp::Real(e)
        }
    }

    /// `q` to this power.
    #[inline]
    pub(crate) fn pow(self, q: f64) -> f64 {
        match self {
            Exp::Int(n) => powi(q, n),
            Exp::Real(e) => q.powf(e),
        }
    }
}

/// `q^n` by squaring, the algorithm of `f64::powi` (compiler-rt's
/// `__powidf2`: the same products in the same order, so the same bits), but
/// inlined: the exponent's bits are the same for every cycle, so its
/// branches are predicted.
#[inline]
pub(crate) fn powi(mut q: f64, n: i32) -> f64 {
    let mut b = n.unsigned_abs();
    let mut r = 1.0;
    loop {
        if b & 1 != 0 {
            r *= q;
        }
        b >>= 1;
        if b == 0 {
            break;
        }
        q *= q;
    }
    if n < 0 { 1.0 / r } else { r }
}

/// A mean-stress correction to an equivalent fully reversed amplitude.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum MeanCorrection {
    /// The amplitude as it is.
    #[default]
    None,
    /// `S_a / (1 - S_m/S_u)`, ultimate strength `su`.
    Goodman {
        /// Ultimate strength.
        su: f64,
    },
    /// `S_a / (1 - (S_m/S_u)²)`, ultimate strength `su`.
    Gerber {
        /// Ultimate strength.
        su: f64,
    },
    /// Smith–Watson–Topper `sqrt(S_max · S_a)` for `S_max > 0`, else no damage.
    Swt,
}

impl MeanCorrection {
    /// From the names `none | goodman | gerber | swt` and the ultimate
    /// strength (needed by Goodman and Gerber, refused otherwise).
    pub fn from_name(name: Option<&str>, su: Option<f64>) -> Result<MeanCorrection, Error> {
        let needs = |correction: &'static str| match su {
            None => Err(Error::MissingSu { correction }),
            Some(v) => positive("su", v),
        };
        let c = match name.unwrap_or("none") {
            "none" => MeanCorrection::None,
            "goodman" => MeanCorrection::Goodman {
                su: needs("goodman")?,
            },
            "gerber" => MeanCorrection::Gerber {
                su: needs("gerber")?,
            },
            "swt" => MeanCorrection::Swt,
            other => {
                return Err(Error::UnknownName {
                    name: "mean_correction",
                    value: other.to_string(),
                    expected: "none, goodman, gerber or swt",
                });
            }
        };
        if su.is_some() && matches!(c, MeanCorrection::None | MeanCorrection::Swt) {
            return Err(Error::UnusedSu);
        }
        Ok(c)
    }
}

/// The equivalent fully reversed amplitude of `cycle` under `corr`.
///
/// ```
/// use envsim_fatigue::{equivalent_amplitude, Cycle, MeanCorrection};
/// let c = Cycle { from: 0.0, to: 200.0, count: 1.0, start: 0, end: 1 };
/// let sa = equivalent_amplitude(&c, MeanCorrection::Goodman { su: 400.0 }).unwrap();
/// assert_eq!(sa, 100.0 / (1.0 - 100.0 / 400.0));
/// ```
#[inline]
pub fn equivalent_amplitude(cycle: &Cycle, corr: MeanCorrection) -> Result<f64, Error> {
    let sa = 0.5 * cycle.range();
    let sm = cycle.mean();
    let at_su = |correction, su| Error::MeanAtSu {
        correction,
        mean: sm,
        su,
        start: cycle.start,
        end: cycle.end,
    };
    Ok(match corr {
        MeanCorrection::None => sa,
        MeanCorrection::Goodman { su } => {
            if sm >= su {
                return Err(at_su("goodman", su));
            }
            sa / (1.0 - sm / su)
        }
        MeanCorrection::Gerber { su } => {
            if sm.abs() >= su {
                return Err(at_su("gerber", su));
            }
            sa / (1.0 - (sm / su) * (sm / su))
        }
        MeanCorrection::Swt => {
            let smax = sm + sa;
            if smax > 0.0 { (smax * sa).sqrt() } else { 0.0 }
        }
    })
}

/// An S–N curve with a mean-stress correction.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DamageModel {
    /// The S–N curve.
    pub curve: SnCurve,
    /// The mean-stress correction.
    pub mean_correction: MeanCorrection,
}

/// Palmgren–Miner damage `D = Σ nᵢ / N(S_a,i)`, summed in the order of `cycles`.
///
/// ```
/// use envsim_fatigue::{damage, Cycle, DamageModel, Knee, MeanCorrection, SnCurve};
/// let m = DamageModel { curve: SnCurve::new(5.0, 1.0, 1e6, Knee::Elementary).unwrap(),
///                       mean_correction: MeanCorrection::None };
/// let c = Cycle { from: -1.0, to: 1.0, count: 1.0, start: 0, end: 1 };
/// assert_eq!(damage(&[c, c], &m).unwrap(), 2e-6);
/// ```
pub fn damage(cycles: &[Cycle], model: &DamageModel) -> Result<f64, Error> {
    let mut d = 0.0;
    for c in cycles {
        model.add(&mut d, c)?;
    }
    finite("damage", d)
}

/// The crate's one output check: `v` as it is when finite, else
/// [`Error::Overflow`] naming the result (`damage`, `del`) — a damage or a
/// DEL is never returned as inf or NaN (extreme values or parameters).
pub fn finite(what: &'static str, v: f64) -> Result<f64, Error> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::Overflow { what })
    }
}

impl DamageModel {
    /// Adds the damage of one cycle to the running sum `d` (a stream's
    /// damage, summed in the order the cycles arrive, as [`damage`]).
    #[inline]
    pub fn add(&self, d: &mut f64, c: &Cycle) -> Result<(), Error> {
        let sa = equivalent_amplitude(c, self.mean_correction)?;
        *d += c.count * self.curve.damage_per_cycle(sa);
        Ok(())
    }
}

/// The running sum of a damage-equivalent load (see [`damage_equivalent_load`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DelSum {
    m: f64,
    n_ref: f64,
    sum: f64,
}

impl DelSum {
    /// A sum for slope `m > 0` and `n_ref > 0` reference cycles.
    pub fn new(m: f64, n_ref: f64) -> Result<DelSum, Error> {
        Ok(DelSum {
            m: positive("m", m)?,
            n_ref: positive("n_ref", n_ref)?,
            sum: 0.0,
        })
    }

    /// Adds one cycle.
    #[inline]
    pub fn add(&mut self, c: &Cycle) {
        self.sum += c.count * pow(c.range(), self.m);
    }

    /// The slope `m`.
    pub(crate) fn m(&self) -> f64 {
        self.m
    }

    /// Adds `n·rangeᵐ` already raised (the same sum as [`DelSum::add`]).
    #[inline]
    pub(crate) fn add_raised(&mut self, count: f64, raised: f64) {
        self.sum += count * raised;
    }

    /// `S_eq = (Σ nᵢ rangeᵢ^m / N_ref)^(1/m)`, checked finite ([`finite`]).
    pub fn value(&self) -> Result<f64, Error> {
        finite("del", pow_root(self.sum / self.n_ref, self.m))
    }
}

/// The damage-equivalent load (a range): `S_eq = (Σ nᵢ rangeᵢ^m / N_ref)^(1/m)`,
/// the constant range that does in `n_ref` cycles the damage of `cycles` on a
/// curve of slope `m`.
///
/// ```
/// use envsim_fatigue::{damage_equivalent_load, Cycle};
/// let c = Cycle { from: -1.0, to: 1.0, count: 1.0, start: 0, end: 1 };
/// assert_eq!(damage_equivalent_load(&[c; 10], 4.0, 10.0).unwrap(), 2.0);
/// ```
pub fn damage_equivalent_load(cycles: &[Cycle], m: f64, n_ref: f64) -> Result<f64, Error> {
    let mut s = DelSum::new(m, n_ref)?;
    for c in cycles {
        s.add(c);
    }
    s.value()
}

fn pow_root(x: f64, m: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x.powf(1.0 / m) }
}

#[cfg(test)]
mod tests {
    use super::powi;

    /// The inlined squaring is `f64::powi` bit for bit (damage sums stay
    /// those of earlier releases and of the per-sample path).
    #[test]
    fn powi_is_std_powi() {
        let mut s: u64 = 0x2545_F491_4F6C_DD1D;
        for _ in 0..20_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let q = f64::from_bits(s >> 2) % 1e3 * if s & 1 == 0 { 1.0 } else { -1e-3 };
            for n in -64..=64 {
                let want = std::hint::black_box(q).powi(std::hint::black_box(n));
                assert_eq!(powi(q, n).to_bits(), want.to_bits(), "{q:?}^{n}");
            }
        }
    }
}
