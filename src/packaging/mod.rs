//! Packaging of a model as an FMI 2.0 co-simulation FMU: modelDescription.xml and the archive.
//!
//! The archive holds `modelDescription.xml` (generated from the model), the generic shared
//! library as `binaries/linux64/<modelIdentifier>.so` (and, when it was built, the same library
//! for Windows as `binaries/win64/<modelIdentifier>.dll`), `resources/model.json`: exactly the
//! bytes the user gave, and `resources/bem_options.json`: the BEM options the FMU computes its
//! added mass with ([`crate::fmi::bem_options`]). The guid is the digest of both
//! ([`crate::fmi::resources::guid`]). Entries are deflated, with a fixed timestamp, so that the
//! same inputs give the same archive.

/// `wetmodes fmu --bake`: the baked added mass added to a written FMU.
pub mod bake;
pub mod osp;

use std::io::Write;
use std::path::{Path, PathBuf};

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use thiserror::Error;
use zip::CompressionMethod;
use zip::write::SimpleFileOptions;

use crate::fmi::MAX_OUTPUT_DERIVATIVE_ORDER;
use crate::fmi::bem_options::{BemOptions, BemOptionsError, OPTIONS_FILE};
use crate::fmi::log::LOG_CATEGORIES;
use crate::fmi::resources::{MODEL_FILE, guid};
use crate::fmi::variables::{Causality, Layout, POINT_UNIT_RADIANS, POINT_UNITS, UNITS, Variable};
use crate::model::{Model, ModelError};

/// FMI 3.0: modelDescription.xml and the archive.
pub mod fmi3;

/// Why an FMU could not be written; each variant names the file or item.
#[derive(Debug, Error)]
pub enum PackagingError {
    #[error(
        "model identifier \"{0}\" is not a C identifier (letters, digits, _; not starting with \
         a digit)"
    )]
    ModelIdentifier(String),
    #[error("cannot locate the running executable: {0}")]
    Executable(std::io::Error),
    #[error("{} has no parent folder", .0.display())]
    NoParent(PathBuf),
    #[error("{}: cannot read the file: {error}", .path.display())]
    ReadModel {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{}: not UTF-8 text", .0.display())]
    NotUtf8(PathBuf),
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    BemOptions(#[from] BemOptionsError),
    #[error(
        "{}: cannot read the FMU's shared library ({error}); build it with `cargo build \
         --release --lib` or point at it with --library",
        .path.display()
    )]
    ReadLibrary {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error(
        "{}: cannot read the FMU's win64 DLL ({error}); build it with build/fmu-library.sh or \
         point at it with --windows-library",
        .path.display()
    )]
    ReadWindowsLibrary {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{}: cannot build the archive: {error}", .path.display())]
    Archive {
        path: PathBuf,
        error: zip::result::ZipError,
    },
    #[error("{}: cannot write: {error}", .path.display())]
    Write {
        path: PathBuf,
        error: std::io::Error,
    },
}

/// The name of the shared library the build produces.
pub const LIBRARY_FILE: &str = "libwetmodes.so";

/// The name of the win64 DLL the cross build of build/fmu-library.sh produces.
pub const WINDOWS_LIBRARY_FILE: &str = "wetmodes.dll";

/// Checks that `id` can be a modelIdentifier: a C identifier (it names the library file and,
/// in other FMI uses, function prefixes).
pub fn check_model_identifier(id: &str) -> Result<(), PackagingError> {
    let mut chars = id.chars();
    let valid = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if valid {
        Ok(())
    } else {
        Err(PackagingError::ModelIdentifier(id.to_string()))
    }
}

/// A modelIdentifier made from a file name: every character that cannot be in a C identifier
/// becomes `_`, and a leading digit (or an empty name) gets a `_` in front: `my-ship` gives
/// `my_ship`, `2nd hull` gives `_2nd_hull`.
pub fn model_identifier_from(name: &str) -> String {
    let mut id: String = name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    if !id.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        id.insert(0, '_');
    }
    id
}

