//! The wetted-surface mesh: nodes and quadrilateral panels.

use serde::{Deserialize, Serialize};

/// A panel: four 0-based node indices, ordered so that the right-hand normal
/// ((n2 − n1) × (n4 − n1) at the first corner) points out of the body into the fluid.
/// A triangle repeats its last node (n4 == n3).
pub type Panel = [usize; 4];

/// The wetted surface: node coordinates in m and the panels that join them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mesh {
    /// Node coordinates [x, y, z] in m; z is up.
    pub nodes: Vec<[f64; 3]>,
    /// Panels, each four indices into `nodes`.
    pub panels: Vec<Panel>,
}

impl Mesh {
    /// True if the panel is a triangle written as a degenerate quad (n4 == n3).
    pub fn is_triangle(panel: &Panel) -> bool {
        panel[3] == panel[2]
    }

    /// The corner coordinates of panel `index`, in panel order.
    pub fn corners(&self, index: usize) -> [[f64; 3]; 4] {
        self.panels[index].map(|n| self.nodes[n])
    }

    /// The length of the diagonal of the axis-aligned bounding box, in m (0 for an empty mesh).
    pub fn bounding_box_diagonal(&self) -> f64 {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for node in &self.nodes {
            for k in 0..3 {
                lo[k] = lo[k].min(node[k]);
                hi[k] = hi[k].max(node[k]);
            }
        }
        if self.nodes.is_empty() {
            return 0.0;
        }
        ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2) + (hi[2] - lo[2]).powi(2)).sqrt()
    }

    /// The tolerance in m within which two coordinates are taken as equal, e.g. a node as lying
    /// on the free surface: 1e-9 of the bounding-box diagonal.
    pub fn length_tolerance(&self) -> f64 {
        1e-9 * self.bounding_box_diagonal()
    }

    /// Indices of the nodes that lie on the plane z = `z` (within [`Mesh::length_tolerance`]).
    pub fn nodes_on_plane(&self, z: f64) -> Vec<usize> {
        let tol = self.length_tolerance();
        (0..self.nodes.len())
            .filter(|&i| (self.nodes[i][2] - z).abs() <= tol)
            .collect()
    }
}
