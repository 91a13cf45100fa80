//! The FMI 2.0 co-simulation interface: the only module that knows about FMI, and the only one
//! with `unsafe` code (at the C boundary, in `exports` and the logger call in `types`).
//!
//! The shared library (the crate's cdylib) is generic: at fmi2Instantiate it reads
//! `resources/model.json`, validates it, and checks the master's guid against the one computed
//! from the file ([`resources::guid`]). The added mass is computed by the BEM in
//! fmi2EnterInitializationMode (once per model and process), the wet modes from it with the
//! parameters as set then, and fmi2DoStep advances [`crate::dynamics::Simulator`].

// The C boundary: the only two files that may hold `unsafe` (the crate denies it elsewhere).
#[allow(unsafe_code)]
mod exports;
#[forbid(unsafe_code)]
pub(crate) mod instance;
#[forbid(unsafe_code)]
pub mod resources;
#[allow(unsafe_code)]
pub mod types;
#[forbid(unsafe_code)]
pub mod variables;

pub use exports::*;
pub use instance::MAX_OUTPUT_DERIVATIVE_ORDER;
