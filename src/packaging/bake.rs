//! `wetmodes fmu --bake`: an FMU archive (FMI 2.0 or 3.0, as [`super::write_fmu_for_platforms`]
//! wrote it) with the baked added mass added as
//! `resources/added_mass.json` ([`crate::baked`]). The baked data must have been computed from
//! the archive's own model with its own BEM options (`resources/bem_options.json`). The guid
//! (FMI 3.0: the instantiationToken) becomes [`guid`] of the bundled model, its options and the
//! baked file, so that it covers all three; every other entry is kept byte for byte.

use std::io::Read;
use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::baked::{BakedAddedMass, a_sha256};
use crate::bem;
use crate::fmi::bem_options::BemOptions;
use crate::fmi::resources::{BAKED_FILE, MODEL_FILE, OPTIONS_FILE, guid};

use super::build_archive;

/// Why the baked added mass could not be put into an FMU; each variant names the archive.
#[derive(Debug, Error)]
pub enum BakeError {
    #[error("{}: cannot read the FMU: {error}", .path.display())]
    Read {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{}: not a readable FMU archive: {error}", .path.display())]
    Archive {
        path: PathBuf,
        error: zip::result::ZipError,
    },
    #[error("{}: {what}", .path.display())]
    Content { path: PathBuf, what: String },
    #[error("{}: cannot write: {error}", .path.display())]
    Write {
        path: PathBuf,
        error: std::io::Error,
    },
}

/// Adds `baked` to the FMU `fmu` in place and sets its guid; returns the new guid. The baked
/// data must have been computed from the archive's own `resources/model.json` with its
/// `resources/bem_options.json`.
pub fn bake_fmu(fmu: &Path, baked: &BakedAddedMass) -> Result<String, BakeError> {
    let content = |what: String| BakeError::Content {
        path: fmu.to_path_buf(),
        what,
    };
    let archive_error = |error| BakeError::Archive {
        path: fmu.to_path_buf(),
        error,
    };
    let bytes = std::fs::read(fmu).map_err(|error| BakeError::Read {
        path: fmu.to_path_buf(),
        error,
    })?;
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes)).map_err(archive_error)?;
    let mut entries: Vec<(String, Vec<u8>)> = Vec::with_capacity(archive.len() + 1);
    for i in 0..archive.len() {
        let mut file = archive.by_index(i).map_err(archive_error)?;
        let name = file.name().map_err(archive_error)?.into_owned();
        let mut data = Vec::new();
        file.read_to_end(&mut data)
            .map_err(|error| BakeError::Read {
                path: fmu.to_path_buf(),
                error,
            })?;
        entries.push((name, data));
    }
    let model_entry = format!("resources/{MODEL_FILE}");
    let baked_entry = format!("resources/{BAKED_FILE}");
    if entries.iter().any(|(name, _)| *name == baked_entry) {
        return Err(content(format!("already holds {baked_entry}")));
    }
    let bytes_of = |entry: &str| {
        entries
            .iter()
            .find(|(name, _)| name == entry)
            .map(|(_, data)| data.clone())
            .ok_or_else(|| content(format!("no {entry}")))
    };
    let model_bytes = bytes_of(&model_entry)?;
    let options_entry = format!("resources/{OPTIONS_FILE}");
    let options_bytes = bytes_of(&options_entry)?;
    if baked.model_sha256 != crate::baked::sha256_hex(&model_bytes) {
        return Err(content(format!(
            "the baked added mass was computed for another model than its {model_entry}"
        )));
    }
    let options = BemOptions::from_json(&options_bytes, &options_entry)
        .map_err(|error| content(error.to_string()))?;
    if baked.a_sha256 != a_sha256(&options.applied_to(bem::Options::default())) {
        return Err(content(format!(
            "the baked added mass was computed with other BEM options than its {options_entry}"
        )));
    }
    let baked_bytes = baked.to_json().into_bytes();
    let (old, new) = (
        guid(&model_bytes, &options_bytes, None),
        guid(&model_bytes, &options_bytes, Some(&baked_bytes)),
    );
    let description = entries
        .iter_mut()
        .find(|(name, _)| name == "modelDescription.xml")
        .ok_or_else(|| content("no modelDescription.xml".to_string()))?;
    let xml = std::str::from_utf8(&description.1)
        .map_err(|_| content("modelDescription.xml is not UTF-8".to_string()))?;
    // The guid is a 128-bit digest: it occurs once, as the guid or instantiationToken value.
    let quoted = format!("\"{old}\"");
    if xml.matches(&quoted).count() != 1 {
        return Err(content(format!(
            "modelDescription.xml does not hold the guid {old} of its model exactly once"
        )));
    }
    description.1 = xml.replace(&quoted, &format!("\"{new}\"")).into_bytes();
    entries.push((baked_entry, baked_bytes));
    let list: Vec<(&str, &[u8])> = entries
        .iter()
        .map(|(name, data)| (name.as_str(), data.as_slice()))
        .collect();
    let archive = build_archive(&list).map_err(archive_error)?;
    std::fs::write(fmu, archive).map_err(|error| BakeError::Write {
        path: fmu.to_path_buf(),
        error,
    })?;
    Ok(new)
}
