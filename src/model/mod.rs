//! The wetmodes model: a wetted-surface mesh, the dry (in vacuo) modes of the structure, and the
//! fluid, read from and written to the `wetmodes-model` JSON interchange format and validated.
//!
//! Units are SI throughout: lengths in m, density in kg/m³, frequencies in Hz, generalized masses
//! in kg·m² (mode shapes are scaled so that the principal coordinates p are dimensionless).
//!
//! [`Model::from_json`], [`Model::from_file`] and [`Model::new`] validate what they build. The
//! fields are public to read; code that builds or changes a model by hand calls
//! [`Model::validate`] before using it, and the BEM validates its input again itself, so no
//! invariant it relies on (shape counts, node indices) can be broken unnoticed.

mod error;
mod mass_properties;
mod mesh;
mod modes;
mod points;
mod validate;

use std::path::Path;

use serde::{Deserialize, Serialize};

pub use error::{Invalid, ModelError, ModelErrorKind};
pub use mass_properties::{Hydrostatics, MassProperties};
pub use mesh::{Mesh, Panel};
pub use modes::DryMode;
pub use points::{Point, RESERVED_POINT_NAMES, is_identifier};

/// The value of the `format` field of a model file.
pub const FORMAT: &str = "wetmodes-model";
/// The version of the model format this build reads and writes.
pub const FORMAT_VERSION: u32 = 1;

/// The fluid around the body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Fluid density ρ in kg/m³.
    pub density: f64,
    /// Height of the free surface in m, with the fluid below it (φ = 0 on the plane
    /// z = free_surface_z, the infinite-frequency limit). `None` (JSON `null`) means unbounded
    /// fluid. The field is required in the file: a forgotten free surface is not unbounded fluid.
    #[serde(deserialize_with = "required_option")]
    pub free_surface_z: Option<f64>,
}

/// Reads an `Option` that must be present (as a value or `null`): with `deserialize_with`, serde
/// no longer treats a missing field as `None`.
fn required_option<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    Option::<f64>::deserialize(d)
}

/// A validated model: mesh, dry modes and fluid.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// Short name of the model (used as the FMU's modelName).
    pub name: String,
    /// Free text describing the model.
    pub description: String,
    pub fluid: Fluid,
    pub mesh: Mesh,
    /// The dry modes; every shape has one displacement per mesh node.
    pub modes: Vec<DryMode>,
    /// The rigid-body mass properties of the floating structure, if given (`mass_properties`).
    pub mass_properties: Option<MassProperties>,
    /// The hydrostatic restoring (`hydrostatics`: absent or false, true, or a matrix).
    pub hydrostatics: Hydrostatics,
    /// Named points with their displacement in every mode (optional in the file, may be empty).
    pub points: Vec<Point>,
}

/// A JSON document read only to check that no object has the same key twice (serde_json
/// keeps the last one, silently).
struct UniqueKeys;

impl<'de> Deserialize<'de> for UniqueKeys {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(UniqueKeysVisitor)
    }
}

struct UniqueKeysVisitor;

impl<'de> serde::de::Visitor<'de> for UniqueKeysVisitor {
    type Value = UniqueKeys;

    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("any JSON value")
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<UniqueKeys, A::Error> {
        let mut keys = std::collections::HashSet::new();
        while let Some(key) = map.next_key::<String>()? {
            if !keys.insert(key.clone()) {
                return Err(serde::de::Error::custom(format!(
                    "duplicate key \"{key}\" (each key may appear once in an object)"
                )));
            }
            map.next_value::<UniqueKeys>()?;
        }
        Ok(UniqueKeys)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<UniqueKeys, A::Error> {
        while seq.next_element::<UniqueKeys>()?.is_some() {}
        Ok(UniqueKeys)
    }

    fn visit_bool<E>(self, _: bool) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }

    fn visit_i64<E>(self, _: i64) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }

    fn visit_u64<E>(self, _: u64) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }

    fn visit_f64<E>(self, _: f64) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }

    fn visit_str<E>(self, _: &str) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }

    fn visit_unit<E>(self) -> Result<UniqueKeys, E> {
        Ok(UniqueKeys)
    }
}

/// The model file exactly as it is written, before validation.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    format: String,
    version: u32,
    name: String,
    description: String,
    fluid: Fluid,
    mesh: Mesh,
    modes: Vec<DryMode>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    mass_properties: Option<MassProperties>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    hydrostatics: Option<mass_properties::HydrostaticsField>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    points: Vec<Point>,
}

impl Model {
    /// Builds and validates a model from its parts. `source` names it in error messages.
    pub fn new(
        source: &str,
        name: String,
        description: String,
        fluid: Fluid,
        mesh: Mesh,
        modes: Vec<DryMode>,
    ) -> Result<Model, ModelError> {
        let model = Model {
            name,
            description,
            fluid,
            mesh,
            modes,
            mass_properties: None,
            hydrostatics: Hydrostatics::None,
            points: Vec::new(),
        };
        model.validate(source)?;
        Ok(model)
    }