/// The generated modelDescription.xml of `model`, read from the file bytes `model_bytes`, in an
/// FMU that computes A with the BEM `options`.
pub fn model_description(
    model: &Model,
    model_bytes: &[u8],
    options: &BemOptions,
    model_identifier: &str,
) -> String {
    let layout = Layout::with_points(model.mode_count(), &model.points);
    let mode_names: Vec<String> = model.modes.iter().map(|m| m.name.clone()).collect();
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let io = "writing XML into memory cannot fail";
    let guid = guid(model_bytes, options.to_json().as_bytes(), None);
    let description = format!(
        "{}: wet hull modes, (a + A) p̈ + d ṗ + c p = f in {} dry principal coordinates \
         (generated by wetmodes {})",
        model.description,
        model.mode_count(),
        env!("CARGO_PKG_VERSION")
    );
    let tool = format!("wetmodes {}", env!("CARGO_PKG_VERSION"));
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .expect(io);
    let root = BytesStart::new("fmiModelDescription").with_attributes([
        ("fmiVersion", "2.0"),
        ("modelName", model.name.as_str()),
        ("guid", guid.as_str()),
        ("description", description.as_str()),
        ("generationTool", tool.as_str()),
        ("variableNamingConvention", "structured"),
        ("numberOfEventIndicators", "0"),
    ]);
    w.write_event(Event::Start(root)).expect(io);
    let max_order = MAX_OUTPUT_DERIVATIVE_ORDER.to_string();
    w.write_event(Event::Empty(
        BytesStart::new("CoSimulation").with_attributes([
            ("modelIdentifier", model_identifier),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "true"),
            ("maxOutputDerivativeOrder", max_order.as_str()),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "false"),
        ]),
    ))
    .expect(io);

    // The modal units always (as before points existed), the point units where they are used.
    let used: std::collections::HashSet<&str> = layout.variables().map(|v| v.unit()).collect();
    let units = UNITS.iter().map(|&(name, e)| (name, e, 0)).chain(
        POINT_UNITS
            .iter()
            .zip(POINT_UNIT_RADIANS)
            .filter(|((name, _), _)| used.contains(name))
            .map(|(&(name, e), rad)| (name, e, rad)),
    );
    write_unit_definitions(&mut w, units);

    w.write_event(Event::Start(BytesStart::new("LogCategories")))
        .expect(io);
    for (name, text) in LOG_CATEGORIES {
        w.write_event(Event::Empty(
            BytesStart::new("Category").with_attributes([("name", name), ("description", text)]),
        ))
        .expect(io);
    }
    w.write_event(Event::End(BytesEnd::new("LogCategories")))
        .expect(io);

    w.write_event(Event::Empty(
        BytesStart::new("DefaultExperiment").with_attributes([
            ("startTime", "0"),
            ("stopTime", "20"),
            ("stepSize", "0.01"),
        ]),
    ))
    .expect(io);

    w.write_event(Event::Start(BytesStart::new("ModelVariables")))
        .expect(io);
    for variable in layout.variables() {
        let name = layout.name(variable);
        let vr = layout.value_reference(variable).to_string();
        let text = variable.description(&mode_names);
        let causality = variable.causality();
        w.write_event(Event::Start(
            BytesStart::new("ScalarVariable").with_attributes([
                ("name", name.as_str()),
                ("valueReference", vr.as_str()),
                ("description", text.as_str()),
                ("causality", causality.as_str()),
                ("variability", variable.variability()),
            ]),
        ))
        .expect(io);
        let start = match variable {
            Variable::Rho => Some(model.fluid.density),
            Variable::Force(_)
            | Variable::Zeta(_)
            | Variable::PStart(_)
            | Variable::PdotStart(_) => Some(0.0),
            Variable::Point { .. } if variable.causality() == Causality::Input => Some(0.0),
            _ => None,
        };
        let start = start.map(|s| s.to_string());
        let mut real = BytesStart::new("Real").with_attributes([("unit", variable.unit())]);
        if let Some(s) = &start {
            real.push_attribute(("start", s.as_str()));
        }
        w.write_event(Event::Empty(real)).expect(io);
        w.write_event(Event::End(BytesEnd::new("ScalarVariable")))
            .expect(io);
    }
    w.write_event(Event::End(BytesEnd::new("ModelVariables")))
        .expect(io);

    // ModelStructure: indices are 1-based positions, i.e. value reference + 1.
    let index = |v: Variable| (layout.value_reference(v) + 1).to_string();
    // The inputs: f and the point forces and moments.
    let forces: Vec<String> = layout
        .variables()
        .filter(|v| v.causality() == Causality::Input)
        .map(index)
        .collect();
    let forces = forces.join(" ");
    w.write_event(Event::Start(BytesStart::new("ModelStructure")))
        .expect(io);
    w.write_event(Event::Start(BytesStart::new("Outputs")))
        .expect(io);
    let outputs: Vec<Variable> = layout
        .variables()
        .filter(|v| v.causality() == Causality::Output)
        .collect();
    for &v in &outputs {
        // p and ṗ are states (no direct feedthrough), and so are the point displacements,
        // velocities, rotations and angular velocities; p̈ and the point accelerations depend on
        // every input.
        let accelerates = matches!(
            v,
            Variable::Pddot(_)
                | Variable::Point {
                    quantity: crate::fmi::variables::Quantity::Acceleration,
                    ..
                }
        );
        let dependencies = if accelerates { forces.as_str() } else { "" };
        let i = index(v);
        w.write_event(Event::Empty(BytesStart::new("Unknown").with_attributes([
            ("index", i.as_str()),
            ("dependencies", dependencies),
        ])))
        .expect(io);
    }
    w.write_event(Event::End(BytesEnd::new("Outputs")))
        .expect(io);
    w.write_event(Event::Start(BytesStart::new("InitialUnknowns")))
        .expect(io);
    for v in layout.variables().filter(|v| {
        matches!(
            v.causality(),
            Causality::Output | Causality::CalculatedParameter
        )
    }) {
        let i = index(v);
        w.write_event(Event::Empty(
            BytesStart::new("Unknown").with_attributes([("index", i.as_str())]),
        ))
        .expect(io);
    }
    w.write_event(Event::End(BytesEnd::new("InitialUnknowns")))
        .expect(io);
    w.write_event(Event::End(BytesEnd::new("ModelStructure")))
        .expect(io);
    w.write_event(Event::End(BytesEnd::new("fmiModelDescription")))
        .expect(io);
    let mut xml = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    xml.push('\n');
    xml
}

