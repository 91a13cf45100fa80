//! `wetmodes analyze` end to end: the table, the JSON report, and errors on stderr.

use std::path::PathBuf;
use std::process::Command;

use wetmodes::example::bodies;

fn wetmodes() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wetmodes"))
}

/// Runs `wetmodes analyze PATH [EXTRA]`, which must succeed, and returns its stdout.
fn analyze_ok(path: &std::path::Path, extra: &[&str]) -> Vec<u8> {
    let output = wetmodes()
        .arg("analyze")
        .arg(path)
        .args(extra)
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    output.stdout
}

/// A floating hemisphere (R = 1 m, 192 panels) with two radial modes, written to a temp file.
fn hemisphere_file(name: &str) -> PathBuf {
    let model = bodies::floating_hemisphere_model(1.0, 8, &[(1, 2.0, 500.0), (3, 5.0, 300.0)])
        .expect("the example model is valid");
    let path =
        std::env::temp_dir().join(format!("wetmodes-cli-{}-{name}.json", std::process::id()));
    std::fs::write(&path, model.to_json()).unwrap();
    path
}

#[test]
fn json_report_has_the_documented_fields_and_consistent_values() {
    let path = hemisphere_file("json");
    let report: serde_json::Value =
        serde_json::from_slice(&analyze_ok(&path, &["--json"])).unwrap();
    let a = report["added_mass"].as_array().unwrap();
    assert_eq!(a.len(), 2);
    assert_eq!(report["dry_frequencies_hz"], serde_json::json!([2.0, 5.0]));
    let wet = report["wet_frequencies_hz"].as_array().unwrap();
    // The report carries what the library computes for the same model (its accuracy against
    // the analytic added mass is the BEM tests' business).
    let model = wetmodes::model::Model::from_file(&path).unwrap();
    let library = wetmodes::bem::generalized_added_mass(&model, &Default::default()).unwrap();
    for (j, (f, mass)) in [(2.0, 500.0), (5.0, 300.0)].into_iter().enumerate() {
        for (k, reported) in a[j].as_array().unwrap().iter().enumerate() {
            let reported = reported.as_f64().unwrap();
            assert!((reported - library.matrix[(j, k)]).abs() <= 1e-9 * library.matrix[(j, j)]);
        }
        // Radial modes of a hemisphere hardly couple, so each wet frequency is close to its
        // dry frequency lowered by √(a/(a + A_jj)).
        let expected = f * (mass / (mass + library.matrix[(j, j)])).sqrt();
        let got = wet[j].as_f64().unwrap();
        assert!(
            (got / expected - 1.0).abs() < 1e-3,
            "wet {got} vs {expected}"
        );
    }
    assert_eq!(report["mesh"]["panels"], 192);
    let asymmetry = report["asymmetry"].as_f64().unwrap();
    assert!((asymmetry - library.asymmetry).abs() <= 1e-9 * library.asymmetry.max(1e-300));
    assert_eq!(report["wet_modes"].as_array().unwrap().len(), 2);
    for key in ["assembly", "solve", "total"] {
        assert!(report["timings_s"][key].as_f64().unwrap() >= 0.0);
    }
    std::fs::remove_file(path).ok();
}

#[test]
fn table_names_the_dominant_dry_modes() {
    let path = hemisphere_file("table");
    let text = String::from_utf8(analyze_ok(&path, &[])).unwrap();
    assert!(text.contains("1 radial P1"), "{text}");
    assert!(text.contains("2 radial P3"), "{text}");
    assert!(text.contains("wet/dry"), "{text}");
    std::fs::remove_file(path).ok();
}

#[test]
fn a_bad_model_exits_non_zero_with_the_message_on_stderr() {
    let path = std::env::temp_dir().join(format!("wetmodes-cli-{}-bad.json", std::process::id()));
    std::fs::write(&path, r#"{"format": "wetmodes-model", "version": 7}"#).unwrap();
    let output = wetmodes()
        .args(["analyze", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert!(stderr.contains("unsupported format version 7"), "{stderr}");
    assert!(stderr.contains(path.to_str().unwrap()), "{stderr}");
    assert!(output.stdout.is_empty());
    std::fs::remove_file(path).ok();
}
