//! The rotation of a point from the translations of a patch of FE nodes around it: a rigid
//! spider in the least-squares sense, what Nastran's RBE3 or an Abaqus distributing coupling
//! does for a reference node on a structure of solids or shells whose results have no rotations.
//!
//! **The fit.** For patch nodes at x_i (m) with translations u_i (m, per unit modal coordinate
//! or in any consistent unit), the rigid motion a + θ × (x_i − c) that fits them best, with every
//! node weighted equally, minimizes Σ |u_i − a − θ × (x_i − c)|². Taken about the patch's
//! centroid c = mean x_i, translation and rotation decouple: a = mean u_i and
//!
//! ```text
//! J θ = Σ r_i × u_i,   r_i = x_i − c,   J = Σ (|r_i|² I − r_i r_iᵀ)  (m², the patch's
//!                                                                  polar inertia of unit weights)
//! ```
//!
//! θ (rad, the small-rotation vector about +x, +y, +z, right-handed: u = θ × r) is linear in the
//! u_i and independent of where the point is: a rigid-body motion of the patch is reproduced
//! exactly, and the translation part of the motion never enters θ.
//!
//! **The dual (energy consistency).** M · θ = Σ f_i · u_i for every u with the nodal forces
//! f_i = (J⁻¹ M) × r_i ([`Spider::nodal_forces`]): they sum to zero and their moment about any
//! point is M. So a moment M (N·m) at the point does, through θ, the virtual work that this
//! self-equilibrated force set does on the patch's translations, the RBE3 distribution of a
//! moment. A point's generalized force M · θ_k in mode k is the work of those forces in the
//! mode.
//!
//! **Conditioning.** J is singular when the nodes lie on one line (a rotation about that line
//! moves none of them); a patch that cannot determine θ is a typed error
//! ([`SpiderError::Collinear`]), never a zero rotation. The check is on the ratio of J's
//! smallest to largest eigenvalue, at least [`MIN_INERTIA_RATIO`].

use std::collections::BTreeSet;

use thiserror::Error;

use super::FeMesh;
use crate::geometry::{cross, sub};

/// The least ratio of the smallest to the largest principal value of the patch's polar inertia
/// J: 10⁻⁴, the smallest radius of gyration at least 1 % of the largest. The error of θ about
/// the weak axis is the translations' error over that radius, so a patch thinner than this
/// would amplify the `.frd`'s six-digit rounding a hundredfold or more.
pub const MIN_INERTIA_RATIO: f64 = 1e-4;

/// Why a patch cannot give a rotation.
#[derive(Debug, Error, PartialEq)]
pub enum SpiderError {
    #[error("{patch}: {nodes} node(s); a spider needs at least 3 nodes not on one line")]
    TooFewNodes { patch: String, nodes: usize },
    #[error(
        "{patch}: the {nodes} nodes lie on one line or nearly (principal values of the polar \
         inertia {smallest:.3e} and {largest:.3e} m², ratio {ratio:.1e} below {MIN_INERTIA_RATIO:e}): \
         a rotation about that line moves none of them"
    )]
    Collinear {
        patch: String,
        nodes: usize,
        smallest: f64,
        largest: f64,
        ratio: f64,
    },
    #[error("{patch}: {displacements} displacements for the patch's {nodes} nodes")]
    Count {
        patch: String,
        nodes: usize,
        displacements: usize,
    },
    #[error("{patch}: node {node}'s position or displacement is not finite")]
    NotFinite { patch: String, node: usize },
}

/// A patch of nodes ready to fit rotations (module documentation).
#[derive(Clone, Debug)]
pub struct Spider {
    /// What the patch is, for messages (e.g. "point bow").
    name: String,
    /// r_i = x_i − c in m.
    arms: Vec<[f64; 3]>,
    /// J⁻¹ in m⁻².
    inverse: [[f64; 3]; 3],
}

