//! The `example` and `paper-tables` subcommands: the bundled container ship and its comparison
//! with the reference paper's Tables 3 and 4.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::{Subcommand, ValueEnum};

use wetmodes::bem;
use wetmodes::example::container_ship::{self, Condition, MeshDensity, paper};
use wetmodes::wet;

/// The bundled examples.
#[derive(Subcommand)]
pub enum Example {
    /// The 171 m container ship of the reference paper in a loading condition.
    ContainerShip {
        /// The loading condition.
        #[arg(long, value_enum)]
        condition: ConditionArg,
        /// The wetted-surface mesh density.
        #[arg(long, value_enum, default_value = "paper")]
        mesh: MeshArg,
        /// The model file to write (wetmodes-model JSON).
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
        /// Only the 12 flexible modes (no rigid-body modes, no hydrostatic restoring).
        #[arg(long)]
        flexible_only: bool,
    },
}

/// A loading condition on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum ConditionArg {
    FullLoad,
    Ballast,
}

impl From<ConditionArg> for Condition {
    fn from(c: ConditionArg) -> Condition {
        match c {
            ConditionArg::FullLoad => Condition::FullLoad,
            ConditionArg::Ballast => Condition::Ballast,
        }
    }
}

/// A mesh density on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum MeshArg {
    Coarse,
    Medium,
    Paper,
}

impl From<MeshArg> for MeshDensity {
    fn from(m: MeshArg) -> MeshDensity {
        match m {
            MeshArg::Coarse => MeshDensity::Coarse,
            MeshArg::Medium => MeshDensity::Medium,
            MeshArg::Paper => MeshDensity::Paper,
        }
    }
}

/// `wetmodes example ...`.
pub fn example(example: Example) -> Result<(), String> {
    match example {
        Example::ContainerShip {
            condition,
            mesh,
            output,
            flexible_only,
        } => container_ship(condition.into(), mesh.into(), &output, flexible_only),
    }
}

/// `wetmodes example container-ship --condition C [--mesh M] -o FILE`.
fn container_ship(
    condition: Condition,
    mesh: MeshDensity,
    output: &Path,
    flexible_only: bool,
) -> Result<(), String> {
    let model = generated(condition, mesh, flexible_only)?;
    std::fs::write(output, model.to_json())
        .map_err(|e| format!("{}: cannot write the model: {e}", output.display()))?;
    eprintln!(
        "wrote {}: {} nodes, {} panels, {} dry modes",
        output.display(),
        model.mesh.nodes.len(),
        model.mesh.panels.len(),
        model.mode_count()
    );
    Ok(())
}

/// The container ship floating freely (flexible and rigid-body modes, hydrostatic restoring), or
/// with its flexible modes only.
fn generated(
    condition: Condition,
    mesh: MeshDensity,
    flexible_only: bool,
) -> Result<wetmodes::model::Model, String> {
    if flexible_only {
        container_ship::generate(condition, mesh)
    } else {
        container_ship::generate_floating(condition, mesh)
    }
    .map_err(|e| e.to_string())
}

/// `wetmodes paper-tables [--mesh M] [--flexible-only]`: both conditions through the BEM and the
/// wet analysis, printed beside the paper's Tables 3 and 4, then the natural frequencies of the
/// rigid-body dominated wet modes.
pub fn paper_tables(mesh: MeshArg, flexible_only: bool) -> Result<(), String> {
    let density = MeshDensity::from(mesh);
    for condition in Condition::ALL {
        let model = generated(condition, density, flexible_only)?;
        let options = bem::Options {
            progress: Some(Arc::new(|message: &str| eprintln!("{message}"))),
            ..bem::Options::default()
        };
        let added_mass = bem::generalized_added_mass(&model, &options)
            .map_err(|e| format!("{}: BEM: {e}", model.name))?;
        let analysis = wet::analyze_model(&model, &added_mass.matrix)
            .map_err(|e| format!("{}: wet analysis: {e}", model.name))?;
        let rows = paper::compare(condition, &model, &analysis)?;
        let title = format!(
            "{} condition ({} panels, paper {}; draught {:.3} m)",
            condition.name(),
            model.mesh.panels.len(),
            paper::panel_count(condition),
            container_ship::draught(condition).map_err(|e| e.to_string())?
        );
        println!("{}", paper::format_table(&title, &rows));
        if !flexible_only {
            println!("{}", paper::format_rigid_body(&model, &analysis));
        }
    }
    Ok(())
}
