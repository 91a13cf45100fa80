//! Hydrostatic restoring of a freely floating body: the waterplane and the displaced volume of
//! the wetted-surface mesh, the rigid-body restoring matrix from them and the mass properties,
//! and its projection on the model's rigid-body modes as a generalized stiffness matrix.
//!
//! The surface integrals use the divergence theorem on the closed surface made of the wetted
//! panels (normals out of the body) and the waterplane lid (normal +z) at the free surface z₀:
//! for f(x, y) the lid integral is ∫_wp f dA = −∫_S f n_z dS, and the volume moments are
//! ∇ = ∫_S (z − z₀) n_z dS, ∇ x_B = ∫_S x (z − z₀) n_z dS, ∇ (z_B − z₀) = ∫_S ½(z − z₀)² n_z dS.
//! On bilinear panels every integrand is a polynomial of degree ≤ 3 in each panel parameter,
//! integrated exactly by 2×2 Gauss points (3×3 are used): the values are those of the meshed
//! polyhedron, whose waterplane is the polygon of the waterline nodes.
//!
//! Restoring of a rigid body (displacement t + θ × (r − G), small rotations θ about the centre
//! of gravity G), linearized about the floating equilibrium, with x′ = x − x_G, y′ = y − y_G:
//!
//! - C₃₃ = ρ g A_wp, C₃₄ = ρ g ∫y′ dA, C₃₅ = −ρ g ∫x′ dA (heave–roll, heave–pitch);
//! - C₄₄ = ρ g (∫y′² dA + ∇ (z_B − z_G)), C₅₅ = ρ g (∫x′² dA + ∇ (z_B − z_G)),
//!   C₄₅ = −ρ g ∫x′y′ dA;
//! - surge, sway and yaw have no restoring.
//!
//! The weight is taken as the buoyancy ρ g ∇ (the body floats in equilibrium): a model whose
//! mass differs from ρ∇ by more than [`EQUILIBRIUM_TOLERANCE`] is rejected. The off-equilibrium
//! terms of a body whose G is not above B (C₄₆ = −ρ g ∇ (x_B − x_G), C₅₆) are not included; the
//! CLI reports LCB − LCG so that a user sees how far from even-keel equilibrium the model is.
//!
//! Flexible modes get no hydrostatic restoring here (rows and columns zero): the generalized
//! restoring coefficients of Bishop and Price for flexible modes (the waterplane term
//! ρ g ∫ w_r w_s dA and the pressure–normal-rotation terms) need the displacement inside the
//! waterplane and the divergence of the modes, which a surface mode shape does not carry. They
//! matter where ρ g A_wp / m is not small against ω_r², i.e. for the lowest vertical modes of
//! long, flexible hulls: for the 2-node mode of the bundled ship the waterplane term is about
//! (ω_heave,dry / ω_2-node)² ≈ 1.5 % of its stiffness (an estimate, not computed).

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector6};
use thiserror::Error;

use crate::model::{Hydrostatics, MassProperties, Mesh, Model};

/// Standard gravity g in m/s².
pub const GRAVITY: f64 = 9.80665;

/// The largest relative difference between the mass and the buoyancy ρ∇ of the wetted surface
/// accepted for `hydrostatics: true` (the restoring is linearized about the equilibrium).
pub const EQUILIBRIUM_TOLERANCE: f64 = 0.01;

/// A mode is a rigid-body motion when the least-squares rigid fit of its shape leaves a residual
/// below this fraction of the shape's norm (FE rigid-body modes are rigid to ~1e-8).
pub const RIGID_FIT_TOLERANCE: f64 = 1e-6;

/// Why the hydrostatic restoring could not be computed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum HydrostaticsError {
    #[error("hydrostatics: true needs mass_properties and a free surface")]
    Incomplete,
    /// The weight is not the buoyancy: the body does not float at this waterline.
    #[error(
        "hydrostatics: the mass {mass:.6e} kg differs from the displacement ρ∇ = \
         {displacement:.6e} kg of the wetted surface by {:+.2} % (at most {} % for a body \
         floating in equilibrium)",
        100.0 * (.mass / .displacement - 1.0),
        100.0 * EQUILIBRIUM_TOLERANCE
    )]
    NotInEquilibrium { mass: f64, displacement: f64 },
}

