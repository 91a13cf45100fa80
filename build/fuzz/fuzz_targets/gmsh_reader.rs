//! The Gmsh mesh reader (`import::gmsh`: .msh 4.1 and 2.2 ASCII, physical groups) on arbitrary
//! bytes: Ok or a ReadError, never a panic, a hang or runaway memory; what it accepts keeps the
//! promises of common::check_mesh.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use wetmodes::import::gmsh;

fuzz_target!(|data: &[u8]| {
    let path = common::input_file(data, "mesh.msh");
    if let Ok(mesh) = gmsh::read(&path) {
        common::check_mesh(&mesh);
    }
});
