//! BEM benchmark: a floating hemisphere (R = 1 m, sea water) at about 1 200, 4 800 and 10 000
//! panels with 4 modes (heave, radial P1, P3, P5): assembly and solve wall times, GMRES
//! iterations, peak resident memory of each case (VmHWM, reset between cases), the errors of
//! the four diagonal entries against the exact values, and dense LU beside GMRES.
//!
//! `cargo bench --bench bem` runs dense LU at the two smaller sizes; set WETMODES_BENCH_LU_ALL=1
//! to run it at 10 000 panels too (a few s, 0.4 GB more). The hemisphere is symmetric in y, so
//! the solver works on two half-size problems; WETMODES_BENCH_FULL=1 turns that off (the full
//! 10 209-unknown system: 4× the matrix, 2× the assembly). WETMODES_BENCH_DIVISIONS=40,58 picks
//! the hemisphere divisions d (3·d² panels) to run.
//!
//! Measured 2026-12-13 on the shared 2-core machine (load average 2.2–2.4 from other builds):
//!
//!   panels solver assembly_s solve_s total_s iter peak_MB heave_err  P1_err     P3_err     P5_err
//!    1200  GMRES   0.076     0.005   0.082   15     15   −4.799e-3 −8.344e-3 −2.425e-2 −4.822e-2
//!    4800  GMRES   0.562     0.047   0.615   15    117   −1.192e-3 −2.087e-3 −6.108e-3 −1.231e-2
//!   10092  GMRES   2.132     0.250   2.401   15    436   −5.658e-4 −9.925e-4 −2.908e-3 −5.874e-3
//!   10092  LU      2.047     3.892   5.961    -    824   (same digits; A differs from GMRES by 1.9e-11)
//!   10092  GMRES, symmetry off: 3.357 + 0.569 = 3.957 s, 838 MB
//!
//! Wall times vary by 2–3× with the load of the shared machine; the accuracy columns do not.

use std::f64::consts::PI;

use wetmodes::bem::{self, AddedMass, Options, Solver};
use wetmodes::example::bodies;
use wetmodes::model::{DryMode, Fluid, Model};

fn hemisphere(divisions: usize) -> Model {
    let mesh = bodies::floating_hemisphere(1.0, divisions);
    let mut shapes = vec![(
        "heave".to_string(),
        bodies::translation_shape(&mesh, [0.0, 0.0, 1.0]),
    )];
    for n in [1, 3, 5] {
        shapes.push((
            format!("P{n}"),
            bodies::radial_mode_shape(&mesh, [0.0; 3], n),
        ));
    }
    let modes = shapes
        .into_iter()
        .map(|(name, shape)| DryMode {
            name,
            frequency_hz: 1.0,
            generalized_mass: 1.0,
            shape,
        })
        .collect();
    let fluid = Fluid {
        density: 1025.0,
        free_surface_z: Some(0.0),
    };
    Model::new(
        "bench",
        "hemisphere".into(),
        String::new(),
        fluid,
        mesh,
        modes,
    )
    .expect("valid benchmark model")
}

/// Peak resident set size of this process in MB since the last reset.
fn peak_mb() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|kb| kb.parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

/// Resets VmHWM to the current resident size (Linux: write 5 to clear_refs).
fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

fn run(model: &Model, solver: Solver, use_symmetry: bool) -> (AddedMass, f64, f64) {
    reset_peak();
    let start = std::time::Instant::now();
    let a = bem::generalized_added_mass(
        model,
        &Options {
            solver,
            progress: None,
            use_symmetry,
            ..Options::default()
        },
    )
    .expect("BEM solution");
    (a, start.elapsed().as_secs_f64(), peak_mb())
}

fn main() {
    let lu_all = std::env::var_os("WETMODES_BENCH_LU_ALL").is_some();
    let use_symmetry = std::env::var_os("WETMODES_BENCH_FULL").is_none();
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "threads {}, symmetry {}, load average at start {}",
        rayon::current_num_threads(),
        if use_symmetry { "used" } else { "off" },
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!(
        "{:>6} {:>6} {:>8} {:>10} {:>9} {:>8} {:>6} {:>8} {:>11} {:>11} {:>11} {:>11} {:>9}",
        "panels",
        "nodes",
        "solver",
        "assembly_s",
        "solve_s",
        "total_s",
        "iter",
        "peak_MB",
        "heave_err",
        "P1_err",
        "P3_err",
        "P5_err",
        "asym"
    );
    let half = |n| 0.5 * bodies::sphere_radial_added_mass(1025.0, 1.0, n);
    let exact = [1025.0 * PI / 3.0, half(1), half(3), half(5)];
    let sizes: Vec<usize> = std::env::var("WETMODES_BENCH_DIVISIONS")
        .ok()
        .map(|v| v.split(',').filter_map(|d| d.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![20, 40, 58]);
    for divisions in sizes {
        let model = hemisphere(divisions);
        let mut solvers = vec![Solver::Iterative {
            relative_tolerance: 1e-8,
        }];
        if divisions < 58 || lu_all {
            solvers.push(Solver::DenseLu);
        }
        let mut results: Vec<AddedMass> = Vec::new();
        for solver in solvers {
            let (a, total, peak) = run(&model, solver, use_symmetry);
            println!(
                "{:>6} {:>6} {:>8} {:>10.3} {:>9.3} {:>8.3} {:>6} {:>8.0} {} {:>9.1e}",
                model.mesh.panels.len(),
                model.mesh.nodes.len(),
                if matches!(solver, Solver::DenseLu) {
                    "LU"
                } else {
                    "GMRES"
                },
                a.timings.assembly_s,
                a.timings.solve_s,
                total,
                a.iterations.map_or("-".to_string(), |i| i.to_string()),
                peak,
                (0..4)
                    .map(|k| format!("{:>+11.4e}", a.matrix[(k, k)] / exact[k] - 1.0))
                    .collect::<Vec<_>>()
                    .join(" "),
                a.asymmetry
            );
            results.push(a);
        }
        if let [gmres, lu] = &results[..] {
            let difference = (&gmres.matrix - &lu.matrix).norm() / lu.matrix.norm();
            println!(
                "{:>6} GMRES vs LU: relative difference of A {difference:.1e}",
                ""
            );
        }
    }
}
