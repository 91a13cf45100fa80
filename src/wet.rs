//! Wet analysis: the wet frequencies and mode shapes from [c − ω²(a + A)] p = 0 (paper eq. 18–19).
//!
//! a is the diagonal matrix of dry generalized masses (kg·m²), c the generalized stiffness (N·m):
//! diagonal from the dry frequencies, or a full symmetric matrix when the hydrostatic restoring
//! of a floating body is added to it ([`analyze_with_stiffness`]), A the generalized added mass
//! (kg·m²). Because a + A is
//! symmetric positive definite and c is symmetric positive semi-definite, the problem is a
//! symmetric-definite generalized eigenproblem: with the Cholesky factor a + A = L Lᵀ it becomes
//! the ordinary symmetric eigenproblem (L⁻¹ c L⁻ᵀ) v = ω² v, and p = L⁻ᵀ v.

use nalgebra::DMatrix;
use thiserror::Error;

use crate::hydrostatics::HydrostaticsError;
use crate::linalg;
use crate::model::{DryMode, Model};

/// The dry mode that contributes most to a wet mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DominantMode {
    /// Index (0-based) of the dry mode.
    pub dry_mode: usize,
    /// Its share of the wet mode, 0..1: a_r p_r² / Σ_s a_s p_s², the fraction of the wet mode's
    /// dry-structure kinetic energy carried by dry mode r.
    pub share: f64,
}

/// The wet modes of a structure.
#[derive(Clone, Debug)]
pub struct WetAnalysis {
    /// Wet natural frequencies in Hz, ascending (0 for a rigid-body mode).
    pub frequencies_hz: Vec<f64>,
    /// M×M: column j is wet mode j in dry principal coordinates, normalized so that
    /// Φᵀ(a + A)Φ = I and Φᵀ c Φ = diag(ω_j²); the sign makes the largest-share entry positive.
    pub modes: DMatrix<f64>,
    /// For each wet mode, its dominant dry mode.
    pub dominant: Vec<DominantMode>,
    /// The total generalized mass a + A (M×M, kg·m², its symmetric part) the modes are
    /// normalized with.
    pub total_mass: DMatrix<f64>,
}

/// Why the wet analysis failed. Modes are numbered from 1.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum WetError {
    #[error(
        "inconsistent sizes: {masses} generalized masses, {stiffnesses} stiffnesses, added mass \
         {}×{}",
        .added_mass.0,
        .added_mass.1
    )]
    Sizes {
        masses: usize,
        stiffnesses: usize,
        added_mass: (usize, usize),
    },
    #[error("no modes")]
    NoModes,
    #[error("mode {mode}: generalized mass {mass} is not positive")]
    Mass { mode: usize, mass: f64 },
    #[error("mode {mode}: generalized stiffness {stiffness} is negative or not finite")]
    Stiffness { mode: usize, stiffness: f64 },
    #[error("the added-mass matrix has non-finite entries")]
    NonFiniteAddedMass,
    #[error("the total generalized mass a + A is not positive definite")]
    NotPositiveDefinite,
    #[error(
        "wet mode {mode} has ω² = {omega_squared} < 0: the stiffness is not positive semi-definite"
    )]
    NegativeStiffness { mode: usize, omega_squared: f64 },
    #[error(
        "inconsistent sizes: {masses} generalized masses, stiffness {}×{}, added mass {}×{}",
        .stiffness.0,
        .stiffness.1,
        .added_mass.0,
        .added_mass.1
    )]
    MatrixSizes {
        masses: usize,
        stiffness: (usize, usize),
        added_mass: (usize, usize),
    },
    #[error("the stiffness matrix has non-finite entries")]
    NonFiniteStiffness,
    /// `row` and `column` are 1-based.
    #[error(
        "the stiffness matrix is not symmetric: entry ({row}, {column}) is {value} but \
         ({column}, {row}) is {transposed}"
    )]
    AsymmetricStiffness {
        row: usize,
        column: usize,
        value: f64,
        transposed: f64,
    },
    #[error(transparent)]
    Hydrostatics(#[from] HydrostaticsError),
}

/// An ω² below this fraction of the largest is a zero root (round-off of the eigensolver, about
/// 1e-16 relative, amplified by the condition of a + A).
const ZERO_ROOT: f64 = 1e-12;

