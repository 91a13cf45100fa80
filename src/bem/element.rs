//! One panel of the mesh as a boundary element: its nodes and corners, the size and centroid the
//! quadrature is chosen by, and its samples at quadrature points. The bilinear map, shape
//! functions, tangents and normal are [`crate::bilinear`]'s.

use crate::bilinear;
use crate::geometry::distance;
use crate::model::Mesh;

use super::quadrature::Point;

/// The geometry of one panel.
#[derive(Clone, Debug)]
pub(crate) struct Element {
    /// Node indices in panel order.
    pub nodes: [usize; 4],
    pub corners: [[f64; 3]; 4],
    /// The mean of its distinct corners, in m (where the quadrature rule is chosen from).
    pub centroid: [f64; 3],
    /// The largest distance between two corners, in m.
    pub size: f64,
}

/// The element's data at one quadrature point, the weight folded into `normal`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sample {
    pub x: [f64; 3],
    pub shape: [f64; 4],
    /// (∂x/∂s × ∂x/∂t)·weight: the outward normal times the area element dS, in m².
    pub normal: [f64; 3],
}

impl Sample {
    /// Zero everywhere: what an array of samples starts from before it is filled.
    const ZERO: Sample = Sample {
        x: [0.0; 3],
        shape: [0.0; 4],
        normal: [0.0; 3],
    };
}

impl Element {
    pub fn new(mesh: &Mesh, panel: usize) -> Element {
        let nodes = mesh.panels[panel];
        let corners = mesh.corners(panel);
        // The mean of the distinct corners (a triangle's repeated node counted once).
        let distinct = if Mesh::is_triangle(&nodes) { 3 } else { 4 };
        let mut centroid = [0.0; 3];
        for c in &corners[..distinct] {
            for k in 0..3 {
                centroid[k] += c[k] / distinct as f64;
            }
        }
        let mut size: f64 = 0.0;
        for a in 0..4 {
            for b in a + 1..4 {
                size = size.max(distance(corners[a], corners[b]));
            }
        }
        Element {
            nodes,
            corners,
            centroid,
            size,
        }
    }

    /// True if the panel is a triangle (n4 == n3).
    pub fn is_triangle(&self) -> bool {
        Mesh::is_triangle(&self.nodes)
    }

    /// The same triangle with its corners renumbered so that its corner `corner` comes first
    /// (and the collapsed edge lies opposite it). Geometry and shape functions are unchanged,
    /// since both are linear on a triangle.
    pub fn triangle_from(&self, corner: usize) -> Element {
        let order = match corner {
            0 => [0, 1, 2, 2],
            1 => [1, 2, 0, 0],
            _ => [2, 0, 1, 1],
        };
        Element {
            nodes: order.map(|k| self.nodes[k]),
            corners: order.map(|k| self.corners[k]),
            centroid: self.centroid,
            size: self.size,
        }
    }

    /// The sample at parameter (s, t) with quadrature weight `weight`.
    #[inline(always)]
    pub fn sample(&self, s: f64, t: f64, weight: f64) -> Sample {
        let shape = bilinear::shape(s, t);
        let n = bilinear::normal(&self.corners, s, t);
        Sample {
            x: bilinear::position(&self.corners, &shape),
            shape,
            normal: [n[0] * weight, n[1] * weight, n[2] * weight],
        }
    }

    /// [`Element::samples`] of a rule of `N` points, on the stack. (A plain loop: through
    /// `std::array::from_fn` it was not inlined into the assembly's AVX2 copy.)
    #[inline(always)]
    pub fn samples_of<const N: usize>(
        &self,
        rule: &[Point; N],
        s0: f64,
        t0: f64,
        h: f64,
    ) -> [Sample; N] {
        let mut samples = [Sample::ZERO; N];
        for (sample, p) in samples.iter_mut().zip(rule) {
            *sample = self.piece_sample(p, s0, t0, h);
        }
        samples
    }

    /// The sample of the rule's point `p` mapped to the sub-square [s0, s0 + h] × [t0, t0 + h].
    #[inline(always)]
    fn piece_sample(&self, p: &Point, s0: f64, t0: f64, h: f64) -> Sample {
        self.sample(s0 + h * p.s, t0 + h * p.t, h * h * p.weight)
    }

    /// Samples of a rule on the sub-square [s0, s0 + h] × [t0, t0 + h] of the parameter square.
    pub fn samples(&self, rule: &[Point], s0: f64, t0: f64, h: f64) -> Vec<Sample> {
        rule.iter()
            .map(|p| self.piece_sample(p, s0, t0, h))
            .collect()
    }
}