impl Spider {
    /// The spider of the nodes at `positions` (m); `name` says what the patch is in errors.
    pub fn new(name: &str, positions: &[[f64; 3]]) -> Result<Spider, SpiderError> {
        if positions.len() < 3 {
            return Err(SpiderError::TooFewNodes {
                patch: name.to_string(),
                nodes: positions.len(),
            });
        }
        if let Some(node) = positions
            .iter()
            .position(|p| p.iter().any(|x| !x.is_finite()))
        {
            return Err(SpiderError::NotFinite {
                patch: name.to_string(),
                node,
            });
        }
        // The centroid in two passes (the mean, then the mean of what is left), so that the arms
        // sum to zero to the round-off of their own size, not of the coordinates' (~100 m on a
        // ship): a translation of the patch then gives no rotation to that precision.
        let n = positions.len() as f64;
        let mean = |points: &mut dyn Iterator<Item = [f64; 3]>| {
            points.fold([0.0; 3], |s, p| {
                [s[0] + p[0] / n, s[1] + p[1] / n, s[2] + p[2] / n]
            })
        };
        let first = mean(&mut positions.iter().copied());
        let rest = mean(&mut positions.iter().map(|&p| sub(p, first)));
        let c = [first[0] + rest[0], first[1] + rest[1], first[2] + rest[2]];
        let arms: Vec<[f64; 3]> = positions.iter().map(|&p| sub(p, c)).collect();
        let mut j = nalgebra::Matrix3::<f64>::zeros();
        for r in &arms {
            let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
            for a in 0..3 {
                for b in 0..3 {
                    j[(a, b)] += if a == b { r2 } else { 0.0 } - r[a] * r[b];
                }
            }
        }
        let eigen = j.symmetric_eigenvalues();
        let (smallest, largest) = (eigen.min(), eigen.max());
        let ratio = if largest > 0.0 {
            smallest / largest
        } else {
            0.0
        };
        if ratio < MIN_INERTIA_RATIO {
            return Err(SpiderError::Collinear {
                patch: name.to_string(),
                nodes: positions.len(),
                smallest,
                largest,
                ratio,
            });
        }
        let inverse = j
            .try_inverse()
            .expect("a symmetric matrix with positive eigenvalues is invertible");
        Ok(Spider {
            name: name.to_string(),
            arms,
            inverse: std::array::from_fn(|a| std::array::from_fn(|b| inverse[(a, b)])),
        })
    }

    /// The rotation θ (rad, or rad per unit modal coordinate) that fits the translations
    /// `displacements` (m, one per node, in the order of the positions) best.
    pub fn rotation(&self, displacements: &[[f64; 3]]) -> Result<[f64; 3], SpiderError> {
        if displacements.len() != self.arms.len() {
            return Err(SpiderError::Count {
                patch: self.name.clone(),
                nodes: self.arms.len(),
                displacements: displacements.len(),
            });
        }
        if let Some(node) = displacements
            .iter()
            .position(|u| u.iter().any(|x| !x.is_finite()))
        {
            return Err(SpiderError::NotFinite {
                patch: self.name.clone(),
                node,
            });
        }
        let mut b = [0.0; 3];
        for (r, &u) in self.arms.iter().zip(displacements) {
            let m = cross(*r, u);
            for k in 0..3 {
                b[k] += m[k];
            }
        }
        Ok(self.solve(b))
    }

    /// The nodal forces f_i = (J⁻¹ M) × r_i (N, one per node) that a moment `moment` (N·m) at the
    /// point is distributed into: Σ f_i = 0, Σ r_i × f_i = M, and Σ f_i · u_i = M · θ(u) for
    /// every set of translations u (module documentation).
    pub fn nodal_forces(&self, moment: [f64; 3]) -> Vec<[f64; 3]> {
        let phi = self.solve(moment);
        self.arms.iter().map(|&r| cross(phi, r)).collect()
    }

    /// J⁻¹ b.
    fn solve(&self, b: [f64; 3]) -> [f64; 3] {
        std::array::from_fn(|a| (0..3).map(|k| self.inverse[a][k] * b[k]).sum())
    }
}

