//! The FMU's win64 DLL (build/fmu-library.sh's cross build) under wine, against its Linux
//! library: `wetmodes fmu` writes one FMU with both binaries; a small C master
//! (tests/fmi_master.c) is compiled with mingw-w64 and with gcc; the Windows master runs
//! `binaries/win64/<id>.dll` under wine, the Linux one `binaries/linux64/<id>.so`, each through
//! instantiate, setup, initialization, 200 steps with a force input and terminate; their printed
//! outputs must agree. The same for the FMI 3.0 archive (`--fmi-version 3`, the same DLL as
//! `binaries/x86_64-windows/<id>.dll`) with the FMI 3.0 master tests/fmi3_master.c.
//!
//! Needs x86_64-w64-mingw32-gcc, gcc, wine64 and the DLL (build/test.sh makes it; .ci/run installs
//! the toolchain). Without them the test is skipped with a message; under CI (CI=true) that is a
//! failure.

use std::path::{Path, PathBuf};
use std::process::Command;

use wetmodes::example::bodies::floating_hemisphere_model;
use wetmodes::fmi::bem_options::BemOptions;
use wetmodes::fmi::resources::{OPTIONS_FILE, guid};

/// Agreement of the two libraries, relative to each output's largest magnitude over the run.
/// Both run the same Rust code; they may differ in the C runtime's libm (glibc against
/// mingw-w64's: exp, sin, cos, sqrt in the BEM and the step) and in code generation for the two
/// targets. Measured (2026-12-16, this model, 200 steps): all 1800 values bit for bit equal. The
/// tolerance leaves room for last-bit libm differences carried through the BEM solve and the
/// steps (10⁴ ulps), far below any physical meaning of the outputs.
const TOLERANCE: f64 = 1e-12;

const STEPS: usize = 200;
const DT: f64 = 0.01;

fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// Skips the test (or fails it under CI) with `why`.
fn skip(why: &str) {
    assert!(!in_ci(), "CI must run the win64 test: {why}");
    println!("skipped: {why}");
}

