//! Boundary element method for the generalized added mass at infinite frequency.
//!
//! For each dry mode r the velocity potential φ_r (per unit ṗ_r, in m²/s) solves the exterior
//! Neumann problem ∇²φ_r = 0 in the fluid, ∂φ_r/∂n = u_r·n on the wetted surface S (n out of the
//! body into the fluid), φ_r = 0 on the free surface (infinite-frequency limit, by the method of
//! images), φ_r → 0 far away. The boundary integral equation is collocated at the mesh nodes on
//! linear isoparametric quadrilaterals ([`assembly`] states it with its signs); nodes on the free
//! surface carry φ = 0 and are not collocated. Then
//!
//!   A_kr = −ρ ∫_S φ_r u_k·n dS  (kg·m²),
//!
//! the paper's eq. 16 with our outward-from-the-body normal (its n points into the body): A is
//! symmetric positive definite. The discrete A is only nearly symmetric; its asymmetry is
//! reported and its symmetric part returned.

mod assembly;
mod element;
mod kernel;
mod quadrature;
mod solve;

use std::fmt;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::DMatrix;

use crate::model::Model;

/// A sink for progress messages of long computations (the CLI prints them on stderr, the FMU
/// sends them to the master's logger).
pub type Progress = Arc<dyn Fn(&str) + Send + Sync>;

/// The linear solver for the assembled collocation system.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solver {
    /// Dense LU with partial pivoting (faer): the reference.
    DenseLu,
    /// Iterative solver for all right-hand sides together, to a relative residual.
    Iterative { relative_tolerance: f64 },
}

/// Options of [`generalized_added_mass`].
#[derive(Clone)]
pub struct Options {
    pub solver: Solver,
    pub progress: Option<Progress>,
}

impl Default for Options {
    /// GMRES to a relative residual of 1e-8, no progress messages.
    fn default() -> Options {
        Options {
            solver: Solver::Iterative {
                relative_tolerance: 1e-8,
            },
            progress: None,
        }
    }
}

/// Wall-clock times of the phases of a BEM solution, in s.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    pub assembly_s: f64,
    pub solve_s: f64,
}

/// The generalized added-mass matrix and how it was obtained.
#[derive(Clone, Debug)]
pub struct AddedMass {
    /// The symmetric part of A, M×M, in kg·m² (same mode order as the model).
    pub matrix: DMatrix<f64>,
    /// ‖A − Aᵀ‖_F / ‖A‖_F of the matrix before symmetrization: a check on the discretization.
    pub asymmetry: f64,
    pub timings: Timings,
    /// The velocity potential φ_r at every node per unit ṗ_r, in m²/s: nodes × modes
    /// (0 at nodes on the free surface).
    pub potentials: DMatrix<f64>,
    /// The free term c(ξ) of the integral equation at every node (the fluid's share of a small
    /// sphere about it: ½ on smooth surface); `None` at free-surface nodes, not collocated.
    pub free_terms: Vec<Option<f64>>,
    /// Matrix products the iterative solver used (None for dense LU).
    pub iterations: Option<usize>,
}

/// Why the BEM could not produce an added-mass matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct BemError(pub String);

impl fmt::Display for BemError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BemError {}

/// Computes the generalized added-mass matrix A of the model's dry modes in its fluid.
pub fn generalized_added_mass(model: &Model, options: &Options) -> Result<AddedMass, BemError> {
    let say = |message: &str| {
        if let Some(progress) = &options.progress {
            progress(message);
        }
    };
    let mesh = &model.mesh;
    let modes = &model.modes;
    if modes.is_empty() {
        return Err(BemError(format!(
            "model \"{}\" has no dry modes",
            model.name
        )));
    }
    if mesh.panels.is_empty() {
        return Err(BemError(format!("model \"{}\" has no panels", model.name)));
    }
    let waterline = match model.fluid.free_surface_z {
        Some(z) => mesh.nodes_on_plane(z),
        None => Vec::new(),
    };
    let mut unknown_of = vec![None; mesh.nodes.len()];
    let mut unknowns = Vec::new();
    let mut on_waterline = vec![false; mesh.nodes.len()];
    waterline.iter().for_each(|&i| on_waterline[i] = true);
    for node in 0..mesh.nodes.len() {
        if !on_waterline[node] {
            unknown_of[node] = Some(unknowns.len());
            unknowns.push(node);
        }
    }
    let (n, m) = (unknowns.len(), modes.len());
    if n == 0 {
        return Err(BemError(format!(
            "model \"{}\": every node lies on the free surface, nothing is wetted",
            model.name
        )));
    }

    say(&format!(
        "BEM: assembling {n} collocation equations over {} panels for {m} modes",
        mesh.panels.len()
    ));
    let start = Instant::now();
    let images = kernel::images(model.fluid.free_surface_z);
    let disc = assembly::Discretization::new(mesh, modes);
    let system = assembly::assemble(mesh, &disc, &images, &unknowns, &unknown_of)?;
    let moments = assembly::normal_velocity_moments(&disc, mesh.nodes.len());
    let assembly_s = start.elapsed().as_secs_f64();

    say("BEM: solving");
    let start = Instant::now();
    let (phi, iterations) = match options.solver {
        Solver::DenseLu => (solve::dense_lu(&system.matrix, &system.rhs, n, m), None),
        Solver::Iterative { relative_tolerance } => {
            let (phi, products) =
                solve::gmres(&system.matrix, &system.rhs, n, m, relative_tolerance)?;
            (phi, Some(products))
        }
    };
    let solve_s = start.elapsed().as_secs_f64();
    drop(system.matrix);

    let mut potentials = DMatrix::zeros(mesh.nodes.len(), m);
    for (u, &node) in unknowns.iter().enumerate() {
        for r in 0..m {
            potentials[(node, r)] = phi[(u, r)];
        }
    }
    if potentials.iter().any(|v| !v.is_finite()) {
        return Err(BemError(format!(
            "model \"{}\": the collocation system is singular (non-finite potentials)",
            model.name
        )));
    }
    // A_kr = −ρ Σ_j W_jk φ_jr.
    let w = DMatrix::from_row_slice(mesh.nodes.len(), m, &moments);
    let raw = -model.fluid.density * w.transpose() * &potentials;
    let symmetric = 0.5 * (&raw + raw.transpose());
    let norm = raw.norm();
    let asymmetry = if norm > 0.0 {
        (&raw - raw.transpose()).norm() / norm
    } else {
        0.0
    };
    let mut free_terms = vec![None; mesh.nodes.len()];
    for (u, &node) in unknowns.iter().enumerate() {
        free_terms[node] = Some(system.free_terms[u]);
    }
    say(&format!(
        "BEM: done (assembly {assembly_s:.2} s, solve {solve_s:.2} s, asymmetry {asymmetry:.2e})"
    ));
    Ok(AddedMass {
        matrix: symmetric,
        asymmetry,
        timings: Timings {
            assembly_s,
            solve_s,
        },
        potentials,
        free_terms,
        iterations,
    })
}
