//! Port/starboard symmetry: a mesh that is its own mirror image in the plane y = 0 splits every
//! problem into a part symmetric in y and a part antisymmetric in y, each solved on half the
//! surface with the mirror as one more image term (sign +1 or −1): two systems of half the size.
//! [`Split`] is the problem as the assembly and the solver see it (whole, or the two halves) and
//! recombines their solutions into potentials at every node.

use std::collections::{HashMap, HashSet};

use faer::{MatMut, MatRef};

use super::assembly::Target;
use super::kernel::Kernel;
use crate::model::{DryMode, Mesh};

/// The collocation problem as solved: the whole wetted surface with one system, or, for a mesh
/// symmetric in y, its half y > 0 with two systems, the parts of the modes symmetric (+1) and
/// antisymmetric (−1) in y.
pub(crate) struct Split {
    /// The panels integrated over (all, or those of the half y > 0), on the mesh's nodes.
    pub surface: Mesh,
    /// The modes integrated: the model's, or their symmetric parts then their antisymmetric
    /// parts (M + M).
    pub modes: Vec<DryMode>,
    /// The fluid's kernel, with the mirror images as a second group on a half.
    pub kernel: Kernel,
    /// The collocation nodes in row order; each target's unknowns are a prefix of it.
    pub order: Vec<usize>,
    /// The systems to form and solve.
    pub targets: Vec<Target>,
    /// The mirror map, if the problem is split.
    mirror: Option<Mirror>,
}

impl Split {
    /// The problem for the model's `modes` on `mesh` in a fluid of Green function `kernel`:
    /// split in two if `use_symmetry` and the mesh is its own mirror image in y = 0 (see
    /// [`detect`]), whole otherwise. Nodes with `on_free_surface` carry φ = 0 and are not
    /// collocated.
    pub fn new(
        mesh: &Mesh,
        modes: &[DryMode],
        on_free_surface: &[bool],
        kernel: Kernel,
        use_symmetry: bool,
    ) -> Split {
        let m = modes.len();
        let Some(mirror) = use_symmetry.then(|| detect(mesh)).flatten() else {
            return Split {
                surface: mesh.clone(),
                modes: modes.to_vec(),
                kernel,
                order: (0..mesh.nodes.len())
                    .filter(|&i| !on_free_surface[i])
                    .collect(),
                targets: vec![Target {
                    unknowns: mesh.nodes.len() - on_free_surface.iter().filter(|&&w| w).count(),
                    parity: 1.0,
                    modes: 0..m,
                }],
                mirror: None,
            };
        };
        let half = Mesh {
            nodes: mesh.nodes.clone(),
            panels: mirror.half_panels.iter().map(|&p| mesh.panels[p]).collect(),
        };
        let mut used = vec![false; mesh.nodes.len()];
        half.panels.iter().flatten().for_each(|&n| used[n] = true);
        let wetted = |i: &usize| used[*i] && !on_free_surface[*i];
        // Nodes off the plane y = 0 first: they are the antisymmetric part's unknowns (it
        // vanishes on the plane); the symmetric part has the plane's nodes too.
        let mut order: Vec<usize> = (0..mesh.nodes.len())
            .filter(wetted)
            .filter(|&i| mirror.node[i] != i)
            .collect();
        let off_plane = order.len();
        order.extend(
            (0..mesh.nodes.len())
                .filter(wetted)
                .filter(|&i| mirror.node[i] == i),
        );
        let mut parts = mirror.modes_with_parity(modes, 1.0);
        parts.extend(mirror.modes_with_parity(modes, -1.0));
        Split {
            surface: half,
            modes: parts,
            kernel: kernel.on_half_symmetric_in_y(),
            targets: vec![
                Target {
                    unknowns: order.len(),
                    parity: 1.0,
                    modes: 0..m,
                },
                Target {
                    unknowns: off_plane,
                    parity: -1.0,
                    modes: m..2 * m,
                },
            ],
            order,
            mirror: Some(mirror),
        }
    }

    /// True if the mesh was found symmetric and the problem split into two halves.
    pub fn is_split(&self) -> bool {
        self.mirror.is_some()
    }

    /// Adds the solution `phi` (unknowns × modes, per unit ṗ_r, in m²) of `target` into the
    /// `potentials` at every node (nodes × modes): unknown u is the potential at its node and,
    /// times the target's parity, at its mirror node. Sets the free terms of both from the
    /// system's `system_free_terms`.
    pub fn recombine(
        &self,
        target: &Target,
        phi: MatRef<f64>,
        system_free_terms: &[f64],
        mut potentials: MatMut<f64>,
        free_terms: &mut [Option<f64>],
    ) {
        for (u, &node) in self.order[..target.unknowns].iter().enumerate() {
            let image = self
                .mirror
                .as_ref()
                .map_or(node, |mirror| mirror.node[node]);
            for r in 0..phi.ncols() {
                potentials[(node, r)] += phi[(u, r)];
                if image != node {
                    potentials[(image, r)] += target.parity * phi[(u, r)];
                }
            }
            free_terms[node] = Some(system_free_terms[u]);
            free_terms[image] = Some(system_free_terms[u]);
        }
    }
}

