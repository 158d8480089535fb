//! The exported C ABI: every FMI 2.0 function, common, co-simulation and (refusing with
//! fmi2Error, since the description declares no `<ModelExchange>`) model exchange.
//!
//! The crate's `unsafe` code is here, in the FMI 3 shell's `abi.rs`, in both shells' C types and
//! loggers and in `crate::fmi::handles`: the C boundary, nowhere in the model. Each function checks
//! its pointers (NULL, and a magic number for instance and state handles), turns them into
//! slices and strings, and calls the safe [`Instance`](crate::fmi::core::instance::Instance) inside `catch_unwind`: no panic crosses
//! the C boundary. A panic returns fmi2Fatal with a logged message and leaves the instance in the
//! Fatal state (`fmi2Instantiate` returns NULL). A NULL or foreign instance handle returns
//! fmi2Error without a log (there is no logger to use).
//!
//! The functions that take an instance are written once each by `exported!`: the
//! signature of the standard and a body on the safe instance. Each export's signature is
//! checked at compile time (test builds) against `fmi-sys`' bindgen output of the official
//! headers: by `exported!` itself, or beside the function for the few written out.
//!
//! # Safety
//!
//! Every function is `unsafe extern "C"`: the importer must pass pointers that are NULL or valid
//! for the sizes given (`nvr` elements, `size` bytes), instance handles from `fmi2Instantiate`
//! that were not freed, and state handles from this FMU. That is the FMI 2.0 contract; within it
//! nothing here is undefined behaviour.

#![allow(clippy::missing_safety_doc, non_snake_case)]

use super::logger::c_sink;
use super::types::*;
use crate::fmi::core::instance::{
    Codes, FmuType, Instantiation, Operation, Resources, StatusKind, Variables, Vocabulary,
};
use crate::fmi::core::logger::Status;
use crate::fmi::core::vocabulary::Coded;
use crate::fmi::handles::{
    arg, debug_logging, exported, free_component, header_checked, model_exchange_refusals,
    new_component, slice, slice_mut, state_functions, string, with_instance,
};
use crate::variables::BaseType;
use std::ffi::CStr;
use std::panic;
use std::ptr;

/// The getters and setters, one line each: the value references and values as slices, then the
/// instance's method of the same name.
macro_rules! accessors {
    ($($name:ident($value:ty, $slice:ident) => $method:ident;)*) => {
        exported! {
            fmi2: fmi2Component, fmi2Status;
            $(fn $name(vr: *const fmi2ValueReference, nvr: usize, value: $value) |inst, F| {
                let vr = arg!(inst, F, unsafe { slice(vr, nvr) }, "vr");
                let value = arg!(inst, F, unsafe { $slice(value, nvr) }, "value");
                inst.$method(vr, value)
            };)*
        }
    };
}

accessors! {
    fmi2GetReal(*mut fmi2Real, slice_mut) => get_real;
    fmi2GetInteger(*mut fmi2Integer, slice_mut) => get_integer;
    fmi2GetBoolean(*mut fmi2Boolean, slice_mut) => get_boolean;
    fmi2GetString(*mut fmi2String, slice_mut) => get_string;
    fmi2SetReal(*const fmi2Real, slice) => set_real;
    fmi2SetInteger(*const fmi2Integer, slice) => set_integer;
    fmi2SetBoolean(*const fmi2Boolean, slice) => set_boolean;
    fmi2SetString(*const fmi2String, slice) => set_string;
}

state_functions! {
    fmi2: fmi2Component, fmi2Status, fmi2FMUstate, fmi2Byte;
    fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate, fmi2SerializedFMUstateSize, fmi2SerializeFMUstate, fmi2DeSerializeFMUstate
}

/// The FMI 2.0 names of the core's operations, for its messages.
pub static VOCABULARY: Vocabulary = Vocabulary::new(
    "fmi2",
    spelling,
    ["fmi2Instantiate", "fmi2FreeInstance"],
    ["fmi2False", "fmi2True"],
    "fmi2GetRealStatus(fmi2LastSuccessfulTime)",
    Variables {
        reference: |_, r| r,
        type_name: BaseType::name,
    },
    Codes {
        fmu_type: fmu_type_number,
        status_kind: status_kind_number,
    },
);

/// The `fmi2StatusKind` number of each of the core's status kinds: one table, read both ways.
const STATUS_KINDS: [(fmi2StatusKind, StatusKind); 4] = [
    (fmi2DoStepStatus, StatusKind::DoStepStatus),
    (fmi2PendingStatus, StatusKind::PendingStatus),
    (fmi2LastSuccessfulTime, StatusKind::LastSuccessfulTime),
    (fmi2Terminated, StatusKind::Terminated),
];
/// The `fmi2Type` number of each of the core's FMU types.
const FMU_TYPES: [(fmi2Type, FmuType); 2] = [
    (fmi2ModelExchange, FmuType::ModelExchange),
    (fmi2CoSimulation, FmuType::CoSimulation),
];

