//! The 171 m container ship of the reference paper (Tables 1–4): hull, loading conditions, dry
//! modes, generated as a [`Model`] for either loading condition.
//!
//! - [`hull`]: the parametric hull form (x forward from the AP, y to port, ζ up from the keel).
//! - [`hydrostatics`]: displacement by sections, the draught that floats a weight, mesh volume.
//! - [`mesh`]: the wetted-surface panel mesh below a waterline (z = 0 at the free surface).
//! - [`loading`]: the loading conditions of Table 2 as mass items along the hull.
//! - [`beam`]: the free–free Timoshenko hull-girder beam and its dry modes.
//! - [`dry_modes`]: the beam modes as displacements of the mesh nodes.
//! - [`paper`]: the paper's Tables 3 and 4 and the comparison with them.
//! - [`rigid_body`]: the mass properties from the beam's mass, for the rigid-body modes.
//! - [`points`]: the named points of the FMU's ports (engine, stern tube, bridge, bow, midship).
//! - [`shell`]: the 3-D shell FE model of the structure as a CalculiX deck.
//! - [`shell_modes`]: the shell model's CalculiX modes as a model (characters, mapping).
//! - [`shell_data`]: the bundled CalculiX modes of the shell model (format, reader, extraction).
//! - [`shell_points`]: the shell model's named points' rotations from patches of nodes (spider).
//!
//! The bundled ship ([`Structure::Shell`], [`generate_structure`]) takes its dry modes from the
//! shell FE model (the bundled CalculiX results mapped at run time onto the generator's deck);
//! [`Structure::Beam`] is the lighter Timoshenko-beam variant ([`generate`]).
//!
//! The full-load condition floats at the design draught of 10 m (where the hull's displacement
//! equals its weight, 31 593 t); the ballast condition (20 783.5 t) floats at the even-keel
//! draught found from the hydrostatics ([`draught`]). Generation is deterministic.

pub mod beam;
pub mod dry_modes;
pub mod hull;
pub mod hydrostatics;
pub mod loading;
pub mod mesh;
pub mod paper;
pub mod points;
pub mod rigid_body;
pub mod shell;
pub mod shell_data;
pub mod shell_modes;
pub mod shell_points;

pub use loading::Condition;

use thiserror::Error;

use crate::model::{Fluid, Model, ModelError};

/// How fine the wetted-surface mesh is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MeshDensity {
    /// About 1 000–1 700 panels: for tests.
    Coarse,
    /// About 2 600–4 000 panels.
    Medium,
    /// About the paper's 10 772 (full load) and 6 739 (ballast) panels.
    Paper,
}

impl MeshDensity {
    /// All densities, coarsest first.
    pub const ALL: [MeshDensity; 3] =
        [MeshDensity::Coarse, MeshDensity::Medium, MeshDensity::Paper];

    /// The name used on the command line: "coarse", "medium" or "paper".
    pub fn name(self) -> &'static str {
        match self {
            MeshDensity::Coarse => "coarse",
            MeshDensity::Medium => "medium",
            MeshDensity::Paper => "paper",
        }
    }

    /// Panels along the length and around each half-girth for a condition: the same stations
    /// for both, the girth count scaled with the wetted girth (about 2:3 ballast to full load).
    pub fn resolution(self, condition: Condition) -> mesh::Resolution {
        let (stations, full, ballast) = match self {
            MeshDensity::Coarse => (64, 13, 8),
            MeshDensity::Medium => (100, 20, 13),
            MeshDensity::Paper => (160, 34, 21),
        };
        let girth = match condition {
            Condition::FullLoad => full,
            Condition::Ballast => ballast,
        };
        mesh::Resolution { stations, girth }
    }
}

/// The number of beam elements over Lbp (2.85 m each); see the convergence notes in the tests.
pub const BEAM_ELEMENTS: usize = 60;

