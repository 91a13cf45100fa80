//! Wet analysis: the wet frequencies and mode shapes from [c − ω²(a + A)] p = 0 (eq. 18–19).
