//! A small in-process FMI master for the reliability tests: temporary FMU folders, a logger that
//! records what each instance says, and typed wrappers of the exported C functions.
//!
//! The logger is a non-variadic function standing in for the variadic fmi2CallbackLogger (same
//! registers on x86-64 SysV: the FMU always passes "%s" and exactly one string argument).
#![allow(dead_code)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::ptr::null_mut;
use std::sync::Mutex;

use wetmodes::example::bodies::floating_hemisphere_model;
use wetmodes::fmi::bem_options::{BemOptions, OPTIONS_FILE};
use wetmodes::fmi::resources::{BAKED_FILE, MODEL_FILE, guid};
use wetmodes::fmi::variables::{Layout, Variable};
use wetmodes::fmi2::types::{CallbackFunctions, CallbackLogger, Status};
use wetmodes::fmi2::*;

/// Number of modes of the test hemisphere.
pub const M: usize = 2;

/// The messages one instance logged, as (status, category, text).
pub type Log = Mutex<Vec<(c_int, String, String)>>;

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
        let category = CStr::from_ptr(category).to_string_lossy().into_owned();
        let text = CStr::from_ptr(text).to_string_lossy().into_owned();
        log.lock().unwrap().push((status, category, text));
    }
}

pub fn callbacks(log: &'static Log) -> CallbackFunctions {
    type Fixed = extern "C" fn(
        *mut c_void,
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const c_char,
    );
    type Variadic =
        unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, ...);
    // SAFETY: see the file comment: the FMU calls with exactly these six arguments.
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

pub fn new_log() -> &'static Log {
    Box::leak(Box::new(Mutex::new(Vec::new())))
}

/// Writes an FMU's resources into the folder `resources`: the model file `model`, the BEM
/// `options` and, if given, the baked added mass `baked`, as `wetmodes fmu` packages them;
/// returns their guid.
pub fn write_resources(
    resources: &Path,
    model: &[u8],
    options: &BemOptions,
    baked: Option<&[u8]>,
) -> String {
    std::fs::create_dir_all(resources).unwrap();
    let options = options.to_json();
    std::fs::write(resources.join(MODEL_FILE), model).unwrap();
    std::fs::write(resources.join(OPTIONS_FILE), &options).unwrap();
    if let Some(baked) = baked {
        std::fs::write(resources.join(BAKED_FILE), baked).unwrap();
    }
    guid(model, options.as_bytes(), baked)
}

/// A temporary FMU folder with resources/model.json and the default BEM options.
pub struct Fixture {
    dir: PathBuf,
    pub guid: String,
    pub uri: String,
}

impl Fixture {
    pub fn new(tag: &str, bytes: &[u8]) -> Fixture {
        let dir =
            std::env::temp_dir().join(format!("wetmodes-reliab-{tag}-{}", std::process::id()));
        let resources = dir.join("resources");
        Fixture {
            guid: write_resources(&resources, bytes, &BemOptions::default(), None),
            uri: format!("file://{}", resources.display()),
            dir,
        }
    }

    /// The floating hemisphere (radius 2 m, 48 panels, modes P1 and P3) at `density`: each test
    /// that needs its own added-mass cache entry takes its own density (the guid differs).
    pub fn hemisphere(tag: &str, density: f64) -> Fixture {
        let mut model =
            floating_hemisphere_model(2.0, 4, &[(1, 0.8, 5000.0), (3, 2.1, 3000.0)]).unwrap();
        model.fluid.density = density;
        Fixture::new(tag, model.to_json().as_bytes())
    }

    pub fn instantiate(&self, log: &'static Log) -> Component {
        self.instantiate_logging(log, false)
    }

    /// fmi2Instantiate with loggingOn = `logging` (progress messages are logged only then).
    pub fn instantiate_logging(&self, log: &'static Log, logging: bool) -> Component {
        let name = CString::new("hull").unwrap();
        let guid = CString::new(self.guid.clone()).unwrap();
        let uri = CString::new(self.uri.clone()).unwrap();
        let cb = callbacks(log);
        // SAFETY: valid C strings and callbacks for the call.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                uri.as_ptr(),
                &cb,
                0,
                c_int::from(logging),
            )
        };
        assert!(!c.is_null(), "{:?}", log.lock().unwrap());
        c
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

pub fn vr(v: Variable) -> u32 {
    Layout::new(M).value_reference(v)
}

/// The texts an instance logged with a status of at least fmi2Error.
pub fn errors(log: &Log) -> Vec<String> {
    log.lock()
        .unwrap()
        .iter()
        .filter(|(s, _, _)| *s >= Status::Error as c_int)
        .map(|(_, _, t)| t.clone())
        .collect()
}