/// Why the container ship could not be generated (or compared with the paper).
#[derive(Debug, Error)]
pub enum GenerateError {
    #[error("container ship: the hull does not float the {condition} condition's {tonnes} t")]
    DoesNotFloat {
        condition: &'static str,
        tonnes: f64,
    },
    #[error("container ship: the beam mass matrix is not positive definite")]
    BeamMass,
    #[error(
        "container ship: expected 2 vertical and 3 lateral rigid-body modes, found {vertical} \
         and {lateral}"
    )]
    RigidModes { vertical: usize, lateral: usize },
    #[error("container ship: the beam has only {found} flexible modes")]
    TooFewModes { found: usize },
    #[error("container ship: {0}")]
    Model(ModelError),
    /// The shell model's masses could not be placed.
    #[error("container ship shell model: {0}")]
    ShellMass(String),
    /// The bundled shell FE data is unreadable or does not fit the generator.
    #[error("container ship shell model: {0}")]
    ShellData(shell_data::ShellDataError),
    /// A named point's patch cannot give its rotation.
    #[error("container ship shell model: {0}")]
    PointRotation(crate::import::spider::SpiderError),
    /// The shell deck could not be read back (a generator defect).
    #[error("container ship shell model: the generated deck: {0}")]
    Deck(crate::import::ReadError),
    /// A mode of the paper's tables without a counterpart in the model.
    #[error("the model has no mode {order} of the {family:?} family (for the paper's {label})")]
    NoMatchingMode {
        order: usize,
        family: beam::Family,
        label: &'static str,
    },
}

/// Where the ship's dry modes come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Structure {
    /// The 3-D shell FE model ([`shell`]) solved by CalculiX: the bundled modes.
    Shell,
    /// The Timoshenko hull-girder beam ([`beam`]): the lighter variant.
    Beam,
}

impl Structure {
    /// The name on the command line: "shell" or "beam".
    pub fn name(self) -> &'static str {
        match self {
            Structure::Shell => "shell",
            Structure::Beam => "beam",
        }
    }
}

/// The container ship with the dry modes of `structure`: floating freely (rigid-body modes and
/// hydrostatic restoring) or, with `flexible_only`, its flexible modes only.
pub fn generate_structure(
    structure: Structure,
    condition: Condition,
    density: MeshDensity,
    flexible_only: bool,
) -> Result<Model, GenerateError> {
    match (structure, flexible_only) {
        (Structure::Beam, true) => generate(condition, density),
        (Structure::Beam, false) => generate_floating(condition, density),
        (Structure::Shell, _) => generate_shell(condition, density, !flexible_only),
    }
}

/// The container ship with the shell FE model's dry modes: the generator's deck (of the
/// structural mesh the bundled data names), the bundled CalculiX modes of it ([`shell_data`],
/// checked against the deck's SHA-256), the [`dry_modes::MODE_COUNT`] lowest global flexible modes
/// mapped onto the wetted surface of `density` (a_r = 1 t·m²), the named points of the deck
/// ([`shell::POINT_NAMES`]) and, when `floating`, the six rigid-body modes of the deck's mass
/// properties with hydrostatic restoring.
pub fn generate_shell(
    condition: Condition,
    density: MeshDensity,
    floating: bool,
) -> Result<Model, GenerateError> {
    let (deck, fe, data) = bundled_shell(condition)?;
    shell_modes::mapped(
        condition,
        density,
        &deck,
        &fe,
        &data.elements,
        &data.fe_modes(),
        &data.report(dry_modes::MODE_COUNT),
        floating,
    )
}

/// The generator's deck of the bundled shell data of `condition`, read back as an FE mesh, and
/// the bundled data (checked against the deck).
pub fn bundled_shell(
    condition: Condition,
) -> Result<
    (
        shell::ShellDeck,
        crate::import::FeMesh,
        shell_data::ShellData,
    ),
    GenerateError,
