//! What the FMI 2.0 ([`crate::fmi2`]) and FMI 3.0 ([`crate::fmi3`]) co-simulation interfaces
//! share, below their version-specific C types and exported functions: the bundled model and its
//! guid ([`resources`]), the BEM options the FMU computes its added mass with ([`bem_options`]),
//! the scalar variables ([`variables`]; FMI 3.0's arrays are made of them), the process cache of the added mass ([`structure`]), the log categories and status
//! codes ([`log`]), the FMU-state address map ([`states`]), the instance core both versions'
//! instances are adapters over (`core`: the state machine, the simulator, the FMU states) and
//! the checked C boundary (`boundary`: the instance guard, C arrays and strings, the FMU-state
//! functions).
//!
//! The shared library is generic: at instantiation it reads `resources/model.json` and
//! `resources/bem_options.json`, validates them, and checks the importer's guid (FMI 3.0:
//! instantiationToken) against the one computed from the files ([`resources::guid`]). The added
//! mass is computed by the BEM with those options when initialization mode is entered (once per
//! model and process), the wet modes from it with the parameters as set then, and a step
//! advances [`crate::dynamics::Simulator`].

// The C boundary: the only file here that may hold `unsafe` (the crate denies it elsewhere).
#[forbid(unsafe_code)]
pub mod bem_options;
#[allow(unsafe_code)]
pub(crate) mod boundary;
#[forbid(unsafe_code)]
pub(crate) mod core;
#[forbid(unsafe_code)]
pub mod log;
#[forbid(unsafe_code)]
pub mod resources;
#[forbid(unsafe_code)]
pub(crate) mod states;
#[forbid(unsafe_code)]
pub mod structure;
#[forbid(unsafe_code)]
pub mod variables;

/// The highest output derivative order fmi2GetRealOutputDerivatives and
/// fmi3GetOutputDerivatives answer (modelDescription's maxOutputDerivativeOrder).
pub const MAX_OUTPUT_DERIVATIVE_ORDER: i32 = 2;
