//! The import itself: FE mesh and modes → wetted surface → mapped modes → a validated model.

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::mapping::{FeSurface, Target};
use super::nastran::Frames;
use super::progress::{self, Step, Steps};
use super::spider::{self, Spider, SpiderError};
use super::surface::{self, SourcePanel, SurfaceError};
use super::{
    ElementKind, FeElement, FeMesh, FeMode, FeModes, ReadError, frd, gdf, gmsh, inp, nastran, punch,
};
use crate::model::{DryMode, Fluid, Mesh, Model, ModelError, Point};

/// The length unit of the FE model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LengthUnit {
    M,
    Mm,
}

impl LengthUnit {
    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::M => 1.0,
            LengthUnit::Mm => 1e-3,
        }
    }
    fn name(self) -> &'static str {
        match self {
            LengthUnit::M => "m",
            LengthUnit::Mm => "mm",
        }
    }
}

/// The mass unit of the FE model.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MassUnit {
    Kg,
    T,
}

impl MassUnit {
    /// Kilograms per unit.
    pub fn kilograms(self) -> f64 {
        match self {
            MassUnit::Kg => 1.0,
            MassUnit::T => 1e3,
        }
    }
    fn name(self) -> &'static str {
        match self {
            MassUnit::Kg => "kg",
            MassUnit::T => "t",
        }
    }
}

/// FE mode numbers `first..=last`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModeRange {
    pub first: u32,
    pub last: u32,
}

impl std::str::FromStr for ModeRange {
    type Err = String;
    /// `A-B` or a single number `A`.
    fn from_str(text: &str) -> Result<ModeRange, String> {
        let number = |s: &str| {
            s.trim()
                .parse::<u32>()
                .map_err(|_| format!("\"{text}\" is not a mode range A-B of FE mode numbers"))
        };
        let (first, last) = match text.split_once('-') {
            Some((a, b)) => (number(a)?, number(b)?),
            None => (number(text)?, number(text)?),
        };
        if first > last {
            return Err(format!(
                "mode range {text}: the first mode is after the last"
            ));
        }
        Ok(ModeRange { first, last })
    }
}

/// What to import and how.
#[derive(Clone, Debug)]
pub struct ImportOptions {
    /// The free surface z = Z, in the FE model's length unit (like the deck's coordinates).
    pub free_surface_z: f64,
    /// Fluid density in kg/m³.
    pub density: f64,
    /// The element set whose shells are the wetted surface; with `panels`, the set of shells
    /// the panel nodes are projected onto.
    pub wetted: Option<String>,
    /// A separate panel mesh (in the FE model's length unit).
    pub panels: Option<PathBuf>,
    /// Modes below this frequency (Hz) are rigid-body modes and skipped, unless `keep_rigid`.
    pub min_frequency_hz: f64,
    pub keep_rigid: bool,
    /// Only these FE modes.
    pub modes: Option<ModeRange>,
    pub length_unit: LengthUnit,
    pub mass_unit: MassUnit,
    /// Largest distance from a panel node to the FE surface, as a fraction of the size of the
    /// FE element it lands on.
    pub map_tolerance: f64,
    /// Named points (`--point`).
    pub points: Vec<NamedPoint>,
}

/// A named point of the imported model (`--point NAME=NODE[,radius=R]`): the FE node whose
/// translations it takes in every kept mode, and where its rotations come from.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedPoint {
    pub name: String,
    /// The FE node id.
    pub node: u64,
    /// With a radius R (the FE model's length unit), the point's rotation in each mode is the
    /// least-squares rigid rotation of the patch of every shell node within R of the node
    /// ([`super::spider`], RBE3), even where the results carry rotations. Without, the rotation
    /// is the results' at the node where they carry it (a `.pch`), else the point has none.
    pub radius: Option<f64>,
}

impl Default for ImportOptions {
    fn default() -> ImportOptions {
        ImportOptions {
            free_surface_z: 0.0,
            density: 1025.0,
            wetted: None,
            panels: None,
            min_frequency_hz: 0.05,
            keep_rigid: false,
            modes: None,
            length_unit: LengthUnit::M,
            mass_unit: MassUnit::Kg,
            map_tolerance: 0.01,
            points: Vec::new(),
        }
    }
}

