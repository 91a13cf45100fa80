//! Boundary element method for the generalized added mass at infinite frequency.
//!
//! (Interface fixed; the implementation lands with the BEM work.)

use std::fmt;
use std::sync::Arc;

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
pub fn generalized_added_mass(_model: &Model, _options: &Options) -> Result<AddedMass, BemError> {
    Err(BemError(
        "the BEM solver is not implemented yet".to_string(),
    ))
}
