//! CalculiX end to end: a free–free closed box barge with transverse frames, written here, run
//! through `ccx`, imported. Skips (with a message) when ccx is not installed.

#[path = "common/barge.rs"]
mod barge;

use std::path::{Path, PathBuf};
use std::process::Command;

use barge::{Barge, dat_frequencies};
use wetmodes::bem::{self, Options, Solver};
use wetmodes::import::{self, ImportOptions, frd};
use wetmodes::model::{DryMode, Fluid, Mesh, Model};
use wetmodes::wet;

/// 20 m × 4 m × 3 m, the free surface z = 0 on the node line k = 2, frames every 5 m.
const BARGE: Barge = Barge {
    length: 20.0,
    breadth: 4.0,
    depth: 3.0,
    z_bottom: -2.0,
    divisions: [20, 4, 3],
    frame_every: 5,
};
const MODES: usize = 12;

/// Writes the deck into a fresh directory and runs ccx on it; `None` when ccx is missing.
fn run_ccx(tag: &str, barge: &Barge) -> Option<(PathBuf, barge::Deck)> {
    if Command::new("ccx").arg("-v").output().is_err() {
        eprintln!("SKIPPED: ccx (CalculiX) is not installed; apt-get install calculix-ccx");
        return None;
    }
    let dir = std::env::temp_dir().join(format!("wetmodes-import-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let deck = barge.deck(MODES);
    std::fs::write(dir.join("barge.inp"), &deck.text).unwrap();
    let out = Command::new("ccx")
        .args(["-i", "barge"])
        .current_dir(&dir)
        .env("OMP_NUM_THREADS", "1")
        .output()
        .expect("ccx runs");
    assert!(
        out.status.success() && dir.join("barge.frd").exists(),
        "ccx failed: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    Some((dir, deck))
}

fn options() -> ImportOptions {
    ImportOptions {
        wetted: Some("hull".to_string()),
        keep_rigid: true,
        ..ImportOptions::default()
    }
}

fn paths(dir: &Path) -> (PathBuf, PathBuf) {
    (dir.join("barge.inp"), dir.join("barge.frd"))
}

#[test]
fn frequencies_equal_the_dat_file_and_the_panels_that_are_the_fe_mesh_map_exactly() {
    let Some((dir, deck)) = run_ccx("identity", &BARGE) else {
        return;
    };
    let (inp, frd_path) = paths(&dir);
    let (model, summary) = import::import(&inp, &frd_path, &options()).expect("import");

    // Frequencies: the .dat prints 7 significant digits, the .frd 10 (elastic) or 6 (rigid,
    // E12.5): they agree to the .dat's last digit.
    let dat = dat_frequencies(&std::fs::read_to_string(dir.join("barge.dat")).unwrap());
    assert_eq!(dat.len(), MODES);
    assert_eq!(model.modes.len(), MODES);
    for (mode, f) in model.modes.iter().zip(&dat) {
        assert!(
            (mode.frequency_hz - f).abs() <= 1e-6 * f.abs() + 1e-9,
            "{}: .dat {f}",
            mode.name
        );
    }
    // Six rigid-body modes below 0.05 Hz, then elastic ones.
    assert!(
        dat[..6].iter().all(|&f| f < 0.05) && dat[6] > 1.0,
        "{dat:?}"
    );

    // The panel nodes are FE nodes (z = 0 is a node line): the mapped shapes are the FE
    // displacements, bit for bit, and the mapping distance is zero.
    let fe = frd::read(&frd_path).unwrap();
    assert_eq!(summary.max_distance, 0.0);
    for (node, x) in model.mesh.nodes.iter().enumerate() {
        let (&id, _) = deck
            .nodes
            .iter()
            .find(|(_, p)| *p == x)
            .unwrap_or_else(|| panic!("panel node {node} at {x:?} is no FE node"));
        for (mode, fe_mode) in model.modes.iter().zip(&fe.modes) {
            assert_eq!(mode.shape[node], fe_mode.displacement[&id], "node {id}");
        }
    }
    // The hull below z = 0: bottom 20·4, sides 2·20·2, ends 2·4·2 panels; deck dropped.
    assert_eq!(model.mesh.panels.len(), 80 + 80 + 16);
    assert!((summary.volume - 20.0 * 4.0 * 2.0).abs() < 1e-12 * 160.0);

    // Without --keep-rigid the six rigid-body modes are skipped and named in the summary.
    let (elastic, summary) = import::import(
        &inp,
        &frd_path,
        &ImportOptions {
            keep_rigid: false,
            ..options()
        },
    )
    .unwrap();
    assert_eq!(elastic.modes.len(), MODES - 6);
    assert_eq!(summary.skipped.len(), 6);
    assert!(
        elastic.modes[0].name.starts_with("FE mode 7 ("),
        "{}",
        elastic.modes[0].name
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn wet_frequencies_equal_those_of_the_same_structure_given_as_json() {
    let Some((dir, deck)) = run_ccx("json", &BARGE) else {
        return;
    };
    let (inp, frd_path) = paths(&dir);
    let opts = ImportOptions {
        keep_rigid: false,
        modes: Some("7-10".parse().unwrap()),
        ..options()
    };
    let (imported, _) = import::import(&inp, &frd_path, &opts).expect("import");

    // The same structure by hand: the hull's shells below z = 0 (numbered outward by the
    // generator), the FE displacements at their nodes, as a JSON model file.
    let fe = frd::read(&frd_path).unwrap();
    let below: Vec<&[u64; 4]> = deck
        .hull
        .iter()
        .map(|(_, q)| q)
        .filter(|q| q.iter().all(|n| deck.nodes[n][2] <= 0.0))
        .filter(|q| !q.iter().all(|n| deck.nodes[n][2] == 0.0))
        .collect();
    let mut ids: Vec<u64> = below.iter().flat_map(|q| q.iter().copied()).collect();
    ids.sort_unstable();
    ids.dedup();
    let index = |id: u64| ids.binary_search(&id).unwrap();
    let mesh = Mesh {
        nodes: ids.iter().map(|id| deck.nodes[id]).collect(),
        panels: below.iter().map(|q| q.map(index)).collect(),
    };
    let modes = fe.modes[6..10]
        .iter()
        .map(|m| DryMode {
            name: format!("FE mode {} ({:.3} Hz)", m.number, m.frequency_hz),
            frequency_hz: m.frequency_hz,
            generalized_mass: 1.0,
            shape: ids.iter().map(|id| m.displacement[id]).collect(),
        })
        .collect();
    let by_hand = Model::new(
        "by hand",
        "barge".to_string(),
        String::new(),
        Fluid {
            density: 1025.0,
            free_surface_z: Some(0.0),
        },
        mesh,
        modes,
    )
    .unwrap();
    let by_hand = Model::from_json(&by_hand.to_json(), "by hand").unwrap();

    let wet_hz = |model: &Model| {
        let added = bem::generalized_added_mass(
            model,
            &Options {
                solver: Solver::DenseLu,
                progress: None,
                steps: None,
                use_symmetry: false,
                ..Options::default()
            },
        )
        .unwrap();
        wet::analyze(
            &model.generalized_masses(),
            &model.generalized_stiffnesses(),
            &added.matrix,
        )
        .unwrap()
        .frequencies_hz
    };
    let (a, b) = (wet_hz(&imported), wet_hz(&by_hand));
    // The two differ only in node and panel order: round-off.
    for (fa, fb) in a.iter().zip(&b) {
        assert!(
            (fa - fb).abs() <= 1e-10 * fb,
            "imported {a:?}, by hand {b:?}"
        );
    }
    // Water lowers every frequency.
    for (wet, dry) in a.iter().zip(&imported.modes) {
        assert!(*wet < dry.frequency_hz);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_draught_between_node_lines_cuts_the_hull_and_maps_the_cut_nodes_from_their_edges() {
    let Some((dir, deck)) = run_ccx("cut", &BARGE) else {
        return;
    };
    let (inp, frd_path) = paths(&dir);
    let z = -0.37;
    let (model, summary) = import::import(
        &inp,
        &frd_path,
        &ImportOptions {
            free_surface_z: z,
            ..options()
        },
    )
    .expect("import");
    assert!((summary.volume - 80.0 * (z + 2.0)).abs() <= 1e-10 * 80.0 * (z + 2.0));
    // A waterline node on a vertical FE edge between nodes a (z = −1) and b (z = 0) takes the
    // linear interpolation of their displacements.
    let fe = frd::read(&frd_path).unwrap();
    let t = (z + 1.0) / 1.0;
    let mut waterline = 0;
    for (node, x) in model.mesh.nodes.iter().enumerate() {
        if x[2] != z {
            assert!(x[2] < z, "node {node} above the free surface");
            continue;
        }
        waterline += 1;
        let below = [x[0], x[1], -1.0];
        let above = [x[0], x[1], 0.0];
        let id = |p: [f64; 3]| *deck.nodes.iter().find(|(_, q)| **q == p).unwrap().0;
        let (a, b) = (id(below), id(above));
        for (mode, fe_mode) in model.modes.iter().zip(&fe.modes) {
            let (ua, ub) = (fe_mode.displacement[&a], fe_mode.displacement[&b]);
            for k in 0..3 {
                let expected = ua[k] + t * (ub[k] - ua[k]);
                assert!(
                    (mode.shape[node][k] - expected).abs() <= 1e-12 * (ua[k].abs() + ub[k].abs()),
                    "node {node}"
                );
            }
        }
    }
    // The waterline of the 20 × 4 grid: 2·(20 + 4) nodes.
    assert_eq!(waterline, 48);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_same_barge_in_mm_and_t_imports_to_the_same_model_in_si() {
    // The deck in the mm–t–s system (E in N/mm², ρ in t/mm³, plates in mm).
    let mm = Barge {
        length: 20_000.0,
        breadth: 4_000.0,
        depth: 3_000.0,
        z_bottom: -2_000.0,
        ..BARGE
    };
    let Some((si_dir, _)) = run_ccx("si", &BARGE) else {
        return;
    };
    let deck = mm.deck(MODES).text;
    let deck = deck
        .replace("2.1e11, 0.3", "2.1e5, 0.3")
        .replace("\n7850.\n", "\n7.85e-9\n")
        .replace("\n0.02\n", "\n20.\n");
    let mm_dir = std::env::temp_dir().join(format!("wetmodes-import-mm-{}", std::process::id()));
    std::fs::create_dir_all(&mm_dir).unwrap();
    std::fs::write(mm_dir.join("barge.inp"), deck).unwrap();
    let status = Command::new("ccx")
        .args(["-i", "barge"])
        .current_dir(&mm_dir)
        .env("OMP_NUM_THREADS", "1")
        .output()
        .unwrap()
        .status;
    assert!(status.success());
    let modes = Some("7-10".parse().unwrap());
    let (si_inp, si_frd) = paths(&si_dir);
    let (si, _) = import::import(&si_inp, &si_frd, &ImportOptions { modes, ..options() }).unwrap();
    let (mm_inp, mm_frd) = paths(&mm_dir);
    let (from_mm, summary) = import::import(
        &mm_inp,
        &mm_frd,
        &ImportOptions {
            modes,
            length_unit: import::LengthUnit::Mm,
            mass_unit: import::MassUnit::T,
            ..options()
        },
    )
    .unwrap();
    assert!((summary.volume - 160.0).abs() < 1e-9);
    assert_eq!(from_mm.mesh.panels, si.mesh.panels);
    for (a, b) in from_mm.mesh.nodes.iter().zip(&si.mesh.nodes) {
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() < 1e-12 * 20.0);
        }
    }
    // φᵀMφ = 1 t·mm² = 1e-3 kg·m²; the same physical modes, so the same wet frequencies. The
    // .frd keeps 6 digits of each displacement and 10 of each frequency: agreement to 1e-5.
    let wet_hz = |model: &Model| {
        let added = bem::generalized_added_mass(model, &Options::default()).unwrap();
        wet::analyze(
            &model.generalized_masses(),
            &model.generalized_stiffnesses(),
            &added.matrix,
        )
        .unwrap()
        .frequencies_hz
    };
    for mode in &from_mm.modes {
        assert!((mode.generalized_mass - 1e-3).abs() < 1e-18);
    }
    let (a, b) = (wet_hz(&from_mm), wet_hz(&si));
    eprintln!("wet Hz from mm–t {a:?}, from m–kg {b:?}");
    for (fa, fb) in a.iter().zip(&b) {
        assert!((fa - fb).abs() <= 1e-5 * fb, "{a:?} vs {b:?}");
    }
    assert!(
        from_mm
            .description
            .contains("mm and t converted to m and kg")
    );
    std::fs::remove_dir_all(&si_dir).ok();
    std::fs::remove_dir_all(&mm_dir).ok();
}

/// `--point NAME=NODE,radius=R` on an imported FE model: the point's rotation in each of the six
/// rigid FE modes is the structure's rigid rotation ω (the least-squares rigid fit over every
/// FE node), at a bilge corner of the barge (a one-sided 3-D patch of bottom, side and end) and
/// at the side plating where a frame meets it; and a patch too small for a rotation is a typed
/// error naming the point.
///
/// Tolerance: θ is linear in the translations and exact for a rigid motion, so θ − ω is the
/// patch's spider of the residuals e_i of the global rigid fit (ccx's modes are rigid to the
/// `.frd`'s six digits: asserted below 2e-5 of the largest displacement), bounded by
/// ‖J⁻¹‖ Σ |r_i| |e_i| over the patch (J its polar inertia, r_i the arms); that bound is the
/// tolerance, and it is asserted to be small against |ω| so that the test can fail. Measured:
/// errors 0.4–2.8e-9 rad against |ω| of 4.8e-5 to 1.7e-3 rad, 1.3 to 7 times inside the bound
/// (patches of 7 and 6 nodes).
#[test]
fn a_points_spider_gives_the_rigid_rotation_of_the_rigid_fe_modes() {
    use wetmodes::import::NamedPoint;
    use wetmodes::import::spider::{self, Spider, SpiderError};
    let Some((dir, deck)) = run_ccx("spider", &BARGE) else {
        return;
    };
    let (inp, frd_path) = paths(&dir);
    let node_at = |x: [f64; 3]| *deck.nodes.iter().find(|(_, p)| **p == x).unwrap().0;
    let points = [
        ("bilge", node_at([20.0, -2.0, -2.0]), 1.5),
        ("side", node_at([10.0, 2.0, 0.0]), 1.2),
    ];
    let opts = ImportOptions {
        points: points
            .iter()
            .map(|&(name, node, radius)| NamedPoint {
                name: name.to_string(),
                node,
                radius: Some(radius),
            })
            .collect(),
        ..options()
    };
    let (model, _) = import::import(&inp, &frd_path, &opts).expect("import");
    let (fe, _) = import::read_mesh(&inp).unwrap();
    let results = frd::read(&frd_path).unwrap();
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let norm = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let centroid =
        |x: &[[f64; 3]]| [0, 1, 2].map(|c| x.iter().map(|p| p[c]).sum::<f64>() / x.len() as f64);
    let ids: Vec<u64> = deck.nodes.keys().copied().collect();
    let x: Vec<[f64; 3]> = deck.nodes.values().copied().collect();
    let whole = Spider::new("every FE node", &x).unwrap();
    let c = centroid(&x);
    for (k, mode) in results.modes.iter().take(6).enumerate() {
        assert!(mode.frequency_hz < 0.05, "FE mode {} is rigid", mode.number);
        let u: Vec<[f64; 3]> = ids.iter().map(|id| mode.displacement[id]).collect();
        let omega = whole.rotation(&u).unwrap();
        let mean = centroid(&u);
        let residual: std::collections::HashMap<u64, f64> = ids
            .iter()
            .zip(&x)
            .zip(&u)
            .map(|((&id, &p), &v)| (id, norm(sub(sub(v, mean), cross(omega, sub(p, c))))))
            .collect();
        let peak = u.iter().map(|&v| norm(v)).fold(0.0, f64::max);
        let worst = residual.values().copied().fold(0.0, f64::max);
        assert!(worst < 2e-5 * peak, "FE mode {} is not rigid", mode.number);
        for (p, &(name, node, radius)) in points.iter().enumerate() {
            let patch = spider::patch_nodes(&fe, node, radius);
            let px: Vec<[f64; 3]> = patch.iter().map(|&id| fe.position(id).unwrap()).collect();
            let pc = centroid(&px);
            let mut j = nalgebra::Matrix3::<f64>::zeros();
            for q in &px {
                let r = nalgebra::Vector3::from(sub(*q, pc));
                j += nalgebra::Matrix3::identity() * r.norm_squared() - r * r.transpose();
            }
            let smallest = j.symmetric_eigenvalues().min();
            let leak: f64 = patch
                .iter()
                .zip(&px)
                .map(|(id, q)| norm(sub(*q, pc)) * residual[id])
                .sum();
            let tolerance = leak / smallest;
            let theta = model.points[p].rotation.as_ref().unwrap()[k];
            let error = norm(sub(theta, omega));
            eprintln!(
                "FE mode {} at {name} ({} nodes): |ω| = {:.3e}, error {error:.2e}, tolerance \
                 {tolerance:.2e}",
                mode.number,
                patch.len(),
                norm(omega)
            );
            assert!(
                tolerance < 1e-3 * norm(omega),
                "{name}: a bound that cannot fail"
            );
            assert!(
                error <= tolerance,
                "FE mode {} at {name}: {theta:?} vs {omega:?}",
                mode.number
            );
        }
    }

    // A radius below the node spacing leaves the node alone: no rotation, a typed error.
    let tiny = node_at([10.0, 2.0, 0.0]);
    let error = import::import(
        &inp,
        &frd_path,
        &ImportOptions {
            points: vec![NamedPoint {
                name: "tiny".to_string(),
                node: tiny,
                radius: Some(0.1),
            }],
            ..options()
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            error,
            import::ImportError::PointRotation(SpiderError::TooFewNodes { nodes: 1, .. })
        ),
        "{error}"
    );
    let message = error.to_string();
    assert!(
        message.starts_with(&format!(
            "--point tiny={tiny},radius=0.1: the patch of 1 shell node"
        )),
        "{message}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
