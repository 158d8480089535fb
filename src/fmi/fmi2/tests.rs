//! Unit tests of the C ABI: NULL and foreign handles, panics, and random call sequences. (The
//! exports' signatures are checked against the headers at compile time, by `exported!`.)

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

/// Every Real variable of `c` at once: the status and whether an OK came with only finite values.
pub(super) fn all_reals_finite(c: fmi2Component) -> (fmi2Status, bool) {
    let v = crate::fmi::core::instance::real_value_references();
    let mut out = vec![0.0; v.len()];
    let s = unsafe { fmi2GetReal(c, v.as_ptr(), v.len(), out.as_mut_ptr()) };
    (s, s != fmi2OK || out.iter().all(|x| x.is_finite()))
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
            .filter(|v| v.base == b || (b == BaseType::Integer && v.base == BaseType::Enumeration))
            .map(|v| v.value_reference)
            .chain([9_999, u32::MAX])
            .collect()
    };
    let (reals, integers, booleans) = (
        vrs(BaseType::Real),
        vrs(BaseType::Integer),
        vrs(BaseType::Boolean),
    );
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
                        let (s, finite) = all_reals_finite(c);
                        assert!(finite, "sequence {sequence}: OK with a non-finite value");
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
                            let status = fmi2DeSerializeFMUstate(c, buf.as_ptr(), cut, &mut out);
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
                crate::fmi::core::logger::DECLARED_CATEGORIES.contains(&category.as_str()),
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