/// The core's kind of an FMI 2 number in `table`.
fn from_code<T: Coded>(table: &[(u32, T)], code: u32) -> T {
    let found = table.iter().find(|(c, _)| *c == code);
    found.map_or(T::unknown(code), |&(_, x)| x)
}

/// The FMI 2 number of a core kind in `table` (an unknown one carries its own), for messages.
fn to_code<T: Coded>(table: &[(u32, T)], kind: T) -> String {
    let code = kind.unknown_code();
    let code = code.or_else(|| table.iter().find(|(_, x)| *x == kind).map(|&(c, _)| c));
    code.expect("every kind is in its table").to_string()
}

fn status_kind(value: fmi2StatusKind) -> StatusKind {
    from_code(&STATUS_KINDS, value)
}
fn status_kind_number(kind: StatusKind) -> String {
    to_code(&STATUS_KINDS, kind)
}
fn kind_of(value: fmi2Type) -> FmuType {
    from_code(&FMU_TYPES, value)
}
fn fmu_type_number(kind: FmuType) -> String {
    to_code(&FMU_TYPES, kind)
}

/// FMI 2.0 names every operation as the core does, but writes `FMUstate` and `DeSerialize`
/// where FMI 3.0 (and the core) write `FMUState` and `Deserialize`.
fn spelling(_: Operation, name: &str) -> String {
    name.replace("FMUState", "FMUstate")
        .replace("Deserialize", "DeSerialize")
}

const NO_ME: &str =
    "the FMU implements Co-Simulation only (no <ModelExchange> in modelDescription.xml)";

#[no_mangle]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const libc::c_char {
    c"default".as_ptr()
}

#[no_mangle]
pub unsafe extern "C" fn fmi2GetVersion() -> *const libc::c_char {
    c"2.0".as_ptr()
}

header_checked!(fmi2: fmi2GetTypesPlatform, fmi2GetVersion);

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
            vocabulary: &VOCABULARY,
            instance_name: name.as_deref(),
            fmu_type: kind_of(fmu_type),
            guid: guid.as_deref(),
            resource_location: location.as_deref().map(Resources::Uri),
            logging_on: logging_on != 0,
        };
        new_component(args, sink)
    });
    made.unwrap_or(ptr::null_mut())
}

#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    // SAFETY: NULL or a live handle by the FMI contract.
    unsafe { free_component(c, "fmi2FreeInstance") }
}
header_checked!(fmi2: fmi2FreeInstance);

/// Writes the one value of a status getter.
fn put<T>(out: &mut [T], x: T) -> Status {
    out[0] = x;
    Status::Ok
}

