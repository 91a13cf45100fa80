//! Every validation error of the model format, with its message; and the format round trip.

use wetmodes::model::{DryMode, Fluid, Mesh, Model};

/// A unit cube [0,1]³ with outward normals: 8 nodes, 6 quads.
fn cube() -> Mesh {
    Mesh {
        nodes: vec![
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 1.0],
            [1.0, 1.0, 1.0],
            [0.0, 1.0, 1.0],
        ],
        panels: vec![
            [0, 3, 2, 1], // bottom, −z
            [4, 5, 6, 7], // top, +z
            [0, 1, 5, 4], // y = 0, −y
            [3, 7, 6, 2], // y = 1, +y
            [0, 4, 7, 3], // x = 0, −x
            [1, 2, 6, 5], // x = 1, +x
        ],
    }
}

/// The cube lowered to z ∈ [−1, 0] without its top: a floating box.
fn floating_box() -> Mesh {
    let mut mesh = cube();
    for node in &mut mesh.nodes {
        node[2] -= 1.0;
    }
    mesh.panels.remove(1);
    mesh
}

fn heave(mesh: &Mesh) -> DryMode {
    DryMode {
        name: "heave".to_string(),
        frequency_hz: 0.0,
        generalized_mass: 1000.0,
        shape: vec![[0.0, 0.0, 1.0]; mesh.nodes.len()],
    }
}

fn unbounded() -> Fluid {
    Fluid {
        density: 1025.0,
        free_surface_z: None,
    }
}

fn floating() -> Fluid {
    Fluid {
        density: 1025.0,
        free_surface_z: Some(0.0),
    }
}

fn build(fluid: Fluid, mesh: Mesh, modes: Vec<DryMode>) -> Result<Model, String> {
    Model::new(
        "test.json",
        "box".to_string(),
        String::new(),
        fluid,
        mesh,
        modes,
    )
    .map_err(|e| e.to_string())
}

/// The message of a model that must be rejected.
fn rejected(fluid: Fluid, mesh: Mesh, modes: Vec<DryMode>) -> String {
    match build(fluid, mesh, modes) {
        Ok(_) => panic!("the model was accepted"),
        Err(message) => message,
    }
}

fn assert_contains(message: &str, part: &str) {
    assert!(message.contains(part), "message {message:?} lacks {part:?}");
}

#[test]
fn valid_closed_and_floating_boxes_are_accepted() {
    let mesh = cube();
    build(unbounded(), mesh.clone(), vec![heave(&mesh)]).unwrap();
    let mesh = floating_box();
    build(floating(), mesh.clone(), vec![heave(&mesh)]).unwrap();
}

#[test]
fn json_round_trip_is_exact() {
    let mesh = floating_box();
    let model = build(floating(), mesh.clone(), vec![heave(&mesh)]).unwrap();
    let text = model.to_json();
    let back = Model::from_json(&text, "roundtrip.json").unwrap();
    assert_eq!(back, model);
    assert_eq!(back.to_json(), text);
}

fn json_of(model: &Model) -> serde_json::Value {
    serde_json::from_str(&model.to_json()).unwrap()
}

fn floating_json() -> serde_json::Value {
    let mesh = floating_box();
    json_of(&build(floating(), mesh.clone(), vec![heave(&mesh)]).unwrap())
}

fn from_value(value: &serde_json::Value) -> String {
    Model::from_json(&value.to_string(), "ship.json")
        .unwrap_err()
        .to_string()
}

#[test]
fn unknown_format_and_version_are_rejected_naming_the_file() {
    let mut value = floating_json();
    value["format"] = "nastran-punch".into();
    let message = from_value(&value);
    assert_contains(&message, "ship.json: unknown format \"nastran-punch\"");

    let mut value = floating_json();
    value["version"] = 2.into();
    assert_contains(&from_value(&value), "unsupported format version 2");

    let mut value = floating_json();
    value.as_object_mut().unwrap().remove("format");
    assert_contains(&from_value(&value), "missing \"format\"");
}

