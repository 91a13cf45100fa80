//! The exported FMI 2.0 functions driven in-process, as a master would call them.
//!
//! The FMU is a floating hemisphere (radius 2 m, 3·4² = 48 panels, radial modes P1 and P3) whose
//! model.json is written into a temporary resources folder. The calls go through the C ABI, so
//! this file needs `unsafe` (the functions take raw pointers); the logger is a non-variadic
//! function standing in for the variadic fmi2CallbackLogger (same registers on x86-64 SysV: the
//! FMU always passes "%s" and exactly one string argument).

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::PathBuf;
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use nalgebra::{DMatrix, DVector};
use wetmodes::example::bodies::floating_hemisphere_model;
use wetmodes::fmi::bem_options::BemOptions;
use wetmodes::fmi::resources::resource_folder;
use wetmodes::fmi::variables::{Layout, Variable};
use wetmodes::fmi2::types::{CallbackFunctions, CallbackLogger, Status};
use wetmodes::fmi2::*;

mod fmi_support;

/// The messages one instance logged, as "status|category|text".
type Log = Mutex<Vec<String>>;

extern "C" fn capture(
    env: *mut c_void,
    _name: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    text: *const c_char,
) {
    // SAFETY: env is the &Log the test passed; the strings are valid C strings for the call.
    unsafe {
        let log = &*(env as *const Log);
        assert_eq!(CStr::from_ptr(format).to_str().unwrap(), "%s");
        let category = CStr::from_ptr(category).to_string_lossy();
        let text = CStr::from_ptr(text).to_string_lossy();
        log.lock()
            .unwrap()
            .push(format!("{status}|{category}|{text}"));
    }
}

fn callbacks(log: &'static Log) -> CallbackFunctions {
    type Fixed = extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    // SAFETY: see the file comment: the FMU calls with exactly these six arguments.
    type Variadic =
        unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);
    let logger: CallbackLogger =
        Some(unsafe { std::mem::transmute::<Fixed, Variadic>(capture as Fixed) });
    CallbackFunctions {
        logger,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log as *const Log as *mut c_void,
    }
}

/// A temporary FMU folder with resources/model.json.
struct Fixture {
    dir: PathBuf,
    guid: String,
    uri: String,
}

impl Fixture {
    fn new(tag: &str, bytes: &[u8]) -> Fixture {
        let dir = std::env::temp_dir().join(format!("wetmodes-fmi-{tag}-{}", std::process::id()));
        let resources = dir.join("resources");
        let guid = fmi_support::write_resources(&resources, bytes, &BemOptions::default(), None);
        Fixture {
            guid,
            uri: format!("file://{}", resources.display()),
            dir,
        }
    }

    fn hemisphere(tag: &str) -> Fixture {
        Fixture::new(tag, hemisphere_json(1025.0).as_bytes())
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn hemisphere_json(density: f64) -> String {
    let mut model =
        floating_hemisphere_model(2.0, 4, &[(1, 0.8, 5000.0), (3, 2.1, 3000.0)]).unwrap();
    model.fluid.density = density;
    model.to_json()
}

fn new_log() -> &'static Log {
    Box::leak(Box::new(Mutex::new(Vec::new())))
}

fn instantiate(fixture: &Fixture, guid: &str, log: &'static Log) -> Component {
    let name = CString::new("hull").unwrap();
    let guid = CString::new(guid).unwrap();
    let uri = CString::new(fixture.uri.clone()).unwrap();
    let cb = callbacks(log);
    // SAFETY: valid C strings and callbacks for the call.
    unsafe { fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0) }
}

fn last_error(log: &Log) -> String {
    log.lock().unwrap().last().cloned().unwrap_or_default()
}

const M: usize = 2;

fn vr(v: Variable) -> u32 {
    Layout::new(M).value_reference(v)
}

