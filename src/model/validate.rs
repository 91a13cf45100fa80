//! Validation of a model: every check names the item and what is wrong; nothing is fixed or
//! dropped. Items are numbered from 0 (nodes, panels, as in the file) except modes, which are
//! numbered from 1 and named, as in the FMU's variables.

use std::collections::HashMap;

use super::{Model, error::Invalid, mesh::Mesh};
use crate::geometry::{angle_degrees, cross, distance, dot, norm, sub};

/// A panel whose two triangles (split along a diagonal) meet at more than this angle is
/// "strongly warped": a bilinear element then no longer describes the surface it stands for.
pub(super) const MAX_WARP_DEGREES: f64 = 30.0;

/// A panel whose area is below this fraction of its longest edge squared has zero area.
const MIN_AREA_RATIO: f64 = 1e-8;

/// Checks every invariant the rest of wetmodes relies on; the error names the item.
pub(super) fn validate(model: &Model) -> Result<(), Invalid> {
    if model.name.trim().is_empty() {
        return Err(Invalid::EmptyName);
    }
    check_fluid(model)?;
    check_mesh_indices(&model.mesh)?;
    check_coincident_nodes(&model.mesh)?;
    check_panel_geometry(&model.mesh)?;
    if let Some(z) = model.fluid.free_surface_z {
        check_below_free_surface(&model.mesh, z)?;
    }
    check_edges(&model.mesh, model.fluid.free_surface_z)?;
    check_normals_point_into_fluid(&model.mesh, model.fluid.free_surface_z)?;
    check_modes(model)
}

fn check_fluid(model: &Model) -> Result<(), Invalid> {
    let density = model.fluid.density;
    if !(density.is_finite() && density > 0.0) {
        return Err(Invalid::Density { density });
    }
    if let Some(z) = model.fluid.free_surface_z
        && !z.is_finite()
    {
        return Err(Invalid::FreeSurface { z });
    }
    Ok(())
}

fn check_mesh_indices(mesh: &Mesh) -> Result<(), Invalid> {
    if mesh.panels.is_empty() {
        return Err(Invalid::NoPanels);
    }
    for (i, node) in mesh.nodes.iter().enumerate() {
        if node.iter().any(|x| !x.is_finite()) {
            return Err(Invalid::NonFiniteNode {
                node: i,
                position: *node,
            });
        }
    }
    let mut used = vec![false; mesh.nodes.len()];
    for (p, panel) in mesh.panels.iter().enumerate() {
        for &n in panel {
            if n >= mesh.nodes.len() {
                return Err(Invalid::NodeOutOfRange {
                    panel: p,
                    nodes: *panel,
                    node: n,
                    count: mesh.nodes.len(),
                });
            }
            used[n] = true;
        }
        let [a, b, c, d] = *panel;
        let triangle_distinct = a != b && b != c && a != c;
        let quad_distinct = d != a && d != b && d != c;
        if !triangle_distinct || !(quad_distinct || d == c) {
            return Err(Invalid::RepeatedNode {
                panel: p,
                nodes: *panel,
            });
        }
    }
    if let Some(n) = used.iter().position(|&u| !u) {
        return Err(Invalid::UnusedNode { node: n });
    }
    Ok(())
}

/// Two nodes at the same place split the surface into pieces that do not see each other.
fn check_coincident_nodes(mesh: &Mesh) -> Result<(), Invalid> {
    let tol = mesh.length_tolerance();
    let mut order: Vec<usize> = (0..mesh.nodes.len()).collect();
    order.sort_by(|&i, &j| mesh.nodes[i][0].total_cmp(&mesh.nodes[j][0]));
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if mesh.nodes[j][0] - mesh.nodes[i][0] > tol {
                break;
            }
            if distance(mesh.nodes[i], mesh.nodes[j]) <= tol {
                let (first, second) = (i.min(j), i.max(j));
                return Err(Invalid::CoincidentNodes {
                    first,
                    second,
                    position: mesh.nodes[first],
                });
            }
        }
    }
    Ok(())
}

