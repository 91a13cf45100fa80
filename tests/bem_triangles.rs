//! Triangles written as degenerate quads (n4 == n3): the collapsed edge has a zero Jacobian and
//! the node there is singular along a whole parameter edge. Every quad of a body is split into
//! two triangles [a, b, c, c] and [a, c, d, d]; the free terms and the added mass must keep
//! their exact values and convergence.
mod common;

use common::*;
use wetmodes::example::bodies;
use wetmodes::model::Mesh;

fn triangulated(mesh: Mesh) -> Mesh {
    let panels = mesh
        .panels
        .iter()
        .flat_map(|&[a, b, c, d]| [[a, b, c, c], [a, c, d, d]])
        .collect();
    Mesh {
        nodes: mesh.nodes,
        panels,
    }
}

/// Flat triangles on a box: c = ½ on faces, ¾ on edges, ⅞ at corners at every node, whether it
/// is a triangle's collapsed corner or a regular one (study: within 1e-6, as for the quads).
#[test]
fn triangulated_box_has_the_exact_free_terms() {
    let mesh = triangulated(bodies::box_barge(2.0, 1.0, 1.0, [4, 2, 2], false));
    let shape = bodies::translation_shape(&mesh, [0.0, 0.0, 1.0]);
    let model = model(mesh, None, vec![shape]);
    let a = lu(&model);
    assert_box_free_terms(&model, &a);
}

/// Study (triangulated cubed sphere, 12·d² triangles, R = 1, relative error):
///
///   d  triangles  heave      P2
///    8    768    −3.026e-2  −8.861e-2
///   12   1728    −1.341e-2  −4.034e-2
///   16   3072    −7.517e-3  −2.287e-2
///
/// Within 0.1 % of the quads on the same nodes (tests/bem_sphere.rs); order 2.01 and 1.97 from
/// d = 12 to 16, Richardson extrapolation +6.0e-5 and −4.1e-4: the test checks order within 0.1
/// and the extrapolation within 0.1 %, as for the quads.
#[test]
fn triangulated_sphere_converges_to_the_exact_added_mass() {
    let pi = std::f64::consts::PI;
    let exact = [
        2.0 / 3.0 * pi * RHO,
        bodies::sphere_radial_added_mass(RHO, 1.0, 2),
    ];
    let solve_at = |d: usize| {
        let mesh = triangulated(bodies::sphere(1.0, d));
        let shapes = vec![
            bodies::translation_shape(&mesh, [0.0, 0.0, 1.0]),
            bodies::radial_mode_shape(&mesh, [0.0; 3], 2),
        ];
        lu(&model(mesh, None, shapes)).matrix
    };
    let (coarse, fine) = (solve_at(12), solve_at(16));
    for k in 0..2 {
        let (e12, e16) = (coarse[(k, k)] - exact[k], fine[(k, k)] - exact[k]);
        let order = (e12 / e16).ln() / (16.0f64 / 12.0).ln();
        assert!((order - 2.0).abs() < 0.1, "mode {k}: order {order}");
        let extrapolated = (256.0 * fine[(k, k)] - 144.0 * coarse[(k, k)]) / 112.0;
        let error = relative_error(extrapolated, exact[k]);
        assert!(error < 1e-3, "mode {k}: extrapolated error {error:e}");
    }
}
