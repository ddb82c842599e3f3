//! ISO 8041-1:2017 5.9, the saw-tooth signal burst, whole-body weightings
//! (Table 6 signal; Table 8 indications r.m.s., VDV, MTVV linear and
//! exponential, τ = 1 s; tolerance 10 %, VDV 12 %), their band-limiting
//! row (`H_h·H_l` of the shared 0.4 Hz / 100 Hz pair), and the low-frequency
//! whole-body Table 9 (Wf and its band-limiting row: r.m.s. and MSDV).
//!
//! Source of the printed indications: the transcription in phonometry
//! (github.com/jmrplens/phonometry, `src/phonometry/vibration/human/signal_burst.py`,
//! `_TABLE_8_ROWS`, `_TABLE_9_ROWS`), with its reading of the conventions the
//! table does not print: the burst is a saw-tooth of 1 m/s² rising from an
//! upward zero crossing with a vertical fall; whole-body (Table 6): ω = 100
//! rad/s, first burst at 1 s, repeat 10 s, duration 60 s; low-frequency
//! whole-body: ω = 2.5 rad/s, first burst at 40 s, repeat 400 s, duration
//! 2400 s; the continuous row starts at 0 s; the filter starts at rest.

// The printed table happens to hold 0.318 (Wc, 4 cycles, VDV), not 1/π.
#![allow(clippy::approx_constant)]

use envsim_comfort::{Filter, Metrics, Weighting};

const CYCLES: [Option<u32>; 6] = [Some(1), Some(2), Some(4), Some(8), Some(16), None];

/// Table 8: (r.m.s., VDV, MTVV linear, MTVV exponential) per row of `CYCLES`,
/// per weighting; `None`: the band-limiting row (the 0.4 Hz / 100 Hz pair of
/// Wb, Wc, Wd, We, Wj and Wk, realised here as Wb's).
const TABLE_8: [(Option<Weighting>, [[f64; 4]; 6]); 8] = [
    (
        None,
        [
            [0.0433, 0.498, 0.137, 0.135],
            [0.0612, 0.593, 0.193, 0.188],
            [0.0865, 0.705, 0.274, 0.258],
            [0.122, 0.838, 0.387, 0.344],
            [0.173, 0.996, 0.547, 0.437],
            [0.546, 1.77, 0.547, 0.549],
        ],
    ),
    (
        Some(Weighting::Wb),
        [
            [0.0314, 0.342, 0.0991, 0.0968],
            [0.0435, 0.403, 0.137, 0.132],
            [0.0614, 0.482, 0.194, 0.182],
            [0.0867, 0.575, 0.274, 0.243],
            [0.123, 0.685, 0.387, 0.309],
            [0.387, 1.22, 0.388, 0.388],
        ],
    ),
    (
        Some(Weighting::Wc),
        [
            [0.0222, 0.244, 0.0703, 0.0684],
            [0.0292, 0.275, 0.0923, 0.0885],
            [0.0397, 0.318, 0.126, 0.117],
            [0.055, 0.374, 0.174, 0.153],
            [0.077, 0.445, 0.243, 0.192],
            [0.24, 0.788, 0.243, 0.242],
        ],
    ),
    (
        Some(Weighting::Wd),
        [
            [0.00669, 0.0779, 0.0212, 0.0197],
            [0.00906, 0.0852, 0.0286, 0.0264],
            [0.0116, 0.0923, 0.0366, 0.033],
            [0.0148, 0.101, 0.0469, 0.04],
            [0.0197, 0.115, 0.0611, 0.0481],
            [0.059, 0.197, 0.0611, 0.0594],
        ],
    ),
    (
        Some(Weighting::We),
        [
            [0.00342, 0.0409, 0.0108, 0.00992],
            [0.00478, 0.0452, 0.0151, 0.0135],
            [0.00637, 0.0493, 0.0201, 0.0176],
            [0.00816, 0.0535, 0.0255, 0.0214],
            [0.0102, 0.0592, 0.0311, 0.0244],
            [0.0295, 0.0987, 0.0311, 0.0297],
        ],
    ),
    (
        Some(Weighting::Wj),
        [
            [0.0435, 0.517, 0.138, 0.135],
            [0.0616, 0.609, 0.195, 0.189],
            [0.0874, 0.723, 0.277, 0.261],
            [0.124, 0.859, 0.392, 0.349],
            [0.175, 1.02, 0.554, 0.443],
            [0.554, 1.81, 0.555, 0.557],
        ],
    ),
    (
        Some(Weighting::Wk),
        [
            [0.0299, 0.323, 0.0944, 0.0922],
            [0.0411, 0.38, 0.13, 0.125],
            [0.0577, 0.455, 0.182, 0.171],
            [0.0814, 0.543, 0.257, 0.228],
            [0.115, 0.648, 0.363, 0.289],
            [0.362, 1.15, 0.364, 0.363],
        ],
    ),
    (
        Some(Weighting::Wm),
        [
            [0.0149, 0.165, 0.0472, 0.0456],
            [0.0197, 0.185, 0.0623, 0.0594],
            [0.0264, 0.211, 0.0836, 0.0775],
            [0.0363, 0.247, 0.115, 0.101],
            [0.0507, 0.294, 0.16, 0.126],
            [0.158, 0.52, 0.16, 0.159],
        ],
    ),
];

