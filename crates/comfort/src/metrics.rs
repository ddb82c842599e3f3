//! ISO 2631-1 §6 metrics of a weighted acceleration, on a stream.

use crate::error::{Error, Result};
use crate::filter::Filter;
use crate::pipe;
use crate::weighting::Weighting;

/// Default integration time of the running r.m.s., s (ISO 2631-1 6.3.1).
pub const DEFAULT_TAU: f64 = 1.0;
/// EU Directive 2002/44/EC whole-body daily exposure action value A(8), m/s².
pub const EU_ACTION_VALUE: f64 = 0.5;
/// EU Directive 2002/44/EC whole-body daily exposure limit value A(8), m/s².
pub const EU_LIMIT_VALUE: f64 = 1.15;
/// ISO 2631-1 7.2.3 multiplying factors of a seated person (x, y, z).
pub const SEAT_FACTORS: [f64; 3] = [1.4, 1.4, 1.0];

/// The metrics of a weighted acceleration `a_w(t)`, accumulated sample by
/// sample in `O(τ·fs)` memory (the linear running window), whatever the
/// record's length.
///
/// * running r.m.s., **linear**: `sqrt(Σ a² / L)` over the last
///   `L = round(τ fs)` samples (the record is preceded by rest, as the filter);
/// * running r.m.s., **exponential**: `e_n = d e_{n-1} + (1-d) a_n²`,
///   `d = exp(-1/(τ fs))`, the sampled form of
///   `(1/τ) ∫ a²(t) e^{(t-t0)/τ} dt` with unit gain for a steady signal;
/// * MTVV: the maximum of each; VDV `(Σ a⁴ / fs)^¼`; peak `max |a|`.
#[derive(Debug, Clone)]
pub struct Metrics {
    fs: f64,
    tau: f64,
    n: u64,
    window: Vec<f64>,
    acc: Acc,
}

/// The running sums of [`Metrics`] (kept apart from the window so that a
/// loop holds them in registers).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Acc {
    sum2: f64,
    sum4: f64,
    peak: f64,
    pos: usize,
    win_sum: f64,
    exp_decay: f64,
    exp_gain: f64,
    exp_state: f64,
    max_win_sum: f64,
    mtvv_exponential: f64,
}

impl Acc {
    /// Adds one weighted sample; `window` is the squares of the last
    /// `window.len()` samples.
    #[inline(always)]
    pub(crate) fn add(&mut self, a: f64, window: &mut [f64]) {
        let a2 = a * a;
        self.sum2 += a2;
        self.sum4 += a2 * a2;
        self.peak = larger(self.peak, a.abs());
        self.win_sum += a2 - window[self.pos];
        window[self.pos] = a2;
        self.pos += 1;
        if self.pos == window.len() {
            // Re-sum once per window: the running sum never drifts.
            self.pos = 0;
            self.win_sum = sum(window);
        }
        self.max_win_sum = larger(self.max_win_sum, self.win_sum);
        self.exp_state = self.exp_decay * self.exp_state + self.exp_gain * a2;
        self.mtvv_exponential = larger(self.mtvv_exponential, self.exp_state);
    }
}

/// `v` if it is larger than `m`, else `m`: the running maximum in one
/// instruction (`f64::max` also orders NaN, which takes three; a maximum
/// here starts at 0 and only ever takes a value that compared larger, so it
/// is never NaN and the two agree).
#[inline(always)]
fn larger(m: f64, v: f64) -> f64 {
    if v > m { v } else { m }
}

/// Lanes of [`sum`].
const SUM_LANES: usize = 8;

/// `Σ v` in [`SUM_LANES`] interleaved partial sums (lane `i mod 8`, then the
/// lanes pairwise): a vector loop, not a chain of one addition per value,
/// and no less accurate. A function of the values alone, so every chunking
/// of a stream gives the same number.
fn sum(v: &[f64]) -> f64 {
    let mut lanes = [0.0; SUM_LANES];
    let mut chunks = v.chunks_exact(SUM_LANES);
    for c in &mut chunks {
        lanes.iter_mut().zip(c).for_each(|(s, x)| *s += x);
    }
    lanes
        .iter_mut()
        .zip(chunks.remainder())
        .for_each(|(s, x)| *s += x);
    let [a, b, c, d, e, f, g, h] = lanes;
    ((a + b) + (c + d)) + ((e + f) + (g + h))
}

