//! Bundled examples: the 171 m container ship of the reference paper.
