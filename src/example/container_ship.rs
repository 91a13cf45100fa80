//! The 171 m container ship of the reference paper (Tables 1–4): hull, loading conditions, dry modes.
