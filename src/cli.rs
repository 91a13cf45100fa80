//! The subcommands of the `wetmodes` binary: each reads its inputs, calls the library and prints.

use std::path::Path;

use wetmodes::model::Model;

/// `wetmodes analyze MODEL [--json]`.
pub fn analyze(path: &Path, _json: bool) -> Result<(), String> {
    let model = Model::from_file(path).map_err(|e| e.to_string())?;
    println!(
        "{}: {} nodes, {} panels, {} modes",
        model.name,
        model.mesh.nodes.len(),
        model.mesh.panels.len(),
        model.mode_count()
    );
    Ok(())
}
