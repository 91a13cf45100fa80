//! The shell FE model's dry modes (CalculiX results of a [`super::shell`] deck) as a wetmodes
//! model of the container ship: the modes' characters measured on the structure, the global
//! flexible modes kept and named, mapped onto the condition's wetted-surface panels, with the
//! deck's mass properties and the six exact rigid-body modes with hydrostatic restoring.
//!
//! **Mode character.** At every station x of the FE mesh the displacements of the section's
//! nodes are fitted (least squares) by a plane-section motion: sway v and heave w of the
//! section and its twist θ about the x-axis through the section's node centroid
//! (u_y = v − (z − z_c) θ, u_z = w + (y − y_c) θ). Summed over all nodes (each node weight 1),
//! the squared displacement splits into a lateral share (v²), a vertical share (w²), a twist
//! share (θ² r²), the residual of the fit (section distortion) and the axial displacement u_x
//! (which plane sections also have in bending, but which is the whole motion of a bulkhead's
//! out-of-plane local mode). A mode is **global** when lateral + vertical + twist is at least
//! [`GLOBAL_SHARE`] of the total; it is vertical when its vertical share exceeds the lateral
//! and twist shares together, a torsion mode when the twist is more than [`TORSION_SHARE`] of
//! lateral + twist, else horizontal bending & torsion. Vertical modes are named by their nodes
//! (sign changes of w along the length, counted where |w| exceeds 5 % of its largest value).

use crate::import::mapping::shape_functions;
use crate::import::{FeMesh, FeMode, FeModes, ShellShape};
use crate::model::{DryMode, Fluid, Hydrostatics, Mesh, Model, Point};

use super::shell::ShellDeck;
use super::{Condition, GenerateError, MeshDensity, hydrostatics};

/// Smallest share of plane-section motion (lateral + vertical + twist) of a global mode.
pub const GLOBAL_SHARE: f64 = 0.5;
/// Twist share of the lateral motion above which a lateral mode is called torsion.
pub const TORSION_SHARE: f64 = 0.6;
/// Modes below this frequency in Hz are the FE model's rigid-body modes.
pub const RIGID_BELOW_HZ: f64 = 0.05;
/// The largest distance of a panel node from the FE outer shell, as a fraction of the FE
/// element's size: the structural grid keeps a 1 m wide stem and sternpost where the hull
/// form closes on the centreline ([`super::shell::MIN_HALF_BREADTH`]), so panel nodes near the
/// perpendiculars lie up to ~0.5 m off it; elsewhere the distance is the chord error of the
/// coarser FE bilge.
pub const MAP_TOLERANCE: f64 = 0.3;

/// The measured character of one FE mode: shares of its squared displacement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Character {
    pub lateral: f64,
    pub vertical: f64,
    pub twist: f64,
    pub distortion: f64,
    pub axial: f64,
    /// Sign changes of the section heave w along the length.
    pub vertical_nodes: usize,
}

/// What a mode is, by its [`Character`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Vertical,
    Torsion,
    HorizontalAndTorsion,
    Local,
}

impl Character {
    /// The kind of the mode (module documentation).
    pub fn kind(&self) -> Kind {
        let plane = self.lateral + self.vertical + self.twist;
        if plane < GLOBAL_SHARE {
            Kind::Local
        } else if self.vertical > self.lateral + self.twist {
            Kind::Vertical
        } else if self.twist > TORSION_SHARE * (self.lateral + self.twist) {
            Kind::Torsion
        } else {
            Kind::HorizontalAndTorsion
        }
    }
}

