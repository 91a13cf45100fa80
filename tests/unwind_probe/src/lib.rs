//! The unwind probe: `wetmodes_unwind_probe(depth)` panics `depth` frames below an `extern "C"`
//! function that catches it, as every exported function of src/fmi/exports.rs does, and answers
//! what it caught. A library whose unwinder does not work (no unwind tables, a runtime that
//! cannot find them) aborts the process instead.

use std::ffi::c_int;
use std::hint::black_box;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Panics with a String payload after `depth` nested calls.
#[inline(never)]
fn descend(depth: c_int) -> c_int {
    if black_box(depth) <= 0 {
        panic!("probe panic at the bottom");
    }
    descend(depth - 1) + 1
}

/// -1: the panic was caught with its message; -2: caught with another payload. A negative
/// `depth` returns it without a panic (the library still works after a caught panic).
#[unsafe(no_mangle)]
pub extern "C" fn wetmodes_unwind_probe(depth: c_int) -> c_int {
    if depth < 0 {
        return depth;
    }
    match catch_unwind(AssertUnwindSafe(|| descend(depth))) {
        Ok(value) => value,
        Err(payload) => match payload.downcast_ref::<String>() {
            Some(text) if text == "probe panic at the bottom" => -1,
            _ => match payload.downcast_ref::<&str>() {
                Some(&"probe panic at the bottom") => -1,
                _ => -2,
            },
        },
    }
}