/// Solves c p = ω² (a + A) p for the wet frequencies and modes.
///
/// `generalized_masses` a_r > 0 (kg·m²), `generalized_stiffnesses` c_r ≥ 0 (N·m), `added_mass`
/// A (M×M, kg·m², symmetric). Rigid-body modes (c_r = 0) give wet modes of frequency 0.
pub fn analyze(
    generalized_masses: &[f64],
    generalized_stiffnesses: &[f64],
    added_mass: &DMatrix<f64>,
) -> Result<WetAnalysis, WetError> {
    let m = generalized_masses.len();
    if generalized_stiffnesses.len() != m || added_mass.nrows() != m || added_mass.ncols() != m {
        return Err(WetError::Sizes {
            masses: m,
            stiffnesses: generalized_stiffnesses.len(),
            added_mass: added_mass.shape(),
        });
    }
    for (r, &c) in generalized_stiffnesses.iter().enumerate() {
        if !(c.is_finite() && c >= 0.0) {
            return Err(WetError::Stiffness {
                mode: r + 1,
                stiffness: c,
            });
        }
    }
    let stiffness = DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(
        generalized_stiffnesses,
    ));
    analyze_with_stiffness(generalized_masses, &stiffness, added_mass)
}

/// The wet analysis of a model with its added mass A (kg·m², M×M at the model's density): the
/// stiffness is the dry stiffness plus the model's hydrostatic restoring
/// ([`crate::hydrostatics::generalized_restoring`]).
pub fn analyze_model(model: &Model, added_mass: &DMatrix<f64>) -> Result<WetAnalysis, WetError> {
    let mut stiffness = crate::hydrostatics::generalized_restoring(model)?;
    for (r, c) in model.generalized_stiffnesses().into_iter().enumerate() {
        stiffness[(r, r)] += c;
    }
    analyze_with_stiffness(&model.generalized_masses(), &stiffness, added_mass)
}

/// Solves c p = ω² (a + A) p with a full symmetric generalized stiffness c (M×M, N·m), e.g. the
/// dry stiffness plus the hydrostatic restoring: c must be positive semi-definite (a floating
/// body that capsizes, with a negative metacentric height, is an error naming the wet mode).
pub fn analyze_with_stiffness(
    generalized_masses: &[f64],
    stiffness: &DMatrix<f64>,
    added_mass: &DMatrix<f64>,
) -> Result<WetAnalysis, WetError> {
    let m = generalized_masses.len();
    if stiffness.shape() != (m, m) || added_mass.shape() != (m, m) {
        return Err(WetError::MatrixSizes {
            masses: m,
            stiffness: stiffness.shape(),
            added_mass: added_mass.shape(),
        });
    }
    if m == 0 {
        return Err(WetError::NoModes);
    }
    for (r, &a) in generalized_masses.iter().enumerate() {
        if !(a.is_finite() && a > 0.0) {
            return Err(WetError::Mass {
                mode: r + 1,
                mass: a,
            });
        }
    }
    if stiffness.iter().any(|x| !x.is_finite()) {
        return Err(WetError::NonFiniteStiffness);
    }
    let scale = stiffness.amax();
    for r in 0..m {
        for c in r + 1..m {
            if (stiffness[(r, c)] - stiffness[(c, r)]).abs() > 1e-12 * scale {
                return Err(WetError::AsymmetricStiffness {
                    row: r + 1,
                    column: c + 1,
                    value: stiffness[(r, c)],
                    transposed: stiffness[(c, r)],
                });
            }
        }
    }
    if added_mass.iter().any(|x| !x.is_finite()) {
        return Err(WetError::NonFiniteAddedMass);
    }

    let mut total_mass = added_mass.clone();
    for r in 0..m {
        total_mass[(r, r)] += generalized_masses[r];
    }
    // Only the symmetric part is meaningful (A is symmetric up to discretization error).
    let total_mass = (&total_mass + total_mass.transpose()) * 0.5;
    let eigen = linalg::symmetric_definite_eigen(stiffness, total_mass.clone())
        .ok_or(WetError::NotPositiveDefinite)?;
    let largest = eigen
        .values
        .iter()
        .fold(0.0_f64, |a, v| a.max(v.abs()))
        .max(f64::MIN_POSITIVE);

    let mut modes = DMatrix::zeros(m, m);
    let mut frequencies_hz = Vec::with_capacity(m);
    let mut dominant = Vec::with_capacity(m);
    for (j, &lambda) in eigen.values.iter().enumerate() {
        // c is positive semi-definite, so ω² ≥ 0 exactly; a negative value is round-off of a
        // rigid-body mode and is only accepted at that size.
        if lambda < -1e-9 * largest {
            return Err(WetError::NegativeStiffness {
                mode: j + 1,
                omega_squared: lambda,
            });
        }
        // Within round-off of the largest (the eigensolver's noise on a zero root of a full
        // stiffness matrix) ω² is zero: a rigid-body mode without restoring.
        let lambda = if lambda <= ZERO_ROOT * largest {
            0.0
        } else {
            lambda
        };
        frequencies_hz.push(lambda.sqrt() / (2.0 * std::f64::consts::PI));
        let mut p = eigen.vectors.column(j).into_owned();
        let energy: Vec<f64> = (0..m)
            .map(|r| generalized_masses[r] * p[r] * p[r])
            .collect();
        let total: f64 = energy.iter().sum();
        let (dry_mode, top) =
            energy
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |best, (r, &e)| {
                    if e > best.1 { (r, e) } else { best }
                });
        if p[dry_mode] < 0.0 {
            p = -p;
        }
        modes.set_column(j, &p);
        dominant.push(DominantMode {
            dry_mode,
            share: top / total,
        });
    }
    Ok(WetAnalysis {
        frequencies_hz,
        modes,
        dominant,
        total_mass,
    })
}

