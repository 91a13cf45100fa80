//! `wetmodes paper-tables [--mesh M] [--flexible-only]`: the container ship's dry and wet frequencies beside the
//! reference paper's Tables 3 and 4.

use std::sync::Arc;

use anyhow::Context;

use wetmodes::bem;
use wetmodes::example::container_ship::{self, Condition, MeshDensity, paper};
use wetmodes::wet;

use super::example::{MeshArg, generated};

/// `wetmodes paper-tables [--mesh M] [--flexible-only]`: both conditions through the BEM and the
/// wet analysis, printed beside the paper's Tables 3 and 4; floating freely (rigid-body modes
/// and hydrostatic restoring) unless `flexible_only`, with the rigid-body wet modes' natural
/// frequencies under each table.
pub fn run(mesh: MeshArg, flexible_only: bool) -> anyhow::Result<()> {
    let density = MeshDensity::from(mesh);
    for condition in Condition::ALL {
        let model = generated(condition, density, flexible_only)?;
        let options = bem::Options {
            progress: Some(Arc::new(|message: &str| eprintln!("{message}"))),
            ..bem::Options::default()
        };
        let added_mass = bem::generalized_added_mass(&model, &options)
            .with_context(|| format!("{}: BEM", model.name))?;
        let analysis = wet::analyze_model(&model, &added_mass.matrix)
            .with_context(|| format!("{}: wet analysis", model.name))?;
        let rows = paper::compare(condition, &model, &analysis)?;
        let title = format!(
            "{} condition ({} panels, paper {}; draught {:.3} m)",
            condition.name(),
            model.mesh.panels.len(),
            paper::panel_count(condition),
            container_ship::draught(condition)?
        );
        println!("{}", paper::format_table(&title, &rows));
        if !flexible_only {
            println!("{}", paper::format_rigid_body(&model, &analysis));
        }
    }
    Ok(())
}