/// The character of every mode of `modes` on the nodes of `fe`.
pub fn characters(fe: &FeMesh, modes: &FeModes) -> Vec<Character> {
    // Stations: nodes grouped by x (the generator's stations are exact).
    let mut stations: Vec<(f64, Vec<usize>)> = Vec::new();
    let mut order: Vec<usize> = (0..fe.positions.len()).collect();
    order.sort_by(|&a, &b| fe.positions[a][0].total_cmp(&fe.positions[b][0]));
    for n in order {
        let x = fe.positions[n][0];
        match stations.last_mut() {
            Some((x0, nodes)) if (x - *x0).abs() < 1e-4 => nodes.push(n),
            _ => stations.push((x, vec![n])),
        }
    }
    modes
        .modes
        .iter()
        .map(|mode| {
            let (mut lat, mut vert, mut twist, mut residual, mut axial) = (0.0, 0.0, 0.0, 0.0, 0.0);
            let mut heave = Vec::with_capacity(stations.len());
            for (_, nodes) in &stations {
                let pts: Vec<([f64; 3], [f64; 3])> = nodes
                    .iter()
                    .filter_map(|&n| {
                        let u = mode.displacement.get(&fe.node_ids[n])?;
                        Some((fe.positions[n], *u))
                    })
                    .collect();
                if pts.is_empty() {
                    continue;
                }
                let count = pts.len() as f64;
                let yc = pts.iter().map(|p| p.0[1]).sum::<f64>() / count;
                let zc = pts.iter().map(|p| p.0[2]).sum::<f64>() / count;
                // Normal equations of u_y = v − z' θ, u_z = w + y' θ (y', z' about the
                // centroid: v, w and θ decouple except through Σy', Σz' = 0).
                let (mut r2, mut sy, mut sz, mut sth) = (0.0, 0.0, 0.0, 0.0);
                for (p, u) in &pts {
                    let (dy, dz) = (p[1] - yc, p[2] - zc);
                    r2 += dy * dy + dz * dz;
                    sy += u[1];
                    sz += u[2];
                    sth += dy * u[2] - dz * u[1];
                }
                let v = sy / count;
                let w = sz / count;
                let th = if r2 > 0.0 { sth / r2 } else { 0.0 };
                for (p, u) in &pts {
                    let (dy, dz) = (p[1] - yc, p[2] - zc);
                    let ey = u[1] - (v - dz * th);
                    let ez = u[2] - (w + dy * th);
                    residual += ey * ey + ez * ez;
                    axial += u[0] * u[0];
                }
                lat += count * v * v;
                vert += count * w * w;
                twist += th * th * r2;
                heave.push(w);
            }
            let total = lat + vert + twist + residual + axial;
            let peak = heave.iter().fold(0.0f64, |m, w| m.max(w.abs()));
            let mut sign = 0.0;
            let mut changes = 0;
            for w in heave.iter().filter(|w| w.abs() > 0.05 * peak) {
                if sign != 0.0 && w.signum() != sign {
                    changes += 1;
                }
                sign = w.signum();
            }
            Character {
                lateral: lat / total,
                vertical: vert / total,
                twist: twist / total,
                distortion: residual / total,
                axial: axial / total,
                vertical_nodes: changes,
            }
        })
        .collect()
}

/// The name of the mode of a kind: "2-node vertical bending (FE mode 8)", "1st torsion (FE mode
/// 7)", … (its frequency is the mode's own field).
fn name(kind: Kind, character: &Character, order: usize, number: u32) -> String {
    let ordinal = match order {
        1 => "1st".to_string(),
        2 => "2nd".to_string(),
        3 => "3rd".to_string(),
        n => format!("{n}th"),
    };
    let what = match kind {
        Kind::Vertical => format!("{}-node vertical bending", character.vertical_nodes),
        Kind::Torsion => format!("{ordinal} torsion"),
        Kind::HorizontalAndTorsion => format!("{ordinal} horizontal bending & torsion"),
        Kind::Local => "local".to_string(),
    };
    format!("{what} (FE mode {number})")
}

/// One FE mode as kept (or left out) in the model.
#[derive(Clone, Debug, PartialEq)]
pub struct KeptMode {
    pub number: u32,
    pub frequency_hz: f64,
    pub character: Character,
    pub kind: Kind,
    /// The name in the model; `None` for modes left out (local, or beyond `count`).
    pub name: Option<String>,
}

