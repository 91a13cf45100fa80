//! FE import: a structural FE model's dry modes carried onto a wetted-surface panel mesh.
//!
//! The flow is one way and has no FMI in it:
//! readers ([`inp`] for Abaqus/CalculiX decks, [`frd`] for CalculiX results, [`nastran`] for
//! Nastran bulk data, [`punch`] for Nastran eigenvectors, [`gdf`] and [`gmsh`] for panel
//! meshes) → an [`FeMesh`] and
//! [`FeModes`] in the FE model's own units and numbering → the wetted surface ([`surface`]: the
//! shells of a named set, or a separate panel mesh, cut at the free surface, merged, oriented
//! and checked for closure) → the mode mapping ([`mapping`]: every panel node projected onto the
//! nearest FE shell element and interpolated with its shape functions) → a validated
//! [`Model`](crate::model::Model) in SI units ([`import`]).
//!
//! Named points whose FE results have translations only (shells expanded into solids, solid
//! models) can take their rotations from a patch of nodes around them ([`spider`], the
//! least-squares rigid rotation of RBE3).
//!
//! Every reader error names the file, the line and what is wrong ([`ReadError`]); every import
//! error names the item ([`ImportError`]). Nothing is dropped or fixed silently: what the import
//! leaves out (modes below the rigid-body threshold, elements above the free surface, FE results
//! of other steps) is counted in the [`Summary`].

pub mod frd;
pub mod gdf;
pub mod gmsh;
pub mod inp;
pub mod mapping;
pub mod nastran;
pub mod punch;
pub mod spider;
pub mod surface;

mod pipeline;
mod progress;

use std::collections::{BTreeMap, HashMap};
use std::fmt;

pub use pipeline::{
    FeSurfaceModes, Imported, build_reporting, fe_surface, import_fe, import_reporting,
};
pub use pipeline::{
    ImportError, ImportOptions, LengthUnit, MassUnit, ModeRange, NamedPoint, Summary, build,
    import, read_mesh, read_modes,
};
pub use progress::{Step, Steps};

/// Where an item was read: a file and a 1-based line.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    pub file: String,
    pub line: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}, line {}", self.file, self.line)
    }
}

/// Why a file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{file}: cannot read the file: {source}")]
    Io {
        file: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{at}: {what}")]
    Syntax { at: Location, what: String },
    #[error("{file}: the file ends early (truncated?): {what}")]
    Truncated { file: String, what: String },
    #[error("{at}: element {element} refers to node {node}, which the mesh does not define")]
    MissingNode {
        at: Location,
        element: u64,
        node: u64,
    },
    #[error("{at}: {item} {id} is defined a second time")]
    Duplicate {
        at: Location,
        item: &'static str,
        id: u64,
    },
}

/// The shell element shapes a wetted surface can be made of. Node order as in Abaqus: the
/// corners counter-clockwise about the shell normal, then (second order) the midside nodes,
/// the first between corners 1 and 2.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShellShape {
    /// 3-node linear triangle (S3, S3R, M3D3, CTRIA3).
    Tri3,
    /// 4-node bilinear quadrilateral (S4, S4R, M3D4, CQUAD4).
    Quad4,
    /// 6-node quadratic triangle (S6, M3D6, CTRIA6).
    Tri6,
    /// 8-node serendipity quadrilateral (S8, S8R, M3D8, CQUAD8).
    Quad8,
}

impl ShellShape {
    /// The number of nodes of the element.
    pub fn node_count(self) -> usize {
        match self {
            ShellShape::Tri3 => 3,
            ShellShape::Quad4 => 4,
            ShellShape::Tri6 => 6,
            ShellShape::Quad8 => 8,
        }
    }

    /// The number of corner nodes (the panel's nodes).
    pub fn corner_count(self) -> usize {
        match self {
            ShellShape::Tri3 | ShellShape::Tri6 => 3,
            ShellShape::Quad4 | ShellShape::Quad8 => 4,
        }
    }

    /// The shape of an Abaqus/CalculiX element type (case-insensitive), `None` for a type that
    /// is not a shell or membrane.
    pub fn from_abaqus(element_type: &str) -> Option<ShellShape> {
        match element_type.to_ascii_uppercase().as_str() {
            "S3" | "S3R" | "STRI3" | "M3D3" => Some(ShellShape::Tri3),
            "S4" | "S4R" | "S4R5" | "M3D4" | "M3D4R" => Some(ShellShape::Quad4),
            "S6" | "STRI65" | "M3D6" => Some(ShellShape::Tri6),
            "S8" | "S8R" | "S8R5" | "M3D8" | "M3D8R" => Some(ShellShape::Quad8),
            _ => None,
        }
    }
}

/// What an element is: a shell that can carry panels, or another type (beam, solid, mass…)
/// whose nodes may carry modes but which is not part of a surface.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ElementKind {
    Shell(ShellShape),
    /// The element type as written in the file.
    Other(String),
}

