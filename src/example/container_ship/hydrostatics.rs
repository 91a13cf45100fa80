//! Hydrostatics of the hull form: displaced volume by sections, the draught that floats a given
//! weight (even keel), and the volume enclosed by a wetted-surface mesh (divergence theorem).

use super::hull::{self, LENGTH, MIDBODY_AFT, MIDBODY_FORWARD};
use crate::model::Mesh;

/// Density of sea water in kg/m³.
pub const SEAWATER_DENSITY: f64 = 1025.0;

/// The displaced volume in m³ at the even-keel draught T (m above the keel), by integrating the
/// section areas over the length (composite Gauss–Legendre separately over the run, the
/// midbody and the entrance, where the area curve is smooth).
pub fn displaced_volume(draught: f64) -> f64 {
    let breaks = [0.0, MIDBODY_AFT * LENGTH, MIDBODY_FORWARD * LENGTH, LENGTH];
    breaks
        .windows(2)
        .map(|w| hull::gauss_legendre(w[0], w[1], 24, |x| hull::section(x).area(draught)))
        .sum()
}

/// The displacement (mass of the displaced sea water) in kg at the draught T in m.
pub fn displacement(draught: f64) -> f64 {
    SEAWATER_DENSITY * displaced_volume(draught)
}

/// The even-keel draught in m at which the hull displaces `mass` kg, found by bisection
/// between 0.5 m and the depth (to 1e-9 m); `None` if the mass is not floated in that range.
pub fn draught_for(mass: f64) -> Option<f64> {
    let (mut lo, mut hi) = (0.5, hull::DEPTH);
    if !(displacement(lo) <= mass && mass <= displacement(hi)) {
        return None;
    }
    while hi - lo > 1e-9 {
        let mid = 0.5 * (lo + hi);
        if displacement(mid) < mass {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The volume in m³ enclosed by a wetted-surface mesh and its free surface z = 0:
/// V = ∮ z n_z dS (divergence theorem with F = (0, 0, z); the waterplane z = 0 adds nothing),
/// each panel split into the triangles (1, 2, 3) and (1, 3, 4). Exact for the polyhedron.
pub fn mesh_volume(mesh: &Mesh) -> f64 {
    let mut volume = 0.0;
    for panel in &mesh.panels {
        let p = panel.map(|n| mesh.nodes[n]);
        for (a, b, c) in [(p[0], p[1], p[2]), (p[0], p[2], p[3])] {
            // z-component of the area vector ½ (b − a) × (c − a).
            let nz = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
            volume += nz * (a[2] + b[2] + c[2]) / 3.0;
        }
    }
    volume
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draught_for_inverts_displacement() {
        let t = draught_for(displacement(6.3)).unwrap();
        assert!((t - 6.3).abs() < 1e-8);
        assert!(draught_for(1.0).is_none());
    }
}
