//! The FMI 3.0 C API in-process: the life cycle against the FMI 2.0 instance of the same model
//! (the same core, so the same numbers to the last bit), the state machine and its misuse
//! (answered with fmi3Error and a logged reason), NULL pointers, a wrong instantiation token,
//! FMU state round trips, variable dependencies and the unsupported functions.

use std::ffi::{CStr, CString, c_int, c_void};
use std::ptr::{null, null_mut};

mod common;
mod fmi_support;
use fmi_support::{Log, capture3 as capture, new_log};

use wetmodes::example::bodies::floating_hemisphere_model;
use wetmodes::fmi::bem_options::BemOptions;
use wetmodes::fmi3::types::Status;
use wetmodes::fmi3::variables::Variable;
use wetmodes::fmi3::*;

/// Modes of the test hemisphere.
const M: usize = 2;

/// The texts logged with a status of at least fmi3Error.
fn errors(log: &Log) -> Vec<String> {
    log.lock()
        .unwrap()
        .iter()
        .filter(|(s, _, _)| *s >= Status::Error as c_int)
        .map(|(_, _, t)| t.clone())
        .collect()
}

/// The last error logged, which must exist.
fn last_error(log: &Log) -> String {
    errors(log).pop().expect("an error was logged")
}

/// A temporary FMU folder with resources/model.json: the floating hemisphere (radius 2 m, modes
/// P1 and P3) of the FMI 2.0 tests.
struct Fixture {
    dir: std::path::PathBuf,
    token: String,
    /// resourcePath: the native path of resources/, with the trailing separator of FMI 3.0.
    resources: String,
    /// The FMI 2.0 fmuResourceLocation of the same folder.
    uri: String,
}

impl Fixture {
    fn new(tag: &str) -> Fixture {
        let model =
            floating_hemisphere_model(2.0, 4, &[(1, 0.8, 5000.0), (3, 2.1, 3000.0)]).unwrap();
        Fixture::with_model(tag, &model)
    }

    fn with_model(tag: &str, model: &wetmodes::model::Model) -> Fixture {
        let bytes = model.to_json();
        let dir = std::env::temp_dir().join(format!("wetmodes-fmi3-{tag}-{}", std::process::id()));
        let resources = dir.join("resources");
        Fixture {
            token: fmi_support::write_resources(
                &resources,
                bytes.as_bytes(),
                &BemOptions::default(),
                None,
            ),
            resources: format!("{}/", resources.display()),
            uri: format!("file://{}", resources.display()),
            dir,
        }
    }

    fn instantiate_with(&self, token: &str, resources: &str, log: &'static Log) -> InstanceHandle {
        let name = CString::new("hull").unwrap();
        let token = CString::new(token).unwrap();
        let resources = CString::new(resources).unwrap();
        // SAFETY: valid C strings and callback for the call.
        unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                0,
                1,
                0,
                0,
                null(),
                0,
                log as *const Log as *mut c_void,
                Some(capture),
                null_mut(),
            )
        }
    }

    fn instantiate(&self, log: &'static Log) -> InstanceHandle {
        let c = self.instantiate_with(&self.token, &self.resources, log);
        assert!(!c.is_null(), "{:?}", log.lock().unwrap());
        c
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn vr(v: Variable) -> u32 {
    v.value_reference()
}

fn get(c: InstanceHandle, vars: &[Variable]) -> (Status, Vec<f64>) {
    let vrs: Vec<u32> = vars.iter().map(|&v| vr(v)).collect();
    let n: usize = vars.iter().map(|v| v.len(M)).sum();
    let mut out = vec![0.0; n];
    // SAFETY: vrs has nvr elements, out n.
    let status = unsafe { fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) };
    (status, out)
}

fn set(c: InstanceHandle, vars: &[Variable], values: &[f64]) -> Status {
    let vrs: Vec<u32> = vars.iter().map(|&v| vr(v)).collect();
    // SAFETY: vrs has nvr elements, values its length.
    unsafe { fmi3SetFloat64(c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
}

fn enter(c: InstanceHandle, start: f64, stop: Option<f64>) -> Status {
    // SAFETY: c is live or NULL.
    unsafe {
        fmi3EnterInitializationMode(
            c,
            0,
            0.0,
            start,
            u8::from(stop.is_some()),
            stop.unwrap_or(0.0),
        )
    }
}

/// fmi3DoStep; the status and lastSuccessfulTime.
fn step(c: InstanceHandle, t: f64, h: f64) -> (Status, f64) {
    let (mut event, mut terminate, mut early, mut last) = (7u8, 7u8, 7u8, f64::NAN);
    // SAFETY: c is live or NULL; the outputs are writable.
    let status = unsafe {
        fmi3DoStep(
            c,
            t,
            h,
            1,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        )
    };
    if status == Status::Ok {
        assert_eq!((event, terminate, early), (0, 0, 0));
    }
    (status, last)
}

fn outputs() -> [Variable; 3] {
    [Variable::P, Variable::Pdot, Variable::Pddot]
}

/// The FMI 2.0 instance of the same folder, for the comparisons.
mod fmi2 {
    use super::*;
    use wetmodes::fmi::variables::{Layout, Variable as Scalar};
    use wetmodes::fmi2::types::{CallbackFunctions, Status as Status2};
    use wetmodes::fmi2::*;

    pub fn instantiate(fixture: &Fixture) -> Component {
        let name = CString::new("hull2").unwrap();
        let guid = CString::new(fixture.token.clone()).unwrap();
        let uri = CString::new(fixture.uri.clone()).unwrap();
        let cb = CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: null_mut(),
        };
        // SAFETY: valid C strings and callbacks for the call.
        let c =
            unsafe { fmi2Instantiate(name.as_ptr(), 1, guid.as_ptr(), uri.as_ptr(), &cb, 0, 0) };
        assert!(!c.is_null());
        c
    }

    pub fn set(c: Component, vars: &[Scalar], values: &[f64]) {
        let layout = Layout::new(M);
        let vrs: Vec<u32> = vars.iter().map(|&v| layout.value_reference(v)).collect();
        // SAFETY: arrays of nvr elements.
        assert_eq!(
            unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) },
            Status2::Ok
        );
    }

    /// p, ṗ, p̈ in the order of the FMI 3.0 arrays p, pdot, pddot.
    pub fn outputs(c: Component) -> Vec<f64> {
        let layout = Layout::new(M);
        let vars: Vec<Scalar> = [
            Scalar::P as fn(usize) -> Scalar,
            Scalar::Pdot,
            Scalar::Pddot,
        ]
        .iter()
        .flat_map(|f| (0..M).map(f))
        .collect();
        let vrs: Vec<u32> = vars.iter().map(|&v| layout.value_reference(v)).collect();
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: arrays of nvr elements.
        assert_eq!(
            unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) },
            Status2::Ok
        );
        out
    }

    pub fn start(c: Component, t0: f64) {
        // SAFETY: c is live.
        unsafe {
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, t0, 0, 0.0), Status2::Ok);
            assert_eq!(fmi2EnterInitializationMode(c), Status2::Ok);
            assert_eq!(fmi2ExitInitializationMode(c), Status2::Ok);
        }
    }

    pub fn step(c: Component, t: f64, h: f64) {
        // SAFETY: c is live.
        assert_eq!(unsafe { fmi2DoStep(c, t, h, 1) }, Status2::Ok);
    }

    pub fn free(c: Component) {
        // SAFETY: c is live and not used afterwards.
        unsafe { fmi2FreeInstance(c) }
    }

    pub use wetmodes::fmi::variables::Variable as S;
    pub use wetmodes::fmi2::fmi2GetFMUstate as get_state;
    pub use wetmodes::fmi2::fmi2SerializeFMUstate as serialize;
    pub use wetmodes::fmi2::fmi2SerializedFMUstateSize as serialized_size;
}