#[test]
fn unknown_and_missing_fields_are_rejected() {
    let mut value = floating_json();
    value["fluid"]["viscosity"] = 1e-6.into();
    assert_contains(&from_value(&value), "unknown field `viscosity`");

    let mut value = floating_json();
    value["fluid"]
        .as_object_mut()
        .unwrap()
        .remove("free_surface_z");
    assert_contains(&from_value(&value), "missing field `free_surface_z`");
}

#[test]
fn free_surface_null_means_unbounded_fluid() {
    let mesh = cube();
    let mut value = json_of(&build(unbounded(), mesh.clone(), vec![heave(&mesh)]).unwrap());
    assert!(value["fluid"]["free_surface_z"].is_null());
    value["name"] = "cube".into();
    let model = Model::from_json(&value.to_string(), "cube.json").unwrap();
    assert_eq!(model.fluid.free_surface_z, None);
}

#[test]
fn invalid_json_and_non_finite_numbers_are_rejected() {
    let message = Model::from_json("{\"format\": ", "bad.json")
        .unwrap_err()
        .to_string();
    assert_contains(&message, "bad.json: not valid JSON");
    // JSON has no NaN; an overflowing literal is not a number either.
    let text = floating_json().to_string().replacen("1025.0", "1e999", 1);
    let message = Model::from_json(&text, "big.json").unwrap_err().to_string();
    assert_contains(&message, "big.json");

    let mut mesh = floating_box();
    mesh.nodes[3][1] = f64::NAN;
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh, modes),
        "node 3 has a non-finite coordinate",
    );
}

#[test]
fn fluid_density_must_be_positive() {
    let mesh = floating_box();
    let fluid = Fluid {
        density: -1.0,
        free_surface_z: Some(0.0),
    };
    assert_contains(
        &rejected(fluid, mesh.clone(), vec![heave(&mesh)]),
        "fluid density -1 kg/m³ is not a positive number",
    );
}

#[test]
fn node_index_out_of_range() {
    let mut mesh = floating_box();
    mesh.panels[2][1] = 42;
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh, modes),
        "panel 2 [3, 42, 6, 2] refers to node 42, but there are only 8 nodes",
    );
}

#[test]
fn quad_with_repeated_nodes_other_than_the_triangle_form() {
    let mut mesh = floating_box();
    mesh.panels[1] = [0, 1, 0, 4];
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh, modes),
        "panel 1 [0, 1, 0, 4] has a repeated node",
    );
}

#[test]
fn triangle_form_is_accepted() {
    // Split the bottom of the cube into two triangles [n1, n2, n3, n3].
    let mut mesh = cube();
    mesh.panels[0] = [0, 3, 2, 2];
    mesh.panels.push([0, 2, 1, 1]);
    build(unbounded(), mesh.clone(), vec![heave(&mesh)]).unwrap();
}

#[test]
fn unused_and_coincident_nodes() {
    let mut mesh = floating_box();
    mesh.nodes.push([5.0, 5.0, -5.0]);
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh, modes),
        "node 8 is not used by any panel",
    );

    // A copy of node 1 used by one panel splits the surface.
    let mut mesh = floating_box();
    mesh.nodes.push(mesh.nodes[1]);
    mesh.panels[4][0] = 8; // the x = 1 side uses the copy
    let modes = vec![heave(&mesh)];
    assert_contains(&rejected(floating(), mesh, modes), "nodes 1 and 8 coincide");
}

#[test]
fn zero_area_panel() {
    // Split the y = 0 side at the midpoint of edge 0–1 (node 8) and close the bottom's edge
    // 0–1 with a sliver triangle [0, 1, 8, 8] of three collinear nodes.
    let mut mesh = cube();
    mesh.nodes.push([0.5, 0.0, 0.0]);
    mesh.panels[2] = [0, 8, 5, 4];
    mesh.panels.push([8, 1, 5, 5]);
    mesh.panels.push([0, 1, 8, 8]);
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(unbounded(), mesh, modes),
        "panel 7 [0, 1, 8, 8] has zero area",
    );
}