fn get(c: Component, vars: &[Variable]) -> Vec<f64> {
    let vrs: Vec<u32> = vars.iter().map(|&v| vr(v)).collect();
    let mut out = vec![0.0; vrs.len()];
    // SAFETY: arrays of nvr elements.
    let status = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
    assert_eq!(status, Status::Ok);
    out
}

fn set(c: Component, vars: &[Variable], values: &[f64]) -> Status {
    let vrs: Vec<u32> = vars.iter().map(|&v| vr(v)).collect();
    // SAFETY: arrays of nvr elements.
    unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
}

fn initialize(c: Component, start: f64) {
    // SAFETY: c is a live instance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, start, 0, 0.0), Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
    }
}

fn all_p() -> Vec<Variable> {
    (0..M)
        .flat_map(|i| [Variable::P(i), Variable::Pdot(i), Variable::Pddot(i)])
        .collect()
}

#[test]
fn platform_and_version() {
    // SAFETY: the functions return static strings.
    unsafe {
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
            "default"
        );
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
    }
}

#[test]
fn whole_life_cycle_obeys_the_equations_of_motion() {
    let fixture = Fixture::hemisphere("life");
    let log = new_log();
    let c = instantiate(&fixture, &fixture.guid, log);
    assert!(!c.is_null(), "{:?}", log.lock().unwrap());
    // SAFETY: c is live until fmi2FreeInstance.
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 1.5, 0, 0.0), Status::Ok);
        assert_eq!(
            set(
                c,
                &[Variable::Zeta(0), Variable::Zeta(1), Variable::PStart(0)],
                &[0.02, 0.05, 0.01]
            ),
            Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        // The calculated parameters are readable in initialization mode.
        let a_vars: Vec<Variable> = (0..M)
            .flat_map(|i| (0..M).map(move |j| Variable::AddedMass(i, j)))
            .collect();
        let added = DMatrix::from_row_slice(M, M, &get(c, &a_vars));
        let wet = get(c, &[Variable::WetFrequency(0), Variable::WetFrequency(1)]);
        let dry = get(c, &[Variable::DryFrequency(0), Variable::DryFrequency(1)]);
        assert!((dry[0] - 0.8).abs() < 1e-12 && (dry[1] - 2.1).abs() < 1e-12);
        let masses = [5000.0, 3000.0];
        let stiff: Vec<f64> = (0..M)
            .map(|i| masses[i] * (2.0 * std::f64::consts::PI * dry[i]).powi(2))
            .collect();
        let analysis = wetmodes::wet::analyze(&masses, &stiff, &added).unwrap();
        assert_eq!(analysis.frequencies_hz, wet);
        assert!(
            wet[0] < dry[0] && wet[1] < dry[1],
            "the fluid lowers the frequencies"
        );
        // p_start, through the transformation to wet modes and back: equal to rounding.
        let p0 = get(c, &[Variable::P(0)])[0];
        assert!((p0 - 0.01).abs() <= 4.0 * f64::EPSILON * 0.01, "p = {p0}");
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);

        let force = [Variable::Force(0), Variable::Force(1)];
        assert_eq!(set(c, &force, &[100.0, -50.0]), Status::Ok);
        let mut t = 1.5;
        for _ in 0..100 {
            assert_eq!(fmi2DoStep(c, t, 0.01, 1), Status::Ok);
            t += 0.01;
        }
        let mut last = 0.0;
        assert_eq!(fmi2GetRealStatus(c, 2, &mut last), Status::Ok);
        assert!((last - 2.5).abs() < 1e-12);
        // (a+A) p̈ = f − d ṗ − c p, with d from the wet modes.
        let v = get(c, &all_p());
        let p = DVector::from_vec(vec![v[0], v[3]]);
        let pdot = DVector::from_vec(vec![v[1], v[4]]);
        let pddot = DVector::from_vec(vec![v[2], v[5]]);
        let mut total = added.clone();
        total[(0, 0)] += masses[0];
        total[(1, 1)] += masses[1];
        let phi = &analysis.modes;
        let rates = DVector::from_iterator(
            M,
            wet.iter()
                .zip([0.02, 0.05])
                .map(|(f, z)| 2.0 * z * 2.0 * std::f64::consts::PI * f),
        );
        let d = &total * phi * DMatrix::from_diagonal(&rates) * phi.transpose() * &total;
        let cmat = DMatrix::from_diagonal(&DVector::from_vec(stiff.clone()));
        let residual =
            &total * &pddot + &d * &pdot + &cmat * &p - DVector::from_vec(vec![100.0, -50.0]);
        assert!(residual.norm() < 1e-9 * 100.0, "residual {residual}");
        // Output derivatives: d/dt p = ṗ, d/dt ṗ = p̈.
        let vrs = [vr(Variable::P(0)), vr(Variable::Pdot(1))];
        let orders = [1, 1];
        let mut deriv = [0.0; 2];
        assert_eq!(
            fmi2GetRealOutputDerivatives(c, vrs.as_ptr(), 2, orders.as_ptr(), deriv.as_mut_ptr()),
            Status::Ok
        );
        assert_eq!(deriv, [v[1], v[5]]);
        assert_eq!(fmi2Terminate(c), Status::Ok);
        // Reset goes back to the defaults: p_start = 0 again.
        assert_eq!(fmi2Reset(c), Status::Ok);
        initialize(c, 0.0);
        assert_eq!(get(c, &[Variable::P(0), Variable::Zeta(0)]), vec![0.0, 0.0]);
        fmi2FreeInstance(c);
    }
}

