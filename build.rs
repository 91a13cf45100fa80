//! Build script: the SHA-256 of the source that determines the generalized added mass A and the
//! wet analysis (the BEM, the geometry and model code it reads, the wet eigenproblem) and of
//! Cargo.lock (the linear-algebra crates' versions decide A's round-off), handed to the crate as
//! `WETMODES_A_CODE_SHA256`. A baked added mass (`wetmodes fmu --bake`, `src/baked.rs`) records
//! it, and an FMU refuses a baked file whose digest is not its own build's: two builds of one
//! version with different BEM code do not accept each other's A.
//!
//! Digested, in order of their paths relative to the package: every file below the folders and
//! every file of [`SOURCES`], each as its path, its length and its bytes. Cargo reruns this
//! script when one of them changes (and only then).

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

/// What A and the wet frequencies of a baked file are computed by (`src/bem` reads the model
/// through `model`, `geometry` and `bilinear`; `wet` through `hydrostatics` and `linalg`).
const SOURCES: [&str; 8] = [
    "src/bem",
    "src/bilinear.rs",
    "src/geometry.rs",
    "src/model",
    "src/wet.rs",
    "src/hydrostatics.rs",
    "src/linalg.rs",
    "Cargo.lock",
];

/// Every file at or below `path`.
fn files_below(path: &Path, out: &mut Vec<PathBuf>) {
    if path.is_dir() {
        let entries = std::fs::read_dir(path)
            .unwrap_or_else(|e| panic!("build.rs: cannot list {}: {e}", path.display()));
        for entry in entries {
            let entry = entry.unwrap_or_else(|e| panic!("build.rs: {}: {e}", path.display()));
            files_below(&entry.path(), out);
        }
    } else {
        out.push(path.to_path_buf());
    }
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let mut files = Vec::new();
    for source in SOURCES {
        println!("cargo::rerun-if-changed={source}");
        let path = root.join(source);
        assert!(path.exists(), "build.rs: {} is missing", path.display());
        files_below(&path, &mut files);
    }
    let mut relative: Vec<String> = files
        .iter()
        .map(|f| {
            let r = f.strip_prefix(&root).expect("below the package");
            r.to_str().expect("UTF-8 paths").replace('\\', "/")
        })
        .collect();
    relative.sort();
    let mut hasher = Sha256::new();
    for path in &relative {
        let bytes = std::fs::read(root.join(path))
            .unwrap_or_else(|e| panic!("build.rs: cannot read {path}: {e}"));
        hasher.update(path.as_bytes());
        hasher.update(b"\n");
        hasher.update(bytes.len().to_string().as_bytes());
        hasher.update(b"\n");
        hasher.update(&bytes);
    }
    let hex: String = hasher
        .finalize()
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    println!("cargo::rustc-env=WETMODES_A_CODE_SHA256={hex}");
}
