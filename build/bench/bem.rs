//! BEM benchmark: a floating hemisphere (R = 1 m, sea water) at about 1 200, 4 800 and 10 000
//! panels with 4 modes (heave, radial P1, P3, P5): assembly and solve wall times, GMRES
//! iterations, peak resident memory of each case (VmHWM, reset between cases), the heave error
//! against the exact ρπR³/3, and dense LU beside GMRES.
//!
//! `cargo bench --bench bem` runs dense LU at the two smaller sizes; set WETMODES_BENCH_LU_ALL=1
//! to run it at 10 000 panels too (about 11 s, 1.6 GB more).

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

fn run(model: &Model, solver: Solver) -> (AddedMass, f64, f64) {
    reset_peak();
    let start = std::time::Instant::now();
    let a = bem::generalized_added_mass(
        model,
        &Options {
            solver,
            progress: None,
            use_symmetry: true,
        },
    )
    .expect("BEM solution");
    (a, start.elapsed().as_secs_f64(), peak_mb())
}

fn main() {
    let lu_all = std::env::var_os("WETMODES_BENCH_LU_ALL").is_some();
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "threads {}, load average at start {}",
        rayon::current_num_threads(),
        load.split_whitespace()
            .take(3)
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!(
        "{:>6} {:>6} {:>8} {:>10} {:>9} {:>8} {:>6} {:>8} {:>11} {:>9}",
        "panels",
        "nodes",
        "solver",
        "assembly_s",
        "solve_s",
        "total_s",
        "iter",
        "peak_MB",
        "heave_err",
        "asym"
    );
    let exact = 1025.0 * PI / 3.0;
    for divisions in [20, 40, 58] {
        let model = hemisphere(divisions);
        let mut solvers = vec![Solver::Iterative {
            relative_tolerance: 1e-8,
        }];
        if divisions < 58 || lu_all {
            solvers.push(Solver::DenseLu);
        }
        let mut results: Vec<AddedMass> = Vec::new();
        for solver in solvers {
            let (a, total, peak) = run(&model, solver);
            println!(
                "{:>6} {:>6} {:>8} {:>10.3} {:>9.3} {:>8.3} {:>6} {:>8.0} {:>+11.3e} {:>9.1e}",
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
                a.matrix[(0, 0)] / exact - 1.0,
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
