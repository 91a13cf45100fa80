//! `wetmodes example container-ship --condition C [--mesh M] -o FILE`: writes a bundled example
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
        } => container_ship(condition.into(), mesh.into(), &output),
    }
}

/// `wetmodes example container-ship --condition C [--mesh M] -o FILE`.
fn container_ship(condition: Condition, mesh: MeshDensity, output: &Path) -> anyhow::Result<()> {
    let model = container_ship::generate(condition, mesh)?;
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
