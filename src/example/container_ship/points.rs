//! The ship's named points for the FMU's ports: where machinery, bearings and slamming loads
//! act and where motions are read.
//!
//! Each point gets the beam's motion at its section by the plane-section kinematics of
//! [`super::beam::SectionMotion::displacement`] (the same as the wetted-surface nodes), and the
//! section's rotation [twist, −θ_v, φ_h] (rad, about +x, +y, +z): the rotation vector ω with
//! u = u₀ + ω × r that gives those displacements, since u_x = −(ζ − ζ_NA) θ_v − y φ_h is
//! (ω × r)_x = ω_y r_z − ω_z r_y and u_z = w + y θ is (ω × r)_z = ω_x r_y. The floating ship's
//! rigid-body modes add their motions at the points ([`crate::rigid_body`]).
//!
//! Positions (x from the aft perpendicular, y to port, ζ above the keel; z = ζ − T in the model):
//! plausible places on a 171 m feeder of this size, not the paper's (it gives none).

use super::beam::{Beam, BeamMode, SectionMotion};
use super::hull::{DEPTH, LENGTH};
use crate::model::Point;

/// The points: (name, x from the AP in m, y in m, ζ above the keel in m).
pub const POINTS: [(&str, f64, f64, f64); 5] = [
    // The main engine's foundation on the inner bottom, in the engine room aft.
    ("main_engine", 22.0, 0.0, 2.0),
    // The stern tube's aft bearing on the shaft line, at the aft perpendicular.
    ("stern_tube", 3.0, 0.0, 4.5),
    // The navigation bridge deck, in the superstructure above the engine room.
    ("bridge", 28.0, 0.0, DEPTH + 14.0),
    // The forecastle deck at the forward perpendicular (slamming, whipping).
    ("bow", LENGTH, 0.0, DEPTH),
    // The strength deck at midship on the centre line.
    ("midship_deck", 0.5 * LENGTH, 0.0, DEPTH),
];

/// The rotation [r_x, r_y, r_z] in rad of a section in motion `s`.
pub fn section_rotation(s: &SectionMotion) -> [f64; 3] {
    [s.twist, -s.vertical_rotation, s.horizontal_rotation]
}

/// The points of a loading condition of draught `draught` (m) in the beam's `modes`.
pub fn points(beam: &Beam, modes: &[BeamMode], draught: f64) -> Vec<Point> {
    POINTS
        .iter()
        .map(|&(name, x, y, zeta)| {
            let sections: Vec<SectionMotion> =
                modes.iter().map(|m| beam.section_motion(m, x)).collect();
            Point {
                name: name.to_string(),
                position: [x, y, zeta - draught],
                shape: sections
                    .iter()
                    .map(|s| s.displacement(&beam.structure, y, zeta))
                    .collect(),
                rotation: Some(sections.iter().map(section_rotation).collect()),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The points move with the wetted surface: in every mode of the floating ship (flexible
    /// and rigid-body), a mesh node in the midship section moves as u(P) + ω(P) × (node − P)
    /// of the midship deck point P. Exact in real arithmetic; round-off of the products of
    /// shapes ~1 with lever arms ~20 m: measured 3.6e-15 m, tolerance 1e-12 m.
    #[test]
    fn points_move_with_the_mesh_nodes_of_their_section() {
        use crate::example::container_ship::{Condition, MeshDensity, generate_floating};
        let model = generate_floating(Condition::Ballast, MeshDensity::Coarse).unwrap();
        let point = model
            .points
            .iter()
            .find(|p| p.name == "midship_deck")
            .unwrap();
        let rotation = point.rotation.as_ref().unwrap();
        let section: Vec<usize> = (0..model.mesh.nodes.len())
            .filter(|&n| (model.mesh.nodes[n][0] - point.position[0]).abs() < 1e-9)
            .collect();
        assert!(section.len() > 10, "{} nodes at midship", section.len());
        let mut worst: f64 = 0.0;
        for (r, mode) in model.modes.iter().enumerate() {
            let (u, w) = (point.shape[r], rotation[r]);
            for &n in &section {
                let node = model.mesh.nodes[n];
                let d = [
                    node[0] - point.position[0],
                    node[1] - point.position[1],
                    node[2] - point.position[2],
                ];
                let cross = [
                    w[1] * d[2] - w[2] * d[1],
                    w[2] * d[0] - w[0] * d[2],
                    w[0] * d[1] - w[1] * d[0],
                ];
                for i in 0..3 {
                    worst = worst.max((mode.shape[n][i] - (u[i] + cross[i])).abs());
                }
            }
        }
        println!("max difference {worst:e} m");
        assert!(worst < 1e-12, "{worst}");
    }

    /// The rotation is the rigid section's: for any section motion, the displacement of a point
    /// at (y, ζ) is the displacement at the section's reference point plus ω × r.
    #[test]
    fn rotation_reproduces_the_section_displacements() {
        let structure = super::super::beam::HULL_GIRDER;
        let s = SectionMotion {
            heave: 0.3,
            vertical_rotation: -0.02,
            sway: 0.1,
            horizontal_rotation: 0.04,
            twist: 0.015,
        };
        let w = section_rotation(&s);
        let origin = s.displacement(&structure, 0.0, 0.0);
        for (y, zeta) in [(3.0, 16.1), (-10.0, 2.0), (0.0, 30.0)] {
            let u = s.displacement(&structure, y, zeta);
            let r = [0.0, y, zeta];
            let cross = [
                w[1] * r[2] - w[2] * r[1],
                w[2] * r[0] - w[0] * r[2],
                w[0] * r[1] - w[1] * r[0],
            ];
            for i in 0..3 {
                let want = origin[i] + cross[i];
                assert!((u[i] - want).abs() < 1e-14, "{i}: {} vs {want}", u[i]);
            }
        }
    }
}