#[test]
fn illegal_call_sequences_are_answered_with_error_and_a_message() {
    let fixture = Fixture::hemisphere("illegal");
    let log = new_log();
    let c = instantiate(&fixture, &fixture.guid, log);
    assert!(!c.is_null());
    let expect_error = |status: Status, call: &str| {
        assert_eq!(status, Status::Error, "{call}");
        let message = last_error(log);
        assert!(
            message.starts_with("3|logStatusError|") && message.contains(call),
            "{call}: {message}"
        );
    };
    // SAFETY: c is live until fmi2FreeInstance.
    unsafe {
        expect_error(fmi2DoStep(c, 0.0, 0.1, 1), "fmi2DoStep");
        expect_error(fmi2ExitInitializationMode(c), "fmi2ExitInitializationMode");
        expect_error(fmi2Terminate(c), "fmi2Terminate");
        let mut out = [0.0];
        let p = vr(Variable::P(0));
        expect_error(fmi2GetReal(c, &p, 1, out.as_mut_ptr()), "p[1]");
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        expect_error(
            fmi2EnterInitializationMode(c),
            "fmi2EnterInitializationMode",
        );
        expect_error(
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            "fmi2SetupExperiment",
        );
        expect_error(fmi2DoStep(c, 0.0, 0.1, 1), "fmi2DoStep");
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        expect_error(set(c, &[Variable::Rho], &[1000.0]), "rho");
        expect_error(set(c, &[Variable::P(1)], &[1.0]), "p[2]");
        expect_error(
            set(c, &[Variable::WetFrequency(0)], &[1.0]),
            "wet_frequency[1]",
        );
        expect_error(fmi2DoStep(c, 0.0, 0.0, 1), "fmi2DoStep");
        expect_error(fmi2DoStep(c, 0.0, -0.1, 1), "fmi2DoStep");
        expect_error(fmi2DoStep(c, 5.0, 0.1, 1), "currentCommunicationPoint");
        expect_error(fmi2CancelStep(c), "fmi2CancelStep");
        expect_error(
            fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()),
            "fmi2GetDirectionalDerivative",
        );
        // The errors above left the instance usable: it still steps.
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), Status::Ok);
        assert_eq!(fmi2Terminate(c), Status::Ok);
        expect_error(fmi2DoStep(c, 0.1, 0.1, 1), "fmi2DoStep");
        expect_error(set(c, &[Variable::Force(0)], &[1.0]), "fmi2SetReal");
        // Terminated still answers the outputs.
        get(c, &all_p());
        fmi2FreeInstance(c);
    }
}