fn check_panel_geometry(mesh: &Mesh) -> Result<(), Invalid> {
    for p in 0..mesh.panels.len() {
        let x = mesh.corners(p);
        let triangle = Mesh::is_triangle(&mesh.panels[p]);
        let corners = if triangle { 3 } else { 4 };
        let longest = (0..corners)
            .map(|i| distance(x[i], x[(i + 1) % corners]))
            .fold(0.0, f64::max);
        // Twice the vector area: exact for a planar panel, the mean normal for a warped one.
        let vector_area = if triangle {
            cross(sub(x[1], x[0]), sub(x[2], x[0]))
        } else {
            cross(sub(x[2], x[0]), sub(x[3], x[1]))
        };
        let area = 0.5 * norm(vector_area);
        if area <= MIN_AREA_RATIO * longest * longest {
            return Err(Invalid::ZeroArea {
                panel: p,
                nodes: mesh.panels[p],
            });
        }
        if triangle {
            continue;
        }
        for i in 0..4 {
            let corner_normal = cross(sub(x[(i + 1) % 4], x[i]), sub(x[(i + 3) % 4], x[i]));
            if dot(corner_normal, vector_area) <= 0.0 {
                return Err(Invalid::Folded {
                    panel: p,
                    nodes: mesh.panels[p],
                    corner: i + 1,
                    node: mesh.panels[p][i],
                });
            }
        }
        let warp = angle_degrees(
            cross(sub(x[1], x[0]), sub(x[2], x[0])),
            cross(sub(x[2], x[0]), sub(x[3], x[0])),
        )
        .max(angle_degrees(
            cross(sub(x[1], x[0]), sub(x[3], x[0])),
            cross(sub(x[2], x[1]), sub(x[3], x[1])),
        ));
        if warp > MAX_WARP_DEGREES {
            return Err(Invalid::Warped {
                panel: p,
                nodes: mesh.panels[p],
                degrees: warp,
            });
        }
    }
    Ok(())
}

fn check_below_free_surface(mesh: &Mesh, free_surface_z: f64) -> Result<(), Invalid> {
    let tol = mesh.length_tolerance();
    for (p, panel) in mesh.panels.iter().enumerate() {
        if panel
            .iter()
            .all(|&n| (mesh.nodes[n][2] - free_surface_z).abs() <= tol)
        {
            return Err(Invalid::InFreeSurface {
                panel: p,
                free_surface_z,
            });
        }
        for &n in panel {
            let z = mesh.nodes[n][2];
            if z > free_surface_z + tol {
                return Err(Invalid::AboveFreeSurface {
                    panel: p,
                    free_surface_z,
                    node: n,
                    z,
                });
            }
        }
    }
    Ok(())
}

/// Every edge joins exactly two panels that run along it in opposite directions; only an edge on
/// the free surface (the waterline) may belong to one panel.
fn check_edges(mesh: &Mesh, free_surface_z: Option<f64>) -> Result<(), Invalid> {
    let tol = mesh.length_tolerance();
    let mut edges: HashMap<(usize, usize), Vec<(usize, bool)>> = HashMap::new();
    for (p, panel) in mesh.panels.iter().enumerate() {
        let corners = if Mesh::is_triangle(panel) { 3 } else { 4 };
        for i in 0..corners {
            let (a, b) = (panel[i], panel[(i + 1) % corners]);
            edges
                .entry((a.min(b), a.max(b)))
                .or_default()
                .push((p, a < b));
        }
    }
    let mut sorted: Vec<_> = edges.into_iter().collect();
    sorted.sort_unstable_by_key(|(edge, _)| *edge);
    for ((a, b), users) in sorted {
        match users.as_slice() {
            [(p, _)] => {
                let on_free_surface = free_surface_z.is_some_and(|z| {
                    (mesh.nodes[a][2] - z).abs() <= tol && (mesh.nodes[b][2] - z).abs() <= tol
                });
                if !on_free_surface {
                    return Err(Invalid::OpenEdge {
                        edge: (a, b),
                        panel: *p,
                        free_surface: free_surface_z.is_some(),
                    });
                }
            }
            [(p, forward_p), (q, forward_q)] => {
                if forward_p == forward_q {
                    return Err(Invalid::InconsistentOrientation {
                        first: *p,
                        second: *q,
                        edge: (a, b),
                    });
                }
            }
            more => {
                return Err(Invalid::NonManifoldEdge {
                    edge: (a, b),
                    panels: more.iter().map(|(p, _)| *p).collect(),
                });
            }
        }
    }
    Ok(())
}

