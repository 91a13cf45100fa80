//! Hemisphere of radius R floating with its equator on the free surface z = 0 (φ = 0 there, the
//! infinite-frequency limit): heave A33 = ½·ρ·(2/3)πR³; radial modes P_n(cos θ) e_r, n odd,
//! A_nn = ½·4πρR³/((n+1)(2n+1)) (the sphere's value halved: odd P_n are odd in z, so the
//! image method reproduces the full sphere).
//!
//! Convergence study (`cargo test --test bem_floating -- --ignored --nocapture`; 3·d² panels,
//! dense LU, relative error):
//!
//!   d  panels   heave      P1         P3         P5
//!   12   432   −1.341e-2  −2.307e-2  −6.600e-2  −1.276e-1
//!   16   768   −7.519e-3  −1.302e-2  −3.765e-2  −7.420e-2
//!   18   972   −5.932e-3  −1.030e-2  −2.986e-2  −5.916e-2
//!   24  1728   −3.326e-3  −5.797e-3  −1.689e-2  −3.377e-2
//!   26  2028   −2.832e-3  −4.940e-3  −1.441e-2  −2.885e-2
//!
//! Order 2; P1, P3, P5 agree to the digits with the sphere's (tests/bem_sphere.rs): the
//! hemisphere with its image is the sphere.
//! The heave target 0.3 % is met from d = 26 (2 028 panels; at 1 728 it is 0.33 %); P1 is within
//! 1 % from d = 20, P3 from d = 32, P5 from d = 44 (5 808 panels). The test checks the targets
//! where the study says they hold, and the Richardson extrapolation of d = 18 and 26 for all.
mod common;

use std::f64::consts::PI;

use common::*;
use wetmodes::bem::Solver;
use wetmodes::example::bodies;
use wetmodes::model::Model;

const RADIUS: f64 = 1.0;

fn hemisphere(divisions: usize) -> Model {
    let mesh = bodies::floating_hemisphere(RADIUS, divisions);
    let mut shapes = vec![bodies::translation_shape(&mesh, [0.0, 0.0, 1.0])];
    for n in [1, 3, 5] {
        shapes.push(bodies::radial_mode_shape(&mesh, [0.0; 3], n));
    }
    model(mesh, Some(0.0), shapes)
}

fn exact() -> [f64; 4] {
    let half = |n| 0.5 * bodies::sphere_radial_added_mass(RHO, RADIUS, n);
    [RHO * PI * RADIUS.powi(3) / 3.0, half(1), half(3), half(5)]
}

#[test]
#[ignore = "convergence study: prints the table in the module comment"]
fn study() {
    let exact = exact();
    for d in [12, 16, 18, 24, 26] {
        let a = lu(&hemisphere(d));
        let errors: Vec<String> = (0..4)
            .map(|k| format!("{:+.3e}", a.matrix[(k, k)] / exact[k] - 1.0))
            .collect();
        eprintln!("{d} {} {}", 3 * d * d, errors.join(" "));
    }
}

#[test]
fn floating_hemisphere_heave_and_radial_modes() {
    let exact = exact();
    let coarse = lu(&hemisphere(18));
    let fine = lu(&hemisphere(26));
    let heave = relative_error(fine.matrix[(0, 0)], exact[0]);
    assert!(heave < 3e-3, "heave error {heave:e} at 2028 panels");
    let p1 = relative_error(fine.matrix[(1, 1)], exact[1]);
    assert!(p1 < 1e-2, "P1 error {p1:e} at 2028 panels");
    for k in 0..4 {
        let (a18, a26) = (coarse.matrix[(k, k)], fine.matrix[(k, k)]);
        let order = ((a18 - exact[k]) / (a26 - exact[k])).ln() / (26.0f64 / 18.0).ln();
        assert!((order - 2.0).abs() < 0.1, "mode {k}: order {order}");
        let extrapolated = (676.0 * a26 - 324.0 * a18) / (676.0 - 324.0);
        let error = relative_error(extrapolated, exact[k]);
        assert!(
            error < EXTRAPOLATED[k],
            "mode {k}: extrapolated error {error:e}"
        );
    }
    // The odd radial modes are orthogonal: no coupling between P1, P3, P5.
    for (k, l) in [(1, 2), (1, 3), (2, 3)] {
        let coupling = fine.matrix[(k, l)].abs() / fine.matrix[(1, 1)];
        assert!(coupling < 1e-3, "A[{k},{l}] = {coupling:e} of A[1,1]");
    }
    // The waterline carries φ = 0 and is not collocated.
    let mesh = &hemisphere(26).mesh;
    for node in mesh.nodes_on_plane(0.0) {
        assert!(fine.free_terms[node].is_none());
    }
}

/// Tolerances of the Richardson-extrapolated values (study: +2.1e-5, −6.4e-6, −1.9e-4, −9.5e-4).
const EXTRAPOLATED: [f64; 4] = [1e-3, 1e-3, 1e-3, 5e-3];

/// A sphere submerged below the free surface: the only case where the image does not close the
/// surface. The free surface (φ = 0) lowers the added mass; to leading order in the image
/// dipole, at centre depth h, A/A∞ = 1 − (3/8)(R/h)³ in heave and 1 − (3/16)(R/h)³ in surge.
/// The ratio to the same mesh in unbounded fluid cancels most of the discretization error; the
/// tolerance is the size of the first neglected term of the image series, (R/h)⁶ = 1.4e-3 at
/// h = 3R (measured differences: heave 1.45e-4, surge 5.5e-5; at h = 2R 1.1e-3 and 3.6e-4).
/// With the image's sign reversed the heave ratio would be 1.0139: the test would fail.
#[test]
fn submerged_sphere_under_the_free_surface() {
    let depth = 3.0;
    let mut mesh = bodies::sphere(1.0, 12);
    mesh.nodes.iter_mut().for_each(|p| p[2] -= depth);
    let shapes = vec![
        bodies::translation_shape(&mesh, [0.0, 0.0, 1.0]),
        bodies::translation_shape(&mesh, [1.0, 0.0, 0.0]),
    ];
    let near_surface = solve(
        &model(mesh.clone(), Some(0.0), shapes.clone()),
        Solver::DenseLu,
    );
    let unbounded = solve(&model(mesh, None, shapes), Solver::DenseLu);
    let r3 = (1.0 / depth).powi(3);
    for (k, (what, coefficient)) in [("heave", 3.0 / 8.0), ("surge", 3.0 / 16.0)]
        .into_iter()
        .enumerate()
    {
        let ratio = near_surface.matrix[(k, k)] / unbounded.matrix[(k, k)];
        let expected = 1.0 - coefficient * r3;
        assert!(
            (ratio - expected).abs() < r3 * r3,
            "{what}: A/A∞ = {ratio} vs {expected}"
        );
    }
}
