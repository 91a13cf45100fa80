//! The waterline cut of closed FE surfaces: a box and a horizontal cylinder with end caps, cut
//! at draughts between element edges. The displaced volume must equal the exact volume of the
//! faceted body below the plane (the box's L·B·T; the cylinder's L times the area of its
//! polygonal cross-section clipped at z = Z, by the shoelace formula) to 1e-10 relative: the cut
//! is exact geometry, so only round-off remains (seen: ≤ 3e-15). Every waterline node must lie
//! on the plane exactly, and the surface must pass the model validation.

#[path = "common/barge.rs"]
mod barge;

use std::f64::consts::PI;

use wetmodes::import::surface::{SourcePanel, SurfaceError, wetted_surface};
use wetmodes::model::{DryMode, Fluid, Model};

fn check(panels: &[SourcePanel], z: f64, exact_volume: f64) {
    let surface = wetted_surface(panels, z).expect("a closed surface");
    let error = (surface.volume - exact_volume).abs() / exact_volume;
    eprintln!("cut at z = {z}: displaced volume relative error {error:.1e}");
    assert!(
        error < 1e-10,
        "z = {z}: volume {} vs {exact_volume}",
        surface.volume
    );
    assert!(surface.cut > 0, "z = {z} cuts panels");
    for x in &surface.mesh.nodes {
        assert!(x[2] <= z, "node {x:?} above z = {z}");
    }
    // Every edge with one panel is a waterline edge: found by the validation below, which
    // accepts single-panel edges only with both nodes on the free surface (to 1e-9 of the
    // size); here they must be on it exactly.
    let mut edges = std::collections::HashMap::new();
    for panel in &surface.mesh.panels {
        let k = if panel[3] == panel[2] { 3 } else { 4 };
        for i in 0..k {
            let (a, b) = (panel[i], panel[(i + 1) % k]);
            *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let mut waterline = 0;
    for ((a, b), count) in edges {
        if count == 1 {
            waterline += 1;
            assert_eq!(surface.mesh.nodes[a][2], z);
            assert_eq!(surface.mesh.nodes[b][2], z);
        }
    }
    assert!(waterline > 0);
    let n = surface.mesh.nodes.len();
    Model::new(
        "cut",
        "cut".to_string(),
        String::new(),
        Fluid {
            density: 1025.0,
            free_surface_z: Some(z),
        },
        surface.mesh,
        vec![DryMode {
            name: "heave".to_string(),
            frequency_hz: 0.0,
            generalized_mass: 1.0,
            shape: vec![[0.0, 0.0, 1.0]; n],
        }],
    )
    .expect("the cut surface passes the model validation");
}

fn box_panels() -> Vec<SourcePanel> {
    box_and_frames(false)
}

/// The box's shells, and with `frames` the transverse frame at x = 10 m.
fn box_and_frames(frames: bool) -> Vec<SourcePanel> {
    let barge = barge::Barge {
        length: 20.0,
        breadth: 4.0,
        depth: 3.0,
        z_bottom: -2.0,
        divisions: [10, 4, 3],
        frame_every: 5,
    };
    let deck = barge.deck(1);
    let frame_panels = if frames { &deck.frames[..] } else { &[] };
    deck.hull
        .iter()
        .chain(frame_panels)
        .enumerate()
        .map(|(i, (_, q))| {
            // Every other panel numbered the wrong way round: the import must orient them.
            let mut q = *q;
            if i % 2 == 1 {
                q.swap(1, 3);
            }
            SourcePanel {
                corners: q.iter().map(|n| deck.nodes[n]).collect(),
                label: format!("panel {i}"),
            }
        })
        .collect()
}

#[test]
fn a_closed_box_cut_at_several_draughts() {
    let panels = box_panels();
    for z in [-1.9, -1.37, -0.5 + 1e-7, 0.31, 0.999] {
        check(&panels, z, 20.0 * 4.0 * (z + 2.0));
    }
}

/// A cylinder of radius 1.5 along x (length 6, 8 segments), its section a regular 24-gon
/// rotated so that no vertex lies at the test draughts, closed by triangle fans.
fn cylinder_panels() -> (Vec<SourcePanel>, Vec<[f64; 2]>) {
    let (r, length, m, nx) = (1.5, 6.0, 24, 8);
    let section: Vec<[f64; 2]> = (0..m)
        .map(|j| {
            let a = 2.0 * PI * (j as f64 + 0.3) / m as f64;
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let point = |i: usize, j: usize| {
        let [y, z] = section[j % m];
        [length * i as f64 / nx as f64, y, z]
    };
    let mut panels = Vec::new();
    for i in 0..nx {
        for j in 0..m {
            panels.push(SourcePanel {
                corners: vec![
                    point(i, j),
                    point(i + 1, j),
                    point(i + 1, j + 1),
                    point(i, j + 1),
                ],
                label: format!("shell {i},{j}"),
            });
        }
    }
    for (end, x) in [(0, 0.0), (nx, length)] {
        for j in 0..m {
            panels.push(SourcePanel {
                corners: vec![[x, 0.0, 0.0], point(end, j + 1), point(end, j)],
                label: format!("cap {end},{j}"),
            });
        }
    }
    (panels, section)
}

/// The area of the part z ≤ `z` of a convex polygon [y, z] (clip, then shoelace).
fn area_below(polygon: &[[f64; 2]], z: f64) -> f64 {
    let mut clipped = Vec::new();
    for i in 0..polygon.len() {
        let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
        if a[1] <= z {
            clipped.push(a);
        }
        if (a[1] - z) * (b[1] - z) < 0.0 {
            let t = (z - a[1]) / (b[1] - a[1]);
            clipped.push([a[0] + t * (b[0] - a[0]), z]);
        }
    }
    let mut twice = 0.0;
    for i in 0..clipped.len() {
        let (a, b) = (clipped[i], clipped[(i + 1) % clipped.len()]);
        twice += a[0] * b[1] - b[0] * a[1];
    }
    0.5 * twice.abs()
}

#[test]
fn a_horizontal_cylinder_with_end_caps_cut_at_several_draughts() {
    let (panels, section) = cylinder_panels();
    for z in [-1.2, -0.61, 0.0, 0.43, 1.1] {
        check(&panels, z, 6.0 * area_below(&section, z));
    }
}

#[test]
fn a_surface_with_internal_structure_or_a_hole_is_refused() {
    // A transverse frame at x = 10: three panels on each edge where it meets the bottom.
    let panels = box_and_frames(true);
    let error = wetted_surface(&panels, 0.0).unwrap_err();
    assert!(
        matches!(error, SurfaceError::NonManifold { count: 3, .. }),
        "{error}"
    );
    assert!(error.to_string().contains("internal structure"), "{error}");

    let mut holed = box_panels();
    holed.remove(3);
    let error = wetted_surface(&holed, 0.0).unwrap_err();
    assert!(error.to_string().contains("has a hole"), "{error}");

    let error = wetted_surface(&box_panels(), -2.5).unwrap_err();
    assert!(
        matches!(error, SurfaceError::NothingBelow { .. }),
        "{error}"
    );
}

#[test]
fn a_node_within_a_sliver_of_the_plane_is_moved_onto_it() {
    // z = −1 + 1e-5 is 1e-5 above the node line z = −1 (edges 1 m): the nodes there move onto
    // the plane instead of leaving panels 1e-5 m high.
    let surface = wetted_surface(&box_panels(), -1.0 + 1e-5).unwrap();
    assert!(surface.snapped_nodes > 0);
    assert_eq!(surface.cut, 0);
    for panel in 0..surface.mesh.panels.len() {
        let x = surface.mesh.corners(panel);
        let height = x.iter().map(|p| p[2]).fold(f64::MIN, f64::max)
            - x.iter().map(|p| p[2]).fold(f64::MAX, f64::min);
        assert!(height == 0.0 || height > 0.1, "panel {panel} is a sliver");
    }
}