impl Metrics {
    /// Metrics at `fs` Hz with integration time `tau` s (`tau·fs ≥ 1`).
    pub fn new(fs: f64, tau: f64) -> Result<Self> {
        if !(fs.is_finite() && fs > 0.0) {
            return Err(Error::InvalidParameter {
                name: "fs",
                value: fs,
                reason: "must be finite and > 0",
            });
        }
        if !(tau.is_finite() && tau > 0.0) || (tau * fs).round() < 1.0 || tau * fs > 1e9 {
            return Err(Error::InvalidParameter {
                name: "tau",
                value: tau,
                reason: "must be finite, > 0, at least one sample and at most 1e9 samples",
            });
        }
        let len = (tau * fs).round() as usize;
        let exp_decay = (-1.0 / (tau * fs)).exp();
        Ok(Self {
            fs,
            tau,
            n: 0,
            window: vec![0.0; len],
            acc: Acc {
                sum2: 0.0,
                sum4: 0.0,
                peak: 0.0,
                pos: 0,
                win_sum: 0.0,
                exp_decay,
                exp_gain: 1.0 - exp_decay,
                exp_state: 0.0,
                max_win_sum: 0.0,
                mtvv_exponential: 0.0,
            },
        })
    }

    /// Adds one weighted sample; returns the linear running r.m.s. at it.
    #[inline]
    pub fn push(&mut self, a: f64) -> f64 {
        self.n += 1;
        self.acc.add(a, &mut self.window);
        (self.acc.win_sum.max(0.0) / self.window.len() as f64).sqrt()
    }

    /// Adds weighted samples: the arithmetic of [`Metrics::push`] sample by
    /// sample (the same numbers bit for bit), without the per-sample running
    /// value (the maximum of the window sum is kept instead of the maximum of
    /// its square root: both monotonic, the same MTVV).
    pub fn push_block(&mut self, a: &[f64]) {
        let mut acc = self.acc;
        let window = &mut self.window[..];
        a.iter().for_each(|&v| acc.add(v, window));
        self.acc = acc;
        self.n += a.len() as u64;
    }

    /// The running sums and the window, for a loop that adds `count`
    /// samples through [`Acc::add`] and puts the sums back.
    pub(crate) fn parts(&mut self, count: usize) -> (&mut Acc, &mut [f64]) {
        self.n += count as u64;
        (&mut self.acc, &mut self.window)
    }

    /// Samples seen.
    pub fn len(&self) -> u64 {
        self.n
    }

    /// True before the first sample.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The sum of squares `Σ a²` so far.
    pub fn sum_squares(&self) -> f64 {
        self.acc.sum2
    }

    /// Weighted r.m.s. `a_w`, VDV, MTVV (linear, exponential) and peak so far;
    /// an error while the record is shorter than `τ`.
    pub fn summary(&self) -> Result<Summary> {
        let duration = self.n as f64 / self.fs;
        if (self.n as usize) < self.window.len() {
            return Err(Error::TooShort {
                duration,
                tau: self.tau,
                samples: self.n,
                fs: self.fs,
            });
        }
        let acc = &self.acc;
        let a_w = (acc.sum2 / self.n as f64).sqrt();
        let vdv = (acc.sum4 / self.fs).powf(0.25);
        let ratio = |v: f64| (a_w > 0.0).then(|| v / a_w);
        let mtvv_linear = (acc.max_win_sum.max(0.0) / self.window.len() as f64).sqrt();
        Ok(Summary {
            a_w,
            vdv,
            mtvv_linear,
            mtvv_exponential: acc.mtvv_exponential.sqrt(),
            peak: acc.peak,
            crest_factor: ratio(acc.peak),
            mtvv_ratio: ratio(mtvv_linear),
            vdv_ratio: ratio(vdv / duration.powf(0.25)),
            duration,
        })
    }
}

/// The metrics of one weighted record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Weighted r.m.s. acceleration, m/s².
    pub a_w: f64,
    /// Vibration dose value, m/s^1.75.
    pub vdv: f64,
    /// MTVV of the linear running r.m.s., m/s².
    pub mtvv_linear: f64,
    /// MTVV of the exponential running r.m.s., m/s².
    pub mtvv_exponential: f64,
    /// Peak `max |a_w|`, m/s².
    pub peak: f64,
    /// Peak / r.m.s. (`None` for a zero record).
    pub crest_factor: Option<f64>,
    /// MTVV (linear) / a_w; above 1.5 the r.m.s. underestimates (ISO 2631-1 6.3.3).
    pub mtvv_ratio: Option<f64>,
    /// VDV / (a_w T^¼); above 1.75 the r.m.s. underestimates.
    pub vdv_ratio: Option<f64>,
    /// Record length, s.
    pub duration: f64,
}

