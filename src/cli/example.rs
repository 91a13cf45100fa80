//! `wetmodes example container-ship --condition C [--mesh M] [--flexible-only] -o FILE`: writes a bundled example
//! model.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Subcommand, ValueEnum};

use wetmodes::example::container_ship::{self, Condition, MeshDensity};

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
pub fn run(example: Example) -> anyhow::Result<()> {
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
) -> anyhow::Result<()> {
    let model = generated(condition, mesh, flexible_only)?;
    std::fs::write(output, model.to_json())
        .with_context(|| format!("{}: cannot write the model", output.display()))?;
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
pub fn generated(
    condition: Condition,
    mesh: MeshDensity,
    flexible_only: bool,
) -> Result<wetmodes::model::Model, container_ship::GenerateError> {
    if flexible_only {
        container_ship::generate(condition, mesh)
    } else {
        container_ship::generate_floating(condition, mesh)
    }
}
