//! `wetmodes model add-rigid MODEL -o OUT [--no-hydrostatics]`: changes a model file.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Subcommand;

use wetmodes::model::Model;

/// The changes to a model file.
#[derive(Subcommand)]
pub enum ModelCommand {
    /// Append the six rigid-body modes built from the model's mass_properties (surge, sway,
    /// heave; roll, pitch, yaw about the principal axes through G) and turn on the hydrostatic
    /// restoring.
    AddRigid {
        /// The model file (wetmodes-model JSON) with mass_properties.
        model: PathBuf,
        /// The model file to write.
        #[arg(short = 'o', long = "output")]
        output: PathBuf,
        /// Leave the hydrostatic restoring out (no hydrostatics field).
        #[arg(long)]
        no_hydrostatics: bool,
    },
}

/// `wetmodes model ...`.
pub fn run(command: ModelCommand) -> anyhow::Result<()> {
    match command {
        ModelCommand::AddRigid {
            model,
            output,
            no_hydrostatics,
        } => add_rigid(&model, &output, !no_hydrostatics),
    }
}

/// The model with its six rigid-body modes appended (from its mass_properties) and, with
/// `hydrostatics`, the restoring computed from the wetted surface.
fn add_rigid(path: &Path, output: &Path, hydrostatics: bool) -> anyhow::Result<()> {
    let model = Model::from_file(path)?;
    let source = path.display().to_string();
    let out = wetmodes::rigid_body::with_rigid_body_modes(&model, &source, hydrostatics)?;
    std::fs::write(output, out.to_json())
        .with_context(|| format!("{}: cannot write the model", output.display()))?;
    eprintln!(
        "wrote {}: {} modes ({} + 6 rigid-body), hydrostatics {}",
        output.display(),
        out.mode_count(),
        model.mode_count(),
        if hydrostatics { "true" } else { "false" }
    );
    Ok(())
}
