//! Automatic grading of the BEM mesh toward sharp edges (bilges, chines, knife-edge stems).
//!
//! At an edge where the wetted surface turns by a finite angle the flow is singular (φ − φ_edge
//! ~ r^(2/3) at a right-angled convex edge), and uniform panels converge at order ~1 there
//! instead of 2. The panels next to such an edge are split, for the BEM only, into strips
//! parallel to the edge whose widths halve toward it: breakpoints 0, 2⁻ᴸ, …, ¼, ½, 1 of the
//! panel's parameter across the edge (L = [`EdgeGrading::levels`]). The strips are the exact
//! sub-patches of the bilinear panel and the mode shapes are interpolated bilinearly on them,
//! so the surface and the dry modes are the user's (exactly so on flat faces); only the number
//! of unknowns grows, along the edges.
//!
//! The waterline is graded toward as well (all of it) if a mode moves it across the hull: the image of
//! the body that φ = 0 on the free surface implies has there the opposite normal velocity, a
//! jump of the Neumann datum (sway of a wall-sided barge), which limited the barge's sway error
//! as much as its bilges did (build/bench/edges.rs).
//!
//! A panel side is a sharp edge if the normals of its two panels, at the side's midpoint, differ
//! by more than [`EdgeGrading::min_angle_deg`]. The split must stay conforming (no hanging
//! nodes): a panel side is split alike by both its panels, or by neither; where the two would
//! differ (an edge that ends at a node) both panels give up the grading in that direction,
//! repeated until the mesh is conforming. A triangle (n4 = n3) is split like a quad whose side
//! t = 1 is collapsed: its strips next to that corner are triangles. (On a triangulated face the
//! diagonal two triangles share often gets different breakpoints from each, and then neither is
//! graded across it: raising the grading of the neighbour instead is not done.)

use std::collections::HashMap;

use crate::bilinear;
use crate::geometry::dot;
use crate::model::{DryMode, Mesh};

/// When and how finely [`generalized_added_mass`](super::generalized_added_mass) grades the mesh
/// toward sharp edges.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EdgeGrading {
    /// A side whose two panels' normals differ by more than this (degrees) is a sharp edge.
    pub min_angle_deg: f64,
    /// Strips across each panel next to an edge: L + 1 (widths 2⁻ᴸ, 2⁻ᴸ, 2⁻ᴸ⁺¹, …, ½ of it).
    pub levels: usize,
    /// Grade toward the waterline too (the mesh's sides on the free surface): there the
    /// normal velocity of a lateral mode jumps against its image (φ = 0 makes the image sway
    /// the other way), which limited the barge's sway at 4 224 panels to 0.6 of the error of
    /// the ungraded mesh with the edges graded alone, 0.39 with the waterline too.
    pub waterline: bool,
}

impl Default for EdgeGrading {
    /// 30° (a coarse smooth hull turns by far less between neighbours), two levels, the
    /// waterline graded: see the study in build/bench/edges.rs.
    fn default() -> EdgeGrading {
        EdgeGrading {
            min_angle_deg: 30.0,
            levels: 2,
            waterline: true,
        }
    }
}

/// The normal velocity at the waterline, relative to the mode's largest displacement, above
/// which its jump against the image is graded toward. Sway of a wall-sided hull has 1; heave of
/// a wall-sided hull and the radial modes of a floating hemisphere have 0, heave of the
/// hemisphere only the tilt of its chord panels at the waterline (0.1 at 8 panels a quarter
/// circle, 0.2 at 4), which is not a jump of the flow.
const WATERLINE_FLOW: f64 = 0.25;

/// The graded mesh and its modes. The user's nodes come first, at their own indices.
pub(crate) struct Graded {
    pub mesh: Mesh,
    pub modes: Vec<DryMode>,
}

/// Grading of one parameter direction of a panel: toward its low end (0), its high end (1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Toward {
    low: bool,
    high: bool,
}

impl Toward {
    /// The breakpoints in [0, 1], increasing, 0 and 1 included. All are dyadic fractions, so
    /// 1 − u is exact and a side's breakpoints read alike from both its ends.
    fn breakpoints(self, levels: usize) -> Vec<f64> {
        let mut points = vec![0.0, 1.0];
        let half = |k: usize| 0.5f64.powi(k as i32);
        if self.low {
            points.extend((1..=levels).map(half));
        }
        if self.high {
            points.extend((1..=levels).map(|k| 1.0 - half(k)));
        }
        points.sort_by(f64::total_cmp);
        points.dedup();
        points
    }
}