/// Which of the FE modes `listed` (number, frequency in Hz, character) are kept: the lowest
/// `count` global flexible modes, named by kind and order; rigid-body (below
/// [`RIGID_BELOW_HZ`]) and local modes are left out.
pub fn select(listed: &[(u32, f64, Character)], count: usize) -> Vec<KeptMode> {
    let mut kept = 0;
    let mut orders = std::collections::HashMap::new();
    listed
        .iter()
        .map(|&(number, frequency_hz, character)| {
            let kind = character.kind();
            let flexible = frequency_hz >= RIGID_BELOW_HZ;
            let keep = flexible && kind != Kind::Local && kept < count;
            let name = keep.then(|| {
                kept += 1;
                let order = orders.entry(kind as u8).or_insert(0);
                *order += 1;
                name(kind, &character, *order, number)
            });
            KeptMode {
                number,
                frequency_hz,
                character,
                kind: if flexible { kind } else { Kind::Local },
                name,
            }
        })
        .collect()
}

/// The model of the container ship in `condition` from the shell FE modes: the wetted surface
/// of `density`, the lowest `count` global flexible FE modes (fewer if the FE results hold
/// fewer) mapped onto it (scaled to a_r = 1 t·m² like the beam's), the named points (their rotations by [`super::shell_points`]), then the
/// six rigid-body modes of the deck's mass properties with hydrostatic restoring. Returns the
/// model and what was done with every FE mode.
pub fn model(
    condition: Condition,
    density: MeshDensity,
    deck: &ShellDeck,
    fe: &FeMesh,
    modes: &FeModes,
    count: usize,
) -> Result<(Model, Vec<KeptMode>), GenerateError> {
    let listed: Vec<(u32, f64, Character)> = modes
        .modes
        .iter()
        .zip(characters(fe, modes))
        .map(|(m, c)| (m.number, m.frequency_hz, c))
        .collect();
    let report = select(&listed, count);
    let outer = super::shell_data::outer_shells(fe, None).map_err(GenerateError::ShellMass)?;
    let modes = super::shell_points::with_rotations(fe, &deck.points, modes)?;
    let model = mapped(condition, density, deck, fe, &outer, &modes, &report, true)?;
    Ok((model, report))
}