#[test]
fn version() {
    // SAFETY: a static C string.
    let v = unsafe { CStr::from_ptr(fmi3GetVersion()) };
    assert_eq!(v.to_str().unwrap(), "3.0");
}

/// The same model, parameters and held inputs through FMI 3.0 and FMI 2.0 (with zero input
/// derivatives): the same simulator runs the same operations, so the outputs agree bit for bit;
/// the FMI 2.0 instance is the one tests/fmi_c_api.rs checks against the equations of motion.
#[test]
fn life_cycle_matches_the_fmi2_instance_bit_for_bit() {
    let fixture = Fixture::new("life");
    let log = new_log();
    let c = fixture.instantiate(log);
    let c2 = fmi2::instantiate(&fixture);
    use fmi2::S;
    assert_eq!(set(c, &[Variable::Zeta], &[0.02, 0.05]), Status::Ok);
    assert_eq!(
        set(
            c,
            &[Variable::PStart, Variable::PdotStart],
            &[0.01, 0.0, 0.0, -0.02]
        ),
        Status::Ok
    );
    fmi2::set(
        c2,
        &[S::Zeta(0), S::Zeta(1), S::PStart(0), S::PdotStart(1)],
        &[0.02, 0.05, 0.01, -0.02],
    );
    assert_eq!(enter(c, 1.5, Some(4.0)), Status::Ok);
    // The calculated parameters in initialization mode; added_mass row-major, symmetric.
    let (status, calculated) = get(
        c,
        &[
            Variable::DryFrequency,
            Variable::WetFrequency,
            Variable::AddedMass,
        ],
    );
    assert_eq!(status, Status::Ok);
    assert!((calculated[0] - 0.8).abs() < 1e-12 && (calculated[1] - 2.1).abs() < 1e-12);
    assert!(
        calculated[2] < calculated[0] && calculated[3] < calculated[1],
        "{calculated:?}"
    );
    assert_eq!(calculated[5], calculated[6], "A is symmetric");
    // SAFETY: c is live.
    assert_eq!(unsafe { fmi3ExitInitializationMode(c) }, Status::Ok);
    fmi2::start(c2, 1.5);
    assert_eq!(get(c, &outputs()).1, fmi2::outputs(c2));

    let force = [100.0, -50.0];
    assert_eq!(set(c, &[Variable::Force], &force), Status::Ok);
    fmi2::set(c2, &[S::Force(0), S::Force(1)], &force);
    let mut t = 1.5;
    // Variable steps, as canHandleVariableCommunicationStepSize says.
    for k in 0..100 {
        let h = if k % 3 == 0 { 0.02 } else { 0.01 };
        let (status, last) = step(c, t, h);
        assert_eq!(status, Status::Ok, "{:?}", errors(log));
        fmi2::step(c2, t, h);
        t += h;
        assert!((last - t).abs() < 1e-12);
        assert_eq!(get(c, &outputs()).1, fmi2::outputs(c2), "at t = {t}");
    }
    let (_, now) = get(c, &[Variable::Time]);
    assert!((now[0] - t).abs() < 1e-12);
    // Output derivatives: d/dt p = ṗ, d²/dt² p = p̈ = d/dt ṗ.
    let (_, v) = get(c, &outputs());
    let vrs = [vr(Variable::P), vr(Variable::P), vr(Variable::Pdot)];
    let mut d = [0.0; 3 * M];
    // SAFETY: vrs and orders have 3 elements, d 3 M.
    let status = unsafe {
        fmi3GetOutputDerivatives(
            c,
            vrs.as_ptr(),
            3,
            [1, 2, 1].as_ptr(),
            d.as_mut_ptr(),
            3 * M,
        )
    };
    assert_eq!(status, Status::Ok);
    assert_eq!(&d[..M], &v[M..2 * M]);
    assert_eq!(&d[M..2 * M], &v[2 * M..]);
    assert_eq!(&d[2 * M..], &v[2 * M..]);
    // Order 3 is beyond maxOutputDerivativeOrder; f is not an output.
    // SAFETY: as above, one value reference.
    unsafe {
        assert_eq!(
            fmi3GetOutputDerivatives(c, vrs.as_ptr(), 1, [3].as_ptr(), d.as_mut_ptr(), M),
            Status::Error
        );
        assert!(last_error(log).contains("order 3"));
        let f = [vr(Variable::Force)];
        assert_eq!(
            fmi3GetOutputDerivatives(c, f.as_ptr(), 1, [1].as_ptr(), d.as_mut_ptr(), M),
            Status::Error
        );
        assert!(last_error(log).contains("f is not an output"));
    }
    // A step past stopTime 4 s is refused.
    assert_eq!(step(c, t, 3.0).0, Status::Error);
    assert!(last_error(log).contains("stopTime"));
    // SAFETY: c is live until fmi3FreeInstance.
    unsafe {
        assert_eq!(fmi3Terminate(c), Status::Ok);
        assert_eq!(fmi3Reset(c), Status::Ok);
        assert_eq!(
            get(c, &[Variable::Zeta, Variable::PStart]).1,
            vec![0.0; 2 * M]
        );
        fmi3FreeInstance(c);
    }
    fmi2::free(c2);
}

