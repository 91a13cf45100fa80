//! The beam's dry modes as 3-D displacements of the wetted-surface nodes.
//!
//! Every node at (x, y, z) of a loading condition's mesh (z = ζ − T) gets the displacement of
//! the beam section through it, [`SectionMotion::displacement`](super::beam::SectionMotion) at
//! height ζ = z + T above the keel: translation, rotation about the neutral axes and twist about
//! the shear centre. Vertical modes are then exactly port/starboard symmetric and lateral ones
//! exactly antisymmetric, as the BEM's symmetry expects.
//!
//! Scaling as in the paper: every mode has the generalized mass a_r = xᵀ M x = 1 t·m²
//! ([`GENERALIZED_MASS`]) in the beam's mass matrix, so the principal coordinate p_r is
//! dimensionless and the shapes are in m per unit p_r.

use super::beam::{Beam, BeamMode};
use crate::model::{DryMode, Mesh};

/// The generalized mass of every mode in kg·m² (1 t·m², the paper's scaling).
pub const GENERALIZED_MASS: f64 = 1000.0;
/// The number of flexible dry modes kept (the paper uses 12).
pub const MODE_COUNT: usize = 12;

/// The model's dry modes: each beam mode evaluated at every mesh node of the condition with
/// draught T (m).
pub fn dry_modes(beam: &Beam, modes: &[BeamMode], mesh: &Mesh, draught: f64) -> Vec<DryMode> {
    modes
        .iter()
        .map(|mode| DryMode {
            name: mode.name.clone(),
            frequency_hz: mode.frequency_hz,
            generalized_mass: mode.generalized_mass,
            shape: mesh
                .nodes
                .iter()
                .map(|&[x, y, z]| {
                    beam.section_motion(mode, x)
                        .displacement(&beam.structure, y, z + draught)
                })
                .collect(),
        })
        .collect()
}
