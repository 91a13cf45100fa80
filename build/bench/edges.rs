//! Convergence of the BEM at sharp edges, with and without grading toward them (issue 14).
//!
//! Bodies: a floating box barge 60 × 12 × 5 m draught with square bilges (modes heave, sway,
//! roll about the waterline centre, twist: roll growing linearly along x), a cube of 2 m in
//! unbounded fluid (surge, roll), a Wigley hull (see [`wigley`]). For each refinement k of the user's mesh it prints the
//! diagonal of A, the panels and nodes the BEM solved on and the assembly time, with grading off
//! and on. `WETMODES_EDGES_BODY=barge|cube|wigley`, `WETMODES_EDGES_K=2,4,8`,
//! `WETMODES_EDGES_LEVELS=0,2` (0: grading off) choose the runs; `WETMODES_EDGES_MODEL=file`
//! runs a model file instead (e.g. the bundled ship from `wetmodes example container-ship`).
//!
//! Times are wall clock on the shared 2-core machine (other builds running): noisy by 2–3×.
//!
//! Measured 2026-12-16 (RAYON_NUM_THREADS=2, load average 8–10 from four other helpers'
//! builds; GMRES to 1e-10). Errors against the Richardson references of tests/bem_edges.rs
//! (the mean of the limits extrapolated from k = 4, 8, 16 on the user's panels and graded):
//!
//!   barge, default grading (2 levels, waterline graded since sway crosses it)
//!   k  user panels  BEM panels  nodes  assembly_s  heave    sway     roll     twist
//!   4     1056        1056      1117     0.37     −2.42 %  −7.93 %  −16.2 %  −17.2 %  off
//!   4     1056        1920      1989     1.40     −0.87 %  −2.61 %  −5.02 %  −5.35 %  graded
//!   8     4224        4224      4345     4.03     −0.98 %  −2.75 %  −6.77 %  −7.25 %  off
//!   8     4224        5872      6001     7.10     −0.36 %  −1.11 %  −2.40 %  −2.57 %  graded
//!  16    16896       16896     17137    30.0      −0.40 %  −0.99 %  −2.85 %  −3.07 %  off
//!  16    16896       20112     20361    46.6      −0.15 %  −0.45 %  −1.13 %  −1.23 %  graded
//!
//!   at k = 8, edges only (waterline not graded): sway −1.69 %; with 4 levels −0.26, −1.53,
//!   −1.71, −1.84 % (6 592 panels, 10.6 s), 6 levels −0.24, −1.51, −1.60, −1.72 % (7 920
//!   panels, 20 s): deeper fixed grading gains little and does not raise the order.
//!   A finer near-singular quadrature (NEAR_RATIO 4, FAR_RATIO 8, 6 × 6 near rule, Duffy 12)
//!   moved every entry by ≤ 1.6e-6 relative at k = 4, graded or not: not the error.
//!
//!   cube 2 m, unbounded (surge, roll): k = 16 (1 536 panels) off −2.38 %, −10.7 %; graded
//!   (2 400 panels) −0.88 %, −3.82 %; k = 32 (6 144) off −0.95 %, −4.63 %; graded (7 776)
//!   −0.37 %, −1.92 %. Assembly 0.36 → 0.73 s (k = 16), 2.4 → 4.1 s (k = 32).
//!
//!   Wigley (k = 2, 4, 8, 16: 128 … 8 192 panels), ungraded: heave and vertical bending converge
//!   at order 2.0 (limits 2.5215e7 kg, 1.4653e6 kg·m²), torsion at 1.04, horizontal bending at
//!   1.11 (limits 5.481e7, 8.162e5). Graded (the feet of stem and stern are triangles, graded
//!   as collapsed quads): torsion order 1.24, limit 5.439e7; horizontal bending 1.21, 8.144e5.
//!   Against the means (5.460e7, 8.153e5; the two limits differ by 0.8 % and 0.2 %), at
//!   k = 8 / 16 (2 048 / 8 192 panels; graded 2 696 / 9 480): torsion −12.7 / −5.97 % ungraded,
//!   −6.06 / −2.79 % graded; horizontal bending −8.03 / −3.66 %, −3.58 / −1.61 %: ratios
//!   0.44–0.48. Heave and vertical bending move by < 0.04 % (ratio 0.95: not edge-limited).
//!   Before triangles were graded (conformity then ungraded the whole stem and keel) grading
//!   changed only horizontal bending, by +0.05 % at k = 16 (the waterline).

