//! The wetted-surface mesh of the hull below a waterline: a structured grid of quadrilateral
//! panels, stations along the length by girth points around each section, mirrored to starboard.
//!
//! - Stations are denser towards the ends: x = Lbp (u − c sin(2πu)/(2π)) for uniformly spaced u,
//!   c = [`END_CLUSTERING`], so the end spacing is (1 − c)/(1 + c) of the midship spacing.
//! - Girth points are equally spaced in a weighted arc length ds + λ|dα| (α the tangent angle,
//!   λ = [`BILGE_CLUSTERING`], scaled down in proportion for bilge corners narrower than the
//!   midship bilge radius), which packs them into the bilge where the section turns.
//! - Keel nodes (first girth point) and every node of the end sections (stem and sternpost, where
//!   the section closes onto the centreline plane) have y = 0.0 and are shared by both sides;
//!   every other node has a starboard mirror with exactly negated y. Waterline nodes have
//!   z = 0.0 exactly. A quadrilateral that would be warped by more than
//!   [`SPLIT_WARP_DEGREES`] (where the flat keel meets the stem and the sternpost) is written as
//!   two triangles (degenerate quads, n4 == n3).
//! - Panels are ordered so that (n2 − n1) × (n4 − n1) points out of the hull into the water.

use super::hull::{self, LENGTH};
use crate::model::{Mesh, Panel};

/// The clustering c of the stations towards the ends (0 = uniform).
pub const END_CLUSTERING: f64 = 0.35;
/// The extra length λ in m per radian of turning given to the girth spacing: the bilge of the
/// midship section (radius 2.5 m) gets 1 + λ/R = 2.2 times the node density of the flat parts.
pub const BILGE_CLUSTERING: f64 = 3.0;
/// Samples per segment of a section curve for the weighted arc length.
const SAMPLES: usize = 240;

/// The panel counts of a mesh: `stations` panels along the length, `girth` panels around each
/// half section (from the keel to the waterline); the mesh has 2 · stations · girth
/// quadrilaterals, a few of them split into two triangles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Resolution {
    pub stations: usize,
    pub girth: usize,
}

/// The station positions x in m from the AP, `count + 1` of them from 0 to Lbp.
pub fn stations(count: usize) -> Vec<f64> {
    (0..=count)
        .map(|i| {
            if i == count {
                return LENGTH;
            }
            let u = i as f64 / count as f64;
            let two_pi = 2.0 * std::f64::consts::PI;
            LENGTH * (u - END_CLUSTERING * (two_pi * u).sin() / two_pi)
        })
        .collect()
}

/// A point of a section curve, by segment and parameter, so that it can be evaluated exactly.
#[derive(Clone, Copy)]
enum CurveParameter {
    /// Flat bottom, y = the parameter.
    Flat(f64),
    /// Bilge corner, the superellipse angle φ.
    Corner(f64),
    /// Wall side, ζ = the parameter.
    Side(f64),
}

/// (y, ζ) of the section at the curve parameter.
fn evaluate(section: &hull::Section, p: CurveParameter) -> (f64, f64) {
    match p {
        CurveParameter::Flat(y) => (y, 0.0),
        CurveParameter::Corner(phi) => section.corner_point(phi),
        CurveParameter::Side(zeta) => (section.half_breadth, zeta),
    }
}

/// Linear interpolation between two parameters of the same segment (else the first).
fn between(a: CurveParameter, b: CurveParameter, s: f64) -> CurveParameter {
    let lerp = |p: f64, q: f64| p + s * (q - p);
    match (a, b) {
        (CurveParameter::Flat(p), CurveParameter::Flat(q)) => CurveParameter::Flat(lerp(p, q)),
        (CurveParameter::Corner(p), CurveParameter::Corner(q)) => {
            CurveParameter::Corner(lerp(p, q))
        }
        (CurveParameter::Side(p), CurveParameter::Side(q)) => CurveParameter::Side(lerp(p, q)),
        _ => a,
    }
}

