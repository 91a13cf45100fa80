//! Sharp edges (issue 14): the BEM graded toward the edges (and toward a waterline a mode moves
//! across the hull) against the BEM on the user's panels, on a floating box barge with square
//! bilges, a Wigley hull with knife edges (stem, stern, keel) and a cube in unbounded fluid.
//!
//! References: Richardson limits of this BEM's own refinements (build/bench/edges.rs, ρ =
//! 1025 kg/m³; k refines the user's mesh: the barge has [12k, 3k, k] panels, the Wigley [8k, 2k]
//! a side, the cube k per edge), extrapolated from k = 4, 8, 16 (barge, Wigley) and 8, 16, 32
//! (cube) with the observed order p = log2((a₈ − a₄)/(a₁₆ − a₈)):
//!
//!   body    mode      order (user's / graded)  limit (user's)  limit (graded)  reference
//!   barge   heave     1.31 / 1.86               4.4216e6        4.4214e6        4.4214e6 kg
//!   barge   sway      1.56 / 1.92               1.1576e6        1.1580e6        1.1580e6 kg
//!   barge   roll      1.26 / 1.85               2.1370e7        2.1341e7        2.1341e7 kg·m²
//!   barge   twist     1.25 / 1.85               6.748e6         6.7355e6        6.7355e6 kg·m²
//!   Wigley  heave     2.01 / 2.00               2.52151e7       2.52152e7       2.52152e7 kg
//!   Wigley  v. bend   2.00 / 1.99               1.46525e6       1.46526e6       1.46526e6 kg·m²
//!   Wigley  torsion   1.05 / 1.50               5.4798e7        5.4865e7        5.4865e7 kg·m²
//!   Wigley  h. bend   1.11 / 1.44               8.1623e5        8.1857e5        8.1857e5 kg·m²
//!   cube    surge     1.32 / –                  5235.7          –               5236.4 kg
//!   cube    roll      1.22 / –                  1293.1          –               1293.7 kg·m²
//!
//! The graded limits (the β-graded profile `Profile::GRADED`, β = 2 over R = the smallest
//! extent, at the edges and the waterline) are the references where the graded order is
//! higher; the two limits agree to 0.005–0.3 % (the reference's uncertainty, small beside the
//! errors compared). The cube's are the mean of the limits on the user's panels and under the
//! earlier fixed two-level grading (orders 1.32 and 1.21, 0.03 % and 0.1 % apart). The Wigley's
//! torsion and horizontal bending limits are less sure: the default's own refinements (k = 4,
//! 8, 16, order 1.56) extrapolate to 5.442e7 and 8.143e5, 0.8 % and 0.5 % below these.
//!
//! The default (`Profile::GradedEdges`: each sharp edge β-graded over R with β = 1 + its
//! angle/π, 1.5 at a square edge and 2 at a knife edge, the waterline at fixed strips) divides
//! the errors of the edge-limited terms by 2.4–4.3 at 1.3–2 times the unknowns and raises the
//! barge's order to 1.64–1.87; the β-graded profile does a little better at more panels, the
//! fixed one divides them by ~3 with the order unchanged. The heave and vertical bending of the
//! Wigley converge at order 2 either way (their error is not at the edges) and gain only from
//! the added panels (build/bench/edges.rs has the study).
mod common;

use common::*;
use wetmodes::bem::{self, AddedMass, EdgeGrading, Options, Profile, Solver};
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

