//! The conformance harness of the C ABI, the same for every standard (test builds only): one
//! alphabet of calls ([`Call`]), one executor ([`Harness`]) with the invariants that hold after
//! every call, and one generator of call sequences: proptest's, with shrinking ([`properties`]).
//!
//! A standard enters through a small adapter, an [`Abi`]: each neutral call made through that
//! standard's exported functions. Value references are the core's (one space per type, as in
//! FMI 2); the adapter maps them to its standard's. `fmi2::conformance` and
//! `fmi3::conformance` instantiate the same tests with their adapter.

pub(crate) mod properties;
pub(crate) mod suite;

use crate::fmi::core::instance::Instance;
use crate::fmi::core::logger::Status;
use crate::fmi::handles::instance_of;
use crate::variables::{BaseType, VARIABLES};
use std::ffi::{c_char, c_void, CStr};
use std::ptr;

/// An instance or state handle (`fmi2Component`, `fmi3Instance`, `fmi2FMUstate`, …).
pub(crate) type Handle = *mut c_void;

/// What the adapter's logger received: (status, category, message) and the instance names (FMI
/// 2 passes one with every message).
#[derive(Default)]
pub(crate) struct Env {
    pub log: Vec<(u32, String, String)>,
    pub names: Vec<Vec<u8>>,
}

impl Env {
    /// Records one message: what the adapters' loggers do.
    ///
    /// SAFETY (caller): `env` is a harness's Env; the strings are NUL-terminated.
    pub unsafe fn record(
        env: *mut c_void,
        name: Option<*const c_char>,
        status: u32,
        category: *const c_char,
        message: *const c_char,
    ) {
        // SAFETY: the caller's contract.
        let (env, text) = unsafe { (&mut *env.cast::<Env>(), |p| CStr::from_ptr(p)) };
        if let Some(name) = name {
            env.names.push(text(name).to_bytes().to_vec());
        }
        let (category, message) = (text(category), text(message));
        let owned = |s: &CStr| s.to_string_lossy().into_owned();
        env.log.push((status, owned(category), owned(message)));
    }
}

/// A standard's C ABI, called with neutral arguments. Each method makes the one call of the
/// standard that its name says (with pointers valid for the lengths given; where the standard
/// has no such call, its doc says what instead) and returns its status as the C value.
pub(crate) trait Abi: Sized {
    /// "FMI 2.0" or "FMI 3.0", for messages.
    const STANDARD: &'static str;
    /// The value references of the standard's array variables (none in FMI 2).
    const ARRAYS: &'static [u32];
    /// The elements of each array.
    const ARRAY_LENGTH: usize;
    /// How many exported-but-unsupported functions [`Abi::unsupported`] calls.
    const UNSUPPORTED: usize;

    /// A co-simulation instance of this build that logs into `*env` (NULL when refused).
    fn instantiate(env: *mut Env, name: &CStr, logging_on: bool) -> Self;
    fn handle(&self) -> Handle;
    fn free_instance(&mut self);
    /// FMI 2's fmi2SetupExperiment. FMI 3 passes the experiment to EnterInitializationMode:
    /// its adapter keeps it for the next [`Abi::enter_initialization_mode`] and returns None.
    fn setup_experiment(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Option<u32>;
    fn enter_initialization_mode(&mut self) -> u32;
    fn exit_initialization_mode(&mut self) -> u32;
    /// DoStep; `null_outputs`: NULL for FMI 3's output arguments (an importer's bug).
    fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool, null_outputs: bool) -> u32;
    fn terminate(&mut self) -> u32;
    fn reset(&mut self) -> u32;
    /// Get Real / Float64 of `vr` (arrays included) into `out`, whose length is nValues.
    fn get_reals(&mut self, vr: &[u32], out: &mut [f64]) -> u32;
    fn set_reals(&mut self, vr: &[u32], values: &[f64]) -> u32;
    /// Get Integer; FMI 3 with `wide` as Int64, else as Int32.
    fn get_integers(&mut self, vr: &[u32], out: &mut [i64], wide: bool) -> u32;
    /// Set Integer; FMI 2 and FMI 3's Int32 take the low 32 bits, FMI 3's Int64 all.
    fn set_integers(&mut self, vr: &[u32], values: &[i64], wide: bool) -> u32;
    fn get_booleans(&mut self, vr: &[u32], out: &mut [bool]) -> u32;
    /// Set Boolean; FMI 2 passes the integer as it is, FMI 3 whether it is non-zero.
    fn set_booleans(&mut self, vr: &[u32], values: &[i32]) -> u32;
    fn get_state(&mut self, state: &mut Handle) -> u32;
    fn set_state(&mut self, state: Handle) -> u32;
    fn free_state(&mut self, state: &mut Handle) -> u32;
    fn state_size(&mut self, state: Handle, size: &mut usize) -> u32;
    /// Serialize into `buffer` (its length is the size passed).
    fn serialize(&mut self, state: Handle, buffer: &mut [u8]) -> u32;
    fn deserialize(&mut self, bytes: &[u8], state: &mut Handle) -> u32;
    fn set_debug_logging(&mut self, on: bool, categories: &[*const c_char]) -> u32;
    /// FMI 2's fmi2GetRealStatus of `kind` (FMI 3 has no status getters: None).
    fn get_real_status(&mut self, kind: u32) -> Option<u32>;
    /// The `k`-th (mod [`Abi::UNSUPPORTED`]) exported function that the FMU does not support.
    fn unsupported(&mut self, k: usize) -> u32;
    /// Whether a logged message is as the standard's logger wants it (FMI 2 a printf format
    /// with every `%` escaped, FMI 3 plain text) and names no other standard's function.
    fn well_formed_message(message: &str) -> bool;
}

