//! The small dense algebra of the modal layers (matrices of the size of the number of modes, or
//! of a beam's degrees of freedom): the symmetric-definite generalized eigenproblem, once, for
//! the wet analysis and the container ship's beam.

use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::evd::{ComputeEigenvectors, self_adjoint_evd, self_adjoint_evd_scratch};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, MatMut, MatRef, Par};
use nalgebra::DMatrix;

/// The solutions of K x = λ M x, M symmetric positive definite, K symmetric.
#[derive(Clone, Debug)]
pub(crate) struct GeneralizedEigen {
    /// λ in ascending order.
    pub values: Vec<f64>,
    /// Column j is the eigenvector of `values[j]`, scaled so that xᵀ M x = 1 (sign as the
    /// symmetric eigensolver leaves it).
    pub vectors: DMatrix<f64>,
}

/// Solves K x = λ M x: with the Cholesky factor M = L Lᵀ it is the ordinary symmetric
/// eigenproblem S u = λ u, S = L⁻¹ K L⁻ᵀ (formed by two triangular solves and symmetrized),
/// and x = L⁻ᵀ u. `None` if M is not positive definite (or if S is not finite, K being beyond
/// the range of f64 against M, where the eigensolver does not converge). M is taken as it is
/// (its lower triangle); a caller whose M is symmetric only up to round-off symmetrizes it
/// first.
///
/// The algebra is faer's (LLᵀ, triangular solves, self-adjoint eigendecomposition, sequential:
/// the matrices have the size of the number of modes or of a beam's degrees of freedom); K and
/// M are read and the eigenvectors written through faer views over the nalgebra storage.
pub(crate) fn symmetric_definite_eigen(
    k: &DMatrix<f64>,
    m: DMatrix<f64>,
) -> Option<GeneralizedEigen> {
    let n = m.nrows();
    // Every step runs sequentially (Par::Seq), not on faer's global parallelism: with the
    // number of threads the blocking changes, and with it the round-off, so the beam's mode
    // shapes (the bundled models' bytes, the FMUs' guids) would depend on the machine's cores.
    let scratch = StackReq::any_of(&[
        cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default()),
        self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::Yes, Par::Seq, Default::default()),
    ]);
    let mut buffer = MemBuffer::new(scratch);
    let stack = MemStack::new(&mut buffer);
    // L in the lower triangle (the triangular solves read only that triangle).
    let mut l = view(&m).to_owned();
    cholesky_in_place(
        l.as_mut(),
        Default::default(),
        Par::Seq,
        stack,
        Default::default(),
    )
    .ok()?;
    let l = l.as_ref();
    let mut l_inv_k = view(k).to_owned();
    solve_lower_triangular_in_place(l, l_inv_k.as_mut(), Par::Seq);
    // L⁻¹ (L⁻¹ K)ᵀ = L⁻¹ K L⁻ᵀ for symmetric K.
    let mut s = l_inv_k.transpose().to_owned();
    solve_lower_triangular_in_place(l, s.as_mut(), Par::Seq);
    let s = Mat::from_fn(n, n, |i, j| 0.5 * (s[(i, j)] + s[(j, i)]));
    // Eigenvalues in nondecreasing order (faer's guarantee), from the lower triangle.
    let mut values = faer::Col::<f64>::zeros(n);
    let mut vectors = DMatrix::zeros(n, n);
    let mut x = MatMut::from_column_major_slice_mut(vectors.as_mut_slice(), n, n);
    self_adjoint_evd(
        s.as_ref(),
        values.as_diagonal_mut(),
        Some(x.as_mut()),
        Par::Seq,
        stack,
        Default::default(),
    )
    .ok()?;
    solve_upper_triangular_in_place(l.transpose(), x, Par::Seq);
    Some(GeneralizedEigen {
        values: values.iter().copied().collect(),
        vectors,
    })
}

/// A faer view of a nalgebra matrix (both column-major).
fn view(a: &DMatrix<f64>) -> MatRef<'_, f64> {
    MatRef::from_column_major_slice(a.as_slice(), a.nrows(), a.ncols())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3×3 pair against its defining relations: K X = M X Λ, Xᵀ M X = I, λ ascending.
    #[test]
    fn solves_the_pencil_with_mass_normalized_vectors() {
        let k = DMatrix::from_row_slice(3, 3, &[4.0, -1.0, 0.0, -1.0, 3.0, -1.0, 0.0, -1.0, 2.0]);
        let m = DMatrix::from_row_slice(3, 3, &[2.0, 0.5, 0.0, 0.5, 1.0, 0.2, 0.0, 0.2, 1.5]);
        let eigen = symmetric_definite_eigen(&k, m.clone()).unwrap();
        assert!(eigen.values.windows(2).all(|w| w[0] <= w[1]));
        let x = &eigen.vectors;
        let lambda = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(eigen.values.clone()));
        assert!((&k * x - &m * x * lambda).norm() < 1e-13);
        assert!((x.transpose() * &m * x - DMatrix::identity(3, 3)).norm() < 1e-13);
    }

    #[test]
    fn an_indefinite_mass_has_no_solution() {
        let m = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 1.0, 0.0]);
        assert!(symmetric_definite_eigen(&DMatrix::identity(2, 2), m).is_none());
    }
}
