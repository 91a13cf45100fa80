//! The baked added mass: the generalized added mass A and the wet analysis of a model computed
//! once, when its FMU is packaged (`wetmodes fmu --bake`), and stored beside the model in the
//! FMU's resources, so that initialization need not run the BEM.
//!
//! The file records what it was computed from: the wetmodes version, the SHA-256 of the model
//! file's bytes, and the digest of what else determines A ([`a_sha256`]: the BEM's options and
//! the code that computes A, digested by `build.rs` when wetmodes is built).
//! [`BakedAddedMass::read`] refuses a file that does not match the bundled model, this wetmodes
//! version, this build's BEM code with the FMU's BEM options (its `resources/bem_options.json`), the model's density or its modes,
//! or whose matrix is not a finite symmetric M×M matrix with a positive diagonal. The FMU's guid
//! covers the file's bytes ([`crate::fmi::resources::guid`]).
//!
//! Why a build-time digest rather than a format number to bump by hand: a constant is only as
//! strict as the discipline of the people who change the BEM (a forgotten bump lets two builds
//! of one version accept each other's A), and a test that forces the bump would have to pin
//! either the source text (failing on every edit of `src/bem`) or the numbers of A (fragile
//! round-off across thread counts, and blind to changes below its tolerance). The digest is
//! exact and needs nobody: any change to those files, or to Cargo.lock, gives another. Its cost
//! is that an edit that cannot change A (a comment) also refuses older baked files; baking again
//! is one `wetmodes fmu --bake`.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use thiserror::Error;

use crate::bem;
use crate::model::Model;
use crate::wet;

/// The value of the file's `format` field.
pub const FORMAT: &str = "wetmodes-baked-added-mass 2";

/// SHA-256 (hex) of the source that computes A and the wet analysis and of Cargo.lock, as
/// `build.rs` digested them for this build.
pub const A_CODE_SHA256: &str = env!("WETMODES_A_CODE_SHA256");

/// The digest of what, besides the model file, determines A: the BEM options that change it
/// (the solver and its tolerance, the symmetry, the edge grading; not the thread count, which
/// changes only round-off, nor progress reporting) and [`A_CODE_SHA256`]. SHA-256, hex.
pub fn a_sha256(options: &bem::Options) -> String {
    // Destructured, so that a new option has to be placed here (in the digest or not).
    let bem::Options {
        solver,
        progress: _,
        steps: _,
        use_symmetry,
        threads: _,
        edge_grading,
    } = options;
    let text = format!(
        "code {A_CODE_SHA256}\nsolver {solver:?}\nuse_symmetry {use_symmetry}\n\
         edge_grading {edge_grading:?}\n"
    );
    sha256_hex(text.as_bytes())
}

/// A and the wet frequencies of a model at its density, with their provenance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BakedAddedMass {
    /// [`FORMAT`].
    pub format: String,
    /// The wetmodes version that computed it (`CARGO_PKG_VERSION`).
    pub wetmodes_version: String,
    /// SHA-256 of the model file's bytes, 64 lower-case hex digits.
    pub model_sha256: String,
    /// [`a_sha256`] of the BEM options A was computed with (empty in a file of format 1, which
    /// the format check refuses).
    #[serde(default)]
    pub a_sha256: String,
    /// The fluid density A was computed for, kg/m³ (the model's; A scales linearly with it).
    pub density: f64,
    /// The model's mode names, in its order.
    pub mode_names: Vec<String>,
    /// A (kg·m², M×M, symmetric), row by row.
    pub added_mass: Vec<Vec<f64>>,
    /// The wet natural frequencies at `density`, Hz, ascending (for reference: the FMU's wet
    /// analysis is redone for its `rho`, an M×M eigenproblem).
    pub wet_frequencies_hz: Vec<f64>,
}

