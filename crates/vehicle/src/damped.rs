//! Damped (complex) modes of the linearised vehicle: the eigenvalues of its
//! state matrix, each pair labelled as the undamped modes are.

use nalgebra::{Complex, DMatrix};

use crate::Error;
use crate::model::Vehicle;

/// One damped mode: an eigenvalue `λ` of the state matrix (one of each
/// complex-conjugate pair, `Im λ > 0`; an over-damped mode has a real `λ`).
#[derive(Debug, Clone, PartialEq)]
pub struct DampedMode {
    /// The label of [`Vehicle::modes`] for the mode's displacement shape
    /// (`bounce`, `pitch`, `roll`, `hop front in-phase`, `seat`, `tyre ...`).
    pub label: String,
    /// Undamped natural frequency `|λ| / 2π`, Hz.
    pub freq_hz: f64,
    /// Damped natural frequency `Im λ / 2π`, Hz (0 when over-damped).
    pub damped_freq_hz: f64,
    /// Damping ratio `−Re λ / |λ|`.
    pub damping_ratio: f64,
    /// `Re λ`, 1/s.
    pub re: f64,
    /// `Im λ`, rad/s (≥ 0).
    pub im: f64,
}

impl DampedMode {
    /// The mode of eigenvalue `l`, labelled `label`.
    pub(crate) fn of(label: String, l: Complex<f64>) -> DampedMode {
        let w = l.norm();
        DampedMode {
            label,
            freq_hz: w / (2.0 * std::f64::consts::PI),
            damped_freq_hz: l.im / (2.0 * std::f64::consts::PI),
            damping_ratio: if w > 0.0 { -l.re / w } else { 0.0 },
            re: l.re,
            im: l.im,
        }
    }
}

impl Vehicle {
    /// The state matrix `A` of `ẋ = A x`, `x = [q; q̇]` over
    /// [`Vehicle::active_dofs`], from [`Vehicle::linear_system`]:
    /// `A = [0 I; −M⁻¹K −M⁻¹C]`; with the in-plane ring
    /// [`Vehicle::long_state_matrix`] (the longitudinal states after).
    pub fn state_matrix(&self) -> DMatrix<f64> {
        if self.has_in_plane() {
            return self.long_state_matrix();
        }
        let (m, c, k) = self.linear_system();
        let n = m.nrows();
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            a[(i, n + i)] = 1.0;
            for j in 0..n {
                a[(n + i, j)] = -k[(i, j)] / m[(i, i)];
                a[(n + i, n + j)] = -c[(i, j)] / m[(i, i)];
            }
        }
        a
    }

    /// The damped modes of the linearised vehicle at rest, lowest undamped
    /// frequency first: the eigenvalues of [`Vehicle::state_matrix`] (Schur
    /// decomposition), each labelled by the kinetic energy of its
    /// eigenvector's displacement part (the null vector of `A − λI`, by a
    /// complex SVD) as [`Vehicle::modes`] labels an undamped shape; the
    /// phase of a left/right pair is that of the components' real parts
    /// once the largest component is made real.
    ///
    /// Bounded like [`Vehicle::rk4_step_limit`]: a non-finite matrix or a
    /// decomposition that does not converge is [`Error::Eigen`].
    ///
    /// With the in-plane ring the belt's in-plane modes are listed too
    /// (`tyre belt fore-aft front`, `tyre belt wind-up rear`, `tyre rim spin front`; see
    /// [`Vehicle::with_in_plane`]).
    pub fn damped_modes(&self) -> Result<Vec<DampedMode>, Error> {
        if self.has_in_plane() {
            return self.long_damped_modes();
        }
        let a = self.state_matrix();
        let n2 = a.nrows();
        let n = n2 / 2;
        if !a.iter().all(|v| v.is_finite()) {
            return Err(Error::Eigen);
        }
        let eig = nalgebra::Schur::try_new(a.clone(), f64::EPSILON, 100 * 2 * n2)
            .ok_or(Error::Eigen)?
            .complex_eigenvalues();
        let (m, _, _) = self.linear_system();
        let dofs = self.active_dofs();
        let ac: DMatrix<Complex<f64>> = a.map(|v| Complex::new(v, 0.0));
        let mut out = Vec::new();
        for l in eig.iter().filter(|l| l.im >= 0.0) {
            let x = null_vector(&ac, *l, n)?;
            let big = x.iter().copied().fold(Complex::new(0.0, 0.0), |a, b| {
                if b.norm() > a.norm() { b } else { a }
            });
            if big.norm().is_nan() || big.norm() == 0.0 {
                return Err(Error::Eigen);
            }
            let phi: Vec<f64> = x.iter().map(|v| (v / big).re).collect();
            let energy: Vec<f64> = x
                .iter()
                .enumerate()
                .map(|(r, v)| m[(r, r)] * (v / big).norm_sqr())
                .collect();
            out.push(DampedMode::of(self.label_energy(&dofs, &energy, &phi), *l));
        }
        out.sort_by(|a, b| a.freq_hz.total_cmp(&b.freq_hz));
        Ok(out)
    }
}

/// The first `keep` entries of the null vector of `ac − λI`: the right
/// singular vector of its smallest singular value (the conjugate of that row
/// of Vᴴ), the eigenvector of `ac` for the eigenvalue `λ`.
pub(crate) fn null_vector(
    ac: &DMatrix<Complex<f64>>,
    l: Complex<f64>,
    keep: usize,
) -> Result<Vec<Complex<f64>>, Error> {
    let n = ac.nrows();
    let mut shifted = ac.clone();
    for i in 0..n {
        shifted[(i, i)] -= l;
    }
    let svd =
        nalgebra::SVD::try_new(shifted, false, true, f64::EPSILON, 100 * n).ok_or(Error::Eigen)?;
    let v_t = svd.v_t.ok_or(Error::Eigen)?;
    let smallest = (0..svd.singular_values.len())
        .min_by(|&i, &j| svd.singular_values[i].total_cmp(&svd.singular_values[j]))
        .ok_or(Error::Eigen)?;
    Ok((0..keep).map(|i| v_t[(smallest, i)].conj()).collect())
}