/// The comfort reaction of ISO 2631-1:1997 Annex C to an overall r.m.s. value
/// (m/s²), in the annex's words. Its bands overlap; a value in two bands is
/// named by both (`"a little uncomfortable to fairly uncomfortable"`).
///
/// ```
/// use envsim_comfort::comfort_reaction;
/// assert_eq!(comfort_reaction(0.2), "not uncomfortable");
/// assert_eq!(comfort_reaction(0.7), "fairly uncomfortable");
/// assert_eq!(comfort_reaction(0.55), "a little uncomfortable to fairly uncomfortable");
/// ```
pub fn comfort_reaction(a: f64) -> String {
    const BANDS: [(f64, f64, &str); 6] = [
        (f64::NEG_INFINITY, 0.315, "not uncomfortable"),
        (0.315, 0.63, "a little uncomfortable"),
        (0.5, 1.0, "fairly uncomfortable"),
        (0.8, 1.6, "uncomfortable"),
        (1.25, 2.5, "very uncomfortable"),
        (2.0, f64::INFINITY, "extremely uncomfortable"),
    ];
    let names: Vec<&str> = BANDS
        .iter()
        .filter(|(lo, hi, _)| a >= *lo && a < *hi)
        .map(|b| b.2)
        .collect();
    names.join(" to ")
}

/// Vector sum `(k_x² a_x² + k_y² a_y² + k_z² a_z²)^½` (ISO 2631-1 eq. 10).
///
/// ```
/// use envsim_comfort::{vector_sum, SEAT_FACTORS};
/// assert!((vector_sum([0.1, 0.0, 0.3], SEAT_FACTORS) - (0.0196f64 + 0.09).sqrt()).abs() < 1e-15);
/// ```
pub fn vector_sum(a: [f64; 3], k: [f64; 3]) -> f64 {
    a.iter()
        .zip(k)
        .map(|(a, k)| (k * a).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// Daily exposure `A(8) = a_w (T / 8 h)^½` of an r.m.s. `a_w` lasting `t` s a day.
pub fn daily_exposure(a_w: f64, t: f64) -> f64 {
    a_w * (t / 28_800.0).sqrt()
}

/// Where a daily exposure A(8) lies against Directive 2002/44/EC.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exposure {
    /// Below the action value 0.5 m/s².
    BelowAction,
    /// At or above the action value, below the limit value 1.15 m/s².
    AboveAction,
    /// At or above the limit value.
    AboveLimit,
}

impl Exposure {
    /// The verdict of an A(8) value.
    pub fn of(a8: f64) -> Self {
        if a8 >= EU_LIMIT_VALUE {
            Exposure::AboveLimit
        } else if a8 >= EU_ACTION_VALUE {
            Exposure::AboveAction
        } else {
            Exposure::BelowAction
        }
    }

    /// A short phrase (`"below the action value"`).
    pub fn phrase(self) -> &'static str {
        match self {
            Exposure::BelowAction => "below the action value",
            Exposure::AboveAction => "above the action value",
            Exposure::AboveLimit => "above the limit value",
        }
    }
}

/// A translational axis of a seated person (ISO 2631-1 Figure 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// Fore-and-aft.
    X,
    /// Lateral.
    Y,
    /// Vertical.
    Z,
}

impl Axis {
    /// `"x"`, `"y"` or `"z"`, case-insensitive.
    pub fn from_name(name: &str) -> Result<Self> {
        match name.trim().to_ascii_lowercase().as_str() {
            "x" => Ok(Axis::X),
            "y" => Ok(Axis::Y),
            "z" => Ok(Axis::Z),
            _ => Err(Error::UnknownAxis {
                name: name.to_string(),
            }),
        }
    }

    /// The weighting of the axis at the seat: Wd for x and y, Wk for z.
    pub fn weighting(self) -> Weighting {
        match self {
            Axis::X | Axis::Y => Weighting::Wd,
            Axis::Z => Weighting::Wk,
        }
    }

    /// The seat multiplying factor of the axis ([`SEAT_FACTORS`]).
    pub fn factor(self) -> f64 {
        SEAT_FACTORS[self as usize]
    }
}

/// One value of [`ComfortResult::fields`].
#[derive(Debug, Clone, PartialEq)]
pub enum Field {
    /// A number.
    Number(f64),
    /// A text.
    Text(String),
    /// No value (a ratio of a zero record).
    Missing,
}