/// The waterplane and the displaced volume of a wetted-surface mesh, in the model's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHydrostatics {
    /// Waterplane area A_wp in m².
    pub waterplane_area: f64,
    /// First moments of the waterplane area [∫x dA, ∫y dA] in m³.
    pub waterplane_first_moments: [f64; 2],
    /// Second moments of the waterplane area [∫x² dA, ∫y² dA, ∫xy dA] in m⁴ (about the origin).
    pub waterplane_second_moments: [f64; 3],
    /// Displaced volume ∇ in m³.
    pub volume: f64,
    /// Centre of buoyancy B [x, y, z] in m.
    pub centre_of_buoyancy: [f64; 3],
}

impl SurfaceHydrostatics {
    /// The waterplane and volume of `mesh` below the free surface z = `free_surface_z` (m).
    pub fn of_mesh(mesh: &Mesh, free_surface_z: f64) -> SurfaceHydrostatics {
        let g = gauss_square_3x3();
        // Sums of ∫ f n_z dS for f = 1, x, y, x², y², xy, z', x z', y z', z'²/2 (z' = z − z₀).
        let mut s = [0.0; 10];
        for p in 0..mesh.panels.len() {
            let c = mesh.corners(p);
            for &(u, v, w) in &g {
                let n = [
                    0.25 * (1.0 - u) * (1.0 - v),
                    0.25 * (1.0 + u) * (1.0 - v),
                    0.25 * (1.0 + u) * (1.0 + v),
                    0.25 * (1.0 - u) * (1.0 + v),
                ];
                let du = [-(1.0 - v), 1.0 - v, 1.0 + v, -(1.0 + v)].map(|a| 0.25 * a);
                let dv = [-(1.0 - u), -(1.0 + u), 1.0 + u, 1.0 - u].map(|a| 0.25 * a);
                let (mut x, mut xu, mut xv) = ([0.0; 3], [0.0; 3], [0.0; 3]);
                for i in 0..4 {
                    for k in 0..3 {
                        x[k] += n[i] * c[i][k];
                        xu[k] += du[i] * c[i][k];
                        xv[k] += dv[i] * c[i][k];
                    }
                }
                // z-component of the Jacobian-scaled normal xu × xv, times the weight.
                let nz = w * (xu[0] * xv[1] - xu[1] * xv[0]);
                let z = x[2] - free_surface_z;
                let f = [
                    1.0,
                    x[0],
                    x[1],
                    x[0] * x[0],
                    x[1] * x[1],
                    x[0] * x[1],
                    z,
                    x[0] * z,
                    x[1] * z,
                    0.5 * z * z,
                ];
                for (sum, f) in s.iter_mut().zip(f) {
                    *sum += f * nz;
                }
            }
        }
        let volume = s[6];
        SurfaceHydrostatics {
            waterplane_area: -s[0],
            waterplane_first_moments: [-s[1], -s[2]],
            waterplane_second_moments: [-s[3], -s[4], -s[5]],
            volume,
            centre_of_buoyancy: [s[7] / volume, s[8] / volume, free_surface_z + s[9] / volume],
        }
    }

    /// The restoring matrix (6×6, N/m, N, N·m per rad) of the rigid body with centre of gravity
    /// `centre_of_gravity`, for the motion t + θ × (r − G) in the order (t_x, t_y, t_z, θ_x, θ_y,
    /// θ_z), in fluid of `density` (kg/m³): the formulas of the module documentation.
    pub fn rigid_body_restoring(&self, density: f64, centre_of_gravity: [f64; 3]) -> Matrix6<f64> {
        let [xg, yg, zg] = centre_of_gravity;
        let a = self.waterplane_area;
        let [sx, sy] = self.waterplane_first_moments;
        let [ixx, iyy, ixy] = self.waterplane_second_moments;
        // Moments about the vertical axis through G.
        let (sx, sy) = (sx - xg * a, sy - yg * a);
        let xx = ixx - 2.0 * xg * (sx + xg * a) + xg * xg * a;
        let yy = iyy - 2.0 * yg * (sy + yg * a) + yg * yg * a;
        let xy = ixy - xg * (sy + yg * a) - yg * (sx + xg * a) + xg * yg * a;
        let rg = density * GRAVITY;
        let lever = self.volume * (self.centre_of_buoyancy[2] - zg);
        let mut c = Matrix6::zeros();
        c[(2, 2)] = rg * a;
        c[(2, 3)] = rg * sy;
        c[(2, 4)] = -rg * sx;
        c[(3, 3)] = rg * (yy + lever);
        c[(3, 4)] = -rg * xy;
        c[(4, 4)] = rg * (xx + lever);
        for (r, k) in [(2, 3), (2, 4), (3, 4)] {
            c[(k, r)] = c[(r, k)];
        }
        c
    }
}