/// The volume enclosed by each connected piece of the surface (closed by the free-surface plane
/// if there is one), V = ∫ (z − z₀) n_z dS by the divergence theorem with z₀ on the lid, is
/// positive when its normals point out of the body into the fluid. Each piece is checked on its
/// own: two hulls, one of them numbered the wrong way round, would pass a check of the total.
fn check_normals_point_into_fluid(mesh: &Mesh, free_surface_z: Option<f64>) -> Result<(), Invalid> {
    let z0 = free_surface_z.unwrap_or(0.0);
    let pieces = connected_pieces(mesh);
    let count = pieces.iter().max().map_or(0, |&p| p + 1);
    let mut volumes = vec![0.0; count];
    for (panel, &piece) in pieces.iter().enumerate() {
        volumes[piece] += panel_volume(mesh, panel, z0);
    }
    for (piece, &volume) in volumes.iter().enumerate() {
        if volume <= 0.0 {
            let first = pieces.iter().position(|&p| p == piece).unwrap_or(0);
            return Err(Invalid::InwardNormals {
                piece: (count > 1).then_some(first),
                volume,
            });
        }
    }
    Ok(())
}

/// The edge-connected piece of every panel, numbered 0, 1, … in order of first panel.
fn connected_pieces(mesh: &Mesh) -> Vec<usize> {
    // Union–find over panels that share an edge.
    let mut parent: Vec<usize> = (0..mesh.panels.len()).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut first_on_edge: HashMap<(usize, usize), usize> = HashMap::new();
    for (p, panel) in mesh.panels.iter().enumerate() {
        let corners = if Mesh::is_triangle(panel) { 3 } else { 4 };
        for i in 0..corners {
            let (a, b) = (panel[i], panel[(i + 1) % corners]);
            let q = *first_on_edge.entry((a.min(b), a.max(b))).or_insert(p);
            let (rp, rq) = (root(&mut parent, p), root(&mut parent, q));
            parent[rp.max(rq)] = rp.min(rq);
        }
    }
    let mut label = HashMap::new();
    (0..mesh.panels.len())
        .map(|p| {
            let r = root(&mut parent, p);
            let next = label.len();
            *label.entry(r).or_insert(next)
        })
        .collect()
}

/// One panel's share ∫ (z − z₀) n_z dS of the enclosed volume, by 2×2 Gauss quadrature (exact
/// for bilinear geometry, whose integrand is a polynomial of degree 3 in each parameter).
fn panel_volume(mesh: &Mesh, panel: usize, z0: f64) -> f64 {
    let g = 1.0 / 3f64.sqrt();
    let x = mesh.corners(panel);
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
        let mut pos = [0.0; 3];
        let mut xs = [0.0; 3];
        let mut xt = [0.0; 3];
        for i in 0..4 {
            for k in 0..3 {
                pos[k] += n[i] * x[i][k];
                xs[k] += ds[i] * x[i][k];
                xt[k] += dt[i] * x[i][k];
            }
        }
        // Weight 1 per point; the Jacobian-scaled normal is xs × xt.
        volume += (pos[2] - z0) * cross(xs, xt)[2];
    }
    volume
}

fn check_modes(model: &Model) -> Result<(), Invalid> {
    if model.modes.is_empty() {
        return Err(Invalid::NoModes);
    }
    let nodes = model.mesh.nodes.len();
    let mut names: HashMap<&str, usize> = HashMap::new();
    for (index, mode) in model.modes.iter().enumerate() {
        let r = index + 1;
        if mode.name.trim().is_empty() {
            return Err(Invalid::EmptyModeName { mode: r });
        }
        if let Some(first) = names.insert(mode.name.as_str(), r) {
            return Err(Invalid::DuplicateModeName {
                first,
                second: r,
                name: mode.name.clone(),
            });
        }
        let name = || mode.name.clone();
        if !(mode.frequency_hz.is_finite() && mode.frequency_hz >= 0.0) {
            return Err(Invalid::Frequency {
                mode: r,
                name: name(),
                frequency_hz: mode.frequency_hz,
            });
        }
        if !(mode.generalized_mass.is_finite() && mode.generalized_mass > 0.0) {
            return Err(Invalid::GeneralizedMass {
                mode: r,
                name: name(),
                mass: mode.generalized_mass,
            });
        }
        if mode.shape.len() != nodes {
            return Err(Invalid::ShapeLength {
                mode: r,
                name: name(),
                vectors: mode.shape.len(),
                nodes,
            });
        }
        if let Some(n) = mode
            .shape
            .iter()
            .position(|u| u.iter().any(|x| !x.is_finite()))
        {
            return Err(Invalid::NonFiniteDisplacement {
                mode: r,
                name: name(),
                node: n,
                displacement: mode.shape[n],
            });
        }
    }
    Ok(())
}
