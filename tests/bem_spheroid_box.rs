//! Bodies with known coefficients beyond the sphere: the prolate spheroid (Lamb's k1, k2) and a
//! box with sharp edges and corners (free terms ¾ and ⅞, added mass converging).
mod common;

use std::f64::consts::PI;

use common::*;
use wetmodes::example::bodies;

/// Lamb's added-mass coefficients (k1 along the axis, k2 across) of the prolate spheroid with
/// semi-axes a > b = c, from the eccentricity e = √(1 − b²/a²):
/// α0 = 2(1 − e²)/e³·(½ ln((1+e)/(1−e)) − e), β0 = 1/e² − (1 − e²)/(2e³)·ln((1+e)/(1−e)),
/// k1 = α0/(2 − α0), k2 = β0/(2 − β0).
fn lamb(a: f64, b: f64) -> (f64, f64) {
    let e = (1.0 - (b / a).powi(2)).sqrt();
    let log = ((1.0 + e) / (1.0 - e)).ln();
    let alpha0 = 2.0 * (1.0 - e * e) / e.powi(3) * (0.5 * log - e);
    let beta0 = 1.0 / (e * e) - (1.0 - e * e) / (2.0 * e.powi(3)) * log;
    (alpha0 / (2.0 - alpha0), beta0 / (2.0 - beta0))
}

/// Convergence study (`spheroid_study`; 6·d² panels, dense LU, relative error against Lamb):
///
///   d  panels  surge      sway
///    8   384  −2.653e-2  −3.279e-2
///   12   864  −1.178e-2  −1.456e-2
///   16  1536  −6.607e-3  −8.173e-3
///   22  2904  −3.484e-3  −4.310e-3
///   24  3456  −2.926e-3  −3.619e-3
///
/// Order 2; 0.5 % is reached from d = 22 (sway is the worse of the two).
#[test]
fn prolate_spheroid_surge_and_sway_match_lamb() {
    let (k1, k2) = lamb(3.0, 1.0);
    // Lamb's table for a/b = 3 (three digits): k1 = 0.122, k2 = 0.804.
    assert!((k1 - 0.122).abs() < 1e-3 && (k2 - 0.804).abs() < 1e-3);
    let volume = 4.0 / 3.0 * PI * 3.0;
    let mesh = bodies::spheroid([3.0, 1.0, 1.0], 22);
    let shapes = vec![
        bodies::translation_shape(&mesh, [1.0, 0.0, 0.0]),
        bodies::translation_shape(&mesh, [0.0, 1.0, 0.0]),
    ];
    let a = lu(&model(mesh, None, shapes));
    let surge = relative_error(a.matrix[(0, 0)], k1 * RHO * volume);
    let sway = relative_error(a.matrix[(1, 1)], k2 * RHO * volume);
    assert!(surge < 5e-3, "surge error {surge:e}");
    assert!(sway < 5e-3, "sway error {sway:e}");
    assert!(a.matrix[(0, 1)].abs() < 1e-6 * a.matrix[(1, 1)]);
}

fn box_model(divisions: usize, floating: bool) -> wetmodes::model::Model {
    let d = divisions;
    let mesh = bodies::box_barge(2.0, 1.0, 1.0, [2 * d, d, d], floating);
    let shapes = vec![
        bodies::translation_shape(&mesh, [1.0, 0.0, 0.0]),
        bodies::translation_shape(&mesh, [0.0, 0.0, 1.0]),
    ];
    model(mesh, floating.then_some(0.0), shapes)
}