/// The 3×3 Gauss rule on [−1, 1]² as (u, v, weight).
fn gauss_square_3x3() -> Vec<(f64, f64, f64)> {
    let a = (0.6_f64).sqrt();
    let line = [(-a, 5.0 / 9.0), (0.0, 8.0 / 9.0), (a, 5.0 / 9.0)];
    let mut rule = Vec::with_capacity(9);
    for &(u, wu) in &line {
        for &(v, wv) in &line {
            rule.push((u, v, wu * wv));
        }
    }
    rule
}

/// The rigid-body motion (t, θ) about `centre` that a mode shape is, if it is one: the least-
/// squares fit u ≈ t + θ × (r − centre) over the nodes, accepted when the residual is below
/// [`RIGID_FIT_TOLERANCE`] of the shape's norm. `None` for a deforming (or zero) shape.
pub fn rigid_body_motion(
    nodes: &[[f64; 3]],
    shape: &[[f64; 3]],
    centre: [f64; 3],
) -> Option<Vector6<f64>> {
    let norm2: f64 = shape.iter().flatten().map(|u| u * u).sum();
    if norm2 == 0.0 || nodes.len() != shape.len() {
        return None;
    }
    let mut normal = Matrix6::zeros();
    let mut rhs = Vector6::zeros();
    let rows = |r: [f64; 3]| -> [[f64; 6]; 3] {
        // u = t + θ × r: rows of [I | −[r]×].
        [
            [1.0, 0.0, 0.0, 0.0, r[2], -r[1]],
            [0.0, 1.0, 0.0, -r[2], 0.0, r[0]],
            [0.0, 0.0, 1.0, r[1], -r[0], 0.0],
        ]
    };
    for (node, u) in nodes.iter().zip(shape) {
        let r = [
            node[0] - centre[0],
            node[1] - centre[1],
            node[2] - centre[2],
        ];
        for (row, &uk) in rows(r).iter().zip(u) {
            for i in 0..6 {
                rhs[i] += row[i] * uk;
                for j in 0..6 {
                    normal[(i, j)] += row[i] * row[j];
                }
            }
        }
    }
    let motion = normal.cholesky()?.solve(&rhs);
    let residual2: f64 = nodes
        .iter()
        .zip(shape)
        .map(|(node, u)| {
            let r = [
                node[0] - centre[0],
                node[1] - centre[1],
                node[2] - centre[2],
            ];
            rows(r)
                .iter()
                .zip(u)
                .map(|(row, &uk)| {
                    let fit: f64 = (0..6).map(|i| row[i] * motion[i]).sum();
                    (uk - fit).powi(2)
                })
                .sum::<f64>()
        })
        .sum();
    (residual2 <= RIGID_FIT_TOLERANCE * RIGID_FIT_TOLERANCE * norm2).then_some(motion)
}

/// The generalized hydrostatic stiffness matrix of the model's modes (M×M, N·m per unit
/// principal coordinates) at the model's fluid density: zero without `hydrostatics`, the given
/// matrix, or (`hydrostatics: true`) ξ_rᵀ C ξ_s between the rigid-body modes r, s (their rigid
/// motions ξ about G) and zero rows and columns for the flexible modes.
pub fn generalized_restoring(model: &Model) -> Result<DMatrix<f64>, HydrostaticsError> {
    let m = model.modes.len();
    match &model.hydrostatics {
        Hydrostatics::None => Ok(DMatrix::zeros(m, m)),
        Hydrostatics::Given(rows) => Ok(DMatrix::from_fn(m, m, |r, c| rows[r][c])),
        Hydrostatics::FromSurface => {
            let (properties, free_surface_z) =
                match (&model.mass_properties, model.fluid.free_surface_z) {
                    (Some(p), Some(z)) => (p, z),
                    _ => return Err(HydrostaticsError::Incomplete),
                };
            let surface = SurfaceHydrostatics::of_mesh(&model.mesh, free_surface_z);
            check_equilibrium(&surface, model.fluid.density, properties)?;
            let restoring =
                surface.rigid_body_restoring(model.fluid.density, properties.centre_of_gravity);
            let motions: Vec<Option<Vector6<f64>>> = model
                .modes
                .iter()
                .map(|mode| {
                    rigid_body_motion(&model.mesh.nodes, &mode.shape, properties.centre_of_gravity)
                })
                .collect();
            Ok(DMatrix::from_fn(m, m, |r, s| {
                match (&motions[r], &motions[s]) {
                    (Some(a), Some(b)) => (a.transpose() * restoring * b)[(0, 0)],
                    _ => 0.0,
                }
            }))
        }
    }
}

