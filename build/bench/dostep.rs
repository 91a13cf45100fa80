//! Benchmark of the FMU's C interface, in-process (not a test: it measures, it does not assert).
//!
//! 1. The cost of one fmi2DoStep (fixed step, constant force) for M = 12 and M = 24 modes, and
//!    with the force and its derivative set before every step (a coupled co-simulation).
//!    With the 5 points of the bundled container ship (12 modes, coarse mesh: the step's cost
//!    does not depend on the mesh): without inputs set, with all 30 point forces and moments
//!    set before every step, and with their derivatives too.
//! 2. The time from fmi2Instantiate to the end of fmi2ExitInitializationMode (BEM + wet modes)
//!    for the model file named by `WETMODES_BENCH_MODEL` (the bundled container ship, see
//!    build/package-example.sh), or else for a floating hemisphere of the paper's size
//!    (10 800 panels, 12 modes); once for a first instance and once with the added mass cached;
//!    then for the same FMU baked (`wetmodes fmu --bake`: resources/added_mass.json), whose
//!    initialization reads A instead of running the BEM.
//!
//! Run: `cargo bench --bench dostep`.

use std::ffi::{CString, c_void};
use std::path::{Path, PathBuf};
use std::ptr::null_mut;
use std::time::Instant;

use wetmodes::baked::BakedAddedMass;
use wetmodes::example::bodies::floating_hemisphere_model;
use wetmodes::example::container_ship::{self, Condition, MeshDensity};
use wetmodes::fmi::bem_options::BemOptions;
use wetmodes::fmi::resources::{BAKED_FILE, OPTIONS_FILE, guid};
use wetmodes::fmi::variables::{Causality, Layout, Variable};
use wetmodes::fmi2::types::{CallbackFunctions, Status};
use wetmodes::fmi2::*;

/// Writes `bytes` as resources/model.json, with the default BEM options, under a fresh temporary
/// folder; returns the URI.
fn resources(tag: &str, bytes: &[u8]) -> (PathBuf, String) {
    let dir = std::env::temp_dir().join(format!("wetmodes-bench-{tag}-{}", std::process::id()));
    let res = dir.join("resources");
    std::fs::create_dir_all(&res).expect("temporary folder");
    std::fs::write(res.join("model.json"), bytes).expect("model file");
    std::fs::write(res.join(OPTIONS_FILE), default_options()).expect("options file");
    (dir, format!("file://{}", res.display()))
}

/// Instantiates and initializes; returns the instance and the seconds it took.
fn start(bytes: &[u8], uri: &str) -> (Component, f64) {
    start_with(&guid(bytes, default_options().as_bytes(), None), uri)
}

/// The text of the default BEM options, as [`resources`] writes them.
fn default_options() -> String {
    BemOptions::default().to_json()
}

/// [`start`] with the guid given (a baked FMU's).
fn start_with(guid: &str, uri: &str) -> (Component, f64) {
    let name = CString::new("bench").unwrap();
    let g = CString::new(guid).unwrap();
    let u = CString::new(uri).unwrap();
    let callbacks = CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut::<c_void>(),
    };
    let t0 = Instant::now();
    // SAFETY: valid C strings and callbacks; the instance is used by this thread only.
    unsafe {
        let c = fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), u.as_ptr(), &callbacks, 0, 0);
        assert!(!c.is_null(), "instantiation failed");
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        (c, t0.elapsed().as_secs_f64())
    }
}

/// Mesh divisions of the hemisphere: 3·n² panels.
const DIVISIONS: usize = 8;

fn hemisphere(modes: usize) -> Vec<u8> {
    // Radial modes P1, P3, …; a large generalized mass keeps a + A well conditioned even where
    // the coarse mesh resolves the high-order shapes poorly.
    let spec: Vec<(usize, f64, f64)> = (0..modes)
        .map(|r| (2 * r + 1, 0.5 + 0.25 * r as f64, 1.0e7))
        .collect();
    floating_hemisphere_model(5.0, DIVISIONS, &spec)
        .expect("valid hemisphere")
        .to_json()
        .into_bytes()
}

