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
mod symmetry;

use std::fmt;
use std::sync::Arc;
use std::time::Instant;

use nalgebra::DMatrix;

use crate::model::{DryMode, Mesh, Model};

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
    /// Solve a mesh symmetric in y as two half-size problems (the result is the same to the
    /// solver tolerance; false forces the full system, e.g. to check that).
    pub use_symmetry: bool,
}

impl Default for Options {
    /// GMRES to a relative residual of 1e-8, no progress messages, symmetry used.
    fn default() -> Options {
        Options {
            solver: Solver::Iterative {
                relative_tolerance: 1e-8,
            },
            progress: None,
            use_symmetry: true,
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
    /// True if the mesh was found symmetric in y and solved as two half-size problems.
    pub symmetry_used: bool,
    /// Matrix products the iterative solver used, summed over the two half-size problems of a
    /// symmetric mesh (None for dense LU).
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
///
/// A mesh symmetric in y (port/starboard) is solved as two half-size problems, the parts of the
/// modes symmetric and antisymmetric in y (unless `options.use_symmetry` is false).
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
    if let Solver::Iterative { relative_tolerance } = options.solver {
        if !(relative_tolerance > 0.0 && relative_tolerance < 1.0) {
            return Err(BemError(format!(
                "the iterative solver's relative tolerance must lie in (0, 1), not \
                 {relative_tolerance:e}"
            )));
        }
    }
    let free_surface_z = model.fluid.free_surface_z;
    let mut on_free_surface = vec![false; mesh.nodes.len()];
    if let Some(z) = free_surface_z {
        mesh.nodes_on_plane(z)
            .into_iter()
            .for_each(|i| on_free_surface[i] = true);
    }
    let m = modes.len();
    let mirror = if options.use_symmetry {
        symmetry::detect(mesh)
    } else {
        None
    };

    // One problem (the full one, or one parity of the symmetric one): its surface, modes,
    // images and the nodes whose potential it solves for.
    struct Problem {
        mesh: Mesh,
        modes: Vec<DryMode>,
        images: Vec<kernel::Image>,
        unknowns: Vec<usize>,
        parity: f64,
    }
    let problems: Vec<Problem> = match &mirror {
        None => vec![Problem {
            mesh: mesh.clone(),
            modes: modes.clone(),
            images: kernel::images(free_surface_z, None),
            unknowns: (0..mesh.nodes.len())
                .filter(|&i| !on_free_surface[i])
                .collect(),
            parity: 1.0,
        }],
        Some(mirror) => [1.0, -1.0]
            .map(|parity| {
                let half = Mesh {
                    nodes: mesh.nodes.clone(),
                    panels: mirror.half_panels.iter().map(|&p| mesh.panels[p]).collect(),
                };
                let mut used = vec![false; mesh.nodes.len()];
                half.panels.iter().flatten().for_each(|&n| used[n] = true);
                // The antisymmetric part vanishes on the plane y = 0: not an unknown there.
                let unknowns = (0..mesh.nodes.len())
                    .filter(|&i| used[i] && !on_free_surface[i])
                    .filter(|&i| parity > 0.0 || mirror.node[i] != i)
                    .collect();
                Problem {
                    mesh: half,
                    modes: mirror.modes_with_parity(modes, parity),
                    images: kernel::images(free_surface_z, Some(parity)),
                    unknowns,
                    parity,
                }
            })
            .into(),
    };

    let mut potentials = DMatrix::<f64>::zeros(mesh.nodes.len(), m);
    let mut free_terms = vec![None; mesh.nodes.len()];
    let mut timings = Timings::default();
    let mut iterations = None;
    for problem in &problems {
        let n = problem.unknowns.len();
        if n == 0 {
            continue;
        }
        let mut unknown_of = vec![None; mesh.nodes.len()];
        for (u, &node) in problem.unknowns.iter().enumerate() {
            unknown_of[node] = Some(u);
        }
        say(&format!(
            "BEM: assembling {n} collocation equations over {} panels for {m} modes{}",
            problem.mesh.panels.len(),
            match (&mirror, problem.parity > 0.0) {
                (None, _) => "",
                (Some(_), true) => " (symmetric part)",
                (Some(_), false) => " (antisymmetric part)",
            }
        ));
        let start = Instant::now();
        let disc = assembly::Discretization::new(&problem.mesh, &problem.modes);
        let system = assembly::assemble(
            &problem.mesh,
            &disc,
            &problem.images,
            &problem.unknowns,
            &unknown_of,
        )?;
        timings.assembly_s += start.elapsed().as_secs_f64();

        say("BEM: solving");
        let start = Instant::now();
        let phi = match options.solver {
            Solver::DenseLu => solve::dense_lu(&system.matrix, &system.rhs, n, m),
            Solver::Iterative { relative_tolerance } => {
                let (phi, products) =
                    solve::gmres(&system.matrix, &system.rhs, n, m, relative_tolerance)?;
                iterations = Some(iterations.unwrap_or(0) + products);
                phi
            }
        };
        timings.solve_s += start.elapsed().as_secs_f64();
        for (u, &node) in problem.unknowns.iter().enumerate() {
            let image = mirror.as_ref().map_or(node, |mirror| mirror.node[node]);
            for r in 0..m {
                potentials[(node, r)] += phi[(u, r)];
                if image != node {
                    potentials[(image, r)] += problem.parity * phi[(u, r)];
                }
            }
            if problem.parity > 0.0 {
                free_terms[node] = Some(system.free_terms[u]);
                free_terms[image] = Some(system.free_terms[u]);
            }
        }
    }
    if potentials.iter().any(|v| !v.is_finite()) {
        return Err(BemError(format!(
            "model \"{}\": the collocation system is singular (non-finite potentials)",
            model.name
        )));
    }

    // A_kr = −ρ Σ_j W_jk φ_jr.
    let start = Instant::now();
    let moments = assembly::normal_velocity_moments(mesh, modes);
    let w = DMatrix::from_row_slice(mesh.nodes.len(), m, &moments);
    let raw = -model.fluid.density * w.transpose() * &potentials;
    timings.assembly_s += start.elapsed().as_secs_f64();
    let symmetric = 0.5 * (&raw + raw.transpose());
    let norm = raw.norm();
    let asymmetry = if norm > 0.0 {
        (&raw - raw.transpose()).norm() / norm
    } else {
        0.0
    };
    say(&format!(
        "BEM: done (assembly {:.2} s, solve {:.2} s, asymmetry {asymmetry:.2e})",
        timings.assembly_s, timings.solve_s
    ));
    Ok(AddedMass {
        matrix: symmetric,
        asymmetry,
        timings,
        potentials,
        free_terms,
        symmetry_used: mirror.is_some(),
        iterations,
    })
}
