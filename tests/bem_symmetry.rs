//! Port/starboard symmetry: a mesh symmetric in y is solved as two half-size problems (parts of
//! the modes symmetric and antisymmetric in y, the mirror as an image). The result must equal the
//! full system's to round-off, for modes of either parity and of mixed parity, with nodes on the
//! plane y = 0 (smooth, on edges, at corners, on the waterline).
mod common;

use common::*;
use wetmodes::bem::Solver;
use wetmodes::example::bodies;
use wetmodes::model::Mesh;

/// Surge, sway, heave, and two modes that mix the parities (a yaw-like twist, a bulge).
fn shapes(mesh: &Mesh) -> Vec<Vec<[f64; 3]>> {
    let field = |f: fn([f64; 3]) -> [f64; 3]| mesh.nodes.iter().map(|&p| f(p)).collect();
    vec![
        bodies::translation_shape(mesh, [1.0, 0.0, 0.0]),
        bodies::translation_shape(mesh, [0.0, 1.0, 0.0]),
        bodies::translation_shape(mesh, [0.0, 0.0, 1.0]),
        field(|p| [-p[1] + 0.2, p[0], 0.3 * p[1]]),
        field(|p| [0.1 * p[0] * p[1], p[1] * p[1], p[2] + p[0] * p[1]]),
    ]
}

#[test]
fn symmetric_solution_equals_the_full_one() {
    let cases = [
        ("sphere", bodies::sphere(1.0, 8), None),
        (
            "floating hemisphere",
            bodies::floating_hemisphere(1.0, 8),
            Some(0.0),
        ),
        (
            "closed box",
            bodies::box_barge(2.0, 1.0, 1.0, [4, 2, 2], false),
            None,
        ),
        (
            "floating box",
            bodies::box_barge(2.0, 1.0, 1.0, [4, 2, 2], true),
            Some(0.0),
        ),
    ];
    for (what, mesh, free_surface_z) in cases {
        let shapes = shapes(&mesh);
        let model = model(mesh, free_surface_z, shapes);
        let half = solve_with(&model, Solver::DenseLu, true);
        let full = solve_with(&model, Solver::DenseLu, false);
        assert!(
            half.symmetry_used && !full.symmetry_used,
            "{what}: symmetry not detected"
        );
        // Measured 3.6e-16 to 7.8e-16: the same integrals, summed in another order.
        let difference = (&half.matrix - &full.matrix).norm() / full.matrix.norm();
        assert!(difference < 1e-12, "{what}: A differs by {difference:e}");
        let potential = (&half.potentials - &full.potentials).norm() / full.potentials.norm();
        assert!(
            potential < 1e-12,
            "{what}: potentials differ by {potential:e}"
        );
        for (a, b) in half.free_terms.iter().zip(&full.free_terms) {
            match (a, b) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-12, "{what}: c {a} vs {b}"),
                (None, None) => {}
                _ => panic!("{what}: different collocation nodes"),
            }
        }
    }
}

#[test]
fn an_asymmetric_mesh_falls_back_to_the_full_system() {
    let mut mesh = bodies::floating_hemisphere(1.0, 8);
    mesh.nodes.iter_mut().for_each(|p| p[0] += 0.3 * p[1]);
    let shapes = shapes(&mesh);
    let a = solve(&model(mesh, Some(0.0), shapes), Solver::DenseLu);
    assert!(!a.symmetry_used);
}

/// The container ship's hull has triangles written with different repeated nodes on the two
/// sides ([0, 1, 36, 36] mirrors to [0, 37, 1, 1]); they are mirror images all the same.
#[test]
fn a_hull_with_triangles_is_found_symmetric() {
    use wetmodes::example::container_ship::{Condition, MeshDensity, generate};
    let model = generate(Condition::Ballast, MeshDensity::Coarse).unwrap();
    assert!(
        model.mesh.panels.iter().any(Mesh::is_triangle),
        "the test needs triangles"
    );
    let half = solve_with(&model, Solver::DenseLu, true);
    let full = solve_with(&model, Solver::DenseLu, false);
    assert!(half.symmetry_used);
    // Measured 4.1e-8, not round-off as for the analytic bodies: at the sternpost the hull has
    // nodes 1.6 mm apart facing each other across the centre plane, and the half problem
    // integrates those near-singular panel pairs from the other side (the mirror image of the
    // collocation point over the mirror panel), so the difference is the near-singular
    // quadrature error there.
    let difference = (&half.matrix - &full.matrix).norm() / full.matrix.norm();
    assert!(difference < 1e-6, "A differs by {difference:e}");
}