fn bench_dostep(modes: usize) {
    let bytes = hemisphere(modes);
    let (dir, uri) = resources(&format!("m{modes}"), &bytes);
    let (c, init) = start(&bytes, &uri);
    let layout = Layout::new(modes);
    let forces: Vec<u32> = (0..modes)
        .map(|i| layout.value_reference(Variable::Force(i)))
        .collect();
    let values: Vec<f64> = (0..modes).map(|i| 1.0e3 * (i as f64 + 1.0)).collect();
    let orders = vec![1; modes];
    let h = 0.01;
    let n = 200_000;
    // SAFETY: c is live; arrays have `modes` elements.
    unsafe {
        assert_eq!(
            fmi2SetReal(c, forces.as_ptr(), modes, values.as_ptr()),
            Status::Ok
        );
        // Warm-up: propagators for h computed and cached.
        assert_eq!(fmi2DoStep(c, 0.0, h, 1), Status::Ok);
        let t0 = Instant::now();
        for k in 1..=n {
            fmi2DoStep(c, k as f64 * h, h, 1);
        }
        let fixed = t0.elapsed().as_secs_f64() / n as f64;
        let t0 = Instant::now();
        let base = (n + 1) as f64 * h;
        for k in 0..n {
            fmi2SetReal(c, forces.as_ptr(), modes, values.as_ptr());
            fmi2SetRealInputDerivatives(
                c,
                forces.as_ptr(),
                modes,
                orders.as_ptr(),
                values.as_ptr(),
            );
            fmi2DoStep(c, base + k as f64 * h, h, 1);
        }
        let coupled = t0.elapsed().as_secs_f64() / n as f64;
        println!(
            "M = {modes:2}: fmi2DoStep {:.0} ns (fixed step, inputs unchanged); \
             SetReal + SetRealInputDerivatives + DoStep {:.0} ns; \
             Instantiate..ExitInitializationMode {init:.3} s ({} panels)",
            fixed * 1e9,
            coupled * 1e9,
            3 * DIVISIONS * DIVISIONS
        );
        fmi2FreeInstance(c);
    }
    let _ = std::fs::remove_dir_all(dir);
}

fn bench_points() {
    let model =
        container_ship::generate(Condition::FullLoad, MeshDensity::Coarse).expect("the ship");
    let bytes = model.to_json().into_bytes();
    let (dir, uri) = resources("points", &bytes);
    let (c, init) = start(&bytes, &uri);
    let layout = Layout::with_points(model.mode_count(), &model.points);
    let loads: Vec<u32> = layout
        .variables()
        .filter(|v| matches!(v, Variable::Point { .. }) && v.causality() == Causality::Input)
        .map(|v| layout.value_reference(v))
        .collect();
    let k = loads.len();
    let values: Vec<f64> = (0..k).map(|i| 1.0e3 * (i as f64 + 1.0)).collect();
    let orders = vec![1; k];
    let h = 0.01;
    let n = 200_000;
    // The mean over n steps, and the best mean of a batch of 1000: a loaded machine only ever
    // adds time (preemption, cache misses after a switch), so the best batch is the figure
    // closest to the step's own cost, the mean what a loaded machine gives.
    let time = |body: &mut dyn FnMut(f64)| {
        let batch = 1000;
        let mut best = f64::INFINITY;
        let t0 = Instant::now();
        for _ in 0..n / batch {
            let b0 = Instant::now();
            for _ in 0..batch {
                body(h);
            }
            best = best.min(b0.elapsed().as_secs_f64() / batch as f64);
        }
        (t0.elapsed().as_secs_f64() / n as f64, best)
    };
    let mut t = 0.0;
    // SAFETY: c is live; arrays have `k` elements.
    unsafe {
        // Warm-up: propagators for h computed and cached.
        assert_eq!(fmi2DoStep(c, t, h, 1), Status::Ok);
        t += h;
        let fixed = time(&mut |h| {
            fmi2DoStep(c, t, h, 1);
            t += h;
        });
        let set = time(&mut |h| {
            fmi2SetReal(c, loads.as_ptr(), k, values.as_ptr());
            fmi2DoStep(c, t, h, 1);
            t += h;
        });
        let ramped = time(&mut |h| {
            fmi2SetReal(c, loads.as_ptr(), k, values.as_ptr());
            fmi2SetRealInputDerivatives(c, loads.as_ptr(), k, orders.as_ptr(), values.as_ptr());
            fmi2DoStep(c, t, h, 1);
            t += h;
        });
        assert_eq!(fmi2DoStep(c, t, h, 1), Status::Ok, "the runs ended well");
        println!(
            "container ship, M = {} modes, {} points ({k} point loads), mean (best batch of \
             1000): fmi2DoStep {:.0} ns ({:.0}) (no inputs set); SetReal of the {k} point loads \
             + DoStep {:.0} ns ({:.0}); with SetRealInputDerivatives too {:.0} ns ({:.0}); \
             Instantiate..ExitInitializationMode {init:.3} s ({} panels)",
            model.mode_count(),
            model.points.len(),
            fixed.0 * 1e9,
            fixed.1 * 1e9,
            set.0 * 1e9,
            set.1 * 1e9,
            ramped.0 * 1e9,
            ramped.1 * 1e9,
            model.mesh.panels.len()
        );
        fmi2FreeInstance(c);
    }
    let _ = std::fs::remove_dir_all(dir);
}

