//! The 34 functions of the FMI 2.0 common and co-simulation interfaces, exported unprefixed from
//! the shared library. Each checks its pointers, catches any panic (answering fmi2Fatal), and
//! hands the work to [`Instance`].
#![allow(non_snake_case)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::instance::Instance;
use super::resources;
use super::types::{
    CO_SIMULATION, CallbackFunctions, Category, DO_STEP_STATUS, FMI2_FALSE, LAST_SUCCESSFUL_TIME,
    Logger, PENDING_STATUS, Status, TERMINATED,
};

/// fmi2Component: a pointer to a boxed [`Instance`].
pub type Component = *mut c_void;
/// fmi2FMUstate: a pointer to a boxed [`Snapshot`].
pub type FmuState = *mut c_void;

/// A panic's message, for the log.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs `work` on the instance behind `c`: fmi2Error for NULL, fmi2Fatal for a panic.
///
/// # Safety
/// `c` is NULL or a pointer returned by fmi2Instantiate and not yet freed.
unsafe fn with_instance(
    c: Component,
    call: &str,
    work: impl FnOnce(&mut Instance) -> Status,
) -> Status {
    if c.is_null() {
        return Status::Error;
    }
    // SAFETY: by the contract above, c points to a live Instance used by one thread at a time.
    let instance = unsafe { &mut *(c as *mut Instance) };
    match catch_unwind(AssertUnwindSafe(|| work(&mut *instance))) {
        Ok(status) => status,
        Err(payload) => {
            instance.set_fatal();
            let text = format!("{call}: internal error: {}", panic_text(&*payload));
            // The logger may itself be what panicked; never unwind into the master.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                instance.logger.log(Status::Fatal, Category::Error, &text)
            }));
            Status::Fatal
        }
    }
}

/// The n elements at `ptr`, or `None` if `ptr` is NULL while n > 0.
///
/// # Safety
/// A non-NULL `ptr` points to n valid elements for the lifetime `'a`.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: see the contract.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// Like [`slice`], mutable.
///
/// # Safety
/// A non-NULL `ptr` points to n valid, writable elements for the lifetime `'a`.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: see the contract.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

/// A C string argument as UTF-8, or the reason it is not one.
///
/// # Safety
/// A non-NULL `ptr` points to a NUL-terminated string.
unsafe fn text<'a>(ptr: *const c_char, what: &str) -> Result<&'a str, String> {
    if ptr.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: see the contract.
    unsafe { CStr::from_ptr(ptr) }
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}

fn null_argument(instance: &Instance, call: &str, argument: &str) -> Status {
    instance.error(&format!("{call}: argument {argument} is NULL"))
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// The arguments follow FMI 2.0 §2.1.5: C strings NUL-terminated, `functions` valid for the call.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    fmu_guid: *const c_char,
    fmu_resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: c_int,
    logging_on: c_int,
) -> Component {
    if functions.is_null() {
        // Without callbacks there is no logger to explain the failure to.
        return std::ptr::null_mut();
    }
    // SAFETY: functions is non-NULL and valid for this call; the struct is copied, the
    // functions it points to stay valid for the life of the instance.
    let callbacks = unsafe { *functions };
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: the C strings are NUL-terminated or NULL (checked in `text`).
        let name = unsafe { text(instance_name, "instanceName") };
        let logger_name = CString::new(name.clone().unwrap_or("")).unwrap_or_default();
        let logger = Logger::new(callbacks, logger_name, logging_on != FMI2_FALSE);
        let fail = |reason: String| {
            logger.log(
                Status::Error,
                Category::Error,
                &format!("fmi2Instantiate: {reason}"),
            );
            std::ptr::null_mut()
        };
        match name {
            Err(e) => return fail(e),
            Ok("") => return fail("instanceName is empty".to_string()),
            Ok(_) => {}
        }
        if fmu_type != CO_SIMULATION {
            return fail(format!(
                "fmuType {fmu_type} requested, this FMU supports co-simulation (fmi2CoSimulation = 1) only"
            ));
        }
        // SAFETY: as above.
        let guid = match unsafe { text(fmu_guid, "fmuGUID") } {
            Ok(g) => g,
            Err(e) => return fail(e),
        };
        let location = if fmu_resource_location.is_null() {
            ""
        } else {
            // SAFETY: as above.
            match unsafe { text(fmu_resource_location, "fmuResourceLocation") } {
                Ok(l) => l,
                Err(e) => return fail(e),
            }
        };
        let bundled = match resources::load_model(location) {
            Ok(b) => b,
            Err(e) => return fail(e),
        };
        if bundled.guid != guid {
            return fail(format!(
                "fmuGUID {guid} does not match this FMU: {} gives {} (modelDescription.xml and \
                 resources/model.json are from different FMUs)",
                bundled.path.display(),
                bundled.guid
            ));
        }
        let message = format!(
            "instantiated {} ({} modes, {} panels) from {}",
            bundled.guid,
            bundled.model.mode_count(),
            bundled.model.mesh.panels.len(),
            bundled.path.display()
        );
        let instance = Instance::new(logger, bundled);
        instance
            .logger
            .log(Status::Ok, Category::Progress, &message);
        Box::into_raw(Box::new(instance)) as Component
    }));
    result.unwrap_or(std::ptr::null_mut())
}