/// What the import read, made and left out.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    pub fe_nodes: usize,
    pub fe_elements: usize,
    pub fe_shells: usize,
    /// FE modes in the results file.
    pub fe_modes: usize,
    /// Result blocks of non-modal steps in the results file, left out.
    pub other_steps: usize,
    pub panels: usize,
    pub panel_nodes: usize,
    /// Panels cut by the free surface, and dropped above it.
    pub cut: usize,
    pub dropped: usize,
    /// Corners merged, and nodes moved onto the free surface (slivers).
    pub merged_nodes: usize,
    pub snapped_nodes: usize,
    /// Displaced volume in m³.
    pub volume: f64,
    /// FE numbers and frequencies of the modes kept.
    pub kept: Vec<(u32, f64)>,
    /// FE numbers, frequencies and why, of the modes skipped.
    pub skipped: Vec<(u32, f64, &'static str)>,
    /// Largest and mean distance of a panel node from the FE surface, in m.
    pub max_distance: f64,
    pub mean_distance: f64,
    pub elapsed_s: f64,
}

/// Why an import failed.
#[derive(Debug, thiserror::Error)]
pub enum ImportError {
    #[error(transparent)]
    Read(#[from] ReadError),
    #[error("{file}: unknown file type (expected {expected})")]
    UnknownFormat {
        file: String,
        expected: &'static str,
    },
    #[error("give the wetted surface: --wetted SET (FE shells) or --panels FILE (a panel mesh)")]
    NoSurface,
    #[error("{file}: no element set \"{set}\" (the sets are: {known})")]
    UnknownSet {
        file: String,
        set: String,
        known: String,
    },
    #[error("{file}: set {set} names element {element}, which the mesh does not define")]
    MissingElement {
        file: String,
        set: String,
        element: u64,
    },
    #[error(
        "{at}: element {element} of the wetted set {set} is of type {kind}, which cannot be a \
         panel (shells and membranes: S3, S3R, S4, S4R, M3D3, M3D4, S6, S8, S8R)",
        at = element.at, element = element.id, kind = element.kind
    )]
    NotAPanel {
        set: String,
        element: Box<FeElement>,
    },
    #[error("{file}: the wetted surface ({what}): {source}")]
    Surface {
        file: String,
        what: String,
        #[source]
        source: Box<SurfaceError>,
    },
    #[error(
        "{file}: none of the {count} nodes of FE mode {mode} is a node of {mesh}: the results \
         belong to another model"
    )]
    ForeignModes {
        file: String,
        mode: u32,
        count: usize,
        mesh: String,
    },
    #[error(
        "{file}: FE mode {mode} has no displacement at node {node}, which the wetted surface \
         uses{hint}"
    )]
    MissingDisplacement {
        file: String,
        mode: u32,
        node: u64,
        hint: &'static str,
    },
    #[error("{file}: no FE mode is left to import ({why})")]
    NoModes { file: String, why: String },
    #[error(
        "panel node {node} at {position:?} is {distance:.6e} from the FE surface (nearest: \
         element {element}), farther than the tolerance {tolerance:.6e} ({fraction} of that \
         element's size; --map-tolerance changes it)"
    )]
    TooFar {
        node: usize,
        position: [f64; 3],
        distance: f64,
        element: u64,
        tolerance: f64,
        fraction: f64,
    },
    #[error("--point {name}={node}: {file} has no node {node}")]
    UnknownPointNode {
        name: String,
        node: u64,
        file: String,
    },
    #[error("--point {name}={node}: {file} has no displacement at node {node} in FE mode {mode}")]
    PointWithoutDisplacement {
        name: String,
        node: u64,
        file: String,
        mode: u32,
    },
    #[error(
        "--point {name}={point},radius={radius}: {file} has no displacement at the patch's node \
         {node} in FE mode {mode}"
    )]
    PatchWithoutDisplacement {
        name: String,
        point: u64,
        radius: f64,
        node: u64,
        file: String,
        mode: u32,
    },
    /// A point's patch cannot determine its rotation (the message names the point).
    #[error(transparent)]
    PointRotation(#[from] SpiderError),
    #[error("{0}")]
    Option(String),
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Reads an FE mesh, by its extension: `.inp` (Abaqus/CalculiX), `.bdf`, `.dat`, `.nas`,
/// `.blk` (Nastran bulk data), `.gdf` (a WAMIT panel mesh, for `--panels`), `.msh` (Gmsh 4.1
/// or 2.2 ASCII). The frames rotate displacements given in the grids' CD systems to the basic
/// system (empty but for Nastran).
pub fn read_mesh(path: &Path) -> Result<(FeMesh, Frames), ImportError> {
    read_mesh_reporting(path, &progress::ignore)
}

/// [`read_mesh`], telling `steps` how far it is through the file (panel meshes, `.gdf` and
/// `.msh`, only when it starts and when it is done).
fn read_mesh_reporting(path: &Path, steps: Steps<'_>) -> Result<(FeMesh, Frames), ImportError> {
    let whole = |read: fn(&Path) -> Result<FeMesh, ReadError>| {
        let file = path.display().to_string();
        let total = std::fs::metadata(path).map_or(0, |m| m.len());
        steps(Step::Read {
            file: &file,
            done: 0,
            total,
        });
        let mesh = read(path)?;
        steps(Step::Read {
            file: &file,
            done: total,
            total,
        });
        Ok::<_, ImportError>((mesh, Frames::default()))
    };
    match extension(path).as_str() {
        "inp" => Ok((inp::read_reporting(path, steps)?, Frames::default())),
        "bdf" | "dat" | "nas" | "blk" => Ok(nastran::read_reporting(path, steps)?),
        "gdf" => whole(gdf::read),
        "msh" => whole(gmsh::read),
        _ => Err(ImportError::UnknownFormat {
            file: path.display().to_string(),
            expected: "an Abaqus/CalculiX deck .inp, Nastran bulk data .bdf, .dat, .nas, .blk, a \
                       WAMIT panel mesh .gdf or a Gmsh mesh .msh",
        }),
    }
}

/// Reads FE modes, by extension: `.frd` (CalculiX results, ASCII), `.pch` (Nastran punch).
pub fn read_modes(path: &Path) -> Result<FeModes, ImportError> {
    read_modes_reporting(path, &progress::ignore)
}

/// [`read_modes`], telling `steps` how far it is through the file.
fn read_modes_reporting(path: &Path, steps: Steps<'_>) -> Result<FeModes, ImportError> {
    match extension(path).as_str() {
        "frd" => Ok(frd::read_reporting(path, steps)?),
        "pch" | "punch" => Ok(punch::read_reporting(path, steps)?),
        _ => Err(ImportError::UnknownFormat {
            file: path.display().to_string(),
            expected: "CalculiX results .frd or a Nastran punch file .pch",
        }),
    }
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

/// Imports the FE model `mesh_path` with its modes `modes_path` as a validated model in SI
/// units, and says what it did.
pub fn import(
    mesh_path: &Path,
    modes_path: &Path,
    options: &ImportOptions,
) -> Result<(Model, Summary), ImportError> {
    import_reporting(mesh_path, modes_path, options, &progress::ignore)
}

/// [`import`], telling `steps` how far it is: through the mesh, the modes and the panel mesh
/// files, then through the mapping of the panel nodes ([`Step`]).
pub fn import_reporting(
    mesh_path: &Path,
    modes_path: &Path,
    options: &ImportOptions,
    steps: Steps<'_>,
) -> Result<(Model, Summary), ImportError> {
    let imported = import_fe(mesh_path, modes_path, options, steps)?;
    Ok((imported.model, imported.summary))
}

/// An import with the FE mesh and modes it was made from.
pub struct Imported {
    pub model: Model,
    pub summary: Summary,
    pub fe: FeMesh,
    /// The FE modes, displacements in the mesh's basic system.
    pub fe_modes: FeModes,
}

/// [`import_reporting`], keeping the FE mesh and modes (for [`fe_surface`]).
pub fn import_fe(
    mesh_path: &Path,
    modes_path: &Path,
    options: &ImportOptions,
    steps: Steps<'_>,
) -> Result<Imported, ImportError> {
    let start = Instant::now();
    let (fe, frames) = read_mesh_reporting(mesh_path, steps)?;
    let mut fe_modes = read_modes_reporting(modes_path, steps)?;
    frames.to_basic(&mut fe_modes);
    let (model, mut summary) = build_reporting(&fe, &fe_modes, options, steps)?;
    summary.elapsed_s = start.elapsed().as_secs_f64();
    Ok(Imported {
        model,
        summary,
        fe,
        fe_modes,
    })
}

/// The FE surface the modes are taken from, whole (above the free surface too): the shells of
/// [`ImportOptions::wetted`] (all shells without it), with the FE modes at its nodes, in SI
/// units.
#[derive(Clone, Debug)]
pub struct FeSurfaceModes {
    /// The positions of the shells' nodes (m), each node once, in the order the shells first
    /// use them.
    pub nodes: Vec<[f64; 3]>,
    /// The FE id of each node.
    pub node_ids: Vec<u64>,
    /// Each shell's nodes as indices into `nodes`, in the element's node order (corners
    /// counter-clockwise, then the midside nodes of a second-order shell, as in Abaqus).
    pub cells: Vec<Vec<usize>>,
    /// The FE id of each shell.
    pub element_ids: Vec<u64>,
    /// The FE modes: (FE mode number, frequency in Hz, displacement per node in m per unit
    /// modal coordinate).
    pub modes: Vec<(u32, f64, Vec<[f64; 3]>)>,
}

/// The FE surface of an import of `fe` and `fe_modes` with `options`, carrying the FE modes
/// numbered `numbers` (the [`Summary::kept`] ones); a node of the surface without a
/// displacement in one of them is an error.
pub fn fe_surface(
    fe: &FeMesh,
    fe_modes: &FeModes,
    options: &ImportOptions,
    numbers: &[u32],
) -> Result<FeSurfaceModes, ImportError> {
    let length = options.length_unit.metres();
    let elements: Vec<&FeElement> = match &options.wetted {
        Some(set) => shells_of_set(fe, set)?,
        None => fe.shells().collect(),
    };
    let mut index = std::collections::HashMap::new();
    let mut surface = FeSurfaceModes {
        nodes: Vec::new(),
        node_ids: Vec::new(),
        cells: Vec::with_capacity(elements.len()),
        element_ids: elements.iter().map(|e| e.id).collect(),
        modes: Vec::new(),
    };
    for element in &elements {
        let cell = element
            .nodes
            .iter()
            .map(|&id| {
                *index.entry(id).or_insert_with(|| {
                    let position = fe.position(id).expect("references are checked on reading");
                    surface.nodes.push(position.map(|x| x * length));
                    surface.node_ids.push(id);
                    surface.nodes.len() - 1
                })
            })
            .collect();
        surface.cells.push(cell);
    }
    for mode in fe_modes
        .modes
        .iter()
        .filter(|m| numbers.contains(&m.number))
    {
        let displacement = surface
            .node_ids
            .iter()
            .map(|id| {
                mode.displacement
                    .get(id)
                    .map(|u| u.map(|x| x * length))
                    .ok_or(ImportError::MissingDisplacement {
                        file: fe_modes.source.clone(),
                        mode: mode.number,
                        node: *id,
                        hint: " (for the FE surface, written whole)",
                    })
            })
            .collect::<Result<_, _>>()?;
        surface
            .modes
            .push((mode.number, mode.frequency_hz, displacement));
    }
    Ok(surface)
}

/// The shell elements of set `name` of `fe`.
fn shells_of_set<'a>(fe: &'a FeMesh, name: &str) -> Result<Vec<&'a FeElement>, ImportError> {
    let key = name.to_ascii_uppercase();
    let ids = fe
        .element_sets
        .get(&key)
        .ok_or_else(|| ImportError::UnknownSet {
            file: fe.source.clone(),
            set: key.clone(),
            known: fe
                .element_sets
                .keys()
                .cloned()
                .collect::<Vec<_>>()
                .join(", "),
        })?;
    let mut seen = HashSet::new();
    let mut elements = Vec::new();
    for &id in ids {
        if !seen.insert(id) {
            continue;
        }
        let element = fe.element(id).ok_or_else(|| ImportError::MissingElement {
            file: fe.source.clone(),
            set: key.clone(),
            element: id,
        })?;
        if !matches!(element.kind, ElementKind::Shell(_)) {
            return Err(ImportError::NotAPanel {
                set: key.clone(),
                element: Box::new(element.clone()),
            });
        }
        elements.push(element);
    }
    Ok(elements)
}

