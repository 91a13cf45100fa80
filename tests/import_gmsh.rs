//! Gmsh .msh panel meshes (4.1 and 2.2 ASCII), and the closed sphere as a WAMIT .gdf: the
//! analytic sphere and floating hemisphere written by the test read back as the same surfaces
//! and give the JSON route's added mass to round-off. Physical groups select the wetted surface
//! by name or tag; every reader error names the file, the line and what is wrong.

use std::collections::HashMap;
use std::fmt::Write;
use std::path::PathBuf;

use wetmodes::bem::{self, Options, Solver};
use wetmodes::example::bodies;
use wetmodes::import::surface::{SourcePanel, wetted_surface};
use wetmodes::import::{
    self, ElementKind, FeMesh, FeMode, FeModes, ImportOptions, Location, ShellShape, gdf, gmsh,
};
use wetmodes::model::{DryMode, Fluid, Mesh, Model};

/// Round-off of a dense LU of a few hundred unknowns. The surface step keeps the panel and
/// node order, so the observed difference is 0 (printed); a reordered mesh gives ~1e-16
/// (tests/import_gdf.rs), and any changed panel gives far more than 1e-10.
const ROUND_OFF: f64 = 1e-10;

struct TempFile(PathBuf);

impl TempFile {
    fn new(name: &str, text: &str) -> TempFile {
        let path =
            std::env::temp_dir().join(format!("wetmodes-gmsh-{}-{name}", std::process::id()));
        std::fs::write(&path, text).unwrap();
        TempFile(path)
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        std::fs::remove_file(&self.0).ok();
    }
}

/// Three smooth mode shapes of position.
fn fields() -> [fn([f64; 3]) -> [f64; 3]; 3] {
    [
        |_| [0.0, 0.0, 1.0],
        |x| [x[2], 0.0, -x[0]],
        |x| [x[0] * x[2], 0.5 * x[1], x[0] * x[0]],
    ]
}

fn model(mesh: Mesh, free_surface_z: Option<f64>) -> Model {
    let modes = fields()
        .iter()
        .enumerate()
        .map(|(k, f)| DryMode {
            name: format!("mode {k}"),
            frequency_hz: 1.0,
            generalized_mass: 1.0,
            shape: mesh.nodes.iter().map(|&x| f(x)).collect(),
        })
        .collect();
    let fluid = Fluid {
        density: 1025.0,
        free_surface_z,
    };
    Model::new(
        "gmsh test",
        "body".to_string(),
        String::new(),
        fluid,
        mesh,
        modes,
    )
    .unwrap()
}

fn added_mass(model: &Model) -> nalgebra::DMatrix<f64> {
    let options = Options {
        solver: Solver::DenseLu,
        progress: None,
        steps: None,
        use_symmetry: false,
        threads: 0,
        // The meshes compared here differ in their panels (triangles, quads); the comparison is
        // of the import, on the panels as imported.
        edge_grading: None,
    };
    bem::generalized_added_mass(model, &options).unwrap().matrix
}

/// max |ΔA| / max |A|.
fn difference(a: &Model, b: &Model) -> f64 {
    let (a, b) = (added_mass(a), added_mass(b));
    (&a - &b).abs().max() / b.abs().max()
}

/// The panels of `mesh` as Gmsh element types (3 quadrangle, 2 triangle) and node tags
/// (index + 1).
fn elements(mesh: &Mesh) -> Vec<(u32, Vec<usize>)> {
    mesh.panels
        .iter()
        .map(|p| {
            if p[2] == p[3] {
                (2, p[..3].iter().map(|n| n + 1).collect())
            } else {
                (3, p.iter().map(|n| n + 1).collect())
            }
        })
        .collect()
}

fn node_line(text: &mut String, x: [f64; 3]) {
    writeln!(text, "{:?} {:?} {:?}", x[0], x[1], x[2]).unwrap();
}

