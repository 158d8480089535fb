//! The exported C ABI: every FMI 2.0 function, common, co-simulation and (refusing with
//! fmi2Error, since the description declares no `<ModelExchange>`) model exchange.
//!
//! This is the only `unsafe` code of the crate. Each function checks its pointers (NULL, and a
//! magic number for instance and state handles), turns them into slices and strings, and calls
//! the safe [`Instance`] inside `catch_unwind`: no panic crosses the C boundary. A panic returns
//! fmi2Fatal with a logged message and leaves the instance in the Fatal state (`fmi2Instantiate`
//! returns NULL). A NULL or foreign instance handle returns fmi2Error without a log (there is no
//! logger to use).
//!
//! # Safety
//!
//! Every function is `unsafe extern "C"`: the importer must pass pointers that are NULL or valid
//! for the sizes given (`nvr` elements, `size` bytes), instance handles from `fmi2Instantiate`
//! that were not freed, and state handles from this FMU. That is the FMI 2.0 contract; within it
//! nothing here is undefined behaviour.

#![allow(clippy::missing_safety_doc, non_snake_case)]

use super::instance::{Instance, Instantiation};
use super::logger::{c_sink, Status};
use super::state::ModelState;
use super::types::*;
use std::any::Any;
use std::ffi::CStr;
use std::panic::{self, AssertUnwindSafe};
use std::ptr;

/// What an `fmi2Component` points to.
#[repr(C)]
struct Component {
    magic: u64,
    instance: Instance,
}

/// What an `fmi2FMUstate` points to.
#[repr(C)]
struct StateBox {
    magic: u64,
    state: ModelState,
}

const COMPONENT_MAGIC: u64 = u64::from_le_bytes(*b"StirlCmp");
const STATE_MAGIC: u64 = u64::from_le_bytes(*b"StirlSta");

/// The component behind a handle, if it is one of ours.
///
/// SAFETY (caller): `c` is NULL or a pointer returned by `fmi2Instantiate` and not yet freed.
unsafe fn component<'a>(c: fmi2Component) -> Option<&'a mut Component> {
    let p = c.cast::<Component>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: non-NULL, aligned and, by the caller's contract, a live Component; the magic
    // guards against a state handle or another FMU's handle passed by mistake.
    unsafe {
        if ptr::read(ptr::addr_of!((*p).magic)) != COMPONENT_MAGIC {
            return None;
        }
        Some(&mut *p)
    }
}

/// The state behind a handle, if it is one of ours.
///
/// SAFETY (caller): `s` is NULL or a pointer returned by this FMU's state functions, not freed.
unsafe fn state_box<'a>(s: fmi2FMUstate) -> Option<&'a mut StateBox> {
    let p = s.cast::<StateBox>();
    if p.is_null() || !p.is_aligned() {
        return None;
    }
    // SAFETY: as in `component`.
    unsafe {
        if ptr::read(ptr::addr_of!((*p).magic)) != STATE_MAGIC {
            return None;
        }
        Some(&mut *p)
    }
}

/// The instance behind a handle of ours (the property tests reach inside).
///
/// SAFETY (caller): as for [`component`].
#[cfg(test)]
pub(crate) unsafe fn instance_of<'a>(c: fmi2Component) -> Option<&'a mut Instance> {
    // SAFETY: forwarded to the caller.
    unsafe { component(c) }.map(|c| &mut c.instance)
}

fn new_state(state: ModelState) -> fmi2FMUstate {
    Box::into_raw(Box::new(StateBox {
        magic: STATE_MAGIC,
        state,
    }))
    .cast()
}

/// `n` elements at `p`; None for a NULL pointer with n > 0 or an impossible length.
///
/// SAFETY (caller): `p` is NULL or valid for reading `n` elements.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() || !p.is_aligned() || n > isize::MAX as usize / size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: checked above; validity for n elements is the caller's contract.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

/// As [`slice`], writable.
///
/// SAFETY (caller): `p` is NULL or valid for writing `n` elements.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() || !p.is_aligned() || n > isize::MAX as usize / size_of::<T>().max(1) {
        return None;
    }
    // SAFETY: checked above; validity for n elements is the caller's contract.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// A copy of a C string (invalid UTF-8 replaced); None for NULL.