#[test]
fn illegal_call_sequences_are_answered_with_error_and_a_message() {
    let fixture = Fixture::new("sequence");
    let log = new_log();
    let c = fixture.instantiate(log);
    // SAFETY: c is live until fmi3FreeInstance.
    unsafe {
        assert_eq!(step(c, 0.0, 0.1).0, Status::Error);
        assert!(last_error(log).contains("fmi3DoStep is not allowed in state Instantiated"));
        assert_eq!(fmi3ExitInitializationMode(c), Status::Error);
        assert_eq!(fmi3Terminate(c), Status::Error);
        // Computed variables are not there before initialization.
        assert_eq!(get(c, &[Variable::P]).0, Status::Error);
        assert!(last_error(log).contains("p is computed in fmi3EnterInitializationMode"));
        assert_eq!(enter(c, 1.0, Some(0.5)), Status::Error);
        assert!(last_error(log).contains("stopTime"));
        assert_eq!(enter(c, f64::NAN, None), Status::Error);
        assert_eq!(enter(c, 0.0, None), Status::Ok);
        assert_eq!(enter(c, 0.0, None), Status::Error);
        assert_eq!(fmi3ExitInitializationMode(c), Status::Ok);
        assert_eq!(fmi3EnterStepMode(c), Status::Error);
        assert!(last_error(log).contains("fmi3EnterStepMode is not supported"));
        assert_eq!(fmi3EnterEventMode(c), Status::Error);
        assert!(last_error(log).contains("no event mode"));
        // Parameters are fixed after initialization; outputs, calculated parameters and time
        // are never set.
        assert_eq!(set(c, &[Variable::Rho], &[1000.0]), Status::Error);
        assert!(last_error(log).contains("rho is a fixed parameter"));
        assert_eq!(set(c, &[Variable::P], &[0.0; M]), Status::Error);
        assert!(last_error(log).contains("p is an output"));
        assert_eq!(set(c, &[Variable::AddedMass], &[0.0; M * M]), Status::Error);
        assert_eq!(set(c, &[Variable::Time], &[0.0]), Status::Error);
        assert!(last_error(log).contains("independent variable"));
        // The communication point must be the FMU's time.
        assert_eq!(step(c, 5.0, 0.1).0, Status::Error);
        assert!(last_error(log).contains("is not the FMU's time"));
        assert_eq!(step(c, 0.0, -0.1).0, Status::Error);
        // A huge step does not widen the allowance for the communication point, and a refused
        // step leaves the time where it was (found by the random test below; the FMI 2.0
        // instance accepts the first and moves its time on the second).
        assert_eq!(step(c, 5.0, 1e10).0, Status::Error);
        assert_eq!(step(c, 5.0, 1e300).0, Status::Error);
        assert_eq!(step(c, 0.0, 1e300), (Status::Error, 0.0));
        assert_eq!(step(c, 0.0, 0.1).0, Status::Ok);
        assert_eq!(fmi3Terminate(c), Status::Ok);
        assert_eq!(step(c, 0.1, 0.1).0, Status::Error);
        assert!(last_error(log).contains("not allowed in state Terminated"));
        fmi3FreeInstance(c);
    }
}

#[test]
fn bad_values_sizes_and_references_change_nothing() {
    let fixture = Fixture::new("values");
    let log = new_log();
    let c = fixture.instantiate(log);
    let vrs = [vr(Variable::Force)];
    let mut out = [0.0; 3];
    // SAFETY: c is live until fmi3FreeInstance; the arrays have the lengths passed (or are
    // NULL, which the FMU must refuse).
    unsafe {
        // nValues must be the sum of the arrays' sizes.
        assert_eq!(
            fmi3GetFloat64(c, vrs.as_ptr(), 1, out.as_mut_ptr(), 3),
            Status::Error
        );
        assert!(last_error(log).contains("nValues = 3"));
        assert_eq!(
            fmi3SetFloat64(c, vrs.as_ptr(), 1, out.as_ptr(), 1),
            Status::Error
        );
        assert_eq!(
            fmi3GetFloat64(c, [99].as_ptr(), 1, out.as_mut_ptr(), 1),
            Status::Error
        );
        assert!(last_error(log).contains("unknown value reference 99"));
        assert_eq!(
            fmi3GetFloat64(c, null(), 1, out.as_mut_ptr(), 1),
            Status::Error
        );
        assert!(last_error(log).contains("NULL"));
        assert_eq!(
            fmi3GetFloat64(c, vrs.as_ptr(), 1, null_mut(), 2),
            Status::Error
        );
    }
    // All or nothing: a NaN in the second element leaves the first unchanged.
    assert_eq!(set(c, &[Variable::Force], &[5.0, f64::NAN]), Status::Error);
    assert!(last_error(log).contains("f[2] = NaN rejected"));
    assert_eq!(get(c, &[Variable::Force]).1, vec![0.0, 0.0]);
    let rho = get(c, &[Variable::Rho]).1;
    assert_eq!(
        set(
            c,
            &[Variable::Rho, Variable::Zeta],
            &[rho[0] + 1.0, 0.1, -1.0]
        ),
        Status::Error
    );
    assert!(last_error(log).contains("zeta[2] = -1"));
    assert_eq!(
        get(c, &[Variable::Rho, Variable::Zeta]).1,
        vec![rho[0], 0.0, 0.0]
    );
    assert_eq!(set(c, &[Variable::Rho], &[0.0]), Status::Error);
    // Types this FMU has no variables of: nothing asked is fine, anything else an error.
    let mut i = [0i32; 1];
    // SAFETY: as above.
    unsafe {
        assert_eq!(fmi3GetInt32(c, null(), 0, i.as_mut_ptr(), 0), Status::Ok);
        assert_eq!(
            fmi3GetInt32(c, [1].as_ptr(), 1, i.as_mut_ptr(), 1),
            Status::Error
        );
        assert!(last_error(log).contains("only Float64"));
        assert_eq!(
            fmi3SetBoolean(c, [1].as_ptr(), 1, [1u8].as_ptr(), 1),
            Status::Error
        );
        let unknown = CString::new("logNothing").unwrap();
        assert_eq!(
            fmi3SetDebugLogging(c, 1, 1, [unknown.as_ptr()].as_ptr()),
            Status::Error
        );
        assert!(last_error(log).contains("unknown log category \"logNothing\""));
        fmi3FreeInstance(c);
    }
}

/// A huge start displacement never gives fmi3OK with non-finite outputs.
#[test]
fn no_ok_with_non_finite_outputs() {
    let fixture = Fixture::new("finite");
    let log = new_log();
    let c = fixture.instantiate(log);
    assert_eq!(
        set(c, &[Variable::PStart], &[f64::MAX, f64::MAX]),
        Status::Ok
    );
    let mut ok = enter(c, 0.0, None) == Status::Ok;
    // SAFETY: c is live.
    ok = ok && unsafe { fmi3ExitInitializationMode(c) } == Status::Ok;
    ok = ok && step(c, 0.0, 0.01).0 == Status::Ok;
    let (status, values) = get(c, &[Variable::P, Variable::Pdot, Variable::Pddot]);
    assert!(
        status != Status::Ok || values.iter().all(|v| v.is_finite()),
        "{values:?}"
    );
    assert!(
        !ok || status != Status::Ok,
        "OK all the way from p = DBL_MAX"
    );
    assert!(!errors(log).is_empty());
    // SAFETY: c is live and not used afterwards.
    unsafe { fmi3FreeInstance(c) };
}

