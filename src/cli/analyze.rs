//! `wetmodes analyze MODEL [--json] [--solver S] [--tolerance T] [--vtk DIR] [--wamit PREFIX]
//! [--edge-grading off|fixed|graded|graded=β]`:
//! added mass, wet frequencies and wet modes of a model file, as a table or one JSON object, and
//! optionally as VTK and WAMIT-style files.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Context;
use serde_json::json;
use wetmodes::bem::{self, Solver};
use wetmodes::hydrostatics::SurfaceHydrostatics;
use wetmodes::model::Model;
use wetmodes::output::{vtk, wamit};
use wetmodes::wet;

/// The files `analyze` writes besides its report.
pub struct Outputs {
    /// `--vtk DIR`: the modes and potentials as .vtu files and a .pvd collection.
    pub vtk: Option<PathBuf>,
    /// `--wamit PREFIX`: PREFIX.1 and PREFIX.modes.
    pub wamit: Option<PathBuf>,
}

/// True if `value` holds a JSON null anywhere.
fn holds_null(value: &serde_json::Value) -> bool {
    match value {
        serde_json::Value::Null => true,
        serde_json::Value::Array(a) => a.iter().any(holds_null),
        serde_json::Value::Object(o) => o.values().any(holds_null),
        _ => false,
    }
}

/// `wetmodes analyze MODEL [--json]`: added mass, wet frequencies and wet modes of a model,
/// the BEM graded toward sharp edges by `edge_grading` (`None`: on the model's panels as they
/// are).
pub fn run(
    path: &Path,
    as_json: bool,
    solver: Solver,
    edge_grading: Option<bem::EdgeGrading>,
    outputs: &Outputs,
) -> anyhow::Result<()> {
    let start = Instant::now();
    let model = Model::from_file(path)?;
    let options = bem::Options {
        edge_grading,
        ..super::progress::bem_options(solver)
    };
    let added = bem::generalized_added_mass(&model, &options)
        .with_context(|| path.display().to_string())?;
    let wet = wet::analyze_model(&model, &added.matrix)
        .with_context(|| format!("{}: wet analysis", path.display()))?;
    let rigid_shares =
        wet::rigid_body_shares(&model.generalized_masses(), &model.rigid_body_modes(), &wet);
    let total_s = start.elapsed().as_secs_f64();
    let dry_hz: Vec<f64> = model.modes.iter().map(|m| m.frequency_hz).collect();
    let m = model.mode_count();
    if let Some(dir) = &outputs.vtk {
        let written = vtk::write_modes(dir, &model, &added.potentials, &wet)
            .with_context(|| format!("{}: VTK output", path.display()))?;
        eprintln!(
            "wetmodes: wrote {} VTK files into {}",
            written.len(),
            dir.display()
        );
    }
    if let Some(prefix) = &outputs.wamit {
        let [one, header] = wamit::write_added_mass(prefix, &model, &added.matrix)
            .with_context(|| format!("{}: WAMIT output", path.display()))?;
        eprintln!("wetmodes: wrote {} and {}", one.display(), header.display());
    }

    if as_json {
        let rows = |matrix: &nalgebra::DMatrix<f64>| -> Vec<Vec<f64>> {
            (0..matrix.nrows())
                .map(|i| matrix.row(i).iter().copied().collect())
                .collect()
        };
        let report = json!({
            "model": model.name,
            "mode_names": model.modes.iter().map(|m| m.name.as_str()).collect::<Vec<_>>(),
            "added_mass": rows(&added.matrix),
            "dry_frequencies_hz": dry_hz,
            "wet_frequencies_hz": wet.frequencies_hz,
            "wet_modes": rows(&wet.modes),
            "potentials": rows(&added.potentials),
            "dominant_dry_mode": wet.dominant.iter().map(|d| d.dry_mode).collect::<Vec<_>>(),
            "dominant_share": wet.dominant.iter().map(|d| d.share).collect::<Vec<_>>(),
            "rigid_body_share": rigid_shares,
            "asymmetry": added.asymmetry,
            "mesh": { "nodes": model.mesh.nodes.len(), "panels": model.mesh.panels.len() },
            "timings_s": {
                "assembly": added.timings.assembly_s,
                "solve": added.timings.solve_s,
                "total": total_s,
            },
        });
        // serde_json writes NaN and ±inf as null; no field of the report is null on purpose.
        if holds_null(&report) {
            anyhow::bail!(
                "{}: the analysis gave a non-finite number; no report is printed",
                path.display()
            );
        }
        println!("{report}");
        return Ok(());
    }

    println!("model      {}", model.name);
    if !model.description.is_empty() {
        println!("           {}", model.description);
    }
    println!(
        "mesh       {} nodes, {} panels; fluid {} kg/m³, {}",
        model.mesh.nodes.len(),
        model.mesh.panels.len(),
        model.fluid.density,
        match model.fluid.free_surface_z {
            Some(z) => format!("free surface z = {z} m (φ = 0)"),
            None => "unbounded".to_string(),
        }
    );
    println!(
        "added mass asymmetry ‖A − Aᵀ‖/‖A‖ = {:.2e}",
        added.asymmetry
    );
    if let Some(line) = hydrostatics_summary(&model) {
        println!("{line}");
    }
    println!();
    let labels: Vec<String> = (0..m)
        .map(|r| format!("{} {}", r + 1, model.modes[r].name))
        .collect();
    let name_width = labels
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(0)
        .max("dominant dry mode".len());
    let rigid_dominated: Vec<usize> = (0..m).filter(|&j| rigid_shares[j] > 0.5).collect();
    if !rigid_dominated.is_empty() {
        println!(
            "rigid-body dominated wet modes (more than half of the motion in rigid-body modes)"
        );
        println!(
            "{:>4}  {:>9}  {:>9}  {:<name_width$}  {:>5}  {:>5}",
            "wet", "wet Hz", "period s", "dominant dry mode", "share", "rigid"
        );
        for &j in &rigid_dominated {
            let d = wet.dominant[j];
            let f = wet.frequencies_hz[j];
            let period = if f > 0.0 {
                format!("{:9.3}", 1.0 / f)
            } else {
                format!("{:>9}", "-")
            };
            println!(
                "{:>4}  {:9.4}  {period}  {:<name_width$}  {:4.0}%  {:4.0}%",
                j + 1,
                f,
                labels[d.dry_mode],
                100.0 * d.share,
                100.0 * rigid_shares[j]
            );
        }
        println!();
        println!("flexible wet modes");
    }
    println!(
        "{:>4}  {:>9}  {:>9}  {:>7}  {:<name_width$}  {:>5}",
        "wet", "dry Hz", "wet Hz", "wet/dry", "dominant dry mode", "share"
    );
    for j in (0..m).filter(|j| !rigid_dominated.contains(j)) {
        let d = wet.dominant[j];
        let dry = dry_hz[d.dry_mode];
        let ratio = if dry > 0.0 {
            format!("{:7.3}", wet.frequencies_hz[j] / dry)
        } else {
            format!("{:>7}", "-")
        };
        println!(
            "{:>4}  {:9.4}  {:9.4}  {ratio}  {:<name_width$}  {:4.0}%",
            j + 1,
            dry,
            wet.frequencies_hz[j],
            labels[d.dry_mode],
            100.0 * d.share
        );
    }
    println!();
    println!(
        "time       assembly {:.2} s, solve {:.2} s, total {:.2} s",
        added.timings.assembly_s, added.timings.solve_s, total_s
    );
    Ok(())
}