/// `mesh` as Gmsh 4.1: the panels in surface entity 1 of physical group 1 "hull", with a point
/// element (no group) and a line element in curve group 2 "waterline" that are not panels.
fn msh41(mesh: &Mesh) -> String {
    let n = mesh.nodes.len();
    let panels = elements(mesh);
    let mut t = String::from("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
    t += "$PhysicalNames\n2\n1 2 \"waterline\"\n2 1 \"hull\"\n$EndPhysicalNames\n";
    t += "$Entities\n1 1 1 0\n1 0.0 0.0 0.0 0\n1 -1.0 -1.0 -1.0 1.0 1.0 1.0 1 2 0\n";
    t += "1 -1.0 -1.0 -1.0 1.0 1.0 1.0 1 1 0\n";
    t += "$EndEntities\n";
    writeln!(t, "$Nodes\n1 {n} 1 {n}\n2 1 0 {n}").unwrap();
    for i in 1..=n {
        writeln!(t, "{i}").unwrap();
    }
    for &x in &mesh.nodes {
        node_line(&mut t, x);
    }
    t += "$EndNodes\n";
    let m = panels.len() + 2;
    writeln!(t, "$Elements\n3 {m} 1 {m}\n0 1 15 1\n1 1\n1 1 1 1\n2 1 2").unwrap();
    for kind in [3, 2] {
        let block: Vec<_> = panels
            .iter()
            .enumerate()
            .filter(|(_, p)| p.0 == kind)
            .collect();
        if !block.is_empty() {
            writeln!(t, "2 1 {kind} {}", block.len()).unwrap();
            for (e, (_, nodes)) in block {
                let nodes: Vec<String> = nodes.iter().map(|n| n.to_string()).collect();
                writeln!(t, "{} {}", e + 3, nodes.join(" ")).unwrap();
            }
        }
    }
    t + "$EndElements\n"
}

/// `mesh` as Gmsh 2.2, the same groups as [`msh41`].
fn msh22(mesh: &Mesh) -> String {
    let mut t = String::from("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n");
    t += "$PhysicalNames\n2\n1 2 \"waterline\"\n2 1 \"hull\"\n$EndPhysicalNames\n";
    writeln!(t, "$Nodes\n{}", mesh.nodes.len()).unwrap();
    for (i, &x) in mesh.nodes.iter().enumerate() {
        write!(t, "{} ", i + 1).unwrap();
        node_line(&mut t, x);
    }
    let panels = elements(mesh);
    writeln!(t, "$EndNodes\n$Elements\n{}", panels.len() + 2).unwrap();
    t += "1 15 2 0 1 1\n2 1 2 2 1 1 2\n";
    for (e, (kind, nodes)) in panels.iter().enumerate() {
        let nodes: Vec<String> = nodes.iter().map(|n| n.to_string()).collect();
        writeln!(t, "{} {kind} 2 1 1 {}", e + 3, nodes.join(" ")).unwrap();
    }
    t + "$EndElements\n"
}

/// The closed `mesh` as a GDF: ULEN = 1, no symmetry.
fn gdf_text(mesh: &Mesh) -> String {
    let mut t = format!("sphere\n1.0 9.80665\n0 0\n{}\n", mesh.panels.len());
    for panel in &mesh.panels {
        for &n in panel {
            let x = mesh.nodes[n];
            write!(t, "{:?} {:?} {:?}  ", x[0], x[1], x[2]).unwrap();
        }
        t.push('\n');
    }
    t
}

/// The shells of a read mesh as panels, and the surface below `z` (the import's own path).
fn surface_below(read: &FeMesh, z: f64) -> Mesh {
    let panels: Vec<SourcePanel> = read
        .shells()
        .map(|e| SourcePanel {
            corners: e.nodes.iter().map(|&n| read.position(n).unwrap()).collect(),
            label: format!("panel {}", e.id),
        })
        .collect();
    wetted_surface(&panels, z).unwrap().mesh
}

#[test]
fn the_sphere_in_gmsh_41_22_and_gdf_gives_the_json_routes_added_mass() {
    // The import always has a free surface, so the unbounded sphere goes through the library:
    // the reader, the import's wetted-surface step with the plane above the body (nothing cut),
    // and a Model in unbounded fluid built directly.
    let mesh = bodies::sphere(1.0, 6);
    let json = model(mesh.clone(), None);
    for (name, text) in [
        ("sphere41.msh", msh41(&mesh)),
        ("sphere22.msh", msh22(&mesh)),
        ("sphere.gdf", gdf_text(&mesh)),
    ] {
        let file = TempFile::new(name, &text);
        let read = if name.ends_with(".gdf") {
            gdf::read(&file.0).unwrap()
        } else {
            gmsh::read(&file.0).unwrap()
        };
        assert_eq!(read.shells().count(), mesh.panels.len(), "{name}");
        let surface = surface_below(&read, 2.0);
        assert_eq!(surface.panels.len(), mesh.panels.len(), "{name}");
        assert_eq!(surface.nodes.len(), mesh.nodes.len(), "{name}");
        let d = difference(&model(surface, None), &json);
        eprintln!("sphere, {name} vs JSON route: max |ΔA| / max |A| = {d:.1e}");
        assert!(d < ROUND_OFF, "{name}: {d}");
    }
}

/// Mass-normalized FE modes at the nodes of `read`: the three fields, 1 Hz.
fn fe_modes(read: &FeMesh) -> FeModes {
    let modes = fields()
        .iter()
        .enumerate()
        .map(|(k, f)| FeMode {
            number: k as u32 + 1,
            frequency_hz: 1.0,
            generalized_mass: 1.0,
            displacement: read
                .node_ids
                .iter()
                .zip(&read.positions)
                .map(|(&id, &x)| (id, f(x)))
                .collect::<HashMap<_, _>>(),
            rotation: None,
            at: Location {
                file: "modes".to_string(),
                line: k + 1,
            },
        })
        .collect();
    FeModes {
        source: "modes".to_string(),
        modes,
        other_steps: 0,
    }
}

#[test]
fn the_floating_hemisphere_by_physical_group_and_as_panels_gives_the_json_routes_added_mass() {
    let mesh = bodies::floating_hemisphere(1.0, 8);
    let json = model(mesh.clone(), Some(0.0));
    let f41 = TempFile::new("hemisphere41.msh", &msh41(&mesh));
    let f22 = TempFile::new("hemisphere22.msh", &msh22(&mesh));
    for file in [&f41, &f22] {
        let fe = gmsh::read(&file.0).unwrap();
        let hull = &fe.element_sets["HULL"];
        assert_eq!(hull.len(), mesh.panels.len());
        assert_eq!(&fe.element_sets["1"], hull, "the surface group by its tag");
        assert_eq!(fe.element_sets["WATERLINE"].len(), 1);
        assert!(
            !fe.element_sets.contains_key("2"),
            "a curve group has no tag set"
        );
        assert_eq!(fe.elements.len(), mesh.panels.len() + 2);
        assert_eq!(
            fe.elements[1].kind,
            ElementKind::Other("Gmsh element type 1".to_string())
        );
        let modes = fe_modes(&fe);
        // --wetted by name and by tag, and --panels FILE.msh onto the FE shells of group 1.
        for options in [
            ImportOptions {
                wetted: Some("hull".to_string()),
                ..ImportOptions::default()
            },
            ImportOptions {
                wetted: Some("1".to_string()),
                ..ImportOptions::default()
            },
            ImportOptions {
                wetted: Some("1".to_string()),
                panels: Some(f41.0.clone()),
                ..ImportOptions::default()
            },
        ] {
            let (imported, summary) = import::build(&fe, &modes, &options).unwrap();
            assert_eq!(summary.panels, mesh.panels.len());
            assert_eq!(summary.max_distance, 0.0, "the mapping is the identity");
            let d = difference(&imported, &json);
            eprintln!(
                "hemisphere, {} (--wetted {:?}, --panels {:?}) vs JSON route: max |ΔA| / max |A| \
                 = {d:.1e}",
                file.0.display(),
                options.wetted,
                options.panels.is_some()
            );
            assert!(d < ROUND_OFF, "{d}");
        }
        // A curve group is not a surface.
        let options = ImportOptions {
            wetted: Some("waterline".to_string()),
            ..ImportOptions::default()
        };
        let message = import::build(&fe, &modes, &options)
            .unwrap_err()
            .to_string();
        assert!(message.contains("Gmsh element type 1"), "{message}");
    }
}

#[test]
fn triangles_are_panels_in_both_versions() {
    // A tetrahedron of four triangles below z = 0: volume 1/6 exactly.
    let mesh = Mesh {
        nodes: vec![
            [0.0, 0.0, -1.0],
            [1.0, 0.0, -1.0],
            [0.0, 1.0, -1.0],
            [0.0, 0.0, -2.0],
        ],
        panels: vec![[0, 1, 2, 2], [0, 3, 1, 1], [0, 2, 3, 3], [1, 3, 2, 2]],
    };
    for (name, text) in [("tet41.msh", msh41(&mesh)), ("tet22.msh", msh22(&mesh))] {
        let file = TempFile::new(name, &text);
        let read = gmsh::read(&file.0).unwrap();
        let shapes: Vec<_> = read.shells().map(|e| e.kind.clone()).collect();
        assert_eq!(
            shapes,
            vec![ElementKind::Shell(ShellShape::Tri3); 4],
            "{name}"
        );
        let panels: Vec<SourcePanel> = read
            .shells()
            .map(|e| SourcePanel {
                corners: e.nodes.iter().map(|&n| read.position(n).unwrap()).collect(),
                label: format!("panel {}", e.id),
            })
            .collect();
        let volume = wetted_surface(&panels, 0.0).unwrap().volume;
        assert!((volume - 1.0 / 6.0).abs() < 1e-15, "{name}: {volume}");
    }
}

/// The reader's error message for `text`, with the file's name in it.
fn error(text: &str) -> String {
    let file = TempFile::new("bad.msh", text);
    let message = gmsh::read(&file.0).unwrap_err().to_string();
    assert!(message.contains("bad.msh"), "{message}");
    message
}

fn assert_contains(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "\"{part}\" not in: {message}");
    }
}