#[test]
fn instantiation_is_refused_with_the_reason_logged() {
    let fixture = Fixture::new("refused");
    let log = new_log();
    let c = fixture.instantiate_with(
        "{00000000-0000-0000-0000-000000000000}",
        &fixture.resources,
        log,
    );
    assert!(c.is_null());
    assert!(
        last_error(log)
            .contains("instantiationToken {00000000-0000-0000-0000-000000000000} does not match")
    );
    // A native path, with or without the trailing separator; a URI is not one.
    let without_slash = fixture.resources.trim_end_matches('/').to_string();
    let c = fixture.instantiate_with(&fixture.token, &without_slash, log);
    assert!(!c.is_null());
    // SAFETY: c is live and not used afterwards.
    unsafe { fmi3FreeInstance(c) };
    assert!(
        fixture
            .instantiate_with(&fixture.token, &fixture.uri, log)
            .is_null()
    );
    assert!(last_error(log).contains("cannot read file:"));
    assert!(fixture.instantiate_with(&fixture.token, "", log).is_null());
    assert!(last_error(log).contains("resourcePath is empty"));
    let name = CString::new("hull").unwrap();
    let token = CString::new(fixture.token.clone()).unwrap();
    let resources = CString::new(fixture.resources.clone()).unwrap();
    let env = log as *const Log as *mut c_void;
    // SAFETY: valid C strings (or NULL) and callback for each call.
    unsafe {
        // eventModeUsed: this FMU has no event mode.
        let c = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            0,
            0,
            1,
            0,
            null(),
            0,
            env,
            Some(capture),
            null_mut(),
        );
        assert!(c.is_null());
        assert!(last_error(log).contains("eventModeUsed"));
        let c = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            0,
            0,
            0,
            0,
            [1].as_ptr(),
            1,
            env,
            Some(capture),
            null_mut(),
        );
        assert!(c.is_null());
        assert!(last_error(log).contains("intermediate"));
        let c = fmi3InstantiateCoSimulation(
            null(),
            null(),
            null(),
            0,
            0,
            0,
            0,
            null(),
            0,
            env,
            Some(capture),
            null_mut(),
        );
        assert!(c.is_null());
        assert!(last_error(log).contains("instanceName is NULL"));
        let c = fmi3InstantiateCoSimulation(
            name.as_ptr(),
            null(),
            resources.as_ptr(),
            0,
            0,
            0,
            0,
            null(),
            0,
            env,
            None,
            null_mut(),
        );
        assert!(c.is_null(), "no logger: refused silently, no crash");
        let c = fmi3InstantiateModelExchange(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            0,
            0,
            env,
            Some(capture),
        );
        assert!(c.is_null());
        assert!(last_error(log).contains("co-simulation only"));
        let c = fmi3InstantiateScheduledExecution(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            0,
            0,
            env,
            Some(capture),
            null_mut(),
            null_mut(),
            null_mut(),
        );
        assert!(c.is_null());
    }
}

/// Every function taking an instance answers fmi3Error for NULL, without touching anything.
#[test]
fn null_instance_is_an_error_everywhere() {
    let mut state: FmuState = null_mut();
    let mut n = 0usize;
    let mut x = [0.0; 4];
    // SAFETY: the instance is NULL, which each function must refuse before reading anything.
    unsafe {
        let c = null_mut();
        fmi3FreeInstance(c);
        for status in [
            fmi3SetDebugLogging(c, 1, 0, null()),
            fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
            fmi3ExitInitializationMode(c),
            fmi3EnterEventMode(c),
            fmi3Terminate(c),
            fmi3Reset(c),
            fmi3GetFloat64(c, [1].as_ptr(), 1, x.as_mut_ptr(), 2),
            fmi3SetFloat64(c, [1].as_ptr(), 1, x.as_ptr(), 2),
            fmi3GetInt32(c, null(), 0, null_mut(), 0),
            fmi3GetNumberOfVariableDependencies(c, 4, &mut n),
            fmi3GetVariableDependencies(c, 4, null_mut(), null_mut(), null_mut(), null_mut(), 0),
            fmi3GetFMUState(c, &mut state),
            fmi3SetFMUState(c, state),
            fmi3FreeFMUState(c, &mut state),
            fmi3SerializedFMUStateSize(c, state, &mut n),
            fmi3SerializeFMUState(c, state, null_mut(), 0),
            fmi3DeserializeFMUState(c, null(), 0, &mut state),
            fmi3GetOutputDerivatives(c, null(), 0, null(), null_mut(), 0),
            fmi3DoStep(
                c,
                0.0,
                0.1,
                0,
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
            ),
            fmi3GetDirectionalDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0),
            fmi3EnterConfigurationMode(c),
            fmi3UpdateDiscreteStates(
                c,
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
            ),
            fmi3SetTime(c, 0.0),
            fmi3GetNumberOfContinuousStates(c, &mut n),
        ] {
            assert_eq!(status, Status::Error);
        }
    }
}

/// The unsupported functions answer fmi3Error with the reason, on a live instance too.
#[test]
fn unsupported_functions_say_why() {
    let fixture = Fixture::new("unsupported");
    let log = new_log();
    let c = fixture.instantiate(log);
    let mut n = 0usize;
    // SAFETY: c is live until fmi3FreeInstance; the unsupported functions read no argument.
    unsafe {
        assert_eq!(
            fmi3GetDirectionalDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0),
            Status::Error
        );
        assert!(last_error(log).contains("providesDirectionalDerivatives is false"));
        assert_eq!(
            fmi3GetAdjointDerivative(c, null(), 0, null(), 0, null(), 0, null_mut(), 0),
            Status::Error
        );
        assert_eq!(fmi3EnterConfigurationMode(c), Status::Error);
        assert!(last_error(log).contains("structural parameters"));
        assert_eq!(
            fmi3GetIntervalDecimal(c, null(), 0, null_mut(), null_mut()),
            Status::Error
        );
        assert!(last_error(log).contains("no clocks"));
        assert_eq!(fmi3GetNumberOfContinuousStates(c, &mut n), Status::Error);
        assert!(last_error(log).contains("co-simulation only"));
        assert_eq!(fmi3ActivateModelPartition(c, 0, 0.0), Status::Error);
        fmi3FreeInstance(c);
    }
}