impl fmt::Display for ElementKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ElementKind::Shell(shape) => write!(f, "{shape:?} shell"),
            ElementKind::Other(name) => write!(f, "{name}"),
        }
    }
}

/// One FE element: its id, kind, node ids and where it was defined.
#[derive(Clone, Debug, PartialEq)]
pub struct FeElement {
    pub id: u64,
    pub kind: ElementKind,
    pub nodes: Vec<u64>,
    pub at: Location,
}

/// A structural FE mesh as read, in the file's units and ids.
#[derive(Clone, Debug, Default)]
pub struct FeMesh {
    /// The file it was read from (the top-level file of a deck with includes).
    pub source: String,
    /// Node coordinates [x, y, z] in the file's length unit, by index.
    pub positions: Vec<[f64; 3]>,
    /// The FE id of each node, by index.
    pub node_ids: Vec<u64>,
    node_index: HashMap<u64, usize>,
    pub elements: Vec<FeElement>,
    element_index: HashMap<u64, usize>,
    /// Element sets by upper-case name, as lists of element ids.
    pub element_sets: BTreeMap<String, Vec<u64>>,
    /// Node sets by upper-case name, as lists of node ids.
    pub node_sets: BTreeMap<String, Vec<u64>>,
}

impl FeMesh {
    /// An empty mesh read from `source`.
    pub fn new(source: &str) -> FeMesh {
        FeMesh {
            source: source.to_string(),
            ..FeMesh::default()
        }
    }

    /// Adds a node; an id defined twice is an error.
    pub fn add_node(
        &mut self,
        id: u64,
        position: [f64; 3],
        at: &Location,
    ) -> Result<(), ReadError> {
        if self.node_index.contains_key(&id) {
            return Err(ReadError::Duplicate {
                at: at.clone(),
                item: "node",
                id,
            });
        }
        self.node_index.insert(id, self.positions.len());
        self.positions.push(position);
        self.node_ids.push(id);
        Ok(())
    }

    /// Adds an element; an id defined twice is an error.
    pub fn add_element(&mut self, element: FeElement) -> Result<(), ReadError> {
        if self.element_index.contains_key(&element.id) {
            return Err(ReadError::Duplicate {
                at: element.at.clone(),
                item: "element",
                id: element.id,
            });
        }
        self.element_index.insert(element.id, self.elements.len());
        self.elements.push(element);
        Ok(())
    }

    /// The index of node `id`.
    pub fn node(&self, id: u64) -> Option<usize> {
        self.node_index.get(&id).copied()
    }

    /// The position of node `id`.
    pub fn position(&self, id: u64) -> Option<[f64; 3]> {
        self.node(id).map(|i| self.positions[i])
    }

    /// The element with `id`.
    pub fn element(&self, id: u64) -> Option<&FeElement> {
        self.element_index.get(&id).map(|&i| &self.elements[i])
    }

    /// Checks that every element's nodes exist.
    pub fn check_references(&self) -> Result<(), ReadError> {
        for element in &self.elements {
            if let Some(&node) = element.nodes.iter().find(|n| self.node(**n).is_none()) {
                return Err(ReadError::MissingNode {
                    at: element.at.clone(),
                    element: element.id,
                    node,
                });
            }
        }
        Ok(())
    }

    /// The shell elements, in file order.
    pub fn shells(&self) -> impl Iterator<Item = &FeElement> {
        self.elements
            .iter()
            .filter(|e| matches!(e.kind, ElementKind::Shell(_)))
    }
}

/// One dry mode of the FE model, in the file's units.
#[derive(Clone, Debug, PartialEq)]
pub struct FeMode {
    /// The mode's number in the FE results (1-based).
    pub number: u32,
    /// Natural frequency in Hz (0 for a rigid-body mode whose eigenvalue came out ≤ 0).
    pub frequency_hz: f64,
    /// Generalized mass φᵀMφ in the FE model's mass × length² unit (1 for mass-normalized modes).
    pub generalized_mass: f64,
    /// Translation [u1, u2, u3] per node id, in the file's length unit.
    pub displacement: HashMap<u64, [f64; 3]>,
    /// Rotation [r1, r2, r3] in rad per node id, where the file has it.
    pub rotation: Option<HashMap<u64, [f64; 3]>>,
    /// Where the mode's results begin.
    pub at: Location,
}

/// The dry modes of an FE model as read.
#[derive(Clone, Debug, Default)]
pub struct FeModes {
    pub source: String,
    pub modes: Vec<FeMode>,
    /// Result blocks of other analyses (static steps…) in the file, left out.
    pub other_steps: usize,
}

/// Reads a file to text, as a [`ReadError`] naming it.
///
/// The readers then parse the text line by line and tell their [`Steps`] how far they are
/// through it ([`progress::FileProgress`]): reading the file whole is fast, the parse is the
/// slow part.
pub(crate) fn read_text(path: &std::path::Path) -> Result<String, ReadError> {
    std::fs::read_to_string(path).map_err(|source| ReadError::Io {
        file: path.display().to_string(),
        source,
    })
}