/// The mirror y → −y of a symmetric mesh.
pub(crate) struct Mirror {
    /// `node[i]` is the node at (x, −y, z) of node i (i itself on the plane y = 0).
    pub node: Vec<usize>,
    /// The panels on the side y > 0 (by centroid): exactly half of them.
    pub half_panels: Vec<usize>,
}

/// Finds the mirror map of the mesh, if every node and every panel has a mirror image within
/// [`Mesh::length_tolerance`]; `None` otherwise (the full system is then solved).
pub(crate) fn detect(mesh: &Mesh) -> Option<Mirror> {
    let tolerance = mesh.length_tolerance();
    if tolerance <= 0.0 || mesh.panels.len() % 2 != 0 {
        return None;
    }
    // Nodes are looked up on a grid of cells 1000 tolerances wide, each image among the nodes
    // of its cell and the 26 around it: a node may lie near a cell's boundary, and distinct
    // nodes may share a cell (the graded mesh has mirror pairs 0.1 mm apart astride the plane
    // at the bundled ship's sternpost). Its mirror is the one node within a tolerance of the
    // image; none, or two (duplicate nodes), and the mesh is not treated as symmetric.
    let cell = 1e3 * tolerance;
    let key = |p: [f64; 3]| p.map(|c| (c / cell).floor() as i64);
    let mut by_key: HashMap<[i64; 3], Vec<usize>> = HashMap::with_capacity(mesh.nodes.len());
    for (i, &p) in mesh.nodes.iter().enumerate() {
        by_key.entry(key(p)).or_default().push(i);
    }
    let mut node = Vec::with_capacity(mesh.nodes.len());
    for &p in &mesh.nodes {
        let image = [p[0], -p[1], p[2]];
        let [a, b, c] = key(image);
        let mut found = None;
        for da in -1..=1 {
            for db in -1..=1 {
                for dc in -1..=1 {
                    for &j in by_key.get(&[a + da, b + db, c + dc]).into_iter().flatten() {
                        let q = mesh.nodes[j];
                        let gap = (q[0] - image[0]).abs()
                            + (q[1] - image[1]).abs()
                            + (q[2] - image[2]).abs();
                        if gap <= tolerance && found.replace(j).is_some() {
                            return None;
                        }
                    }
                }
            }
        }
        node.push(found?);
    }
    if (0..node.len()).any(|i| node[node[i]] != i) {
        return None;
    }
    // A panel keyed by its nodes in ascending order. A triangle repeats one of its nodes, and
    // which one depends on how it was written ([a, b, c, c] or [c, a, b, b]), so it is keyed by
    // its three distinct nodes with the largest repeated.
    let sorted = |panel: [usize; 4]| {
        let mut p = panel;
        p.sort_unstable();
        if p[1] == p[0] || p[2] == p[1] || p[3] == p[2] {
            let [a, b, c, d] = p;
            let (lo, mid, hi) = if a == b {
                (a, c, d)
            } else if b == c {
                (a, b, d)
            } else {
                (a, b, c)
            };
            p = [lo, mid, hi, hi];
        }
        p
    };
    let panels: HashSet<[usize; 4]> = mesh.panels.iter().map(|&p| sorted(p)).collect();
    let mut half_panels = Vec::with_capacity(mesh.panels.len() / 2);
    for (index, &panel) in mesh.panels.iter().enumerate() {
        let image = sorted(panel.map(|n| node[n]));
        if image == sorted(panel) || !panels.contains(&image) {
            return None;
        }
        let centroid_y: f64 = panel.iter().map(|&n| mesh.nodes[n][1]).sum();
        if centroid_y > 0.0 {
            // The half y > 0 must lie wholly on its side of the plane, or a mirror pair of
            // nodes would both become unknowns of the half problem.
            if panel.iter().any(|&n| mesh.nodes[n][1] < -tolerance) {
                return None;
            }
            half_panels.push(index);
        }
    }
    (2 * half_panels.len() == mesh.panels.len()).then_some(Mirror { node, half_panels })
}

