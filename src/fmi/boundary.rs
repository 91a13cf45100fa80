//! The C boundary both versions' exported functions stand on: the instance guard (a NULL
//! pointer answers Error, a panic is caught and answers Fatal, never unwinding into the
//! importer), the checked views of C arrays and strings, and the C side of the functions both
//! versions share the arguments of (set-debug-logging and the six FMU-state functions, over
//! [`super::core::Core`]). The only shared file with `unsafe`.

use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::core::{Core, Logger, Snapshot};
use super::log::Status;

/// An instance behind an fmi2Component / fmi3Instance pointer, as the guard needs it.
pub trait Guarded {
    /// The version's status type.
    type Status: Copy + From<Status>;
    /// Marks the instance unusable after a panic was caught.
    fn set_fatal(&mut self);
    /// Logs `text` with Fatal in the error category.
    fn log_fatal(&self, text: &str);
}

/// A panic's message, for the log.
fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".to_string())
}

/// Runs `work` on the instance behind `c`: Error for NULL (there is no logger to say why),
/// Fatal for a panic, with its message logged and the instance marked unusable.
///
/// # Safety
/// `c` is NULL or a pointer to a live `I` (as the instantiate function returned it and not yet
/// freed), used by one thread at a time.
pub unsafe fn with_instance<I: Guarded>(
    c: *mut c_void,
    call: &str,
    work: impl FnOnce(&mut I) -> I::Status,
) -> I::Status {
    if c.is_null() {
        return Status::Error.into();
    }
    // SAFETY: by the contract above, c points to a live I used by one thread at a time.
    let instance = unsafe { &mut *(c as *mut I) };
    match catch_unwind(AssertUnwindSafe(|| work(&mut *instance))) {
        Ok(status) => status,
        Err(payload) => {
            instance.set_fatal();
            let text = format!("{call}: internal error: {}", panic_text(&*payload));
            // The logger may itself be what panicked; never unwind into the importer.
            let _ = catch_unwind(AssertUnwindSafe(|| instance.log_fatal(&text)));
            Status::Fatal.into()
        }
    }
}

/// The n elements at `ptr`, or `None` if `ptr` is NULL while n > 0.
///
/// # Safety
/// A non-NULL `ptr` points to n valid elements for the lifetime `'a`.
pub unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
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
pub unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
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
pub unsafe fn text<'a>(ptr: *const c_char, what: &str) -> Result<&'a str, String> {
    if ptr.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: see the contract.
    unsafe { CStr::from_ptr(ptr) }
        .to_str()
        .map_err(|_| format!("{what} is not UTF-8"))
}

/// Set-debug-logging of both versions: `categories` points to n C strings, switched by the rule
/// of [`super::log::Switches::switch`].
///
/// # Safety
/// A non-NULL `categories` points to n pointers, each NULL or to a NUL-terminated string.
pub unsafe fn set_debug_logging<L: Logger>(
    core: &mut Core<L>,
    call: &str,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    // SAFETY: see the contract.
    let Some(pointers) = (unsafe { slice(categories, n) }) else {
        return core.null_argument(call, "categories");
    };
    let mut names = Vec::with_capacity(pointers.len());
    for &p in pointers {
        // SAFETY: see the contract.
        match unsafe { text(p, "a category") } {
            Ok(name) => names.push(name.to_string()),
            Err(e) => return core.error(&format!("{call}: {e}")),
        }
    }
    match core.logger.set_debug_logging(on, &names) {
        Ok(()) => Status::Ok,
        Err(e) => core.error(&format!("{call}: {e}")),
    }
}

/// Puts `snapshot` where `state` points: a new FMU state if `*state` is NULL, else over the
/// live state of this instance it names (FMI 2.0 §2.1.8, FMI 3.0 §2.3.6).
///
/// # Safety
/// `state` is non-NULL and valid for reads and writes.
unsafe fn hand_out<L: Logger>(
    core: &mut Core<L>,
    call: &str,
    state: *mut *mut c_void,
    snapshot: Snapshot,
) -> Status {
    // SAFETY: see the contract.
    let held = unsafe { *state };
    if held.is_null() {
        // SAFETY: see the contract.
        unsafe { *state = core.keep_state(snapshot) as *mut c_void };
    } else {
        match core.state(call, held as usize) {
            Ok(kept) => *kept = snapshot,
            Err(status) => return status,
        }
    }
    Status::Ok
}

/// The live FMU state `state` of this instance, copied.
fn kept<L: Logger>(core: &mut Core<L>, call: &str, state: *mut c_void) -> Result<Snapshot, Status> {
    if state.is_null() {
        return Err(core.null_argument(call, core.version().state_type));
    }
    core.state(call, state as usize).map(|kept| kept.clone())
}

/// Get-FMU-state of both versions.
///
/// # Safety
/// `state` is NULL or valid for reads and writes.
pub unsafe fn get_state<L: Logger>(
    core: &mut Core<L>,
    call: &str,
    state: *mut *mut c_void,
) -> Status {
    if state.is_null() {
        return core.null_argument(call, core.version().state_type);
    }
    match core.snapshot(call) {
        // SAFETY: state is non-NULL; see the contract.
        Ok(snapshot) => unsafe { hand_out(core, call, state, snapshot) },
        Err(status) => status,
    }
}

/// Set-FMU-state of both versions (`state` is checked against the live states).
pub fn set_state<L: Logger>(core: &mut Core<L>, call: &str, state: *mut c_void) -> Status {
    match kept(core, call, state) {
        Ok(snapshot) => core.restore(call, &snapshot),
        Err(status) => status,
    }
}