pub fn get(c: Component, vars: &[Variable]) -> (Status, Vec<f64>) {
    let vrs: Vec<u32> = vars.iter().map(|&v| vr(v)).collect();
    let mut out = vec![0.0; vrs.len()];
    // SAFETY: arrays of nvr elements.
    let status = unsafe { fmi2GetReal(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
    (status, out)
}

pub fn set(c: Component, vars: &[Variable], values: &[f64]) -> Status {
    let vrs: Vec<u32> = vars.iter().map(|&v| vr(v)).collect();
    // SAFETY: arrays of nvr elements.
    unsafe { fmi2SetReal(c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
}

pub fn setup(c: Component, start: f64, stop: Option<f64>) -> Status {
    // SAFETY: c is a live instance.
    unsafe {
        fmi2SetupExperiment(
            c,
            0,
            0.0,
            start,
            c_int::from(stop.is_some()),
            stop.unwrap_or(0.0),
        )
    }
}

pub fn enter(c: Component) -> Status {
    // SAFETY: c is a live instance.
    unsafe { fmi2EnterInitializationMode(c) }
}

pub fn exit(c: Component) -> Status {
    // SAFETY: c is a live instance.
    unsafe { fmi2ExitInitializationMode(c) }
}

pub fn step(c: Component, t: f64, h: f64) -> Status {
    // SAFETY: c is a live instance.
    unsafe { fmi2DoStep(c, t, h, 1) }
}

/// fmi2GetFMUstate into a new state.
pub fn get_state(c: Component) -> (Status, FmuState) {
    let mut state: FmuState = null_mut();
    // SAFETY: c is live, state is writable.
    let status = unsafe { fmi2GetFMUstate(c, &mut state) };
    (status, state)
}

pub fn set_state(c: Component, state: FmuState) -> Status {
    // SAFETY: c is live; the FMU checks the state pointer itself.
    unsafe { fmi2SetFMUstate(c, state) }
}

/// fmi2SerializeFMUstate of a state into bytes.
pub fn serialize(c: Component, state: FmuState) -> Vec<u8> {
    let mut size = 0usize;
    // SAFETY: c and state are live.
    unsafe {
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), Status::Ok);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr().cast(), size),
            Status::Ok
        );
        bytes
    }
}

pub fn deserialize(c: Component, bytes: &[u8]) -> (Status, FmuState) {
    let mut state: FmuState = null_mut();
    // SAFETY: bytes is valid for its length; state is writable.
    let status =
        unsafe { fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut state) };
    (status, state)
}

pub fn free(c: Component) {
    // SAFETY: c is live and not used afterwards.
    unsafe { fmi2FreeInstance(c) }
}

/// p, ṗ, p̈ of every mode: the outputs.
pub fn outputs() -> Vec<Variable> {
    (0..M)
        .flat_map(|i| [Variable::P(i), Variable::Pdot(i), Variable::Pddot(i)])
        .collect()
}

/// An fmi3LogMessageCallback that records into the `Log` passed as the instance environment.
pub extern "C" fn capture3(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
) {
    // SAFETY: env is the &Log the test passed; the strings are valid C strings for the call.
    unsafe {
        let log = &*(env as *const Log);
        let category = CStr::from_ptr(category).to_string_lossy().into_owned();
        let text = CStr::from_ptr(text).to_string_lossy().into_owned();
        log.lock().unwrap().push((status, category, text));
    }
}

/// fmi3InstantiateCoSimulation of the resources folder `resources` with the instantiation token
/// `token`, logging on into `log` (NULL if refused).
pub fn instantiate_fmi3(
    resources: &Path,
    token: &str,
    log: &'static Log,
) -> wetmodes::fmi3::InstanceHandle {
    let name = CString::new("hull").unwrap();
    let token = CString::new(token).unwrap();
    let resources = CString::new(format!("{}/", resources.display())).unwrap();
    // SAFETY: valid C strings and callback for the call.
    unsafe {
        wetmodes::fmi3::fmi3InstantiateCoSimulation(
            name.as_ptr(),
            token.as_ptr(),
            resources.as_ptr(),
            0,
            1,
            0,
            0,
            std::ptr::null(),
            0,
            log as *const Log as *mut c_void,
            Some(capture3),
            null_mut(),
        )
    }
}

/// Initializes the FMI 3.0 instance `c` (at its parameters' start values), reads A (M×M, row by
/// row) and frees the instance.
pub fn fmi3_added_mass(c: wetmodes::fmi3::InstanceHandle) -> Vec<f64> {
    use wetmodes::fmi3::types::Status as Status3;
    use wetmodes::fmi3::variables::Variable as Variable3;
    use wetmodes::fmi3::*;
    let n = M * M;
    let mut a = vec![0.0; n];
    let vr = Variable3::AddedMass.value_reference();
    // SAFETY: a live instance; an array of n values; the instance is freed once.
    unsafe {
        assert_eq!(
            fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0),
            Status3::Ok
        );
        assert_eq!(fmi3ExitInitializationMode(c), Status3::Ok);
        assert_eq!(fmi3GetFloat64(c, &vr, 1, a.as_mut_ptr(), n), Status3::Ok);
        fmi3FreeInstance(c);
    }
    a
}

/// The texts of every message in `log`, one a line.
pub fn texts(log: &Log) -> String {
    let entries = log.lock().unwrap();
    let lines: Vec<&str> = entries.iter().map(|(_, _, text)| text.as_str()).collect();
    lines.join("\n")
}
