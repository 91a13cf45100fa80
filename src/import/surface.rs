//! The wetted surface: panels (the shells of a set, or a panel mesh) merged, cut at the free
//! surface, oriented and checked for closure.
//!
//! In order:
//! 1. **Coincident nodes are merged**: corners closer than [`MERGE_FRACTION`] of the surface's
//!    bounding-box diagonal become one node (separately meshed parts share their seams).
//! 2. **Slivers are merged**: a node closer to the plane z = Z than [`SLIVER_FRACTION`] of its
//!    shortest edge is moved onto the plane, so that the cut never makes a panel of almost no
//!    height next to it.
//! 3. **The cut**: each panel is clipped to z ≤ Z. An edge that crosses the plane gets one new
//!    node, shared by both panels on the edge, at exactly z = Z (linear interpolation along the
//!    edge). A quadrilateral cut into a pentagon becomes a quadrilateral and a triangle. Panels
//!    wholly above the plane, or lying in it (a deck at the waterline), are dropped and counted.
//! 4. **Closure**: every edge joins exactly two panels, except edges on the waterline, which join
//!    one. An edge of three or more panels means internal structure in the set; an edge of one
//!    panel below the plane a hole.
//! 5. **Orientation**: the panels of each connected piece are turned to agree with their
//!    neighbours, then the piece as a whole so that the volume it encloses with the free surface
//!    is positive: the normals point out of the body into the fluid.

use std::collections::{HashMap, VecDeque};

use crate::geometry::{cross, distance, sub};
use crate::model::{Mesh, Panel};

/// Corners closer than this fraction of the bounding-box diagonal are one node.
pub const MERGE_FRACTION: f64 = 1e-6;
/// A node closer to the free surface than this fraction of its shortest edge is moved onto it.
pub const SLIVER_FRACTION: f64 = 1e-3;

/// A panel before the cut: its corners in order (3 or 4) and a label naming where it came from
/// (e.g. "element 12 (hull.inp, line 40)"), for error messages.
#[derive(Clone, Debug)]
pub struct SourcePanel {
    pub corners: Vec<[f64; 3]>,
    pub label: String,
}

/// The wetted surface, ready for a [`Model`](crate::model::Model).
#[derive(Clone, Debug)]
pub struct WettedSurface {
    pub mesh: Mesh,
    /// The volume enclosed by the panels and the free surface (the displaced volume), in the
    /// input's length unit cubed.
    pub volume: f64,
    /// Panels wholly above the free surface or lying in it, dropped.
    pub dropped: usize,
    /// Panels cut by the free surface.
    pub cut: usize,
    /// Corners merged into a coincident one.
    pub merged_nodes: usize,
    /// Nodes moved onto the free surface to avoid slivers.
    pub snapped_nodes: usize,
}

/// Why a set of panels is no wetted surface.
#[derive(Debug, thiserror::Error)]
pub enum SurfaceError {
    #[error("no panel lies below the free surface z = {z}")]
    NothingBelow { z: f64 },
    #[error(
        "the surface has a hole: the edge from {a:?} to {b:?} of {panel} belongs to no other \
         panel and is not on the free surface z = {z}"
    )]
    Hole {
        a: [f64; 3],
        b: [f64; 3],
        panel: String,
        z: f64,
    },
    #[error(
        "the edge from {a:?} to {b:?} joins {count} panels ({panels}): the set holds internal \
         structure (frames, decks, bulkheads), not only the hull's outer surface"
    )]
    NonManifold {
        a: [f64; 3],
        b: [f64; 3],
        count: usize,
        panels: String,
    },
    #[error("the surface cannot be oriented consistently (a Möbius band?) at {panel}")]
    NotOrientable { panel: String },
}