/// Writes `<UnitDefinitions>`: one `<Unit>` per (name, exponents of kg, m and s, exponent of
/// rad), with a `<BaseUnit>` of the non-zero exponents. The element is the same in the FMI 2.0
/// and FMI 3.0 modelDescription.xml and in the OSP-IS description.
pub(crate) fn write_unit_definitions<'a>(
    w: &mut Writer<Vec<u8>>,
    units: impl IntoIterator<Item = (&'a str, [i32; 3], i32)>,
) {
    let io = "writing XML into memory cannot fail";
    w.write_event(Event::Start(BytesStart::new("UnitDefinitions")))
        .expect(io);
    for (name, [kg, m, s], rad) in units {
        w.write_event(Event::Start(
            BytesStart::new("Unit").with_attributes([("name", name)]),
        ))
        .expect(io);
        let exponents: Vec<(&str, String)> = [("kg", kg), ("m", m), ("s", s), ("rad", rad)]
            .into_iter()
            .filter(|(_, e)| *e != 0)
            .map(|(k, e)| (k, e.to_string()))
            .collect();
        w.write_event(Event::Empty(
            BytesStart::new("BaseUnit")
                .with_attributes(exponents.iter().map(|(k, e)| (*k, e.as_str()))),
        ))
        .expect(io);
        w.write_event(Event::End(BytesEnd::new("Unit"))).expect(io);
    }
    w.write_event(Event::End(BytesEnd::new("UnitDefinitions")))
        .expect(io);
}

