//! The six rigid-body modes of a freely floating structure, built from its mass properties.
//!
//! Surge, sway and heave translate every node by 1 m per unit principal coordinate along x, y
//! and z; roll, pitch and yaw rotate it by 1 rad about the principal axes of inertia through
//! the centre of gravity G (u = a_k × (r − G)), the axis nearest x, y and z respectively (exactly
//! x, y and z when the inertia tensor is diagonal). So p of a rigid-body mode is a displacement
//! in m or an angle in rad, and the generalized masses are m, m, m and the principal moments of
//! inertia (kg·m², numerically the mass in kg for the translations).
//!
//! About G and its principal axes the six modes are mutually orthogonal in the body's mass: the
//! generalized mass matrix of the rigid-body block is diagonal, so the model keeps one
//! generalized mass per mode. They are orthogonal to the flexible modes in the structure's mass
//! when the flexible modes are free–free modes of a structure that has these mass properties
//! (as the modes of an FE model are, and the bundled beam ship's, whose mass properties come
//! from its own mass matrix): wetmodes assumes it and does not check it (it does not know the
//! structure's mass distribution). A model whose flexible modes are not mass-orthogonal to
//! rigid-body motion would need the full generalized mass matrix, which the format does not
//! carry.

use crate::model::{DryMode, Hydrostatics, Invalid, MassProperties, Mesh, Model, ModelError};

/// The names of the six rigid-body modes, in the order they are appended.
pub const NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// The six rigid-body modes of a body with `properties` on the nodes of `mesh`: surge, sway,
/// heave, roll, pitch, yaw (see the module documentation).
pub fn rigid_body_modes(mesh: &Mesh, properties: &MassProperties) -> Vec<DryMode> {
    let (moments, axes) = properties.principal_axes();
    let g = properties.centre_of_gravity;
    let mut modes = Vec::with_capacity(6);
    for k in 0..3 {
        let mut direction = [0.0; 3];
        direction[k] = 1.0;
        modes.push(DryMode {
            name: NAMES[k].to_string(),
            frequency_hz: 0.0,
            generalized_mass: properties.mass,
            shape: vec![direction; mesh.nodes.len()],
        });
    }
    for k in 0..3 {
        let a = axes[k];
        let shape = mesh
            .nodes
            .iter()
            .map(|node| {
                let r = [node[0] - g[0], node[1] - g[1], node[2] - g[2]];
                [
                    a[1] * r[2] - a[2] * r[1],
                    a[2] * r[0] - a[0] * r[2],
                    a[0] * r[1] - a[1] * r[0],
                ]
            })
            .collect();
        modes.push(DryMode {
            name: NAMES[3 + k].to_string(),
            frequency_hz: 0.0,
            generalized_mass: moments[k],
            shape,
        });
    }
    modes
}

/// The displacements (m) and rotations (rad) per unit principal coordinate of the six rigid-body
/// modes of a body with `properties` at `position`: a point's rows for the modes of
/// [`rigid_body_modes`].
pub fn rigid_body_point_motion(
    position: [f64; 3],
    properties: &MassProperties,
) -> ([[f64; 3]; 6], [[f64; 3]; 6]) {
    let (_, axes) = properties.principal_axes();
    let g = properties.centre_of_gravity;
    let r = [position[0] - g[0], position[1] - g[1], position[2] - g[2]];
    let mut shape = [[0.0; 3]; 6];
    let mut rotation = [[0.0; 3]; 6];
    for k in 0..3 {
        shape[k][k] = 1.0;
        let a = axes[k];
        shape[3 + k] = [
            a[1] * r[2] - a[2] * r[1],
            a[2] * r[0] - a[0] * r[2],
            a[0] * r[1] - a[1] * r[0],
        ];
        rotation[3 + k] = a;
    }
    (shape, rotation)
}

/// The model with the six rigid-body modes of its `mass_properties` appended after its modes
/// (its points get their motions in them, [`rigid_body_point_motion`]),
/// and with `hydrostatics` set to `restoring` (true: computed from the wetted surface; false:
/// none). `source` names the model in errors: it must have mass properties, no mode already
/// named like a rigid-body mode, and no given hydrostatic matrix (which would not cover the new
/// modes).
pub fn with_rigid_body_modes(
    model: &Model,
    source: &str,
    restoring: bool,
) -> Result<Model, ModelError> {
    let error = |invalid: Invalid| ModelError {
        origin: source.to_string(),
        kind: invalid.into(),
    };
    let properties = model
        .mass_properties
        .as_ref()
        .ok_or_else(|| error(Invalid::NoMassProperties))?;
    if let Hydrostatics::Given(_) = model.hydrostatics {
        return Err(error(Invalid::GivenHydrostaticsForNewModes));
    }
    let mut out = model.clone();
    out.modes.extend(rigid_body_modes(&model.mesh, properties));
    for point in &mut out.points {
        let (shape, rotation) = rigid_body_point_motion(point.position, properties);
        point.shape.extend(shape);
        if let Some(r) = &mut point.rotation {
            r.extend(rotation);
        }
    }
    out.hydrostatics = if restoring {
        Hydrostatics::FromSurface
    } else {
        Hydrostatics::None
    };
    out.validate(source)?;
    Ok(out)
}
