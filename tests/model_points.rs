//! The optional `points` list of the model format: read, written back, and validated.

use wetmodes::example::bodies;
use wetmodes::model::{Model, Point};

fn model_with(points: Vec<Point>) -> Result<Model, String> {
    let model = bodies::floating_hemisphere_model(1.0, 4, &[(1, 2.0, 500.0), (3, 5.0, 300.0)])
        .expect("valid");
    let mut json: serde_json::Value = serde_json::from_str(&model.to_json()).unwrap();
    json["points"] = serde_json::to_value(points).unwrap();
    Model::from_json(&json.to_string(), "points.json").map_err(|e| e.to_string())
}

fn point(name: &str, shape: Vec<[f64; 3]>, rotation: Option<Vec<[f64; 3]>>) -> Point {
    Point {
        name: name.to_string(),
        position: [1.0, 0.0, -0.5],
        shape,
        rotation,
    }
}

#[test]
fn points_round_trip_and_are_optional() {
    let p = point(
        "bow",
        vec![[0.0, 0.0, 1.0], [0.1, 0.0, 0.0]],
        Some(vec![[0.0; 3]; 2]),
    );
    let model = model_with(vec![p.clone()]).unwrap();
    assert_eq!(model.points, vec![p]);
    let again = Model::from_json(&model.to_json(), "again").unwrap();
    assert_eq!(again.points, model.points);
    let none = model_with(Vec::new()).unwrap();
    assert!(
        !none.to_json().contains("points"),
        "an empty list is not written"
    );
}

#[test]
fn point_names_are_fmi_identifiers() {
    use wetmodes::model::is_identifier;
    for good in ["bow", "_x", "engine_2", "E"] {
        assert!(is_identifier(good), "{good}");
    }
    for bad in ["", "2a", "a-b", "a.b", "a[1]", "é", "a b"] {
        assert!(!is_identifier(bad), "{bad}");
    }
}

#[test]
fn bad_points_are_refused_with_the_point_named() {
    let two = vec![[0.0; 3]; 2];
    for (points, expected) in [
        (
            vec![point(" ", two.clone(), None)],
            "point 0 has an empty name",
        ),
        (
            vec![point("a", two.clone(), None), point("a", two.clone(), None)],
            "two points are named \"a\"",
        ),
        (
            vec![point("main engine", two.clone(), None)],
            "point 0 is named \"main engine\", which is not usable in the FMU's variable names",
        ),
        (
            vec![
                point("a", two.clone(), None),
                point("2nd", two.clone(), None),
            ],
            "point 1 is named \"2nd\", which is not usable",
        ),
        (
            vec![point("bow.deck", two.clone(), None)],
            "point 0 is named \"bow.deck\", which is not usable",
        ),
        (
            vec![point("pdot", two.clone(), None)],
            "point 0 is named \"pdot\", a name of the FMU's own variables",
        ),
        (
            vec![point("a", vec![[0.0; 3]], None)],
            "point 0 (\"a\") has 1 shape vectors for 2 modes",
        ),
        (
            vec![point("a", two.clone(), Some(vec![[0.0; 3]; 3]))],
            "has 3 rotation vectors for 2 modes",
        ),
    ] {
        let message = model_with(points).unwrap_err();
        assert!(message.contains("points.json"), "{message}");
        assert!(message.contains(expected), "{expected} not in {message}");
    }
    // JSON has no NaN: a model built in code.
    let model = model_with(Vec::new()).unwrap();
    let nan = point("a", vec![[0.0; 3], [f64::NAN, 0.0, 0.0]], None);
    let message = model
        .with_points("built", vec![nan])
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("point 0 (\"a\") has a non-finite shape [NaN, 0.0, 0.0] in mode 2"),
        "{message}"
    );
}