/// The FMU library `wetmodes fmu` takes by default: the distribution build of
/// build/fmu-library.sh (`fmu/libwetmodes.so` beside the executable: linked against an old glibc
/// baseline, stripped) unless the plain cargo build beside the executable is newer, which is then
/// taken (a stale distribution build must not go into an FMU unnoticed); the second value says
/// why the one returned was chosen.
pub fn default_library() -> Result<(PathBuf, String), PackagingError> {
    let exe = std::env::current_exe().map_err(PackagingError::Executable)?;
    let dir = exe
        .parent()
        .ok_or_else(|| PackagingError::NoParent(exe.clone()))?;
    let plain = dir.join(LIBRARY_FILE);
    let distribution = dir.join("fmu").join(LIBRARY_FILE);
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    Ok(match (modified(&distribution), modified(&plain)) {
        (Some(d), Some(p)) if p > d => (
            plain,
            format!(
                "the plain build, newer than {} (run build/fmu-library.sh for the \
                 distribution build)",
                distribution.display()
            ),
        ),
        (Some(_), _) => (distribution, "the distribution build".to_string()),
        (None, _) => (
            plain,
            "the plain build (build/fmu-library.sh makes the distribution build, which loads \
             on older Linux)"
                .to_string(),
        ),
    })
}

/// The win64 DLL `wetmodes fmu` adds by default: `fmu/wetmodes.dll` beside the executable (the
/// cross build of build/fmu-library.sh) when it is there and not older than `linux_library`, the
/// Linux library going into the same FMU; otherwise none. The second value says why: a DLL older
/// than the Linux library may be built from other sources, and an FMU whose two binaries behave
/// differently must not be written unnoticed.
pub fn default_windows_library(
    linux_library: &Path,
) -> Result<(Option<PathBuf>, String), PackagingError> {
    let exe = std::env::current_exe().map_err(PackagingError::Executable)?;
    let dir = exe
        .parent()
        .ok_or_else(|| PackagingError::NoParent(exe.clone()))?;
    let dll = dir.join("fmu").join(WINDOWS_LIBRARY_FILE);
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    Ok(match (modified(&dll), modified(linux_library)) {
        (None, _) => (
            None,
            format!(
                "no {} (build/fmu-library.sh builds it where the Windows target and mingw-w64 \
                 are installed): the FMU has no win64 binary",
                dll.display()
            ),
        ),
        (Some(d), Some(l)) if d < l => (
            None,
            format!(
                "{} is older than {}: left out (run build/fmu-library.sh to build both again)",
                dll.display(),
                linux_library.display()
            ),
        ),
        (Some(_), _) => (Some(dll), "the cross build for win64".to_string()),
    })
}

/// The FMI version of an archive: which modelDescription.xml it holds and which platform
/// folders its binaries go in. The shared library is the same for both (it exports the fmi2 and
/// the fmi3 functions).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0: [`model_description`], `binaries/linux64` and `binaries/win64`.
    Fmi2,
    /// FMI 3.0: [`fmi3::model_description`], `binaries/x86_64-linux` and
    /// `binaries/x86_64-windows` (FMI 3.0 §2.5.1.1).
    Fmi3,
}

impl FmiVersion {
    /// The version of `wetmodes fmu --fmi-version N`.
    pub fn from_number(n: u8) -> Option<FmiVersion> {
        match n {
            2 => Some(FmiVersion::Fmi2),
            3 => Some(FmiVersion::Fmi3),
            _ => None,
        }
    }

    fn description(self) -> fn(&Model, &[u8], &BemOptions, &str) -> String {
        match self {
            FmiVersion::Fmi2 => model_description,
            FmiVersion::Fmi3 => fmi3::model_description,
        }
    }

    /// The binaries' folders: Linux, win64.
    fn platforms(self) -> [&'static str; 2] {
        match self {
            FmiVersion::Fmi2 => ["linux64", "win64"],
            FmiVersion::Fmi3 => [fmi3::PLATFORM, fmi3::WINDOWS_PLATFORM],
        }
    }
}

