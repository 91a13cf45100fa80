//! The rigid-body mass properties of the floating structure and the model's hydrostatic
//! restoring option.

use serde::{Deserialize, Serialize};

use super::Invalid;

/// Mass, centre of gravity and inertia tensor of the whole floating structure (hull, cargo,
/// ballast: everything that moves with it), in the model's axes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassProperties {
    /// Total mass m in kg (> 0).
    pub mass: f64,
    /// Centre of gravity G [x, y, z] in m.
    pub centre_of_gravity: [f64; 3],
    /// Inertia tensor about G in kg·m², rows and columns x, y, z: the diagonal ∫(y² + z²) dm, …,
    /// the off-diagonal the negated products, I_xz = −∫(x − x_G)(z − z_G) dm. Symmetric and
    /// positive definite, with each principal moment at most the sum of the other two.
    pub inertia: [[f64; 3]; 3],
}

impl MassProperties {
    /// Checks the invariants above.
    pub fn check(&self) -> Result<(), Invalid> {
        if !(self.mass.is_finite() && self.mass > 0.0) {
            return Err(Invalid::Mass { mass: self.mass });
        }
        if self.centre_of_gravity.iter().any(|x| !x.is_finite()) {
            return Err(Invalid::CentreOfGravity {
                position: self.centre_of_gravity,
            });
        }
        let i = &self.inertia;
        for (r, row) in i.iter().enumerate() {
            if let Some(c) = row.iter().position(|x| !x.is_finite()) {
                return Err(Invalid::InertiaNotFinite {
                    row: r + 1,
                    column: c + 1,
                    value: row[c],
                });
            }
        }
        let scale = i[0][0].abs().max(i[1][1].abs()).max(i[2][2].abs());
        for (r, c) in [(0, 1), (0, 2), (1, 2)] {
            if (i[r][c] - i[c][r]).abs() > 1e-12 * scale {
                return Err(Invalid::InertiaNotSymmetric {
                    row: r + 1,
                    column: c + 1,
                    value: i[r][c],
                    transposed: i[c][r],
                });
            }
        }
        let moments = self.principal_axes().0;
        if moments.iter().any(|&m| m <= 0.0) {
            return Err(Invalid::InertiaNotPositive { moments });
        }
        for k in 0..3 {
            let others = moments[(k + 1) % 3] + moments[(k + 2) % 3];
            if moments[k] > others * (1.0 + 1e-9) {
                return Err(Invalid::InertiaTriangle {
                    moment: moments[k],
                    others,
                });
            }
        }
        Ok(())
    }

    /// The principal moments of inertia about G (kg·m²) and their axes (unit vectors, in the
    /// model's axes), ordered so that axis k is the one nearest the coordinate axis k (x, y, z)
    /// and points to its positive side. With a diagonal tensor the axes are exactly x, y and z.
    pub fn principal_axes(&self) -> ([f64; 3], [[f64; 3]; 3]) {
        let i = &self.inertia;
        if i[0][1] == 0.0 && i[0][2] == 0.0 && i[1][2] == 0.0 {
            let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            return ([i[0][0], i[1][1], i[2][2]], axes);
        }
        let tensor = nalgebra::Matrix3::from_fn(|r, c| 0.5 * (i[r][c] + i[c][r]));
        let eigen = tensor.symmetric_eigen();
        let mut moments = [0.0; 3];
        let mut axes = [[0.0; 3]; 3];
        let mut taken = [false; 3];
        // Assign to x, y, z in turn the unassigned eigenvector with the largest component there.
        for k in 0..3 {
            let best = (0..3)
                .filter(|&e| !taken[e])
                .max_by(|&a, &b| {
                    eigen.eigenvectors[(k, a)]
                        .abs()
                        .total_cmp(&eigen.eigenvectors[(k, b)].abs())
                })
                .expect("three eigenvectors for three axes");
            taken[best] = true;
            let sign = eigen.eigenvectors[(k, best)].signum();
            moments[k] = eigen.eigenvalues[best];
            for (c, axis) in axes[k].iter_mut().enumerate() {
                *axis = sign * eigen.eigenvectors[(c, best)];
            }
        }
        (moments, axes)
    }
}

/// The hydrostatic restoring of the model (the `hydrostatics` field of the model file).
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Hydrostatics {
    /// No restoring (`false` or no field): rigid-body modes keep zero stiffness.
    #[default]
    None,
    /// `true`: computed from the wetted surface and the mass properties for the rigid-body modes
    /// (see `crate::hydrostatics`).
    FromSurface,
    /// A given generalized hydrostatic stiffness matrix (M×M, N·m, symmetric) at the model's
    /// fluid density, added to the dry stiffness.
    Given(Vec<Vec<f64>>),
}

/// How [`Hydrostatics`] is written in the model file: `true`, `false` or a matrix.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub(super) enum HydrostaticsField {
    Flag(bool),
    Matrix(Vec<Vec<f64>>),
}

impl From<HydrostaticsField> for Hydrostatics {
    fn from(field: HydrostaticsField) -> Hydrostatics {
        match field {
            HydrostaticsField::Flag(false) => Hydrostatics::None,
            HydrostaticsField::Flag(true) => Hydrostatics::FromSurface,
            HydrostaticsField::Matrix(m) => Hydrostatics::Given(m),
        }
    }
}

impl Hydrostatics {
    /// The field to write: none for [`Hydrostatics::None`], so that models without restoring are
    /// written as before.
    pub(super) fn field(&self) -> Option<HydrostaticsField> {
        match self {
            Hydrostatics::None => None,
            Hydrostatics::FromSurface => Some(HydrostaticsField::Flag(true)),
            Hydrostatics::Given(m) => Some(HydrostaticsField::Matrix(m.clone())),
        }
    }
}