#[test]
fn variable_dependencies_are_those_of_the_model_structure() {
    let fixture = Fixture::new("dependencies");
    let log = new_log();
    let c = fixture.instantiate(log);
    let count = |v: Variable| {
        let mut n = usize::MAX;
        // SAFETY: c is live; n is writable.
        let status = unsafe { fmi3GetNumberOfVariableDependencies(c, vr(v), &mut n) };
        assert_eq!(status, Status::Ok);
        n
    };
    assert_eq!(count(Variable::P), 0);
    assert_eq!(count(Variable::Pdot), 0);
    assert_eq!(count(Variable::Force), 0);
    assert_eq!(count(Variable::DryFrequency), 0);
    assert_eq!(count(Variable::WetFrequency), M);
    assert_eq!(count(Variable::AddedMass), M * M);
    // p̈ = (a + A)⁻¹ (f − d ṗ − c p): every element on every element of f.
    let n = count(Variable::Pddot);
    assert_eq!(n, M * M);
    let (mut dep, mut ind, mut ind_el, mut kind) = (
        vec![0usize; n],
        vec![0u32; n],
        vec![0usize; n],
        vec![0 as c_int; n],
    );
    // SAFETY: c is live; the four arrays have n elements.
    unsafe {
        let status = fmi3GetVariableDependencies(
            c,
            vr(Variable::Pddot),
            dep.as_mut_ptr(),
            ind.as_mut_ptr(),
            ind_el.as_mut_ptr(),
            kind.as_mut_ptr(),
            n,
        );
        assert_eq!(status, Status::Ok);
        assert_eq!(dep, vec![1, 1, 2, 2]);
        assert_eq!(ind, vec![vr(Variable::Force); n]);
        assert_eq!(ind_el, vec![1, 2, 1, 2]);
        assert_eq!(kind, vec![5; n], "fmi3Dependent");
        let status = fmi3GetVariableDependencies(
            c,
            vr(Variable::Pddot),
            dep.as_mut_ptr(),
            ind.as_mut_ptr(),
            ind_el.as_mut_ptr(),
            kind.as_mut_ptr(),
            1,
        );
        assert_eq!(status, Status::Error);
        assert!(last_error(log).contains("nDependencies = 1"));
        assert_eq!(
            fmi3GetNumberOfVariableDependencies(c, 99, &mut 0),
            Status::Error
        );
        assert_eq!(
            fmi3GetNumberOfVariableDependencies(c, 4, null_mut()),
            Status::Error
        );
        fmi3FreeInstance(c);
    }
}

fn get_state(c: InstanceHandle) -> FmuState {
    let mut state: FmuState = null_mut();
    // SAFETY: c is live; state is writable.
    assert_eq!(unsafe { fmi3GetFMUState(c, &mut state) }, Status::Ok);
    state
}

fn serialize(c: InstanceHandle, state: FmuState) -> Vec<u8> {
    let mut size = 0usize;
    // SAFETY: c and state are live; bytes has `size` elements.
    unsafe {
        assert_eq!(fmi3SerializedFMUStateSize(c, state, &mut size), Status::Ok);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), size),
            Status::Ok
        );
        assert_eq!(
            fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), size - 1),
            Status::Error
        );
        bytes
    }
}

fn deserialize(c: InstanceHandle, bytes: &[u8]) -> (Status, FmuState) {
    let mut state: FmuState = null_mut();
    // SAFETY: bytes is valid for its length; state is writable.
    let status = unsafe { fmi3DeserializeFMUState(c, bytes.as_ptr(), bytes.len(), &mut state) };
    (status, state)
}

/// Rollback with get/set, and a serialized state continued in a fresh instance: the same
/// trajectory to the bit. Stale, foreign and corrupt states are refused.
#[test]
fn fmu_state_round_trips() {
    let fixture = Fixture::new("state");
    let log = new_log();
    let c = fixture.instantiate(log);
    assert_eq!(set(c, &[Variable::Zeta], &[0.03, 0.01]), Status::Ok);
    assert_eq!(enter(c, 0.0, None), Status::Ok);
    // SAFETY: c is live.
    assert_eq!(unsafe { fmi3ExitInitializationMode(c) }, Status::Ok);
    assert_eq!(set(c, &[Variable::Force], &[10.0, 20.0]), Status::Ok);
    let run = |c, t0: f64| {
        let mut t = t0;
        for _ in 0..20 {
            assert_eq!(step(c, t, 0.05).0, Status::Ok, "{:?}", errors(log));
            t += 0.05;
        }
        get(c, &outputs()).1
    };
    assert_eq!(step(c, 0.0, 0.5).0, Status::Ok);
    let saved = get_state(c);
    let bytes = serialize(c, saved);
    let first = run(c, 0.5);
    // SAFETY: c and saved are live.
    assert_eq!(unsafe { fmi3SetFMUState(c, saved) }, Status::Ok);
    assert_eq!(get(c, &[Variable::Time]).1, vec![0.5]);
    assert_eq!(run(c, 0.5), first, "rollback");

    // A fresh instance, in state Instantiated, continues from the deserialized state.
    let log2 = new_log();
    let c2 = fixture.instantiate(log2);
    let (status, restored) = deserialize(c2, &bytes);
    assert_eq!(status, Status::Ok);
    // SAFETY: c2 and restored are live.
    assert_eq!(unsafe { fmi3SetFMUState(c2, restored) }, Status::Ok);
    assert_eq!(
        get(c2, &[Variable::Force, Variable::Zeta]).1,
        vec![10.0, 20.0, 0.03, 0.01]
    );
    assert_eq!(run(c2, 0.5), first, "deserialized");

    // Corrupt bytes, and the state of the FMI 2.0 FMU of the same model, are refused.
    let mut corrupt = bytes.clone();
    corrupt.truncate(bytes.len() - 3);
    assert_eq!(deserialize(c2, &corrupt).0, Status::Error);
    let c_2 = fmi2::instantiate(&fixture);
    fmi2::start(c_2, 0.0);
    let mut s2 = null_mut();
    let mut size = 0;
    // SAFETY: c_2 is live; the buffers are writable.
    let fmi2_bytes = unsafe {
        fmi2::get_state(c_2, &mut s2);
        fmi2::serialized_size(c_2, s2, &mut size);
        let mut b = vec![0u8; size];
        fmi2::serialize(c_2, s2, b.as_mut_ptr().cast(), size);
        b
    };
    fmi2::free(c_2);
    assert_eq!(deserialize(c2, &fmi2_bytes).0, Status::Error);
    assert!(!errors(log2).is_empty());

    // A state of another instance, a freed one, and NULL are refused, not dereferenced.
    // SAFETY: the pointers are checked by the FMU before use.
    unsafe {
        assert_eq!(fmi3SetFMUState(c2, saved), Status::Error);
        assert!(last_error(log2).contains("not a live state of this instance"));
        let mut s = saved;
        assert_eq!(fmi3FreeFMUState(c, &mut s), Status::Ok);
        assert!(s.is_null());
        assert_eq!(fmi3SetFMUState(c, saved), Status::Error);
        assert_eq!(fmi3SetFMUState(c, null_mut()), Status::Error);
        assert_eq!(fmi3GetFMUState(c, null_mut()), Status::Error);
        fmi3FreeInstance(c);
        fmi3FreeInstance(c2);
    }
}

/// xorshift64*: small, seeded, reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }
}

/// The phases the shadow of the random test models.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shadow {
    Instantiated,
    Init,
    Step,
    Terminated,
}

/// What a call must answer: OK, fmi3Error with a logged reason, or either (hostile values:
/// huge but finite, after which the shadow no longer knows whether the motion stays finite).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Expect {
    Legal,
    Illegal,
    Either,
}

