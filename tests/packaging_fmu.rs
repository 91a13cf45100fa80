//! The .fmu archive and its modelDescription.xml.

use std::io::Read;
use std::path::PathBuf;

use wetmodes::example::bodies::floating_hemisphere_model;
use wetmodes::fmi::bem_options::BemOptions;
use wetmodes::fmi::resources::guid;
use wetmodes::fmi::variables::Layout;
use wetmodes::model::Model;
use wetmodes::packaging::{FmiVersion, model_description, write_fmu, write_fmu_for_platforms};

fn scratch(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("wetmodes-pack-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn hemisphere_bytes() -> Vec<u8> {
    // Pretty-printed on purpose: the archive must carry the user's bytes, not a re-serialization.
    let model = floating_hemisphere_model(2.0, 4, &[(1, 0.8, 5000.0), (3, 2.1, 3000.0)]).unwrap();
    let value: serde_json::Value = serde_json::from_str(&model.to_json()).unwrap();
    serde_json::to_string_pretty(&value).unwrap().into_bytes()
}

#[test]
fn archive_holds_the_description_the_library_and_the_exact_model_bytes() {
    let dir = scratch("archive");
    let model_path = dir.join("hemi.json");
    let bytes = hemisphere_bytes();
    std::fs::write(&model_path, &bytes).unwrap();
    let library = dir.join("libfake.so");
    std::fs::write(&library, b"\x7fELF stand-in for the shared library").unwrap();
    let fmu = dir.join("hemi.fmu");
    write_fmu(FmiVersion::Fmi2, &model_path, &fmu, "hemi_fmu", &library).unwrap();

    let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    let names: Vec<String> = (0..archive.len())
        .map(|i| archive.by_index(i).unwrap().name().unwrap().to_string())
        .collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/hemi_fmu.so",
            "resources/model.json",
            "resources/bem_options.json"
        ]
    );
    let mut read = |name: &str| {
        let mut entry = archive.by_name(name).unwrap();
        assert_eq!(
            entry.compression(),
            zip::CompressionMethod::Deflated,
            "{name}"
        );
        let mut out = Vec::new();
        entry.read_to_end(&mut out).unwrap();
        out
    };
    assert_eq!(read("resources/model.json"), bytes);
    assert_eq!(
        read("binaries/linux64/hemi_fmu.so"),
        std::fs::read(&library).unwrap()
    );
    let xml = String::from_utf8(read("modelDescription.xml")).unwrap();
    assert!(xml.contains(&format!(
        "guid=\"{}\"",
        guid(&bytes, BemOptions::default().to_json().as_bytes(), None)
    )));
    assert!(xml.contains("modelIdentifier=\"hemi_fmu\""));
    assert!(xml.contains("fmiVersion=\"2.0\""));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn model_description_lists_every_variable_once_with_its_structure() {
    let bytes = hemisphere_bytes();
    let model = Model::from_json(std::str::from_utf8(&bytes).unwrap(), "hemi").unwrap();
    let xml = model_description(&model, &bytes, &BemOptions::default(), "hemi");
    let m = model.mode_count();
    assert_eq!(
        xml.matches("<ScalarVariable ").count(),
        Layout::new(m).len()
    );
    for name in [
        "f[1]",
        "p[2]",
        "pdot[1]",
        "pddot[2]",
        "rho",
        "zeta[1]",
        "p_start[2]",
        "pdot_start[1]",
        "dry_frequency[2]",
        "wet_frequency[1]",
        "added_mass[1,2]",
    ] {
        assert_eq!(
            xml.matches(&format!("name=\"{name}\"")).count(),
            1,
            "{name}"
        );
    }
    // Outputs: p and pdot depend on nothing, pddot on every force (indices 1..M).
    assert_eq!(xml.matches("dependencies=\"\"").count(), 2 * m);
    assert_eq!(xml.matches("dependencies=\"1 2\"").count(), m);
    // InitialUnknowns: the 3M outputs and the M + M + M² calculated parameters.
    let initial =
        &xml[xml.find("<InitialUnknowns>").unwrap()..xml.find("</InitialUnknowns>").unwrap()];
    assert_eq!(initial.matches("<Unknown ").count(), 3 * m + 2 * m + m * m);
    assert!(
        xml.contains("start=\"1025\""),
        "rho defaults to the model's density"
    );
}

#[test]
fn bad_identifier_missing_library_and_bad_model_are_errors_naming_the_item() {
    let dir = scratch("errors");
    let model_path = dir.join("hemi.json");
    std::fs::write(&model_path, hemisphere_bytes()).unwrap();
    let fmu = dir.join("x.fmu");
    let library = dir.join("nowhere/libwetmodes.so");
    let err = write_fmu(FmiVersion::Fmi2, &model_path, &fmu, "9lives", &library)
        .unwrap_err()
        .to_string();
    assert!(err.contains("\"9lives\" is not a C identifier"), "{err}");
    let err = write_fmu(FmiVersion::Fmi2, &model_path, &fmu, "ok", &library)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("nowhere/libwetmodes.so") && err.contains("--library"),
        "{err}"
    );
    // A missing win64 DLL is named as such, with the option that gives it (before: the Linux
    // library's hint, `--library`).
    let linux = dir.join("libwetmodes.so");
    std::fs::write(&linux, b"not really a library").unwrap();
    let dll = dir.join("nowhere/wetmodes.dll");
    let err = write_fmu_for_platforms(
        FmiVersion::Fmi2,
        &model_path,
        &fmu,
        "ok",
        &linux,
        Some(&dll),
        &BemOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("nowhere/wetmodes.dll")
            && err.contains("win64 DLL")
            && err.contains("--windows-library"),
        "{err}"
    );
    std::fs::write(&model_path, b"{\"format\": \"something-else\"}").unwrap();
    let err = write_fmu(FmiVersion::Fmi2, &model_path, &fmu, "ok", &library)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("hemi.json") && err.contains("unknown format"),
        "{err}"
    );
    assert!(!fmu.exists());
    let _ = std::fs::remove_dir_all(dir);
}
