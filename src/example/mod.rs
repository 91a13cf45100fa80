//! Bundled examples: analytic test bodies (sphere, hemisphere, spheroid, box barge) and the
//! 171 m container ship of the reference paper.

pub mod bodies;
pub mod container_ship;
