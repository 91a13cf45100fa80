//! The CalculiX results reader (`import::frd`: parameter headers, DISP blocks, fixed fields) on
//! arbitrary bytes: Ok or a ReadError, never a panic, a hang or runaway memory; what it accepts
//! keeps the promises of common::check_modes.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use wetmodes::import::frd;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(modes) = frd::parse(text, "fuzz.frd") {
        common::check_modes(&modes);
    }
});
