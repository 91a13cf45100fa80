//! Mode mapping: shape functions, projection, and the convergence of the mapped field on a panel
//! mesh that is not the FE mesh.

#[path = "common/barge.rs"]
mod barge;

use wetmodes::import::mapping::{Target, shape_functions};
use wetmodes::import::{self, FeMode, FeModes, ImportOptions, Location, ShellShape, inp};

/// A smooth displacement field [m] of position [m].
fn field(x: [f64; 3]) -> [f64; 3] {
    [
        (0.3 * x[0]).sin() * (0.5 * x[1]).cos(),
        (0.2 * x[0] + 0.4 * x[2]).cos(),
        (0.25 * x[0]).sin() * (1.0 + 0.3 * x[2]),
    ]
}

/// The largest error of the field mapped from an FE box with `k` times [10, 4, 3] S4 elements
/// onto a fixed panel box of [13, 5, 7] panels (no panel node on an FE node line but by
/// chance), against the field itself.
fn mapping_error(k: usize, dir: &std::path::Path) -> f64 {
    let fe_barge = barge::Barge {
        length: 20.0,
        breadth: 4.0,
        depth: 3.0,
        z_bottom: -2.0,
        divisions: [10 * k, 4 * k, 3 * k],
        frame_every: 0,
    };
    let panel_barge = barge::Barge {
        divisions: [13, 5, 7],
        ..fe_barge
    };
    let fe_path = dir.join(format!("fe{k}.inp"));
    let panel_path = dir.join("panels.inp");
    let fe_deck = fe_barge.deck(1);
    std::fs::write(&fe_path, &fe_deck.text).unwrap();
    std::fs::write(&panel_path, panel_barge.deck(1).text).unwrap();
    let fe = inp::read(&fe_path).unwrap();
    let modes = FeModes {
        source: "analytic field".to_string(),
        modes: vec![FeMode {
            number: 1,
            frequency_hz: 1.0,
            generalized_mass: 1.0,
            displacement: fe_deck
                .nodes
                .iter()
                .map(|(&id, &x)| (id, field(x)))
                .collect(),
            rotation: None,
            at: Location {
                file: "analytic field".to_string(),
                line: 1,
            },
        }],
        other_steps: 0,
    };
    let (model, summary) = import::build(
        &fe,
        &modes,
        &ImportOptions {
            wetted: Some("HULL".to_string()),
            panels: Some(panel_path),
            free_surface_z: -0.1,
            ..ImportOptions::default()
        },
    )
    .expect("import");
    assert!(
        summary.max_distance < 1e-12,
        "flat faces: the panels lie on the FE surface"
    );
    model
        .mesh
        .nodes
        .iter()
        .zip(&model.modes[0].shape)
        .map(|(x, u)| {
            let exact = field(*x);
            (0..3).map(|c| (u[c] - exact[c]).abs()).fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_mapped_field_converges_at_second_order_on_a_different_panel_mesh() {
    let dir = std::env::temp_dir().join(format!("wetmodes-mapping-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let errors: Vec<f64> = [1, 2, 4, 8]
        .iter()
        .map(|&k| mapping_error(k, &dir))
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    let shown: Vec<String> = errors.iter().map(|e| format!("{e:.3e}")).collect();
    eprintln!("mapping errors {shown:?}, observed orders {orders:.3?}");
    // Bilinear interpolation of a smooth field: error O(h²). The observed order settles near 2
    // as h halves (the coarsest pair is pre-asymptotic); 1.8 leaves room for that and nothing
    // for a first-order scheme.
    for order in &orders[1..] {
        assert!((1.8..2.3).contains(order), "orders {orders:?}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn second_order_elements_interpolate_quadratic_fields_exactly() {
    // A parallelogram S8 and a triangle S6 (affine maps): a field quadratic in x, y lies in the
    // span of their shape functions and is reproduced to round-off anywhere on them.
    let quadratic = |x: [f64; 3]| {
        1.0 + 0.5 * x[0] - 2.0 * x[1] + 0.7 * x[0] * x[0] - 0.3 * x[0] * x[1] + 0.9 * x[1] * x[1]
    };
    let (a, b, c, d) = (
        [0.0, 0.0, 0.0],
        [2.0, 0.3, 0.0],
        [2.5, 1.8, 0.0],
        [0.5, 1.5, 0.0],
    );
    let mid = |p: [f64; 3], q: [f64; 3]| [0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), 0.0];
    let quad8 = Target::new(
        ShellShape::Quad8,
        vec![a, b, c, d, mid(a, b), mid(b, c), mid(c, d), mid(d, a)],
    );
    let tri6 = Target::new(
        ShellShape::Tri6,
        vec![a, b, d, mid(a, b), mid(b, d), mid(d, a)],
    );
    for target in [&quad8, &tri6] {
        let values: Vec<f64> = target.nodes.iter().map(|&x| quadratic(x)).collect();
        for (s, t) in [(0.1, 0.2), (0.3, 0.05), (0.25, 0.25), (0.0, 0.6)] {
            let p = target.position([s, t]);
            // A point 1 mm off the plane projects back onto it.
            let (xi, distance) = target.project([p[0], p[1], 1e-3]);
            assert!((distance - 1e-3).abs() < 1e-12, "{distance}");
            let (n, count) = shape_functions(target.shape, xi);
            let mapped: f64 = (0..count).map(|i| n[i] * values[i]).sum();
            assert!(
                (mapped - quadratic(p)).abs() < 1e-12,
                "{:?}: {mapped} vs {}",
                target.shape,
                quadratic(p)
            );
        }
        // At a node the shape functions are exactly 1 and 0.
        for (i, &x) in target.nodes.iter().enumerate() {
            let (xi, distance) = target.project(x);
            assert_eq!(distance, 0.0);
            let (n, count) = shape_functions(target.shape, xi);
            for (j, nj) in n[..count].iter().enumerate() {
                assert_eq!(*nj, if i == j { 1.0 } else { 0.0 });
            }
        }
    }
    // Partition of unity for every shape.
    for shape in [
        ShellShape::Tri3,
        ShellShape::Quad4,
        ShellShape::Tri6,
        ShellShape::Quad8,
    ] {
        let (n, count) = shape_functions(shape, [0.17, 0.29]);
        assert!((n[..count].iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }
}