///
/// SAFETY (caller): `s` is NULL or a NUL-terminated string.
unsafe fn string(s: fmi2String) -> Option<String> {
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
fn with_instance(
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

// --- inquiry, logging, instantiation ---------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const std::os::raw::c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetVersion() -> *const std::os::raw::c_char {
    c"2.0".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    with_instance(c, F, |inst| {
        let list = arg!(
            inst,
            F,
            unsafe { slice(categories, n_categories) },
            "categories"
        );
        let mut names = Vec::with_capacity(list.len());
        for (k, &p) in list.iter().enumerate() {
            match unsafe { string(p) } {
                Some(name) => names.push(name),
                None => return inst.null_argument(F, &format!("categories[{k}]")),
            }
        }
        inst.set_debug_logging(logging_on != 0, &names)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = panic::catch_unwind(|| {
        if functions.is_null() || !functions.is_aligned() {
            return ptr::null_mut();
        }
        // SAFETY: a valid fmi2CallbackFunctions by the FMI contract; copied, as the struct
        // itself need only live during this call.
        let functions = unsafe { *functions };
        // SAFETY: NULL or NUL-terminated strings by the FMI contract; all copied.
        let (name, guid, location) = unsafe {
            (
                string(instance_name),
                string(fmu_guid),
                string(fmu_resource_location),
            )
        };
        // The name's own bytes go back to the logger, not the lossy UTF-8 copy.
        let raw_name = if instance_name.is_null() {
            c""
        } else {
            // SAFETY: non-NULL and NUL-terminated by the FMI contract; c_sink copies it.
            unsafe { CStr::from_ptr(instance_name) }
        };
        let Some(sink) = c_sink(functions.logger, functions.componentEnvironment, raw_name) else {
            return ptr::null_mut();
        };
        let args = Instantiation {
            instance_name: name.as_deref(),
            fmu_type,
            guid: guid.as_deref(),
            resource_location: location.as_deref(),
            logging_on: logging_on != 0,
        };
        match Instance::instantiate(args, sink) {
            Some(instance) => Box::into_raw(Box::new(Component {
                magic: COMPONENT_MAGIC,
                instance,
            }))
            .cast(),
            None => ptr::null_mut(),
        }
    });
    made.unwrap_or(ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    let _ = panic::catch_unwind(|| {
        // SAFETY: NULL or a live handle by the FMI contract.
        let Some(component) = (unsafe { component(c) }) else {
            return;
        };
        component.instance.freed();
        component.magic = 0;
        // SAFETY: the handle came from Box::into_raw in fmi2Instantiate and is dropped once:
        // its magic is cleared first, so a second free of the same handle is ignored.
        drop(unsafe { Box::from_raw(c.cast::<Component>()) });
    });
}

// --- experiment, initialization, termination -------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    with_instance(c, "fmi2SetupExperiment", |inst| {
        inst.setup_experiment(
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2EnterInitializationMode",
        Instance::enter_initialization_mode,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
    with_instance(
        c,
        "fmi2ExitInitializationMode",
        Instance::exit_initialization_mode,
    )
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Terminate", Instance::terminate)
}

#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
    with_instance(c, "fmi2Reset", Instance::reset)
}

// --- getters and setters ---------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetReal";
    with_instance(c, F, |inst| {
        let vr = arg!(inst, F, unsafe { slice(vr, nvr) }, "vr");
        let value = arg!(inst, F, unsafe { slice_mut(value, nvr) }, "value");
        inst.get_real(vr, value)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetInteger";
    with_instance(c, F, |inst| {
        let vr = arg!(inst, F, unsafe { slice(vr, nvr) }, "vr");
        let value = arg!(inst, F, unsafe { slice_mut(value, nvr) }, "value");
        inst.get_integer(vr, value)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBoolean";
    with_instance(c, F, |inst| {
        let vr = arg!(inst, F, unsafe { slice(vr, nvr) }, "vr");
        let value = arg!(inst, F, unsafe { slice_mut(value, nvr) }, "value");
        inst.get_boolean(vr, value)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetString";
    with_instance(c, F, |inst| {
        let vr = arg!(inst, F, unsafe { slice(vr, nvr) }, "vr");
        arg!(inst, F, unsafe { slice_mut(value, nvr) }, "value");
        inst.string_access(F, vr)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetReal";
    with_instance(c, F, |inst| {
        let vr = arg!(inst, F, unsafe { slice(vr, nvr) }, "vr");
        let value = arg!(inst, F, unsafe { slice(value, nvr) }, "value");
        inst.set_real(vr, value)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2SetInteger";
    with_instance(c, F, |inst| {
        let vr = arg!(inst, F, unsafe { slice(vr, nvr) }, "vr");
        let value = arg!(inst, F, unsafe { slice(value, nvr) }, "value");
        inst.set_integer(vr, value)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2SetBoolean";
    with_instance(c, F, |inst| {
        let vr = arg!(inst, F, unsafe { slice(vr, nvr) }, "vr");
        let value = arg!(inst, F, unsafe { slice(value, nvr) }, "value");
        inst.set_boolean(vr, value)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetString";
    with_instance(c, F, |inst| {
        let vr = arg!(inst, F, unsafe { slice(vr, nvr) }, "vr");
        arg!(inst, F, unsafe { slice(value, nvr) }, "value");
        inst.string_access(F, vr)
    })
}

// --- FMU state -------------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    with_instance(c, F, |inst| {
        if fmu_state.is_null() || !fmu_state.is_aligned() {
            return inst.null_argument(F, "FMUstate");
        }
        // SAFETY: a valid fmi2FMUstate* by the FMI contract.
        let current = unsafe { *fmu_state };
        // SAFETY: *FMUstate is NULL or a state this FMU returned (FMI 2.0 §2.1.8).
        let existing = unsafe { state_box(current) };
        if !current.is_null() && existing.is_none() {
            return inst.invalid_argument(F, "*FMUstate is neither NULL nor a state of this FMU");
        }
        let state = match inst.get_state() {
            Ok(s) => s,
            Err(status) => return status,
        };
        match existing {
            Some(b) => b.state = state,
            // SAFETY: checked non-NULL and aligned above.
            None => unsafe { *fmu_state = new_state(state) },
        }
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, fmu_state: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    with_instance(c, F, |inst| {
        if fmu_state.is_null() {
            return inst.null_argument(F, "FMUstate");
        }
        // SAFETY: a state this FMU returned, by the FMI contract (checked by its magic).
        match unsafe { state_box(fmu_state) } {
            Some(b) => inst.set_state(&b.state),
            None => inst.invalid_argument(F, "FMUstate is not a state of this FMU"),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2FreeFMUstate";
    with_instance(c, F, |inst| {
        if fmu_state.is_null() || !fmu_state.is_aligned() {
            return inst.null_argument(F, "FMUstate");
        }
        if let Err(status) = inst.state_function(F) {
            return status;
        }
        // SAFETY: a valid fmi2FMUstate* by the FMI contract.
        let current = unsafe { *fmu_state };
        if current.is_null() {
            return Status::Ok;
        }
        // SAFETY: a state this FMU returned (checked by its magic).
        match unsafe { state_box(current) } {
            Some(b) => {
                b.magic = 0;
                // SAFETY: made by Box::into_raw in new_state; freed once (magic cleared, and
                // *FMUstate set to NULL).
                unsafe {
                    drop(Box::from_raw(current.cast::<StateBox>()));
                    *fmu_state = ptr::null_mut();
                }
                Status::Ok
            }
            None => inst.invalid_argument(F, "*FMUstate is not a state of this FMU"),
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    with_instance(c, F, |inst| {
        if size.is_null() || !size.is_aligned() {
            return inst.null_argument(F, "size");
        }
        // SAFETY: NULL or a state of this FMU (checked by its magic).
        let Some(b) = (unsafe { state_box(fmu_state) }) else {
            return inst.invalid_argument(F, "FMUstate is NULL or not a state of this FMU");
        };
        match inst.serialize(F, &b.state) {
            Ok(bytes) => {
                // SAFETY: checked non-NULL and aligned.
                unsafe { *size = bytes.len() };
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializeFMUstate";
    with_instance(c, F, |inst| {
        // SAFETY: NULL or a state of this FMU (checked by its magic).
        let Some(b) = (unsafe { state_box(fmu_state) }) else {
            return inst.invalid_argument(F, "FMUstate is NULL or not a state of this FMU");
        };
        let bytes = match inst.serialize(F, &b.state) {
            Ok(bytes) => bytes,
            Err(status) => return status,
        };
        if size < bytes.len() {
            return inst.invalid_argument(
                F,
                &format!("the buffer of {size} bytes is too small: the state needs {} (fmi2SerializedFMUstateSize)", bytes.len()),
            );
        }
        let out = arg!(
            inst,
            F,
            unsafe { slice_mut(serialized_state.cast::<u8>(), bytes.len()) },
            "serializedState"
        );
        out.copy_from_slice(&bytes);
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    with_instance(c, F, |inst| {
        if fmu_state.is_null() || !fmu_state.is_aligned() {
            return inst.null_argument(F, "FMUstate");
        }
        let bytes = arg!(
            inst,
            F,
            unsafe { slice(serialized_state.cast::<u8>(), size) },
            "serializedState"
        );
        // SAFETY: a valid fmi2FMUstate*; *FMUstate is NULL or a state to reuse (as fmpy does).
        let current = unsafe { *fmu_state };
        let existing = unsafe { state_box(current) };
        if !current.is_null() && existing.is_none() {
            return inst.invalid_argument(F, "*FMUstate is neither NULL nor a state of this FMU");
        }
        let state = match inst.deserialize(bytes) {
            Ok(s) => s,
            Err(status) => return status,
        };
        match existing {
            Some(b) => b.state = state,
            // SAFETY: checked non-NULL and aligned above.
            None => unsafe { *fmu_state = new_state(state) },
        }
        Status::Ok
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _v_unknown_ref: *const fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    with_instance(c, F, |inst| {
        inst.unsupported(F, "the FMU declares providesDirectionalDerivative = false")
    })
}

// --- co-simulation ---------------------------------------------------------------------------

#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2SetRealInputDerivatives";
    with_instance(c, F, |inst| {
        inst.unsupported(F, "the FMU declares canInterpolateInputs = false")
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    with_instance(c, F, |inst| {
        inst.unsupported(F, "the FMU declares maxOutputDerivativeOrder = 0")
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    with_instance(c, "fmi2DoStep", |inst| {
        inst.do_step(
            current_communication_point,
            communication_step_size,
            no_set_fmu_state_prior_to_current_point != 0,
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2CancelStep";
    with_instance(c, F, |inst| {
        inst.unsupported(
            F,
            "fmi2DoStep is never asynchronous (canRunAsynchronuously = false): no step is pending",
        )
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    const F: &str = "fmi2GetStatus";
    with_instance(c, F, |inst| {
        if value.is_null() {
            return inst.null_argument(F, "value");
        }
        inst.get_other_status(F, kind)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealStatus";
    with_instance(c, F, |inst| {
        let out = arg!(inst, F, unsafe { slice_mut(value, 1) }, "value");
        match inst.get_real_status(kind) {
            Ok(t) => {
                out[0] = t;
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    const F: &str = "fmi2GetIntegerStatus";
    with_instance(c, F, |inst| {
        if value.is_null() {
            return inst.null_argument(F, "value");
        }
        inst.get_other_status(F, kind)
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2GetBooleanStatus";
    with_instance(c, F, |inst| {
        let out = arg!(inst, F, unsafe { slice_mut(value, 1) }, "value");
        match inst.get_boolean_status(kind) {
            Ok(b) => {
                out[0] = if b { fmi2True } else { fmi2False };
                Status::Ok
            }
            Err(status) => status,
        }
    })
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2GetStringStatus";
    with_instance(c, F, |inst| {
        if value.is_null() {
            return inst.null_argument(F, "value");
        }
        inst.get_other_status(F, kind)
    })
}

// --- model exchange: exported (FMI 2.0.5 §2.3 wants every symbol) but not supported ----------

const NO_ME: &str =
    "the FMU implements Co-Simulation only (no <ModelExchange> in modelDescription.xml)";

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2EnterEventMode";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    _event_info: *mut fmi2EventInfo,
) -> fmi2Status {
    const F: &str = "fmi2NewDiscreteStates";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
    const F: &str = "fmi2EnterContinuousTimeMode";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: fmi2Component,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    _enter_event_mode: *mut fmi2Boolean,
    _terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    const F: &str = "fmi2CompletedIntegratorStep";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, _time: fmi2Real) -> fmi2Status {
    const F: &str = "fmi2SetTime";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2SetContinuousStates(
    c: fmi2Component,
    _x: *const fmi2Real,
    _nx: usize,
) -> fmi2Status {
    const F: &str = "fmi2SetContinuousStates";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetDerivatives(
    c: fmi2Component,
    _derivatives: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    const F: &str = "fmi2GetDerivatives";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetEventIndicators(
    c: fmi2Component,
    _event_indicators: *mut fmi2Real,
    _ni: usize,
) -> fmi2Status {
    const F: &str = "fmi2GetEventIndicators";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetContinuousStates(
    c: fmi2Component,
    _x: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    const F: &str = "fmi2GetContinuousStates";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: fmi2Component,
    _x_nominal: *mut fmi2Real,
    _nx: usize,
) -> fmi2Status {
    const F: &str = "fmi2GetNominalsOfContinuousStates";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_sys::fmi2 as h;

    /// Every exported function has exactly the signature of the official headers (bindgen's
    /// `fmi2XxxTYPE`); fmi2Instantiate differs only in the nominal type of the callback struct,
    /// whose layout `types::tests` checks.
    #[test]
    fn exported_signatures_are_the_headers() {
        let _: h::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
        let _: h::fmi2GetVersionTYPE = Some(fmi2GetVersion);
        let _: h::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
        let _: h::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
        let _: h::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
        let _: h::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
        let _: h::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
        let _: h::fmi2TerminateTYPE = Some(fmi2Terminate);
        let _: h::fmi2ResetTYPE = Some(fmi2Reset);
        let _: h::fmi2GetRealTYPE = Some(fmi2GetReal);
        let _: h::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
        let _: h::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
        let _: h::fmi2GetStringTYPE = Some(fmi2GetString);
        let _: h::fmi2SetRealTYPE = Some(fmi2SetReal);
        let _: h::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
        let _: h::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
        let _: h::fmi2SetStringTYPE = Some(fmi2SetString);
        let _: h::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
        let _: h::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
        let _: h::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
        let _: h::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
        let _: h::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
        let _: h::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
        let _: h::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
        let _: h::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
        let _: h::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
        let _: h::fmi2DoStepTYPE = Some(fmi2DoStep);
        let _: h::fmi2CancelStepTYPE = Some(fmi2CancelStep);
        let _: h::fmi2GetStatusTYPE = Some(fmi2GetStatus);
        let _: h::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
        let _: h::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
        let _: h::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
        let _: h::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        let _: h::fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
        let _: h::fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
        let _: h::fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
        let _: h::fmi2SetTimeTYPE = Some(fmi2SetTime);
        let _: h::fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
        let _: h::fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
        let _: h::fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
        let _: h::fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
        let _: h::fmi2GetNominalsOfContinuousStatesTYPE = Some(fmi2GetNominalsOfContinuousStates);
        let _: unsafe extern "C" fn(
            fmi2String,
            fmi2Type,
            fmi2String,
            fmi2String,
            *const fmi2CallbackFunctions,
            fmi2Boolean,
            fmi2Boolean,
        ) -> fmi2Component = fmi2Instantiate;
        let _: unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status =
            fmi2NewDiscreteStates;
    }

    /// What the recording logger received: (status, category, message).
    type Log = Vec<(fmi2Status, String, String)>;

    /// A logger that records into the `Log` its componentEnvironment points to. Rust cannot
    /// define a C-variadic function; the FMU never passes varargs, so a non-variadic callee
    /// reading the five named arguments is what C importers' loggers see too.
    extern "C" fn record(
        env: fmi2ComponentEnvironment,
        _name: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
    ) {
        let log = unsafe { &mut *env.cast::<Log>() };
        let text = |p| unsafe { string(p) }.unwrap_or_default();
        log.push((status, text(category), text(message)));
    }

    fn instantiate(log: &mut Log, guid: &str) -> fmi2Component {
        type Plain =
            extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);
        let logger: fmi2CallbackLogger = Some(unsafe {
            std::mem::transmute::<
                Plain,
                unsafe extern "C" fn(
                    fmi2ComponentEnvironment,
                    fmi2String,
                    fmi2Status,
                    fmi2String,
                    fmi2String,
                    ...
                ),
            >(record)
        });
        let cb = fmi2CallbackFunctions {
            logger,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: (log as *mut Log).cast(),
        };
        let guid = std::ffi::CString::new(guid).unwrap();
        unsafe {
            fmi2Instantiate(
                c"abi".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &cb,
                0,
                1,
            )
        }
    }

    /// A panic inside an entry point returns fmi2Fatal with a logStatusFatal message, and the
    /// instance then refuses everything but fmi2FreeInstance.
    #[test]
    fn panics_do_not_cross_the_boundary() {
        let mut log = Log::new();
        let c = instantiate(&mut log, crate::variables::GUID);
        assert!(!c.is_null());
        let status = with_instance(c, "fmi2DoStep", |_| panic!("boom 100%"));
        assert_eq!(status, fmi2Fatal);
        let (s, category, message) = log.last().unwrap().clone();
        assert_eq!((s, category.as_str()), (fmi2Fatal, "logStatusFatal"));
        assert!(message.contains("panic: boom 100%%"), "{message}");
        unsafe {
            assert_eq!(fmi2Reset(c), fmi2Error);
            fmi2FreeInstance(c);
        }
    }

    #[test]
    fn instantiate_returns_null_with_a_reason() {
        let mut log = Log::new();
        assert!(instantiate(&mut log, "{not-this-build}").is_null());
        assert!(log.last().unwrap().2.contains("different builds"));
        let guid = std::ffi::CString::new(crate::variables::GUID).unwrap();
        let no_logger = fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: ptr::null_mut(),
        };
        unsafe {
            let c = fmi2Instantiate(
                c"x".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &no_logger,
                0,
                0,
            );
            assert!(c.is_null(), "no logger");
            let c = fmi2Instantiate(
                c"x".as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                ptr::null(),
                0,
                0,
            );
            assert!(c.is_null(), "no callbacks");
        }
    }

    #[test]
    fn null_pointers_and_states_are_refused_with_a_log() {
        let mut log = Log::new();
        let c = instantiate(&mut log, crate::variables::GUID);
        unsafe {
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0), fmi2OK);
            assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
            assert_eq!(fmi2GetReal(c, ptr::null(), 2, ptr::null_mut()), fmi2Error);
            assert!(log.last().unwrap().2.contains("vr is NULL"));
            assert_eq!(
                fmi2GetReal(c, ptr::null(), 0, ptr::null_mut()),
                fmi2OK,
                "nvr = 0 is a no-op"
            );
            let mut state: fmi2FMUstate = ptr::null_mut();
            assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2OK);
            assert!(!state.is_null());
            assert_eq!(
                fmi2GetFMUstate(c, &mut state),
                fmi2OK,
                "overwritten in place"
            );
            let mut size = 0usize;
            assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), fmi2OK);
            let mut buf = vec![0 as fmi2Byte; size];
            assert_eq!(
                fmi2SerializeFMUstate(c, state, buf.as_mut_ptr(), size - 1),
                fmi2Error
            );
            assert!(log.last().unwrap().2.contains("too small"));
            assert_eq!(
                fmi2SerializeFMUstate(c, state, buf.as_mut_ptr(), size),
                fmi2OK
            );
            let mut copy: fmi2FMUstate = ptr::null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate(c, buf.as_ptr(), size - 3, &mut copy),
                fmi2Error
            );
            assert!(copy.is_null());
            assert_eq!(
                fmi2DeSerializeFMUstate(c, buf.as_ptr(), size, &mut copy),
                fmi2OK
            );
            assert_eq!(fmi2SetFMUstate(c, copy), fmi2OK);
            let mut bogus = [0u64; 4];
            assert_eq!(fmi2SetFMUstate(c, bogus.as_mut_ptr().cast()), fmi2Error);
            assert_eq!(fmi2SetFMUstate(c, ptr::null_mut()), fmi2Error);
            assert_eq!(fmi2FreeFMUstate(c, &mut state), fmi2OK);
            assert!(state.is_null());
            assert_eq!(fmi2FreeFMUstate(c, &mut state), fmi2OK, "&NULL is ignored");
            assert_eq!(fmi2FreeFMUstate(c, &mut copy), fmi2OK);
            assert_eq!(fmi2FreeFMUstate(c, ptr::null_mut()), fmi2Error);
            let unknown = c"logNothing";
            let list = [unknown.as_ptr()];
            assert_eq!(fmi2SetDebugLogging(c, 1, 1, list.as_ptr()), fmi2Error);
            assert_eq!(fmi2SetDebugLogging(c, 1, 1, ptr::null()), fmi2Error);
            assert_eq!(fmi2SetTime(c, 0.0), fmi2Error);
            assert!(log.last().unwrap().2.contains("Co-Simulation only"));
            fmi2FreeInstance(c);
        }
        assert!(log.iter().all(|(_, category, _)| !category.is_empty()));
    }

    #[test]
    fn null_and_foreign_handles_are_refused() {
        let mut not_a_component = [0u64; 8];
        let foreign = not_a_component.as_mut_ptr().cast();
        unsafe {
            assert_eq!(fmi2DoStep(ptr::null_mut(), 0.0, 1.0, 0), fmi2Error);
            assert_eq!(fmi2Reset(foreign), fmi2Error);
            fmi2FreeInstance(ptr::null_mut());
            fmi2FreeInstance(foreign);
        }
    }

    /// xorshift64*: a fixed-seed generator, so that a failure reproduces.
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

    /// 10 000 random sequences of FMI calls with random (often invalid) arguments through the C
    /// ABI: no panic (no fmi2Fatal), no crash, no non-finite value after an OK fmi2GetReal, every
    /// message with a declared category and escaped `%`.
    #[test]
    fn random_call_sequences_never_crash() {
        use crate::variables::{BaseType, VARIABLES};
        let vrs = |b: BaseType| -> Vec<u32> {
            VARIABLES
                .iter()
                .filter(|v| {
                    v.base == b || (b == BaseType::Integer && v.base == BaseType::Enumeration)
                })
                .map(|v| v.value_reference)
                .chain([9_999, u32::MAX])
                .collect()
        };
        let (reals, integers, booleans) = (
            vrs(BaseType::Real),
            vrs(BaseType::Integer),
            vrs(BaseType::Boolean),
        );
        let all_reals: Vec<u32> = VARIABLES
            .iter()
            .filter(|v| v.base == BaseType::Real)
            .map(|v| v.value_reference)
            .collect();
        let real_values = [
            f64::NAN,
            f64::INFINITY,
            -1.0,
            0.0,
            1e-300,
            1e-4,
            0.002,
            0.014,
            0.5,
            0.9,
            1.0,
            60.0,
            77.0,
            150.0,
            188.5,
            290.0,
            400.0,
            6e5,
            1e9,
        ];
        let int_values = [-1, 0, 1, 2, 3, 4, 5, 6, 36, 360, 1_000_001, i32::MIN];
        let categories = [
            c"logAll".as_ptr(),
            c"logFmiCalls".as_ptr(),
            c"bogus%s".as_ptr(),
        ];
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut statuses = [0usize; 6];
        for sequence in 0..10_000 {
            let mut log = Log::new();
            let c = instantiate(&mut log, crate::variables::GUID);
            assert!(!c.is_null());
            let mut states: Vec<fmi2FMUstate> = Vec::new();
            let mut time = 0.0f64;
            for _ in 0..rng.below(24) + 1 {
                let status = unsafe {
                    match rng.below(20) {
                        0 => fmi2SetupExperiment(
                            c,
                            0,
                            0.0,
                            rng.pick(&[0.0, 0.5, -1.0, f64::NAN]),
                            rng.pick(&[0, 1]),
                            rng.pick(&[0.0, 0.2, 10.0]),
                        ),
                        1 => fmi2EnterInitializationMode(c),
                        2 | 3 => fmi2ExitInitializationMode(c),
                        4..=7 => {
                            let mut t = [0.0];
                            let vr = [0u32];
                            fmi2GetReal(c, vr.as_ptr(), 1, t.as_mut_ptr());
                            time = if t[0].is_finite() { t[0] } else { time };
                            let start = rng.pick(&[time, time, time + 1e-13, time + 0.3, f64::NAN]);
                            let h = rng.pick(&[
                                0.01,
                                1.0 / 30.0,
                                0.07,
                                1e-7,
                                0.0,
                                -0.01,
                                f64::NAN,
                                f64::INFINITY,
                            ]);
                            fmi2DoStep(c, start, h, rng.pick(&[0, 1]))
                        }
                        8 | 9 => {
                            let vr = [rng.pick(&reals), rng.pick(&reals)];
                            let v = [rng.pick(&real_values), rng.pick(&real_values)];
                            fmi2SetReal(c, vr.as_ptr(), rng.below(3), v.as_ptr())
                        }
                        10 => {
                            let vr = [rng.pick(&integers)];
                            let v = [rng.pick(&int_values)];
                            fmi2SetInteger(c, vr.as_ptr(), 1, v.as_ptr())
                        }
                        11 => {
                            let vr = [rng.pick(&booleans)];
                            let v = [rng.pick(&[0, 1, -7])];
                            fmi2SetBoolean(c, vr.as_ptr(), 1, v.as_ptr())
                        }
                        12 => {
                            let mut v = vec![0.0; all_reals.len()];
                            let s =
                                fmi2GetReal(c, all_reals.as_ptr(), all_reals.len(), v.as_mut_ptr());
                            if s == fmi2OK {
                                assert!(
                                    v.iter().all(|x| x.is_finite()),
                                    "sequence {sequence}: {v:?}"
                                );
                            }
                            s
                        }
                        13 => {
                            let mut s: fmi2FMUstate = ptr::null_mut();
                            let status = fmi2GetFMUstate(c, &mut s);
                            if !s.is_null() {
                                states.push(s);
                            }
                            status
                        }
                        14 => match states.last() {
                            Some(&s) => fmi2SetFMUstate(c, s),
                            None => fmi2SetFMUstate(c, ptr::null_mut()),
                        },
                        15 => match states.last() {
                            Some(&s) => {
                                let mut size = 0;
                                fmi2SerializedFMUstateSize(c, s, &mut size);
                                let mut buf = vec![0 as fmi2Byte; size];
                                fmi2SerializeFMUstate(c, s, buf.as_mut_ptr(), size);
                                if rng.below(2) == 0 && !buf.is_empty() {
                                    let i = rng.below(buf.len());
                                    buf[i] = buf[i].wrapping_add(1);
                                }
                                let cut = if rng.below(4) == 0 {
                                    rng.below(buf.len() + 1)
                                } else {
                                    buf.len()
                                };
                                let mut out: fmi2FMUstate = ptr::null_mut();
                                let status =
                                    fmi2DeSerializeFMUstate(c, buf.as_ptr(), cut, &mut out);
                                if !out.is_null() {
                                    states.push(out);
                                }
                                status
                            }
                            None => fmi2OK,
                        },
                        16 => fmi2Reset(c),
                        17 => fmi2Terminate(c),
                        18 => fmi2SetDebugLogging(
                            c,
                            rng.pick(&[0, 1]),
                            rng.below(2),
                            categories[rng.below(3)..].as_ptr(),
                        ),
                        _ => {
                            let mut t = 0.0;
                            fmi2GetRealStatus(
                                c,
                                rng.pick(&[fmi2LastSuccessfulTime, fmi2DoStepStatus]),
                                &mut t,
                            )
                        }
                    }
                };
                assert_ne!(
                    status,
                    fmi2Fatal,
                    "sequence {sequence}: a panic: {:?}",
                    log.last()
                );
                statuses[status as usize] += 1;
            }
            unsafe {
                for mut s in states {
                    assert_eq!(fmi2FreeFMUstate(c, &mut s), fmi2OK);
                }
                fmi2FreeInstance(c);
            }
            for (status, category, message) in &log {
                assert!(
                    super::super::logger::DECLARED_CATEGORIES.contains(&category.as_str()),
                    "{category}"
                );
                assert_ne!(*status, fmi2Pending);
                assert!(
                    !message.replace("%%", "").contains('%'),
                    "unescaped %: {message}"
                );
            }
        }
        // The sequences reach every kind of outcome, not only refusals.
        assert!(
            statuses[fmi2OK as usize] > 10_000 && statuses[fmi2Error as usize] > 10_000,
            "{statuses:?}"
        );
        assert!(
            statuses[fmi2Discard as usize] > 100 && statuses[fmi2Warning as usize] > 100,
            "{statuses:?}"
        );
    }
}
