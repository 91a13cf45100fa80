//! `wetmodes example container-ship --condition C [--mesh M] [--flexible-only] -o FILE`: writes a bundled example
//! model.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Subcommand, ValueEnum};

use wetmodes::example::container_ship::shell::{self, ShellDensity};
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
    /// The container ship's structure as a CalculiX shell FE deck (.inp) for a loading
    /// condition: free-free *FREQUENCY, masses as *MASS elements.
    ContainerShipDeck {
        /// The loading condition.
        #[arg(long, value_enum)]
        condition: ConditionArg,
        /// The structural mesh: full (~1.6 m stations) or coarse (~4 m, for tests).
        #[arg(long, value_enum, default_value = "full")]
        density: ShellDensityArg,
        /// The deck to write.
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
        /// Also write the condition's wetted-surface panel mesh (--mesh) as an .inp of S4/S3
        /// shells, for `wetmodes import --panels`.
        #[arg(long)]
        panels: Option<PathBuf>,
        /// The density of the panel mesh written with --panels.
        #[arg(long, value_enum, default_value = "paper")]
        mesh: MeshArg,
    },
}

/// A shell-model density on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum ShellDensityArg {
    Coarse,
    Full,
}

impl From<ShellDensityArg> for ShellDensity {
    fn from(d: ShellDensityArg) -> ShellDensity {
        match d {
            ShellDensityArg::Coarse => ShellDensity::Coarse,
            ShellDensityArg::Full => ShellDensity::Full,
        }
    }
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
        Example::ContainerShipDeck {
            condition,
            density,
            output,
            panels,
            mesh,
        } => {
            container_ship_deck(condition.into(), density.into(), &output)?;
            if let Some(path) = panels {
                container_ship_panels(condition.into(), mesh.into(), &path)?;
            }
            Ok(())
        }
    }
}

/// `wetmodes example container-ship-deck --condition C [--density D] -o FILE.inp`.
fn container_ship_deck(
    condition: Condition,
    density: ShellDensity,
    output: &Path,
) -> anyhow::Result<()> {
    let deck = shell::deck(condition, density)?;
    std::fs::write(output, &deck.text)
        .with_context(|| format!("{}: cannot write the deck", output.display()))?;
    let p = &deck.mass_properties;
    eprintln!(
        "wrote {}: {} nodes, {} S4 shells, steel {:.1} t, *MASS {:.1} t, total {:.1} t; G at \
         x {:.2} m, z {:.3} m (KG {:.3} m); points {}",
        output.display(),
        deck.nodes,
        deck.shells,
        deck.steel_mass / 1000.0,
        deck.point_mass / 1000.0,
        p.mass / 1000.0,
        p.centre_of_gravity[0],
        p.centre_of_gravity[2],
        p.centre_of_gravity[2] + deck.draught,
        deck.points
            .iter()
            .map(|(n, id)| format!("{n}={id}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    Ok(())
}

/// The wetted-surface panels of a condition as an .inp for `wetmodes import --panels`.
fn container_ship_panels(
    condition: Condition,
    mesh: MeshDensity,
    output: &Path,
) -> anyhow::Result<()> {
    let draught = container_ship::draught(condition)?;
    let panels = container_ship::mesh::wetted_surface(draught, mesh.resolution(condition));
    let title = format!(
        "wetmodes: the container ship's wetted surface, {} condition, {} mesh ({} panels), z up \
         from the waterline",
        condition.name(),
        mesh.name(),
        panels.panels.len()
    );
    std::fs::write(output, shell::panels_inp(&panels, &title))
        .with_context(|| format!("{}: cannot write the panels", output.display()))?;
    eprintln!("wrote {}: {} panels", output.display(), panels.panels.len());
    Ok(())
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