#[test]
fn unknown_references_null_arguments_and_nan_are_rejected() {
    let fixture = Fixture::hemisphere("args");
    let log = new_log();
    let c = instantiate(&fixture, &fixture.guid, log);
    // SAFETY: c is live until fmi2FreeInstance; the NULLs are the point of the test.
    unsafe {
        initialize(c, 0.0);
        let bad = [Layout::new(M).len() as u32];
        let mut out = [0.0];
        assert_eq!(
            fmi2GetReal(c, bad.as_ptr(), 1, out.as_mut_ptr()),
            Status::Error
        );
        assert!(
            last_error(log).contains("unknown value reference"),
            "{}",
            last_error(log)
        );
        assert_eq!(fmi2SetReal(c, bad.as_ptr(), 1, out.as_ptr()), Status::Error);
        let mut int = [0];
        assert_eq!(
            fmi2GetInteger(c, bad.as_ptr(), 1, int.as_mut_ptr()),
            Status::Error
        );
        assert!(last_error(log).contains("only Real"), "{}", last_error(log));
        assert_eq!(
            fmi2GetBoolean(c, null(), 0, null_mut()),
            Status::Ok,
            "nvr = 0 is fine"
        );
        let good = [vr(Variable::P(0))];
        assert_eq!(fmi2GetReal(c, null(), 1, out.as_mut_ptr()), Status::Error);
        assert!(last_error(log).contains("vr is NULL"));
        assert_eq!(fmi2GetReal(c, good.as_ptr(), 1, null_mut()), Status::Error);
        assert!(last_error(log).contains("value is NULL"));
        assert_eq!(
            fmi2GetReal(null_mut(), good.as_ptr(), 1, out.as_mut_ptr()),
            Status::Error
        );
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 0.1, 0), Status::Error);
        assert_eq!(fmi2GetFMUstate(c, null_mut()), Status::Error);
        assert_eq!(fmi2SetFMUstate(c, null_mut()), Status::Error);
        assert_eq!(fmi2GetStatus(c, 0, null_mut()), Status::Error);
        assert_eq!(fmi2SetDebugLogging(c, 1, 1, null()), Status::Error);
        // NaN input: rejected, named, the previous value kept.
        assert_eq!(set(c, &[Variable::Force(1)], &[f64::NAN]), Status::Error);
        assert!(last_error(log).contains("f[2]") && last_error(log).contains("not a finite"));
        assert_eq!(get(c, &[Variable::Force(1)]), vec![0.0]);
        let f = [vr(Variable::Force(0))];
        let order = [1];
        assert_eq!(
            fmi2SetRealInputDerivatives(c, f.as_ptr(), 1, order.as_ptr(), [f64::INFINITY].as_ptr()),
            Status::Error
        );
        assert_eq!(
            fmi2SetRealInputDerivatives(c, f.as_ptr(), 1, [2].as_ptr(), [1.0].as_ptr()),
            Status::Error
        );
        assert!(last_error(log).contains("order 2"));
        // A '#' in logged text is escaped as '##'.
        let category = CString::new("no#such").unwrap();
        let list = [category.as_ptr()];
        assert_eq!(fmi2SetDebugLogging(c, 1, 1, list.as_ptr()), Status::Error);
        assert!(
            last_error(log).contains("\"no##such\""),
            "{}",
            last_error(log)
        );
        fmi2FreeInstance(c);
        fmi2FreeInstance(null_mut());
    }
}