exported! {
    fmi2: fmi2Component, fmi2Status;
    // --- logging, experiment, initialization, termination ------------------------------------
    fn fmi2SetDebugLogging(logging_on: fmi2Boolean, n_categories: usize, categories: *const fmi2String)
        |inst, F| unsafe { debug_logging(inst, F, logging_on != 0, n_categories, categories) };
    fn fmi2SetupExperiment(
        tolerance_defined: fmi2Boolean,
        tolerance: fmi2Real,
        start_time: fmi2Real,
        stop_time_defined: fmi2Boolean,
        stop_time: fmi2Real,
    ) |inst, _F| inst.setup_experiment(
        (tolerance_defined != 0).then_some(tolerance),
        start_time,
        (stop_time_defined != 0).then_some(stop_time),
    );
    fn fmi2EnterInitializationMode() |inst, _F| inst.enter_initialization_mode();
    fn fmi2ExitInitializationMode() |inst, _F| inst.exit_initialization_mode();
    fn fmi2Terminate() |inst, _F| inst.terminate();
    fn fmi2Reset() |inst, _F| inst.reset();

    // --- FMU state ---------------------------------------------------------------------------
    fn fmi2GetDirectionalDerivative(
        _v_unknown_ref: *const fmi2ValueReference,
        _n_unknown: usize,
        _v_known_ref: *const fmi2ValueReference,
        _n_known: usize,
        _dv_known: *const fmi2Real,
        _dv_unknown: *mut fmi2Real,
    ) |inst, F| inst.unsupported(F, "the FMU declares providesDirectionalDerivative = false");

    // --- co-simulation -----------------------------------------------------------------------
    fn fmi2SetRealInputDerivatives(
        _vr: *const fmi2ValueReference,
        _nvr: usize,
        _order: *const fmi2Integer,
        _value: *const fmi2Real,
    ) |inst, F| inst.unsupported(F, "the FMU declares canInterpolateInputs = false");
    fn fmi2GetRealOutputDerivatives(
        _vr: *const fmi2ValueReference,
        _nvr: usize,
        _order: *const fmi2Integer,
        _value: *mut fmi2Real,
    ) |inst, F| inst.unsupported(F, "the FMU declares maxOutputDerivativeOrder = 0");
    fn fmi2DoStep(
        current_communication_point: fmi2Real,
        communication_step_size: fmi2Real,
        no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    ) |inst, _F| inst.do_step(
        current_communication_point,
        communication_step_size,
        no_set_fmu_state_prior_to_current_point != 0,
    );
    fn fmi2CancelStep() |inst, F| inst.unsupported(
        F,
        "fmi2DoStep is never asynchronous (canRunAsynchronuously = false): no step is pending",
    );
    fn fmi2GetStatus(kind: fmi2StatusKind, value: *mut fmi2Status) |inst, F| {
        arg!(inst, F, unsafe { slice_mut(value, 1) }, "value");
        inst.get_other_status(Operation::GetStatus, status_kind(kind))
    };
    fn fmi2GetRealStatus(kind: fmi2StatusKind, value: *mut fmi2Real) |inst, F| {
        let out = arg!(inst, F, unsafe { slice_mut(value, 1) }, "value");
        inst.get_real_status(status_kind(kind)).map_or_else(|s| s, |t| put(out, t))
    };
    fn fmi2GetIntegerStatus(kind: fmi2StatusKind, value: *mut fmi2Integer) |inst, F| {
        arg!(inst, F, unsafe { slice_mut(value, 1) }, "value");
        inst.get_other_status(Operation::GetIntegerStatus, status_kind(kind))
    };
    fn fmi2GetBooleanStatus(kind: fmi2StatusKind, value: *mut fmi2Boolean) |inst, F| {
        let out = arg!(inst, F, unsafe { slice_mut(value, 1) }, "value");
        inst.get_boolean_status(status_kind(kind)).map_or_else(|s| s, |b| put(out, if b { fmi2True } else { fmi2False }))
    };
    fn fmi2GetStringStatus(kind: fmi2StatusKind, value: *mut fmi2String) |inst, F| {
        arg!(inst, F, unsafe { slice_mut(value, 1) }, "value");
        inst.get_other_status(Operation::GetStringStatus, status_kind(kind))
    };

    // --- model exchange: exported (FMI 2.0.5 §2.3 wants every symbol) but not supported ------
    fn fmi2EnterEventMode() |inst, F| inst.unsupported(F, NO_ME);
}

// The rest of model exchange, in the shape FMI 3.0 shares (fmi2NewDiscreteStates below).
model_exchange_refusals! {
    fmi2: fmi2Component, fmi2Status, fmi2Real, fmi2Boolean, NO_ME;
    enter_continuous_time_mode: fmi2EnterContinuousTimeMode,
    completed_integrator_step: fmi2CompletedIntegratorStep,
    set_time: fmi2SetTime,
    set_continuous_states: fmi2SetContinuousStates,
    get_derivatives: fmi2GetDerivatives,
    get_event_indicators: fmi2GetEventIndicators,
    get_continuous_states: fmi2GetContinuousStates,
    get_nominals_of_continuous_states: fmi2GetNominalsOfContinuousStates,
}

/// Outside `exported!`: its `fmi2EventInfo` is the shell's own struct (its layout is checked
/// against bindgen's in `types`), so the header check is the one below.
#[no_mangle]
pub unsafe extern "C" fn fmi2NewDiscreteStates(
    c: fmi2Component,
    _event_info: *mut fmi2EventInfo,
) -> fmi2Status {
    const F: &str = "fmi2NewDiscreteStates";
    with_instance(c, F, |inst| inst.unsupported(F, NO_ME))
}

/// fmi2Instantiate and fmi2NewDiscreteStates have the headers' signatures but for the nominal
/// type of one struct (ours, of bindgen's layout): each header type is the signature with
/// bindgen's struct, and each function the same signature with ours.
#[cfg(test)]
const _: () = {
    use fmi_sys::fmi2 as h;
    type Instantiate<S> = unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const S,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component;
    let _: h::fmi2InstantiateTYPE = None::<Instantiate<h::fmi2CallbackFunctions>>;
    let _: Instantiate<fmi2CallbackFunctions> = fmi2Instantiate;
    type NewDiscreteStates<S> = unsafe extern "C" fn(fmi2Component, *mut S) -> fmi2Status;
    let _: h::fmi2NewDiscreteStatesTYPE = None::<NewDiscreteStates<h::fmi2EventInfo>>;
    let _: NewDiscreteStates<fmi2EventInfo> = fmi2NewDiscreteStates;
};
