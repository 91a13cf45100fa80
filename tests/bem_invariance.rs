//! Invariances of the discrete added mass: node and panel numbering, horizontal translation
//! (the free surface is a horizontal plane), and mirroring y → −y (a mode's coupling with a
//! sway-like mode changes sign). The body is a sheared floating hemisphere (x += 0.3 y), so that
//! surge, sway and heave couple and the sign changes are visible.
mod common;

use common::*;
use nalgebra::DMatrix;
use wetmodes::example::bodies;
use wetmodes::model::Mesh;

fn body() -> Mesh {
    let mut mesh = bodies::floating_hemisphere(1.0, 8);
    for node in &mut mesh.nodes {
        node[0] += 0.3 * node[1];
    }
    mesh
}

fn shapes(mesh: &Mesh) -> Vec<Vec<[f64; 3]>> {
    vec![
        bodies::translation_shape(mesh, [1.0, 0.0, 0.0]),
        bodies::translation_shape(mesh, [0.0, 1.0, 0.0]),
        bodies::translation_shape(mesh, [0.0, 0.0, 1.0]),
        bodies::radial_mode_shape(mesh, [0.0; 3], 3),
    ]
}

fn added_mass(mesh: Mesh, shapes: Vec<Vec<[f64; 3]>>) -> DMatrix<f64> {
    lu(&model(mesh, Some(0.0), shapes)).matrix
}

/// Differences are round-off of reordered sums (measured 2e-16 to 6e-16 relative); 1e-10 leaves room.
fn assert_same(a: &DMatrix<f64>, b: &DMatrix<f64>, what: &str) {
    let difference = (a - b).norm() / a.norm();
    assert!(
        difference < 1e-10,
        "{what}: relative difference {difference:e}"
    );
}

#[test]
fn renumbering_nodes_and_panels_leaves_a_unchanged() {
    let mesh = body();
    let shapes0 = shapes(&mesh);
    let reference = added_mass(mesh.clone(), shapes0.clone());

    // new index of old node i: a fixed permutation (stride 7 through the nodes, coprime to n).
    let n = mesh.nodes.len();
    let stride = (7..).find(|s| gcd(*s, n) == 1).unwrap();
    let new_of_old: Vec<usize> = (0..n).map(|i| (i * stride) % n).collect();
    let mut nodes = vec![[0.0; 3]; n];
    let mut renumbered_shapes = vec![vec![[0.0; 3]; n]; shapes0.len()];
    for i in 0..n {
        nodes[new_of_old[i]] = mesh.nodes[i];
        for (r, shape) in shapes0.iter().enumerate() {
            renumbered_shapes[r][new_of_old[i]] = shape[i];
        }
    }
    // Panels in reverse order, each quad started at its next corner (same orientation).
    let panels = mesh
        .panels
        .iter()
        .rev()
        .map(|p| {
            let p = p.map(|i| new_of_old[i]);
            if p[3] == p[2] {
                p
            } else {
                [p[1], p[2], p[3], p[0]]
            }
        })
        .collect();
    let renumbered = added_mass(Mesh { nodes, panels }, renumbered_shapes);
    assert_same(&reference, &renumbered, "renumbered");
}

#[test]
fn horizontal_translation_leaves_a_unchanged() {
    let mesh = body();
    let shapes0 = shapes(&mesh);
    let reference = added_mass(mesh.clone(), shapes0.clone());
    let mut moved = mesh;
    for node in &mut moved.nodes {
        node[0] += 5.0;
        node[1] -= 3.0;
    }
    assert_same(&reference, &added_mass(moved, shapes0), "translated");
}

#[test]
fn mirroring_y_flips_the_sway_couplings() {
    let mesh = body();
    let reference = added_mass(mesh.clone(), shapes(&mesh));
    // The sheared body couples sway with surge: the sign test below is not vacuous.
    assert!(reference[(0, 1)].abs() > 1e-2 * reference[(1, 1)]);
    let mut mirrored = mesh;
    for node in &mut mirrored.nodes {
        node[1] = -node[1];
    }
    // Mirroring reverses orientation: reverse each panel's corners (a triangle keeps n4 == n3).
    for p in &mut mirrored.panels {
        *p = if p[3] == p[2] {
            [p[1], p[0], p[2], p[2]]
        } else {
            [p[0], p[3], p[2], p[1]]
        };
    }
    // The same shape vectors on the mirrored body: surge, heave and the radial mode are their own
    // mirror images, the sway vector (0, 1, 0) is minus the mirror of sway.
    let a = added_mass(mirrored.clone(), shapes(&mirrored));
    let s = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, -1.0, 1.0, 1.0]));
    assert_same(&(&s * &reference * &s), &a, "mirrored");
}

fn gcd(a: usize, b: usize) -> usize {
    if b == 0 { a } else { gcd(b, a % b) }
}