/// The corners of shell elements as panels before the cut.
fn source_panels(fe: &FeMesh, elements: &[&FeElement]) -> Vec<SourcePanel> {
    elements
        .iter()
        .map(|e| {
            let ElementKind::Shell(shape) = e.kind else {
                unreachable!("only shells are passed")
            };
            SourcePanel {
                corners: e.nodes[..shape.corner_count()]
                    .iter()
                    .map(|&n| fe.position(n).expect("references are checked on reading"))
                    .collect(),
                label: format!("element {} ({})", e.id, e.at),
            }
        })
        .collect()
}

/// The import from meshes and modes already read.
pub fn build(
    fe: &FeMesh,
    fe_modes: &FeModes,
    options: &ImportOptions,
) -> Result<(Model, Summary), ImportError> {
    build_reporting(fe, fe_modes, options, &progress::ignore)
}

/// [`build`], telling `steps` how far it is through the panel mesh file (with
/// [`ImportOptions::panels`]) and through the mapping.
pub fn build_reporting(
    fe: &FeMesh,
    fe_modes: &FeModes,
    options: &ImportOptions,
    steps: Steps<'_>,
) -> Result<(Model, Summary), ImportError> {
    if !(options.map_tolerance.is_finite() && options.map_tolerance >= 0.0) {
        return Err(ImportError::Option(format!(
            "--map-tolerance {} is not a number ≥ 0",
            options.map_tolerance
        )));
    }
    let length = options.length_unit.metres();
    let mass = options.mass_unit.kilograms();
    let z = options.free_surface_z;

    // The FE surface the modes are taken from, and the wetted surface.
    let targets_elements: Vec<&FeElement> = match &options.wetted {
        Some(set) => shells_of_set(fe, set)?,
        None => fe.shells().collect(),
    };
    let (wetted, surface_file, what) = match &options.panels {
        Some(path) => {
            let (panels, _) = read_mesh_reporting(path, steps)?;
            let shells: Vec<&FeElement> = panels.shells().collect();
            (
                surface::wetted_surface(&source_panels(&panels, &shells), z),
                path.display().to_string(),
                "all its shell elements".to_string(),
            )
        }
        None => {
            let Some(set) = &options.wetted else {
                return Err(ImportError::NoSurface);
            };
            (
                surface::wetted_surface(&source_panels(fe, &targets_elements), z),
                fe.source.clone(),
                format!("set {}", set.to_ascii_uppercase()),
            )
        }
    };
    let wetted = wetted.map_err(|source| ImportError::Surface {
        file: surface_file,
        what: what.clone(),
        source: Box::new(source),
    })?;

    // The modes to keep.
    let mut kept = Vec::new();
    let mut summary = Summary {
        fe_nodes: fe.positions.len(),
        fe_elements: fe.elements.len(),
        fe_shells: fe.shells().count(),
        fe_modes: fe_modes.modes.len(),
        other_steps: fe_modes.other_steps,
        panels: wetted.mesh.panels.len(),
        panel_nodes: wetted.mesh.nodes.len(),
        cut: wetted.cut,
        dropped: wetted.dropped,
        merged_nodes: wetted.merged_nodes,
        snapped_nodes: wetted.snapped_nodes,
        volume: wetted.volume * length.powi(3),
        ..Summary::default()
    };
    for mode in &fe_modes.modes {
        if !mode.displacement.keys().any(|&n| fe.node(n).is_some()) {
            return Err(ImportError::ForeignModes {
                file: fe_modes.source.clone(),
                mode: mode.number,
                count: mode.displacement.len(),
                mesh: fe.source.clone(),
            });
        }
        let in_range = options
            .modes
            .is_none_or(|r| (r.first..=r.last).contains(&mode.number));
        if !in_range {
            summary
                .skipped
                .push((mode.number, mode.frequency_hz, "outside --modes"));
        } else if mode.frequency_hz < options.min_frequency_hz && !options.keep_rigid {
            summary
                .skipped
                .push((mode.number, mode.frequency_hz, "below --min-frequency-hz"));
        } else {
            kept.push(mode);
            summary.kept.push((mode.number, mode.frequency_hz));
        }
    }
    if kept.is_empty() {
        return Err(ImportError::NoModes {
            file: fe_modes.source.clone(),
            why: format!(
                "{} modes in the file, {} skipped",
                fe_modes.modes.len(),
                summary.skipped.len()
            ),
        });
    }

    // The mapping: every panel node onto the FE surface.
    let targets: Vec<Target> = targets_elements
        .iter()
        .map(|e| {
            let ElementKind::Shell(shape) = e.kind else {
                unreachable!("targets are shells")
            };
            let nodes = e
                .nodes
                .iter()
                .map(|&n| fe.position(n).expect("references are checked on reading"))
                .collect();
            Target::new(shape, nodes)
        })
        .collect();
    if targets.is_empty() {
        return Err(ImportError::Option(format!(
            "{}: the FE mesh has no shell elements to take the modes from",
            fe.source
        )));
    }
    let fe_surface = FeSurface::new(targets, options.map_tolerance);
    let mut shapes = vec![Vec::with_capacity(wetted.mesh.nodes.len()); kept.len()];
    let mut total_distance = 0.0;
    let total = wetted.mesh.nodes.len();
    progress::map_step(steps, 0, total);
    for (node, &p) in wetted.mesh.nodes.iter().enumerate() {
        let projection =
            fe_surface
                .project(p)
                .map_err(|(nearest, tolerance)| ImportError::TooFar {
                    node,
                    position: p.map(|x| x * length),
                    distance: nearest.distance * length,
                    element: targets_elements[nearest.element].id,
                    tolerance: tolerance * length,
                    fraction: options.map_tolerance,
                })?;
        summary.max_distance = summary.max_distance.max(projection.distance * length);
        total_distance += projection.distance * length;
        let element = targets_elements[projection.element];
        let shape = fe_surface.targets[projection.element].shape;
        let (n, count) = super::mapping::shape_functions(shape, projection.xi);
        for (mode, shape_out) in kept.iter().zip(shapes.iter_mut()) {
            let mut u = [0.0; 3];
            for (&ni, &id) in n[..count].iter().zip(&element.nodes) {
                let ui = mode
                    .displacement
                    .get(&id)
                    .ok_or(ImportError::MissingDisplacement {
                        file: fe_modes.source.clone(),
                        mode: mode.number,
                        node: id,
                        hint: if fe_modes.source.to_ascii_lowercase().ends_with(".frd") {
                            " (for shells, ccx writes results on the shell nodes only with \
                         *NODE FILE, OUTPUT=2D)"
                        } else {
                            ""
                        },
                    })?;
                for (uk, uik) in u.iter_mut().zip(ui) {
                    *uk += ni * uik;
                }
            }
            shape_out.push(u.map(|x| x * length));
        }
        progress::map_step(steps, node + 1, total);
    }
    summary.mean_distance = total_distance / wetted.mesh.nodes.len() as f64;

    let modes: Vec<DryMode> = kept
        .iter()
        .zip(shapes)
        .map(|(mode, shape)| DryMode {
            name: format!("FE mode {} ({:.3} Hz)", mode.number, mode.frequency_hz),
            frequency_hz: mode.frequency_hz,
            generalized_mass: mode.generalized_mass * mass * length * length,
            shape,
        })
        .collect();

    // Named points.
    let mut points = Vec::new();
    for point in &options.points {
        points.push(named_point(point, fe, fe_modes, &kept, length)?);
    }

    let mesh = Mesh {
        nodes: wetted
            .mesh
            .nodes
            .iter()
            .map(|p| p.map(|x| x * length))
            .collect(),
        panels: wetted.mesh.panels.clone(),
    };
    let name = Path::new(&fe.source)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("imported")
        .to_string();
    let first = kept.first().map_or(0, |m| m.number);
    let last = kept.last().map_or(0, |m| m.number);
    let description = format!(
        "Imported from the FE model {} with the modes of {}: FE modes {first}-{last} ({} kept); \
         wetted surface {what} below z = {z} {lu}; FE units {lu} and {mu} converted to m and kg \
         (lengths x {length}, generalized masses x {gm})",
        fe.source,
        fe_modes.source,
        kept.len(),
        lu = options.length_unit.name(),
        mu = options.mass_unit.name(),
        gm = mass * length * length,
    );
    let model = Model::new(
        &format!("import of {}", fe.source),
        name,
        description,
        Fluid {
            density: options.density,
            free_surface_z: Some(z * length),
        },
        mesh,
        modes,
    )?
    .with_points(&format!("import of {}", fe.source), points)?;
    Ok((model, summary))
}

