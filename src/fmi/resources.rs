//! The FMU's resources: locating the `resources/` folder from the URI the master passes, reading
//! the bundled model, and the guid that ties the model to its modelDescription.xml.

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

use crate::baked::BakedAddedMass;
use crate::model::Model;

use super::bem_options::BemOptions;
pub use super::bem_options::OPTIONS_FILE;

/// Name of the model file in the FMU's `resources/` folder.
pub const MODEL_FILE: &str = "model.json";

/// Name of the baked added mass in the FMU's `resources/` folder (`wetmodes fmu --bake`;
/// [`crate::baked`]).
pub const BAKED_FILE: &str = "added_mass.json";

/// The FMU guid of a bundled model file `model_bytes`, its BEM options file `options_bytes`
/// ([`OPTIONS_FILE`]) and, if the FMU has one, its baked added mass `baked_bytes`
/// ([`BAKED_FILE`]): the SHA-256 of the wetmodes version and of each file's name, length and
/// bytes (so that no two sets of files share a digest), its first 16 bytes written as
/// `{8-4-4-4-12}` hex digits. The shared library is generic, so fmi2Instantiate recomputes this
/// from the bundled files and compares it with the master's.
pub fn guid(model_bytes: &[u8], options_bytes: &[u8], baked_bytes: Option<&[u8]>) -> String {
    let mut hasher = Sha256::new();
    hasher.update(b"wetmodes ");
    hasher.update(env!("CARGO_PKG_VERSION").as_bytes());
    hasher.update(b"\n");
    let files = [
        (MODEL_FILE, Some(model_bytes)),
        (OPTIONS_FILE, Some(options_bytes)),
    ];
    for (name, bytes) in files.into_iter().chain([(BAKED_FILE, baked_bytes)]) {
        if let Some(bytes) = bytes {
            hasher.update(format!("{name} {}\n", bytes.len()).as_bytes());
            hasher.update(bytes);
        }
    }
    guid_of(hasher)
}

/// The first 16 bytes of the digest as `{8-4-4-4-12}` hex digits.
fn guid_of(hasher: Sha256) -> String {
    let digest = hasher.finalize();
    let hex: String = digest[..16].iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The folder named by `fmuResourceLocation`, or `None` when the master passes none (NULL or "").
///
/// Accepted (RFC 3986 `file` URIs as importers really send them, percent-decoded, with or without
/// a trailing slash): `file:///abs/path`, `file:////abs/path` (four slashes), `file:/abs/path`,
/// `file://localhost/abs/path`, `file://host/path` (read as `/host/path`, the usual result of an
/// importer that forgot a slash), the Windows forms `file:/C:/x` and `file:///C:/x`, and a plain
/// absolute path without scheme. Other schemes (http, ftp, fmi2) are rejected.
pub fn resource_folder(location: &str) -> Result<Option<PathBuf>, String> {
    if location.is_empty() {
        return Ok(None);
    }
    if location.starts_with('/') {
        return Ok(Some(PathBuf::from(percent_decode(location)?)));
    }
    let Some((scheme, rest)) = location.split_once(':') else {
        return Err(format!(
            "fmuResourceLocation \"{location}\" is neither a file URI nor an absolute path"
        ));
    };
    if !scheme.eq_ignore_ascii_case("file") {
        return Err(format!(
            "fmuResourceLocation \"{location}\": scheme \"{scheme}\" is not supported (only file)"
        ));
    }
    let path = if let Some(after) = rest.strip_prefix("//") {
        // An authority follows: empty (file:///p, file:////p) or a host (file://host/p).
        match after.find('/') {
            Some(0) => after.trim_start_matches('/'),
            Some(slash) => {
                let host = &after[..slash];
                if host.eq_ignore_ascii_case("localhost") {
                    after[slash..].trim_start_matches('/')
                } else {
                    after
                }
            }
            None => after,
        }
    } else {
        rest.trim_start_matches('/')
    };
    let decoded = percent_decode(path)?;
    // A Windows drive letter ("C:/x") stays as it is; everything else is an absolute POSIX path.
    let bytes = decoded.as_bytes();
    let is_drive = bytes.len() >= 2 && bytes[0].is_ascii_alphabetic() && bytes[1] == b':';
    if is_drive {
        Ok(Some(PathBuf::from(decoded)))
    } else {
        Ok(Some(PathBuf::from(format!("/{decoded}"))))
    }
}

/// Decodes %XX escapes (the result must be UTF-8).
fn percent_decode(text: &str) -> Result<String, String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent escape at byte {i} of \"{text}\""))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("\"{text}\" does not decode to UTF-8"))
}

/// A bundled model, read and validated, with its BEM options and its guid.
#[derive(Clone, Debug)]
pub struct BundledModel {
    pub model: Model,
    /// The BEM options of [`OPTIONS_FILE`], which A is computed with (or was, if baked).
    pub options: BemOptions,
    pub guid: String,
    /// The file it was read from.
    pub path: PathBuf,
    /// The baked added mass, checked against the model and the options, if the FMU has one.
    pub baked: Option<BakedAddedMass>,
}

/// Reads and validates `model.json` from the resource folder named by `location`.
pub fn load_model(location: &str) -> Result<BundledModel, String> {
    let folder = resource_folder(location)?.ok_or_else(|| {
        "no fmuResourceLocation given: this FMU needs its resources/model.json".to_string()
    })?;
    load_model_from_folder(&folder)
}

/// Reads and validates `model.json` and [`OPTIONS_FILE`] (and [`BAKED_FILE`], if there is one)
/// from the resource folder `folder`, a native path (FMI 3.0 passes `resourcePath` so; FMI 2.0's
/// URI is decoded by [`resource_folder`] first).
pub fn load_model_from_folder(folder: &Path) -> Result<BundledModel, String> {
    let path = folder.join(MODEL_FILE);
    let bytes = std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let text =
        std::str::from_utf8(&bytes).map_err(|_| format!("{}: not UTF-8 text", path.display()))?;
    let model = Model::from_json(text, &path.display().to_string()).map_err(|e| e.to_string())?;
    let options_path = folder.join(OPTIONS_FILE);
    let options_bytes = std::fs::read(&options_path).map_err(|e| {
        format!(
            "cannot read {} (the BEM options this FMU computes its added mass with; `wetmodes \
             fmu` writes them): {e}",
            options_path.display()
        )
    })?;
    let options = BemOptions::from_json(&options_bytes, &options_path.display().to_string())
        .map_err(|e| e.to_string())?;
    let baked_path = folder.join(BAKED_FILE);
    let baked_bytes = match std::fs::read(&baked_path) {
        Ok(baked_bytes) => Some(baked_bytes),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(format!("cannot read {}: {e}", baked_path.display())),
    };
    let baked = baked_bytes
        .as_deref()
        .map(|baked_bytes| {
            BakedAddedMass::read(
                baked_bytes,
                &baked_path.display().to_string(),
                &model,
                &bytes,
                &options.applied_to(crate::bem::Options::default()),
            )
        })
        .transpose()
        .map_err(|e| e.to_string())?;
    Ok(BundledModel {
        guid: guid(&bytes, &options_bytes, baked_bytes.as_deref()),
        model,
        options,
        path,
        baked,
    })
}
