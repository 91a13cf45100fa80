//! Convergence of the BEM at sharp edges, with and without grading toward them (issue 14).
//!
//! Bodies: a floating box barge 60 × 12 × 5 m draught with square bilges (modes heave, sway,
//! roll about the waterline centre, twist: roll growing linearly along x), a cube of 2 m in
//! unbounded fluid (surge, roll). For each refinement k of the user's mesh it prints the
//! diagonal of A, the panels and nodes the BEM solved on and the assembly time, with grading off
//! and on. `WETMODES_EDGES_BODY=barge|cube`, `WETMODES_EDGES_K=2,4,8`,
//! `WETMODES_EDGES_LEVELS=0,2` (0: grading off) choose the runs.
//!
//! Times are wall clock on the shared 2-core machine (other builds running): noisy by 2–3×.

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

fn list(name: &str, default: &str) -> Vec<usize> {
    std::env::var(name)
        .unwrap_or_else(|_| default.to_string())
        .split(',')
        .filter_map(|v| v.trim().parse().ok())
        .collect()
}

fn main() {
    let body = std::env::var("WETMODES_EDGES_BODY").unwrap_or_else(|_| "barge".into());
    let make: fn(usize) -> Model = if body == "cube" { cube } else { barge };
    for levels in list("WETMODES_EDGES_LEVELS", "0,2") {
        for k in list("WETMODES_EDGES_K", "2,4,8") {
            let model = make(k);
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
