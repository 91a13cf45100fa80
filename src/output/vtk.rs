//! The dry and wet modes on the wetted surface as VTK XML unstructured grids (`.vtu`, ASCII),
//! one file per mode, and a `.pvd` collection that opens them all in ParaView.
//!
//! - `dry_NN.vtu`, dry mode r = NN: point data `displacement` (u_r, m per unit principal
//!   coordinate p_r) and `potential` (φ_r, m² per unit ṗ_r; 0 at nodes on the free surface);
//! - `wet_NN.vtu`, wet mode j = NN (ascending frequency): point data `displacement`, the wet
//!   mode shape ū_j = Σ_r u_r Φ_rj of eq. 19 in m per unit wet coordinate (Φ normalized so that
//!   Φᵀ(a + A)Φ = I);
//! - each file has field data `frequency_hz` (dry or wet frequency) and `mode` (NN);
//! - `modes.pvd`: the collection, timestep = mode number, part 0 the dry mode and part 1 the wet
//!   mode of that number (ParaView shows them as the blocks `dry` and `wet` of a multiblock;
//!   the time slider steps through the modes, a Warp By Vector of `displacement` deforms them).
//!
//! Panels are VTK_QUAD cells (type 9), triangles written as degenerate quads VTK_TRIANGLE
//! (type 5), node order as in the model (normal out of the body into the fluid). Numbers are
//! written with Rust's shortest round-trip representation, so a reader gets wetmodes' values
//! bit for bit.
//!
//! Written with quick-xml (already the FMU's XML writer) rather than the `vtkio` crate: vtkio's
//! last stable release (0.6, 2021) pulls its own older quick-xml and nom, and the few elements
//! of a `.vtu`/`.pvd` are a page of code here.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use nalgebra::DMatrix;
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};

use super::{OutputError, create_dir, write};
use crate::model::{Mesh, Model};
use crate::wet::{self, WetAnalysis};

/// The VTK cell type of a quadrilateral.
const VTK_QUAD: u8 = 9;
/// The VTK cell type of a triangle.
const VTK_TRIANGLE: u8 = 5;

/// A point-data array: its name, components per node (1 or 3) and values, node-major.
struct PointArray<'a> {
    name: &'a str,
    components: usize,
    values: Vec<f64>,
}

/// Writes `dry_NN.vtu` and `wet_NN.vtu` for every mode of `model` and `modes.pvd` into `dir`
/// (created if missing); returns the paths written, the collection last.
///
/// `potentials` is the BEM's nodes × modes matrix of φ_r ([`crate::bem::AddedMass`]), `wet`
/// the wet analysis of the same model.
pub fn write_modes(
    dir: &Path,
    model: &Model,
    potentials: &DMatrix<f64>,
    wet: &WetAnalysis,
) -> Result<Vec<PathBuf>, OutputError> {
    let (nodes, m) = (model.mesh.nodes.len(), model.mode_count());
    if potentials.shape() != (nodes, m) {
        return Err(OutputError::Sizes {
            what: "potentials (nodes × modes)",
            expected: nodes * m,
            found: potentials.len(),
        });
    }
    if wet.modes.shape() != (m, m) || wet.frequencies_hz.len() != m {
        return Err(OutputError::Sizes {
            what: "wet modes",
            expected: m,
            found: wet.frequencies_hz.len(),
        });
    }
    create_dir(dir)?;
    let width = m.to_string().len().max(2);
    let mut written = Vec::with_capacity(2 * m + 1);
    let mut collection = Vec::with_capacity(2 * m);
    for (r, mode) in model.modes.iter().enumerate() {
        let file = format!("dry_{:0width$}.vtu", r + 1);
        let arrays = [
            PointArray {
                name: "displacement",
                components: 3,
                values: mode.shape.iter().flatten().copied().collect(),
            },
            PointArray {
                name: "potential",
                components: 1,
                values: potentials.column(r).iter().copied().collect(),
            },
        ];
        let path = dir.join(&file);
        write(
            &path,
            &unstructured_grid(&model.mesh, &arrays, r + 1, mode.frequency_hz),
        )?;
        written.push(path);
        collection.push((r + 1, 0, "dry", file));
    }
    for (j, shape) in wet::wet_mode_shapes(&model.modes, wet).iter().enumerate() {
        let file = format!("wet_{:0width$}.vtu", j + 1);
        let arrays = [PointArray {
            name: "displacement",
            components: 3,
            values: shape.iter().flatten().copied().collect(),
        }];
        let path = dir.join(&file);
        write(
            &path,
            &unstructured_grid(&model.mesh, &arrays, j + 1, wet.frequencies_hz[j]),
        )?;
        written.push(path);
        collection.push((j + 1, 1, "wet", file));
    }
    let path = dir.join("modes.pvd");
    write(&path, &pvd(&collection))?;
    written.push(path);
    Ok(written)
}

/// The values separated by spaces, each in Rust's shortest round-trip form.
fn numbers<T: std::fmt::LowerExp>(values: impl IntoIterator<Item = T>) -> String {
    let mut text = String::new();
    for (i, v) in values.into_iter().enumerate() {
        if i > 0 {
            text.push(' ');
        }
        let _ = write!(text, "{v:e}");
    }
    text
}

