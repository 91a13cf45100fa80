//! Files for other tools and for people: the modes as VTK XML for ParaView ([`vtk`]), the
//! infinite-frequency added mass in WAMIT's `.1` layout ([`wamit`]) and PNG pictures and
//! charts ([`plot`]).
//!
//! Every writer takes what the library has computed (the model, the BEM's potentials and added
//! mass, the wet analysis) and computes nothing new but the wet mode shapes of eq. 19.

pub mod plot;
pub mod vtk;
pub mod wamit;

use std::path::{Path, PathBuf};

use thiserror::Error;

/// Why an output could not be written.
#[derive(Debug, Error)]
pub enum OutputError {
    #[error("{}: cannot create the folder: {error}", .path.display())]
    CreateDir {
        path: PathBuf,
        error: std::io::Error,
    },
    #[error("{}: cannot write: {error}", .path.display())]
    Write {
        path: PathBuf,
        error: std::io::Error,
    },
    /// The plotting library failed to draw or to encode a picture.
    #[error("{}: cannot draw the picture: {message}", .path.display())]
    Draw { path: PathBuf, message: String },
    /// The inputs of a writer do not belong together (e.g. potentials of another mesh).
    #[error("{what}: {expected} expected, {found} given")]
    Sizes {
        what: &'static str,
        expected: usize,
        found: usize,
    },
}

/// Creates `dir` (and its parents) if it does not exist.
fn create_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|error| OutputError::CreateDir {
        path: dir.to_path_buf(),
        error,
    })
}

/// Writes `bytes` to `path`.
fn write(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    std::fs::write(path, bytes).map_err(|error| OutputError::Write {
        path: path.to_path_buf(),
        error,
    })
}