#[test]
fn strongly_warped_panel() {
    let mut mesh = cube();
    // Lift one corner of the top: the top panel's triangles then meet at about 35°.
    mesh.nodes[6][2] = 1.7;
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(unbounded(), mesh, modes),
        "panel 1 [4, 5, 6, 7] is strongly warped",
    );
    // A slight warp (about 6°) is what curved hulls have, and is accepted.
    let mut mesh = cube();
    mesh.nodes[6][2] = 1.1;
    build(unbounded(), mesh.clone(), vec![heave(&mesh)]).unwrap();
}

#[test]
fn folded_panel() {
    let mut mesh = cube();
    mesh.panels[1] = [4, 6, 5, 7]; // a bow-tie
    let modes = vec![heave(&mesh)];
    let message = rejected(unbounded(), mesh, modes);
    assert_contains(&message, "panel 1 [4, 6, 5, 7]");
}

#[test]
fn panel_above_the_free_surface() {
    let mut mesh = cube();
    for node in &mut mesh.nodes {
        node[2] -= 0.5; // z ∈ [−0.5, 0.5]: the top pierces the free surface
    }
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh, modes),
        "panel 1 lies above the free surface z = 0 m: its node 4 is at z = 0.5 m",
    );
}

#[test]
fn panel_in_the_free_surface() {
    let mut mesh = cube();
    for node in &mut mesh.nodes {
        node[2] -= 1.0;
    }
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh, modes),
        "panel 1 lies in the free surface z = 0 m",
    );
}

#[test]
fn inconsistent_orientation_of_neighbours() {
    let mut mesh = floating_box();
    mesh.panels[1].reverse(); // y = 0 side flipped
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh, modes),
        "have inconsistent orientation",
    );
}

#[test]
fn normals_pointing_into_the_body() {
    let mut mesh = floating_box();
    for panel in &mut mesh.panels {
        panel.reverse();
    }
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh, modes),
        "the panel normals point into the body",
    );
    let mut mesh = cube();
    for panel in &mut mesh.panels {
        panel.reverse();
    }
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(unbounded(), mesh, modes),
        "the panel normals point into the body",
    );
}

#[test]
fn holes_and_open_surfaces() {
    let mut mesh = floating_box();
    mesh.panels.remove(0); // no bottom
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh, modes),
        "below the free surface: the wetted surface has a hole",
    );
    let mesh = floating_box(); // open top in unbounded fluid
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(unbounded(), mesh, modes),
        "in unbounded fluid the surface must be closed",
    );
}

#[test]
fn non_manifold_edge() {
    let mut mesh = cube();
    mesh.nodes.push([0.5, -1.0, 0.5]);
    mesh.panels.push([0, 1, 8, 8]); // a fin on the bottom-front edge
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(unbounded(), mesh, modes),
        "edge (0, 1) is shared by 3 panels",
    );
}

#[test]
fn shape_count_must_match_the_nodes() {
    let mesh = floating_box();
    let mut mode = heave(&mesh);
    mode.shape.pop();
    assert_contains(
        &rejected(floating(), mesh, vec![mode]),
        "mode 1 (\"heave\") has 7 shape vectors for 8 nodes",
    );
}

#[test]
fn negative_mass_or_frequency_and_non_finite_shapes() {
    let mesh = floating_box();
    let mut mode = heave(&mesh);
    mode.generalized_mass = -5.0;
    assert_contains(
        &rejected(floating(), mesh.clone(), vec![mode]),
        "mode 1 (\"heave\") has generalized mass -5 kg·m²: it must be positive",
    );
    let mut mode = heave(&mesh);
    mode.frequency_hz = -1.0;
    assert_contains(
        &rejected(floating(), mesh.clone(), vec![mode]),
        "has frequency -1 Hz",
    );
    let mut mode = heave(&mesh);
    mode.shape[5][0] = f64::INFINITY;
    assert_contains(
        &rejected(floating(), mesh, vec![mode]),
        "non-finite displacement [inf, 0.0, 1.0] at node 5",
    );
}

#[test]
fn duplicate_mode_names_and_no_modes() {
    let mesh = floating_box();
    let modes = vec![heave(&mesh), heave(&mesh)];
    assert_contains(
        &rejected(floating(), mesh.clone(), modes),
        "modes 1 and 2 have the same name \"heave\"",
    );
    assert_contains(
        &rejected(floating(), mesh, vec![]),
        "the model has no modes",
    );
}