/// # Safety
/// `c` is NULL or a live instance; it must not be used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: c came from Box::into_raw in fmi2Instantiate and is freed once.
    let instance = unsafe { Box::from_raw(c as *mut Instance) };
    let _ = catch_unwind(AssertUnwindSafe(|| drop(instance)));
}

/// # Safety
/// `c` is NULL or a live instance; `categories` points to n C strings.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Component,
    logging_on: c_int,
    n_categories: usize,
    categories: *const *const c_char,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SetDebugLogging", |instance| {
            let Some(pointers) = slice(categories, n_categories) else {
                return null_argument(instance, "fmi2SetDebugLogging", "categories");
            };
            let mut names = Vec::with_capacity(pointers.len());
            for &p in pointers {
                match text(p, "a category") {
                    Ok(name) => names.push(name.to_string()),
                    Err(e) => return instance.error(&format!("fmi2SetDebugLogging: {e}")),
                }
            }
            match instance
                .logger
                .set_debug_logging(logging_on != FMI2_FALSE, &names)
            {
                Ok(()) => Status::Ok,
                Err(e) => instance.error(&format!("fmi2SetDebugLogging: {e}")),
            }
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Component,
    _tolerance_defined: c_int,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: c_int,
    stop_time: f64,
) -> Status {
    let stop_time = (stop_time_defined != FMI2_FALSE).then_some(stop_time);
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2SetupExperiment", |i| {
            i.setup_experiment(start_time, stop_time)
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2EnterInitializationMode", |i| {
            i.enter_initialization_mode()
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2ExitInitializationMode", |i| {
            i.exit_initialization_mode()
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe { with_instance(c, "fmi2Terminate", Instance::terminate) }
}

/// # Safety
/// `c` is NULL or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe { with_instance(c, "fmi2Reset", Instance::reset) }
}

/// # Safety
/// `c` is NULL or a live instance; `vr` and `value` point to nvr elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Component,
    vr: *const u32,
    nvr: usize,
    value: *mut f64,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetReal", |instance| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(instance, "fmi2GetReal", "vr");
            };
            let Some(values) = slice_mut(value, nvr) else {
                return null_argument(instance, "fmi2GetReal", "value");
            };
            instance.get_real(vrs, values)
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `vr` and `value` point to nvr elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Component,
    vr: *const u32,
    nvr: usize,
    value: *const f64,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SetReal", |instance| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(instance, "fmi2SetReal", "vr");
            };
            let Some(values) = slice(value, nvr) else {
                return null_argument(instance, "fmi2SetReal", "value");
            };
            instance.set_real(vrs, values)
        })
    }
}

/// The FMU has no Integer, Boolean or String variables: nvr = 0 is fine, any reference unknown.
///
/// # Safety
/// `c` is NULL or a live instance; `vr` and `value` point to nvr elements.
unsafe fn no_variables_of_type<T>(
    c: Component,
    call: &str,
    vr: *const u32,
    nvr: usize,
    value: *const T,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, call, |instance| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_argument(instance, call, "vr");
            };
            if slice(value, nvr).is_none() {
                return null_argument(instance, call, "value");
            }
            match vrs.first() {
                None => Status::Ok,
                Some(vr) => instance.error(&format!(
                    "{call}: unknown value reference {vr} (this FMU has only Real variables)"
                )),
            }
        })
    }
}

/// # Safety
/// See [`no_variables_of_type`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Component,
    vr: *const u32,
    nvr: usize,
    value: *mut c_int,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe { no_variables_of_type(c, "fmi2GetInteger", vr, nvr, value.cast_const()) }
}

/// # Safety
/// See [`no_variables_of_type`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Component,
    vr: *const u32,
    nvr: usize,
    value: *mut c_int,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe { no_variables_of_type(c, "fmi2GetBoolean", vr, nvr, value.cast_const()) }
}

/// # Safety
/// See [`no_variables_of_type`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Component,
    vr: *const u32,
    nvr: usize,
    value: *mut *const c_char,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe { no_variables_of_type(c, "fmi2GetString", vr, nvr, value.cast_const()) }
}