impl Mirror {
    /// The part of each mode with parity `parity` (+1 symmetric, −1 antisymmetric in y):
    /// u^±_i = ½ (u_i ± M u_m(i)), M = diag(1, −1, 1) the mirror.
    pub fn modes_with_parity(&self, modes: &[DryMode], parity: f64) -> Vec<DryMode> {
        modes
            .iter()
            .map(|mode| DryMode {
                shape: (0..mode.shape.len())
                    .map(|i| {
                        let (u, v) = (mode.shape[i], mode.shape[self.node[i]]);
                        [
                            0.5 * (u[0] + parity * v[0]),
                            0.5 * (u[1] - parity * v[1]),
                            0.5 * (u[2] + parity * v[2]),
                        ]
                    })
                    .collect(),
                ..mode.clone()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::bodies;

    /// The floating hemisphere is its own mirror: every node maps to its image and back, and
    /// exactly half the panels lie on the side y > 0.
    #[test]
    fn a_symmetric_mesh_is_detected_with_its_mirror_map() {
        let mesh = bodies::floating_hemisphere(1.0, 6);
        let mirror = detect(&mesh).expect("symmetric");
        for (i, &j) in mirror.node.iter().enumerate() {
            assert_eq!(mirror.node[j], i);
            let (p, q) = (mesh.nodes[i], mesh.nodes[j]);
            assert!((p[0] - q[0]).abs() + (p[1] + q[1]).abs() + (p[2] - q[2]).abs() < 1e-12);
        }
        assert_eq!(2 * mirror.half_panels.len(), mesh.panels.len());
    }

    /// Moving one node off its mirror position makes the mesh asymmetric: no mirror, the full
    /// system is solved.
    #[test]
    fn a_mesh_with_one_node_moved_is_not_symmetric() {
        let mut mesh = bodies::floating_hemisphere(1.0, 6);
        let off_plane = mesh.nodes.iter().position(|p| p[1] > 0.1).unwrap();
        mesh.nodes[off_plane][0] += 1e-3;
        assert!(detect(&mesh).is_none());
    }

    /// The two parities of a mode add up to the mode, and each has its parity under the mirror:
    /// u^±(m(i)) = ±M u^±(i), M = diag(1, −1, 1).
    #[test]
    fn mode_parities_add_up_to_the_mode() {
        let mesh = bodies::floating_hemisphere(1.0, 4);
        let mirror = detect(&mesh).unwrap();
        let shape: Vec<[f64; 3]> = mesh
            .nodes
            .iter()
            .map(|p| [p[1] + 0.3 * p[0], p[0] * p[2], 1.0 + p[1]])
            .collect();
        let mode = DryMode {
            name: "test".to_string(),
            frequency_hz: 1.0,
            generalized_mass: 1.0,
            shape,
        };
        let modes = std::slice::from_ref(&mode);
        let plus = &mirror.modes_with_parity(modes, 1.0)[0].shape;
        let minus = &mirror.modes_with_parity(modes, -1.0)[0].shape;
        for i in 0..mesh.nodes.len() {
            let m = mirror.node[i];
            for k in 0..3 {
                assert!((plus[i][k] + minus[i][k] - mode.shape[i][k]).abs() < 1e-15);
                let flip = if k == 1 { -1.0 } else { 1.0 };
                assert!((plus[m][k] - flip * plus[i][k]).abs() < 1e-15);
                assert!((minus[m][k] + flip * minus[i][k]).abs() < 1e-15);
            }
        }
    }

    /// Mirror pairs closer than the lookup's cell (1000 length tolerances), astride the plane,
    /// and a node a hair from a cell's boundary: each still finds its mirror.
    #[test]
    fn close_mirror_pairs_are_found() {
        let mut mesh = bodies::floating_hemisphere(1.0, 6);
        let tolerance = mesh.length_tolerance();
        let (i, j) = (0..mesh.nodes.len())
            .find_map(|i| {
                let p = mesh.nodes[i];
                (p[1] > 0.1).then(|| {
                    let j = (0..mesh.nodes.len())
                        .find(|&j| {
                            let q = mesh.nodes[j];
                            (q[0] - p[0]).abs() + (q[1] + p[1]).abs() + (q[2] - p[2]).abs() < 1e-12
                        })
                        .expect("a mirror");
                    (i, j)
                })
            })
            .expect("a node off the plane");
        // Both moved to y = ±100 tolerances, x onto a cell boundary (1000 tolerances).
        let x = (mesh.nodes[i][0] / (1e3 * tolerance)).round() * 1e3 * tolerance;
        mesh.nodes[i][1] = 100.0 * tolerance;
        mesh.nodes[j][1] = -100.0 * tolerance;
        mesh.nodes[i][0] = x + 1e-3 * tolerance;
        mesh.nodes[j][0] = x - 1e-3 * tolerance;
        let mirror = detect(&mesh).expect("symmetric");
        assert_eq!((mirror.node[i], mirror.node[j]), (j, i));
    }
}
