//! The checked-in modelDescription/*.xml of the bundled container ship are what the packager
//! generates now (regenerate with `build/package-example.sh --update-model-description`).

use std::path::Path;
use std::process::Command;

use wetmodes::model::Model;
use wetmodes::packaging::model_description;

#[test]
fn checked_in_model_descriptions_are_up_to_date() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("wetmodes-md-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for condition in ["full-load", "ballast"] {
        let id = format!("container_ship_{}", condition.replace('-', "_"));
        let json = dir.join(format!("{id}.json"));
        // The same generator invocation as build/package-example.sh.
        let status = Command::new(env!("CARGO_BIN_EXE_wetmodes"))
            .args([
                "example",
                "container-ship",
                "--condition",
                condition,
                "--mesh",
                "paper",
                "-o",
            ])
            .arg(&json)
            .status()
            .unwrap();
        assert!(
            status.success(),
            "wetmodes example container-ship --condition {condition}"
        );
        let bytes = std::fs::read(&json).unwrap();
        let model = Model::from_json(std::str::from_utf8(&bytes).unwrap(), &id).unwrap();
        let generated = model_description(&model, &bytes, &id);
        let file = root.join("modelDescription").join(format!("{id}.xml"));
        let checked_in = std::fs::read_to_string(&file).unwrap_or_default();
        assert!(
            generated == checked_in,
            "{} is out of date: run build/package-example.sh --update-model-description",
            file.display()
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}
