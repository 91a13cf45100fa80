//! The bundled shell FE data equals what the generator and ccx produce: the coarse full-load
//! deck regenerated, solved by ccx and extracted as build/regenerate-container-ship.sh does,
//! against the bundled fingerprint of that deck (data/fingerprint-full-load-coarse.txt: every
//! FE mode's frequency and character, the kept modes' displacements and rotations at the named
//! points).
//! Skips (with a message) when ccx is not installed; .ci/run installs it. One condition only:
//! the coarse ccx run is ~45 s of CPU (1 thread), the ballast deck comes from the same
//! generator.

use std::path::PathBuf;
use std::process::Command;

use wetmodes::example::container_ship::shell::{self, ShellDensity};
use wetmodes::example::container_ship::shell_data::ShellData;
use wetmodes::example::container_ship::{Condition, dry_modes::MODE_COUNT};
use wetmodes::import;

/// Relative tolerance of a frequency: two units in the sixth significant digit ccx prints
/// (`E12.5`). A rerun on the machine that made the bundle gives the same digits (measured:
/// every difference 0); another build or thread count of ccx may round the last digit the
/// other way.
const FREQUENCY_TOLERANCE: f64 = 2e-5;
/// Tolerance of a displacement at a point, relative to the mode's largest point displacement:
/// ten units in the sixth digit, for the eigenvector's round-off beside the print's.
const DISPLACEMENT_TOLERANCE: f64 = 1e-4;
/// Tolerance of a character share (shares of the squared displacement, summed over all nodes
/// from six-digit values).
const SHARE_TOLERANCE: f64 = 1e-4;

#[test]
fn coarse_full_load_regenerates_the_bundled_fingerprint() {
    if Command::new("ccx").arg("-v").output().is_err() {
        eprintln!("SKIPPED: ccx (CalculiX) is not installed; apt-get install calculix-ccx");
        return;
    }
    let condition = Condition::FullLoad;
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("container_ship_regenerate");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let deck = shell::deck(condition, ShellDensity::Coarse).unwrap();
    let inp = dir.join("ship.inp");
    std::fs::write(&inp, &deck.text).unwrap();
    let out = Command::new("ccx")
        .args(["-i", "ship"])
        .current_dir(&dir)
        .env("OMP_NUM_THREADS", "1")
        .output()
        .expect("ccx runs");
    assert!(
        out.status.success(),
        "ccx failed: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    let (fe, _) = import::read_mesh(&inp).unwrap();
    let modes = import::read_modes(&dir.join("ship.frd")).unwrap();
    let data = ShellData::extract(condition, ShellDensity::Coarse, &deck, &fe, &modes).unwrap();
    let ours = data.fingerprint(&deck.points);
    let bundled = ShellData::bundled_fingerprint(condition).unwrap();
    assert_eq!(
        ours.deck_sha256, bundled.deck_sha256,
        "the generator's coarse deck changed since the bundle: run build/regenerate-container-ship.sh"
    );
    assert_eq!(ours.nodes, bundled.nodes);
    assert_eq!(ours.modes.len(), bundled.modes.len());
    for (a, b) in ours.modes.iter().zip(&bundled.modes) {
        assert_eq!(a.number, b.number);
        if b.frequency_hz < 0.05 {
            // Rigid-body modes: ccx's eigenvalues of the singular K are round-off (~1e-5 Hz).
            assert!(a.frequency_hz < 0.05, "FE mode {}: {a:?}", a.number);
            continue;
        }
        let df = (a.frequency_hz / b.frequency_hz - 1.0).abs();
        assert!(
            df <= FREQUENCY_TOLERANCE,
            "FE mode {}: {} Hz vs bundled {} Hz",
            a.number,
            a.frequency_hz,
            b.frequency_hz
        );
        let (ca, cb) = (&a.character, &b.character);
        for (x, y) in [
            (ca.lateral, cb.lateral),
            (ca.vertical, cb.vertical),
            (ca.twist, cb.twist),
            (ca.distortion, cb.distortion),
            (ca.axial, cb.axial),
        ] {
            assert!(
                (x - y).abs() <= SHARE_TOLERANCE,
                "FE mode {}: {ca:?} vs {cb:?}",
                a.number
            );
        }
    }
    let kept = |d: &ShellData| -> Vec<u32> {
        d.report(MODE_COUNT)
            .into_iter()
            .filter(|k| k.name.is_some())
            .map(|k| k.number)
            .collect()
    };
    assert_eq!(kept(&ours), kept(&bundled));
    assert_eq!(ours.displacements.len(), bundled.displacements.len());
    assert_eq!(ours.patch_radius, bundled.patch_radius);
    assert_eq!(ours.points.len(), bundled.points.len());
    for (pa, pb) in ours.points.iter().zip(&bundled.points) {
        assert_eq!(
            (&pa.name, pa.node, pa.patch_nodes),
            (&pb.name, pb.node, pb.patch_nodes)
        );
    }
    for (k, ((ma, ua), (mb, ub))) in ours
        .displacements
        .iter()
        .zip(&bundled.displacements)
        .enumerate()
    {
        assert_eq!(ma, mb);
        let peak = ub.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
        // An eigenvector's sign is arbitrary: compare with the sign that fits.
        let dot: f64 = ua
            .iter()
            .flatten()
            .zip(ub.iter().flatten())
            .map(|(x, y)| x * y)
            .sum();
        let sign = dot.signum();
        for (x, y) in ua.iter().flatten().zip(ub.iter().flatten()) {
            assert!(
                (sign * x - y).abs() <= DISPLACEMENT_TOLERANCE * peak,
                "FE mode {ma}: {x} vs bundled {y} (largest {peak})"
            );
        }
        // The points' rotations (the spider of the .frd's displacements on each patch), with
        // the same sign and the same relative tolerance.
        let peak = bundled
            .points
            .iter()
            .flat_map(|p| p.rotations[k])
            .fold(0.0f64, |m, x| m.max(x.abs()));
        for (pa, pb) in ours.points.iter().zip(&bundled.points) {
            for (x, y) in pa.rotations[k].iter().zip(&pb.rotations[k]) {
                assert!(
                    (sign * x - y).abs() <= DISPLACEMENT_TOLERANCE * peak,
                    "FE mode {ma} at {}: rotation {x} vs bundled {y} (largest {peak})",
                    pa.name
                );
            }
        }
    }
}
