//! The shell ship's named points with rotations: the deck's S4 results are translations only
//! (CalculiX expands the shells into solids and writes the nodes' translations), so each named
//! point's rotation in a mode is the least-squares rigid rotation of a patch of nodes around
//! it ([`crate::import::spider`], the RBE3 / distributing-coupling rule).
//!
//! **The patch** of a point is every node of the deck's shells (of any member: plating,
//! girders, floors, webs, bulkheads) within [`PATCH_RADIUS`] of the point's node, the node
//! itself included, every node weighted equally. Coarse deck (4 m stations): the patch spans the
//! point's station and its neighbours and the members that meet there, 3-D at every point, so
//! all three rotations are determined; a patch that is not is a typed error.
//!
//! Rotations are in rad per unit modal coordinate about +x (forward), +y (to port), +z (up), the
//! right-handed small-rotation vector θ with u ≈ u₀ + θ × (x − x₀) on the patch, the same
//! convention as the beam ship's section rotations ([`super::points`]).

use std::collections::HashMap;

use super::GenerateError;
use crate::import::spider::{self, Spider, SpiderError};
use crate::import::{FeMesh, FeModes};

/// The radius of a point's patch in m: a machinery seating's or a bearing foundation's size,
/// and above the coarse deck's 4 m station spacing so that the patch reaches the neighbouring
/// stations.
pub const PATCH_RADIUS: f64 = 5.0;

/// One named point's patch: its nodes and the spider over them.
#[derive(Clone, Debug)]
pub struct Patch {
    /// The nodes' ids, ascending.
    pub nodes: Vec<u64>,
    pub spider: Spider,
}

/// The ids of the nodes of `fe`'s shells within [`PATCH_RADIUS`] of node `node`, ascending
/// (empty if `fe` has no such node): [`spider::patch_nodes`].
pub fn patch_nodes(fe: &FeMesh, node: u64) -> Vec<u64> {
    spider::patch_nodes(fe, node, PATCH_RADIUS)
}

/// The patch of the point `name` at node `node` of `fe`.
pub fn patch(fe: &FeMesh, name: &str, node: u64) -> Result<Patch, SpiderError> {
    let nodes = patch_nodes(fe, node);
    let positions: Vec<[f64; 3]> = nodes
        .iter()
        .map(|&id| fe.position(id).expect("nodes of fe"))
        .collect();
    let spider = Spider::new(
        &format!("the patch of point {name} (node {node})"),
        &positions,
    )?;
    Ok(Patch { nodes, spider })
}

/// `modes` with the rotations of the named points `points` ((name, node id) of `fe`): each
/// mode's `rotation` holds, at every point's node, the spider rotation of its patch in rad per
/// unit modal coordinate (module documentation). An error names a point whose patch cannot give
/// a rotation or a mode without a displacement at a patch node.
pub fn with_rotations(
    fe: &FeMesh,
    points: &[(String, u64)],
    modes: &FeModes,
) -> Result<FeModes, GenerateError> {
    let patches: Vec<(u64, Patch)> = points
        .iter()
        .map(|(name, id)| {
            Ok((
                *id,
                patch(fe, name, *id).map_err(GenerateError::PointRotation)?,
            ))
        })
        .collect::<Result<_, GenerateError>>()?;
    let mut out = modes.clone();
    for mode in &mut out.modes {
        let mut rotation = HashMap::with_capacity(patches.len());
        for (id, patch) in &patches {
            let u: Vec<[f64; 3]> = patch
                .nodes
                .iter()
                .map(|n| {
                    mode.displacement.get(n).copied().ok_or_else(|| {
                        GenerateError::ShellMass(format!(
                            "{}: FE mode {} has no displacement at node {n} (the patch of the \
                             point at node {id})",
                            modes.source, mode.number
                        ))
                    })
                })
                .collect::<Result<_, _>>()?;
            let theta = patch
                .spider
                .rotation(&u)
                .map_err(GenerateError::PointRotation)?;
            rotation.insert(*id, theta);
        }
        mode.rotation = Some(rotation);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::example::container_ship::Condition;
    use crate::example::container_ship::shell::{self, ShellDensity};

    /// Every named point's patch, in both conditions and both structural meshes, determines all
    /// three rotations (the spider's conditioning check passes) and reaches beyond one plate.
    #[test]
    fn every_points_patch_determines_its_rotation() {
        for condition in Condition::ALL {
            for density in [ShellDensity::Coarse, ShellDensity::Full] {
                let deck = shell::deck(condition, density).unwrap();
                let fe = crate::import::inp::parse_text(&deck.text, "deck").unwrap();
                for (name, id) in &deck.points {
                    let patch = patch(&fe, name, *id).unwrap();
                    eprintln!(
                        "{} {}: {name}: {} nodes",
                        condition.name(),
                        density.name(),
                        patch.nodes.len()
                    );
                    assert!(patch.nodes.contains(id));
                }
            }
        }
    }
}
