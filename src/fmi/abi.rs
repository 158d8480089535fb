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
mod tests;
