//! What the FE/mesh reader targets share: the input as a file (the readers that follow
//! includes take a path), and the promises every accepted mesh or set of modes keeps.
#![allow(dead_code)]

use std::path::PathBuf;

use wetmodes::import::{ElementKind, FeMesh, FeModes};

/// Writes `data` to a file named `name` in this process's own scratch folder and returns its
/// path. An include in the input resolves relative to that folder, where nothing else is.
/// The folder is in /dev/shm (memory) where there is one: on this machine's disk a write and a
/// read took 2.6 ms, 30 times the time in memory, and would be most of each run.
pub fn input_file(data: &[u8], name: &str) -> PathBuf {
    let shm = std::path::Path::new("/dev/shm");
    let base = if shm.is_dir() {
        shm.to_path_buf()
    } else {
        std::env::temp_dir()
    };
    let dir = base.join(format!("wetmodes-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch folder");
    let path = dir.join(name);
    std::fs::write(&path, data).expect("scratch file");
    path
}

/// An accepted mesh: finite coordinates, one position per node id, every element's nodes
/// defined, a shell with as many nodes as its shape has.
pub fn check_mesh(mesh: &FeMesh) {
    assert_eq!(mesh.positions.len(), mesh.node_ids.len());
    for (id, x) in mesh.node_ids.iter().zip(&mesh.positions) {
        assert!(x.iter().all(|v| v.is_finite()), "node {id} at {x:?}");
        assert_eq!(mesh.position(*id), Some(*x));
    }
    for element in &mesh.elements {
        assert!(element.nodes.iter().all(|n| mesh.node(*n).is_some()));
        if let ElementKind::Shell(shape) = element.kind {
            assert_eq!(
                element.nodes.len(),
                shape.node_count(),
                "element {}",
                element.id
            );
        }
    }
}

/// Accepted modes: finite, non-negative frequencies, finite values.
pub fn check_modes(modes: &FeModes) {
    for mode in &modes.modes {
        assert!(
            mode.frequency_hz.is_finite() && mode.frequency_hz >= 0.0,
            "mode {}: {} Hz",
            mode.number,
            mode.frequency_hz
        );
        assert!(mode.generalized_mass.is_finite(), "mode {}", mode.number);
        for u in mode.displacement.values() {
            assert!(
                u.iter().all(|v| v.is_finite()),
                "mode {}: {u:?}",
                mode.number
            );
        }
        for r in mode.rotation.iter().flat_map(|r| r.values()) {
            assert!(
                r.iter().all(|v| v.is_finite()),
                "mode {}: {r:?}",
                mode.number
            );
        }
    }
}