/// The smallest eigenvalue, relative to the largest, of the mass-normalized restoring of the
/// rigid-body modes that [`unrestored_rigid_body_modes`] counts as restoring; below it an
/// eigenvalue is round-off (measured ≤ 1e-15 relative on the bundled ship).
pub const UNRESTORED_TOLERANCE: f64 = 1e-12;

/// The rigid-body motions of `model` without hydrostatic restoring, named by the rigid-body dry
/// modes (frequency 0) that make them up: the null space N of the restoring of the rigid-body
/// modes per unit generalized mass, a_r^(−½) C_rs a_s^(−½) (eigenvalues within
/// [`UNRESTORED_TOLERANCE`] of the largest are zero), and, for each of its dim N dimensions, the
/// dry mode with the largest share P_rr of its unit motion inside N (P the projector on N; the
/// shares add up to dim N, 1 for a mode wholly without restoring), as (mode index, share) in
/// the modes' order. N does not depend on a basis, so neither does the list (the zero-frequency
/// wet modes do: any basis of their degenerate space is as good). For a floating ship: surge,
/// sway and yaw, the last less than 1 when the principal axes of inertia are tilted (its yaw
/// axis is then not vertical and pitches a little). All of them without restoring at all.
pub fn unrestored_rigid_body_modes(model: &Model) -> Result<Vec<(usize, f64)>, HydrostaticsError> {
    let restoring = generalized_restoring(model)?;
    let rigid: Vec<usize> = (0..model.modes.len())
        .filter(|&r| model.modes[r].frequency_hz == 0.0)
        .collect();
    let n = rigid.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    let scale: Vec<f64> = rigid
        .iter()
        .map(|&r| model.modes[r].generalized_mass.sqrt().recip())
        .collect();
    let block = DMatrix::from_fn(n, n, |i, j| {
        scale[i] * restoring[(rigid[i], rigid[j])] * scale[j]
    });
    let eigen = block.symmetric_eigen();
    let largest = eigen.eigenvalues.amax();
    let null: Vec<usize> = (0..n)
        .filter(|&k| eigen.eigenvalues[k].abs() <= UNRESTORED_TOLERANCE * largest)
        .collect();
    let share = |i: usize| -> f64 {
        null.iter()
            .map(|&k| eigen.eigenvectors[(i, k)].powi(2))
            .sum()
    };
    let mut by_share: Vec<(usize, f64)> = (0..n).map(|i| (i, share(i))).collect();
    by_share.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut named: Vec<(usize, f64)> = by_share[..null.len()]
        .iter()
        .map(|&(i, s)| (rigid[i], s))
        .collect();
    named.sort_by_key(|&(r, _)| r);
    Ok(named)
}

/// The weight must be the buoyancy within [`EQUILIBRIUM_TOLERANCE`].
fn check_equilibrium(
    surface: &SurfaceHydrostatics,
    density: f64,
    properties: &MassProperties,
) -> Result<(), HydrostaticsError> {
    let displacement = density * surface.volume;
    if (properties.mass / displacement - 1.0).abs() > EQUILIBRIUM_TOLERANCE {
        return Err(HydrostaticsError::NotInEquilibrium {
            mass: properties.mass,
            displacement,
        });
    }
    Ok(())
}

/// The inertia tensor of `properties` as a matrix (kg·m²).
pub fn inertia_matrix(properties: &MassProperties) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| properties.inertia[r][c])
}