/// Why a baked added mass could not be computed or is refused. The messages name the file.
#[derive(Debug, Error)]
pub enum BakedError {
    #[error(transparent)]
    AddedMass(#[from] bem::BemError),
    #[error(transparent)]
    WetAnalysis(#[from] wet::WetError),
    #[error("{file}: not a baked added mass: {error}")]
    Parse {
        file: String,
        error: serde_json::Error,
    },
    #[error("{file}: {what} (the baked added mass does not belong to this FMU)")]
    Mismatch { file: String, what: String },
    #[error("{file}: {what}")]
    Invalid { file: String, what: String },
}

/// SHA-256 of `bytes` as lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl BakedAddedMass {
    /// Computes A of `model` (read from the file bytes `model_bytes`) by the BEM with `options`
    /// and its wet analysis.
    pub fn compute(
        model: &Model,
        model_bytes: &[u8],
        options: &bem::Options,
    ) -> Result<BakedAddedMass, BakedError> {
        let added = bem::generalized_added_mass(model, options)?;
        let analysis = wet::analyze_model(model, &added.matrix)?;
        let m = added.matrix.nrows();
        Ok(BakedAddedMass {
            format: FORMAT.to_string(),
            wetmodes_version: env!("CARGO_PKG_VERSION").to_string(),
            model_sha256: sha256_hex(model_bytes),
            a_sha256: a_sha256(options),
            density: model.fluid.density,
            mode_names: model.modes.iter().map(|m| m.name.clone()).collect(),
            added_mass: (0..m)
                .map(|i| (0..m).map(|j| added.matrix[(i, j)]).collect())
                .collect(),
            wet_frequencies_hz: analysis.frequencies_hz,
        })
    }

    /// The file's text (JSON; floats round-trip exactly).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a baked added mass serializes") + "\n"
    }

    /// Reads the baked file `file` (its bytes `bytes`) and checks that it belongs to `model`,
    /// read from the bytes `model_bytes`, to this wetmodes version and build, and to the BEM
    /// `options` the FMU computes A with when it has no baked file (its
    /// `resources/bem_options.json`, [`crate::fmi::bem_options`]).
    pub fn read(
        bytes: &[u8],
        file: &str,
        model: &Model,
        model_bytes: &[u8],
        options: &bem::Options,
    ) -> Result<BakedAddedMass, BakedError> {
        let baked: BakedAddedMass =
            serde_json::from_slice(bytes).map_err(|error| BakedError::Parse {
                file: file.to_string(),
                error,
            })?;
        let mismatch = |what: String| BakedError::Mismatch {
            file: file.to_string(),
            what,
        };
        if baked.format != FORMAT {
            return Err(mismatch(format!(
                "format \"{}\", expected \"{FORMAT}\"",
                baked.format
            )));
        }
        let version = env!("CARGO_PKG_VERSION");
        if baked.wetmodes_version != version {
            return Err(mismatch(format!(
                "computed by wetmodes {}, this is wetmodes {version}",
                baked.wetmodes_version
            )));
        }
        let own = a_sha256(options);
        if baked.a_sha256 != own {
            return Err(mismatch(format!(
                "computed with BEM code or options of digest {} (a_sha256), this build's with \
                 the FMU's options is {own}: another build of wetmodes {version}, or other BEM \
                 options",
                baked.a_sha256
            )));
        }
        let digest = sha256_hex(model_bytes);
        if baked.model_sha256 != digest {
            return Err(mismatch(format!(
                "computed for the model file of SHA-256 {}, the bundled model's is {digest}",
                baked.model_sha256
            )));
        }
        if baked.density.to_bits() != model.fluid.density.to_bits() {
            return Err(mismatch(format!(
                "density {} kg/m3, the model's is {} kg/m3",
                baked.density, model.fluid.density
            )));
        }
        let names: Vec<&str> = model.modes.iter().map(|m| m.name.as_str()).collect();
        if baked.mode_names != names {
            return Err(mismatch(format!(
                "modes {:?}, the model's are {names:?}",
                baked.mode_names
            )));
        }
        let invalid = |what: String| BakedError::Invalid {
            file: file.to_string(),
            what,
        };
        let m = names.len();
        if baked.added_mass.len() != m || baked.added_mass.iter().any(|row| row.len() != m) {
            return Err(invalid(format!("added_mass is not {m}×{m}")));
        }
        if baked.wet_frequencies_hz.len() != m {
            return Err(invalid(format!(
                "{} wet frequencies for {m} modes",
                baked.wet_frequencies_hz.len()
            )));
        }
        for i in 0..m {
            for j in 0..m {
                let a = baked.added_mass[i][j];
                if !a.is_finite() {
                    return Err(invalid(format!("added_mass[{i}][{j}] = {a} is not finite")));
                }
                if a != baked.added_mass[j][i] {
                    return Err(invalid(format!(
                        "added_mass is not symmetric: [{i}][{j}] = {a}, [{j}][{i}] = {}",
                        baked.added_mass[j][i]
                    )));
                }
            }
            if baked.added_mass[i][i] <= 0.0 {
                return Err(invalid(format!(
                    "added_mass[{i}][{i}] = {} is not positive",
                    baked.added_mass[i][i]
                )));
            }
        }
        Ok(baked)
    }

    /// A as a matrix (kg·m², at [`BakedAddedMass::density`]).
    pub fn matrix(&self) -> DMatrix<f64> {
        let m = self.added_mass.len();
        DMatrix::from_fn(m, m, |i, j| self.added_mass[i][j])
    }
}
