//! The handles and pointers of the C ABI: what an `fmi2Component` and an `fmi2FMUstate` point
//! to (checked by a magic number), C arrays and strings as slices and strings, and
//! [`with_instance`], which runs a call on the safe [`Instance`] inside `catch_unwind`.

use super::types::*;
use crate::fmi::core::instance::Instance;
use crate::fmi::core::logger::Status;
use crate::fmi::core::state::InstanceState;
use std::any::Any;
use std::ffi::CStr;
use std::panic::{self, AssertUnwindSafe};
use std::ptr;

/// What an `fmi2Component` points to.
#[repr(C)]
pub(super) struct Component {
    pub(super) magic: u64,
    pub(super) instance: Instance,
}

/// What an `fmi2FMUstate` points to.
#[repr(C)]
pub(super) struct StateBox {
    pub(super) magic: u64,
    pub(super) state: InstanceState,
}

pub(super) const COMPONENT_MAGIC: u64 = u64::from_le_bytes(*b"StirlCmp");
pub(super) const STATE_MAGIC: u64 = u64::from_le_bytes(*b"StirlSta");

/// The `T` behind a handle, if its leading magic number is `magic`.
///
/// SAFETY (caller): `p` is NULL or a live pointer to a `#[repr(C)]` `T` whose first field is
/// its `u64` magic (a [`Component`] or a [`StateBox`]) made by this FMU.
unsafe fn by_magic<'a, T>(p: *mut std::ffi::c_void, magic: u64) -> Option<&'a mut T> {
    let p = p.cast::<T>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL, aligned and, by the caller's contract, a live T that starts with its
    // magic; the magic guards against a state handle or another FMU's handle passed by mistake.
    unsafe {
        if ptr::read(p.cast::<u64>()) != magic {
            return None;
        }
        Some(&mut *p)
    }
}

/// The component behind a handle, if it is one of ours.
///
/// SAFETY (caller): `c` is NULL or a pointer returned by `fmi2Instantiate` and not yet freed.
pub(super) unsafe fn component<'a>(c: fmi2Component) -> Option<&'a mut Component> {
    // SAFETY: forwarded to the caller.
    unsafe { by_magic(c, COMPONENT_MAGIC) }
}

/// The state behind a handle, if it is one of ours.
///
/// SAFETY (caller): `s` is NULL or a pointer returned by this FMU's state functions, not freed.
pub(super) unsafe fn state_box<'a>(s: fmi2FMUstate) -> Option<&'a mut StateBox> {
    // SAFETY: forwarded to the caller.
    unsafe { by_magic(s, STATE_MAGIC) }
}

/// The instance behind a handle of ours (the property tests reach inside).
///
/// SAFETY (caller): as for [`component`].
#[cfg(test)]
pub(crate) unsafe fn instance_of<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    // SAFETY: forwarded to the caller.
    unsafe { component(c) }.map(|c| &mut c.instance)
}

pub(super) fn new_state(state: InstanceState) -> fmi2FMUstate {
    Box::into_raw(Box::new(StateBox {
        magic: STATE_MAGIC,
        state,
    }))
    .cast()
}

/// Whether `n` (> 0) elements at `p` can make a slice: non-NULL, aligned, a possible length.
fn sliceable<T>(p: *const T, n: usize) -> bool {
    !p.is_null() && p.is_aligned() && n <= isize::MAX as usize / size_of::<T>().max(1)
}

/// `n` elements at `p`; None for a NULL pointer with n > 0 or an impossible length.
///
/// SAFETY (caller): `p` is NULL or valid for reading `n` elements.
pub(super) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    match n {
        0 => Some(&[]),
        // SAFETY: checked; validity for n elements is the caller's contract.
        _ if sliceable(p, n) => Some(unsafe { std::slice::from_raw_parts(p, n) }),
        _ => None,
    }
}

/// As [`slice`], writable.
///
/// SAFETY (caller): `p` is NULL or valid for writing `n` elements.
pub(super) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    match n {
        0 => Some(&mut []),
        // SAFETY: checked; validity for n elements is the caller's contract.
        _ if sliceable(p, n) => Some(unsafe { std::slice::from_raw_parts_mut(p, n) }),
        _ => None,
    }
}

/// A copy of a C string (invalid UTF-8 replaced); None for NULL.
///
/// SAFETY (caller): `s` is NULL or a NUL-terminated string.
pub(super) unsafe fn string(s: fmi2String) -> Option<String> {
    if s.is_null() {
        None
    } else {
        // SAFETY: non-NULL and NUL-terminated by the caller's contract.
        Some(unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
    }
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic without a message".to_string()
    }
}

/// Runs `f` on the instance of `c`, catching any panic.
pub(super) fn with_instance(
    c: fmi2Component,
    function: &'static str,
    f: impl FnOnce(&mut Instance) -> Status,
) -> fmi2Status {
    // SAFETY: `c` is, by the FMI contract, NULL or a live handle of this FMU.
    let Some(component) = (unsafe { component(c) }) else {
        return fmi2Error;
    };
    let instance = &mut component.instance;
    match panic::catch_unwind(AssertUnwindSafe(|| f(instance))) {
        Ok(status) => status.to_c(),
        Err(payload) => {
            let message = panic_message(&*payload);
            let _ = panic::catch_unwind(AssertUnwindSafe(|| instance.panicked(function, &message)));
            fmi2Fatal
        }
    }
}

/// Returns from a closure with the refusal when a slice could not be made.
macro_rules! arg {
    ($inst:expr, $function:expr, $slice:expr, $what:expr) => {
        match $slice {
            Some(s) => s,
            None => return $inst.null_argument($function, $what),
        }
    };
}
pub(super) use arg;