/// The core's status of a C status; fmi2Pending (and anything else) is never returned.
pub(crate) fn status(c: u32) -> Status {
    match c {
        0 => Status::Ok,
        1 => Status::Warning,
        2 => Status::Discard,
        3 => Status::Error,
        4 => Status::Fatal,
        _ => panic!("status {c}: never returned by this FMU"),
    }
}

/// One call of a sequence, in neutral terms.
#[derive(Clone, Debug)]
pub(crate) enum Call {
    Setup {
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    },
    Enter,
    Exit,
    /// Setup (defaults) and Enter, unchecked, then Exit: a way into Step Complete.
    Initialize,
    /// Set Real of the first `n` (0..=2) references.
    SetReals {
        vr: [u32; 2],
        values: [f64; 2],
        n: usize,
    },
    SetInteger {
        vr: u32,
        value: i64,
        wide: bool,
    },
    SetBoolean {
        vr: u32,
        value: i32,
    },
    GetInteger {
        vr: u32,
        wide: bool,
    },
    GetBoolean {
        vr: u32,
    },
    /// A step from the instance's time plus `offset`, of `h`.
    DoStep {
        offset: f64,
        h: f64,
        no_set_prior: bool,
        null_outputs: bool,
    },
    /// Get Real of every Real variable at once.
    GetAllReals,
    /// Get Float64 of the arrays `picks` (indices into [`Abi::ARRAYS`] and, past its end, into
    /// the Real references) with nValues off by `miscount` (0: right); nothing without arrays.
    GetArrays {
        picks: Vec<usize>,
        miscount: isize,
    },
    /// GetFMUstate into a new state, kept.
    GetState,
    /// SetFMUstate of the last kept state (NULL when none).
    SetState,
    /// The last kept state serialized, with one byte changed (`flip`) and cut to a length
    /// (`cut`), deserialized into a new state, kept.
    Reserialize {
        flip: Option<usize>,
        cut: Option<usize>,
    },
    /// Restores a copy of the current state with 8 bytes of its payload replaced by `value`, and
    /// a valid checksum.
    Crafted {
        offset: usize,
        value: f64,
    },
    /// Saves the state, steps, restores it: it must come back byte for byte.
    RoundTrip,
    Terminate,
    Reset,
    /// SetDebugLogging with `n` categories from the `from`-th of logAll, logFmiCalls, bogus%s.
    DebugLogging {
        on: bool,
        n: usize,
        from: usize,
    },
    /// fmi2GetRealStatus(kind) (nothing in FMI 3).
    GetRealStatus {
        kind: u32,
    },
    /// One of the exported functions the FMU does not support.
    Unsupported(usize),
}

impl Call {
    /// Default experiment, EnterInitializationMode, ExitInitializationMode: into Step Complete.
    pub fn to_step_complete() -> [Call; 3] {
        let setup = Call::Setup {
            tolerance: None,
            start: 0.0,
            stop: None,
        };
        [setup, Call::Enter, Call::Exit]
    }
}

/// The value references of variables of `base` (Integer includes Enumeration).
pub(crate) fn references(base: BaseType) -> Vec<u32> {
    VARIABLES
        .iter()
        .filter(|v| {
            v.base == base || (base == BaseType::Integer && v.base == BaseType::Enumeration)
        })
        .map(|v| v.value_reference)
        .collect()
}

/// An instance made through an adapter, its logger's environment and the states it holds;
/// everything is freed on drop.
pub(crate) struct Harness<A: Abi> {
    pub abi: A,
    env: *mut Env,
    states: Vec<Handle>,
}