/// One line on the hydrostatics of a model with `hydrostatics: true`: waterplane, displacement
/// against the mass, metacentric heights and the longitudinal offset of B from G.
fn hydrostatics_summary(model: &Model) -> Option<String> {
    if model.hydrostatics != wetmodes::model::Hydrostatics::FromSurface {
        return None;
    }
    let (properties, z0) = (model.mass_properties.as_ref()?, model.fluid.free_surface_z?);
    let surface = SurfaceHydrostatics::of_mesh(&model.mesh, z0);
    let g = properties.centre_of_gravity;
    let a = surface.waterplane_area;
    let [sx, sy] = surface.waterplane_first_moments;
    let [ixx, iyy, _] = surface.waterplane_second_moments;
    let (xf, yf) = (sx / a, sy / a);
    let bg = surface.centre_of_buoyancy[2] - g[2];
    let gm_t = (iyy - a * yf * yf) / surface.volume + bg;
    let gm_l = (ixx - a * xf * xf) / surface.volume + bg;
    Some(format!(
        "hydrostatics A_wp = {a:.4e} m², ∇ = {:.4e} m³ (ρ∇ = {:.4e} kg, mass {:.4e} kg), \
         GM_T = {gm_t:.3} m, GM_L = {gm_l:.1} m, LCB − LCG = {:+.3} m (restoring about the \
         equilibrium: the trim moment is not in it)",
        surface.volume,
        model.fluid.density * surface.volume,
        properties.mass,
        surface.centre_of_buoyancy[0] - g[0]
    ))
}