/// Integers separated by spaces.
fn integers(values: impl IntoIterator<Item = usize>) -> String {
    values
        .into_iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// One `<DataArray>` element with its text.
fn data_array(w: &mut Writer<Vec<u8>>, attributes: &[(&str, &str)], text: &str) {
    let io = "writing XML to memory cannot fail";
    w.write_event(Event::Start(
        BytesStart::new("DataArray").with_attributes(attributes.iter().copied()),
    ))
    .expect(io);
    w.write_event(Event::Text(BytesText::new(text))).expect(io);
    w.write_event(Event::End(BytesEnd::new("DataArray")))
        .expect(io);
}

/// The `.vtu` document of the mesh with `arrays` as point data and the mode's number and
/// frequency as field data.
fn unstructured_grid(
    mesh: &Mesh,
    arrays: &[PointArray],
    mode: usize,
    frequency_hz: f64,
) -> Vec<u8> {
    let io = "writing XML to memory cannot fail";
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", None, None)))
        .expect(io);
    w.write_event(Event::Start(BytesStart::new("VTKFile").with_attributes([
        ("type", "UnstructuredGrid"),
        ("version", "1.0"),
        ("byte_order", "LittleEndian"),
        ("header_type", "UInt64"),
    ])))
    .expect(io);
    w.write_event(Event::Start(BytesStart::new("UnstructuredGrid")))
        .expect(io);

    w.write_event(Event::Start(BytesStart::new("FieldData")))
        .expect(io);
    data_array(
        &mut w,
        &[
            ("type", "Float64"),
            ("Name", "frequency_hz"),
            ("NumberOfTuples", "1"),
            ("format", "ascii"),
        ],
        &numbers([frequency_hz]),
    );
    data_array(
        &mut w,
        &[
            ("type", "Int64"),
            ("Name", "mode"),
            ("NumberOfTuples", "1"),
            ("format", "ascii"),
        ],
        &mode.to_string(),
    );
    w.write_event(Event::End(BytesEnd::new("FieldData")))
        .expect(io);

    let (points, cells) = (mesh.nodes.len().to_string(), mesh.panels.len().to_string());
    w.write_event(Event::Start(BytesStart::new("Piece").with_attributes([
        ("NumberOfPoints", points.as_str()),
        ("NumberOfCells", cells.as_str()),
    ])))
    .expect(io);

    w.write_event(Event::Start(BytesStart::new("PointData")))
        .expect(io);
    for array in arrays {
        let components = array.components.to_string();
        data_array(
            &mut w,
            &[
                ("type", "Float64"),
                ("Name", array.name),
                ("NumberOfComponents", components.as_str()),
                ("format", "ascii"),
            ],
            &numbers(array.values.iter().copied()),
        );
    }
    w.write_event(Event::End(BytesEnd::new("PointData")))
        .expect(io);

    w.write_event(Event::Start(BytesStart::new("Points")))
        .expect(io);
    data_array(
        &mut w,
        &[
            ("type", "Float64"),
            ("Name", "Points"),
            ("NumberOfComponents", "3"),
            ("format", "ascii"),
        ],
        &numbers(mesh.nodes.iter().flatten().copied()),
    );
    w.write_event(Event::End(BytesEnd::new("Points")))
        .expect(io);

    let mut connectivity = Vec::with_capacity(4 * mesh.panels.len());
    let mut offsets = Vec::with_capacity(mesh.panels.len());
    let mut types = Vec::with_capacity(mesh.panels.len());
    for panel in &mesh.panels {
        let corners = if Mesh::is_triangle(panel) { 3 } else { 4 };
        connectivity.extend_from_slice(&panel[..corners]);
        offsets.push(connectivity.len());
        types.push(usize::from(if corners == 3 {
            VTK_TRIANGLE
        } else {
            VTK_QUAD
        }));
    }
    w.write_event(Event::Start(BytesStart::new("Cells")))
        .expect(io);
    for (name, kind, values) in [
        ("connectivity", "Int64", &connectivity),
        ("offsets", "Int64", &offsets),
        ("types", "UInt8", &types),
    ] {
        data_array(
            &mut w,
            &[("type", kind), ("Name", name), ("format", "ascii")],
            &integers(values.iter().copied()),
        );
    }
    w.write_event(Event::End(BytesEnd::new("Cells"))).expect(io);

    w.write_event(Event::End(BytesEnd::new("Piece"))).expect(io);
    w.write_event(Event::End(BytesEnd::new("UnstructuredGrid")))
        .expect(io);
    w.write_event(Event::End(BytesEnd::new("VTKFile")))
        .expect(io);
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    bytes
}

/// The `.pvd` collection: (timestep, part, block name, file) per data set.
fn pvd(entries: &[(usize, usize, &str, String)]) -> Vec<u8> {
    let io = "writing XML to memory cannot fail";
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", None, None)))
        .expect(io);
    w.write_event(Event::Start(BytesStart::new("VTKFile").with_attributes([
        ("type", "Collection"),
        ("version", "1.0"),
        ("byte_order", "LittleEndian"),
    ])))
    .expect(io);
    w.write_event(Event::Start(BytesStart::new("Collection")))
        .expect(io);
    for (timestep, part, name, file) in entries {
        let (timestep, part) = (timestep.to_string(), part.to_string());
        w.write_event(Event::Empty(BytesStart::new("DataSet").with_attributes([
            ("timestep", timestep.as_str()),
            ("part", part.as_str()),
            ("name", *name),
            ("file", file.as_str()),
        ])))
        .expect(io);
    }
    w.write_event(Event::End(BytesEnd::new("Collection")))
        .expect(io);
    w.write_event(Event::End(BytesEnd::new("VTKFile")))
        .expect(io);
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    bytes
}