/// Table 9 (low-frequency whole-body): (r.m.s., MSDV) per row of `CYCLES`,
/// for Wf and (`None`) for its band-limiting stages (0.08 Hz / 0.63 Hz).
const TABLE_9: [(Option<Weighting>, [[f64; 2]; 6]); 2] = [
    (
        Some(Weighting::Wf),
        [
            [0.0197, 0.9651],
            [0.0236, 1.156],
            [0.0304, 1.489],
            [0.0416, 2.038],
            [0.0571, 2.797],
            [0.176, 8.622],
        ],
    ),
    (
        None,
        [
            [0.0341, 1.671],
            [0.0487, 2.386],
            [0.069, 3.38],
            [0.0982, 4.811],
            [0.139, 6.81],
            [0.439, 21.51],
        ],
    ),
];

/// The Table 6 whole-body signal at `fs`.
fn signal(cycles: Option<u32>, fs: f64) -> Vec<f64> {
    burst(cycles, fs, 100.0, 1.0, 10.0, 60.0)
}

/// A Table 6 signal at `fs`: saw-tooth bursts of `cycles` cycles at `omega`
/// rad/s from `start` s every `repeat` s for `duration` s (`None`: continuous
/// from 0 s).
fn burst(
    cycles: Option<u32>,
    fs: f64,
    omega: f64,
    start: f64,
    repeat: f64,
    duration: f64,
) -> Vec<f64> {
    let f0 = omega / (2.0 * std::f64::consts::PI);
    let saw = |t: f64| 2.0 * (t * f0 + 0.5).fract() - 1.0;
    (0..(duration * fs).round() as usize)
        .map(|i| {
            let t = i as f64 / fs;
            match cycles {
                None => saw(t),
                Some(n) => {
                    let r = (t - start).rem_euclid(repeat);
                    if t >= start && r * f0 < n as f64 {
                        saw(r)
                    } else {
                        0.0
                    }
                }
            }
        })
        .collect()
}

/// Weighted from rest by the row's filter (`band`: the band-limiting stages
/// of `band` when the row is `None`), the Table 8 columns of `x` (τ = 1 s)
/// and the MSDV.
fn indications(row: Option<Weighting>, band: Weighting, fs: f64, x: &[f64]) -> ([f64; 4], f64) {
    let mut filter = match row {
        Some(w) => Filter::new(w, fs),
        None => Filter::band_limiting(band, fs),
    }
    .unwrap();
    let mut m = Metrics::new(fs, 1.0).unwrap();
    m.push_block(&filter.apply(x));
    let s = m.summary().unwrap();
    let msdv = (m.sum_squares() / fs).sqrt();
    ([s.a_w, s.vdv, s.mtvv_linear, s.mtvv_exponential], msdv)
}

/// Checks `got` against `printed` within `tol` (per column), keeping the
/// worst relative deviation per column in `worst`.
fn check(what: &str, got: &[f64], printed: &[f64], tol: &[f64], worst: &mut [f64]) {
    for k in 0..got.len() {
        let dev = got[k] / printed[k] - 1.0;
        worst[k] = worst[k].max(dev.abs());
        assert!(
            dev.abs() < tol[k],
            "{what}, column {k}: {} vs printed {}",
            got[k],
            printed[k]
        );
    }
}

#[test]
fn table_8_is_reproduced_within_the_standards_tolerances() {
    let fs = 5000.0;
    let (mut worst, mut worst_band) = ([0.0f64; 4], [0.0f64; 4]);
    for (w, rows) in TABLE_8 {
        for (cycles, printed) in CYCLES.iter().zip(rows) {
            let (got, _) = indications(w, Weighting::Wb, fs, &signal(*cycles, fs));
            let into = if w.is_some() {
                &mut worst
            } else {
                &mut worst_band
            };
            let what = format!("{w:?} {cycles:?} cycles");
            check(&what, &got, &printed, &[0.10, 0.12, 0.10, 0.10], into);
        }
    }
    eprintln!(
        "worst deviation from Table 8 (rms, vdv, mtvv lin, mtvv exp): weightings {worst:?}, band limiting {worst_band:?}"
    );
    // The reproduction is far inside the tolerances: within 3 % everywhere.
    assert!(
        worst.iter().chain(&worst_band).all(|&d| d < 0.03),
        "{worst:?} {worst_band:?}"
    );
}

#[test]
fn table_9_is_reproduced_within_the_standards_tolerances() {
    let fs = 200.0;
    let mut worst = [[0.0f64; 2]; 2];
    for ((w, rows), worst) in TABLE_9.into_iter().zip(&mut worst) {
        for (cycles, printed) in CYCLES.iter().zip(rows) {
            let x = burst(*cycles, fs, 2.5, 40.0, 400.0, 2400.0);
            let (m, msdv) = indications(w, Weighting::Wf, fs, &x);
            let what = format!("{w:?} {cycles:?} cycles");
            check(&what, &[m[0], msdv], &printed, &[0.10, 0.10], worst);
        }
    }
    eprintln!(
        "worst deviation from Table 9 (rms, msdv): Wf {:?}, band limiting {:?}",
        worst[0], worst[1]
    );
    assert!(worst.iter().flatten().all(|&d| d < 0.03), "{worst:?}");
}