/// The `girth + 1` points (y, ζ) of the section at x from the keel to the waterline ζ = T.
fn girth_points(x: f64, draught: f64, girth: usize) -> Vec<(f64, f64)> {
    let section = hull::section(x);
    let corner_top = draught.min(section.corner_height);
    let phi_top = section.corner_angle_at(corner_top);
    let mut samples = Vec::with_capacity(3 * SAMPLES + 3);
    for k in 0..=SAMPLES {
        let s = k as f64 / SAMPLES as f64;
        samples.push(CurveParameter::Flat(s * section.flat_half_width));
    }
    for k in 0..=SAMPLES {
        samples.push(CurveParameter::Corner(k as f64 / SAMPLES as f64 * phi_top));
    }
    if draught > section.corner_height {
        for k in 0..=SAMPLES {
            let s = k as f64 / SAMPLES as f64;
            let zeta = section.corner_height + s * (draught - section.corner_height);
            samples.push(CurveParameter::Side(zeta));
        }
    }
    let points: Vec<(f64, f64)> = samples.iter().map(|&p| evaluate(&section, p)).collect();
    // Cumulative weighted length: chord length plus λ times the turn of the tangent, λ scaled
    // down with the bilge corner where it is narrower than the midship bilge radius, so that
    // the slender end sections are spaced by arc length like the stem and sternpost lines.
    let clustering = BILGE_CLUSTERING * (section.corner_width() / hull::BILGE_RADIUS).min(1.0);
    let mut cumulative = vec![0.0; points.len()];
    let mut previous_angle: Option<f64> = None;
    for k in 1..points.len() {
        let (dy, dz) = (points[k].0 - points[k - 1].0, points[k].1 - points[k - 1].1);
        let ds = dy.hypot(dz);
        let mut weight = ds;
        if ds > 1e-12 {
            let angle = dz.atan2(dy);
            if let Some(prev) = previous_angle {
                weight += clustering * (angle - prev).abs();
            }
            previous_angle = Some(angle);
        }
        cumulative[k] = cumulative[k - 1] + weight;
    }
    let total = cumulative[points.len() - 1];
    let mut result = Vec::with_capacity(girth + 1);
    let mut k = 1;
    for j in 0..=girth {
        let target = total * j as f64 / girth as f64;
        while k < points.len() - 1 && cumulative[k] < target {
            k += 1;
        }
        let span = cumulative[k] - cumulative[k - 1];
        let s = if span > 0.0 {
            ((target - cumulative[k - 1]) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        result.push(evaluate(&section, between(samples[k - 1], samples[k], s)));
    }
    result
}

/// The wetted surface below the even-keel waterline at draught T (m above the keel), in the
/// coordinates of the loading condition: z = ζ − T, so the free surface is z = 0.
pub fn wetted_surface(draught: f64, resolution: Resolution) -> Mesh {
    let xs = stations(resolution.stations);
    let last_station = resolution.stations;
    let girth = resolution.girth;
    let mut nodes = Vec::new();
    // port[i][j] and starboard[i][j]: node indices (the same for a centreline node).
    let mut port = vec![vec![0usize; girth + 1]; last_station + 1];
    let mut starboard = port.clone();
    for (i, &x) in xs.iter().enumerate() {
        let end = i == 0 || i == last_station;
        let points = girth_points(x, draught, girth);
        for (j, &(y, zeta)) in points.iter().enumerate() {
            let z = if j == girth { 0.0 } else { zeta - draught };
            let centreline = end || j == 0;
            let y = if centreline { 0.0 } else { y };
            port[i][j] = nodes.len();
            nodes.push([x, y, z]);
            starboard[i][j] = if centreline {
                port[i][j]
            } else {
                nodes.push([x, -y, z]);
                nodes.len() - 1
            };
        }
    }
    let mut panels = Vec::with_capacity(2 * last_station * girth);
    for i in 0..last_station {
        for j in 0..girth {
            // Port: girth direction × length direction points outboard (+y, or −z on the bottom).
            let quad = [
                port[i][j],
                port[i][j + 1],
                port[i + 1][j + 1],
                port[i + 1][j],
            ];
            push_panel(&mut panels, &nodes, quad);
            // Starboard: the mirror image, traversed the other way round.
            let quad = [
                starboard[i][j],
                starboard[i + 1][j],
                starboard[i + 1][j + 1],
                starboard[i][j + 1],
            ];
            push_panel(&mut panels, &nodes, quad);
        }
    }
    Mesh { nodes, panels }
}

/// A quadrilateral whose triangles fold by more than this many degrees is split in two.
pub const SPLIT_WARP_DEGREES: f64 = 15.0;

/// Adds the quadrilateral, or, if it is warped by more than [`SPLIT_WARP_DEGREES`] (as where
/// the flat keel meets the stem or sternpost), its two triangles (degenerate quads n4 == n3)
/// split along the diagonal that folds less. The orientation is kept.
fn push_panel(panels: &mut Vec<Panel>, nodes: &[[f64; 3]], quad: Panel) {
    let [a, b, c, d] = quad;
    let fold_ac = fold_degrees(nodes, [a, b, c], [a, c, d]);
    let fold_bd = fold_degrees(nodes, [a, b, d], [b, c, d]);
    if fold_ac.max(fold_bd) <= SPLIT_WARP_DEGREES {
        panels.push(quad);
    } else if fold_ac <= fold_bd {
        panels.push([a, b, c, c]);
        panels.push([a, c, d, d]);
    } else {
        panels.push([a, b, d, d]);
        panels.push([b, c, d, d]);
    }
}

/// The angle in degrees between the normals of two triangles.
fn fold_degrees(nodes: &[[f64; 3]], first: [usize; 3], second: [usize; 3]) -> f64 {
    let normal = |t: [usize; 3]| {
        let [p, q, r] = t.map(|n| nodes[n]);
        let (u, v) = (
            [q[0] - p[0], q[1] - p[1], q[2] - p[2]],
            [r[0] - p[0], r[1] - p[1], r[2] - p[2]],
        );
        [
            u[1] * v[2] - u[2] * v[1],
            u[2] * v[0] - u[0] * v[2],
            u[0] * v[1] - u[1] * v[0],
        ]
    };
    let (m, n) = (normal(first), normal(second));
    let dot = m[0] * n[0] + m[1] * n[1] + m[2] * n[2];
    let cross = [
        m[1] * n[2] - m[2] * n[1],
        m[2] * n[0] - m[0] * n[2],
        m[0] * n[1] - m[1] * n[0],
    ];
    let sine = (cross[0] * cross[0] + cross[1] * cross[1] + cross[2] * cross[2]).sqrt();
    sine.atan2(dot).to_degrees()
}
