//! The FMI 2.0 co-simulation interface: the only module that knows about FMI.
