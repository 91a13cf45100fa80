//! The analytic test bodies: closed and consistently oriented, normals out of the body (the
//! divergence-theorem volume is positive and close to the exact one), waterlines exactly on z = 0.

use std::collections::HashMap;

use wetmodes::example::bodies;
use wetmodes::model::Mesh;

/// ∫_S z n_z dS over flat triangles (1,2,3), (1,3,4) of every panel: the enclosed volume for a
/// closed surface or an open one whose opening lies on z = 0 (the lid would add z·n_z = 0).
fn volume_z(mesh: &Mesh) -> f64 {
    let mut v = 0.0;
    for p in 0..mesh.panels.len() {
        let c = mesh.corners(p);
        for t in [[0, 1, 2], [0, 2, 3]] {
            let [a, b, d] = t.map(|k| c[k]);
            let e1 = [b[0] - a[0], b[1] - a[1]];
            let e2 = [d[0] - a[0], d[1] - a[1]];
            let area_z = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0]);
            v += area_z * (a[2] + b[2] + d[2]) / 3.0;
        }
    }
    v
}

/// Directed edges: a consistently oriented surface uses every interior edge once in each direction.
/// Returns the edges used only once (the boundary), and fails on an edge used twice the same way.
fn boundary_edges(mesh: &Mesh) -> Vec<(usize, usize)> {
    let mut count: HashMap<(usize, usize), usize> = HashMap::new();
    for panel in &mesh.panels {
        for k in 0..4 {
            let (a, b) = (panel[k], panel[(k + 1) % 4]);
            if a != b {
                *count.entry((a, b)).or_default() += 1;
            }
        }
    }
    for (&edge, &n) in &count {
        assert_eq!(n, 1, "edge {edge:?} used {n} times in the same direction");
    }
    count
        .keys()
        .filter(|&&(a, b)| !count.contains_key(&(b, a)))
        .copied()
        .collect()
}

fn assert_no_duplicate_nodes(mesh: &Mesh) {
    let tol = mesh.length_tolerance();
    let mut sorted: Vec<[f64; 3]> = mesh.nodes.clone();
    sorted.sort_by(|a, b| a.partial_cmp(b).unwrap());
    for w in sorted.windows(2) {
        let d = (0..3)
            .map(|k| (w[0][k] - w[1][k]).abs())
            .fold(0.0, f64::max);
        assert!(d > tol, "duplicate node at {:?}", w[0]);
    }
}

#[test]
fn closed_bodies_are_closed_outward_and_have_their_volume() {
    use std::f64::consts::PI;
    // The inscribed polyhedron has slightly less volume than the body: O(h²), below 1 % at n = 16.
    let cases = [
        (
            "sphere",
            bodies::sphere(2.0, 16),
            4.0 / 3.0 * PI * 8.0,
            0.01,
        ),
        (
            "spheroid",
            bodies::spheroid([3.0, 1.0, 1.0], 16),
            4.0 / 3.0 * PI * 3.0,
            0.01,
        ),
        (
            "box",
            bodies::box_barge(4.0, 2.0, 1.0, [8, 4, 2], false),
            8.0,
            1e-12,
        ),
    ];
    for (name, mesh, exact, tol) in cases {
        assert_no_duplicate_nodes(&mesh);
        assert!(boundary_edges(&mesh).is_empty(), "{name} is not closed");
        let v = volume_z(&mesh);
        assert!(v > 0.0, "{name}: normals point into the body");
        assert!(
            (v - exact).abs() < tol * exact,
            "{name}: volume {v} vs {exact}"
        );
    }
}

#[test]
fn floating_bodies_open_exactly_on_the_waterline() {
    use std::f64::consts::PI;
    let cases = [
        (
            "hemisphere",
            bodies::floating_hemisphere(1.5, 16),
            2.0 / 3.0 * PI * 1.5f64.powi(3),
            0.01,
        ),
        (
            "floating box",
            bodies::box_barge(4.0, 2.0, 1.0, [8, 4, 2], true),
            8.0,
            1e-12,
        ),
    ];
    for (name, mesh, exact, tol) in cases {
        assert_no_duplicate_nodes(&mesh);
        assert!(mesh.nodes.iter().all(|n| n[2] <= 0.0), "{name} above z = 0");
        let boundary = boundary_edges(&mesh);
        assert!(!boundary.is_empty());
        for (a, b) in boundary {
            assert_eq!(mesh.nodes[a][2], 0.0, "{name}: open edge off the waterline");
            assert_eq!(mesh.nodes[b][2], 0.0, "{name}: open edge off the waterline");
        }
        let v = volume_z(&mesh);
        assert!(v > 0.0, "{name}: normals point into the body");
        assert!(
            (v - exact).abs() < tol * exact,
            "{name}: volume {v} vs {exact}"
        );
    }
}

#[test]
fn example_model_is_valid_and_radial_shapes_are_radial() {
    let model = bodies::floating_hemisphere_model(1.0, 8, &[(1, 1.0, 1000.0), (3, 2.0, 1000.0)])
        .expect("valid model");
    assert_eq!(model.modes.len(), 2);
    // P1 e_r at the bottom pole (θ = π): cos θ = −1, so u = −e_r = +e_z.
    let mesh = &model.mesh;
    let bottom = (0..mesh.nodes.len())
        .min_by(|&a, &b| mesh.nodes[a][2].partial_cmp(&mesh.nodes[b][2]).unwrap())
        .unwrap();
    let u = model.modes[0].shape[bottom];
    assert!((u[2] - 1.0).abs() < 1e-12 && u[0].abs() < 1e-12 && u[1].abs() < 1e-12);
}
