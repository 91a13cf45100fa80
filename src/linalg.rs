//! The small dense algebra of the modal layers (matrices of the size of the number of modes, or
//! of a beam's degrees of freedom): the symmetric-definite generalized eigenproblem, once, for
//! the wet analysis and the container ship's beam.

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
/// and x = L⁻ᵀ u. `None` if M is not positive definite. M is taken as it is (its lower
/// triangle); a caller whose M is symmetric only up to round-off symmetrizes it first.
pub(crate) fn symmetric_definite_eigen(
    k: &DMatrix<f64>,
    m: DMatrix<f64>,
) -> Option<GeneralizedEigen> {
    let n = m.nrows();
    let l = m.cholesky()?.l();
    const FACTOR: &str = "a Cholesky factor has a positive diagonal";
    let l_inv_k = l.solve_lower_triangular(k).expect(FACTOR);
    let s = l
        .solve_lower_triangular(&l_inv_k.transpose())
        .expect(FACTOR);
    let eigen = (0.5 * (&s + s.transpose())).symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let lt = l.transpose();
    let mut vectors = DMatrix::zeros(n, n);
    for (j, &i) in order.iter().enumerate() {
        let x = lt
            .solve_upper_triangular(&eigen.eigenvectors.column(i))
            .expect(FACTOR);
        vectors.set_column(j, &x);
    }
    Some(GeneralizedEigen {
        values: order.iter().map(|&i| eigen.eigenvalues[i]).collect(),
        vectors,
    })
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
