//! The C types of the FMI 2.0 interface (fmi2TypesPlatform.h, fmi2FunctionTypes.h), declared by
//! hand with `#[repr(C)]`, and the logger that talks to the master through them.

use std::ffi::{CString, c_char, c_int, c_void};

/// fmi2Status. Returned by value; values received from C are never read as this type.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

/// fmi2Type: fmi2ModelExchange = 0, fmi2CoSimulation = 1 (received as a plain int).
pub const CO_SIMULATION: c_int = 1;

/// fmi2StatusKind values (received as a plain int).
pub const DO_STEP_STATUS: c_int = 0;
pub const PENDING_STATUS: c_int = 1;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

/// fmi2Boolean values.
pub const FMI2_TRUE: c_int = 1;
pub const FMI2_FALSE: c_int = 0;

/// fmi2CallbackLogger: `void (*)(fmi2ComponentEnvironment, fmi2String instanceName,
/// fmi2Status status, fmi2String category, fmi2String message, ...)`.
pub type CallbackLogger = Option<
    unsafe extern "C" fn(
        environment: *mut c_void,
        instance_name: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    ),
>;

/// fmi2CallbackFunctions, copied at instantiation (the master's struct lives only for the call).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CallbackFunctions {
    pub logger: CallbackLogger,
    pub allocate_memory: Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>,
    pub free_memory: Option<unsafe extern "C" fn(obj: *mut c_void)>,
    pub step_finished: Option<unsafe extern "C" fn(environment: *mut c_void, status: c_int)>,
    pub component_environment: *mut c_void,
}

/// The log categories of modelDescription.xml, with what each carries.
pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "the reason of every fmi2Error and fmi2Fatal",
    ),
    ("logStatusWarning", "the reason of every fmi2Warning"),
    (
        "logProgress",
        "progress and timings of the added-mass and wet-mode computations",
    ),
];

/// Index into [`LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Error = 0,
    Warning = 1,
    Progress = 2,
}

/// The rule of fmi2SetDebugLogging and fmi3SetDebugLogging over the switches of
/// [`LOG_CATEGORIES`] (the same names in both versions): with no categories, all are switched;
/// with `on`, only the listed ones are on and the rest off; with `off`, the listed ones are
/// switched off and the rest keep their setting. Unknown names are an error naming them, and
/// leave the switches as they were.
pub fn switch_categories(
    enabled: &mut [bool; LOG_CATEGORIES.len()],
    on: bool,
    categories: &[String],
) -> Result<(), String> {
    if categories.is_empty() {
        *enabled = [on; LOG_CATEGORIES.len()];
        return Ok(());
    }
    let mut switched = if on {
        [false; LOG_CATEGORIES.len()]
    } else {
        *enabled
    };
    for name in categories {
        let k = LOG_CATEGORIES
            .iter()
            .position(|(c, _)| c == name)
            .ok_or_else(|| {
                format!(
                    "unknown log category \"{name}\" (known: {})",
                    LOG_CATEGORIES.map(|(c, _)| c).join(", ")
                )
            })?;
        switched[k] = on;
    }
    *enabled = switched;
    Ok(())
}

/// Sends messages to the master's logger, honouring fmi2SetDebugLogging.
#[derive(Debug)]
pub struct Logger {
    callbacks: CallbackFunctions,
    instance_name: CString,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    pub fn new(callbacks: CallbackFunctions, instance_name: CString, logging_on: bool) -> Logger {
        Logger {
            callbacks,
            instance_name,
            enabled: [logging_on; LOG_CATEGORIES.len()],
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("(not UTF-8)")
    }

    /// fmi2SetDebugLogging, by the rule of [`switch_categories`].
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        switch_categories(&mut self.enabled, on, categories)
    }

    /// Logs `text` with `status`. A non-OK status is always logged (its reason must reach the
    /// master); other messages only if their category is enabled.
    pub fn log(&self, status: Status, category: Category, text: &str) {
        if status == Status::Ok && !self.enabled[category as usize] {
            return;
        }
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        // `#` starts a variable reference (#r12#) in FMI log text: a literal one is `##`.
        let escaped = text.replace('#', "##").replace('\0', " ");
        let message = CString::new(escaped).expect("NUL bytes were replaced");
        let category = CString::new(LOG_CATEGORIES[category as usize].0).expect("no NUL");
        // SAFETY: the logger is the master's function, valid for the instance's life (FMI 2.0
        // §2.1.5). The format is "%s" with one C string argument, so no text is read as a
        // format directive; every pointer is valid for the duration of the call.
        unsafe {
            logger(
                self.callbacks.component_environment,
                self.instance_name.as_ptr(),
                status as c_int,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
