//! Named points of the structure: the FE displacement (and rotation, where the FE results have
//! it) of chosen FE nodes in every dry mode, for sensors and load points of the FMU.

use serde::{Deserialize, Serialize};

use super::error::Invalid;

/// The names of the FMU's own variables (f[i], p[i], …, added_mass[i,j]): a point named so would
/// make `NAME.force[1]` clash with them under FMI's structured naming convention.
/// `fmi::variables` tests that every one of its non-point variables has a base name listed here.
pub const RESERVED_POINT_NAMES: [&str; 11] = [
    "f",
    "p",
    "pdot",
    "pddot",
    "rho",
    "zeta",
    "p_start",
    "pdot_start",
    "dry_frequency",
    "wet_frequency",
    "added_mass",
];

/// Whether `name` is an FMI 2.0 structured-name identifier (§2.2.9, variableNamingConvention
/// "structured": `nondigit { digit | nondigit }` with nondigit `_` or an ASCII letter), so that
/// `NAME.force[1]` is a valid structured variable name.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// A named point: its position and, per dry mode, its displacement and optionally its rotation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Point {
    /// A name unique among the model's points, an identifier ([`is_identifier`]) and none of
    /// [`RESERVED_POINT_NAMES`]: the FMU's port variables are `NAME.force[1]`, ….
    pub name: String,
    /// Position [x, y, z] in m.
    pub position: [f64; 3],
    /// Displacement [ux, uy, uz] in m per unit principal coordinate, one per dry mode.
    pub shape: Vec<[f64; 3]>,
    /// Rotation [rx, ry, rz] in rad per unit principal coordinate, one per dry mode, where known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotation: Option<Vec<[f64; 3]>>,
}

/// Checks the points against `modes` dry modes: names non-empty, identifiers, not reserved and
/// unique, every number finite, one shape (and rotation) vector per mode.
pub(super) fn validate(points: &[Point], modes: usize) -> Result<(), Invalid> {
    let mut names = std::collections::HashSet::new();
    for (i, point) in points.iter().enumerate() {
        let name = || point.name.clone();
        if point.name.trim().is_empty() {
            return Err(Invalid::EmptyPointName { point: i });
        }
        if !is_identifier(&point.name) {
            return Err(Invalid::PointNameNotIdentifier {
                point: i,
                name: name(),
            });
        }
        if RESERVED_POINT_NAMES.contains(&point.name.as_str()) {
            return Err(Invalid::ReservedPointName {
                point: i,
                name: name(),
            });
        }
        if !names.insert(point.name.as_str()) {
            return Err(Invalid::DuplicatePointName { name: name() });
        }
        if point.position.iter().any(|x| !x.is_finite()) {
            return Err(Invalid::NonFinitePoint {
                point: i,
                name: name(),
                position: point.position,
            });
        }
        let vectors = [
            ("shape", Some(&point.shape)),
            ("rotation", point.rotation.as_ref()),
        ];
        for (what, list) in vectors {
            let Some(list) = list else { continue };
            if list.len() != modes {
                return Err(Invalid::PointVectorCount {
                    point: i,
                    name: name(),
                    what,
                    vectors: list.len(),
                    modes,
                });
            }
            if let Some(r) = list.iter().position(|u| u.iter().any(|x| !x.is_finite())) {
                return Err(Invalid::NonFinitePointVector {
                    point: i,
                    name: name(),
                    what,
                    mode: r + 1,
                    value: list[r],
                });
            }
        }
    }
    Ok(())
}
