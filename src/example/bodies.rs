//! Analytic test bodies with known added mass: meshes and mode shapes.