/// The share of each wet mode carried by the rigid-body dry modes (those of frequency 0), 0..1:
/// Σ_rigid a_r p_r² / Σ_s a_s p_s², the fraction of its dry-structure kinetic energy in
/// rigid-body motion. A wet mode with a share above ½ is rigid-body dominated.
pub fn rigid_body_shares(
    generalized_masses: &[f64],
    rigid: &[bool],
    analysis: &WetAnalysis,
) -> Vec<f64> {
    (0..analysis.modes.ncols())
        .map(|j| {
            let energy = |r: usize| generalized_masses[r] * analysis.modes[(r, j)].powi(2);
            let total: f64 = (0..generalized_masses.len()).map(energy).sum();
            let in_rigid: f64 = (0..generalized_masses.len())
                .filter(|&r| rigid[r])
                .map(energy)
                .sum();
            in_rigid / total
        })
        .collect()
}

/// The wet mode shapes on the mesh nodes (eq. 19): ū_j = Σ_r u_r Φ_rj, in m per unit wet
/// coordinate, one Vec per wet mode in the order of `analysis`.
pub fn wet_mode_shapes(dry_modes: &[DryMode], analysis: &WetAnalysis) -> Vec<Vec<[f64; 3]>> {
    let nodes = dry_modes.first().map_or(0, |mode| mode.shape.len());
    (0..analysis.modes.ncols())
        .map(|j| {
            let mut shape = vec![[0.0; 3]; nodes];
            for (r, mode) in dry_modes.iter().enumerate() {
                let weight = analysis.modes[(r, j)];
                for (out, u) in shape.iter_mut().zip(&mode.shape) {
                    for k in 0..3 {
                        out[k] += weight * u[k];
                    }
                }
            }
            shape
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

    #[test]
    fn without_added_mass_the_wet_modes_are_the_dry_modes() {
        let a = [2.0, 1.0, 4.0];
        let f = [3.0, 1.0, 2.0];
        let c: Vec<f64> = a
            .iter()
            .zip(&f)
            .map(|(a, f)| a * (TWO_PI * f).powi(2))
            .collect();
        let wet = analyze(&a, &c, &DMatrix::zeros(3, 3)).unwrap();
        for (got, want) in wet.frequencies_hz.iter().zip([1.0, 2.0, 3.0]) {
            assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
        }
        let dry_order = [1, 2, 0];
        for (j, d) in wet.dominant.iter().enumerate() {
            assert_eq!(d.dry_mode, dry_order[j]);
            assert!((d.share - 1.0).abs() < 1e-12);
            // Mass-normalized: p = 1/√a_r, positive.
            let p = wet.modes[(dry_order[j], j)];
            assert!((p - 1.0 / a[dry_order[j]].sqrt()).abs() < 1e-12);
        }
    }

    /// Two modes coupled by added mass: compare with the closed-form 2×2 determinant roots and
    /// check both orthogonality relations.
    #[test]
    fn coupled_two_mode_system_matches_the_characteristic_equation() {
        let a = [1000.0, 1500.0];
        let c = [4.0e4, 2.5e5];
        let added = DMatrix::from_row_slice(2, 2, &[800.0, 300.0, 300.0, 600.0]);
        let wet = analyze(&a, &c, &added).unwrap();
        // det(c − λ m) = 0 with m = a + A: m11 m22 − m12² λ² − (c1 m22 + c2 m11) λ + c1 c2 = 0.
        let (m11, m22, m12) = (a[0] + 800.0, a[1] + 600.0, 300.0);
        let qa = m11 * m22 - m12 * m12;
        let qb = -(c[0] * m22 + c[1] * m11);
        let qc = c[0] * c[1];
        let disc = (qb * qb - 4.0 * qa * qc).sqrt();
        let roots = [(-qb - disc) / (2.0 * qa), (-qb + disc) / (2.0 * qa)];
        for (j, lambda) in roots.iter().enumerate() {
            let f = lambda.sqrt() / TWO_PI;
            assert!((wet.frequencies_hz[j] - f).abs() < 1e-12 * f);
        }
        let total = DMatrix::from_row_slice(2, 2, &[m11, m12, m12, m22]);
        let mass = wet.modes.transpose() * &total * &wet.modes;
        let stiff = wet.modes.transpose()
            * DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&c))
            * &wet.modes;
        for i in 0..2 {
            for j in 0..2 {
                let want_mass = if i == j { 1.0 } else { 0.0 };
                assert!((mass[(i, j)] - want_mass).abs() < 1e-12);
                let want_stiff = if i == j { roots[i] } else { 0.0 };
                assert!((stiff[(i, j)] - want_stiff).abs() < 1e-9 * roots[1]);
            }
        }
    }

    #[test]
    fn a_rigid_body_mode_has_zero_wet_frequency() {
        let a = [1.0, 1.0];
        let c = [0.0, (TWO_PI * 2.0).powi(2)];
        let added = DMatrix::from_row_slice(2, 2, &[0.5, 0.2, 0.2, 0.5]);
        let wet = analyze(&a, &c, &added).unwrap();
        assert_eq!(wet.frequencies_hz[0], 0.0);
        assert!(wet.frequencies_hz[1] < 2.0 && wet.frequencies_hz[1] > 1.0);
    }

    #[test]
    fn an_indefinite_total_mass_is_rejected() {
        let added = DMatrix::from_row_slice(2, 2, &[0.0, 5.0, 5.0, 0.0]);
        let err = analyze(&[1.0, 1.0], &[1.0, 1.0], &added).unwrap_err();
        assert_eq!(err, WetError::NotPositiveDefinite);
        assert!(err.to_string().contains("not positive definite"), "{err}");
    }

    #[test]
    fn wet_shapes_combine_dry_shapes() {
        let dry = |name: &str, u: f64| DryMode {
            name: name.to_string(),
            frequency_hz: 1.0,
            generalized_mass: 1.0,
            shape: vec![[u, 0.0, 1.0]],
        };
        let modes = [dry("a", 1.0), dry("b", -1.0)];
        let analysis = WetAnalysis {
            frequencies_hz: vec![1.0],
            modes: DMatrix::from_column_slice(2, 1, &[0.5, 0.25]),
            dominant: vec![DominantMode {
                dry_mode: 0,
                share: 0.8,
            }],
            // a = I (the dry masses above), A = 0; the shapes do not use it.
            total_mass: DMatrix::identity(2, 2),
        };
        let shapes = wet_mode_shapes(&modes, &analysis);
        assert_eq!(shapes, vec![vec![[0.25, 0.0, 0.75]]]);
    }
}