impl<A: Abi> Harness<A> {
    pub fn new(name: &CStr, logging_on: bool) -> Self {
        let env = Box::into_raw(Box::default());
        let abi = A::instantiate(env, name, logging_on);
        assert!(
            !abi.handle().is_null(),
            "{}: instantiation refused",
            A::STANDARD
        );
        Harness {
            abi,
            env,
            states: Vec::new(),
        }
    }

    /// The safe instance behind the handle (the invariants read the core directly).
    pub fn instance(&mut self) -> &mut Instance {
        // SAFETY: a live handle of this FMU; no call into the FMU while the borrow lives.
        unsafe { instance_of(self.abi.handle()) }.expect("a live instance")
    }

    /// What was logged since the last call of this.
    pub fn take_log(&mut self) -> Vec<(u32, String, String)> {
        // SAFETY: the FMU is not running: nothing else touches the environment now.
        unsafe { std::mem::take(&mut (*self.env).log) }
    }

    /// The instance names the logger was handed.
    pub fn names(&self) -> Vec<Vec<u8>> {
        // SAFETY: as for take_log.
        unsafe { (*self.env).names.clone() }
    }

    /// The serialized state of the instance, through the ABI (each step must succeed).
    pub fn serialized(&mut self) -> Vec<u8> {
        let mut s: Handle = ptr::null_mut();
        assert_eq!(status(self.abi.get_state(&mut s)), Status::Ok);
        let bytes = self.serialize(s);
        assert_eq!(status(self.abi.free_state(&mut s)), Status::Ok);
        bytes.expect("a state of this FMU serializes")
    }

    /// The bytes of `state` (None when the size or serialization is refused).
    fn serialize(&mut self, state: Handle) -> Option<Vec<u8>> {
        let mut size = 0;
        if status(self.abi.state_size(state, &mut size)) != Status::Ok {
            return None;
        }
        let mut buffer = vec![0; size];
        (status(self.abi.serialize(state, &mut buffer)) == Status::Ok).then_some(buffer)
    }

    /// The calls a [`Call`] needs before the one it checks (Initialize's Setup and Enter).
    pub fn prepare(&mut self, call: &Call) {
        if let Call::Initialize = call {
            let _ = self.abi.setup_experiment(None, 0.0, None);
            let _ = self.abi.enter_initialization_mode();
        }
    }

    /// Makes `call` and checks what holds after every call: no Fatal (no panic), and no
    /// non-finite value behind an OK getter. The status (None: the standard has no such call),
    /// or what failed.
    pub fn run(&mut self, call: &Call) -> Result<Option<Status>, String> {
        let time = self.instance().time();
        let finite = |s: u32, values: &[f64]| {
            if status(s) == Status::Ok && !values.iter().all(|x| x.is_finite()) {
                Err(format!("{call:?}: OK with a non-finite value"))
            } else {
                Ok(Some(s))
            }
        };
        let raw = match *call {
            Call::Setup {
                tolerance,
                start,
                stop,
            } => self.abi.setup_experiment(tolerance, start, stop),
            Call::Enter => Some(self.abi.enter_initialization_mode()),
            Call::Exit | Call::Initialize => Some(self.abi.exit_initialization_mode()),
            Call::SetReals { vr, values, n } => Some(self.abi.set_reals(&vr[..n], &values[..n])),
            Call::SetInteger { vr, value, wide } => {
                Some(self.abi.set_integers(&[vr], &[value], wide))
            }
            Call::SetBoolean { vr, value } => Some(self.abi.set_booleans(&[vr], &[value])),
            Call::GetInteger { vr, wide } => Some(self.abi.get_integers(&[vr], &mut [0], wide)),
            Call::GetBoolean { vr } => Some(self.abi.get_booleans(&[vr], &mut [false])),
            Call::DoStep {
                offset,
                h,
                no_set_prior,
                null_outputs,
            } => Some(
                self.abi
                    .do_step(time + offset, h, no_set_prior, null_outputs),
            ),
            Call::GetAllReals => {
                let vr = references(BaseType::Real);
                let mut out = vec![0.0; vr.len()];
                finite(self.abi.get_reals(&vr, &mut out), &out)?
            }
            Call::GetArrays {
                ref picks,
                miscount,
            } => self.get_arrays(picks, miscount, finite)?,
            Call::GetState => {
                let mut s: Handle = ptr::null_mut();
                let result = self.abi.get_state(&mut s);
                self.keep(s);
                Some(result)
            }
            Call::SetState => {
                let s = self.states.last().copied().unwrap_or(ptr::null_mut());
                Some(self.abi.set_state(s))
            }
            Call::Reserialize { flip, cut } => self.reserialize(flip, cut),
            Call::Crafted { offset, value } => {
                let bytes = crafted(&self.serialized(), offset, value);
                let mut s: Handle = ptr::null_mut();
                let made = self.abi.deserialize(&bytes, &mut s);
                let result = if status(made) == Status::Ok {
                    self.abi.set_state(s)
                } else {
                    made
                };
                if !s.is_null() {
                    self.abi.free_state(&mut s);
                }
                Some(result)
            }
            Call::RoundTrip => {
                let before = self.serialized();
                let mut s: Handle = ptr::null_mut();
                let steps = [
                    self.abi.get_state(&mut s),
                    self.abi.do_step(time, 0.01, false, false),
                    self.abi.set_state(s),
                    self.abi.free_state(&mut s),
                ];
                let (get, set, free) = (status(steps[0]), status(steps[2]), status(steps[3]));
                if (get, set, free) != (Status::Ok, Status::Ok, Status::Ok) {
                    return Err(format!(
                        "round trip: get {get:?}, set {set:?}, free {free:?}"
                    ));
                }
                if self.serialized() != before {
                    return Err("round trip: the state did not come back byte for byte".into());
                }
                Some(steps[2])
            }
            Call::Terminate => Some(self.abi.terminate()),
            Call::Reset => Some(self.abi.reset()),
            Call::DebugLogging { on, n, from } => {
                let all = [
                    c"logAll".as_ptr(),
                    c"logFmiCalls".as_ptr(),
                    c"bogus%s".as_ptr(),
                ];
                let from = from.min(all.len());
                let n = n.min(all.len() - from);
                Some(self.abi.set_debug_logging(on, &all[from..from + n]))
            }
            Call::GetRealStatus { kind } => self.abi.get_real_status(kind),
            Call::Unsupported(k) => Some(self.abi.unsupported(k)),
        };
        let result = raw.map(status);
        if result == Some(Status::Fatal) {
            let log = self.take_log();
            return Err(format!("{call:?}: Fatal (a panic): {:?}", log.last()));
        }
        if matches!(call, Call::Unsupported(_)) && result != Some(Status::Error) {
            return Err(format!("{call:?}: {result:?}, not Error"));
        }
        Ok(result)
    }