use wetmodes::bem::{self, EdgeGrading, Options, Solver};
use wetmodes::example::bodies;
use wetmodes::model::{DryMode, Fluid, Mesh, Model};

fn model(mesh: Mesh, free_surface_z: Option<f64>, shapes: Vec<(&str, Vec<[f64; 3]>)>) -> Model {
    let modes = shapes
        .into_iter()
        .map(|(name, shape)| DryMode {
            name: name.to_string(),
            frequency_hz: 1.0,
            generalized_mass: 1.0,
            shape,
        })
        .collect();
    let fluid = Fluid {
        density: 1025.0,
        free_surface_z,
    };
    Model::new("edges", "study".into(), String::new(), fluid, mesh, modes).expect("valid model")
}

fn rigid(mesh: &Mesh, f: impl Fn([f64; 3]) -> [f64; 3]) -> Vec<[f64; 3]> {
    mesh.nodes.iter().map(|&x| f(x)).collect()
}

fn barge(k: usize) -> Model {
    let mesh = bodies::box_barge(60.0, 12.0, 5.0, [12 * k, 3 * k, k], true);
    let shapes = vec![
        ("heave", rigid(&mesh, |_| [0.0, 0.0, 1.0])),
        ("sway", rigid(&mesh, |_| [0.0, 1.0, 0.0])),
        ("roll", rigid(&mesh, |x| [0.0, -x[2], x[1]])),
        (
            "twist",
            rigid(&mesh, |x| [0.0, -x[2] * x[0] / 30.0, x[1] * x[0] / 30.0]),
        ),
    ];
    model(mesh, Some(0.0), shapes)
}

fn cube(k: usize) -> Model {
    let mesh = bodies::box_barge(2.0, 2.0, 2.0, [k, k, k], false);
    let shapes = vec![
        ("surge", rigid(&mesh, |_| [1.0, 0.0, 0.0])),
        ("roll", rigid(&mesh, |x| [0.0, -x[2], x[1]])),
    ];
    model(mesh, None, shapes)
}

