//! Sharp edges (issue 14): the BEM graded toward the edges (and toward a waterline a mode moves
//! across the hull) against the BEM on the user's panels, on a floating box barge with square
//! bilges and on a cube in unbounded fluid.
//!
//! References: Richardson limits of this BEM's own refinements (build/bench/edges.rs, ρ =
//! 1025 kg/m³; k refines the user's mesh, the barge has [12k, 3k, k] panels, the cube k per
//! edge), extrapolated from k = 4, 8, 16 (barge) and 8, 16, 32 (cube) with the observed order,
//! once on the user's panels and once graded; the two limits agree to 0.02–0.16 %, and the
//! reference is their mean (its uncertainty, ≤ 0.1 %, is small beside the errors compared):
//!
//!   body   mode   order (user's / graded)  limit (user's)  limit (graded)  reference
//!   barge  heave  1.31 / 1.27               4.4216e6        4.4217e6        4.4217e6 kg
//!   barge  sway   1.56 / 1.18               1.1576e6        1.1594e6        1.1585e6 kg
//!   barge  roll   1.26 / 1.05               2.1370e7        2.1391e7        2.1380e7 kg·m²
//!   barge  twist  1.25 / 1.05               6.748e6         6.752e6         6.750e6 kg·m²
//!   cube   surge  1.32 / 1.21               5235.7          5237.1          5236.4 kg
//!   cube   roll   1.22 / 0.98               1293.1          1294.3          1293.7 kg·m²
//!
//! The grading divides the errors by 2.4–3.3 at equal user panels (at 1.3–1.9 times the
//! unknowns); it does not raise the order (build/bench/edges.rs has the study).
mod common;

use common::*;
use wetmodes::bem::{self, AddedMass, Options, Solver};
use wetmodes::example::bodies;
use wetmodes::model::{Mesh, Model};

/// The references above, at ρ = 1025 kg/m³.
const STUDY_DENSITY: f64 = 1025.0;

fn rigid(mesh: &Mesh, f: impl Fn([f64; 3]) -> [f64; 3]) -> Vec<[f64; 3]> {
    mesh.nodes.iter().map(|&x| f(x)).collect()
}

/// The barge 60 × 12 m, 5 m draught, with heave, sway, roll about the waterline centre and a
/// twist (the roll growing linearly from −1 to 1 along the length).
fn barge(k: usize) -> Model {
    let mesh = bodies::box_barge(60.0, 12.0, 5.0, [12 * k, 3 * k, k], true);
    let shapes = vec![
        rigid(&mesh, |_| [0.0, 0.0, 1.0]),
        rigid(&mesh, |_| [0.0, 1.0, 0.0]),
        rigid(&mesh, |x| [0.0, -x[2], x[1]]),
        rigid(&mesh, |x| [0.0, -x[2] * x[0] / 30.0, x[1] * x[0] / 30.0]),
    ];
    model(mesh, Some(0.0), shapes)
}

/// The cube of 2 m about the origin in unbounded fluid, surge and roll.
fn cube(k: usize) -> Model {
    let mesh = bodies::box_barge(2.0, 2.0, 2.0, [k, k, k], false);
    let shapes = vec![
        rigid(&mesh, |_| [1.0, 0.0, 0.0]),
        rigid(&mesh, |x| [0.0, -x[2], x[1]]),
    ];
    model(mesh, None, shapes)
}

fn graded(model: &Model) -> AddedMass {
    bem::generalized_added_mass(
        model,
        &Options {
            solver: Solver::DenseLu,
            ..Options::default()
        },
    )
    .expect("BEM solution")
}

/// The relative errors of the diagonal on the user's panels and graded, against `reference`.
fn errors(model: &Model, reference: &[f64]) -> Vec<(f64, f64)> {
    let (user, graded) = (lu_ungraded(model).matrix, graded(model).matrix);
    reference
        .iter()
        .enumerate()
        .map(|(r, &a)| {
            let a = a * RHO / STUDY_DENSITY;
            (user[(r, r)] / a - 1.0, graded[(r, r)] / a - 1.0)
        })
        .collect()
}

/// At 1 056 user panels the errors (user's / graded) read heave −2.42 / −0.87 %, sway −7.93 /
/// −2.61 %, roll −16.2 / −5.02 %, twist −17.2 / −5.35 %: ratios 0.31–0.36 against the issue's
/// target 0.5 (the references' 0.1 % moves them by < 0.01). Both approach from below.
#[test]
fn graded_barge_halves_the_error_of_every_diagonal_term() {
    let reference = [4.4217e6, 1.1585e6, 2.1380e7, 6.750e6];
    for (r, (user, graded)) in errors(&barge(4), &reference).into_iter().enumerate() {
        assert!(user < 0.0 && graded < 0.0, "mode {r}: {user:e} {graded:e}");
        assert!(
            graded.abs() <= 0.5 * user.abs(),
            "mode {r}: graded {graded:e} vs user's {user:e}"
        );
    }
}

/// The cube at 384 and 1 536 user panels: surge −5.92 / −2.05 % and −2.38 / −0.88 %, roll
/// −24.9 / −7.57 % and −10.7 / −3.82 % (user's / graded): ratios 0.30–0.37.
#[test]
fn graded_cube_halves_the_error_of_every_diagonal_term() {
    let reference = [5236.4, 1293.7];
    for k in [8, 16] {
        for (r, (user, graded)) in errors(&cube(k), &reference).into_iter().enumerate() {
            assert!(
                user < 0.0 && graded < 0.0,
                "k {k} mode {r}: {user:e} {graded:e}"
            );
            assert!(
                graded.abs() <= 0.5 * user.abs(),
                "k {k} mode {r}: graded {graded:e} vs user's {user:e}"
            );
        }
    }
}

/// Grading changes the panels the BEM solves on, never the model: the potentials and free
/// terms come back at the user's nodes, and the free terms at the cube's edges and corners are
/// still the fluid's solid angle (¾, ⅞), now with graded neighbours.
#[test]
fn graded_results_are_reported_at_the_users_nodes() {
    let model = cube(4);
    let a = graded(&model);
    assert_eq!(a.potentials.nrows(), model.mesh.nodes.len());
    assert_eq!(a.free_terms.len(), model.mesh.nodes.len());
    let mut worst: f64 = 0.0;
    for (node, p) in model.mesh.nodes.iter().enumerate() {
        let on_faces = p.iter().filter(|x| x.abs() == 1.0).count();
        let expected = [f64::NAN, 0.5, 0.75, 0.875][on_faces];
        let c = a.free_terms[node].expect("every node is collocated in unbounded fluid");
        worst = worst.max((c - expected).abs());
    }
    // Measured 6.5e-7 (at a corner), as on the user's panels (tests/bem_spheroid_box.rs: 1e-6).
    assert!(worst < 2e-6, "free terms off by {worst:e}");
}