#[test]
fn instantiate_fails_with_the_reason_logged() {
    let fixture = Fixture::hemisphere("inst");
    let cases: Vec<(String, String, &str)> = vec![
        (
            fixture.uri.clone(),
            "{00000000-0000-0000-0000-000000000000}".into(),
            "does not match",
        ),
        (
            format!("file://{}/missing", fixture.dir.display()),
            fixture.guid.clone(),
            "cannot read",
        ),
        (
            "http://example.com/resources".into(),
            fixture.guid.clone(),
            "scheme \"http\"",
        ),
        (
            String::new(),
            fixture.guid.clone(),
            "no fmuResourceLocation",
        ),
    ];
    for (uri, guid, reason) in cases {
        let log = new_log();
        let name = CString::new("x").unwrap();
        let (g, u) = (CString::new(guid).unwrap(), CString::new(uri).unwrap());
        let cb = callbacks(log);
        // SAFETY: valid arguments; a failure returns NULL.
        let c = unsafe { fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), u.as_ptr(), &cb, 0, 0) };
        assert!(c.is_null());
        assert!(
            last_error(log).contains(reason),
            "{reason}: {}",
            last_error(log)
        );
    }
    let corrupt = Fixture::new(
        "corrupt",
        b"{\"format\": \"wetmodes-model\", \"version\": 1, ",
    );
    let invalid = {
        let mut value: serde_json::Value = serde_json::from_str(&hemisphere_json(1025.0)).unwrap();
        value["modes"][0]["shape"].as_array_mut().unwrap().pop();
        Fixture::new("invalid", value.to_string().as_bytes())
    };
    for (fixture, reason) in [(&corrupt, "not valid JSON"), (&invalid, "mode 1")] {
        let log = new_log();
        assert!(instantiate(fixture, &fixture.guid, log).is_null());
        let message = last_error(log);
        assert!(
            message.contains(reason) && message.contains("model.json"),
            "{message}"
        );
    }
    // Wrong type, NULL or empty name, NULL guid.
    let log = new_log();
    let cb = callbacks(log);
    let u = CString::new(fixture.uri.clone()).unwrap();
    let g = CString::new(fixture.guid.clone()).unwrap();
    let empty = CString::new("").unwrap();
    let name = CString::new("x").unwrap();
    // SAFETY: valid or NULL arguments, as each case says.
    unsafe {
        assert!(fmi2Instantiate(name.as_ptr(), 0, g.as_ptr(), u.as_ptr(), &cb, 0, 0).is_null());
        assert!(last_error(log).contains("co-simulation"));
        assert!(fmi2Instantiate(null(), 1, g.as_ptr(), u.as_ptr(), &cb, 0, 0).is_null());
        assert!(last_error(log).contains("instanceName is NULL"));
        assert!(fmi2Instantiate(empty.as_ptr(), 1, g.as_ptr(), u.as_ptr(), &cb, 0, 0).is_null());
        assert!(last_error(log).contains("instanceName is empty"));
        assert!(fmi2Instantiate(name.as_ptr(), 1, null(), u.as_ptr(), &cb, 0, 0).is_null());
        assert!(last_error(log).contains("fmuGUID is NULL"));
        assert!(fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), u.as_ptr(), null(), 0, 0).is_null());
    }
}

#[test]
fn resource_uri_forms() {
    let cases = [
        ("file:///home/u/m/resources", "/home/u/m/resources"),
        ("file:///home/u/m/resources/", "/home/u/m/resources/"),
        ("file:////home/u/m/resources", "/home/u/m/resources"),
        ("file:/home/u/m/resources", "/home/u/m/resources"),
        ("file://localhost/home/u/m", "/home/u/m"),
        ("file://home/u/m", "/home/u/m"),
        ("file:///tmp/with%20space/r%C3%A9s", "/tmp/with space/rés"),
        ("FILE:///tmp/x", "/tmp/x"),
        ("file:/C:/x/resources", "C:/x/resources"),
        ("file:///C:/x/resources", "C:/x/resources"),
        ("/plain/path", "/plain/path"),
    ];
    for (uri, path) in cases {
        assert_eq!(
            resource_folder(uri).unwrap(),
            Some(PathBuf::from(path)),
            "{uri}"
        );
    }
    assert_eq!(resource_folder("").unwrap(), None);
    assert!(
        resource_folder("file:///bad%zz")
            .unwrap_err()
            .contains("percent")
    );
    assert!(resource_folder("ftp://host/x").unwrap_err().contains("ftp"));
    assert!(resource_folder("relative/path").is_err());
}