fn bench_initialization(path: &Path) {
    let bytes = std::fs::read(path).expect("WETMODES_BENCH_MODEL is readable");
    let (dir, uri) = resources("model", &bytes);
    let (c, seconds) = start(&bytes, &uri);
    println!(
        "{}: Instantiate..ExitInitializationMode {seconds:.3} s (first instance in the process)",
        path.display()
    );
    // SAFETY: c is live and freed once.
    unsafe { fmi2FreeInstance(c) };
    let (c, seconds) = start(&bytes, &uri);
    println!(
        "{}: Instantiate..ExitInitializationMode {seconds:.3} s (second instance, added mass cached)",
        path.display()
    );
    // SAFETY: c is live and freed once.
    unsafe { fmi2FreeInstance(c) };
    let _ = std::fs::remove_dir_all(dir);
    // Baked (the BEM run here, as `wetmodes fmu --bake` does, outside the timing).
    let model = wetmodes::model::Model::from_json(
        std::str::from_utf8(&bytes).expect("UTF-8 model"),
        &path.display().to_string(),
    )
    .expect("valid model");
    let baked = BakedAddedMass::compute(&model, &bytes, &wetmodes::bem::Options::default())
        .expect("baked added mass")
        .to_json();
    let (dir, uri) = resources("baked", &bytes);
    std::fs::write(dir.join("resources").join(BAKED_FILE), &baked).expect("baked file");
    let (c, seconds) = start_with(
        &guid(&bytes, default_options().as_bytes(), Some(baked.as_bytes())),
        &uri,
    );
    println!(
        "{}: Instantiate..ExitInitializationMode {seconds:.3} s (baked FMU, first instance)",
        path.display()
    );
    // SAFETY: c is live and freed once.
    unsafe { fmi2FreeInstance(c) };
    let _ = std::fs::remove_dir_all(dir);
}

fn main() {
    for modes in [12, 24] {
        bench_dostep(modes);
    }
    bench_points();
    let given = std::env::var_os("WETMODES_BENCH_MODEL");
    let path = match &given {
        Some(path) => PathBuf::from(path),
        None => {
            // A stand-in of the paper's size: 3·60² = 10 800 panels, 12 modes.
            let spec: Vec<(usize, f64, f64)> = (0..12)
                .map(|r| (2 * r + 1, 0.5 + 0.25 * r as f64, 1.0e7))
                .collect();
            let json = floating_hemisphere_model(5.0, 60, &spec)
                .expect("valid hemisphere")
                .to_json();
            let path = std::env::temp_dir().join(format!(
                "wetmodes-bench-hemisphere-10800-{}.json",
                std::process::id()
            ));
            std::fs::write(&path, json).expect("temporary model file");
            path
        }
    };
    bench_initialization(&path);
    if given.is_none() {
        let _ = std::fs::remove_file(&path);
    }
}
