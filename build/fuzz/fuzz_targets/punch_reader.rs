//! The Nastran punch reader (`import::punch`: $EIGENVECTOR blocks, -CONT- lines) on arbitrary
//! bytes: Ok or a ReadError, never a panic, a hang or runaway memory; what it accepts keeps the
//! promises of common::check_modes.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use wetmodes::import::punch;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(modes) = punch::parse(text, "fuzz.pch") {
        common::check_modes(&modes);
    }
});