fn found(program: &str) -> bool {
    Command::new(program)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// wine64 as Debian installs it: on PATH with the `wine` package, else in /usr/lib/wine.
fn wine() -> Option<PathBuf> {
    if found("wine64") {
        return Some(PathBuf::from("wine64"));
    }
    let path = PathBuf::from("/usr/lib/wine/wine64");
    path.is_file().then_some(path)
}

/// A path as Windows programs under wine see it (drive Z: is the root of the file system).
fn windows_path(path: &Path) -> String {
    format!("Z:{}", path.display()).replace('/', "\\")
}

/// Compiles tests/wine_bcryptprimitives.c into `dir`/bcryptprimitives.dll.
fn wine_bcryptprimitives(dir: &Path) {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/wine_bcryptprimitives.c");
    run(Command::new("x86_64-w64-mingw32-gcc")
        .args(["-shared", "-O1", "-Wall", "-Wextra", "-Werror", "-o"])
        .arg(dir.join("bcryptprimitives.dll"))
        .arg(source)
        .arg("-ladvapi32"));
}

fn run(command: &mut Command) -> String {
    let out = command.output().expect("the program starts");
    assert!(
        out.status.success(),
        "{command:?} failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The master's output as (time or value reference line label, value), in order.
fn values(output: &str) -> Vec<(String, f64)> {
    output
        .lines()
        .map(|line| {
            let (label, value) = line.rsplit_once(' ').expect("label value");
            (label.to_string(), value.parse().expect("a number"))
        })
        .collect()
}

/// What differs between the FMI 2.0 and the FMI 3.0 run: the archive's folders, the master,
/// the resource argument, and the label of p[1] in the master's output.
struct Version {
    /// `--fmi-version`.
    number: &'static str,
    linux_folder: &'static str,
    windows_folder: &'static str,
    master: &'static str,
    /// FMI 2.0 takes a file URI of resources/, FMI 3.0 its native path.
    uri: bool,
    p1_label: &'static str,
}

const FMI2: Version = Version {
    number: "2",
    linux_folder: "linux64",
    windows_folder: "win64",
    master: "fmi_master",
    uri: true,
    p1_label: "vr 2",
};

/// The same DLL as FMI 2.0's: it exports the fmi3 functions too.
const FMI3: Version = Version {
    number: "3",
    linux_folder: "x86_64-linux",
    windows_folder: "x86_64-windows",
    master: "fmi3_master",
    uri: false,
    p1_label: "vr 2 1",
};

#[test]
fn the_win64_dll_under_wine_steps_like_the_linux_library() {
    under_wine_like_linux(&FMI2);
}

#[test]
fn the_fmi3_archive_s_win64_dll_under_wine_steps_like_the_linux_library() {
    under_wine_like_linux(&FMI3);
}

fn under_wine_like_linux(version: &Version) {
    let exe = PathBuf::from(env!("CARGO_BIN_EXE_wetmodes"));
    let fmu_folder = exe.parent().unwrap().join("fmu");
    let dll = fmu_folder.join("wetmodes.dll");
    let so = fmu_folder.join("libwetmodes.so");
    for (file, why) in [
        (&dll, "build/fmu-library.sh makes it"),
        (&so, "build/fmu-library.sh makes it"),
    ] {
        if !file.is_file() {
            return skip(&format!("no {} ({why})", file.display()));
        }
    }
    for program in ["gcc", "x86_64-w64-mingw32-gcc"] {
        if !found(program) {
            return skip(&format!("no {program}"));
        }
    }
    let Some(wine) = wine() else {
        return skip("no wine64 (Debian: wine64)");
    };

    let dir = std::env::temp_dir().join(format!(
        "wetmodes-win64-fmi{}-{}",
        version.number,
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let model = floating_hemisphere_model(2.0, 4, &[(1, 0.8, 5000.0), (3, 2.1, 3000.0)]).unwrap();
    let json = model.to_json();
    let model_file = dir.join("hull.json");
    std::fs::write(&model_file, &json).unwrap();

    // The FMU as a user writes it: the distribution library given, the DLL picked up by default
    // (build/fmu-library.sh builds it after the library, so it is not older).
    let fmu = dir.join("hull.fmu");
    let out = Command::new(&exe)
        .arg("fmu")
        .arg(&model_file)
        .arg("-o")
        .arg(&fmu)
        .arg("--library")
        .arg(&so)
        .args(["--fmi-version", version.number])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("win64 DLL"), "{stderr}");

    let unpacked = dir.join("hull");
    let mut archive = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
    archive.extract(&unpacked).unwrap();
    let fmu_dll = unpacked.join(format!("binaries/{}/hull.dll", version.windows_folder));
    let fmu_so = unpacked.join(format!("binaries/{}/hull.so", version.linux_folder));
    assert_eq!(
        std::fs::read(&fmu_dll).unwrap(),
        std::fs::read(&dll).unwrap()
    );
    let resources = unpacked.join("resources");
    let options = std::fs::read(resources.join(OPTIONS_FILE)).unwrap();
    let guid = guid(json.as_bytes(), &options, None);

    let master_c =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/{}.c", version.master));
    let linux_master = dir.join(version.master);
    let windows_master = dir.join(format!("{}.exe", version.master));
    for (compiler, output, libs) in [
        ("gcc", &linux_master, &["-ldl", "-lm"][..]),
        ("x86_64-w64-mingw32-gcc", &windows_master, &["-lm"][..]),
    ] {
        run(Command::new(compiler)
            .args(["-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-o"])
            .arg(output)
            .arg(&master_c)
            .args(libs));
    }
    // Wine 8 lacks bcryptprimitives.dll, which Rust's std on Windows 10+ imports: a stand-in
    // beside the master (tests/wine_bcryptprimitives.c; real Windows has its own).
    wine_bcryptprimitives(&dir);
    let (steps, dt) = (STEPS.to_string(), DT.to_string());
    let (linux_resources, windows_resources) = if version.uri {
        (
            format!("file://{}", resources.display()),
            format!("file:///{}", windows_path(&resources).replace('\\', "/")),
        )
    } else {
        (
            format!("{}/", resources.display()),
            format!("{}\\", windows_path(&resources)),
        )
    };
    let linux = run(Command::new(&linux_master)
        .arg(&fmu_so)
        .arg(linux_resources)
        .args([guid.as_str(), "2", steps.as_str(), dt.as_str()]));
    // A wine prefix of the test's own in target/ (made on first use, ~10 s; kept for next time).
    let prefix = exe.parent().unwrap().join("wine-prefix");
    let windows = run(Command::new(&wine)
        .env("WINEPREFIX", &prefix)
        .env("WINEDEBUG", "-all")
        .arg(&windows_master)
        .arg(windows_path(&fmu_dll))
        .arg(windows_resources)
        .args([guid.as_str(), "2", steps.as_str(), dt.as_str()]));

    let (linux, windows) = (values(&linux), values(&windows));
    // 200 steps × (a time line + 6 state outputs + 2 wet frequencies), in either version.
    assert_eq!(linux.len(), STEPS * 9);
    assert_eq!(windows.len(), linux.len());
    let mut scale = std::collections::HashMap::<&str, f64>::new();
    for (label, v) in &linux {
        let s = scale.entry(label.as_str()).or_default();
        *s = s.max(v.abs());
    }
    let mut worst = 0.0_f64;
    for ((label, a), (other, b)) in linux.iter().zip(&windows) {
        assert_eq!(label, other);
        assert!(a.is_finite() && b.is_finite(), "{label}: {a} {b}");
        let s = scale[label.as_str()].max(f64::MIN_POSITIVE);
        worst = worst.max((a - b).abs() / s);
    }
    // The motion must be real, not two runs at rest that agree trivially.
    let p1 = scale[version.p1_label];
    assert!(p1 > 1e-6, "p[1] stays at {p1}");
    println!(
        "FMI {}.0: {} under wine against {}: {} values, largest difference {worst:.3e} of \
         each output's range",
        version.number,
        version.windows_folder,
        version.linux_folder,
        linux.len()
    );
    assert!(worst <= TOLERANCE, "largest difference {worst:e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_fmu_holds_the_dll_as_binaries_win64_id_dll_and_only_when_given() {
    let dir = std::env::temp_dir().join(format!("wetmodes-win64-entries-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = floating_hemisphere_model(2.0, 2, &[(1, 0.8, 5000.0)]).unwrap();
    let model_file = dir.join("m.json");
    std::fs::write(&model_file, model.to_json()).unwrap();
    // Stand-ins for the two libraries: the packaging copies bytes, it does not load them.
    let (so, dll) = (dir.join("lib.so"), dir.join("lib.dll"));
    std::fs::write(&so, b"linux library").unwrap();
    std::fs::write(&dll, b"windows library").unwrap();
    let entries = |fmu: &Path| {
        let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap()).unwrap();
        let mut names: Vec<(String, Vec<u8>)> = Vec::new();
        for i in 0..archive.len() {
            let mut file = archive.by_index(i).unwrap();
            let mut bytes = Vec::new();
            std::io::Read::read_to_end(&mut file, &mut bytes).unwrap();
            names.push((file.name().unwrap().to_string(), bytes));
        }
        names
    };
    let both = dir.join("both.fmu");
    wetmodes::packaging::write_fmu_for_platforms(
        wetmodes::packaging::FmiVersion::Fmi2,
        &model_file,
        &both,
        "hull_1",
        &so,
        Some(&dll),
        &BemOptions::default(),
    )
    .unwrap();
    let names = entries(&both);
    let find = |name: &str| {
        names
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, b)| b.clone())
    };
    assert_eq!(
        find("binaries/win64/hull_1.dll").unwrap(),
        b"windows library"
    );
    assert_eq!(
        find("binaries/linux64/hull_1.so").unwrap(),
        b"linux library"
    );
    let linux_only = dir.join("linux.fmu");
    wetmodes::packaging::write_fmu(
        wetmodes::packaging::FmiVersion::Fmi2,
        &model_file,
        &linux_only,
        "hull_1",
        &so,
    )
    .unwrap();
    assert!(
        entries(&linux_only)
            .iter()
            .all(|(n, _)| !n.starts_with("binaries/win64"))
    );
    // A DLL that cannot be read is an error naming it, not an FMU without it.
    let missing = dir.join("missing.dll");
    let error = wetmodes::packaging::write_fmu_for_platforms(
        wetmodes::packaging::FmiVersion::Fmi2,
        &model_file,
        &dir.join("bad.fmu"),
        "hull_1",
        &so,
        Some(&missing),
        &BemOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(error.contains("missing.dll"), "{error}");
    std::fs::remove_dir_all(&dir).ok();
}