/// Builds the wetted surface of `panels` below the free surface z = `free_surface_z`.
pub fn wetted_surface(
    panels: &[SourcePanel],
    free_surface_z: f64,
) -> Result<WettedSurface, SurfaceError> {
    let z0 = free_surface_z;
    let (mut nodes, polygons, merged_nodes) = merge_nodes(panels);
    let snapped_nodes = snap_slivers(&mut nodes, &polygons, z0);

    // The cut.
    let mut cut_nodes: HashMap<(usize, usize), usize> = HashMap::new();
    let mut out: Vec<(Vec<usize>, usize)> = Vec::new();
    let (mut dropped, mut cut) = (0, 0);
    for (p, polygon) in polygons.iter().enumerate() {
        let mut clipped = Vec::with_capacity(5);
        let k = polygon.len();
        for i in 0..k {
            let (a, b) = (polygon[i], polygon[(i + 1) % k]);
            let (za, zb) = (nodes[a][2], nodes[b][2]);
            if za <= z0 {
                clipped.push(a);
            }
            if (za < z0 && zb > z0) || (za > z0 && zb < z0) {
                let key = (a.min(b), a.max(b));
                let node = *cut_nodes.entry(key).or_insert_with(|| {
                    let (lo, hi) = (nodes[key.0], nodes[key.1]);
                    let t = (z0 - lo[2]) / (hi[2] - lo[2]);
                    let x = [lo[0] + t * (hi[0] - lo[0]), lo[1] + t * (hi[1] - lo[1]), z0];
                    nodes.push(x);
                    nodes.len() - 1
                });
                clipped.push(node);
            }
        }
        if clipped.len() < 3 || clipped.iter().all(|&n| nodes[n][2] == z0) {
            dropped += 1;
            continue;
        }
        if clipped.len() != k || clipped != *polygon {
            cut += 1;
        }
        match clipped.len() {
            3 | 4 => out.push((clipped, p)),
            5 => {
                out.push((clipped[..4].to_vec(), p));
                out.push((vec![clipped[0], clipped[3], clipped[4]], p));
            }
            _ => unreachable!("a plane cuts a triangle or quadrilateral into at most five corners"),
        }
    }
    if out.is_empty() {
        return Err(SurfaceError::NothingBelow { z: z0 });
    }

    // Renumber the nodes in use.
    let mut new_index = vec![usize::MAX; nodes.len()];
    let mut mesh = Mesh::default();
    let mut panel_list: Vec<Panel> = Vec::with_capacity(out.len());
    for (polygon, _) in &out {
        let mut panel = [0; 4];
        for (i, &n) in polygon.iter().enumerate() {
            if new_index[n] == usize::MAX {
                new_index[n] = mesh.nodes.len();
                mesh.nodes.push(nodes[n]);
            }
            panel[i] = new_index[n];
        }
        if polygon.len() == 3 {
            panel[3] = panel[2];
        }
        panel_list.push(panel);
    }
    let labels: Vec<&str> = out.iter().map(|(_, p)| panels[*p].label.as_str()).collect();
    mesh.panels = panel_list;
    orient(&mut mesh, &labels, z0)?;
    let volume = (0..mesh.panels.len())
        .map(|p| panel_volume(&mesh, p, z0))
        .sum();
    Ok(WettedSurface {
        mesh,
        volume,
        dropped,
        cut,
        merged_nodes,
        snapped_nodes,
    })
}

/// Merges coincident corners: the node list and each panel's corners as node indices.
fn merge_nodes(panels: &[SourcePanel]) -> (Vec<[f64; 3]>, Vec<Vec<usize>>, usize) {
    let corners: Vec<[f64; 3]> = panels.iter().flat_map(|p| p.corners.clone()).collect();
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for c in &corners {
        for k in 0..3 {
            lo[k] = lo[k].min(c[k]);
            hi[k] = hi[k].max(c[k]);
        }
    }
    let tol = MERGE_FRACTION * distance(lo, hi);
    let mut order: Vec<usize> = (0..corners.len()).collect();
    order.sort_by(|&i, &j| corners[i][0].total_cmp(&corners[j][0]));
    let mut node_of = vec![usize::MAX; corners.len()];
    let mut nodes: Vec<[f64; 3]> = Vec::new();
    let mut merged = 0;
    for (k, &i) in order.iter().enumerate() {
        if node_of[i] != usize::MAX {
            continue;
        }
        node_of[i] = nodes.len();
        for &j in &order[k + 1..] {
            if corners[j][0] - corners[i][0] > tol {
                break;
            }
            if node_of[j] == usize::MAX && distance(corners[i], corners[j]) <= tol {
                node_of[j] = nodes.len();
                if corners[j] != corners[i] {
                    merged += 1;
                }
            }
        }
        nodes.push(corners[i]);
    }
    let mut next = 0;
    let polygons = panels
        .iter()
        .map(|p| {
            let polygon: Vec<usize> = (next..next + p.corners.len()).map(|c| node_of[c]).collect();
            next += p.corners.len();
            polygon
        })
        .collect();
    (nodes, polygons, merged)
}

/// Moves nodes within [`SLIVER_FRACTION`] of their shortest edge of the plane onto it.
fn snap_slivers(nodes: &mut [[f64; 3]], polygons: &[Vec<usize>], z0: f64) -> usize {
    let mut shortest = vec![f64::INFINITY; nodes.len()];
    for polygon in polygons {
        for i in 0..polygon.len() {
            let (a, b) = (polygon[i], polygon[(i + 1) % polygon.len()]);
            let d = distance(nodes[a], nodes[b]);
            shortest[a] = shortest[a].min(d);
            shortest[b] = shortest[b].min(d);
        }
    }
    let mut snapped = 0;
    for (node, h) in nodes.iter_mut().zip(&shortest) {
        let gap = (node[2] - z0).abs();
        if gap > 0.0 && gap <= SLIVER_FRACTION * h {
            node[2] = z0;
            snapped += 1;
        }
    }
    snapped
}

fn corners(panel: &Panel) -> usize {
    if Mesh::is_triangle(panel) { 3 } else { 4 }
}

