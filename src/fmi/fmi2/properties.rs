//! Property tests (proptest) of the C ABI: random call sequences with random values, extreme
//! and non-finite ones included, and crafted states with valid checksums. After every call:
//!
//! - no fmi2DoStep marches more crank-angle substeps than the bound (counted from the angle the
//!   model turned, not from wall time);
//! - an fmi2OK fmi2GetReal never comes with a non-finite value;
//! - a refused call (fmi2Discard or fmi2Error with its reason logged, other than the substep
//!   bound and a failure of the model, which are work done) leaves the serialized state
//!   byte-identical;
//! - nothing panics (no fmi2Fatal).
//!
//! The case count is small enough for the valgrind memcheck of `scripts/test`;
//! `PROPTEST_CASES` raises it for a longer search.

use super::abi::*;
use super::types::*;
use crate::fmi::handles::instance_of;
use crate::variables::{self, BaseType, VARIABLES};
use proptest::prelude::*;
use std::ffi::CStr;
use std::ptr;

/// The bound of work per call in these tests (the default is 1e6; smaller keeps them fast).
const MAX_SUBSTEPS: f64 = 2_000.0;

/// What the logger received, and the instance names it was handed (as bytes).
#[derive(Default)]
struct Env {
    log: Vec<(fmi2Status, String, String)>,
    names: Vec<Vec<u8>>,
}

extern "C" fn record(
    env: fmi2ComponentEnvironment,
    name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    // SAFETY: the environment is the test's Env; the FMU passes NUL-terminated strings.
    let env = unsafe { &mut *env.cast::<Env>() };
    let text = |p: fmi2String| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    env.names
        .push(unsafe { CStr::from_ptr(name) }.to_bytes().to_vec());
    env.log.push((status, text(category), text(message)));
}

fn callbacks(env: &mut Env) -> fmi2CallbackFunctions {
    let logger = super::tests::as_logger(record);
    fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: (env as *mut Env).cast(),
    }
}

fn instantiate(env: &mut Env, name: &CStr) -> fmi2Component {
    let cb = callbacks(env);
    let guid = std::ffi::CString::new(variables::GUID).unwrap();
    // SAFETY: valid strings and callbacks for the call.
    unsafe {
        fmi2Instantiate(
            name.as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0,
        )
    }
}

/// The serialized state of the instance, through the C ABI.
fn serialized(c: fmi2Component) -> Vec<u8> {
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: a live instance and valid out-pointers.
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut s), fmi2OK);
        let mut n = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, s, &mut n), fmi2OK);
        let mut buf = vec![0u8; n];
        assert_eq!(
            fmi2SerializeFMUstate(c, s, buf.as_mut_ptr().cast(), n),
            fmi2OK
        );
        assert_eq!(fmi2FreeFMUstate(c, &mut s), fmi2OK);
        buf
    }
}

/// The bytes with the 8 bytes at `offset` of the payload set to `value`, and a valid CRC.
fn crafted(bytes: &[u8], offset: usize, value: f64) -> Vec<u8> {
    let body = bytes.len() - 4;
    let mut out = bytes[..body].to_vec();
    // The payload follows magic, version, GUID length and GUID, payload length.
    let guid_len = u32::from_le_bytes(out[12..16].try_into().unwrap()) as usize;
    let start = 16 + guid_len + 8;
    if body >= start + 8 {
        let at = start + offset % (body - start - 7);
        out[at..at + 8].copy_from_slice(&value.to_le_bytes());
    }
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// One call of a random sequence.
#[derive(Clone, Debug)]
enum Call {
    Setup {
        tolerance: Option<f64>,
        stop: Option<f64>,
    },
    Enter,
    Exit,
    /// fmi2SetupExperiment, fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    Initialize,
    SetReal(usize, f64),
    SetInteger(usize, i32),
    SetBoolean(usize, i32),
    /// A step from the instance time (offset 0) or elsewhere, of a size.
    DoStep {
        offset: f64,
        h: f64,
    },
    GetAllReals,
    Terminate,
    Reset,
    /// Restores a crafted copy of the current state.
    Crafted {
        offset: usize,
        value: f64,
    },
    /// Saves, steps and restores the state.
    RoundTrip,
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![
            f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, 5e-324, 1e-300, -1.0, 1.0,
            77.0, 150.0, 290.0, 400.0, 1000.0, 188.5, 314.159, 6e5, 1e9, 1.6e17, 2e17, 1e100,
            1e200, 1e300, -1e300,
        ]),
        1 => any::<f64>(),
        2 => 0.0..1000.0f64,
    ]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![1e-3, 0.01, 0.1, 1.0, 1e3, 1e9]),
        1 => value(),
    ]
}

