//! Mode mapping: a point of the panel mesh takes the FE displacement of the nearest FE shell
//! element, interpolated with that element's own shape functions at the point's projection.
//!
//! The projection minimises |x(ξ, η) − p| over the element's parameter domain (the square
//! [−1, 1]² for quadrilaterals, the triangle ξ, η ≥ 0, ξ + η ≤ 1) by projected Gauss–Newton
//! steps. A point that coincides with an element node takes that node's natural coordinates, so
//! that the shape functions are exactly 1 and 0 there: where the panel mesh is the FE mesh the
//! mapping is the identity to the last bit.

use std::collections::HashMap;

use super::ShellShape;
use crate::geometry::{distance, dot, sub};

/// One FE shell element as a projection target: its shape, node positions and a label.
#[derive(Clone, Debug)]
pub struct Target {
    pub shape: ShellShape,
    /// Node positions in element node order (corners, then midside nodes).
    pub nodes: Vec<[f64; 3]>,
    /// The element's size: its longest corner-to-corner distance.
    pub size: f64,
}

impl Target {
    pub fn new(shape: ShellShape, nodes: Vec<[f64; 3]>) -> Target {
        let k = shape.corner_count();
        let mut size: f64 = 0.0;
        for i in 0..k {
            for j in i + 1..k {
                size = size.max(distance(nodes[i], nodes[j]));
            }
        }
        Target { shape, nodes, size }
    }

    /// The position at natural coordinates `xi`.
    pub fn position(&self, xi: [f64; 2]) -> [f64; 3] {
        let (n, count) = shape_functions(self.shape, xi);
        let mut x = [0.0; 3];
        for (ni, node) in n[..count].iter().zip(&self.nodes) {
            for (xk, nk) in x.iter_mut().zip(node) {
                *xk += ni * nk;
            }
        }
        x
    }

    /// The point of the element nearest to `p`: natural coordinates and distance.
    pub fn project(&self, p: [f64; 3]) -> ([f64; 2], f64) {
        let coincide = 1e-12 * self.size;
        if let Some(i) = self.nodes.iter().position(|x| distance(*x, p) <= coincide) {
            let xi = node_coordinates(self.shape, i);
            return (xi, distance(self.position(xi), p));
        }
        let mut xi = match self.shape {
            ShellShape::Tri3 | ShellShape::Tri6 => [1.0 / 3.0, 1.0 / 3.0],
            ShellShape::Quad4 | ShellShape::Quad8 => [0.0, 0.0],
        };
        let h = 1e-6;
        for _ in 0..50 {
            let x = self.position(xi);
            let r = sub(p, x);
            let d1 = sub(
                self.position([xi[0] + h, xi[1]]),
                self.position([xi[0] - h, xi[1]]),
            )
            .map(|v| v / (2.0 * h));
            let d2 = sub(
                self.position([xi[0], xi[1] + h]),
                self.position([xi[0], xi[1] - h]),
            )
            .map(|v| v / (2.0 * h));
            let (a, b, c) = (dot(d1, d1), dot(d1, d2), dot(d2, d2));
            let det = a * c - b * b;
            if det <= 0.0 {
                break;
            }
            let (g1, g2) = (dot(d1, r), dot(d2, r));
            let step = [(c * g1 - b * g2) / det, (a * g2 - b * g1) / det];
            let next = clamp(self.shape, [xi[0] + step[0], xi[1] + step[1]]);
            let moved = (next[0] - xi[0]).abs() + (next[1] - xi[1]).abs();
            xi = next;
            if moved < 1e-15 {
                break;
            }
        }
        (xi, distance(self.position(xi), p))
    }
}