/// # Safety
/// See [`no_variables_of_type`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Component,
    vr: *const u32,
    nvr: usize,
    value: *const c_int,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe { no_variables_of_type(c, "fmi2SetInteger", vr, nvr, value) }
}

/// # Safety
/// See [`no_variables_of_type`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Component,
    vr: *const u32,
    nvr: usize,
    value: *const c_int,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe { no_variables_of_type(c, "fmi2SetBoolean", vr, nvr, value) }
}

/// # Safety
/// See [`no_variables_of_type`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Component,
    vr: *const u32,
    nvr: usize,
    value: *const *const c_char,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe { no_variables_of_type(c, "fmi2SetString", vr, nvr, value) }
}

/// # Safety
/// `c` is NULL or a live instance; `state` is NULL or points to NULL or to a state of this FMU.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, state: *mut FmuState) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetFMUstate", |instance| {
            if state.is_null() {
                return null_argument(instance, "fmi2GetFMUstate", "FMUstate");
            }
            let snapshot = match instance.snapshot() {
                Ok(s) => s,
                Err(status) => return status,
            };
            if (*state).is_null() {
                *state = instance.keep_state(snapshot) as FmuState;
            } else {
                // §2.1.8: a non-NULL *FMUstate is a previous state of this FMU, overwritten.
                match instance.state("fmi2GetFMUstate", *state as usize) {
                    Ok(kept) => *kept = snapshot,
                    Err(status) => return status,
                }
            }
            Status::Ok
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `state` is NULL or a state from fmi2GetFMUstate or
/// fmi2DeSerializeFMUstate of this FMU, not yet freed.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, state: FmuState) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SetFMUstate", |instance| {
            if state.is_null() {
                return null_argument(instance, "fmi2SetFMUstate", "FMUstate");
            }
            let snapshot = match instance.state("fmi2SetFMUstate", state as usize) {
                Ok(kept) => kept.clone(),
                Err(status) => return status,
            };
            instance.restore(&snapshot)
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `state` is NULL or points to NULL or to a live state.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, state: *mut FmuState) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2FreeFMUstate", |instance| {
            if state.is_null() {
                return null_argument(instance, "fmi2FreeFMUstate", "FMUstate");
            }
            if !(*state).is_null() {
                if !instance.free_state(*state as usize) {
                    return instance.error(&format!(
                        "fmi2FreeFMUstate: the FMUstate {:#x} is not a live state of this \
                         instance (freed already, or from another instance)",
                        *state as usize
                    ));
                }
                *state = std::ptr::null_mut();
            }
            Status::Ok
        })
    }
}

/// # Safety
/// As [`fmi2SetFMUstate`]; `size` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Component,
    state: FmuState,
    size: *mut usize,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SerializedFMUstateSize", |instance| {
            if state.is_null() || size.is_null() {
                return null_argument(instance, "fmi2SerializedFMUstateSize", "FMUstate or size");
            }
            let snapshot = match instance.state("fmi2SerializedFMUstateSize", state as usize) {
                Ok(kept) => kept.clone(),
                Err(status) => return status,
            };
            *size = instance.serialize(&snapshot).len();
            Status::Ok
        })
    }
}

/// # Safety
/// As [`fmi2SetFMUstate`]; `bytes` points to `size` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Component,
    state: FmuState,
    bytes: *mut c_char,
    size: usize,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SerializeFMUstate", |instance| {
            if state.is_null() {
                return null_argument(instance, "fmi2SerializeFMUstate", "FMUstate");
            }
            let snapshot = match instance.state("fmi2SerializeFMUstate", state as usize) {
                Ok(kept) => kept.clone(),
                Err(status) => return status,
            };
            let serialized = instance.serialize(&snapshot);
            if serialized.len() > size {
                return instance.error(&format!(
                    "fmi2SerializeFMUstate: size {size} given, the state takes {} bytes \
                     (fmi2SerializedFMUstateSize)",
                    serialized.len()
                ));
            }
            let Some(out) = slice_mut(bytes.cast::<u8>(), serialized.len()) else {
                return null_argument(instance, "fmi2SerializeFMUstate", "serializedState");
            };
            out.copy_from_slice(&serialized);
            Status::Ok
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `bytes` points to `size` bytes; `state` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Component,
    bytes: *const c_char,
    size: usize,
    state: *mut FmuState,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2DeSerializeFMUstate", |instance| {
            if state.is_null() {
                return null_argument(instance, "fmi2DeSerializeFMUstate", "FMUstate");
            }
            let Some(input) = slice(bytes.cast::<u8>(), size) else {
                return null_argument(instance, "fmi2DeSerializeFMUstate", "serializedState");
            };
            let snapshot = match instance.deserialize(input) {
                Ok(s) => s,
                Err(status) => return status,
            };
            if (*state).is_null() {
                *state = instance.keep_state(snapshot) as FmuState;
            } else {
                match instance.state("fmi2DeSerializeFMUstate", *state as usize) {
                    Ok(kept) => *kept = snapshot,
                    Err(status) => return status,
                }
            }
            Status::Ok
        })
    }
}

