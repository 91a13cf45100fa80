//! wetmodes: wet (in-water) vibration modes of a flexible hull from its dry modes and a mesh of
//! its wetted surface.
//!
//! Data flows one way:
//! [`model`] (mesh + dry modes + fluid, validated) → [`bem`] (generalized added mass A at infinite
//! frequency) → [`wet`] (wet frequencies and shapes) → [`dynamics`] (the time stepper of
//! (a + A) p̈ + d ṗ + c p = f) → [`fmi`] (the FMI 2.0 co-simulation interface, the only module
//! that knows about FMI) and [`packaging`] (modelDescription.xml and the .fmu archive).
//! [`example`] generates the bundled container ship of the reference paper.

pub mod bem;
pub mod dynamics;
pub mod example;
pub mod fmi;
mod geometry;
pub mod import;
pub mod model;
pub mod packaging;
pub mod wet;