/// The natural coordinates of node `i` of an element.
fn node_coordinates(shape: ShellShape, i: usize) -> [f64; 2] {
    match shape {
        ShellShape::Tri3 | ShellShape::Tri6 => [
            [0.0, 0.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [0.5, 0.0],
            [0.5, 0.5],
            [0.0, 0.5],
        ][i],
        ShellShape::Quad4 | ShellShape::Quad8 => [
            [-1.0, -1.0],
            [1.0, -1.0],
            [1.0, 1.0],
            [-1.0, 1.0],
            [0.0, -1.0],
            [1.0, 0.0],
            [0.0, 1.0],
            [-1.0, 0.0],
        ][i],
    }
}

/// Natural coordinates moved into the element's parameter domain.
fn clamp(shape: ShellShape, xi: [f64; 2]) -> [f64; 2] {
    match shape {
        ShellShape::Quad4 | ShellShape::Quad8 => xi.map(|v| v.clamp(-1.0, 1.0)),
        ShellShape::Tri3 | ShellShape::Tri6 => {
            let [mut s, mut t] = xi.map(|v| v.max(0.0));
            if s + t > 1.0 {
                let excess = 0.5 * (s + t - 1.0);
                s -= excess;
                t -= excess;
            }
            let [s, t] = [s, t].map(|v| v.clamp(0.0, 1.0));
            if s + t > 1.0 { [s, 1.0 - s] } else { [s, t] }
        }
    }
}

/// The element's shape functions at `xi` (Abaqus node order) and their number.
pub fn shape_functions(shape: ShellShape, xi: [f64; 2]) -> ([f64; 8], usize) {
    let [s, t] = xi;
    let mut n = [0.0; 8];
    match shape {
        ShellShape::Tri3 => {
            n[..3].copy_from_slice(&[1.0 - s - t, s, t]);
        }
        ShellShape::Quad4 => {
            n[..4].copy_from_slice(&[
                0.25 * (1.0 - s) * (1.0 - t),
                0.25 * (1.0 + s) * (1.0 - t),
                0.25 * (1.0 + s) * (1.0 + t),
                0.25 * (1.0 - s) * (1.0 + t),
            ]);
        }
        ShellShape::Tri6 => {
            let l = [1.0 - s - t, s, t];
            n[..6].copy_from_slice(&[
                l[0] * (2.0 * l[0] - 1.0),
                l[1] * (2.0 * l[1] - 1.0),
                l[2] * (2.0 * l[2] - 1.0),
                4.0 * l[0] * l[1],
                4.0 * l[1] * l[2],
                4.0 * l[2] * l[0],
            ]);
        }
        ShellShape::Quad8 => {
            for (i, [si, ti]) in [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]
                .into_iter()
                .enumerate()
            {
                n[i] = 0.25 * (1.0 + s * si) * (1.0 + t * ti) * (s * si + t * ti - 1.0);
            }
            n[4] = 0.5 * (1.0 - s * s) * (1.0 - t);
            n[5] = 0.5 * (1.0 + s) * (1.0 - t * t);
            n[6] = 0.5 * (1.0 - s * s) * (1.0 + t);
            n[7] = 0.5 * (1.0 - s) * (1.0 - t * t);
        }
    }
    (n, shape.node_count())
}

/// Where a point lands on the FE surface.
#[derive(Clone, Copy, Debug)]
pub struct Projection {
    /// Index of the target element.
    pub element: usize,
    /// Natural coordinates on it.
    pub xi: [f64; 2],
    /// Distance from the point to the element, in the targets' length unit.
    pub distance: f64,
}

/// The FE shell surface, indexed by a uniform grid for nearest-element queries.
pub struct FeSurface {
    pub targets: Vec<Target>,
    /// Tolerance as a fraction of the nearest element's size.
    tolerance: f64,
    cell: f64,
    origin: [f64; 3],
    grid: HashMap<[i64; 3], Vec<usize>>,
    /// Each target's bounding box, inflated by its tolerance.
    boxes: Vec<([f64; 3], [f64; 3])>,
}

impl FeSurface {
    /// Indexes `targets` for points within `tolerance` × element size of them.
    pub fn new(targets: Vec<Target>, tolerance: f64) -> FeSurface {
        let boxes: Vec<_> = targets
            .iter()
            .map(|t| {
                let pad = tolerance * t.size + 1e-12 * t.size;
                let mut lo = [f64::INFINITY; 3];
                let mut hi = [f64::NEG_INFINITY; 3];
                for x in &t.nodes {
                    for k in 0..3 {
                        lo[k] = lo[k].min(x[k] - pad);
                        hi[k] = hi[k].max(x[k] + pad);
                    }
                }
                (lo, hi)
            })
            .collect();
        let mean = targets.iter().map(|t| t.size).sum::<f64>() / targets.len().max(1) as f64;
        let cell = if mean > 0.0 { mean } else { 1.0 };
        let mut origin = [f64::INFINITY; 3];
        for (lo, _) in &boxes {
            for k in 0..3 {
                origin[k] = origin[k].min(lo[k]);
            }
        }
        let mut surface = FeSurface {
            targets,
            tolerance,
            cell,
            origin,
            grid: HashMap::new(),
            boxes,
        };
        for (e, (lo, hi)) in surface.boxes.iter().enumerate() {
            let (a, b) = (surface.cell_of(*lo), surface.cell_of(*hi));
            for i in a[0]..=b[0] {
                for j in a[1]..=b[1] {
                    for k in a[2]..=b[2] {
                        surface.grid.entry([i, j, k]).or_default().push(e);
                    }
                }
            }
        }
        surface
    }

    fn cell_of(&self, x: [f64; 3]) -> [i64; 3] {
        [0, 1, 2].map(|k| ((x[k] - self.origin[k]) / self.cell).floor() as i64)
    }

    /// The nearest element within tolerance of `p`, or the nearest element of all with its
    /// distance and tolerance when none is near enough.
    pub fn project(&self, p: [f64; 3]) -> Result<Projection, (Projection, f64)> {
        let mut best: Option<Projection> = None;
        if let Some(candidates) = self.grid.get(&self.cell_of(p)) {
            for &e in candidates {
                let (lo, hi) = self.boxes[e];
                if (0..3).any(|k| p[k] < lo[k] || p[k] > hi[k]) {
                    continue;
                }
                let (xi, d) = self.targets[e].project(p);
                if best.is_none_or(|b| d < b.distance) {
                    best = Some(Projection {
                        element: e,
                        xi,
                        distance: d,
                    });
                }
            }
        }
        if let Some(b) = best
            && b.distance <= self.tolerance * self.targets[b.element].size
        {
            return Ok(b);
        }
        // Nothing near: the nearest of all, for the error message.
        let mut nearest = Projection {
            element: 0,
            xi: [0.0; 2],
            distance: f64::INFINITY,
        };
        for (e, target) in self.targets.iter().enumerate() {
            let (xi, d) = target.project(p);
            if d < nearest.distance {
                nearest = Projection {
                    element: e,
                    xi,
                    distance: d,
                };
            }
        }
        let tolerance = self.tolerance * self.targets[nearest.element].size;
        Err((nearest, tolerance))
    }
}