/// The model's point of `point` from the FE model `fe` and the kept modes `kept` of
/// `fe_modes` (`length`: m per FE length unit): the node's translations, and its rotations from
/// the spider of its patch if `point` has a radius, else from the results where they have them.
fn named_point(
    point: &NamedPoint,
    fe: &FeMesh,
    fe_modes: &FeModes,
    kept: &[&FeMode],
    length: f64,
) -> Result<Point, ImportError> {
    let NamedPoint { name, node, radius } = point;
    let position = fe
        .position(*node)
        .ok_or_else(|| ImportError::UnknownPointNode {
            name: name.clone(),
            node: *node,
            file: fe.source.clone(),
        })?;
    let displacement = |mode: &FeMode, id: u64| mode.displacement.get(&id).copied();
    let mut shape = Vec::new();
    for mode in kept {
        let u = displacement(mode, *node).ok_or_else(|| ImportError::PointWithoutDisplacement {
            name: name.clone(),
            node: *node,
            file: fe_modes.source.clone(),
            mode: mode.number,
        })?;
        shape.push(u.map(|x| x * length));
    }
    let rotation = match radius {
        Some(radius) => {
            let nodes = spider::patch_nodes(fe, *node, *radius);
            let positions: Vec<[f64; 3]> = nodes
                .iter()
                .map(|&id| fe.position(id).expect("patch nodes are the mesh's"))
                .collect();
            let patch = Spider::new(
                &format!(
                    "--point {name}={node},radius={radius}: the patch of {} shell node(s) within \
                     {radius} of node {node}",
                    nodes.len()
                ),
                &positions,
            )?;
            // θ = J⁻¹ Σ r × u is a ratio of lengths: the FE unit needs no conversion.
            let mut rotations = Vec::new();
            for mode in kept {
                let u: Vec<[f64; 3]> = nodes
                    .iter()
                    .map(|&id| {
                        displacement(mode, id).ok_or_else(|| {
                            ImportError::PatchWithoutDisplacement {
                                name: name.clone(),
                                point: *node,
                                radius: *radius,
                                node: id,
                                file: fe_modes.source.clone(),
                                mode: mode.number,
                            }
                        })
                    })
                    .collect::<Result<_, _>>()?;
                rotations.push(patch.rotation(&u)?);
            }
            Some(rotations)
        }
        None => kept
            .iter()
            .map(|mode| mode.rotation.as_ref().and_then(|r| r.get(node)).copied())
            .collect(),
    };
    Ok(Point {
        name: name.clone(),
        position: position.map(|x| x * length),
        shape,
        rotation,
    })
}
