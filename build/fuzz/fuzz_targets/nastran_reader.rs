//! The Nastran bulk data reader (`import::nastran`: small, large and free fields, continuations,
//! CORD2*, includes) on arbitrary bytes: Ok or a ReadError, never a panic, a hang or runaway
//! memory; what it accepts keeps the promises of common::check_mesh.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use wetmodes::import::nastran;

fuzz_target!(|data: &[u8]| {
    let path = common::input_file(data, "bulk.bdf");
    if let Ok((mesh, _frames)) = nastran::read(&path) {
        common::check_mesh(&mesh);
    }
});