const QUAD22: &str = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n\
                      3 1 1 0\n4 0 1 0\n$EndNodes\n$Elements\n1\n1 3 2 1 1 1 2 3 4\n$EndElements\n";

#[test]
fn gmsh_errors_name_the_file_the_line_and_what_is_wrong() {
    // The reference file reads.
    let file = TempFile::new("good.msh", QUAD22);
    assert_eq!(gmsh::read(&file.0).unwrap().shells().count(), 1);
    // Truncated: in the nodes, and before an $End line.
    let m = error(&QUAD22[..QUAD22.find("3 1 1 0").unwrap()]);
    assert_contains(&m, &["ends early", "expected a node"]);
    let m = error(&QUAD22[..QUAD22.find("$EndElements").unwrap()]);
    assert_contains(&m, &["ends early", "expected $EndElements"]);
    let sphere = msh41(&bodies::sphere(1.0, 1));
    let m = error(&sphere[..=sphere[..300].rfind('\n').unwrap()]);
    assert_contains(&m, &["ends early", "expected node coordinates"]);
    // A node that is referenced but missing.
    let m = error(&QUAD22.replace("1 2 3 4\n", "1 2 3 9\n"));
    assert_contains(
        &m,
        &["line 13", "element 1 refers to node 9", "does not define"],
    );
    // Unknown version, binary file, no $MeshFormat.
    let m = error(&QUAD22.replace("2.2 0 8", "4.0 0 8"));
    assert_contains(
        &m,
        &["line 2", "version 4.0 is not supported", "4.1 or 2.2"],
    );
    let m = error(&QUAD22.replace("2.2 0 8", "4.1 1 8"));
    assert_contains(&m, &["line 2", "binary", "-bin 0"]);
    let m = error(&QUAD22.replace("$MeshFormat\n2.2 0 8\n$EndMeshFormat\n", ""));
    assert_contains(&m, &["line 1", "begins with $MeshFormat"]);
    // A quadrangle with three nodes, a section without its end, a bad node, a bad name.
    let m = error(&QUAD22.replace("1 2 3 4\n", "1 2 3\n"));
    assert_contains(
        &m,
        &["line 13", "element 1 (Quad4 shell) has 3 nodes, not 4"],
    );
    let m = error(&QUAD22.replace("$EndNodes", "$EndNode"));
    assert_contains(&m, &["line 10", "expected $EndNodes"]);
    let m = error(&QUAD22.replace("2 1 0 0", "2 1 zero 0"));
    assert_contains(&m, &["line 7", "expected a node: tag x y z"]);
    let m = error(&QUAD22.replace(
        "$Nodes",
        "$PhysicalNames\n1\n2 1 hull\n$EndPhysicalNames\n$Nodes",
    ));
    assert_contains(&m, &["line 6", "expected a physical name"]);
    let m = error(&QUAD22.replace("1 0 0 0\n2", "1 0 0 0\n1"));
    assert_contains(&m, &["line 7", "node 1 is defined a second time"]);
    let m = error(&QUAD22.replace("1 3 2 1 1 1", "1 3 2 one 1 1"));
    assert_contains(&m, &["line 13", "expected 2 integer tags"]);
    let m = error(&sphere.replace("1 0.0 0.0 0.0 0\n", "1 0.0 0.0 0\n"));
    assert_contains(&m, &["line 11", "expected an entity"]);
    let m = error("");
    assert_contains(&m, &["ends early", "no $MeshFormat"]);
}
