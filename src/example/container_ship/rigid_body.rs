//! The ship's rigid-body mass properties from the beam's own mass matrices, and the beam's
//! rigid-body motions, for the six rigid-body modes of the floating ship.
//!
//! The beam carries the masses of the loading condition with the kinetic energy ½∫|u̇|² dm of
//! its plane-section kinematics ([`super::beam`]). Its rigid-body motions are exact there:
//! heave (w = 1), pitch about the transverse axis at (x_c, ζ_NA) (w = −(x − x_c), θ_v = −1),
//! sway (v = 1), yaw about the vertical axis at x_c (v = x − x_c, φ_h = 1) and roll about the
//! axis at height ζ_G (θ = 1, v = ζ_G − ζ_S). The mass properties are read off the beam's mass
//! matrices M with these motions x: m = x_heaveᵀ M x_heave, the centre of gravity from the
//! couplings of heave with pitch and of sway with twist, the moments of inertia about G and the
//! product I_xz from the roll and yaw motions. So the rigid-body modes built from them are
//! mass-orthogonal to the beam's flexible modes (free–free eigenvectors of K x = λ M x, orthogonal
//! in M to K's null space) to round-off.
//!
//! Surge is the one rigid-body motion the beam has no degree of freedom for (it has no axial
//! displacement), and the pitch about G is the beam's pitch about the neutral-axis height plus
//! a surge of (ζ_NA − ζ_G) per rad: the model's surge and pitch modes are assumed orthogonal to
//! the flexible modes, as the beam, with no axial inertia of its neutral axis, implies.

use nalgebra::DVector;

use super::beam::{Beam, Family};
use crate::model::MassProperties;

/// The beam's rigid-body motions about G: heave, pitch (about the neutral-axis height), sway,
/// roll and yaw, each as its family and degrees of freedom (1 m or 1 rad per unit).
#[derive(Clone, Debug)]
pub struct BeamRigidMotions {
    pub heave: DVector<f64>,
    pub pitch: DVector<f64>,
    pub sway: DVector<f64>,
    pub roll: DVector<f64>,
    pub yaw: DVector<f64>,
}

impl BeamRigidMotions {
    /// The rigid motions about the centre of gravity (x_G m from the AP, ζ_G m above the keel).
    pub fn about(beam: &Beam, x_g: f64, zeta_g: f64) -> BeamRigidMotions {
        let n = beam.nodes.len();
        let vertical = |f: &dyn Fn(f64) -> [f64; 2]| {
            DVector::from_iterator(2 * n, beam.nodes.iter().flat_map(|&x| f(x)))
        };
        let lateral = |f: &dyn Fn(f64) -> [f64; 4]| {
            DVector::from_iterator(4 * n, beam.nodes.iter().flat_map(|&x| f(x)))
        };
        let offset = zeta_g - beam.structure.shear_centre_height;
        BeamRigidMotions {
            heave: vertical(&|_| [1.0, 0.0]),
            pitch: vertical(&|x| [-(x - x_g), -1.0]),
            sway: lateral(&|_| [1.0, 0.0, 0.0, 0.0]),
            roll: lateral(&|_| [offset, 0.0, 1.0, 0.0]),
            yaw: lateral(&|x| [x - x_g, 1.0, 0.0, 0.0]),
        }
    }

    /// The family of each motion, in the order heave, pitch, sway, roll, yaw.
    pub fn all(&self) -> [(Family, &DVector<f64>); 5] {
        [
            (Family::Vertical, &self.heave),
            (Family::Vertical, &self.pitch),
            (Family::Lateral, &self.sway),
            (Family::Lateral, &self.roll),
            (Family::Lateral, &self.yaw),
        ]
    }
}

/// xᵀ M y in the family's mass matrix.
fn product(beam: &Beam, family: Family, x: &DVector<f64>, y: &DVector<f64>) -> f64 {
    x.dot(&(beam.mass_matrix(family) * y))
}

/// The mass properties of the beam's masses in the model's axes (x from the AP, y to port, z up
/// from the waterline of the even-keel `draught` in m): mass, centre of gravity and the inertia
/// tensor about it, from the beam's mass matrices (module documentation).
pub fn mass_properties(beam: &Beam, draught: f64) -> MassProperties {
    let n = beam.nodes.len();
    let structure = &beam.structure;
    let at_origin = BeamRigidMotions::about(beam, 0.0, structure.shear_centre_height);
    let mass = product(beam, Family::Vertical, &at_origin.heave, &at_origin.heave);
    // ∫ 1·(−x) dm = −m x_G.
    let x_g = -product(beam, Family::Vertical, &at_origin.heave, &at_origin.pitch) / mass;
    // The twist about the shear centre (the roll motion about ζ_S): ∫ 1·(−(ζ − ζ_S)) dm.
    let twist = DVector::from_iterator(4 * n, (0..n).flat_map(|_| [0.0, 0.0, 1.0, 0.0]));
    let zeta_g = structure.shear_centre_height
        - product(beam, Family::Lateral, &at_origin.sway, &twist) / mass;
    let about_g = BeamRigidMotions::about(beam, x_g, zeta_g);
    let above_na = zeta_g - structure.neutral_axis_height;
    let i_xx = product(beam, Family::Lateral, &about_g.roll, &about_g.roll);
    let i_yy =
        product(beam, Family::Vertical, &about_g.pitch, &about_g.pitch) - mass * above_na.powi(2);
    let i_zz = product(beam, Family::Lateral, &about_g.yaw, &about_g.yaw);
    // ⟨e_x × r′, e_z × r′⟩ = −∫x′z′ dm, the tensor's (x, z) entry.
    let i_xz = product(beam, Family::Lateral, &about_g.roll, &about_g.yaw);
    MassProperties {
        mass,
        centre_of_gravity: [x_g, 0.0, zeta_g - draught],
        inertia: [[i_xx, 0.0, i_xz], [0.0, i_yy, 0.0], [i_xz, 0.0, i_zz]],
    }
}