/// The Wigley hull L 171, B 28, T 10 m with [8k, 2k] panels (length, depth) a side: heave,
/// 2-node vertical bending, torsion about the waterline centre line, 2-node horizontal bending.
fn wigley(k: usize) -> Model {
    let length = 171.0;
    let mesh = bodies::wigley_hull(length, 28.0, 10.0, [8 * k, 2 * k]);
    let bend = move |x: [f64; 3]| (2.0 * x[0] / length).powi(2) - 1.0 / 3.0;
    let shapes = vec![
        rigid(&mesh, |_| [0.0, 0.0, 1.0]),
        rigid(&mesh, |x| [0.0, 0.0, bend(x)]),
        rigid(&mesh, |x| {
            let t = 2.0 * x[0] / length;
            [0.0, -x[2] * t, x[1] * t]
        }),
        rigid(&mesh, |x| [0.0, bend(x), 0.0]),
    ];
    model(mesh, Some(0.0), shapes)
}

/// Dense LU with the given grading profile.
fn graded_with(model: &Model, profile: Profile) -> AddedMass {
    bem::generalized_added_mass(
        model,
        &Options {
            solver: Solver::DenseLu,
            edge_grading: Some(EdgeGrading {
                profile,
                ..EdgeGrading::default()
            }),
            ..Options::default()
        },
    )
    .expect("BEM solution")
}

/// Dense LU with the default grading.
fn graded(model: &Model) -> AddedMass {
    graded_with(model, EdgeGrading::default().profile)
}

/// The relative error of each diagonal term of `a` against `reference`.
fn diagonal_errors(a: &AddedMass, reference: &[f64]) -> Vec<f64> {
    reference
        .iter()
        .enumerate()
        .map(|(r, &value)| a.matrix[(r, r)] / (value * RHO / STUDY_DENSITY) - 1.0)
        .collect()
}

/// The relative errors of the diagonal on the user's panels and under each of `profiles`,
/// against `reference`.
fn errors(model: &Model, reference: &[f64], profiles: &[Profile]) -> Vec<(f64, Vec<f64>)> {
    let user = diagonal_errors(&lu_ungraded(model), reference);
    let graded: Vec<Vec<f64>> = profiles
        .iter()
        .map(|&profile| diagonal_errors(&graded_with(model, profile), reference))
        .collect();
    (0..reference.len())
        .map(|r| (user[r], graded.iter().map(|g| g[r]).collect()))
        .collect()
}

/// The default, the fixed and the β-graded profiles.
const PROFILES: [Profile; 3] = [
    Profile::GRADED_EDGES,
    Profile::Fixed { levels: 2 },
    Profile::GRADED,
];

/// Every term approaches from below, and under every profile its error is at most `limit`
/// times the error on the user's panels.
fn assert_below_and_reduced(errors: &[(f64, Vec<f64>)], limit: impl Fn(usize) -> f64) {
    for (r, (user, graded)) in errors.iter().enumerate() {
        for g in graded {
            assert!(*user < 0.0 && *g < 0.0, "mode {r}: {user:e} {g:e}");
            assert!(
                g.abs() <= limit(r) * user.abs(),
                "mode {r}: graded {g:e} vs user's {user:e}"
            );
        }
    }
}

const BARGE: [f64; 4] = [4.4214e6, 1.1580e6, 2.1341e7, 6.7355e6];
const CUBE: [f64; 2] = [5236.4, 1293.7];
const WIGLEY: [f64; 4] = [2.52152e7, 1.46526e6, 5.4865e7, 8.1857e5];

/// At 1 056 user panels the errors (user's / default / fixed / β-graded) read heave −2.41 /
/// −0.99 / −0.86 / −0.70 %, sway −7.89 / −2.68 / −2.57 / −2.49 %, roll −16.1 / −5.91 / −4.85 /
/// −3.94 %, twist −17.0 / −6.38 / −5.15 / −4.24 %: ratios 0.34–0.41 (default), 0.30–0.36
/// (fixed) and 0.25–0.32 (β) against the target 0.5 (the references' 0.3 % moves them
/// by < 0.02). All approach from below.
#[test]
fn graded_barge_halves_the_error_of_every_diagonal_term() {
    assert_below_and_reduced(&errors(&barge(4), &BARGE, &PROFILES), |_| 0.5);
}

