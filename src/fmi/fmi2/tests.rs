//! Unit tests of the C ABI: NULL and foreign handles, panics, the instance name. (The exports'
//! signatures are checked against the headers at compile time, by `exported!`; the random call
//! sequences and property tests are `conformance`'s.)

use super::abi::*;
use super::types::*;
use crate::fmi::handles::*;
use std::ptr;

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

/// A logger written as a plain Rust function, for the tests.
pub(super) type PlainLogger =
    extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String);

/// `f` as the standard's variadic `fmi2CallbackLogger`.
pub(super) fn as_logger(f: PlainLogger) -> fmi2CallbackLogger {
    // SAFETY: the FMU never passes varargs (its messages are escaped format strings), so a
    // non-variadic callee reads exactly the arguments passed.
    Some(unsafe {
        std::mem::transmute::<
            PlainLogger,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(f)
    })
}

fn instantiate(log: &mut Log, guid: &str) -> fmi2Component {
    let logger = as_logger(record);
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

/// The serialized state of an instance (fmi2GetFMUstate, then fmi2SerializeFMUstate).
fn serialized(c: fmi2Component) -> Vec<u8> {
    let mut state = ptr::null_mut();
    let mut size = 0;
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut state), fmi2OK);
        assert_eq!(fmi2SerializedFMUstateSize(c, state, &mut size), fmi2OK);
        let mut bytes = vec![0u8; size];
        let p = bytes.as_mut_ptr().cast();
        assert_eq!(fmi2SerializeFMUstate(c, state, p, size), fmi2OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut state), fmi2OK);
        bytes
    }
}

/// A call that starts while another call holds the instance (its busy flag, taken here as a
/// second thread's call would) returns fmi2Error, logs why, and changes nothing: the serialized
/// state is byte-identical. fmi2FreeInstance is refused too (logged; the handle stays live).
/// Released, the instance goes on.
#[test]
fn a_call_on_a_busy_instance_is_refused_and_changes_nothing() {
    let mut log = Log::new();
    let c = instantiate(&mut log, crate::variables::GUID);
    let speed = [2u32];
    unsafe {
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(fmi2EnterInitializationMode(c), fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(c), fmi2OK);
        assert_eq!(fmi2DoStep(c, 0.0, 0.013, 1), fmi2OK);
    }
    let before = serialized(c);
    let held = unsafe { busy_of(c) }.unwrap().enter().expect("free");
    let logged = log.len();
    let mut x = [0.0];
    let mut state = ptr::null_mut();
    unsafe {
        let statuses = [
            fmi2DoStep(c, 0.013, 0.013, 1),
            fmi2SetReal(c, speed.as_ptr(), 1, [100.0].as_ptr()),
            fmi2GetReal(c, speed.as_ptr(), 1, x.as_mut_ptr()),
            fmi2GetFMUstate(c, &mut state),
            fmi2Terminate(c),
            fmi2Reset(c),
        ];
        assert_eq!(statuses, [fmi2Error; 6]);
        fmi2FreeInstance(c);
    }
    assert!(state.is_null() && x == [0.0]);
    drop(held);
    let refusals = &log[logged..];
    assert_eq!(refusals.len(), 7, "{refusals:?}");
    for (status, category, message) in refusals {
        assert_eq!((*status, category.as_str()), (fmi2Error, "logStatusError"));
        assert!(
            message.contains("called while another call on this instance is running"),
            "{message}"
        );
    }
    assert!(refusals[6].2.starts_with("fmi2FreeInstance"));
    assert_eq!(serialized(c), before);
    unsafe {
        assert_eq!(fmi2DoStep(c, 0.013, 0.013, 1), fmi2OK);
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