fn call() -> impl Strategy<Value = Call> {
    prop_oneof![
        1 => (prop::option::of(value()), prop::option::of(step_size()))
            .prop_map(|(tolerance, stop)| Call::Setup { tolerance, stop }),
        1 => Just(Call::Enter),
        2 => Just(Call::Exit),
        3 => Just(Call::Initialize),
        6 => (any::<usize>(), value()).prop_map(|(v, x)| Call::SetReal(v, x)),
        1 => (any::<usize>(), prop::sample::select(vec![-1, 0, 1, 2, 3, 4, 5, 36, 360, i32::MAX]))
            .prop_map(|(v, x)| Call::SetInteger(v, x)),
        1 => (any::<usize>(), any::<i32>()).prop_map(|(v, x)| Call::SetBoolean(v, x)),
        6 => (prop::sample::select(vec![0.0, 0.0, 0.0, 1e-6, -1.0, f64::NAN]), step_size())
            .prop_map(|(offset, h)| Call::DoStep { offset, h }),
        2 => Just(Call::GetAllReals),
        1 => Just(Call::Terminate),
        1 => Just(Call::Reset),
        2 => (any::<usize>(), value()).prop_map(|(offset, value)| Call::Crafted { offset, value }),
        1 => Just(Call::RoundTrip),
    ]
}

fn vrs(base: BaseType) -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| {
            v.base == base || (base == BaseType::Integer && v.base == BaseType::Enumeration)
        })
        .map(|v| v.value_reference)
        .collect()
}

/// Which of the inputs and a few parameters a SetReal picks (inputs most often).
fn real_target(k: usize) -> u32 {
    let inputs = ["speed", "T_cold", "T_hot", "crank_angle"];
    let reals = vrs(BaseType::Real);
    if k % 8 != 0 {
        variables::by_name(inputs[k % inputs.len()])
            .unwrap()
            .value_reference
    } else {
        reals[k % reals.len()]
    }
}