/// Free-FMU-state of both versions: `*state` NULL is nothing to free; else it must be a live
/// state of this instance, and is set to NULL.
///
/// # Safety
/// `state` is NULL or valid for reads and writes.
pub unsafe fn free_state<L: Logger>(
    core: &mut Core<L>,
    call: &str,
    state: *mut *mut c_void,
) -> Status {
    let type_name = core.version().state_type;
    if state.is_null() {
        return core.null_argument(call, type_name);
    }
    // SAFETY: see the contract.
    let held = unsafe { *state };
    if held.is_null() {
        return Status::Ok;
    }
    if !core.free_state(held as usize) {
        return core.error(&format!(
            "{call}: the {type_name} {:#x} is not a live state of this instance (freed \
             already, or from another instance)",
            held as usize
        ));
    }
    // SAFETY: see the contract.
    unsafe { *state = std::ptr::null_mut() };
    Status::Ok
}

/// Serialized-FMU-state-size of both versions.
///
/// # Safety
/// `size` is NULL or writable.
pub unsafe fn serialized_size<L: Logger>(
    core: &mut Core<L>,
    call: &str,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    if size.is_null() {
        return core.null_argument(call, "size");
    }
    match kept(core, call, state) {
        Ok(snapshot) => {
            // SAFETY: size is non-NULL; see the contract.
            unsafe { *size = core.serialize(&snapshot).len() };
            Status::Ok
        }
        Err(status) => status,
    }
}

/// Serialize-FMU-state of both versions: the state's bytes into the `size` bytes at `bytes`.
///
/// # Safety
/// A non-NULL `bytes` points to `size` writable bytes.
pub unsafe fn serialize<L: Logger>(
    core: &mut Core<L>,
    call: &str,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Status {
    let snapshot = match kept(core, call, state) {
        Ok(s) => s,
        Err(status) => return status,
    };
    let serialized = core.serialize(&snapshot);
    if serialized.len() > size {
        let version = core.version();
        return core.error(&format!(
            "{call}: size {size} given, the state takes {} bytes ({}Serialized{}Size)",
            serialized.len(),
            version.prefix,
            version.state_type
        ));
    }
    // SAFETY: see the contract (serialized.len() <= size).
    let Some(out) = (unsafe { slice_mut(bytes, serialized.len()) }) else {
        return core.null_argument(call, "serializedState");
    };
    out.copy_from_slice(&serialized);
    Status::Ok
}

/// Deserialize-FMU-state of both versions: the `size` bytes at `bytes` as a state where `state`
/// points (see [`hand_out`]).
///
/// # Safety
/// A non-NULL `bytes` points to `size` bytes; `state` is NULL or valid for reads and writes.
pub unsafe fn deserialize<L: Logger>(
    core: &mut Core<L>,
    call: &str,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    if state.is_null() {
        return core.null_argument(call, core.version().state_type);
    }
    // SAFETY: see the contract.
    let Some(input) = (unsafe { slice(bytes, size) }) else {
        return core.null_argument(call, "serializedState");
    };
    match core.deserialize(call, input) {
        // SAFETY: state is non-NULL; see the contract.
        Ok(snapshot) => unsafe { hand_out(core, call, state, snapshot) },
        Err(status) => status,
    }
}

/// Exported functions of a version whose whole work is one expression on the instance under
/// the guard: each is written as its C signature (the handle first) and `=> |instance| work`,
/// in which `CALL` is the function's name. Expanded where the version's `with_instance` (for
/// its handle and instance types) and `Status` are in scope; the doc comments given (with the
/// `# Safety` contract) are the function's.
macro_rules! forwarded {
    ($($(#[$attr:meta])* fn $name:ident($c:ident: $handle:ty $(, $arg:ident: $ty:ty)* $(,)?)
        => |$i:ident| $work:expr;)*) => {$(
        $(#[$attr])*
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name($c: $handle, $($arg: $ty),*) -> Status {
            const CALL: &str = stringify!($name);
            // SAFETY: the contract in the function's doc, forwarded.
            unsafe { with_instance($c, CALL, |$i| $work) }
        }
    )*};
}
pub(crate) use forwarded;

/// The guard of a version's instance type, written once for both versions: the version's
/// `with_instance` over its handle type ([`with_instance`] with the handle's contract), the
/// [`Guarded`] implementation of its instance (fatal after a caught panic, logged as the
/// version's fatal error) and `null_argument` (the logged error of a NULL argument). Expanded in
/// the version's `exports.rs` with its instance, handle, `Status` and `Category` types and the
/// name of the function that makes a handle.
macro_rules! guarded_instance {
    ($instance:ident, $handle:ty, $status:ident, $category:ident, $instantiate:literal) => {
        /// Runs `work` on the instance behind `c` ([`boundary::with_instance`]).
        ///
        /// # Safety
        #[doc = concat!("`c` is NULL or a pointer returned by ", $instantiate, " and not yet freed.")]
        unsafe fn with_instance(
            c: $handle,
            call: &str,
            work: impl FnOnce(&mut $instance) -> $status,
        ) -> $status {
            // SAFETY: forwarded contract.
            unsafe { $crate::fmi::boundary::with_instance(c, call, work) }
        }

        impl $crate::fmi::boundary::Guarded for $instance {
            type Status = $status;

            fn set_fatal(&mut self) {
                self.core.set_fatal();
            }

            fn log_fatal(&self, text: &str) {
                self.core.logger.log($status::Fatal, $category::Error, text);
            }
        }

        /// The logged error of a NULL `argument` of `call`.
        fn null_argument(instance: &$instance, call: &str, argument: &str) -> $status {
            instance.error(&format!("{call}: argument {argument} is NULL"))
        }
    };
}
pub(crate) use guarded_instance;
