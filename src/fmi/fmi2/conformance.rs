//! The FMI 2.0 adapter of the conformance harness (`crate::fmi::conformance`), and its tests:
//! the property tests (random call sequences) through the fmi2 ABI.

use super::abi::*;
use super::types::*;
use crate::fmi::conformance::suite::conformance_tests;
use crate::fmi::conformance::{Abi, Env, Handle};
use std::ffi::{c_char, CStr, CString};
use std::ptr;

/// The logger: records into the harness's [`Env`].
extern "C" fn record(
    env: fmi2ComponentEnvironment,
    name: fmi2String,
    status: fmi2Status,
    category: fmi2String,
    message: fmi2String,
) {
    // SAFETY: the environment is the harness's Env; the FMU passes NUL-terminated strings.
    unsafe { Env::record(env, Some(name), status, category, message) }
}

/// An fmi2 instance made through `fmi2Instantiate`.
pub(super) struct Fmi2(fmi2Component);

impl Abi for Fmi2 {
    const STANDARD: &'static str = "FMI 2.0";
    const ARRAYS: &'static [u32] = &[];
    const ARRAY_LENGTH: usize = 0;
    const UNSUPPORTED: usize = 14;

    fn instantiate(env: *mut Env, name: &CStr, logging_on: bool) -> Self {
        let callbacks = fmi2CallbackFunctions {
            logger: super::tests::as_logger(record),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: env.cast(),
        };
        let guid = CString::new(crate::variables::GUID).unwrap();
        // SAFETY: valid strings and callbacks for the call.
        Fmi2(unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &callbacks,
                0,
                i32::from(logging_on),
            )
        })
    }
    fn handle(&self) -> Handle {
        self.0
    }
    fn free_instance(&mut self) {
        // SAFETY: a handle of fmi2Instantiate, freed once here.
        unsafe { fmi2FreeInstance(self.0) }
    }
    fn setup_experiment(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Option<u32> {
        let (tol_on, stop_on) = (i32::from(tol.is_some()), i32::from(stop.is_some()));
        let (tol, stop) = (tol.unwrap_or(0.0), stop.unwrap_or(0.0));
        // SAFETY (every call of this adapter): a live instance; every pointer is valid for the
        // length passed with it.
        Some(unsafe { fmi2SetupExperiment(self.0, tol_on, tol, start, stop_on, stop) })
    }
    fn enter_initialization_mode(&mut self) -> u32 {
        unsafe { fmi2EnterInitializationMode(self.0) }
    }
    fn exit_initialization_mode(&mut self) -> u32 {
        unsafe { fmi2ExitInitializationMode(self.0) }
    }
    fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool, _null_outputs: bool) -> u32 {
        unsafe { fmi2DoStep(self.0, t, h, i32::from(no_set_prior)) }
    }
    fn terminate(&mut self) -> u32 {
        unsafe { fmi2Terminate(self.0) }
    }
    fn reset(&mut self) -> u32 {
        unsafe { fmi2Reset(self.0) }
    }
    fn get_reals(&mut self, vr: &[u32], out: &mut [f64]) -> u32 {
        assert_eq!(vr.len(), out.len(), "FMI 2 has no arrays");
        unsafe { fmi2GetReal(self.0, vr.as_ptr(), vr.len(), out.as_mut_ptr()) }
    }
    fn set_reals(&mut self, vr: &[u32], values: &[f64]) -> u32 {
        unsafe { fmi2SetReal(self.0, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }
    fn get_integers(&mut self, vr: &[u32], out: &mut [i64], _wide: bool) -> u32 {
        let mut values = vec![0; out.len()];
        let status = unsafe { fmi2GetInteger(self.0, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        for (o, v) in out.iter_mut().zip(values) {
            *o = v.into();
        }
        status
    }
    fn set_integers(&mut self, vr: &[u32], values: &[i64], _wide: bool) -> u32 {
        let low: Vec<i32> = values.iter().map(|&x| x as i32).collect();
        unsafe { fmi2SetInteger(self.0, vr.as_ptr(), vr.len(), low.as_ptr()) }
    }
    fn get_booleans(&mut self, vr: &[u32], out: &mut [bool]) -> u32 {
        let mut values = vec![0; out.len()];
        let status = unsafe { fmi2GetBoolean(self.0, vr.as_ptr(), vr.len(), values.as_mut_ptr()) };
        for (o, v) in out.iter_mut().zip(values) {
            *o = v != 0;
        }
        status
    }
    fn set_booleans(&mut self, vr: &[u32], values: &[i32]) -> u32 {
        unsafe { fmi2SetBoolean(self.0, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }
    fn get_state(&mut self, state: &mut Handle) -> u32 {
        unsafe { fmi2GetFMUstate(self.0, state) }
    }
    fn set_state(&mut self, state: Handle) -> u32 {
        unsafe { fmi2SetFMUstate(self.0, state) }
    }
    fn free_state(&mut self, state: &mut Handle) -> u32 {
        unsafe { fmi2FreeFMUstate(self.0, state) }
    }
    fn state_size(&mut self, state: Handle, size: &mut usize) -> u32 {
        unsafe { fmi2SerializedFMUstateSize(self.0, state, size) }
    }
    fn serialize(&mut self, state: Handle, buffer: &mut [u8]) -> u32 {
        let (p, n) = (buffer.as_mut_ptr().cast(), buffer.len());
        unsafe { fmi2SerializeFMUstate(self.0, state, p, n) }
    }
    fn deserialize(&mut self, bytes: &[u8], state: &mut Handle) -> u32 {
        unsafe { fmi2DeSerializeFMUstate(self.0, bytes.as_ptr().cast(), bytes.len(), state) }
    }
    fn set_debug_logging(&mut self, on: bool, categories: &[*const c_char]) -> u32 {
        let (n, list) = (categories.len(), categories.as_ptr());
        unsafe { fmi2SetDebugLogging(self.0, i32::from(on), n, list) }
    }
    fn get_real_status(&mut self, kind: u32) -> Option<u32> {
        let mut value = 0.0;
        Some(unsafe { fmi2GetRealStatus(self.0, kind, &mut value) })
    }
    fn unsupported(&mut self, k: usize) -> u32 {
        let c = self.0;
        let out = ptr::null_mut::<f64>();
        unsafe {
            match k % Self::UNSUPPORTED {
                0 => fmi2GetDirectionalDerivative(
                    c,
                    ptr::null(),
                    0,
                    ptr::null(),
                    0,
                    ptr::null(),
                    out,
                ),
                1 => fmi2SetRealInputDerivatives(c, ptr::null(), 0, ptr::null(), ptr::null()),
                2 => fmi2GetRealOutputDerivatives(c, ptr::null(), 0, ptr::null(), out),
                3 => fmi2CancelStep(c),
                4 => fmi2EnterEventMode(c),
                5 => fmi2NewDiscreteStates(c, ptr::null_mut()),
                6 => fmi2EnterContinuousTimeMode(c),
                7 => fmi2CompletedIntegratorStep(c, 0, ptr::null_mut(), ptr::null_mut()),
                8 => fmi2SetTime(c, 0.0),
                9 => fmi2SetContinuousStates(c, ptr::null(), 0),
                10 => fmi2GetDerivatives(c, out, 0),
                11 => fmi2GetEventIndicators(c, out, 0),
                12 => fmi2GetContinuousStates(c, out, 0),
                _ => fmi2GetNominalsOfContinuousStates(c, out, 0),
            }
        }
    }
    fn well_formed_message(message: &str) -> bool {
        !message.replace("%%", "").contains('%') && !message.contains("fmi3")
    }
}

conformance_tests!(Fmi2);

/// The instance name reaches the logger byte for byte, also when it is not UTF-8 (it was
/// re-encoded lossily, as U+FFFD).
#[test]
fn the_instance_name_is_passed_back_byte_for_byte() {
    use crate::fmi::conformance::{status, Harness};
    use crate::fmi::core::logger::Status;
    let name = c"st\xe9rling \xff\xfe #1 100%";
    let mut harness = Harness::<Fmi2>::new(name, false);
    let bogus = c"logNoSuchCategory";
    let refused = harness.abi.set_debug_logging(true, &[bogus.as_ptr()]);
    assert_eq!(status(refused), Status::Error);
    let names = harness.names();
    assert!(!names.is_empty());
    assert!(names.iter().all(|n| n == name.to_bytes()), "{names:?}");
}