/// The analytic bodies the BEM tests use are valid models (in the fluid they are made for).
#[test]
fn analytic_bodies_pass_validation() {
    use wetmodes::example::bodies;
    let check = |fluid: Fluid, mesh: Mesh| {
        let modes = vec![heave(&mesh)];
        build(fluid, mesh, modes).unwrap();
    };
    check(unbounded(), bodies::sphere(1.0, 6));
    check(floating(), bodies::floating_hemisphere(1.0, 6));
    check(unbounded(), bodies::spheroid([3.0, 1.0, 1.0], 6));
    check(
        unbounded(),
        bodies::box_barge(4.0, 2.0, 1.0, [4, 2, 2], false),
    );
    check(
        floating(),
        bodies::box_barge(4.0, 2.0, 1.0, [4, 2, 2], true),
    );
}

/// Two boxes, the second numbered the wrong way round: the total volume is positive, but that
/// piece's normals point into its body.
#[test]
fn normals_pointing_into_one_of_two_bodies() {
    let mut mesh = cube();
    let second = cube();
    let offset = mesh.nodes.len();
    mesh.nodes.extend(
        second
            .nodes
            .iter()
            .map(|p| [p[0] * 0.5 + 3.0, p[1] * 0.5, p[2] * 0.5]),
    );
    mesh.panels.extend(second.panels.iter().map(|panel| {
        let mut reversed = panel.map(|n| n + offset);
        reversed.reverse();
        reversed
    }));
    let modes = vec![heave(&mesh)];
    assert_contains(
        &rejected(unbounded(), mesh, modes),
        "the panel normals of the piece of the surface that holds panel 6 point into the body",
    );
}

/// The BEM validates its input itself: a model changed by hand after validation is an error,
/// not an index out of bounds.
#[test]
fn the_bem_rejects_a_model_changed_after_validation() {
    let mesh = floating_box();
    let mut model = build(floating(), mesh.clone(), vec![heave(&mesh)]).unwrap();
    model.modes[0].shape.truncate(3);
    let error = wetmodes::bem::generalized_added_mass(&model, &Default::default()).unwrap_err();
    assert!(
        error
            .to_string()
            .contains("has 3 shape vectors for 8 nodes"),
        "{error}"
    );
}

/// The errors are typed: a caller matches the variant and reads the item and the value, not the
/// text (the messages above are what a user reads).
#[test]
fn rejections_are_typed_variants_carrying_the_item() {
    use wetmodes::model::{Invalid, ModelErrorKind};
    let invalid = |fluid: Fluid, mesh: Mesh, modes: Vec<DryMode>| -> Invalid {
        let error = Model::new(
            "test.json",
            "box".to_string(),
            String::new(),
            fluid,
            mesh,
            modes,
        )
        .unwrap_err();
        assert_eq!(error.origin, "test.json");
        match error.kind {
            ModelErrorKind::Invalid(invalid) => invalid,
            other => panic!("not a validation error: {other}"),
        }
    };
    let mut mesh = floating_box();
    mesh.panels[2][1] = 42;
    let modes = vec![heave(&mesh)];
    assert_eq!(
        invalid(floating(), mesh, modes),
        Invalid::NodeOutOfRange {
            panel: 2,
            nodes: [3, 42, 6, 2],
            node: 42,
            count: 8
        }
    );
    let mesh = floating_box();
    let mut mode = heave(&mesh);
    mode.generalized_mass = 0.0;
    assert_eq!(
        invalid(floating(), mesh, vec![mode]),
        Invalid::GeneralizedMass {
            mode: 1,
            name: "heave".to_string(),
            mass: 0.0
        }
    );
    let mut value = floating_json();
    value["version"] = 2.into();
    let error = Model::from_json(&value.to_string(), "ship.json").unwrap_err();
    assert!(matches!(
        error.kind,
        ModelErrorKind::UnsupportedVersion { found: 2 }
    ));
}
