//! The Abaqus/CalculiX deck reader (`import::inp`: keywords, continuations, sets, includes) on
//! arbitrary bytes: Ok or a ReadError, never a panic, a hang or runaway memory; what it accepts
//! keeps the promises of common::check_mesh.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use wetmodes::import::inp;

fuzz_target!(|data: &[u8]| {
    let path = common::input_file(data, "deck.inp");
    if let Ok(mesh) = inp::read(&path) {
        common::check_mesh(&mesh);
    }
});
