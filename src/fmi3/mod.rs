//! The FMI 3.0 co-simulation interface, beside the FMI 2.0 one in [`crate::fmi`] and over the
//! same plain-Rust core: the same bundled `resources/model.json`, guid (here the
//! instantiationToken), process cache of the added mass and [`crate::dynamics::Simulator`].
//! The shared library exports both sets of functions (`fmi2…` and `fmi3…`); an archive holds
//! the modelDescription.xml of one version.
//!
//! What differs from FMI 2.0: the variables are arrays (`f[M]`, `p[M]`, …, `added_mass[M,M]`,
//! see [`variables`]), plus the independent variable `time`; the start and stop times come
//! with fmi3EnterInitializationMode; `resourcePath` is a native path; the logger takes the
//! message as plain text; there are no input derivatives (inputs are held over a step), and
//! fmi3GetOutputDerivatives answers orders 1 and 2 as fmi2GetRealOutputDerivatives does.

// The C boundary: as in `fmi`, only these two files may hold `unsafe`.
#[allow(unsafe_code)]
mod exports;
#[forbid(unsafe_code)]
mod instance;
#[allow(unsafe_code)]
pub mod types;
#[forbid(unsafe_code)]
pub mod variables;

pub use exports::*;