/// Writes the FMU archive `output` of `version` for the model file `model_path` (its bytes are
/// bundled unchanged), with the shared library `library`, computing A with the BEM's default
/// options ([`BemOptions::default`]).
pub fn write_fmu(
    version: FmiVersion,
    model_path: &Path,
    output: &Path,
    model_identifier: &str,
    library: &Path,
) -> Result<(), PackagingError> {
    write_fmu_for_platforms(
        version,
        model_path,
        output,
        model_identifier,
        library,
        None,
        &BemOptions::default(),
    )
}

/// [`write_fmu`] with the win64 DLL `windows_library` too, when given, in the version's win64
/// folder (`binaries/win64/<modelIdentifier>.dll`, FMI 3.0
/// `binaries/x86_64-windows/<modelIdentifier>.dll`), computing A with the BEM `options`.
pub fn write_fmu_for_platforms(
    version: FmiVersion,
    model_path: &Path,
    output: &Path,
    model_identifier: &str,
    library: &Path,
    windows_library: Option<&Path>,
    options: &BemOptions,
) -> Result<(), PackagingError> {
    write_archive(
        model_path,
        output,
        model_identifier,
        version.description(),
        version.platforms(),
        (library, windows_library),
        options,
    )
}

/// Writes the FMU archive `output` of either FMI version: the description `describe` makes of
/// the model file `model_path` (read and validated here; its bytes are bundled unchanged as
/// `resources/model.json`), the Linux `library` as `binaries/<folders[0]>/ID.so`, the win64
/// DLL `windows_library`, if given, as `binaries/<folders[1]>/ID.dll`, and the BEM `options` as
/// `resources/bem_options.json`.
fn write_archive(
    model_path: &Path,
    output: &Path,
    model_identifier: &str,
    describe: fn(&Model, &[u8], &BemOptions, &str) -> String,
    [linux, windows]: [&str; 2],
    (library, windows_library): (&Path, Option<&Path>),
    options: &BemOptions,
) -> Result<(), PackagingError> {
    check_model_identifier(model_identifier)?;
    let mut libraries = vec![(format!("binaries/{linux}/{model_identifier}.so"), library)];
    if let Some(dll) = windows_library {
        libraries.push((format!("binaries/{windows}/{model_identifier}.dll"), dll));
    }
    let model_bytes = std::fs::read(model_path).map_err(|error| PackagingError::ReadModel {
        path: model_path.to_path_buf(),
        error,
    })?;
    let text = std::str::from_utf8(&model_bytes)
        .map_err(|_| PackagingError::NotUtf8(model_path.to_path_buf()))?;
    let model = Model::from_json(text, &model_path.display().to_string())?;
    let library_bytes = libraries
        .iter()
        .enumerate()
        .map(|(k, (_, path))| {
            std::fs::read(path).map_err(|error| {
                let path = path.to_path_buf();
                if k == 0 {
                    PackagingError::ReadLibrary { path, error }
                } else {
                    PackagingError::ReadWindowsLibrary { path, error }
                }
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let options_bytes = options.checked_json()?.into_bytes();
    let xml = describe(&model, &model_bytes, options, model_identifier);
    let resource_entry = format!("resources/{MODEL_FILE}");
    let options_entry = format!("resources/{OPTIONS_FILE}");
    let mut entries: Vec<(&str, &[u8])> = vec![("modelDescription.xml", xml.as_bytes())];
    for ((entry, _), bytes) in libraries.iter().zip(&library_bytes) {
        entries.push((entry, bytes));
    }
    entries.push((&resource_entry, &model_bytes));
    entries.push((&options_entry, &options_bytes));
    let archive = build_archive(&entries).map_err(|error| PackagingError::Archive {
        path: output.to_path_buf(),
        error,
    })?;
    std::fs::write(output, archive).map_err(|error| PackagingError::Write {
        path: output.to_path_buf(),
        error,
    })
}

/// A zip of the given (name, bytes) entries, deflated, with the fixed 1980-01-01 timestamp.
fn build_archive(entries: &[(&str, &[u8])]) -> zip::result::ZipResult<Vec<u8>> {
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        zip.start_file(*name, options)?;
        zip.write_all(bytes)?;
    }
    Ok(zip.finish()?.into_inner())
}
