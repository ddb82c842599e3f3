//! The analog frequency weightings of ISO 8041-1:2017 (ISO 2631-1:1997 Annex A).

use crate::error::{Error, Result};
use nalgebra::Complex;
use std::f64::consts::{FRAC_1_SQRT_2, PI};

/// A frequency weighting of human vibration.
///
/// `H(p) = K·H_h·H_l·H_t·H_s`, `p = j2πf`: band-limiting high- and low-pass
/// (Butterworth, `Q = 1/√2`), acceleration–velocity transition
/// `H_t = (1 + p/ω3)/(1 + p/(Q4 ω4) + p²/ω4²)` and upward step
/// `H_s = (p² + ω5 p/Q5 + ω5²)/(p² + ω6 p/Q6 + ω6²)` (low-frequency gain
/// `(f5/f6)²`), with the parameters of [`Weighting::params`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Weighting {
    /// Vertical (z) whole-body vibration, seated, standing, recumbent (ISO 2631-1).
    Wk,
    /// Horizontal (x, y) whole-body vibration (ISO 2631-1).
    Wd,
    /// Motion sickness, vertical, 0.1–0.5 Hz (ISO 2631-1).
    Wf,
    /// Seat back, x axis (ISO 2631-1).
    Wc,
    /// Rotational vibration (ISO 2631-1).
    We,
    /// Vertical vibration under the head, recumbent (ISO 2631-1).
    Wj,
    /// Vertical vibration in rail vehicles (BS 6841, ISO 2631-4).
    Wb,
    /// Vibration in buildings, every direction (ISO 2631-2:2003).
    Wm,
}

/// The parameters of one weighting (frequencies in Hz; `f64::INFINITY` is a
/// missing corner, `None` a missing stage).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Params {
    /// High-pass band-limiting corner f1.
    pub f1: f64,
    /// Low-pass band-limiting corner f2.
    pub f2: f64,
    /// Acceleration–velocity transition: (f3, f4, Q4); `None` when absent.
    pub transition: Option<(f64, f64, f64)>,
    /// Upward step: (f5, Q5, f6, Q6); `None` when absent.
    pub step: Option<(f64, f64, f64, f64)>,
    /// Gain K.
    pub k: f64,
}

/// One analog second-order section `(n2 p² + n1 p + n0)/(d2 p² + d1 p + d0)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AnalogSection {
    pub num: [f64; 3],
    pub den: [f64; 3],
    /// The band-limiting high-pass (zeros at DC, realised by the bilinear transform).
    pub high_pass: bool,
}

impl AnalogSection {
    pub(crate) fn response(&self, p: Complex<f64>) -> Complex<f64> {
        let n = (p * self.num[0] + self.num[1]) * p + self.num[2];
        let d = (p * self.den[0] + self.den[1]) * p + self.den[2];
        n / d
    }
}

fn w(f: f64) -> f64 {
    2.0 * PI * f
}

impl Weighting {
    /// Every weighting, in the order of SPEC §13.
    pub const ALL: [Weighting; 8] = [
        Weighting::Wk,
        Weighting::Wd,
        Weighting::Wf,
        Weighting::Wc,
        Weighting::We,
        Weighting::Wj,
        Weighting::Wb,
        Weighting::Wm,
    ];

