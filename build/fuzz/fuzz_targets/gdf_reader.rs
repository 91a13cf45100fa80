//! The WAMIT panel mesh reader (`import::gdf`: header, ULEN, ISX/ISY images, panels) on arbitrary
//! bytes: Ok or a ReadError, never a panic, a hang or runaway memory; what it accepts keeps the
//! promises of common::check_mesh.
#![no_main]

mod common;

use libfuzzer_sys::fuzz_target;
use wetmodes::import::gdf;

fuzz_target!(|data: &[u8]| {
    let path = common::input_file(data, "panels.gdf");
    if let Ok(mesh) = gdf::read(&path) {
        common::check_mesh(&mesh);
    }
});