/// Everything [`Comfort`] reports (the keys of SPEC §13).
#[derive(Debug, Clone, PartialEq)]
pub struct ComfortResult {
    /// The weighting.
    pub weighting: Weighting,
    /// Sampling rate, Hz.
    pub fs: f64,
    /// Integration time of the running r.m.s., s.
    pub tau: f64,
    /// The metrics of the weighted record.
    pub summary: Summary,
    /// Motion sickness dose value `(∫ a_f² dt)^½` of the same input weighted by Wf, m/s^1.5.
    pub msdv: f64,
    /// ISO 2631-1 Annex C wording of `a_w`.
    pub comfort: String,
    /// The axis multiplying factor applied to A(8).
    pub axis_factor: f64,
    /// Daily exposure A(8) were the record's vibration to last 8 h a day:
    /// `k·a_w` ([`daily_exposure`] scales it to another daily duration).
    pub a8: f64,
}

impl ComfortResult {
    /// The result as `(key, value)` pairs in report order: the keys of SPEC §13
    /// (`a_w, vdv, mtvv_linear, mtvv_exponential, crest_factor, mtvv_ratio,
    /// vdv_ratio, comfort, msdv, duration, fs, weighting, tau`) and then
    /// `axis_factor, a8, exposure`. The CLI's `--json` and the Python dict
    /// are both made from this list.
    pub fn fields(&self) -> Vec<(&'static str, Field)> {
        let s = &self.summary;
        let opt = |v: Option<f64>| v.map_or(Field::Missing, Field::Number);
        vec![
            ("a_w", Field::Number(s.a_w)),
            ("vdv", Field::Number(s.vdv)),
            ("mtvv_linear", Field::Number(s.mtvv_linear)),
            ("mtvv_exponential", Field::Number(s.mtvv_exponential)),
            ("crest_factor", opt(s.crest_factor)),
            ("mtvv_ratio", opt(s.mtvv_ratio)),
            ("vdv_ratio", opt(s.vdv_ratio)),
            ("comfort", Field::Text(self.comfort.clone())),
            ("msdv", Field::Number(self.msdv)),
            ("duration", Field::Number(s.duration)),
            ("fs", Field::Number(self.fs)),
            ("weighting", Field::Text(self.weighting.name().to_string())),
            ("tau", Field::Number(self.tau)),
            ("axis_factor", Field::Number(self.axis_factor)),
            ("a8", Field::Number(self.a8)),
            (
                "exposure",
                Field::Text(Exposure::of(self.a8).phrase().to_string()),
            ),
        ]
    }
}

/// Samples per block of [`Comfort::push`] (two blocks fit in L1).
const BLOCK: usize = 1024;

/// Weighting and every metric of an acceleration stream, `O(τ·fs)` memory.
///
/// ```
/// use envsim_comfort::{Comfort, Weighting};
/// let fs = 256.0;
/// let x: Vec<f64> = (0..(20.0 * fs) as usize)
///     .map(|i| (2.0 * std::f64::consts::PI * 4.0 * i as f64 / fs).sin())
///     .collect();
/// let mut c = Comfort::new(Weighting::Wk, fs, 1.0).unwrap();
/// c.push(&x).unwrap();
/// let r = c.finish().unwrap();
/// assert!(r.summary.a_w > 0.6 && r.summary.a_w < 0.7); // |Wk(4 Hz)|/√2 ≈ 0.68
/// ```
#[derive(Debug, Clone)]
pub struct Comfort {
    filter: Filter,
    sickness: Filter,
    metrics: Metrics,
    sickness_sum: f64,
    axis_factor: f64,
}

impl Comfort {
    /// Comfort metrics of `weighting` at `fs` Hz, integration time `tau` s, axis factor 1.
    pub fn new(weighting: Weighting, fs: f64, tau: f64) -> Result<Self> {
        let metrics = Metrics::new(fs, tau)?;
        Ok(Self {
            filter: Filter::new(weighting, fs)?,
            sickness: Filter::new(Weighting::Wf, fs)?,
            metrics,
            sickness_sum: 0.0,
            axis_factor: 1.0,
        })
    }

    /// Sets the axis multiplying factor `k` applied to A(8) (ISO 2631-1 7.2.3;
    /// [`SEAT_FACTORS`]); finite and > 0.
    pub fn with_axis_factor(mut self, k: f64) -> Result<Self> {
        if !(k.is_finite() && k > 0.0) {
            return Err(Error::InvalidParameter {
                name: "axis_factor",
                value: k,
                reason: "must be finite and > 0",
            });
        }
        self.axis_factor = k;
        Ok(self)
    }