/// A Wigley hull y = ±B/2 (1 − (2x/L)²)(1 − (z/T)²), L 171 m, B 28 m, T 10 m, floating, with
/// [8k, 2k] panels (length, depth) a side; knife edges at the stem, the stern and the keel.
/// Modes: heave, 2-node vertical bending w = (2x/L)² − ⅓, torsion θ = 2x/L about the waterline
/// centre line, 2-node horizontal bending.
fn wigley(k: usize) -> Model {
    let (length, breadth, draught) = (171.0, 28.0, 10.0);
    let (nx, nz) = (8 * k, 2 * k);
    let mut nodes = Vec::new();
    let mut index = std::collections::HashMap::new();
    let mut node = |side: usize, i: usize, j: usize, nodes: &mut Vec<[f64; 3]>| -> usize {
        // Stem, stern and keel nodes (y = 0) are shared by the two sides.
        let side = if i == 0 || i == nx || j == nz {
            0
        } else {
            side
        };
        *index.entry((side, i, j)).or_insert_with(|| {
            let x = length * (i as f64 / nx as f64 - 0.5);
            let z = -draught * j as f64 / nz as f64;
            let half =
                0.5 * breadth * (1.0 - (2.0 * x / length).powi(2)) * (1.0 - (z / draught).powi(2));
            let y = if side == 1 { -half } else { half };
            nodes.push([x, if j == nz || i == 0 || i == nx { 0.0 } else { y }, z]);
            nodes.len() - 1
        })
    };
    let mut panels = Vec::new();
    for side in [0, 1] {
        for i in 0..nx {
            for j in 0..nz {
                // At the foot of the stem and of the stern three corners lie on y = 0: the
                // cell is the triangle with the fourth (the rest is the zero-thickness plane).
                let corners = if j + 1 == nz && i == 0 {
                    [(i, j), (i + 1, j), (i + 1, j + 1), (i + 1, j + 1)]
                } else if j + 1 == nz && i + 1 == nx {
                    [(i, j), (i + 1, j), (i, j + 1), (i, j + 1)]
                } else {
                    [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)]
                };
                let c = corners.map(|(a, b)| node(side, a, b, &mut nodes));
                panels.push(if side == 0 {
                    c
                } else if c[3] == c[2] {
                    [c[0], c[2], c[1], c[1]]
                } else {
                    [c[0], c[3], c[2], c[1]]
                });
            }
        }
    }
    let mesh = Mesh { nodes, panels };
    let shapes = vec![
        ("heave", rigid(&mesh, |_| [0.0, 0.0, 1.0])),
        (
            "vbend",
            rigid(&mesh, |x| {
                [0.0, 0.0, (2.0 * x[0] / length).powi(2) - 1.0 / 3.0]
            }),
        ),
        (
            "torsion",
            rigid(&mesh, |x| {
                let t = 2.0 * x[0] / length;
                [0.0, -x[2] * t, x[1] * t]
            }),
        ),
        (
            "hbend",
            rigid(&mesh, |x| {
                [0.0, (2.0 * x[0] / length).powi(2) - 1.0 / 3.0, 0.0]
            }),
        ),
    ];
    model(mesh, Some(0.0), shapes)
}

fn list(name: &str, default: &str) -> Vec<usize> {
    std::env::var(name)
        .unwrap_or_else(|_| default.to_string())
        .split(',')
        .filter_map(|v| v.trim().parse().ok())
        .collect()
}

fn main() {
    let body = std::env::var("WETMODES_EDGES_BODY").unwrap_or_else(|_| "barge".into());
    let make: fn(usize) -> Model = match body.as_str() {
        "cube" => cube,
        "wigley" => wigley,
        _ => barge,
    };
    let file = std::env::var_os("WETMODES_EDGES_MODEL").map(std::path::PathBuf::from);
    let file_model = file
        .as_deref()
        .map(|path| Model::from_file(path).expect("a valid model file"));
    let body = file_model.as_ref().map_or(body, |m| m.name.clone());
    let sizes = if file_model.is_some() {
        vec![0]
    } else {
        list("WETMODES_EDGES_K", "2,4,8")
    };
    for levels in list("WETMODES_EDGES_LEVELS", "0,2") {
        for &k in &sizes {
            let model = file_model.clone().unwrap_or_else(|| make(k));
            let options = Options {
                solver: Solver::Iterative {
                    relative_tolerance: 1e-10,
                },
                threads: 2,
                edge_grading: (levels > 0).then_some(EdgeGrading {
                    levels,
                    ..EdgeGrading::default()
                }),
                progress: Some(std::sync::Arc::new(|m: &str| {
                    if m.contains("graded") || m.contains("assembling") {
                        println!("  {m}");
                    }
                })),
                ..Options::default()
            };
            let start = std::time::Instant::now();
            let a = bem::generalized_added_mass(&model, &options).expect("BEM solution");
            let total = start.elapsed().as_secs_f64();
            let diagonal: Vec<String> = (0..model.modes.len())
                .map(|r| format!("{}={:.7e}", model.modes[r].name, a.matrix[(r, r)]))
                .collect();
            println!(
                "{body} levels={levels} k={k} user_panels={} assembly_s={:.2} total_s={:.2} {}",
                model.mesh.panels.len(),
                a.timings.assembly_s,
                total,
                diagonal.join(" ")
            );
        }
    }
}