/// The sides of a quad in panel order: side k joins corner k and corner k + 1; its direction
/// (0: s on sides 0 and 2, 1: t on sides 1 and 3) and the parameter along it from corner k.
fn side_parameter(side: usize, u: f64) -> f64 {
    if side < 2 { u } else { 1.0 - u }
}

/// Grades `mesh` toward its sharp edges; `None` if no panel is graded (the mesh is used as it
/// is).
pub(crate) fn grade(
    mesh: &Mesh,
    modes: &[DryMode],
    grading: &EdgeGrading,
    free_surface_z: Option<f64>,
) -> Option<Graded> {
    if grading.levels == 0 {
        return None;
    }
    let tolerance = mesh.length_tolerance();
    let canonical = with_canonical_triangles(mesh);
    let mesh = &canonical;
    let panels = &mesh.panels;
    // The panels on each side, keyed by its nodes (lower index first).
    let key = |a: usize, b: usize| (a.min(b), a.max(b));
    let mut sides: HashMap<(usize, usize), Vec<(usize, usize)>> = HashMap::new();
    for (p, panel) in panels.iter().enumerate() {
        for k in 0..4 {
            let (a, b) = (panel[k], panel[(k + 1) % 4]);
            if a != b {
                sides.entry(key(a, b)).or_default().push((p, k));
            }
        }
    }
    let midpoint_normal = |p: usize, k: usize| {
        let (s, t) = [(0.5, 0.0), (1.0, 0.5), (0.5, 1.0), (0.0, 0.5)][k];
        let n = bilinear::normal(&mesh.corners(p), s, t);
        let length = dot(n, n).sqrt();
        n.map(|v| v / length)
    };
    let cos_min = grading.min_angle_deg.to_radians().cos();
    // The largest displacement of each mode, in m per unit p.
    let scales: Vec<f64> = modes
        .iter()
        .map(|m| {
            m.shape
                .iter()
                .map(|&u| dot(u, u).sqrt())
                .fold(0.0, f64::max)
        })
        .collect();
    // grade[p][d]: panel p's grading in direction d (0: s, 1: t).
    let mut grade = vec![[Toward::default(); 2]; panels.len()];
    let mark = |grade: &mut [[Toward; 2]], panel: usize, side: usize| {
        // Sides 3 and 1 bound s (s = 0, 1); sides 0 and 2 bound t.
        match side {
            3 => grade[panel][0].low = true,
            1 => grade[panel][0].high = true,
            0 => grade[panel][1].low = true,
            _ => grade[panel][1].high = true,
        }
    };
    // The quads' sides on the waterline (open sides with both nodes on the free surface). They
    // are graded all or none, so that a panel whose mode has no flow across the waterline (the
    // end of a swaying barge) does not break the conformity with its graded neighbour.
    let on_surface =
        |n: usize| free_surface_z.is_some_and(|z| (mesh.nodes[n][2] - z).abs() <= tolerance);
    let waterline: Vec<(usize, usize)> = sides
        .values()
        .filter_map(|users| match users[..] {
            [(p, k)] if on_surface(panels[p][k]) && on_surface(panels[p][(k + 1) % 4]) => {
                Some((p, k))
            }
            _ => None,
        })
        .collect();
    if grading.waterline
        && waterline
            .iter()
            .any(|&(p, k)| crosses_waterline(mesh, modes, &scales, p, [k, (k + 1) % 4]))
    {
        for &(p, k) in &waterline {
            mark(&mut grade, p, k);
        }
    }
    for users in sides.values() {
        if let [(p, k), (q, l)] = users[..] {
            let cos = dot(midpoint_normal(p, k), midpoint_normal(q, l));
            if cos < cos_min {
                mark(&mut grade, p, k);
                mark(&mut grade, q, l);
            }
        }
    }
    // A side's breakpoints, as fractions from its lower-numbered node.
    let on_side = |grade: &[[Toward; 2]], p: usize, k: usize| -> Vec<f64> {
        let panel = panels[p];
        let direction = if k % 2 == 0 { 0 } else { 1 };
        let mut u: Vec<f64> = grade[p][direction]
            .breakpoints(grading.levels)
            .into_iter()
            .map(|v| side_parameter(k, v))
            .collect();
        if panel[k] > panel[(k + 1) % 4] {
            u.iter_mut().for_each(|v| *v = 1.0 - *v);
        }
        u.sort_by(f64::total_cmp);
        u
    };
    loop {
        let mut changed = false;
        for users in sides.values() {
            let conforming = match users[..] {
                [_] => true,
                [(p, k), (q, l)] => on_side(&grade, p, k) == on_side(&grade, q, l),
                _ => users
                    .iter()
                    .all(|&(p, k)| on_side(&grade, p, k) == vec![0.0, 1.0]),
            };
            if !conforming {
                for &(p, k) in users {
                    let direction = if k % 2 == 0 { 0 } else { 1 };
                    if grade[p][direction] != Toward::default() {
                        grade[p][direction] = Toward::default();
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    if grade.iter().all(|g| *g == [Toward::default(); 2]) {
        return None;
    }
    Some(subdivide(mesh, modes, &grade, grading.levels))
}

/// True if some mode moves the corners `corners` of panel `p` (on the waterline) across the
/// surface by more than [`WATERLINE_FLOW`] of its largest displacement: the image the free
/// surface φ = 0 implies has the opposite normal velocity there, a jump of the Neumann datum.
fn crosses_waterline(
    mesh: &Mesh,
    modes: &[DryMode],
    scales: &[f64],
    p: usize,
    corners: [usize; 2],
) -> bool {
    let panel = mesh.panels[p];
    let x = mesh.corners(p);
    corners.iter().any(|&c| {
        let (s, t) = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)][c];
        let n = bilinear::normal(&x, s, t);
        let n = n.map(|v| v / dot(n, n).sqrt());
        modes
            .iter()
            .zip(scales)
            .any(|(mode, &scale)| dot(mode.shape[panel[c]], n).abs() > WATERLINE_FLOW * scale)
    })
}

/// The mesh with each triangle's corners rotated (orientation kept) so that its collapsed
/// corner, the one its strips next to side t = 1 close on, is the corner opposite its longest
/// side; ties go to the least (x, |y|, z). The choice is geometric, so mirror-image triangles
/// written with different repeated nodes are graded into mirror-image strips.
fn with_canonical_triangles(mesh: &Mesh) -> Mesh {
    let panels = mesh
        .panels
        .iter()
        .map(|&panel| {
            if !Mesh::is_triangle(&panel) {
                return panel;
            }
            let v = [panel[0], panel[1], panel[2]];
            let opposite = |k: usize| {
                let (a, b) = (mesh.nodes[v[(k + 1) % 3]], mesh.nodes[v[(k + 2) % 3]]);
                let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
                dot(d, d)
            };
            let key = |k: usize| {
                let x = mesh.nodes[v[k]];
                (opposite(k), -x[0], -x[1].abs(), -x[2])
            };
            let apex = (0..3)
                .max_by(|&a, &b| key(a).partial_cmp(&key(b)).expect("finite coordinates"))
                .expect("three corners");
            let (a, b, c) = (v[(apex + 1) % 3], v[(apex + 2) % 3], v[apex]);
            [a, b, c, c]
        })
        .collect();
    Mesh {
        nodes: mesh.nodes.clone(),
        panels,
    }
}

/// Where a node of the graded mesh lies in the user's mesh (so that panels sharing it find it).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Place {
    Node(usize),
    /// On the side from node a to node b (a < b), at the dyadic fraction from a (bits).
    Side(usize, usize, u64),
    Interior(usize, usize, usize),
}

fn subdivide(mesh: &Mesh, modes: &[DryMode], grade: &[[Toward; 2]], levels: usize) -> Graded {
    let mut nodes: Vec<[f64; 3]> = mesh.nodes.clone();
    let mut shapes: Vec<Vec<[f64; 3]>> = modes.iter().map(|m| m.shape.clone()).collect();
    let mut places: HashMap<Place, usize> =
        (0..mesh.nodes.len()).map(|i| (Place::Node(i), i)).collect();
    let mut graded_panels = Vec::with_capacity(mesh.panels.len());
    let lerp = |a: [f64; 3], b: [f64; 3], u: f64| std::array::from_fn(|k| a[k] + u * (b[k] - a[k]));
    for (p, panel) in mesh.panels.iter().enumerate() {
        if grade[p] == [Toward::default(); 2] {
            graded_panels.push(*panel);
            continue;
        }
        let s_points = grade[p][0].breakpoints(levels);
        let t_points = grade[p][1].breakpoints(levels);
        let corners = mesh.corners(p);
        let mut index = |i: usize, j: usize| -> usize {
            let (s, t) = (s_points[i], t_points[j]);
            let last = (s_points.len() - 1, t_points.len() - 1);
            let corner = match (i, j) {
                (0, 0) => Some(0),
                (a, 0) if a == last.0 => Some(1),
                (a, b) if (a, b) == last => Some(2),
                (0, b) if b == last.1 => Some(3),
                _ => None,
            };
            if let Some(c) = corner {
                return panel[c];
            }
            // A triangle's side t = 1 is its collapsed corner.
            if j == last.1 && Mesh::is_triangle(panel) {
                return panel[2];
            }
            // On a side: (side, parameter from its first corner).
            let side = if j == 0 {
                Some((0, s))
            } else if i == last.0 {
                Some((1, t))
            } else if j == last.1 {
                Some((2, 1.0 - s))
            } else if i == 0 {
                Some((3, 1.0 - t))
            } else {
                None
            };
            let place = match side {
                Some((k, u)) => {
                    let (a, b) = (panel[k], panel[(k + 1) % 4]);
                    let (lo, hi, f) = if a < b { (a, b, u) } else { (b, a, 1.0 - u) };
                    Place::Side(lo, hi, f.to_bits())
                }
                None => Place::Interior(p, i, j),
            };
            *places.entry(place).or_insert_with(|| {
                let shape = bilinear::shape(s, t);
                let interpolate = |values: [[f64; 3]; 4]| -> [f64; 3] {
                    std::array::from_fn(|k| (0..4).map(|c| shape[c] * values[c][k]).sum())
                };
                let position = match place {
                    Place::Side(lo, hi, f) => {
                        lerp(mesh.nodes[lo], mesh.nodes[hi], f64::from_bits(f))
                    }
                    _ => interpolate(corners),
                };
                nodes.push(position);
                for (shape_r, mode) in shapes.iter_mut().zip(modes) {
                    let value = match place {
                        Place::Side(lo, hi, f) => {
                            lerp(mode.shape[lo], mode.shape[hi], f64::from_bits(f))
                        }
                        _ => interpolate(panel.map(|n| mode.shape[n])),
                    };
                    shape_r.push(value);
                }
                nodes.len() - 1
            })
        };
        for j in 0..t_points.len() - 1 {
            for i in 0..s_points.len() - 1 {
                graded_panels.push([
                    index(i, j),
                    index(i + 1, j),
                    index(i + 1, j + 1),
                    index(i, j + 1),
                ]);
            }
        }
    }
    let graded_modes = modes
        .iter()
        .zip(shapes)
        .map(|(mode, shape)| DryMode {
            shape,
            ..mode.clone()
        })
        .collect();
    Graded {
        mesh: Mesh {
            nodes,
            panels: graded_panels,
        },
        modes: graded_modes,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::bodies;

    fn linear_mode(mesh: &Mesh) -> DryMode {
        DryMode {
            name: "linear".into(),
            frequency_hz: 1.0,
            generalized_mass: 1.0,
            shape: mesh
                .nodes
                .iter()
                .map(|x| [x[1] - 2.0 * x[2], 0.5 * x[0], x[0] + x[1]])
                .collect(),
        }
    }

    /// The closed box is graded along all its edges into a watertight, conforming mesh (every
    /// side shared by exactly two panels) of the same surface, with the user's nodes first and a
    /// linear mode field interpolated exactly.
    /// The same closed box with every other panel split into two triangles written with
    /// different repeated corners.
    fn half_triangulated_box() -> Mesh {
        let mut mesh = bodies::box_barge(2.0, 1.0, 1.0, [4, 2, 2], false);
        let panels = std::mem::take(&mut mesh.panels);
        for (p, [a, b, c, d]) in panels.into_iter().enumerate() {
            if p % 2 == 0 {
                mesh.panels.extend([[a, b, c, c], [c, d, a, a]]);
            } else {
                mesh.panels.push([a, b, c, d]);
            }
        }
        mesh
    }

    #[test]
    fn graded_closed_box_is_conforming_and_interpolates_exactly() {
        // Every panel of the 4 × 2 × 2 box touches an edge, most of them two: the quads give
        // 6.6 times their number. Half triangulated, 1.4 times: the diagonal a triangle shares
        // with its twin carries both triangles' breakpoints, which differ, so the conformity
        // rule drops the grading of many (a known limit, see the module doc).
        for (mesh, factor) in [
            (bodies::box_barge(2.0, 1.0, 1.0, [4, 2, 2], false), 6.0),
            (half_triangulated_box(), 1.3),
        ] {
            check_graded_box(mesh, factor);
        }
    }

    fn check_graded_box(mesh: Mesh, factor: f64) {
        let mode = linear_mode(&mesh);
        let graded = grade(&mesh, &[mode], &EdgeGrading::default(), None).expect("graded");
        let ratio = graded.mesh.panels.len() as f64 / mesh.panels.len() as f64;
        assert!(ratio > factor, "{ratio}");
        assert_eq!(graded.mesh.nodes[..mesh.nodes.len()], mesh.nodes[..]);
        let mut sides: HashMap<(usize, usize), usize> = HashMap::new();
        for panel in &graded.mesh.panels {
            for k in 0..4 {
                let (a, b) = (panel[k], panel[(k + 1) % 4]);
                if a != b {
                    *sides.entry((a.min(b), a.max(b))).or_default() += 1;
                }
            }
        }
        assert!(sides.values().all(|&n| n == 2), "hanging nodes or holes");
        let area = |m: &Mesh| -> f64 {
            (0..m.panels.len())
                .map(|p| {
                    let n = bilinear::normal(&m.corners(p), 0.5, 0.5);
                    dot(n, n).sqrt()
                })
                .sum()
        };
        // Flat rectangles and triangles (as collapsed quads): the centre normal's length is the
        // exact area.
        assert!((area(&graded.mesh) - area(&mesh)).abs() < 1e-12 * area(&mesh));
        let exact = linear_mode(&graded.mesh);
        for (u, v) in graded.modes[0].shape.iter().zip(&exact.shape) {
            assert!(
                (0..3).all(|k| (u[k] - v[k]).abs() < 1e-13),
                "{u:?} vs {v:?}"
            );
        }
    }

    /// A cubed sphere turns by less than 30° between neighbours even at 4 panels a face side,
    /// and a floating hemisphere in heave has no flow across the waterline (at 4 panels a
    /// quarter circle its chord panels tilt by 0.2 there): neither is graded. The floating box
    /// in sway is graded toward its waterline as well as its edges.
    #[test]
    fn smooth_bodies_and_quiet_waterlines_are_not_graded() {
        let sphere = bodies::sphere(1.0, 4);
        let mode = linear_mode(&sphere);
        assert!(grade(&sphere, &[mode], &EdgeGrading::default(), None).is_none());
        let hemisphere = bodies::floating_hemisphere(1.0, 4);
        let heave = DryMode {
            shape: bodies::translation_shape(&hemisphere, [0.0, 0.0, 1.0]),
            ..linear_mode(&hemisphere)
        };
        assert!(grade(&hemisphere, &[heave], &EdgeGrading::default(), Some(0.0)).is_none());
        let barge = bodies::box_barge(4.0, 2.0, 1.0, [4, 2, 1], true);
        let sway = |mesh: &Mesh| DryMode {
            shape: bodies::translation_shape(mesh, [0.0, 1.0, 0.0]),
            ..linear_mode(mesh)
        };
        let count = |waterline| {
            let grading = EdgeGrading {
                waterline,
                ..EdgeGrading::default()
            };
            grade(&barge, &[sway(&barge)], &grading, Some(0.0))
                .expect("graded")
                .mesh
                .nodes
                .len()
        };
        // Edges only: the 4 × 1 sides and 2 × 1 ends are split into 3 strips toward the bilge
        // and the vertical edges; with the waterline, into strips toward both ends.
        assert!(
            count(true) > count(false),
            "{} vs {}",
            count(true),
            count(false)
        );
    }
}