/// Not supported (providesDirectionalDerivative is false).
///
/// # Safety
/// `c` is NULL or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Component,
    _unknown: *const u32,
    _n_unknown: usize,
    _known: *const u32,
    _n_known: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2GetDirectionalDerivative", |i| {
            i.error(
                "fmi2GetDirectionalDerivative is not supported (providesDirectionalDerivative \
                 is false)",
            )
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `vr`, `order` and `value` point to nvr elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Component,
    vr: *const u32,
    nvr: usize,
    order: *const c_int,
    value: *const f64,
) -> Status {
    const CALL: &str = "fmi2SetRealInputDerivatives";
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, CALL, |instance| {
            match (slice(vr, nvr), slice(order, nvr), slice(value, nvr)) {
                (Some(vrs), Some(orders), Some(values)) => {
                    instance.set_real_input_derivatives(vrs, orders, values)
                }
                _ => null_argument(instance, CALL, "vr, order or value"),
            }
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `vr`, `order` and `value` point to nvr elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Component,
    vr: *const u32,
    nvr: usize,
    order: *const c_int,
    value: *mut f64,
) -> Status {
    const CALL: &str = "fmi2GetRealOutputDerivatives";
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, CALL, |instance| {
            match (slice(vr, nvr), slice(order, nvr), slice_mut(value, nvr)) {
                (Some(vrs), Some(orders), Some(values)) => {
                    instance.get_real_output_derivatives(vrs, orders, values)
                }
                _ => null_argument(instance, CALL, "vr, order or value"),
            }
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior_to_current_point: c_int,
) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2DoStep", |i| {
            i.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// fmi2DoStep never returns fmi2Pending, so there is nothing to cancel.
///
/// # Safety
/// `c` is NULL or a live instance.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2CancelStep", |i| {
            i.error("fmi2CancelStep: fmi2DoStep runs synchronously and never returns fmi2Pending")
        })
    }
}

/// Answers fmi2Discard with a logged reason for a status kind this FMU does not provide.
fn no_status(instance: &Instance, call: &str, kind: c_int) -> Status {
    instance.logger.log(
        Status::Discard,
        Category::Warning,
        &format!(
            "{call}: status kind {kind} is not provided (fmi2DoStep is synchronous; \
             fmi2GetRealStatus answers fmi2LastSuccessfulTime, fmi2GetBooleanStatus fmi2Terminated)"
        ),
    );
    Status::Discard
}

/// # Safety
/// `c` is NULL or a live instance; `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: Component, kind: c_int, value: *mut Status) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetStatus", |instance| {
            if value.is_null() {
                return null_argument(instance, "fmi2GetStatus", "value");
            }
            match kind {
                DO_STEP_STATUS | PENDING_STATUS => no_status(instance, "fmi2GetStatus", kind),
                _ => instance.error(&format!(
                    "fmi2GetStatus: status kind {kind} is not a fmi2Status kind"
                )),
            }
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Component, kind: c_int, value: *mut f64) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetRealStatus", |instance| {
            if value.is_null() {
                return null_argument(instance, "fmi2GetRealStatus", "value");
            }
            if kind == LAST_SUCCESSFUL_TIME {
                *value = instance.last_successful_time();
                Status::Ok
            } else {
                no_status(instance, "fmi2GetRealStatus", kind)
            }
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Component,
    kind: c_int,
    value: *mut c_int,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetIntegerStatus", |instance| {
            if value.is_null() {
                return null_argument(instance, "fmi2GetIntegerStatus", "value");
            }
            no_status(instance, "fmi2GetIntegerStatus", kind)
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Component,
    kind: c_int,
    value: *mut c_int,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetBooleanStatus", |instance| {
            if value.is_null() {
                return null_argument(instance, "fmi2GetBooleanStatus", "value");
            }
            if kind == TERMINATED {
                // The FMU never asks the master to stop.
                *value = FMI2_FALSE;
                Status::Ok
            } else {
                no_status(instance, "fmi2GetBooleanStatus", kind)
            }
        })
    }
}

/// # Safety
/// `c` is NULL or a live instance; `value` is writable.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Component,
    kind: c_int,
    value: *mut *const c_char,
) -> Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetStringStatus", |instance| {
            if value.is_null() {
                return null_argument(instance, "fmi2GetStringStatus", "value");
            }
            no_status(instance, "fmi2GetStringStatus", kind)
        })
    }
}
