//! `wetmodes analyze MODEL [--json] [--solver S] [--tolerance T]`: added mass, wet frequencies
//! and wet modes of a model file, as a table or one JSON object.

use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context;
use serde_json::json;
use wetmodes::bem::{self, Solver};
use wetmodes::model::Model;
use wetmodes::wet;

/// `wetmodes analyze MODEL [--json]`: added mass, wet frequencies and wet modes of a model.
pub fn run(path: &Path, as_json: bool, solver: Solver) -> anyhow::Result<()> {
    let start = Instant::now();
    let model = Model::from_file(path)?;
    let options = bem::Options {
        solver,
        progress: Some(Arc::new(|message: &str| eprintln!("wetmodes: {message}"))),
        ..bem::Options::default()
    };
    let added = bem::generalized_added_mass(&model, &options)
        .with_context(|| path.display().to_string())?;
    let wet = wet::analyze(
        &model.generalized_masses(),
        &model.generalized_stiffnesses(),
        &added.matrix,
    )
    .with_context(|| format!("{}: wet analysis", path.display()))?;
    let total_s = start.elapsed().as_secs_f64();
    let dry_hz: Vec<f64> = model.modes.iter().map(|m| m.frequency_hz).collect();
    let m = model.mode_count();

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
            "dominant_dry_mode": wet.dominant.iter().map(|d| d.dry_mode).collect::<Vec<_>>(),
            "dominant_share": wet.dominant.iter().map(|d| d.share).collect::<Vec<_>>(),
            "asymmetry": added.asymmetry,
            "mesh": { "nodes": model.mesh.nodes.len(), "panels": model.mesh.panels.len() },
            "timings_s": {
                "assembly": added.timings.assembly_s,
                "solve": added.timings.solve_s,
                "total": total_s,
            },
        });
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
    println!(
        "{:>4}  {:>9}  {:>9}  {:>7}  {:<name_width$}  {:>5}",
        "wet", "dry Hz", "wet Hz", "wet/dry", "dominant dry mode", "share"
    );
    for j in 0..m {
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