/// The model of the kept modes of `report` (their displacements in `modes`), mapped onto the
/// wetted surface of `density` through the FE shells `shells` (the `OUTER` shells, or those of
/// them the bundled data stores), with the deck's named points; floating freely (the six
/// rigid-body modes of the deck's mass properties and hydrostatic restoring appended) when
/// `floating`.
///
/// The FE modes are mass-normalized (φᵀMφ = 1 kg·m² in the SI deck); the shapes and the
/// points' displacements are scaled by √1000 to a_r = 1 t·m²
/// ([`super::dry_modes::GENERALIZED_MASS`]), and so are the points' rotations, which `modes`
/// must have at the points' nodes ([`super::shell_points::with_rotations`]: the deck's S4
/// results have none).
#[allow(clippy::too_many_arguments)]
pub fn mapped(
    condition: Condition,
    density: MeshDensity,
    deck: &ShellDeck,
    fe: &FeMesh,
    shells: &[u64],
    modes: &FeModes,
    report: &[KeptMode],
    floating: bool,
) -> Result<Model, GenerateError> {
    let by_number: std::collections::HashMap<u32, &FeMode> =
        modes.modes.iter().map(|m| (m.number, m)).collect();
    let kept: Vec<(&FeMode, String)> = report
        .iter()
        .filter_map(|r| r.name.clone().map(|name| (r.number, name)))
        .map(|(number, name)| {
            by_number.get(&number).map(|m| (*m, name)).ok_or_else(|| {
                GenerateError::ShellMass(format!("{}: no FE mode {number}", modes.source))
            })
        })
        .collect::<Result<_, _>>()?;
    if kept.is_empty() {
        return Err(GenerateError::TooFewModes { found: 0 });
    }
    let draught = super::draught(condition)?;
    let mesh = super::mesh::wetted_surface(draught, density.resolution(condition));
    let surface = super::shell_data::surface(fe, shells);
    let displacement = |mode: &FeMode, id: u64| {
        mode.displacement.get(&id).copied().ok_or_else(|| {
            GenerateError::ShellMass(format!(
                "{}: FE mode {} has no displacement at node {id}",
                modes.source, mode.number
            ))
        })
    };
    // FE modes are mass-normalized (a = 1 kg·m² for a dimensionless p); the shape scaled by c
    // has a = c²: a = 1 t·m² takes c = √1000.
    let scale = super::dry_modes::GENERALIZED_MASS.sqrt();
    let mut shapes = vec![Vec::with_capacity(mesh.nodes.len()); kept.len()];
    for (n, &p) in mesh.nodes.iter().enumerate() {
        let projection = surface.project(p).map_err(|(nearest, tolerance)| {
            GenerateError::ShellMass(format!(
                "panel node {n} at {p:?} is {:.3} m from the FE outer shell (tolerance {:.3} m)",
                nearest.distance, tolerance
            ))
        })?;
        let element = fe
            .element(shells[projection.element])
            .expect("shells are elements of fe");
        let (weights, corners) = shape_functions(ShellShape::Quad4, projection.xi);
        for ((mode, _), shape) in kept.iter().zip(shapes.iter_mut()) {
            let mut u = [0.0; 3];
            for (&w, &id) in weights[..corners].iter().zip(&element.nodes) {
                let d = displacement(mode, id)?;
                for k in 0..3 {
                    u[k] += w * d[k];
                }
            }
            shape.push(u.map(|x| x * scale));
        }
    }
    let points = deck
        .points
        .iter()
        .map(|(name, id)| {
            let position = fe.position(*id).ok_or_else(|| {
                GenerateError::ShellMass(format!("the deck has no node {id} (point {name})"))
            })?;
            let shape = kept
                .iter()
                .map(|(mode, _)| displacement(mode, *id).map(|u| u.map(|x| x * scale)))
                .collect::<Result<_, _>>()?;
            let rotation = kept
                .iter()
                .map(|(mode, _)| {
                    let theta = mode.rotation.as_ref().and_then(|r| r.get(id));
                    theta.map(|t| t.map(|x| x * scale)).ok_or_else(|| {
                        GenerateError::ShellMass(format!(
                            "{}: FE mode {} has no rotation at node {id} (point {name})",
                            modes.source, mode.number
                        ))
                    })
                })
                .collect::<Result<_, _>>()?;
            Ok(Point {
                name: name.clone(),
                position,
                shape,
                rotation: Some(rotation),
            })
        })
        .collect::<Result<Vec<_>, GenerateError>>()?;
    let dry: Vec<DryMode> = kept
        .iter()
        .zip(shapes)
        .map(|((mode, name), shape)| DryMode {
            name: name.clone(),
            frequency_hz: mode.frequency_hz,
            generalized_mass: mode.generalized_mass * scale * scale,
            shape,
        })
        .collect();
    let description = format!(
        "171 m container ship (Lbp 171 m, B 28 m, D 16.1 m) of Ergin & Uğurlu's hydroelastic \
         study, {} condition: {:.1} t, even keel at draught {:.3} m; {} wetted panels ({} mesh); \
         {} global flexible dry modes of a 3-D shell FE model ({} S4 shells, CalculiX), \
         generalized mass 1 t·m² each{}. x forward from the aft perpendicular, y to port, z up \
         from the waterline.",
        condition.name(),
        deck.mass_properties.mass / 1000.0,
        draught,
        mesh.panels.len(),
        density.name(),
        dry.len(),
        deck.shells,
        if floating {
            ", and the six rigid-body modes with hydrostatic restoring"
        } else {
            ""
        }
    );
    let source = "container ship shell model";
    let model = Model::new(
        source,
        format!("container-ship-{}", condition.name()),
        description,
        Fluid {
            density: hydrostatics::SEAWATER_DENSITY,
            free_surface_z: Some(0.0),
        },
        Mesh {
            nodes: mesh.nodes,
            panels: mesh.panels,
        },
        dry,
    )
    .and_then(|m| {
        m.with_rigid_body(
            source,
            Some(deck.mass_properties.clone()),
            Hydrostatics::None,
        )
    })
    .and_then(|m| m.with_points(source, points))
    .map_err(GenerateError::Model)?;
    if floating {
        crate::rigid_body::with_rigid_body_modes(&model, source, true).map_err(GenerateError::Model)
    } else {
        Ok(model)
    }
}