    /// Adds unweighted samples; a non-finite sample is an error naming its
    /// index in the whole stream (nothing of the chunk is added then).
    pub fn push(&mut self, x: &[f64]) -> Result<()> {
        check_finite(x, self.metrics.len())?;
        if let (Some(w), Some(f)) = (self.filter.lanes(), self.sickness.lanes()) {
            // One pass: both weightings as one pipeline, the metrics on its outputs.
            let mut lanes = [w, f];
            let (acc, window) = self.metrics.parts(x.len());
            let start = (*acc, self.sickness_sum);
            (*acc, self.sickness_sum) = pipe::run(&mut lanes, x, start, |(mut a, s), [w, f]| {
                a.add(w, window);
                (a, s + f * f)
            });
            self.filter.store(&lanes[0]);
            self.sickness.store(&lanes[1]);
            return Ok(());
        }
        let mut w = [0.0; BLOCK];
        let mut f = [0.0; BLOCK];
        for chunk in x.chunks(BLOCK) {
            let (w, f) = (&mut w[..chunk.len()], &mut f[..chunk.len()]);
            w.copy_from_slice(chunk);
            f.copy_from_slice(chunk);
            self.filter.apply_in_place(w);
            self.sickness.apply_in_place(f);
            self.metrics.push_block(w);
            self.sickness_sum = f.iter().fold(self.sickness_sum, |s, v| s + v * v);
        }
        Ok(())
    }

    /// As [`Comfort::push`], calling `running(a_w_running)` with the linear
    /// running r.m.s. at each sample.
    pub fn push_with(&mut self, x: &[f64], mut running: impl FnMut(f64)) -> Result<()> {
        check_finite(x, self.metrics.len())?;
        for &v in x {
            let a = self.filter.step(v);
            running(self.metrics.push(a));
            let f = self.sickness.step(v);
            self.sickness_sum += f * f;
        }
        Ok(())
    }

    /// The metrics of everything pushed so far.
    pub fn finish(&self) -> Result<ComfortResult> {
        let summary = self.metrics.summary()?;
        for (what, v) in [
            ("a_w", summary.a_w),
            ("vdv", summary.vdv),
            ("mtvv", summary.mtvv_linear),
            ("mtvv", summary.mtvv_exponential),
            ("msdv", self.sickness_sum),
        ] {
            finite_output(what, v)?;
        }
        let fs = self.filter.fs();
        Ok(ComfortResult {
            weighting: self.filter.weighting(),
            fs,
            tau: self.metrics.tau,
            summary,
            msdv: (self.sickness_sum / fs).sqrt(),
            comfort: comfort_reaction(summary.a_w),
            axis_factor: self.axis_factor,
            a8: self.axis_factor * summary.a_w,
        })
    }
}

/// An error naming the first non-finite sample of `x` (`offset` = index of `x[0]`).
pub fn check_finite(x: &[f64], offset: u64) -> Result<()> {
    // Blocks without a branch per sample (a vector loop: the largest
    // magnitude as bits; inf and NaN are the bit patterns from inf's up),
    // then the first bad sample of the first bad block.
    const ABS: u64 = !(1 << 63);
    const BLOCK: usize = 256;
    let inf = f64::INFINITY.to_bits();
    let bad = |c: &[f64]| c.iter().fold(0, |m: u64, v| m.max(v.to_bits() & ABS)) >= inf;
    let Some(b) = x.chunks(BLOCK).position(bad) else {
        return Ok(());
    };
    let i = b * BLOCK
        + x[b * BLOCK..]
            .iter()
            .position(|v| !v.is_finite())
            .unwrap_or(0);
    Err(Error::NonFinite {
        index: offset + i as u64,
        value: x[i],
    })
}

/// The metrics of a whole record: [`Comfort`] in one call.
pub fn comfort(x: &[f64], fs: f64, weighting: Weighting, tau: f64) -> Result<ComfortResult> {
    let mut c = Comfort::new(weighting, fs, tau)?;
    c.push(x)?;
    c.finish()
}

/// The crate's one output check: `v` when finite, else [`Error::Overflow`]
/// naming the result. Every metric, weighted sample and response goes
/// through it, so no inf or NaN leaves the crate.
pub fn finite_output(what: &'static str, v: f64) -> Result<f64> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::Overflow { what })
    }
}

/// The weighted signal of a whole record (filter from rest).
pub fn weight(x: &[f64], fs: f64, weighting: Weighting) -> Result<Vec<f64>> {
    let mut f = Filter::new(weighting, fs)?;
    check_finite(x, 0)?;
    let y = f.apply(x);
    for &v in &y {
        finite_output("the weighted signal", v)?;
    }
    Ok(y)
}