    fn keep(&mut self, state: Handle) {
        if !state.is_null() && !self.states.contains(&state) {
            self.states.push(state);
        }
    }

    fn get_arrays(
        &mut self,
        picks: &[usize],
        miscount: isize,
        finite: impl Fn(u32, &[f64]) -> Result<Option<u32>, String>,
    ) -> Result<Option<u32>, String> {
        if A::ARRAYS.is_empty() {
            return Ok(None);
        }
        let reals = references(BaseType::Real);
        let pool: Vec<(u32, usize)> = (A::ARRAYS.iter().map(|&r| (r, A::ARRAY_LENGTH)))
            .chain(reals.iter().map(|&r| (r, 1)))
            .collect();
        let chosen: Vec<(u32, usize)> = picks.iter().map(|&k| pool[k % pool.len()]).collect();
        let vr: Vec<u32> = chosen.iter().map(|&(r, _)| r).collect();
        let elements: usize = chosen.iter().map(|&(_, n)| n).sum();
        let mut out = vec![0.0; elements.saturating_add_signed(miscount)];
        finite(self.abi.get_reals(&vr, &mut out), &out)
    }

    fn reserialize(&mut self, flip: Option<usize>, cut: Option<usize>) -> Option<u32> {
        let &last = self.states.last()?;
        let mut bytes = self.serialize(last).unwrap_or_default();
        if let (Some(i), false) = (flip, bytes.is_empty()) {
            let i = i % bytes.len();
            bytes[i] = bytes[i].wrapping_add(1);
        }
        if let Some(n) = cut {
            bytes.truncate(n % (bytes.len() + 1));
        }
        let mut s: Handle = ptr::null_mut();
        let result = self.abi.deserialize(&bytes, &mut s);
        self.keep(s);
        Some(result)
    }
}

impl<A: Abi> Drop for Harness<A> {
    fn drop(&mut self) {
        for mut s in std::mem::take(&mut self.states) {
            let freed = self.abi.free_state(&mut s);
            // No assertion while unwinding from a failed one.
            if !std::thread::panicking() {
                assert_eq!(status(freed), Status::Ok, "FreeFMUState of a kept state");
            }
        }
        self.abi.free_instance();
        // SAFETY: made by Box::into_raw in new; the instance that logged into it is freed.
        drop(unsafe { Box::from_raw(self.env) });
    }
}

/// The bytes with the 8 bytes at `offset` of the payload set to `value`, and a valid CRC.
pub(crate) fn crafted(bytes: &[u8], offset: usize, value: f64) -> Vec<u8> {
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