/// Checks closure and orients every panel out of the body.
fn orient(mesh: &mut Mesh, labels: &[&str], z0: f64) -> Result<(), SurfaceError> {
    let mut edges: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
    for (p, panel) in mesh.panels.iter().enumerate() {
        let k = corners(panel);
        for i in 0..k {
            let (a, b) = (panel[i], panel[(i + 1) % k]);
            edges.entry((a.min(b), a.max(b))).or_default().push(p);
        }
    }
    let mut sorted: Vec<_> = edges.iter().collect();
    sorted.sort_unstable_by_key(|(e, _)| **e);
    for (&(a, b), users) in sorted {
        let (xa, xb) = (mesh.nodes[a], mesh.nodes[b]);
        match users.len() {
            1 if xa[2] == z0 && xb[2] == z0 => {}
            1 => {
                return Err(SurfaceError::Hole {
                    a: xa,
                    b: xb,
                    panel: labels[users[0]].to_string(),
                    z: z0,
                });
            }
            2 => {}
            count => {
                return Err(SurfaceError::NonManifold {
                    a: xa,
                    b: xb,
                    count,
                    panels: users
                        .iter()
                        .map(|&p| labels[p])
                        .collect::<Vec<_>>()
                        .join("; "),
                });
            }
        }
    }
    // Agree with the neighbours, piece by piece.
    let runs_forward = |panel: &Panel, a: usize, b: usize| {
        let k = corners(panel);
        (0..k).any(|i| panel[i] == a && panel[(i + 1) % k] == b)
    };
    let mut piece = vec![usize::MAX; mesh.panels.len()];
    let mut pieces = 0;
    for start in 0..mesh.panels.len() {
        if piece[start] != usize::MAX {
            continue;
        }
        piece[start] = pieces;
        let mut queue = VecDeque::from([start]);
        while let Some(p) = queue.pop_front() {
            let panel = mesh.panels[p];
            let k = corners(&panel);
            for i in 0..k {
                let (a, b) = (panel[i], panel[(i + 1) % k]);
                for &q in &edges[&(a.min(b), a.max(b))] {
                    if q == p {
                        continue;
                    }
                    let agrees = !runs_forward(&mesh.panels[q], a, b);
                    if piece[q] == usize::MAX {
                        if !agrees {
                            flip(&mut mesh.panels[q]);
                        }
                        piece[q] = pieces;
                        queue.push_back(q);
                    } else if !agrees {
                        return Err(SurfaceError::NotOrientable {
                            panel: labels[q].to_string(),
                        });
                    }
                }
            }
        }
        pieces += 1;
    }
    // Then each piece out of its body.
    let mut volume = vec![0.0; pieces];
    for p in 0..mesh.panels.len() {
        volume[piece[p]] += panel_volume(mesh, p, z0);
    }
    for p in 0..mesh.panels.len() {
        if volume[piece[p]] < 0.0 {
            flip(&mut mesh.panels[p]);
        }
    }
    Ok(())
}

/// Reverses a panel's node order (a triangle keeps its repeated last node last).
fn flip(panel: &mut Panel) {
    if Mesh::is_triangle(panel) {
        panel.swap(1, 2);
        panel[3] = panel[2];
    } else {
        panel.swap(1, 3);
    }
}

/// One panel's share ∫ (z − z₀) n_z dS of the enclosed volume: exact for a flat triangle, by
/// 2×2 Gauss quadrature (exact for bilinear geometry) for a quadrilateral.
pub fn panel_volume(mesh: &Mesh, panel: usize, z0: f64) -> f64 {
    let x = mesh.corners(panel);
    if Mesh::is_triangle(&mesh.panels[panel]) {
        let n = cross(sub(x[1], x[0]), sub(x[2], x[0]));
        return 0.5 * n[2] * ((x[0][2] + x[1][2] + x[2][2]) / 3.0 - z0);
    }
    let g = 1.0 / 3f64.sqrt();
    let mut volume = 0.0;
    for (s, t) in [(-g, -g), (g, -g), (g, g), (-g, g)] {
        let n = [
            0.25 * (1.0 - s) * (1.0 - t),
            0.25 * (1.0 + s) * (1.0 - t),
            0.25 * (1.0 + s) * (1.0 + t),
            0.25 * (1.0 - s) * (1.0 + t),
        ];
        let ds = [-(1.0 - t), 1.0 - t, 1.0 + t, -(1.0 + t)].map(|v| 0.25 * v);
        let dt = [-(1.0 - s), -(1.0 + s), 1.0 + s, 1.0 - s].map(|v| 0.25 * v);
        let mut z = 0.0;
        let mut xs = [0.0; 3];
        let mut xt = [0.0; 3];
        for i in 0..4 {
            z += n[i] * x[i][2];
            for k in 0..3 {
                xs[k] += ds[i] * x[i][k];
                xt[k] += dt[i] * x[i][k];
            }
        }
        volume += (z - z0) * cross(xs, xt)[2];
    }
    volume
}