/// The ids of the nodes of `fe`'s shells within `radius` (the mesh's length unit) of node
/// `node`, the node itself included if it is a shell's, ascending (empty if `fe` has no such
/// node): a point's patch, every node weighted equally.
pub fn patch_nodes(fe: &FeMesh, node: u64, radius: f64) -> Vec<u64> {
    let Some(centre) = fe.position(node) else {
        return Vec::new();
    };
    let mut nodes = BTreeSet::new();
    for element in fe.shells() {
        for &id in &element.nodes {
            let p = fe.position(id).expect("references are checked on reading");
            if crate::geometry::distance(p, centre) <= radius {
                nodes.insert(id);
            }
        }
    }
    nodes.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic scatter of points (a small linear congruential generator).
    fn scatter(n: usize, seed: u64) -> Vec<[f64; 3]> {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        (0..n)
            .map(|_| [10.0 * next(), 4.0 * next(), 2.0 * next()])
            .collect()
    }

    fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
    }

    /// Any rigid motion a + θ × (x − p) of the patch (p anywhere) gives back θ: exact in real
    /// arithmetic, measured within 1e-15 of |θ| = 3.7e-3.
    #[test]
    fn a_rigid_motion_gives_its_rotation() {
        for (positions, what) in [
            (scatter(20, 1), "a cloud"),
            (
                scatter(7, 2).iter().map(|p| [p[0], p[1], 0.0]).collect(),
                "a plane",
            ),
            (
                vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
                "a triangle",
            ),
        ] {
            let spider = Spider::new(what, &positions).unwrap();
            let (a, theta, p) = ([1e-2, -3e-3, 2e-2], [1e-3, -2e-3, 3e-3], [40.0, -7.0, 3.0]);
            let u: Vec<[f64; 3]> = positions
                .iter()
                .map(|&x| add(a, cross(theta, sub(x, p))))
                .collect();
            let fit = spider.rotation(&u).unwrap();
            for k in 0..3 {
                assert!(
                    (fit[k] - theta[k]).abs() < 1e-15,
                    "{what}: {fit:?} vs {theta:?}"
                );
            }
        }
    }

    /// The moment's nodal forces are self-equilibrated with moment M about any point, and their
    /// work on any translations is M · θ (the duality, to round-off).
    #[test]
    fn the_nodal_forces_are_the_dual_of_the_rotation() {
        let positions = scatter(15, 3);
        let spider = Spider::new("cloud", &positions).unwrap();
        let moment = [2.0e5, -1.0e5, 3.0e5];
        let forces = spider.nodal_forces(moment);
        let (mut sum, mut about) = ([0.0; 3], [0.0; 3]);
        let origin = [5.0, 5.0, 5.0];
        for (f, &x) in forces.iter().zip(&positions) {
            sum = add(sum, *f);
            about = add(about, cross(sub(x, origin), *f));
        }
        for k in 0..3 {
            assert!(sum[k].abs() < 1e-9 * 3e5, "resultant {sum:?}");
            assert!((about[k] - moment[k]).abs() < 1e-12 * 3e5, "{about:?}");
        }
        // Arbitrary (not rigid) translations.
        let u = scatter(15, 4);
        let theta = spider.rotation(&u).unwrap();
        let work: f64 = forces
            .iter()
            .zip(&u)
            .map(|(f, u)| f[0] * u[0] + f[1] * u[1] + f[2] * u[2])
            .sum();
        let through = moment[0] * theta[0] + moment[1] * theta[1] + moment[2] * theta[2];
        assert!(
            (work - through).abs() < 1e-12 * through.abs(),
            "{work} vs {through}"
        );
    }

    /// A patch that cannot determine θ is an error naming it, never a zero rotation.
    #[test]
    fn bad_patches_are_typed_errors() {
        let line: Vec<[f64; 3]> = (0..6).map(|i| [i as f64, 2.0 * i as f64, 0.5]).collect();
        let e = Spider::new("point bow", &line).unwrap_err();
        assert!(matches!(e, SpiderError::Collinear { nodes: 6, .. }), "{e}");
        assert!(
            e.to_string()
                .starts_with("point bow: the 6 nodes lie on one line"),
            "{e}"
        );
        // Nearly on one line: a 0.1 mm offset over 5 m is below the 1 % radius of gyration.
        let mut thin = line.clone();
        thin[2][2] += 1e-4;
        assert!(matches!(
            Spider::new("thin", &thin),
            Err(SpiderError::Collinear { .. })
        ));
        // Two nodes, or one.
        assert_eq!(
            Spider::new("pair", &line[..2]).unwrap_err(),
            SpiderError::TooFewNodes {
                patch: "pair".into(),
                nodes: 2
            }
        );
        let mut nan = scatter(5, 5);
        nan[3][1] = f64::NAN;
        assert!(matches!(
            Spider::new("nan", &nan),
            Err(SpiderError::NotFinite { node: 3, .. })
        ));
        let spider = Spider::new("cloud", &scatter(5, 6)).unwrap();
        assert!(matches!(
            spider.rotation(&[[0.0; 3]; 4]),
            Err(SpiderError::Count {
                nodes: 5,
                displacements: 4,
                ..
            })
        ));
        let mut u = vec![[0.0; 3]; 5];
        u[4][0] = f64::INFINITY;
        assert!(matches!(
            spider.rotation(&u),
            Err(SpiderError::NotFinite { node: 4, .. })
        ));
    }
}