#[cfg(test)]
mod tests {
    use std::collections::HashMap;

    use super::*;
    use crate::import::{FeMode, Location};

    /// A box-section "ship" of nodes (stations x = 0…10, a ring of 8 nodes each) with one mode
    /// per displacement field.
    fn shares(field: impl Fn([f64; 3]) -> [f64; 3]) -> Character {
        let at = Location {
            file: "test".into(),
            line: 1,
        };
        let mut fe = FeMesh::new("test");
        let mut displacement = HashMap::new();
        let ring = [
            (-2.0, -1.0),
            (0.0, -1.0),
            (2.0, -1.0),
            (2.0, 0.5),
            (2.0, 2.0),
            (0.0, 2.0),
            (-2.0, 2.0),
            (-2.0, 0.5),
        ];
        let mut id = 0;
        for k in 0..=10 {
            for &(y, z) in &ring {
                id += 1;
                let p = [f64::from(k), y, z];
                fe.add_node(id, p, &at).unwrap();
                displacement.insert(id, field(p));
            }
        }
        let modes = FeModes {
            source: "test".into(),
            modes: vec![FeMode {
                number: 7,
                frequency_hz: 1.0,
                generalized_mass: 1.0,
                displacement,
                rotation: None,
                at,
            }],
            other_steps: 0,
        };
        characters(&fe, &modes)[0]
    }

    #[test]
    fn plane_section_motions_are_told_apart() {
        use std::f64::consts::PI;
        // Twist about an axis 1 m below the ring's centroid (z_c = 0.5): a twist about the
        // centroid plus a sway, both plane-section motion; no distortion, no axial motion.
        let c = shares(|[x, y, z]| {
            let th = (PI * x / 10.0).cos();
            [0.0, -(z + 0.5) * th, y * th]
        });
        assert!(
            c.distortion < 1e-24 && c.axial == 0.0 && c.vertical < 1e-24,
            "{c:?}"
        );
        assert!(c.twist > 0.5 && c.lateral > 0.0);
        // 2-node vertical bending: heave cos(πx/10)… has one sign change; 3-node two.
        let c = shares(|[x, _, _]| [0.0, 0.0, (PI * x / 10.0).cos()]);
        assert!(
            (c.vertical - 1.0).abs() < 1e-12 && c.vertical_nodes == 1,
            "{c:?}"
        );
        assert_eq!(c.kind(), Kind::Vertical);
        let c = shares(|[x, _, _]| [0.0, 0.0, (2.0 * PI * x / 10.0).cos()]);
        assert_eq!(c.vertical_nodes, 2);
        // Breathing of the section (sides in and out, opposite on the two sides): all
        // distortion, a local mode.
        let c = shares(|[_, y, _]| [0.0, y, 0.0]);
        assert!((c.distortion - 1.0).abs() < 1e-12, "{c:?}");
        assert_eq!(c.kind(), Kind::Local);
        // Out-of-plane motion of the stations (a bulkhead's drum mode): axial.
        let c = shares(|_| [1.0, 0.0, 0.0]);
        assert!((c.axial - 1.0).abs() < 1e-12 && c.kind() == Kind::Local);
        // Sway: lateral.
        let c = shares(|[x, _, _]| [0.0, (PI * x / 10.0).cos(), 0.0]);
        assert_eq!(c.kind(), Kind::HorizontalAndTorsion);
        assert!((c.lateral - 1.0).abs() < 1e-12);
    }
}
