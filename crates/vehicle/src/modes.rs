//! Modes of the linearised vehicle, labelled by where their kinetic energy is.

use crate::Error;
use crate::model::{Layout, MAX_CORNERS, SEAT, Vehicle};
use envsim_ringmodel::MAX_MASSES;

/// One mode of the linearised vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleMode {
    /// `bounce`, `pitch`, `roll`, `hop front in-phase`, `hop front
    /// anti-phase`, `hop rear ...` (half car: `hop front`), `seat`, or a tyre
    /// mode `tyre <mass> front in-phase` ...
    pub label: String,
    /// Undamped natural frequency, Hz (`K φ = ω² M φ`).
    pub freq_hz: f64,
    /// Modal damping ratio `φᵀCφ / (2 ω φᵀMφ)` (the proportional-damping
    /// approximation of the undamped mode).
    pub damping_ratio: f64,
    /// Mode shape over [`Vehicle::active_dofs`], largest component +1.
    pub shape: Vec<f64>,
}

impl Vehicle {
    /// The modes of the linearised vehicle at rest, lowest first.
    pub fn modes(&self) -> Result<Vec<VehicleMode>, Error> {
        let (m, c, k) = self.linear_system();
        let n = m.nrows();
        let ks = 0.5 * (&k + k.transpose());
        let mut s = nalgebra::DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                s[(i, j)] = ks[(i, j)] / (m[(i, i)] * m[(j, j)]).sqrt();
            }
        }
        if s.iter().any(|v| !v.is_finite()) {
            return Err(Error::Eigen);
        }
        let eig = nalgebra::SymmetricEigen::new(s);
        let dofs = self.active_dofs();
        let mut out = Vec::new();
        for col in 0..n {
            let w2 = eig.eigenvalues[col];
            let w = w2.max(0.0).sqrt();
            let mut phi: Vec<f64> = (0..n)
                .map(|i| eig.eigenvectors[(i, col)] / m[(i, i)].sqrt())
                .collect();
            let big = phi
                .iter()
                .cloned()
                .fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
            for p in phi.iter_mut() {
                *p /= big;
            }
            let mut pmp = 0.0;
            let mut pcp = 0.0;
            for i in 0..n {
                pmp += m[(i, i)] * phi[i] * phi[i];
                for j in 0..n {
                    pcp += phi[i] * c[(i, j)] * phi[j];
                }
            }
            let zeta = if w > 0.0 { pcp / (2.0 * w * pmp) } else { 0.0 };
            out.push(VehicleMode {
                label: self.label(&dofs, &m, &phi),
                freq_hz: w / (2.0 * std::f64::consts::PI),
                damping_ratio: zeta,
                shape: phi,
            });
        }
        out.sort_by(|a, b| a.freq_hz.total_cmp(&b.freq_hz));
        Ok(out)
    }

    fn label(&self, dofs: &[usize], m: &nalgebra::DMatrix<f64>, phi: &[f64]) -> String {
        let e: Vec<f64> = (0..phi.len())
            .map(|r| m[(r, r)] * phi[r] * phi[r])
            .collect();
        self.label_energy(dofs, &e, phi)
    }

    /// The label of a mode with kinetic energy `e[r]` in row `r` (over
    /// `dofs`) and the (real) shape `phi` for the left/right phase.
    pub(crate) fn label_energy(&self, dofs: &[usize], e: &[f64], phi: &[f64]) -> String {
        // kinetic energy per group: body coordinates, seat, (axle, chain mass)
        let mut best = (0.0, String::new());
        let mut group = |e: f64, name: String| {
            if e > best.0 {
                best = (e, name);
            }
        };
        let energy = |d: usize| -> f64 {
            let r = dofs.iter().position(|&x| x == d);
            r.map_or(0.0, |r| e[r])
        };
        let value = |d: usize| -> f64 { dofs.iter().position(|&x| x == d).map_or(0.0, |r| phi[r]) };
        group(energy(0), "bounce".into());
        group(energy(1), "pitch".into());
        group(energy(2), "roll".into());
        group(energy(SEAT), "seat".into());
        let corners = self.corners();
        for axle in 0..2 {
            let axle_name = if axle == 0 { "front" } else { "rear" };
            for j in 0..MAX_MASSES {
                let idx: Vec<usize> = (0..corners.len().min(MAX_CORNERS))
                    .filter(|&i| corners[i].axle == axle && j < corners[i].model.n_masses())
                    .collect();
                if idx.is_empty() {
                    continue;
                }
                let e: f64 = idx
                    .iter()
                    .map(|&i| energy(crate::model::corner_dof(i, j)))
                    .sum();
                let kind = if j == 0 {
                    "hop".to_string()
                } else {
                    format!("tyre {}", corners[idx[0]].model.mass_names()[j])
                };
                let phase = if self.layout() == Layout::Full && idx.len() == 2 {
                    let l = value(crate::model::corner_dof(idx[0], j));
                    let r = value(crate::model::corner_dof(idx[1], j));
                    if l * r >= 0.0 {
                        " in-phase"
                    } else {
                        " anti-phase"
                    }
                } else {
                    ""
                };
                group(e, format!("{kind} {axle_name}{phase}"));
            }
        }
        best.1
    }
}
