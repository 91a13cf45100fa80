//! `wetmodes paper-tables [--structure shell|beam] [--with-beam] [--mesh M] [--flexible-only]
//! [--plot DIR]`:
//! the container ship's dry and wet frequencies beside the reference paper's Tables 3 and 4.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::Context;

use wetmodes::bem;
use wetmodes::example::container_ship::shell::{self, ShellDensity};
use wetmodes::example::container_ship::{
    self, Condition, MeshDensity, Structure, paper, shell_modes,
};
use wetmodes::import;
use wetmodes::model::Model;
use wetmodes::wet;

use super::example::{MeshArg, generated};

/// `wetmodes paper-tables [--structure S] [--with-beam] [--mesh M] [--flexible-only]
/// [--condition C]`: both conditions (or `only`) through the BEM and the wet analysis, printed
/// beside the paper's Tables 3 and 4; floating freely (rigid-body modes and hydrostatic
/// restoring) unless `flexible_only`, with the rigid-body wet modes' natural frequencies under
/// each table. The shell model's table comes after its FE modes' characters; `with_beam` adds
/// the beam's analysis and a table of the two beside each other. With `plot` (`--plot DIR`),
/// also each condition's pictures of the chosen structure from the same BEM run, as `wetmodes
/// plot` draws them, into DIR/pictures-CONDITION/, listed after the tables.
pub fn run(
    mesh: MeshArg,
    flexible_only: bool,
    structure: Structure,
    with_beam: bool,
    only: Option<Condition>,
    plot: Option<&Path>,
    edge_grading: Option<bem::EdgeGrading>,
) -> anyhow::Result<()> {
    let density = MeshDensity::from(mesh);
    let mut pictures = Vec::new();
    for condition in Condition::ALL
        .into_iter()
        .filter(|c| only.is_none_or(|o| o == *c))
    {
        let dir = plot.map(|d| d.join(format!("pictures-{}", condition.name())));
        match structure {
            Structure::Beam => {
                let model = generated(Structure::Beam, condition, density, flexible_only)?;
                let (_, files) = print_comparison(
                    condition,
                    &model,
                    ", beam dry modes",
                    !flexible_only,
                    dir.as_deref(),
                    edge_grading,
                )?;
                pictures.extend(files);
            }
            Structure::Shell => {
                let (deck, fe, data) = container_ship::bundled_shell(condition)?;
                let report = data.report(container_ship::dry_modes::MODE_COUNT);
                let model = shell_modes::mapped(
                    condition,
                    density,
                    &deck,
                    &fe,
                    &data.elements,
                    &data.fe_modes(),
                    &report,
                    !flexible_only,
                )?;
                print_characters(condition, &deck, &report, &data.file);
                let (rows, files) = print_comparison(
                    condition,
                    &model,
                    ", shell FE dry modes",
                    !flexible_only,
                    dir.as_deref(),
                    edge_grading,
                )?;
                pictures.extend(files);
                if with_beam {
                    let beam = generated(Structure::Beam, condition, density, flexible_only)?;
                    let (beam_rows, _) = print_comparison(
                        condition,
                        &beam,
                        ", beam dry modes",
                        !flexible_only,
                        None,
                        edge_grading,
                    )?;
                    let title = format!(
                        "{} condition: shell FE model beside the beam (dry Hz vs the paper's FEM, \
                         wet/dry vs the paper's BEM wet over FEM dry)",
                        condition.name()
                    );
                    println!("{}", paper::format_beside(&title, &rows, &beam_rows));
                }
            }
        }
    }
    if !pictures.is_empty() {
        println!();
        for file in pictures {
            println!("{}", file.display());
        }
    }
    Ok(())
}

