//! The C types of FMI 3.0 (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`) that the shell uses,
//! checked against `fmi-sys`' bindgen output of the official headers by `tests`.

#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use libc::{c_char, c_uint, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
/// Type aliases of the platform types.
macro_rules! aliases {
    ($($name:ident = $ty:ty),* $(,)?) => { $(pub type $name = $ty;)* };
}

#[rustfmt::skip]
aliases! {
    fmi3ValueReference = u32, fmi3Float32 = f32, fmi3Float64 = f64,
    fmi3Int8 = i8, fmi3UInt8 = u8, fmi3Int16 = i16, fmi3UInt16 = u16,
    fmi3Int32 = i32, fmi3UInt32 = u32, fmi3Int64 = i64, fmi3UInt64 = u64,
}
pub type fmi3Boolean = bool;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;
/// `fmi3Status`, `fmi3DependencyKind`, `fmi3IntervalQualifier`: C enumerations.
pub type fmi3Status = c_uint;
pub type fmi3DependencyKind = c_uint;
pub type fmi3IntervalQualifier = c_uint;

/// `fmi3LogMessageCallback`: a plain string message (no printf format, unlike FMI 2).
#[rustfmt::skip]
pub type fmi3LogMessageCallback = Option<unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment, status: fmi3Status, category: fmi3String, message: fmi3String)>;

/// `fmi3IntermediateUpdateCallback` (never called: no intermediate update).
#[rustfmt::skip]
pub type fmi3IntermediateUpdateCallback = Option<unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment, intermediateUpdateTime: fmi3Float64, intermediateVariableSetRequested: fmi3Boolean, intermediateVariableGetAllowed: fmi3Boolean, intermediateStepFinished: fmi3Boolean, canReturnEarly: fmi3Boolean, earlyReturnRequested: *mut fmi3Boolean, earlyReturnTime: *mut fmi3Float64)>;

/// The scheduled-execution callbacks (never called: no scheduled execution).
pub type fmi3ClockUpdateCallback =
    Option<unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment)>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;
