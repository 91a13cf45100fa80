//! `wetmodes example container-ship --condition C [--mesh M] [--structure shell|beam]
//! [--flexible-only] -o FILE`: writes a bundled example model; `container-ship-deck` and
//! `container-ship-data` are the steps of its regeneration.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Subcommand, ValueEnum};

use wetmodes::example::container_ship::shell::{self, ShellDensity};
use wetmodes::example::container_ship::shell_data::ShellData;
use wetmodes::example::container_ship::{self, Condition, MeshDensity, Structure};

/// The bundled examples.
// clap names the subcommands after the variants: container-ship, container-ship-deck,
// container-ship-data.
#[allow(clippy::enum_variant_names)]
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
        /// Where the dry modes come from: the 3-D shell FE model (the bundled CalculiX modes)
        /// or the lighter Timoshenko hull-girder beam.
        #[arg(long, value_enum, default_value = "shell")]
        structure: StructureArg,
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
    /// The bundled shell-mode data of a condition (build/regenerate-container-ship.sh) from
    /// CalculiX results of the generator's deck: the listed modes, the mapping's shells and the
    /// displacements of the rigid-body and kept modes, as a zip archive.
    ContainerShipData {
        /// The loading condition.
        #[arg(long, value_enum)]
        condition: ConditionArg,
        /// The structural mesh of the deck.
        #[arg(long, value_enum)]
        density: ShellDensityArg,
        /// The deck ccx solved (must be the generator's, byte for byte).
        #[arg(long)]
        inp: PathBuf,
        /// ccx's results of it.
        #[arg(long)]
        frd: PathBuf,
        /// The archive to write.
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
        /// Also write the fingerprint (the data at the named points only, as text).
        #[arg(long)]
        fingerprint: Option<PathBuf>,
    },
}

/// A structural model of the ship on the command line.
#[derive(Clone, Copy, ValueEnum)]
pub enum StructureArg {
    Shell,
    Beam,
}

impl From<StructureArg> for Structure {
    fn from(s: StructureArg) -> Structure {
        match s {
            StructureArg::Shell => Structure::Shell,
            StructureArg::Beam => Structure::Beam,
        }
    }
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
            structure,
        } => container_ship(
            structure.into(),
            condition.into(),
            mesh.into(),
            &output,
            flexible_only,
        ),
        Example::ContainerShipData {
            condition,
            density,
            inp,
            frd,
            output,
            fingerprint,
        } => container_ship_data(
            condition.into(),
            density.into(),
            &inp,
            &frd,
            &output,
            fingerprint.as_deref(),
        ),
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

/// `wetmodes example container-ship-data --condition C --density D --inp F --frd F -o F.zip`.
fn container_ship_data(
    condition: Condition,
    density: ShellDensity,
    inp: &Path,
    frd: &Path,
    output: &Path,
    fingerprint: Option<&Path>,
) -> anyhow::Result<()> {
    let deck = shell::deck(condition, density)?;
    let text = std::fs::read_to_string(inp)
        .with_context(|| format!("{}: cannot read the deck", inp.display()))?;
    if text != deck.text {
        anyhow::bail!(
            "{}: not the generator's {} deck of the {} condition (regenerate it with wetmodes \
             example container-ship-deck)",
            inp.display(),
            density.name(),
            condition.name()
        );
    }
    let (fe, _) = wetmodes::import::read_mesh(inp)?;
    let modes = wetmodes::import::read_modes(frd)?;
    let data = ShellData::extract(condition, density, &deck, &fe, &modes)
        .map_err(|what| anyhow::anyhow!("{}: {what}", frd.display()))?;
    let zip = data.to_zip();
    std::fs::write(output, &zip)
        .with_context(|| format!("{}: cannot write the data", output.display()))?;
    eprintln!(
        "wrote {}: {} bytes; {} FE modes listed, {} stored at {} nodes ({} mapping shells)",
        output.display(),
        zip.len(),
        data.modes.len(),
        data.displacements.len(),
        data.nodes.len(),
        data.elements.len()
    );
    if let Some(path) = fingerprint {
        std::fs::write(path, data.fingerprint(&deck.points).to_text())
            .with_context(|| format!("{}: cannot write the fingerprint", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// `wetmodes example container-ship --condition C [--mesh M] [--structure S] -o FILE`.
fn container_ship(
    structure: Structure,
    condition: Condition,
    mesh: MeshDensity,
    output: &Path,
    flexible_only: bool,
) -> anyhow::Result<()> {
    let model = generated(structure, condition, mesh, flexible_only)?;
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

/// The container ship with the dry modes of `structure`, floating freely (flexible and
/// rigid-body modes, hydrostatic restoring) or with its flexible modes only.
pub fn generated(
    structure: Structure,
    condition: Condition,
    mesh: MeshDensity,
    flexible_only: bool,
) -> Result<wetmodes::model::Model, container_ship::GenerateError> {
    container_ship::generate_structure(structure, condition, mesh, flexible_only)
}
