//! Property tests: the FFT synthesis equals the direct sum of its harmonics for
//! any parameters, and obstacles put their edges exactly on the grid.

use std::f64::consts::PI;

use envsim_road::iso8608::{self, harmonics};
use envsim_road::{Iso8608Params, Obstacle, ObstacleParams, Roughness, obstacle};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn synthesis_is_the_sum_of_its_harmonics(
        n in 16usize..400,
        dx in 0.01f64..0.5,
        gd in 1e-6f64..1e-2,
        w in 0.5f64..3.5,
        seed in any::<u64>(),
        lo in 0.0f64..0.5,
        hi in 0.5f64..1.0,
    ) {
        let nyq = 0.5 / dx;
        let length = n as f64 * dx;
        let p = Iso8608Params {
            roughness: Roughness::GdN0(gd),
            waviness: w,
            length,
            dx,
            seed,
            n_min: (lo * nyq).max(1.0 / length),
            n_max: hi * nyq,
        };
        let road = match iso8608::generate(&p) {
            Ok(r) => r,
            Err(envsim_road::Error::EmptyBand { .. }) => {
                // Only when no harmonic k/L lies in the band below Nyquist.
                let dn = 1.0 / length;
                let any = (1..n.div_ceil(2)).any(|k| {
                    let nk = k as f64 * dn;
                    nk >= p.n_min * (1.0 + 1e-9) && nk <= p.n_max * (1.0 - 1e-9)
                });
                prop_assert!(!any, "EmptyBand although a harmonic is in band: {:?}", p);
                return Ok(());
            }
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        let h = harmonics(&p).unwrap();
        prop_assert_eq!(road.z.len(), n + 1);
        let scale: f64 = h.iter().map(|(_, a, _)| a).sum::<f64>();
        for j in 0..=n {
            let x = j as f64 * dx;
            let direct: f64 = h.iter().map(|(nk, a, phi)| a * (2.0 * PI * nk * x + phi).cos()).sum();
            prop_assert!((road.z[j] - direct).abs() <= 1e-12 * scale, "j={} {} vs {}", j, road.z[j], direct);
        }
        // In band, strictly below Nyquist, amplitudes from Gd.
        for (nk, a, _) in &h {
            prop_assert!(*nk >= p.n_min * (1.0 - 1e-9) && *nk <= p.n_max * (1.0 + 1e-9) && *nk < nyq);
            let want = (2.0 * gd * (nk / 0.1).powf(-w) / length).sqrt();
            prop_assert!((a - want).abs() <= 1e-12 * want);
        }
    }

    #[test]
    fn cleat_and_pothole_edges_are_exact(
        dx in prop::sample::select(vec![0.001, 0.002, 0.005, 0.01, 0.05]),
        lead in 0usize..300,
        len in 1usize..200,
        out in 0usize..100,
        h in 1e-4f64..0.2,
    ) {
        let p = ObstacleParams {
            obstacle: Obstacle::Cleat { height: h, length: len as f64 * dx },
            dx,
            lead_in: lead as f64 * dx,
            lead_out: out as f64 * dx,
        };
        let r = obstacle::generate(&p).unwrap();
        prop_assert_eq!(r.z.len(), lead + len + out + 1);
        for (i, &z) in r.z.iter().enumerate() {
            let want = if i >= lead && i <= lead + len { h } else { 0.0 };
            prop_assert_eq!(z, want, "i={}", i);
        }
        let q = ObstacleParams { obstacle: Obstacle::Pothole { depth: h, length: len as f64 * dx }, ..p };
        let r = obstacle::generate(&q).unwrap();
        for (i, &z) in r.z.iter().enumerate() {
            let want = if i > lead && i < lead + len { -h } else { 0.0 };
            prop_assert_eq!(z, want, "i={}", i);
        }
    }
}