/// Convergence study, this test's `box_model` at four sizes: the box 2 m × 1 m × 1 m (closed,
/// or floating with 1 m draught), [2d, d, d] panels along its edges, surge A11 and heave A33 in
/// kg (ρ = 1000):
///
///   d  closed A11  closed A33  floating A11  floating A33
///   2   456.77     1226.37      316.17        675.35
///   4   579.75     1487.23      437.22        798.08
///   8   633.33     1594.93      487.02        849.21
///  16   655.25     1638.16      506.05        869.80
///
/// Successive differences shrink by 2.3–2.6 per halving (order ≈ 1.3, lower than the smooth
/// bodies' 2: the potential's gradient is singular, ~ r^(−1/3), along the convex edges). This is
/// the scheme on the user's panels (grading toward the edges off); tests/bem_edges.rs checks
/// the graded one.
#[test]
fn box_added_mass_converges_under_refinement() {
    for floating in [false, true] {
        let [a4, a8, a16] = [4, 8, 16].map(|d| lu_ungraded(&box_model(d, floating)).matrix);
        for k in 0..2 {
            let (d1, d2) = (a8[(k, k)] - a4[(k, k)], a16[(k, k)] - a8[(k, k)]);
            assert!(
                d1 > 0.0 && d2 > 0.0,
                "floating {floating} mode {k}: not monotone"
            );
            let ratio = d1 / d2;
            // Study: 2.44 to 2.62; an order-1 or non-converging scheme would give ≤ 2.
            assert!(
                ratio > 2.2 && ratio < 3.0,
                "floating {floating} mode {k}: ratio {ratio}"
            );
        }
    }
}

/// Free terms at the nodes of a closed box in unbounded fluid: the fluid's share of a small sphere
/// is ½ on a face, ¾ on an edge, ⅞ at a corner. The faces are flat, so these come entirely from
/// the off-diagonal double-layer integrals through the constant-potential identity; the study
/// gives them to 1e-6 at d = 4 (worst node on a face next to an edge), 1e-9 at d = 2.
#[test]
fn box_free_terms_are_the_fluid_solid_angle() {
    let model = box_model(4, false);
    let a = lu(&model);
    assert_box_free_terms(&model, &a);
}

/// The floating box (−1 ≤ z ≤ 0): the free term comes from the box closed by its mirror image
/// above z = 0, so the bottom has ½ on faces, ¾ on edges, ⅞ at corners, the vertical edges ¾,
/// and waterline nodes (z = 0) are not collocated. Study: within 9.1e-7 at d = 4.
#[test]
fn floating_box_free_terms_come_from_the_box_and_its_image() {
    let model = box_model(4, true);
    let a = lu(&model);
    for (node, p) in model.mesh.nodes.iter().enumerate() {
        if p[2] == 0.0 {
            assert!(
                a.free_terms[node].is_none(),
                "waterline node {node} collocated"
            );
            continue;
        }
        let on_faces = usize::from(p[0].abs() == 1.0)
            + usize::from(p[1].abs() == 0.5)
            + usize::from(p[2] == -1.0);
        let expected = [f64::NAN, 0.5, 0.75, 0.875][on_faces];
        let c = a.free_terms[node].expect("a node below the waterline is collocated");
        assert!((c - expected).abs() < 2e-6, "node {node} at {p:?}: c = {c}");
    }
}

#[test]
#[ignore = "convergence study: prints the table of prolate_spheroid_surge_and_sway_match_lamb"]
fn spheroid_study() {
    let (k1, k2) = lamb(3.0, 1.0);
    let volume = 4.0 / 3.0 * PI * 3.0;
    for d in [8, 12, 16, 22, 24] {
        let mesh = bodies::spheroid([3.0, 1.0, 1.0], d);
        let shapes = vec![
            bodies::translation_shape(&mesh, [1.0, 0.0, 0.0]),
            bodies::translation_shape(&mesh, [0.0, 1.0, 0.0]),
        ];
        let a = lu(&model(mesh, None, shapes));
        eprintln!(
            "{d} {} {:+.3e} {:+.3e}",
            6 * d * d,
            a.matrix[(0, 0)] / (k1 * RHO * volume) - 1.0,
            a.matrix[(1, 1)] / (k2 * RHO * volume) - 1.0
        );
    }
}
