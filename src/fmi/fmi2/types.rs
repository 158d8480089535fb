//! The C types of FMI 2.0 (`fmi2TypesPlatform.h` "default", `fmi2FunctionTypes.h`), written out as
//! exact `#[repr(C)]` definitions.
//!
//! Why not `fmi-sys` as a dependency of the library: it needs libclang and bindgen at build time,
//! and it links a C logger shim and a `#[no_mangle] callback_log` function that a `cdylib` would
//! export into every importer's process (a duplicate symbol next to a Rust importer built on
//! `fmi-sys` itself). Instead the unit tests below check every definition here against `fmi-sys`'
//! bindgen output of the official headers (a dev-dependency only), and test builds check the
//! signature of every exported function against it (`header_checked!` in `crate::fmi::handles`).
//!
//! Enumerations are `c_uint`, as bindgen (following GCC/Clang) gives a C `enum` whose enumerators
//! are all non-negative: the same size, alignment and register as `int` on every supported ABI.

#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use libc::{c_char, c_int, c_uint, c_void};

pub type fmi2Component = *mut c_void;
pub type fmi2ComponentEnvironment = *mut c_void;
pub type fmi2FMUstate = *mut c_void;
pub type fmi2ValueReference = c_uint;
pub type fmi2Real = f64;
pub type fmi2Integer = c_int;
pub type fmi2Boolean = c_int;
pub type fmi2Char = c_char;
pub type fmi2String = *const fmi2Char;
pub type fmi2Byte = c_char;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

/// A C enumeration: its type and its enumerators.
macro_rules! c_enum {
    ($(#[$doc:meta])* $name:ident { $($item:ident = $value:literal),* $(,)? }) => {
        $(#[$doc])*
        pub type $name = c_uint;
        $(pub const $item: $name = $value;)*
    };
}

c_enum! { /** `fmi2Status`. */ fmi2Status { fmi2OK = 0, fmi2Warning = 1, fmi2Discard = 2, fmi2Error = 3, fmi2Fatal = 4, fmi2Pending = 5 } }
c_enum! { /** `fmi2Type`. */ fmi2Type { fmi2ModelExchange = 0, fmi2CoSimulation = 1 } }
c_enum! { /** `fmi2StatusKind`. */ fmi2StatusKind { fmi2DoStepStatus = 0, fmi2PendingStatus = 1, fmi2LastSuccessfulTime = 2, fmi2Terminated = 3 } }

/// `fmi2CallbackLogger`: C-variadic; the FMU formats its messages itself and passes no varargs.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        componentEnvironment: fmi2ComponentEnvironment,
        instanceName: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
pub type fmi2StepFinished = Option<
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status),
>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// `fmi2EventInfo` (Model Exchange only; here for the exported ME signatures).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2EventInfo {
    pub newDiscreteStatesNeeded: fmi2Boolean,
    pub terminateSimulation: fmi2Boolean,
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    pub nextEventTimeDefined: fmi2Boolean,
    pub nextEventTime: fmi2Real,
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_sys::fmi2 as h;
    use std::mem::{align_of, offset_of, size_of};

    /// Same type, checked by the compiler: `same::<A, B>()` only compiles for A == B.
    fn same<A, B>()
    where
        A: Is<B>,
    {
    }
    trait Is<T> {}
    impl<T> Is<T> for T {}

    #[test]
    fn scalar_types_are_the_headers() {
        same::<fmi2Component, h::fmi2Component>();
        same::<fmi2ComponentEnvironment, h::fmi2ComponentEnvironment>();
        same::<fmi2FMUstate, h::fmi2FMUstate>();
        same::<fmi2ValueReference, h::fmi2ValueReference>();
        same::<fmi2Real, h::fmi2Real>();
        same::<fmi2Integer, h::fmi2Integer>();
        same::<fmi2Boolean, h::fmi2Boolean>();
        same::<fmi2Char, h::fmi2Char>();
        same::<fmi2String, h::fmi2String>();
        same::<fmi2Byte, h::fmi2Byte>();
        same::<fmi2Status, h::fmi2Status>();
        same::<fmi2Type, h::fmi2Type>();
        same::<fmi2StatusKind, h::fmi2StatusKind>();
        same::<fmi2CallbackLogger, h::fmi2CallbackLogger>();
        same::<fmi2CallbackAllocateMemory, h::fmi2CallbackAllocateMemory>();
        same::<fmi2CallbackFreeMemory, h::fmi2CallbackFreeMemory>();
        same::<fmi2StepFinished, h::fmi2StepFinished>();
    }

    #[test]
    fn constants_are_the_headers() {
        assert_eq!(
            [
                fmi2OK,
                fmi2Warning,
                fmi2Discard,
                fmi2Error,
                fmi2Fatal,
                fmi2Pending
            ],
            [
                h::fmi2Status_fmi2OK,
                h::fmi2Status_fmi2Warning,
                h::fmi2Status_fmi2Discard,
                h::fmi2Status_fmi2Error,
                h::fmi2Status_fmi2Fatal,
                h::fmi2Status_fmi2Pending
            ]
        );
        assert_eq!(
            [fmi2ModelExchange, fmi2CoSimulation],
            [h::fmi2Type_fmi2ModelExchange, h::fmi2Type_fmi2CoSimulation]
        );
        assert_eq!(
            [
                fmi2DoStepStatus,
                fmi2PendingStatus,
                fmi2LastSuccessfulTime,
                fmi2Terminated
            ],
            [
                h::fmi2StatusKind_fmi2DoStepStatus,
                h::fmi2StatusKind_fmi2PendingStatus,
                h::fmi2StatusKind_fmi2LastSuccessfulTime,
                h::fmi2StatusKind_fmi2Terminated
            ]
        );
        assert_eq!((fmi2True, fmi2False), (1, 0));
    }

    /// Same size, alignment and field offsets as bindgen's struct of the header.
    macro_rules! same_layout {
        ($ours:ty, $theirs:ty, $($field:ident),*) => {
            assert_eq!(size_of::<$ours>(), size_of::<$theirs>());
            assert_eq!(align_of::<$ours>(), align_of::<$theirs>());
            $(assert_eq!(offset_of!($ours, $field), offset_of!($theirs, $field));)*
        };
    }

    #[test]
    fn structs_have_the_headers_layout() {
        #[rustfmt::skip]
        same_layout!(fmi2CallbackFunctions, h::fmi2CallbackFunctions, logger, allocateMemory, freeMemory, stepFinished, componentEnvironment);
        #[rustfmt::skip]
        same_layout!(fmi2EventInfo, h::fmi2EventInfo, newDiscreteStatesNeeded, terminateSimulation, nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, nextEventTimeDefined, nextEventTime);
    }
}
