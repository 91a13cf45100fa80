//! WAMIT .gdf panel meshes: the analytic floating hemisphere written as the half y ≥ 0 with
//! ISY = 1 and ULEN = 2 reads back as the same surface, and gives the JSON route's added mass
//! to round-off (the panels are the same, in another order).

use std::fmt::Write;

mod common;

use wetmodes::bem::{self, Options, Solver};
use wetmodes::example::bodies;
use wetmodes::import::surface::{SourcePanel, wetted_surface};
use wetmodes::import::{ElementKind, gdf};
use wetmodes::model::Mesh;

/// Three smooth mode shapes of position.
fn shapes(mesh: &Mesh) -> Vec<Vec<[f64; 3]>> {
    let fields: [fn([f64; 3]) -> [f64; 3]; 3] = [
        |_| [0.0, 0.0, 1.0],
        |x| [x[2], 0.0, -x[0]],
        |x| [x[0] * x[2], 0.5 * x[1], x[0] * x[0]],
    ];
    fields
        .iter()
        .map(|f| mesh.nodes.iter().map(|&x| f(x)).collect())
        .collect()
}

fn added_mass(mesh: Mesh) -> nalgebra::DMatrix<f64> {
    let shapes = shapes(&mesh);
    let model = common::model(mesh, Some(0.0), shapes);
    let options = Options {
        solver: Solver::DenseLu,
        progress: None,
        steps: None,
        use_symmetry: false,
        ..Options::default()
    };
    bem::generalized_added_mass(&model, &options)
        .unwrap()
        .matrix
}

#[test]
fn a_hemisphere_as_a_half_gdf_with_isy_gives_the_json_routes_added_mass() {
    let mesh = bodies::floating_hemisphere(1.0, 8);
    let half: Vec<[usize; 4]> = mesh
        .panels
        .iter()
        .copied()
        .filter(|p| p.iter().all(|&n| mesh.nodes[n][1] >= 0.0))
        .collect();
    assert_eq!(
        2 * half.len(),
        mesh.panels.len(),
        "the mesh splits at y = 0"
    );
    let mut text = format!("hemisphere, half\n2.0 9.80665\n0 1\n{}\n", half.len());
    for panel in &half {
        for &n in panel {
            let x = mesh.nodes[n].map(|v| v / 2.0);
            write!(text, "{:?} {:?} {:?}  ", x[0], x[1], x[2]).unwrap();
        }
        text.push('\n');
    }
    let path = std::env::temp_dir().join(format!("wetmodes-gdf-{}.gdf", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let read = gdf::read(&path).unwrap();
    std::fs::remove_file(&path).ok();
    assert_eq!(read.elements.len(), mesh.panels.len());
    let panels: Vec<SourcePanel> = read
        .elements
        .iter()
        .map(|e| {
            assert!(matches!(e.kind, ElementKind::Shell(_)));
            SourcePanel {
                corners: e.nodes.iter().map(|&n| read.position(n).unwrap()).collect(),
                label: format!("panel {}", e.id),
            }
        })
        .collect();
    let surface = wetted_surface(&panels, 0.0).unwrap();
    assert_eq!(surface.mesh.panels.len(), mesh.panels.len());
    assert_eq!(surface.mesh.nodes.len(), mesh.nodes.len());
    let (a, b) = (added_mass(surface.mesh), added_mass(mesh));
    let scale = b.abs().max();
    let difference = (&a - &b).abs().max() / scale;
    eprintln!("GDF (ISY = 1, ULEN = 2) vs JSON route: max |ΔA| / max |A| = {difference:.1e}");
    // Same panels, other order: round-off of a dense LU of 300 unknowns.
    assert!(difference < 1e-10, "{difference}");
}

#[test]
fn a_truncated_gdf_is_an_error() {
    let path = std::env::temp_dir().join(format!("wetmodes-gdf-cut-{}.gdf", std::process::id()));
    std::fs::write(&path, "cut\n1.0 9.81\n0 0\n2\n0 0 0 1 0 0 1 1 0 0 1 0\n").unwrap();
    let message = gdf::read(&path).unwrap_err().to_string();
    std::fs::remove_file(&path).ok();
    assert!(
        message.contains("ends early") && message.contains("NPAN = 2 needs 24"),
        "{message}"
    );
}
