//! Dry (in vacuo) modes of the structure, as a structural FE model gives them.

use serde::{Deserialize, Serialize};

/// One dry mode r: natural frequency, generalized mass and the displacement of every mesh node.
///
/// The shape is scaled so that its generalized mass is `generalized_mass`: the principal
/// coordinate p_r is dimensionless and a_r is in kg·m².
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DryMode {
    /// A name from the mode's character, e.g. "2-node vertical bending". Unique in a model.
    pub name: String,
    /// Dry natural frequency f_r in Hz; 0 for a rigid-body mode.
    pub frequency_hz: f64,
    /// Generalized mass a_r in kg·m² (> 0).
    pub generalized_mass: f64,
    /// Displacement u_r of every mesh node [ux, uy, uz] in m per unit p_r, in node order.
    pub shape: Vec<[f64; 3]>,
}

impl DryMode {
    /// Dry natural circular frequency ω_r = 2π f_r in rad/s.
    pub fn circular_frequency(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.frequency_hz
    }

    /// Generalized stiffness c_r = ω_r² a_r in N·m (kg·m²/s²).
    pub fn generalized_stiffness(&self) -> f64 {
        self.circular_frequency().powi(2) * self.generalized_mass
    }
}
