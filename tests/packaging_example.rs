//! The checked-in modelDescription/*.xml of the bundled container ship are what the packager
//! generates now (regenerate with `build/package-example.sh --update-model-description`), and the
//! FMU bundles exactly what the generator writes, deflated.

mod common;

use std::path::Path;

use wetmodes::fmi::bem_options::BemOptions;
use wetmodes::packaging::{FmiVersion, model_description, write_fmu};

#[test]
fn checked_in_model_descriptions_are_up_to_date() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("wetmodes-md-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for condition in ["full-load", "ballast"] {
        // The same generator invocation as build/package-example.sh.
        let (id, json, bytes, model) = common::bundled_ship(&dir, condition);
        let generated = model_description(&model, &bytes, &BemOptions::default(), &id);
        let file = root.join("modelDescription").join(format!("{id}.xml"));
        let checked_in = std::fs::read_to_string(&file).unwrap_or_default();
        assert!(
            generated == checked_in,
            "{} is out of date: run build/package-example.sh --update-model-description",
            file.display()
        );

        // What the FMU bundles is the generator's output, byte for byte, compressed.
        let library = dir.join("libstand-in.so");
        std::fs::write(&library, b"stand-in for the shared library").unwrap();
        let fmu = dir.join(format!("{id}.fmu"));
        write_fmu(FmiVersion::Fmi2, &json, &fmu, &id, &library).unwrap();
        let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
        let mut entry = archive.by_name("resources/model.json").unwrap();
        assert_eq!(entry.compression(), zip::CompressionMethod::Deflated);
        assert!(
            entry.compressed_size() * 3 < entry.size(),
            "{id}: {} bytes deflated to {}",
            entry.size(),
            entry.compressed_size()
        );
        let mut bundled = Vec::new();
        std::io::Read::read_to_end(&mut entry, &mut bundled).unwrap();
        assert!(
            bundled == bytes,
            "{id}: the bundled model differs from the generated one"
        );
    }
    let _ = std::fs::remove_dir_all(dir);
}
