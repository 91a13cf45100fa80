//! The BEM options an FMU computes its added mass with: `resources/bem_options.json`, written by
//! `wetmodes fmu` (`--solver`, `--edge-grading`) and read at instantiation. The unbaked FMU's
//! initialization runs the BEM with them, and a baked added mass is accepted only if it was
//! computed with them ([`crate::baked::a_sha256`]). The guid covers the file's bytes
//! ([`super::resources::guid`]).
//!
//! The file holds the options that change A, each in the spelling of the CLI's option
//! ([`bem::Solver`]'s and [`bem::parse_edge_grading`]'s text):
//!
//! ```json
//! {
//!   "format": "wetmodes-bem-options 1",
//!   "solver": "iterative=1e-8",
//!   "use_symmetry": true,
//!   "edge_grading": "edges"
//! }
//! ```
//!
//! Every field is required and no other is allowed: a missing, unknown or unreadable item is an
//! error naming the file and the item, never a default. The thread count and progress reporting
//! do not change A and are not in the file (the FMU takes `WETMODES_THREADS`).

use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::bem;

/// Name of the BEM options file in the FMU's `resources/` folder.
pub const OPTIONS_FILE: &str = "bem_options.json";

/// The value of the file's `format` field.
pub const FORMAT: &str = "wetmodes-bem-options 1";

/// The BEM options that change A ([`crate::baked::a_sha256`] digests the same ones).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BemOptions {
    pub solver: bem::Solver,
    pub use_symmetry: bool,
    pub edge_grading: Option<bem::EdgeGrading>,
}

/// Why a BEM options file is refused; each variant names the file.
#[derive(Debug, Error)]
pub enum BemOptionsError {
    /// Not JSON, a field missing, unknown or of the wrong type (serde names it, with the line).
    #[error("{file}: not a BEM options file: {error}")]
    Parse {
        file: String,
        error: serde_json::Error,
    },
    #[error("{file}: format \"{format}\", expected \"{FORMAT}\"")]
    Format { file: String, format: String },
    #[error("{file}: {item} {error}")]
    Value {
        file: String,
        item: &'static str,
        error: bem::OptionTextError,
    },
}

/// The file's fields, as text.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    format: String,
    solver: String,
    use_symmetry: bool,
    edge_grading: String,
}

impl Default for BemOptions {
    /// Those of [`bem::Options::default`].
    fn default() -> BemOptions {
        BemOptions::of(&bem::Options::default())
    }
}

impl BemOptions {
    /// The options of `options` that change A.
    pub fn of(options: &bem::Options) -> BemOptions {
        BemOptions {
            solver: options.solver,
            use_symmetry: options.use_symmetry,
            edge_grading: options.edge_grading,
        }
    }

    /// `base` with these options (its threads and progress kept).
    pub fn applied_to(&self, base: bem::Options) -> bem::Options {
        bem::Options {
            solver: self.solver,
            use_symmetry: self.use_symmetry,
            edge_grading: self.edge_grading,
            ..base
        }
    }

    /// The file's text (JSON).
    pub fn to_json(&self) -> String {
        let file = File {
            format: FORMAT.to_string(),
            solver: self.solver.to_string(),
            use_symmetry: self.use_symmetry,
            edge_grading: bem::edge_grading_text(self.edge_grading.as_ref()),
        };
        serde_json::to_string_pretty(&file).expect("BEM options serialize") + "\n"
    }

    /// Reads the options file `file` from its bytes `bytes`.
    pub fn from_json(bytes: &[u8], file: &str) -> Result<BemOptions, BemOptionsError> {
        let text: File = serde_json::from_slice(bytes).map_err(|error| BemOptionsError::Parse {
            file: file.to_string(),
            error,
        })?;
        if text.format != FORMAT {
            return Err(BemOptionsError::Format {
                file: file.to_string(),
                format: text.format,
            });
        }
        let value = |item| {
            move |error| BemOptionsError::Value {
                file: file.to_string(),
                item,
                error,
            }
        };
        Ok(BemOptions {
            solver: text.solver.parse().map_err(value("solver"))?,
            use_symmetry: text.use_symmetry,
            edge_grading: bem::parse_edge_grading(&text.edge_grading)
                .map_err(value("edge_grading"))?,
        })
    }

    /// [`BemOptions::to_json`], checked to read back to these options: an option its text
    /// cannot carry (a tolerance outside (0, 1), say) is refused when the FMU is written rather
    /// than when it is instantiated.
    pub fn checked_json(&self) -> Result<String, BemOptionsError> {
        let text = self.to_json();
        let read = BemOptions::from_json(text.as_bytes(), OPTIONS_FILE)?;
        // The text of f64 round-trips exactly; a NaN is refused by the range checks above.
        assert_eq!(read, *self, "the BEM options' text reads back to them");
        Ok(text)
    }
}