/// The shell model's deck and every FE mode's character and what became of it.
fn print_characters(
    condition: Condition,
    deck: &shell::ShellDeck,
    report: &[shell_modes::KeptMode],
    source: &str,
) {
    println!(
        "{} condition, shell FE model ({source}): {} nodes, {} S4 shells, steel {:.1} t, total \
         {:.1} t",
        condition.name(),
        deck.nodes,
        deck.shells,
        deck.steel_mass / 1000.0,
        deck.mass_properties.mass / 1000.0
    );
    println!("FE mode      Hz  lateral vertical twist distortion axial  kind / name in the model");
    for r in report {
        let c = &r.character;
        println!(
            "{:7} {:7.3} {:8.1} {:8.1} {:5.1} {:10.1} {:5.1}  {}",
            r.number,
            r.frequency_hz,
            100.0 * c.lateral,
            100.0 * c.vertical,
            100.0 * c.twist,
            100.0 * c.distortion,
            100.0 * c.axial,
            match (&r.name, r.frequency_hz < shell_modes::RIGID_BELOW_HZ) {
                (Some(name), _) => name.clone(),
                (None, true) => "rigid body (replaced by the exact rigid-body modes)".into(),
                (None, false) => format!("{:?}, left out", r.kind),
            }
        );
    }
}

/// The BEM and the wet analysis of `model` (the ship in `condition`), printed beside the
/// paper's table; `dry_modes` names their origin in the title, and `rigid_body` adds the
/// rigid-body wet modes below it; with `pictures`, also draws the pictures into that folder.
/// Returns the table's rows and the pictures' files.
fn print_comparison(
    condition: Condition,
    model: &Model,
    dry_modes: &str,
    rigid_body: bool,
    pictures: Option<&Path>,
    edge_grading: Option<bem::EdgeGrading>,
) -> anyhow::Result<(Vec<paper::Comparison>, Vec<PathBuf>)> {
    let options = bem::Options {
        progress: Some(Arc::new(|message: &str| eprintln!("{message}"))),
        edge_grading,
        ..bem::Options::default()
    };
    let added_mass = bem::generalized_added_mass(model, &options)
        .with_context(|| format!("{}: BEM", model.name))?;
    let analysis = wet::analyze_model(model, &added_mass.matrix)
        .with_context(|| format!("{}: wet analysis", model.name))?;
    let rows = paper::compare(condition, model, &analysis)?;
    let title = format!(
        "{} condition{dry_modes} ({} panels, paper {}; draught {:.3} m)",
        condition.name(),
        model.mesh.panels.len(),
        paper::panel_count(condition),
        container_ship::draught(condition)?
    );
    println!("{}", paper::format_table(&title, &rows));
    if rigid_body {
        let unrestored = wetmodes::hydrostatics::unrestored_rigid_body_modes(model)
            .with_context(|| format!("{}: hydrostatic restoring", model.name))?;
        println!(
            "{}",
            paper::format_rigid_body(model, &analysis, &unrestored)
        );
    }
    let files = match pictures {
        Some(dir) => super::plot::draw(dir, model, &analysis, super::plot::MODES)?,
        None => Vec::new(),
    };
    Ok((rows, files))
}

/// `wetmodes paper-tables --fe-dir DIR [--fe-density D] [--mesh M]`: both conditions with the
/// shell FE model's dry modes (CalculiX results in DIR), the mode characters, then the BEM and
/// the wet analysis beside the paper's Tables 3 and 4 (floating freely).
pub fn run_shell(
    mesh: MeshArg,
    dir: &Path,
    density: ShellDensity,
    only: Option<Condition>,
    edge_grading: Option<bem::EdgeGrading>,
) -> anyhow::Result<()> {
    let mesh_density = MeshDensity::from(mesh);
    for condition in Condition::ALL
        .into_iter()
        .filter(|c| only.is_none_or(|o| o == *c))
    {
        let stem = dir.join(format!("{}-{}", condition.name(), density.name()));
        let deck = shell::deck(condition, density)?;
        let (fe, _) = import::read_mesh(&stem.with_extension("inp"))?;
        let modes = import::read_modes(&stem.with_extension("frd"))?;
        let (model, report) = shell_modes::model(
            condition,
            mesh_density,
            &deck,
            &fe,
            &modes,
            container_ship::dry_modes::MODE_COUNT,
        )?;
        print_characters(condition, &deck, &report, &modes.source);
        print_comparison(
            condition,
            &model,
            ", shell FE dry modes",
            true,
            None,
            edge_grading,
        )?;
    }
    Ok(())
}