#[test]
fn two_instances_with_different_parameters_run_side_by_side() {
    let fixture = Fixture::hemisphere("two");
    let (log_a, log_b) = (new_log(), new_log());
    let a = instantiate(&fixture, &fixture.guid, log_a);
    let b = instantiate(&fixture, &fixture.guid, log_b);
    assert!(!a.is_null() && !b.is_null());
    let run_alone = |rho: f64| -> Vec<f64> {
        let log = new_log();
        let c = instantiate(&fixture, &fixture.guid, log);
        assert_eq!(
            set(c, &[Variable::Rho, Variable::PStart(0)], &[rho, 0.01]),
            Status::Ok
        );
        initialize(c, 0.0);
        for n in 0..50 {
            // SAFETY: live instance.
            assert_eq!(
                unsafe { fmi2DoStep(c, n as f64 * 0.02, 0.02, 1) },
                Status::Ok
            );
        }
        let out = get(c, &all_p());
        // SAFETY: live instance, freed once.
        unsafe { fmi2FreeInstance(c) };
        out
    };
    assert_eq!(
        set(a, &[Variable::Rho, Variable::PStart(0)], &[1025.0, 0.01]),
        Status::Ok
    );
    assert_eq!(
        set(b, &[Variable::Rho, Variable::PStart(0)], &[500.0, 0.01]),
        Status::Ok
    );
    initialize(a, 0.0);
    initialize(b, 0.0);
    let wa = get(a, &[Variable::WetFrequency(0)])[0];
    let wb = get(b, &[Variable::WetFrequency(0)])[0];
    assert!(wb > wa, "a lighter fluid adds less mass: {wb} vs {wa}");
    for n in 0..50 {
        // SAFETY: live instances, stepped alternately.
        unsafe {
            assert_eq!(fmi2DoStep(a, n as f64 * 0.02, 0.02, 1), Status::Ok);
            assert_eq!(fmi2DoStep(b, n as f64 * 0.02, 0.02, 1), Status::Ok);
        }
    }
    assert_eq!(get(a, &all_p()), run_alone(1025.0));
    assert_eq!(get(b, &all_p()), run_alone(500.0));
    // SAFETY: live instances, freed once.
    unsafe {
        fmi2FreeInstance(a);
        fmi2FreeInstance(b);
    }
}