/// Runs one call; the status and whether the call was a refusal (by its log).
///
/// `env` is the logger's environment: the FMU writes to it during the calls, so it is only
/// borrowed between them.
fn run(c: fmi2Component, env: *mut Env, call: &Call) -> Result<(), TestCaseError> {
    if let Call::Initialize = call {
        // The calls before fmi2ExitInitializationMode, which is the one checked.
        // SAFETY: a live instance.
        unsafe {
            let _ = fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
            let _ = fmi2EnterInitializationMode(c);
        }
    }
    let before = serialized(c);
    // SAFETY: a live instance; every pointer below is valid for its length.
    let inst = unsafe { instance_of(c) }.unwrap();
    let marched = inst.substeps_marched();
    let time = inst.get_real_status(fmi2LastSuccessfulTime).unwrap_or(0.0);
    // SAFETY: no call into the FMU while this borrow lives.
    unsafe { (*env).log.clear() };
    let status = unsafe {
        match *call {
            Call::Setup { tolerance, stop } => fmi2SetupExperiment(
                c,
                tolerance.is_some() as i32,
                tolerance.unwrap_or(0.0),
                0.0,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            ),
            Call::Enter => fmi2EnterInitializationMode(c),
            Call::Exit => fmi2ExitInitializationMode(c),
            Call::Initialize => fmi2ExitInitializationMode(c),
            Call::SetReal(k, x) => fmi2SetReal(c, &real_target(k), 1, &x),
            Call::SetInteger(k, x) => {
                let v = vrs(BaseType::Integer);
                fmi2SetInteger(c, &v[k % v.len()], 1, &x)
            }
            Call::SetBoolean(k, x) => {
                let v = vrs(BaseType::Boolean);
                fmi2SetBoolean(c, &v[k % v.len()], 1, &x)
            }
            Call::DoStep { offset, h } => fmi2DoStep(c, time + offset, h, 0),
            Call::GetAllReals => {
                let (s, finite) = super::tests::all_reals_finite(c);
                prop_assert!(finite, "OK with a non-finite value");
                s
            }
            Call::Terminate => fmi2Terminate(c),
            Call::Reset => fmi2Reset(c),
            Call::Crafted { offset, value } => {
                let bytes = crafted(&before, offset, value);
                let mut s: fmi2FMUstate = ptr::null_mut();
                let d = fmi2DeSerializeFMUstate(c, bytes.as_ptr().cast(), bytes.len(), &mut s);
                if d == fmi2OK {
                    let set = fmi2SetFMUstate(c, s);
                    fmi2FreeFMUstate(c, &mut s);
                    set
                } else {
                    d
                }
            }
            Call::RoundTrip => {
                let mut s: fmi2FMUstate = ptr::null_mut();
                prop_assert_eq!(fmi2GetFMUstate(c, &mut s), fmi2OK);
                let _ = fmi2DoStep(c, time, 0.01, 0);
                prop_assert_eq!(fmi2SetFMUstate(c, s), fmi2OK);
                prop_assert_eq!(fmi2FreeFMUstate(c, &mut s), fmi2OK);
                prop_assert_eq!(serialized(c), before.clone(), "restored byte for byte");
                fmi2OK
            }
        }
    };
    // SAFETY: the FMU is not running; the borrow ends before the next call.
    let log = unsafe { std::mem::take(&mut (*env).log) };
    prop_assert!(status != fmi2Fatal, "{:?}: fatal: {:?}", call, log);
    let inst = unsafe { instance_of(c) }.unwrap();
    if let Call::DoStep { .. } = call {
        let done = inst.substeps_marched() - marched;
        prop_assert!(
            done <= MAX_SUBSTEPS + 1.0,
            "{:?} marched {} substeps",
            call,
            done
        );
    }
    // Every value readable with OK is finite.
    let v = vrs(BaseType::Real);
    let mut out = vec![0.0; v.len()];
    if inst.get_real(&v, &mut out) == crate::fmi::core::logger::Status::Ok {
        prop_assert!(out.iter().all(|x| x.is_finite()), "after {:?}", call);
    }
    // A refusal logs its reason under logStatusDiscard or logStatusError; the bound of work and
    // a failure of the model log there too but are work done, and a notice escalated by
    // notice_status logs under its logNotice* category.
    let refused = (status == fmi2Discard || status == fmi2Error)
        && log.iter().any(|(_, category, message)| {
            (category == "logStatusDiscard" || category == "logStatusError")
                && !message.contains("bound of work per call")
                && !message.contains("the model failed")
        });
    if refused {
        let after = serialized(c);
        prop_assert!(
            after == before,
            "{:?} refused ({}) but changed the state: {:?}",
            call,
            status,
            log
        );
    }
    Ok(())
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(256)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), failure_persistence: None, ..ProptestConfig::default() })]

    /// Random call sequences: the bound, no non-finite value behind an OK, refusals without a
    /// trace, no panic.
    #[test]
    fn random_sequences_keep_the_properties(
        prefix in prop::collection::vec(call(), 0..4),
        calls in prop::collection::vec(call(), 1..24),
    ) {
        let env = Box::into_raw(Box::default());
        // SAFETY: the Box lives until the end of the test, after the instance is freed.
        let c = instantiate(unsafe { &mut *env }, c"props");
        prop_assert!(!c.is_null());
        unsafe { instance_of(c) }.unwrap().set_max_substeps(MAX_SUBSTEPS);
        // Most sequences get to Step Complete first, where most of the work is.
        let start = [Call::Setup { tolerance: None, stop: None }, Call::Enter, Call::Exit];
        for call in prefix.iter().chain(start.iter()).chain(calls.iter()) {
            if let Err(e) = run(c, env, call) {
                unsafe { fmi2FreeInstance(c); drop(Box::from_raw(env)) };
                return Err(e);
            }
        }
        unsafe { fmi2FreeInstance(c); drop(Box::from_raw(env)) };
    }
}

/// The instance name reaches the logger byte for byte, also when it is not UTF-8 (it was
/// re-encoded lossily, as U+FFFD).
#[test]
fn the_instance_name_is_passed_back_byte_for_byte() {
    let name = c"st\xe9rling \xff\xfe #1 100%";
    let env: *mut Env = Box::into_raw(Box::default());
    let c = instantiate(unsafe { &mut *env }, name);
    assert!(!c.is_null());
    let bogus = c"logNoSuchCategory";
    // SAFETY: a live instance and one valid category string.
    let status = unsafe { fmi2SetDebugLogging(c, 1, 1, &bogus.as_ptr()) };
    assert_eq!(status, fmi2Error);
    unsafe { fmi2FreeInstance(c) };
    // SAFETY: the instance is freed: nothing writes to env any more.
    let env = unsafe { Box::from_raw(env) };
    assert!(!env.names.is_empty());
    assert!(
        env.names.iter().all(|n| n == name.to_bytes()),
        "{:?}",
        env.names
    );
}