    /// The name as the standard writes it (`"Wk"`).
    pub fn name(self) -> &'static str {
        match self {
            Weighting::Wk => "Wk",
            Weighting::Wd => "Wd",
            Weighting::Wf => "Wf",
            Weighting::Wc => "Wc",
            Weighting::We => "We",
            Weighting::Wj => "Wj",
            Weighting::Wb => "Wb",
            Weighting::Wm => "Wm",
        }
    }

    /// The weighting of a name, case-insensitive (`"wk"`, `"Wk"`).
    ///
    /// ```
    /// use envsim_comfort::Weighting;
    /// assert_eq!(Weighting::from_name("wk").unwrap(), Weighting::Wk);
    /// assert!(Weighting::from_name("Wz").unwrap_err().to_string().contains("Wk, Wd"));
    /// ```
    pub fn from_name(name: &str) -> Result<Self> {
        Self::ALL
            .into_iter()
            .find(|w| w.name().eq_ignore_ascii_case(name.trim()))
            .ok_or_else(|| Error::UnknownWeighting {
                name: name.to_string(),
                valid: Self::ALL.map(Weighting::name).join(", "),
            })
    }

    /// The parameters (ISO 8041-1:2017 Table 3; SPEC §13).
    pub fn params(self) -> Params {
        let q = |f3: f64, f4: f64, q4: f64| Some((f3, f4, q4));
        let (f1, f2, transition, step, k) = match self {
            Weighting::Wk => (
                0.4,
                100.0,
                q(12.5, 12.5, 0.63),
                Some((2.37, 0.91, 3.35, 0.91)),
                1.0,
            ),
            Weighting::Wd => (0.4, 100.0, q(2.0, 2.0, 0.63), None, 1.0),
            Weighting::Wf => (
                0.08,
                0.63,
                q(f64::INFINITY, 0.25, 0.86),
                Some((0.0625, 0.80, 0.1, 0.80)),
                1.0,
            ),
            Weighting::Wc => (0.4, 100.0, q(8.0, 8.0, 0.63), None, 1.0),
            Weighting::We => (0.4, 100.0, q(1.0, 1.0, 0.63), None, 1.0),
            Weighting::Wj => (0.4, 100.0, None, Some((3.75, 0.91, 5.32, 0.91)), 1.0),
            Weighting::Wb => (
                0.4,
                100.0,
                q(16.0, 16.0, 0.55),
                Some((2.5, 0.9, 4.0, 0.95)),
                1.024,
            ),
            Weighting::Wm => (10f64.powf(-0.1), 100.0, q(5.684, 5.684, 0.5), None, 1.0),
        };
        Params {
            f1,
            f2,
            transition,
            step,
            k,
        }
    }

    /// The nominal frequency range as band numbers `n` of the one-third
    /// octaves `10^(n/10)` Hz (ISO 8041-1 Table 1): 0.5–80 Hz, 1–80 Hz for
    /// Wm, 0.1–0.5 Hz for Wf.
    pub fn band_numbers(self) -> (i32, i32) {
        match self {
            Weighting::Wf => (-10, -3),
            Weighting::Wm => (0, 19),
            _ => (-3, 19),
        }
    }

    /// Lower edge of the lowest one-third octave of the band, Hz: where the
    /// digital realisation's accuracy is guaranteed from.
    pub fn band_low_edge(self) -> f64 {
        10f64.powf(self.band_numbers().0 as f64 / 10.0 - 0.05)
    }

    /// Centre (exact, `10^(n/10)`) and upper edge of the highest one-third
    /// octave of the band, Hz.
    pub fn upper_band(self) -> (f64, f64) {
        let n = self.band_numbers().1 as f64;
        (10f64.powf(n / 10.0), 10f64.powf(n / 10.0 + 0.05))
    }

    /// The lowest usable sampling rate: twice the upper edge of the upper band
    /// (below it the band lies above the Nyquist frequency).
    pub fn min_fs(self) -> f64 {
        2.0 * self.upper_band().1
    }

    /// The analog sections, gain excluded.
    pub(crate) fn sections(self) -> Vec<AnalogSection> {
        let p = self.params();
        let q = FRAC_1_SQRT_2;
        let (w1, w2) = (w(p.f1), w(p.f2));
        let mut s = vec![
            AnalogSection {
                num: [1.0, 0.0, 0.0],
                den: [1.0, w1 / q, w1 * w1],
                high_pass: true,
            },
            AnalogSection {
                num: [0.0, 0.0, w2 * w2],
                den: [1.0, w2 / q, w2 * w2],
                high_pass: false,
            },
        ];
        if let Some((f3, f4, q4)) = p.transition {
            let (w3, w4) = (w(f3), w(f4));
            // (1 + p/ω3)/(1 + p/(Q4 ω4) + p²/ω4²), multiplied through by ω4².
            s.push(AnalogSection {
                num: [0.0, w4 * w4 / w3, w4 * w4],
                den: [1.0, w4 / q4, w4 * w4],
                high_pass: false,
            });
        }
        if let Some((f5, q5, f6, q6)) = p.step {
            let (w5, w6) = (w(f5), w(f6));
            s.push(AnalogSection {
                num: [1.0, w5 / q5, w5 * w5],
                den: [1.0, w6 / q6, w6 * w6],
                high_pass: false,
            });
        }
        s
    }

    /// The complex analog response `H(j2πf)` at `f` Hz (`f ≥ 0`).
    ///
    /// ```
    /// use envsim_comfort::Weighting;
    /// // ISO 8041-1 Table B.8: Wk at 10^0.8 Hz is 1.054.
    /// let h = Weighting::Wk.response(10f64.powf(0.8));
    /// assert!((h.norm() - 1.054).abs() < 5e-4);
    /// ```
    pub fn response(self, f: f64) -> Complex<f64> {
        let p = Complex::new(0.0, w(f));
        self.sections()
            .iter()
            .fold(Complex::new(self.params().k, 0.0), |h, s| h * s.response(p))
    }
}

impl Weighting {
    /// The analog response of the weighting's band-limiting stages alone,
    /// `H_h(p)·H_l(p)` (ISO 8041-1 5.6.6 grades it as a response of its own;
    /// no `K`), at `f` Hz.
    pub fn band_limiting_response(self, f: f64) -> Complex<f64> {
        let p = Complex::new(0.0, w(f));
        self.sections()
            .iter()
            .take(2)
            .fold(Complex::new(1.0, 0.0), |h, s| h * s.response(p))
    }
}

impl std::fmt::Display for Weighting {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// `weighting_response(name, f)`: the complex analog response of the named
/// weighting at `f` Hz; the name is case-insensitive and `f` finite and ≥ 0.
pub fn weighting_response(name: &str, f: f64) -> Result<Complex<f64>> {
    let w = Weighting::from_name(name)?;
    if !(f.is_finite() && f >= 0.0) {
        return Err(Error::InvalidParameter {
            name: "f",
            value: f,
            reason: "must be finite and >= 0",
        });
    }
    let h = w.response(f);
    crate::metrics::finite_output("response", h.re)?;
    crate::metrics::finite_output("response", h.im)?;
    Ok(h)
}