#[test]
fn fmu_state_rollback_and_serialization() {
    let fixture = Fixture::hemisphere("state");
    let log = new_log();
    let c = instantiate(&fixture, &fixture.guid, log);
    // SAFETY: c is live until freed; states are freed with fmi2FreeFMUstate.
    unsafe {
        set(c, &[Variable::PStart(1), Variable::Zeta(0)], &[0.02, 0.1]);
        initialize(c, 0.0);
        set(c, &[Variable::Force(0)], &[10.0]);
        let f = [vr(Variable::Force(0))];
        assert_eq!(
            fmi2SetRealInputDerivatives(c, f.as_ptr(), 1, [1].as_ptr(), [5.0].as_ptr()),
            Status::Ok
        );
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), Status::Ok);
        let mut state: *mut c_void = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), Status::Ok);
        let run = |c: Component| {
            let mut trace = Vec::new();
            for n in 1..=20 {
                assert_eq!(
                    fmi2DoStep(c, 0.1 + (n - 1) as f64 * 0.05, 0.05, 0),
                    Status::Ok
                );
                trace.extend(get(c, &all_p()));
            }
            trace
        };
        let first = run(c);
        assert_eq!(fmi2SetFMUstate(c, state), Status::Ok);
        assert_eq!(run(c), first, "rollback reproduces the trajectory exactly");
        let mut size = 0;
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), Status::Ok);
        let mut bytes = vec![0 as c_char; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
            Status::Ok
        );
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size - 1),
            Status::Error
        );
        // A new instance continues from the deserialized state exactly.
        let other = instantiate(&fixture, &fixture.guid, new_log());
        let mut restored: *mut c_void = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(other, bytes.as_ptr(), size, &mut restored),
            Status::Ok
        );
        assert_eq!(fmi2SetFMUstate(other, restored), Status::Ok);
        assert_eq!(run(other), first);
        assert_eq!(fmi2FreeFMUstate(other, &mut restored), Status::Ok);
        assert!(restored.is_null());
        fmi2FreeInstance(other);
        // An FMU of another model (other density, other guid) rejects the state.
        let foreign = Fixture::new("foreign", hemisphere_json(1000.0).as_bytes());
        let flog = new_log();
        let f = instantiate(&foreign, &foreign.guid, flog);
        let mut rejected: *mut c_void = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(f, bytes.as_ptr(), size, &mut rejected),
            Status::Error
        );
        assert!(
            last_error(flog).contains("another FMU"),
            "{}",
            last_error(flog)
        );
        assert!(rejected.is_null());
        assert_eq!(
            fmi2DeSerializeFMUstate(f, bytes.as_ptr(), 10, &mut rejected),
            Status::Error
        );
        fmi2FreeInstance(f);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), Status::Ok);
        fmi2FreeInstance(c);
    }
}

/// fmpy passes h = 0.009999999999999998 or 0.010000000000000002 for a 0.01 s grid and derives tc
/// from float sums; the result must not depend on that noise beyond rounding.
#[test]
fn float_noise_in_the_step_size_changes_nothing_beyond_rounding() {
    let fixture = Fixture::hemisphere("noise");
    let run = |noisy: bool| {
        let c = instantiate(&fixture, &fixture.guid, new_log());
        set(c, &[Variable::PStart(0), Variable::Zeta(1)], &[0.01, 0.05]);
        initialize(c, 0.0);
        set(c, &[Variable::Force(1)], &[50.0]);
        let mut t = 0.0;
        for n in 0..1000 {
            let h = match (noisy, n % 3) {
                (false, _) => 0.01,
                (true, 0) => 0.009999999999999998,
                (true, 1) => 0.010000000000000002,
                (true, _) => 0.01,
            };
            // SAFETY: live instance.
            assert_eq!(unsafe { fmi2DoStep(c, t, h, 1) }, Status::Ok);
            t += h;
        }
        let out = get(c, &all_p());
        // SAFETY: live instance, freed once.
        unsafe { fmi2FreeInstance(c) };
        out
    };
    let (exact, noisy) = (run(false), run(true));
    let scale = exact.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (a, b) in exact.iter().zip(&noisy) {
        // Measured: 1.6e-15 relative after 1000 steps (tolerance 1e-12).
        assert!((a - b).abs() < 1e-12 * scale, "{a} vs {b}");
    }
}

#[test]
fn value_references_and_variables_correspond_one_to_one() {
    for m in [1, 2, 5, 12] {
        let layout = Layout::new(m);
        let all: Vec<Variable> = layout.variables().collect();
        assert_eq!(all.len(), layout.len());
        for (k, v) in all.iter().enumerate() {
            assert_eq!(layout.value_reference(*v), k as u32, "{v:?}");
        }
        assert_eq!(layout.variable(layout.len() as u32), None);
    }
}