/// The default at 4 224 user panels (7 136 BEM panels: β = 1.5 at the square bilges and ends,
/// the waterline at fixed strips): heave −0.28, sway −0.86, roll −1.63, twist −1.74 %, against
/// −0.97, −2.71, −6.60, −7.05 % on the user's panels (ratios 0.25–0.32). From 1 056 user panels
/// the errors fall by 3.1–3.7: observed orders 1.85, 1.64, 1.86, 1.87, against the 1.5
/// for the lateral modes (sway, roll, twist; the references' uncertainty, ≤ 0.03 % for sway and
/// 0.14 % for roll and twist, moves them by ≤ 0.15).
#[test]
fn default_halves_the_barges_errors_at_4224_panels_and_converges_at_order_1_5() {
    let coarse = diagonal_errors(&graded(&barge(4)), &BARGE);
    let fine = errors(&barge(8), &BARGE, &[Profile::GRADED_EDGES]);
    assert_below_and_reduced(&fine, |_| 0.5);
    for (r, (_, graded)) in fine.iter().enumerate() {
        let order = (coarse[r] / graded[0]).log2();
        assert!(order >= 1.5, "mode {r}: order {order}");
    }
}

/// The cube at 384 user panels: surge −5.92 / −1.45 / −2.05 / −1.22 %, roll −24.9 / −5.84 /
/// −7.57 / −4.23 % (user's / default / fixed / β-graded): ratios 0.24, 0.23 (default), 0.35,
/// 0.30 (fixed), 0.21, 0.17 (β).
#[test]
fn graded_cube_halves_the_error_of_every_diagonal_term() {
    assert_below_and_reduced(&errors(&cube(8), &CUBE, &PROFILES), |_| 0.5);
}

/// The cube under the default at 1 536 user panels (5 400 BEM panels): surge −0.54 %, roll
/// −2.47 %, against −2.38 % and −10.7 % on the user's panels (ratios 0.23). (At 2 400 user
/// panels, 8 664 BEM: −0.29 / −1.41 % against −1.77 / −8.16 %; 20 s, so not run here.) Its
/// order from 384 panels is 1.42 and 1.24, below β = 2's 1.84 and 1.53: β = 1.5 at square
/// edges is the barge's measure, not the cube's corners (build/bench/edges.rs).
#[test]
fn default_halves_the_cubes_errors_at_1536_panels() {
    let errors = errors(&cube(16), &CUBE, &[Profile::GRADED_EDGES]);
    assert_below_and_reduced(&errors, |_| 0.5);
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

/// The Wigley hull at 512 user panels (k = 4), errors (user's / default / β-graded): torsion
/// −27.0 / −12.6 / −11.4 %, horizontal bending −17.8 / −7.37 / −6.58 % (the knife edges); heave
/// −1.80 / −1.51 / −1.34 %, vertical bending −2.46 / −2.15 / −1.98 % (not edge-limited: they
/// gain from the added panels only, so they are held to less than the user's error, not half).
#[test]
fn graded_wigley_halves_the_error_of_its_lateral_modes() {
    let errors = errors(
        &wigley(4),
        &WIGLEY,
        &[Profile::GRADED_EDGES, Profile::GRADED],
    );
    assert_below_and_reduced(&errors, |r| if r < 2 { 1.0 } else { 0.5 });
}

/// The Wigley under the default at 2 048 user panels (3 284 BEM panels): torsion −4.81 %,
/// horizontal bending −2.84 %, against −13.1 % and −8.39 % on the user's panels (ratios 0.37
/// and 0.34); heave −0.40 %, vertical bending −0.57 % (−0.45, −0.61 %).
#[test]
fn default_halves_the_wigleys_lateral_errors_at_2048_panels() {
    let errors = errors(&wigley(8), &WIGLEY, &[Profile::GRADED_EDGES]);
    assert_below_and_reduced(&errors, |r| if r < 2 { 1.0 } else { 0.5 });
}
