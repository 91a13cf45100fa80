//! Time integration of the wet modal equations (a + A) p̈ + d ṗ + c p = f.