> {
    let data = shell_data::ShellData::bundled(condition).map_err(GenerateError::ShellData)?;
    let deck = shell::deck(condition, data.density)?;
    data.check(&deck).map_err(GenerateError::ShellData)?;
    let name = format!(
        "container-ship-deck --condition {} --density {}",
        condition.name(),
        data.density.name()
    );
    let fe = crate::import::inp::parse_text(&deck.text, &name).map_err(GenerateError::Deck)?;
    data.check_points(&fe, &deck.points)
        .map_err(GenerateError::ShellData)?;
    Ok((deck, fe, data))
}

/// The even-keel draught of a condition in m: the design draught for full load, the draught
/// whose displacement is the condition's weight for ballast.
pub fn draught(condition: Condition) -> Result<f64, GenerateError> {
    match condition {
        Condition::FullLoad => Ok(hull::DESIGN_DRAUGHT),
        Condition::Ballast => hydrostatics::draught_for(condition.total_mass()).ok_or_else(|| {
            GenerateError::DoesNotFloat {
                condition: condition.name(),
                tonnes: condition.total_mass() / 1000.0,
            }
        }),
    }
}

/// The hull-girder beam of a condition: [`beam::HULL_GIRDER`] carrying the condition's masses.
pub fn beam(condition: Condition) -> beam::Beam {
    beam::Beam::new(beam::HULL_GIRDER, &condition.items(), BEAM_ELEMENTS)
}

/// The container ship floating freely: [`generate`] with the six rigid-body modes of its mass
/// properties appended after the flexible modes (surge, sway, heave, roll, pitch, yaw; see
/// [`crate::rigid_body`]) and the hydrostatic restoring computed from the wetted surface.
pub fn generate_floating(
    condition: Condition,
    density: MeshDensity,
) -> Result<Model, GenerateError> {
    let model = generate(condition, density)?;
    crate::rigid_body::with_rigid_body_modes(&model, "generated container ship", true)
        .map_err(GenerateError::Model)
}

/// Generates the validated model of the container ship in a loading condition: the wetted
/// surface below its waterline (free surface z = 0, sea water 1025 kg/m³), the first
/// [`dry_modes::MODE_COUNT`] flexible dry modes of the beam, scaled to a_r = 1 t·m², and the
/// mass properties of the beam's masses ([`rigid_body::mass_properties`]); no rigid-body modes
/// and no hydrostatic restoring (see [`generate_floating`]).
pub fn generate(condition: Condition, density: MeshDensity) -> Result<Model, GenerateError> {
    let draught = draught(condition)?;
    let mesh = mesh::wetted_surface(draught, density.resolution(condition));
    let beam = beam(condition);
    let modes = beam.modes(dry_modes::MODE_COUNT, dry_modes::GENERALIZED_MASS)?;
    let dry = dry_modes::dry_modes(&beam, &modes, &mesh, draught);
    let description = format!(
        "171 m container ship (Lbp 171 m, B 28 m, D 16.1 m) of Ergin & Uğurlu's hydroelastic \
         study, {} condition: {:.1} t, even keel at draught {:.3} m; {} wetted panels ({} mesh); \
         {} flexible dry modes of a Timoshenko hull-girder beam, generalized mass 1 t·m² each. \
         x forward from the aft perpendicular, y to port, z up from the waterline.",
        condition.name(),
        condition.total_mass() / 1000.0,
        draught,
        mesh.panels.len(),
        density.name(),
        dry.len()
    );
    Model::new(
        "generated container ship",
        format!("container-ship-{}", condition.name()),
        description,
        Fluid {
            density: hydrostatics::SEAWATER_DENSITY,
            free_surface_z: Some(0.0),
        },
        mesh,
        dry,
    )
    .and_then(|model| {
        model.with_rigid_body(
            "generated container ship",
            Some(rigid_body::mass_properties(&beam, draught)),
            crate::model::Hydrostatics::None,
        )
    })
    .and_then(|model| {
        model.with_points(
            "generated container ship",
            points::points(&beam, &modes, draught),
        )
    })
    .map_err(GenerateError::Model)
}
