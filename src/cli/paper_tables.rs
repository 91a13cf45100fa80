//! `wetmodes paper-tables [--mesh M]`: the container ship's dry and wet frequencies beside the
//! reference paper's Tables 3 and 4.

use std::sync::Arc;

use anyhow::Context;

use wetmodes::bem;
use wetmodes::example::container_ship::{self, Condition, MeshDensity, paper};
use wetmodes::wet;

use super::example::MeshArg;

/// `wetmodes paper-tables [--mesh M]`: both conditions through the BEM and the wet analysis,
/// printed beside the paper's Tables 3 and 4.
pub fn run(mesh: MeshArg) -> anyhow::Result<()> {
    let density = MeshDensity::from(mesh);
    for condition in Condition::ALL {
        let model = container_ship::generate(condition, density)?;
        let options = bem::Options {
            progress: Some(Arc::new(|message: &str| eprintln!("{message}"))),
            ..bem::Options::default()
        };
        let added_mass = bem::generalized_added_mass(&model, &options)
            .with_context(|| format!("{}: BEM", model.name))?;
        let analysis = wet::analyze(
            &model.generalized_masses(),
            &model.generalized_stiffnesses(),
            &added_mass.matrix,
        )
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
    }
    Ok(())
}
