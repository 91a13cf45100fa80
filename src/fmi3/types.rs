//! The C types of the FMI 3.0 interface (fmi3PlatformTypes.h, fmi3FunctionTypes.h), declared by
//! hand, and the logger that talks to the importer through fmi3LogMessageCallback.

use std::ffi::{CString, c_char, c_int, c_void};

use crate::fmi::types::{LOG_CATEGORIES, switch_categories};

/// fmi3Status. Returned by value; values received from C are never read as this type.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// fmi3Boolean is C's `bool`. Received as a byte and compared with 0, so that a stray value
/// from the importer is "true" rather than undefined behaviour (Rust's `bool` must be 0 or 1);
/// written as 0 (the FMU never answers true).
pub type Boolean = u8;
pub const FALSE: Boolean = 0;

/// fmi3DependencyKind values (an enum in C, int-sized).
pub const DEPENDENT: c_int = 5;

/// fmi3LogMessageCallback: `void (*)(fmi3InstanceEnvironment, fmi3Status status,
/// fmi3String category, fmi3String message)`. Not variadic: the message is plain text.
pub type LogMessageCallback = Option<
    unsafe extern "C" fn(
        environment: *mut c_void,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
    ),
>;

/// The log categories of the FMI 3.0 modelDescription.xml: the names of FMI 2.0
/// ([`LOG_CATEGORIES`], so that fmi3SetDebugLogging switches the same things), described with
/// the FMI 3.0 status names.
pub const CATEGORY_DESCRIPTIONS: [&str; LOG_CATEGORIES.len()] = [
    "the reason of every fmi3Error and fmi3Fatal",
    "the reason of every fmi3Warning and fmi3Discard",
    "progress and timings of the added-mass and wet-mode computations",
];

pub use crate::fmi::types::Category;

/// Sends messages to the importer's logMessage callback, honouring fmi3SetDebugLogging.
#[derive(Debug)]
pub struct Logger {
    callback: LogMessageCallback,
    environment: *mut c_void,
    enabled: [bool; LOG_CATEGORIES.len()],
}

impl Logger {
    pub fn new(callback: LogMessageCallback, environment: *mut c_void, logging_on: bool) -> Logger {
        Logger {
            callback,
            environment,
            enabled: [logging_on; LOG_CATEGORIES.len()],
        }
    }

    /// fmi3SetDebugLogging, by the rule of [`switch_categories`] (as in FMI 2.0).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Result<(), String> {
        switch_categories(&mut self.enabled, on, categories)
    }

    /// Logs `text` with `status`. A non-OK status is always logged (its reason must reach the
    /// importer); other messages only if their category is enabled.
    pub fn log(&self, status: Status, category: Category, text: &str) {
        if status == Status::Ok && !self.enabled[category as usize] {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let message = CString::new(text.replace('\0', " ")).expect("NUL bytes were replaced");
        let category = CString::new(LOG_CATEGORIES[category as usize].0).expect("no NUL");
        // SAFETY: the callback is the importer's, valid for the instance's life (FMI 3.0
        // §2.3.1); it takes plain strings (no format), valid for the duration of the call.
        unsafe {
            callback(
                self.environment,
                status as c_int,
                category.as_ptr(),
                message.as_ptr(),
            );
        }
    }
}