/// What the shadow knows of an FMU state, to continue after restoring it.
#[derive(Clone, Copy, Debug)]
struct Record {
    phase: Shadow,
    time: f64,
    stop: Option<f64>,
    tainted: bool,
}

/// Random call sequences on one instance, with a shadow of its phase, time, stop time and FMU
/// states saying which calls are legal. For every call: no fmi3Fatal (no panic), a legal call
/// is answered fmi3OK, an illegal one fmi3Error with a message of that status in the log, and no
/// fmi3OK comes with a non-finite output. CI runs 4000 calls (well under a second); more with
///   WETMODES_FMI_CALLS=100000 WETMODES_FMI_SEED=7 cargo test --release --test fmi3_c_api random
#[test]
fn random_call_sequences_obey_the_rules() {
    let number = |name: &str, default: u64| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let calls = number("WETMODES_FMI_CALLS", 4000);
    let mut rng = Rng(number("WETMODES_FMI_SEED", 1).wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1);
    let fixture = Fixture::new("random");
    let log = new_log();
    let c = fixture.instantiate(log);
    let mut now = Record {
        phase: Shadow::Instantiated,
        time: 0.0,
        stop: None,
        tainted: false,
    };
    let mut states: Vec<(FmuState, Record)> = Vec::new();
    let mut failures = Vec::new();
    let mut counts = [0u64; 3];
    let bogus = &mut 0u64 as *mut u64 as FmuState;
    for n in 0..calls {
        log.lock().unwrap().clear();
        let either_if = |tainted: bool, legal: bool| match (legal, tainted) {
            (false, _) => Expect::Illegal,
            (true, true) => Expect::Either,
            (true, false) => Expect::Legal,
        };
        let mut outputs_read: Option<Vec<f64>> = None;
        let (call, expect, status): (String, Expect, Status) = match rng.below(15) {
            0 => {
                let start = rng.pick(&[0.0, 1.0, f64::NAN]);
                let stop = rng.pick(&[None, Some(start + 10.0), Some(start - 1.0)]);
                let legal = now.phase == Shadow::Instantiated
                    && start.is_finite()
                    && stop.is_none_or(|s| s >= start);
                let status = enter(c, start, stop);
                if status == Status::Ok {
                    now = Record {
                        phase: Shadow::Init,
                        time: start,
                        stop,
                        ..now
                    };
                }
                (
                    format!("enter({start}, {stop:?})"),
                    either_if(now.tainted, legal),
                    status,
                )
            }
            1 => {
                // SAFETY: c is live.
                let status = unsafe { fmi3ExitInitializationMode(c) };
                let legal = now.phase == Shadow::Init;
                if status == Status::Ok {
                    now.phase = Shadow::Step;
                }
                ("exit".into(), either_if(now.tainted, legal), status)
            }
            2 | 3 => {
                let h = rng.pick(&[0.01, 0.1, 1.0, -0.1, 1e300]);
                let t = rng.pick(&[now.time, now.time, now.time + 5.0]);
                let hostile = h > 1e3;
                let legal = now.phase == Shadow::Step
                    && h > 0.0
                    && t == now.time
                    && now
                        .stop
                        .is_none_or(|s| now.time + h <= s + 1e-9 * (s.abs() + h));
                let (status, last) = step(c, t, h);
                if status == Status::Ok {
                    now.time = last;
                    now.tainted |= hostile;
                }
                let expect = if legal && hostile {
                    Expect::Either
                } else {
                    either_if(now.tainted, legal)
                };
                (format!("step({t}, {h})"), expect, status)
            }
            4 => {
                // SAFETY: c is live.
                let status = unsafe { fmi3Terminate(c) };
                let legal = now.phase == Shadow::Step;
                if status == Status::Ok {
                    now.phase = Shadow::Terminated;
                }
                ("terminate".into(), either_if(now.tainted, legal), status)
            }
            5 => {
                // SAFETY: c is live.
                let status = unsafe { fmi3Reset(c) };
                now = Record {
                    phase: Shadow::Instantiated,
                    time: 0.0,
                    stop: None,
                    tainted: false,
                };
                ("reset".into(), Expect::Legal, status)
            }
            6 | 7 => {
                let (status, values) = get(c, &outputs());
                outputs_read = Some(values);
                let legal = now.phase != Shadow::Instantiated;
                ("get outputs".into(), either_if(now.tainted, legal), status)
            }
            8 => {
                let value = rng.pick(&[1e3, -2e4, f64::NAN, 1e300]);
                let legal = now.phase != Shadow::Terminated && value.is_finite();
                let status = set(c, &[Variable::Force], &[value, -value]);
                let expect = if legal && value.abs() > 1e10 {
                    Expect::Either
                } else {
                    either_if(now.tainted, legal)
                };
                if status == Status::Ok && value.abs() > 1e10 {
                    now.tainted = true;
                }
                (format!("set f = {value}"), expect, status)
            }
            9 => {
                let value = rng.pick(&[0.05, 0.5, -1.0]);
                let legal =
                    matches!(now.phase, Shadow::Instantiated | Shadow::Init) && value >= 0.0;
                let status = set(c, &[Variable::Zeta], &[value, value]);
                (
                    format!("set zeta = {value}"),
                    either_if(now.tainted, legal),
                    status,
                )
            }
            10 => {
                let mut state: FmuState = null_mut();
                // SAFETY: c is live; state is writable.
                let status = unsafe { fmi3GetFMUState(c, &mut state) };
                if status == Status::Ok {
                    states.push((state, now));
                }
                ("get state".into(), either_if(now.tainted, true), status)
            }
            11 => {
                let pick =
                    (!states.is_empty() && rng.below(4) != 0).then(|| rng.below(states.len()));
                let state = pick.map_or(bogus, |k| states[k].0);
                // SAFETY: c is live; the FMU checks the state pointer before any use.
                let status = unsafe { fmi3SetFMUState(c, state) };
                if let (Some(k), Status::Ok) = (pick, status) {
                    now = states[k].1;
                }
                let tainted = pick.is_some_and(|k| states[k].1.tainted);
                (
                    "set state".into(),
                    either_if(tainted, pick.is_some()),
                    status,
                )
            }
            12 if !states.is_empty() => {
                let k = rng.below(states.len());
                let (mut state, _) = states.swap_remove(k);
                // SAFETY: c is live; state is a live state of c.
                let status = unsafe { fmi3FreeFMUState(c, &mut state) };
                ("free state".into(), Expect::Legal, status)
            }
            13 if !states.is_empty() => {
                let k = rng.below(states.len());
                let (state, record) = states[k];
                let mut bytes = serialize(c, state);
                let tamper = rng.below(3) == 0;
                if tamper {
                    let i = rng.below(bytes.len());
                    bytes[i] ^= 0x5a;
                }
                let (status, restored) = deserialize(c, &bytes);
                if status == Status::Ok {
                    let record = if tamper {
                        Record {
                            tainted: true,
                            ..record
                        }
                    } else {
                        record
                    };
                    states.push((restored, record));
                }
                let expect = if tamper {
                    Expect::Either
                } else {
                    Expect::Legal
                };
                (format!("deserialize (tampered: {tamper})"), expect, status)
            }
            14 => {
                let order = rng.pick(&[1, 2, 3]);
                let mut values = [0.0; M];
                // SAFETY: c is live; one value reference and order, M values.
                let status = unsafe {
                    fmi3GetOutputDerivatives(
                        c,
                        [vr(Variable::Pdot)].as_ptr(),
                        1,
                        [order].as_ptr(),
                        values.as_mut_ptr(),
                        M,
                    )
                };
                outputs_read = Some(values.to_vec());
                let legal = matches!(now.phase, Shadow::Step | Shadow::Terminated) && order <= 2;
                (
                    format!("output derivative {order}"),
                    either_if(now.tainted, legal),
                    status,
                )
            }
            _ => {
                // SAFETY: c is live; the unsupported functions read no argument.
                let status = unsafe { fmi3EnterEventMode(c) };
                ("enter event mode".into(), Expect::Illegal, status)
            }
        };
        // The reason of a refusal is logged with the refusal's status.
        let logged = !errors(log).is_empty();
        counts[expect as usize] += 1;
        let ok = match expect {
            Expect::Legal => status == Status::Ok,
            Expect::Illegal => status == Status::Error && logged,
            Expect::Either => status == Status::Ok || (status == Status::Error && logged),
        };
        if !ok {
            failures.push(format!(
                "call {n}: {call} in {now:?}: {expect:?} answered {status:?}, log {:?}",
                log.lock().unwrap()
            ));
        }
        if let (Some(values), Status::Ok) = (&outputs_read, status)
            && values.iter().any(|v| !v.is_finite())
        {
            failures.push(format!("call {n}: {call} answered fmi3OK with {values:?}"));
        }
        if failures.len() > 5 {
            break;
        }
    }
    println!(
        "{calls} calls: legal {}, illegal {}, either {}",
        counts[0], counts[1], counts[2]
    );
    assert!(failures.is_empty(), "{failures:#?}");
    assert!(
        counts.iter().all(|&k| k > calls / 20),
        "every kind of call was made: {counts:?}"
    );
    // SAFETY: c is live and not used afterwards.
    unsafe { fmi3FreeInstance(c) };
}

