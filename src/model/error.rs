//! Why a model was rejected: [`ModelError`] names where the model came from, [`ModelErrorKind`]
//! what is wrong with the file, and [`Invalid`] which invariant of a parsed model fails, with the
//! item (node, panel, edge, mode), its index and the offending value.
//!
//! Items are numbered as in `validate`: nodes and panels from 0 (as in the file), modes from 1.
//! A message is complete: a wrapped error's text is part of it and not exposed again as
//! `source()`, so a chain printed by the CLI says each thing once.

use thiserror::Error;

use super::mesh::Panel;
use super::validate::{LENGTH_RANGE, MAGNITUDE_RANGE, MAX_WARP_DEGREES};
use super::{FORMAT, FORMAT_VERSION};

/// Why a model was rejected. Displays as "SOURCE: what is wrong".
#[derive(Debug, Error)]
#[error("{origin}: {kind}")]
pub struct ModelError {
    /// Where the model came from: a file path, or a description such as "generated model".
    pub origin: String,
    /// What is wrong.
    pub kind: ModelErrorKind,
}

/// What is wrong with a model file or a model.
#[derive(Debug, Error)]
pub enum ModelErrorKind {
    #[error("cannot read the file: {0}")]
    Read(std::io::Error),
    #[error("not valid JSON: {0}")]
    Json(serde_json::Error),
    #[error("unknown format \"{found}\" (expected \"{FORMAT}\")")]
    UnknownFormat { found: String },
    #[error("missing \"format\": \"{FORMAT}\" (not a wetmodes model file?)")]
    MissingFormat,
    #[error("unsupported format version {found} (this wetmodes reads version {FORMAT_VERSION})")]
    UnsupportedVersion { found: u64 },
    #[error("missing or non-integer \"version\"")]
    MissingVersion,
    #[error("does not match the model format: {0}")]
    Schema(serde_json::Error),
    /// An object with the same key twice (serde_json alone would keep the last one).
    #[error("{0}")]
    DuplicateKey(serde_json::Error),
    /// The file parses, but the model breaks an invariant.
    #[error(transparent)]
    Invalid(#[from] Invalid),
}

/// An invariant of a model that does not hold; each variant names the item and the value.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum Invalid {
    #[error("the model name is empty")]
    EmptyName,
    /// A name (`item`: "the model name", "the name of mode 2") with a control character or a
    /// character XML 1.0 cannot hold; `code` is the character.
    #[error("{item} {text:?} holds the character U+{code:04X}, which a name cannot carry")]
    NameCharacter {
        item: String,
        text: String,
        code: u32,
    },
    /// A free text (the description) with a character XML 1.0 cannot hold (§2.2).
    #[error("{item} {text:?} holds the character U+{code:04X}, which an XML file cannot carry")]
    TextCharacter {
        item: String,
        text: String,
        code: u32,
    },
    #[error(
        "the mesh reaches {extent:e} m from the origin: lengths above {hi:e} m cannot be \
         computed with (wrong units?)",
        hi = LENGTH_RANGE.1
    )]
    MeshTooLarge { extent: f64 },
    #[error(
        "the mesh is {diagonal:e} m across: lengths below {lo:e} m cannot be computed with \
         (wrong units?)",
        lo = LENGTH_RANGE.0
    )]
    MeshTooSmall { diagonal: f64 },
    #[error(
        "mode {mode} (\"{name}\") has generalized mass {mass:e} kg·m², outside the {lo:e}..{hi:e} \
         that the wet analysis can compute with (wrong units?)",
        lo = MAGNITUDE_RANGE.0,
        hi = MAGNITUDE_RANGE.1
    )]
    MassMagnitude {
        mode: usize,
        name: String,
        mass: f64,
    },
    #[error(
        "mode {mode} (\"{name}\") has generalized stiffness (2π f)² a = {stiffness:e} N·m, \
         outside the {lo:e}..{hi:e} that the wet analysis can compute with",
        lo = MAGNITUDE_RANGE.0,
        hi = MAGNITUDE_RANGE.1
    )]
    StiffnessMagnitude {
        mode: usize,
        name: String,
        stiffness: f64,
    },
    /// ρ L³ U², the order of the mode's added mass, out of range.
    #[error(
        "mode {mode} (\"{name}\"): its added mass is of the order ρ L³ U² = {added:e} kg·m² \
         (density {density:e} kg/m³, mesh extent L = {extent:e} m, largest displacement \
         U = {displacement:e}), outside the {lo:e}..{hi:e} that the BEM can compute with",
        lo = MAGNITUDE_RANGE.0,
        hi = MAGNITUDE_RANGE.1
    )]
    AddedMassMagnitude {
        mode: usize,
        name: String,
        added: f64,
        density: f64,
        extent: f64,
        displacement: f64,
    },
    #[error("fluid density {density} kg/m³ is not a positive number")]
    Density { density: f64 },
    #[error("free_surface_z {z} is not a finite number")]
    FreeSurface { z: f64 },
    #[error("the mesh has no panels")]
    NoPanels,
    #[error("node {node} has a non-finite coordinate {position:?}")]
    NonFiniteNode { node: usize, position: [f64; 3] },
    #[error("panel {panel} {nodes:?} refers to node {node}, but there are only {count} nodes")]
    NodeOutOfRange {
        panel: usize,
        nodes: Panel,
        node: usize,
        count: usize,
    },
    #[error(
        "panel {panel} {nodes:?} has a repeated node (only a triangle written as \
         [n1, n2, n3, n3] may repeat one)"
    )]
    RepeatedNode { panel: usize, nodes: Panel },
    #[error("node {node} is not used by any panel")]
    UnusedNode { node: usize },
    #[error(
        "nodes {first} and {second} coincide at {position:?}: panels must share nodes, not \
         copies of them"
    )]
    CoincidentNodes {
        first: usize,
        second: usize,
        position: [f64; 3],
    },
    #[error("panel {panel} {nodes:?} has zero area")]
    ZeroArea { panel: usize, nodes: Panel },
    /// `corner` is 1-based, as in the message.
    #[error("panel {panel} {nodes:?} is folded or not convex at its corner {corner} (node {node})")]
    Folded {
        panel: usize,
        nodes: Panel,
        corner: usize,
        node: usize,
    },
    #[error(
        "panel {panel} {nodes:?} is strongly warped: its two triangles meet at {degrees:.1}° \
         (at most {MAX_WARP_DEGREES}° allowed)"
    )]
    Warped {
        panel: usize,
        nodes: Panel,
        degrees: f64,
    },
    #[error(
        "panel {panel} lies in the free surface z = {free_surface_z} m: a lid or deck is not \
         wetted surface"
    )]
    InFreeSurface { panel: usize, free_surface_z: f64 },
    #[error(
        "panel {panel} lies above the free surface z = {free_surface_z} m: its node {node} is at \
         z = {z} m (the wetted surface ends at the waterline)"
    )]
    AboveFreeSurface {
        panel: usize,
        free_surface_z: f64,
        node: usize,
        z: f64,
    },
    /// An edge with one panel below the free surface (`free_surface`) or in unbounded fluid.
    #[error(
        "edge ({}, {}) belongs to panel {panel} only, {}",
        .edge.0,
        .edge.1,
        if *.free_surface {
            "below the free surface: the wetted surface has a hole"
        } else {
            "in unbounded fluid the surface must be closed"
        }
    )]
    OpenEdge {
        edge: (usize, usize),
        panel: usize,
        free_surface: bool,
    },
    #[error(
        "panels {first} and {second} have inconsistent orientation: both run along their common \
         edge ({}, {}) in the same direction",
        .edge.0,
        .edge.1
    )]
    InconsistentOrientation {
        first: usize,
        second: usize,
        edge: (usize, usize),
    },
    #[error(
        "edge ({}, {}) is shared by {} panels {panels:?}: the surface is not a manifold",
        .edge.0,
        .edge.1,
        .panels.len()
    )]
    NonManifoldEdge {
        edge: (usize, usize),
        panels: Vec<usize>,
    },
    /// `piece` is the first panel of the offending connected piece when the surface has several.
    #[error(
        "the panel normals {}point into the body (the volume enclosed by its panels as oriented \
         is {volume:.6e} m³): number each panel's nodes the other way round, so that \
         (n2 − n1) × (n4 − n1) points into the fluid",
        match .piece {
            Some(panel) => format!("of the piece of the surface that holds panel {panel} "),
            None => String::new(),
        }
    )]
    InwardNormals { piece: Option<usize>, volume: f64 },
    #[error("the model has no modes")]
    NoModes,
    #[error("mode {mode} has an empty name")]
    EmptyModeName { mode: usize },
    #[error("modes {first} and {second} have the same name \"{name}\"")]
    DuplicateModeName {
        first: usize,
        second: usize,
        name: String,
    },
    #[error(
        "mode {mode} (\"{name}\") has frequency {frequency_hz} Hz: it must be zero (rigid body) \
         or positive"
    )]
    Frequency {
        mode: usize,
        name: String,
        frequency_hz: f64,
    },
    #[error("mode {mode} (\"{name}\") has generalized mass {mass} kg·m²: it must be positive")]
    GeneralizedMass {
        mode: usize,
        name: String,
        mass: f64,
    },
    #[error("mode {mode} (\"{name}\") has {vectors} shape vectors for {nodes} nodes")]
    ShapeLength {
        mode: usize,
        name: String,
        vectors: usize,
        nodes: usize,
    },
    #[error(
        "mode {mode} (\"{name}\") has a non-finite displacement {displacement:?} at node {node}"
    )]
    NonFiniteDisplacement {
        mode: usize,
        name: String,
        node: usize,
        displacement: [f64; 3],
    },
    #[error("mass_properties: mass {mass} kg is not a positive number")]
    Mass { mass: f64 },
    #[error("mass_properties: centre_of_gravity {position:?} is not finite")]
    CentreOfGravity { position: [f64; 3] },
    /// `row` and `column` are 1-based.
    #[error("mass_properties: inertia entry ({row}, {column}) = {value} is not finite")]
    InertiaNotFinite {
        row: usize,
        column: usize,
        value: f64,
    },
    /// `row` and `column` are 1-based, as in the message.
    #[error(
        "mass_properties: inertia is not symmetric: entry ({row}, {column}) is {value} but \
         ({column}, {row}) is {transposed}"
    )]
    InertiaNotSymmetric {
        row: usize,
        column: usize,
        value: f64,
        transposed: f64,
    },
    #[error(
        "mass_properties: the inertia tensor is not positive definite (principal moments \
         {moments:?} kg·m²)"
    )]
    InertiaNotPositive { moments: [f64; 3] },
    #[error(
        "mass_properties: no body has this inertia tensor: its principal moment {moment} kg·m² \
         exceeds the sum {others} kg·m² of the other two"
    )]
    InertiaTriangle { moment: f64, others: f64 },
    #[error(
        "hydrostatics: true needs the mass_properties (mass, centre of gravity, inertia) of the \
         floating body"
    )]
    HydrostaticsWithoutMassProperties,
    #[error("hydrostatics: true needs a free surface (free_surface_z is null)")]
    HydrostaticsWithoutFreeSurface,
    #[error(
        "hydrostatics: the given matrix must be {modes}×{modes} (one row and column per mode), \
         it has {} rows of {rows:?} entries",
        .rows.len()
    )]
    HydrostaticsShape { modes: usize, rows: Vec<usize> },
    /// `row` and `column` are 1-based.
    #[error("hydrostatics: entry ({row}, {column}) = {value} is not finite")]
    HydrostaticsNotFinite {
        row: usize,
        column: usize,
        value: f64,
    },
    #[error(
        "hydrostatics: the given matrix is not symmetric: entry ({row}, {column}) is {value} but \
         ({column}, {row}) is {transposed}"
    )]
    HydrostaticsNotSymmetric {
        row: usize,
        column: usize,
        value: f64,
        transposed: f64,
    },
    #[error(
        "the model has no mass_properties (mass, centre_of_gravity, inertia) to build the \
         rigid-body modes from"
    )]
    NoMassProperties,
    #[error(
        "the model has a given hydrostatics matrix, which does not cover the rigid-body modes: \
         give it for all modes after adding them, or use hydrostatics: true"
    )]
    GivenHydrostaticsForNewModes,
    #[error("point {point} has an empty name")]
    EmptyPointName { point: usize },
    #[error(
        "point {point} is named \"{name}\", which is not usable in the FMU's variable names \
         (NAME.force[1], …): a name is a letter or _ followed by letters, digits or _"
    )]
    PointNameNotIdentifier { point: usize, name: String },
    #[error(
        "point {point} is named \"{name}\", a name of the FMU's own variables (f, p, pdot, \
         pddot, rho, zeta, p_start, pdot_start, dry_frequency, wet_frequency, added_mass)"
    )]
    ReservedPointName { point: usize, name: String },
    #[error("two points are named \"{name}\"")]
    DuplicatePointName { name: String },
    #[error("point {point} (\"{name}\") has a non-finite position {position:?}")]
    NonFinitePoint {
        point: usize,
        name: String,
        position: [f64; 3],
    },
    /// `what` is "shape" or "rotation".
    #[error("point {point} (\"{name}\") has {vectors} {what} vectors for {modes} modes")]
    PointVectorCount {
        point: usize,
        name: String,
        what: &'static str,
        vectors: usize,
        modes: usize,
    },
    /// `mode` is 1-based.
    #[error("point {point} (\"{name}\") has a non-finite {what} {value:?} in mode {mode}")]
    NonFinitePointVector {
        point: usize,
        name: String,
        what: &'static str,
        mode: usize,
        value: [f64; 3],
    },
}