    /// The model with `mass_properties` and `hydrostatics` set, validated again.
    pub fn with_rigid_body(
        mut self,
        source: &str,
        mass_properties: Option<MassProperties>,
        hydrostatics: Hydrostatics,
    ) -> Result<Model, ModelError> {
        self.mass_properties = mass_properties;
        self.hydrostatics = hydrostatics;
        self.validate(source)?;
        Ok(self)
    }

    /// The model with `points` added, validated again.
    pub fn with_points(mut self, source: &str, points: Vec<Point>) -> Result<Model, ModelError> {
        self.points = points;
        self.validate(source)?;
        Ok(self)
    }

    /// Checks every invariant of a model (see the module `validate`); `source` names it in the
    /// error.
    pub fn validate(&self, source: &str) -> Result<(), ModelError> {
        validate::validate(self)
            .and_then(|()| points::validate(&self.points, self.modes.len()))
            .map_err(|invalid| ModelError {
                origin: source.to_string(),
                kind: invalid.into(),
            })
    }

    /// Parses and validates a model from JSON text. `source` names it in error messages.
    pub fn from_json(text: &str, source: &str) -> Result<Model, ModelError> {
        let error = |kind: ModelErrorKind| ModelError {
            origin: source.to_string(),
            kind,
        };
        // Check format and version first, so that a file of another kind gets that answer
        // rather than a complaint about its first unexpected field.
        let header: serde_json::Value =
            serde_json::from_str(text).map_err(|e| error(ModelErrorKind::Json(e)))?;
        // serde_json keeps the last of two equal keys; in a model file they are a mistake.
        serde_json::from_str::<UniqueKeys>(text)
            .map_err(|e| error(ModelErrorKind::DuplicateKey(e)))?;
        match header.get("format").and_then(|f| f.as_str()) {
            Some(FORMAT) => {}
            Some(other) => {
                return Err(error(ModelErrorKind::UnknownFormat {
                    found: other.to_string(),
                }));
            }
            None => {
                return Err(error(ModelErrorKind::MissingFormat));
            }
        }
        match header.get("version").and_then(|v| v.as_u64()) {
            Some(v) if v == u64::from(FORMAT_VERSION) => {}
            Some(v) => {
                return Err(error(ModelErrorKind::UnsupportedVersion { found: v }));
            }
            None => return Err(error(ModelErrorKind::MissingVersion)),
        }
        let file: ModelFile =
            serde_json::from_value(header).map_err(|e| error(ModelErrorKind::Schema(e)))?;
        let model = Model {
            name: file.name,
            description: file.description,
            fluid: file.fluid,
            mesh: file.mesh,
            modes: file.modes,
            mass_properties: file.mass_properties,
            hydrostatics: file
                .hydrostatics
                .map(Hydrostatics::from)
                .unwrap_or_default(),
            points: file.points,
        };
        model.validate(source)?;
        Ok(model)
    }

    /// Reads and validates a model file.
    pub fn from_file(path: &Path) -> Result<Model, ModelError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ModelError {
            origin: source.clone(),
            kind: ModelErrorKind::Read(e),
        })?;
        Model::from_json(&text, &source)
    }

    /// Writes the model in the `wetmodes-model` JSON format (compact, one line).
    pub fn to_json(&self) -> String {
        let file = ModelFile {
            format: FORMAT.to_string(),
            version: FORMAT_VERSION,
            name: self.name.clone(),
            description: self.description.clone(),
            fluid: self.fluid.clone(),
            mesh: self.mesh.clone(),
            modes: self.modes.clone(),
            mass_properties: self.mass_properties.clone(),
            hydrostatics: self.hydrostatics.field(),
            points: self.points.clone(),
        };
        serde_json::to_string(&file).expect("a model always serializes")
    }

    /// Number of dry modes M.
    pub fn mode_count(&self) -> usize {
        self.modes.len()
    }

    /// Generalized masses a_r in kg·m², one per dry mode.
    pub fn generalized_masses(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.generalized_mass).collect()
    }

    /// For each dry mode, whether it is a rigid-body mode (dry frequency 0).
    pub fn rigid_body_modes(&self) -> Vec<bool> {
        self.modes.iter().map(|m| m.frequency_hz == 0.0).collect()
    }

    /// Generalized stiffnesses c_r = (2π f_r)² a_r in N·m, one per dry mode.
    pub fn generalized_stiffnesses(&self) -> Vec<f64> {
        self.modes
            .iter()
            .map(DryMode::generalized_stiffness)
            .collect()
    }
}