/// The hemisphere with two points (tests/common), its own density, so its own added-mass cache
/// entry.
fn point_model() -> wetmodes::model::Model {
    common::hemisphere_with_points(1013.0)
}

/// The point ports as 3-vectors: FMI 3.0 `bow.force` etc. carry the FMI 2.0 scalars
/// `bow.force[1..3]`. The same point loads through both interfaces of one model give the same
/// outputs (p, ṗ, p̈ and every point motion) bit for bit, step by step, with loads changing at
/// communication points; so do the output derivatives of the point motions. The point inputs
/// are all-or-nothing like the others, the point accelerations depend on every input, and an
/// FMU state carries the point loads.
#[test]
fn point_ports_are_3_vectors_matching_the_fmi2_scalars_bit_for_bit() {
    use wetmodes::fmi::variables::Layout as Layout2;
    use wetmodes::fmi2::types::Status as Status2;
    use wetmodes::fmi3::variables::Layout as Layout3;
    let model = point_model();
    let fixture = Fixture::with_model("points", &model);
    let layout3 = Layout3::with_points(M, &model.points);
    let layout2 = Layout2::with_points(M, &model.points);
    let vr3 = |name: &str| {
        let v = *layout3
            .variables()
            .iter()
            .find(|&&v| layout3.name(v) == name)
            .unwrap_or_else(|| panic!("no FMI 3.0 variable {name}"));
        (layout3.value_reference(v), layout3.len(v))
    };
    let vr2 = |name: &str| {
        let v = layout2
            .variables()
            .find(|&v| layout2.name(v) == name)
            .unwrap_or_else(|| panic!("no FMI 2.0 variable {name}"));
        layout2.value_reference(v)
    };
    let get3 = |c: InstanceHandle, names: &[&str]| {
        let (vrs, sizes): (Vec<u32>, Vec<usize>) = names.iter().map(|n| vr3(n)).unzip();
        let n: usize = sizes.iter().sum();
        let mut out = vec![f64::NAN; n];
        // SAFETY: vrs has nvr elements, out n.
        let status = unsafe { fmi3GetFloat64(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), n) };
        (status, out)
    };
    let set3 = |c: InstanceHandle, names: &[&str], values: &[f64]| {
        let vrs: Vec<u32> = names.iter().map(|n| vr3(n).0).collect();
        // SAFETY: vrs has nvr elements, values its length.
        unsafe { fmi3SetFloat64(c, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }
    };
    // The FMI 2.0 scalars of the FMI 3.0 variables `names`, in serialized order.
    let scalars = |names: &[&str]| -> Vec<u32> {
        names
            .iter()
            .flat_map(|&name| (1..=vr3(name).1).map(move |k| format!("{name}[{k}]")))
            .map(|n| vr2(&n))
            .collect()
    };
    let get2 = |c: fmi2_api::Component, vrs: &[u32]| {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of nvr elements.
        let status = unsafe { fmi2_api::fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(status, Status2::Ok);
        out
    };
    let set2 = |c: fmi2_api::Component, vrs: &[u32], values: &[f64]| {
        // SAFETY: arrays of nvr elements.
        let status = unsafe { fmi2_api::fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        assert_eq!(status, Status2::Ok);
    };

    let inputs = ["bow.force", "bow.moment", "engine.force"];
    let outputs = [
        "p",
        "pdot",
        "pddot",
        "bow.displacement",
        "bow.velocity",
        "bow.acceleration",
        "bow.rotation",
        "bow.angular_velocity",
        "engine.displacement",
        "engine.velocity",
        "engine.acceleration",
    ];
    let inputs2 = scalars(&inputs);
    let outputs2 = scalars(&outputs);
    assert_eq!(inputs2.len(), 9);
    assert_eq!(outputs2.len(), 3 * M + 8 * 3);

    let log = new_log();
    let c = fixture.instantiate(log);
    let c2 = fmi2::instantiate(&fixture);
    // Point loads set before initialization count from the start, as in FMI 2.0.
    let first = [
        1.0e3, -2.0e2, 5.0e3, 30.0, -40.0, 10.0, -7.0e2, 1.5e3, 2.0e2,
    ];
    assert_eq!(set3(c, &inputs, &first), Status::Ok);
    set2(c2, &inputs2, &first);
    assert_eq!(get3(c, &inputs), (Status::Ok, first.to_vec()));
    assert_eq!(enter(c, 0.0, None), Status::Ok);
    // SAFETY: c is live.
    assert_eq!(unsafe { fmi3ExitInitializationMode(c) }, Status::Ok);
    fmi2::start(c2, 0.0);
    let (status, out) = get3(c, &outputs);
    assert_eq!(status, Status::Ok);
    assert_eq!(out, get2(c2, &outputs2));
    let mut t = 0.0;
    let mut moved = 0.0f64;
    for k in 0..120 {
        if k % 40 == 20 {
            // Loads change at a communication point.
            let load: Vec<f64> = first.iter().map(|x| -0.5 * x + k as f64).collect();
            assert_eq!(set3(c, &inputs, &load), Status::Ok);
            set2(c2, &inputs2, &load);
        }
        let h = if k % 3 == 0 { 0.02 } else { 0.01 };
        assert_eq!(step(c, t, h).0, Status::Ok, "{:?}", errors(log));
        fmi2::step(c2, t, h);
        t += h;
        let (status, out) = get3(c, &outputs);
        assert_eq!(status, Status::Ok);
        assert_eq!(out, get2(c2, &outputs2), "at t = {t}");
        moved = moved.max(out[3 * M].abs());
    }
    assert!(moved > 1e-9, "the bow moves: {moved}");

    // Output derivatives of the point motions: orders 1 and 2, against FMI 2.0's.
    let motions = ["bow.displacement", "bow.rotation", "engine.velocity"];
    let motion_vrs: Vec<u32> = motions.iter().map(|n| vr3(n).0).collect();
    let motion_vrs2 = scalars(&motions);
    for order in [1, 2] {
        let mut out = vec![f64::NAN; 9];
        let orders = [order as c_int; 3];
        // SAFETY: arrays of nvr elements, out 9.
        let status = unsafe {
            fmi3GetOutputDerivatives(
                c,
                motion_vrs.as_ptr(),
                3,
                orders.as_ptr(),
                out.as_mut_ptr(),
                9,
            )
        };
        assert_eq!(status, Status::Ok, "{:?}", errors(log));
        let mut out2 = vec![f64::NAN; 9];
        let orders2 = [order as c_int; 9];
        // SAFETY: arrays of nvr elements.
        let status = unsafe {
            fmi2_api::fmi2GetRealOutputDerivatives(
                c2,
                motion_vrs2.as_ptr(),
                9,
                orders2.as_ptr(),
                out2.as_mut_ptr(),
            )
        };
        assert_eq!(status, Status2::Ok);
        assert_eq!(out, out2, "order {order}");
    }
    // d/dt bow.displacement = bow.velocity.
    let (_, velocity) = get3(c, &["bow.velocity"]);
    let mut rate = vec![f64::NAN; 3];
    // SAFETY: arrays of nvr elements, rate 3.
    unsafe {
        fmi3GetOutputDerivatives(c, &vr3("bow.displacement").0, 1, &1, rate.as_mut_ptr(), 3);
    }
    assert_eq!(rate, velocity);

    // All or nothing: a NaN in the third element of a point force changes nothing; a point
    // output cannot be set; nValues counts 3 per point variable.
    let before = get3(c, &inputs).1;
    let status = set3(c, &["bow.force"], &[1.0, 2.0, f64::NAN]);
    assert_eq!(status, Status::Error);
    assert!(
        last_error(log).contains("bow.force[3] = NaN"),
        "{}",
        last_error(log)
    );
    assert_eq!(get3(c, &inputs).1, before);
    assert_eq!(set3(c, &["bow.velocity"], &[0.0; 3]), Status::Error);
    assert!(
        last_error(log).contains("bow.velocity is an output"),
        "{}",
        last_error(log)
    );
    let bow = vr3("bow.force").0;
    // SAFETY: one value reference, two values.
    let status = unsafe { fmi3SetFloat64(c, &bow, 1, [1.0, 2.0].as_ptr(), 2) };
    assert_eq!(status, Status::Error);
    assert!(
        last_error(log).contains("nValues = 2"),
        "{}",
        last_error(log)
    );
    assert_eq!(get3(c, &inputs).1, before);

    // An FMU state carries the point loads: set other loads, restore, continue like FMI 2.0.
    let state = get_state(c);
    assert_eq!(set3(c, &inputs, &[9.0; 9]), Status::Ok);
    // SAFETY: c and state are live.
    assert_eq!(unsafe { fmi3SetFMUState(c, state) }, Status::Ok);
    assert_eq!(get3(c, &inputs).1, before);
    assert_eq!(step(c, t, 0.01).0, Status::Ok);
    fmi2::step(c2, t, 0.01);
    assert_eq!(get3(c, &outputs).1, get2(c2, &outputs2));

    // Dependencies: each element of bow.acceleration on every element of every input (f and
    // the 9 point load components), kind fmi3Dependent; the point displacement on none.
    let count = |name: &str| {
        let mut n = usize::MAX;
        // SAFETY: c is live; n is writable.
        let status = unsafe { fmi3GetNumberOfVariableDependencies(c, vr3(name).0, &mut n) };
        assert_eq!(status, Status::Ok);
        n
    };
    assert_eq!(count("bow.displacement"), 0);
    assert_eq!(count("bow.force"), 0);
    assert_eq!(count("pddot"), M * (M + 9));
    let n = count("bow.acceleration");
    assert_eq!(n, 3 * (M + 9));
    let (mut dep, mut ind, mut ind_el, mut kind) = (
        vec![0usize; n],
        vec![0u32; n],
        vec![0usize; n],
        vec![0 as c_int; n],
    );
    // SAFETY: c is live; the four arrays have n elements.
    let status = unsafe {
        fmi3GetVariableDependencies(
            c,
            vr3("bow.acceleration").0,
            dep.as_mut_ptr(),
            ind.as_mut_ptr(),
            ind_el.as_mut_ptr(),
            kind.as_mut_ptr(),
            n,
        )
    };
    assert_eq!(status, Status::Ok);
    let independents: Vec<(u32, usize)> = std::iter::repeat_n((vr(Variable::Force), M), 1)
        .chain(inputs.iter().map(|n| vr3(n)))
        .flat_map(|(vr, len)| (1..=len).map(move |k| (vr, k)))
        .collect();
    for (e, row) in dep.chunks(M + 9).enumerate() {
        assert!(row.iter().all(|&d| d == e + 1));
    }
    let pairs: Vec<(u32, usize)> = ind.iter().copied().zip(ind_el.iter().copied()).collect();
    assert_eq!(pairs[..M + 9], independents[..]);
    assert_eq!(kind, vec![5; n]);
    // SAFETY: c and state are live; not used afterwards.
    unsafe {
        let mut state = state;
        fmi3FreeFMUState(c, &mut state);
        fmi3FreeInstance(c);
    }
    fmi2::free(c2);
}

/// The FMI 2.0 C functions and component type, for the point-port comparison.
mod fmi2_api {
    pub use wetmodes::fmi2::{Component, fmi2GetReal, fmi2GetRealOutputDerivatives, fmi2SetReal};
}