/// Parameters set in initialization mode take effect there: A(ρ) = (ρ/ρ_model)·A(ρ_model) and
/// the wet frequencies follow, before fmi2ExitInitializationMode.
#[test]
fn parameters_set_in_initialization_mode_update_the_calculated_parameters() {
    let fixture = Fixture::hemisphere("initmode");
    let c = instantiate(&fixture, &fixture.guid, new_log());
    // SAFETY: c is live until freed.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(c), Status::Ok);
        let a_model = get(c, &[Variable::AddedMass(0, 0), Variable::AddedMass(1, 1)]);
        let w_model = get(c, &[Variable::WetFrequency(0)])[0];
        assert_eq!(set(c, &[Variable::Rho], &[2050.0]), Status::Ok);
        let a_double = get(c, &[Variable::AddedMass(0, 0), Variable::AddedMass(1, 1)]);
        assert_eq!(a_double, vec![2.0 * a_model[0], 2.0 * a_model[1]]);
        assert!(get(c, &[Variable::WetFrequency(0)])[0] < w_model);
        assert_eq!(fmi2ExitInitializationMode(c), Status::Ok);
        assert_eq!(get(c, &[Variable::Rho]), vec![2050.0]);
        fmi2FreeInstance(c);
    }
}

/// An input derivative holds for the step it was given for; the next step, without one, holds
/// the input at the value the ramp reached. A damping ratio beyond 1e6 is refused (a matrix
/// exponential at ζ ~ 1e50 would never return).
#[test]
fn input_derivatives_last_one_step_and_absurd_damping_is_refused() {
    let fixture = Fixture::hemisphere("rate");
    let log = new_log();
    let c = instantiate(&fixture, &fixture.guid, log);
    // SAFETY: c is live until fmi2FreeInstance; arrays of nvr elements.
    unsafe {
        assert_eq!(set(c, &[Variable::Zeta(0)], &[1e50]), Status::Error);
        assert!(
            last_error(log).contains("zeta[1]") && last_error(log).contains("outside 0..=1e6"),
            "{}",
            last_error(log)
        );
        initialize(c, 0.0);
        assert_eq!(set(c, &[Variable::Force(0)], &[10.0]), Status::Ok);
        let f = [vr(Variable::Force(0))];
        assert_eq!(
            fmi2SetRealInputDerivatives(c, f.as_ptr(), 1, [1].as_ptr(), [5.0].as_ptr()),
            Status::Ok
        );
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), Status::Ok);
        assert_eq!(get(c, &[Variable::Force(0)]), vec![10.5]);
        assert_eq!(fmi2DoStep(c, 0.1, 0.1, 1), Status::Ok);
        assert_eq!(
            get(c, &[Variable::Force(0)]),
            vec![10.5],
            "the rate was applied again in a step it was not given for"
        );
        fmi2FreeInstance(c);
    }
}

/// An FMU state pointer is used only while it is a live state of this instance: a freed one, or
/// one of another instance, is answered with fmi2Error and a message, not undefined behaviour.
#[test]
fn stale_and_foreign_fmu_states_are_rejected() {
    let fixture = Fixture::hemisphere("states");
    let log = new_log();
    let a = instantiate(&fixture, &fixture.guid, log);
    let b = instantiate(&fixture, &fixture.guid, log);
    // SAFETY: a and b are live until fmi2FreeInstance; the state pointers come from the FMU.
    unsafe {
        initialize(a, 0.0);
        initialize(b, 0.0);
        let mut state: FmuState = null_mut();
        assert_eq!(fmi2GetFMUstate(a, &mut state), Status::Ok);
        assert_eq!(
            fmi2SetFMUstate(b, state),
            Status::Error,
            "a state of another instance"
        );
        assert!(last_error(log).contains("not a live state of this instance"));
        let mut copy = state;
        assert_eq!(fmi2FreeFMUstate(a, &mut state), Status::Ok);
        assert!(state.is_null());
        assert_eq!(fmi2SetFMUstate(a, copy), Status::Error, "a freed state");
        assert_eq!(fmi2FreeFMUstate(a, &mut copy), Status::Error, "freed twice");
        assert!(last_error(log).contains("freed already"));
        // A state the master never frees goes with its instance.
        let mut kept: FmuState = null_mut();
        assert_eq!(fmi2GetFMUstate(a, &mut kept), Status::Ok);
        fmi2FreeInstance(a);
        fmi2FreeInstance(b);
    }
}
