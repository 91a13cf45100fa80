//! Validation of a model: every check names the item and what is wrong; nothing is fixed or dropped.

use super::Model;

/// Checks every invariant the rest of wetmodes relies on; the error is a message naming the item.
pub(super) fn validate(model: &Model) -> Result<(), String> {
    let nodes = model.mesh.nodes.len();
    for (r, mode) in model.modes.iter().enumerate() {
        if mode.shape.len() != nodes {
            return Err(format!(
                "mode {} (\"{}\") has {} shape vectors for {} nodes",
                r + 1,
                mode.name,
                mode.shape.len(),
                nodes
            ));
        }
    }
    Ok(())
}
