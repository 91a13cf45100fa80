//! Packaging of a model as an FMI 2.0 co-simulation FMU: modelDescription.xml and the archive.
