//! The FMI 3.0 adapter of the conformance harness (`crate::fmi::conformance`), and its tests:
//! the property tests (random call sequences) through the fmi3 ABI, the pV-loop arrays
//! included.

use super::abi::*;
use super::types::*;
use crate::fmi::conformance::suite::conformance_tests;
use crate::fmi::conformance::{Abi, Env, Handle};
use crate::model::cycle::pv_loop::PV_LOOP_POINTS;
use crate::variables::ARRAYS;
use std::ffi::{c_char, CStr, CString};
use std::ptr;

/// The logger: records into the harness's [`Env`].
extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: fmi3Status,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: the environment is the harness's Env; the FMU passes NUL-terminated strings.
    unsafe { Env::record(env, None, status, category, message) }
}

/// An FMI 3 value reference of a core one of the type whose references start at `offset`.
fn moved(vr: &[u32], offset: u32) -> Vec<u32> {
    vr.iter().map(|&r| r.saturating_add(offset)).collect()
}

/// An fmi3 instance made through `fmi3InstantiateCoSimulation`, and the experiment that the next
/// `fmi3EnterInitializationMode` passes (FMI 3 has no SetupExperiment).
pub(super) struct Fmi3 {
    instance: fmi3Instance,
    experiment: (Option<f64>, f64, Option<f64>),
}

impl Abi for Fmi3 {
    const STANDARD: &'static str = "FMI 3.0";
    const ARRAYS: &'static [u32] = &[
        ARRAYS[0].value_reference,
        ARRAYS[1].value_reference,
        ARRAYS[2].value_reference,
        ARRAYS[3].value_reference,
    ];
    const ARRAY_LENGTH: usize = PV_LOOP_POINTS;
    const UNSUPPORTED: usize = 24;

    fn instantiate(env: *mut Env, name: &CStr, logging_on: bool) -> Self {
        let token = CString::new(crate::variables::GUID).unwrap();
        // SAFETY: valid strings and callback for the call.
        let instance = unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                logging_on,
                false,
                false,
                ptr::null(),
                0,
                env.cast(),
                Some(record),
                None,
            )
        };
        Fmi3 {
            instance,
            experiment: (None, 0.0, None),
        }
    }
    fn handle(&self) -> Handle {
        self.instance
    }
    fn free_instance(&mut self) {
        // SAFETY: a handle of fmi3InstantiateCoSimulation, freed once here.
        unsafe { fmi3FreeInstance(self.instance) }
    }
    fn setup_experiment(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> Option<u32> {
        self.experiment = (tol, start, stop);
        None
    }
    fn enter_initialization_mode(&mut self) -> u32 {
        let (tol, start, stop) = self.experiment;
        let (t, s) = (tol.unwrap_or(0.0), stop.unwrap_or(0.0));
        // SAFETY (every call of this adapter): a live instance; every pointer is valid for the
        // length passed with it.
        unsafe {
            fmi3EnterInitializationMode(self.instance, tol.is_some(), t, start, stop.is_some(), s)
        }
    }
    fn exit_initialization_mode(&mut self) -> u32 {
        unsafe { fmi3ExitInitializationMode(self.instance) }
    }
    fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool, null_outputs: bool) -> u32 {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        let flags: [*mut bool; 3] = match null_outputs {
            true => [ptr::null_mut(); 3],
            false => [&mut event, &mut terminate, &mut early],
        };
        let last: *mut f64 = if null_outputs {
            ptr::null_mut()
        } else {
            &mut last
        };
        let c = self.instance;
        unsafe { fmi3DoStep(c, t, h, no_set_prior, flags[0], flags[1], flags[2], last) }
    }
    fn terminate(&mut self) -> u32 {
        unsafe { fmi3Terminate(self.instance) }
    }
    fn reset(&mut self) -> u32 {
        unsafe { fmi3Reset(self.instance) }
    }
    fn get_reals(&mut self, vr: &[u32], out: &mut [f64]) -> u32 {
        let (c, n) = (self.instance, out.len());
        unsafe { fmi3GetFloat64(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), n) }
    }
    fn set_reals(&mut self, vr: &[u32], values: &[f64]) -> u32 {
        let c = self.instance;
        unsafe { fmi3SetFloat64(c, vr.as_ptr(), vr.len(), values.as_ptr(), values.len()) }
    }
    fn get_integers(&mut self, vr: &[u32], out: &mut [i64], wide: bool) -> u32 {
        let (c, vr, n) = (self.instance, moved(vr, INTEGER_OFFSET), out.len());
        if wide {
            return unsafe { fmi3GetInt64(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), n) };
        }
        let mut narrow = vec![0; n];
        let status = unsafe { fmi3GetInt32(c, vr.as_ptr(), vr.len(), narrow.as_mut_ptr(), n) };
        for (o, v) in out.iter_mut().zip(narrow) {
            *o = v.into();
        }
        status
    }
    fn set_integers(&mut self, vr: &[u32], values: &[i64], wide: bool) -> u32 {
        let (c, vr, n) = (self.instance, moved(vr, INTEGER_OFFSET), values.len());
        if wide {
            return unsafe { fmi3SetInt64(c, vr.as_ptr(), vr.len(), values.as_ptr(), n) };
        }
        let low: Vec<i32> = values.iter().map(|&x| x as i32).collect();
        unsafe { fmi3SetInt32(c, vr.as_ptr(), vr.len(), low.as_ptr(), n) }
    }
    fn get_booleans(&mut self, vr: &[u32], out: &mut [bool]) -> u32 {
        let (c, vr, n) = (self.instance, moved(vr, BOOLEAN_OFFSET), out.len());
        unsafe { fmi3GetBoolean(c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), n) }
    }
    fn set_booleans(&mut self, vr: &[u32], values: &[i32]) -> u32 {
        let (c, vr) = (self.instance, moved(vr, BOOLEAN_OFFSET));
        let values: Vec<bool> = values.iter().map(|&x| x != 0).collect();
        unsafe { fmi3SetBoolean(c, vr.as_ptr(), vr.len(), values.as_ptr(), values.len()) }
    }
    fn get_state(&mut self, state: &mut Handle) -> u32 {
        unsafe { fmi3GetFMUState(self.instance, state) }
    }
    fn set_state(&mut self, state: Handle) -> u32 {
        unsafe { fmi3SetFMUState(self.instance, state) }
    }
    fn free_state(&mut self, state: &mut Handle) -> u32 {
        unsafe { fmi3FreeFMUState(self.instance, state) }
    }
    fn state_size(&mut self, state: Handle, size: &mut usize) -> u32 {
        unsafe { fmi3SerializedFMUStateSize(self.instance, state, size) }
    }
    fn serialize(&mut self, state: Handle, buffer: &mut [u8]) -> u32 {
        let (p, n) = (buffer.as_mut_ptr(), buffer.len());
        unsafe { fmi3SerializeFMUState(self.instance, state, p, n) }
    }
    fn deserialize(&mut self, bytes: &[u8], state: &mut Handle) -> u32 {
        unsafe { fmi3DeserializeFMUState(self.instance, bytes.as_ptr(), bytes.len(), state) }
    }
    fn set_debug_logging(&mut self, on: bool, categories: &[*const c_char]) -> u32 {
        let (n, list) = (categories.len(), categories.as_ptr());
        unsafe { fmi3SetDebugLogging(self.instance, on, n, list) }
    }
    fn get_real_status(&mut self, _kind: u32) -> Option<u32> {
        None
    }
    fn unsupported(&mut self, k: usize) -> u32 {
        let c = self.instance;
        let (vr, out) = (ptr::null(), ptr::null_mut());
        unsafe {
            match k % Self::UNSUPPORTED {
                0 => fmi3EnterEventMode(c),
                1 => fmi3EnterStepMode(c),
                2 => fmi3EnterConfigurationMode(c),
                3 => fmi3ExitConfigurationMode(c),
                4 => fmi3EvaluateDiscreteStates(c),
                5 => fmi3UpdateDiscreteStates(c, out, out, out, out, out, out.cast()),
                6 => fmi3GetBinary(c, vr, 0, out.cast(), out.cast(), 0),
                7 => fmi3GetClock(c, vr, 0, out),
                8 => fmi3GetNumberOfVariableDependencies(c, 0, out.cast()),
                9 => fmi3GetDirectionalDerivative(c, vr, 0, vr, 0, ptr::null(), 0, out.cast(), 0),
                10 => fmi3GetAdjointDerivative(c, vr, 0, vr, 0, ptr::null(), 0, out.cast(), 0),
                11 => fmi3GetIntervalDecimal(c, vr, 0, out.cast(), out.cast()),
                12 => fmi3SetShiftFraction(c, vr, 0, ptr::null(), ptr::null()),
                13 => fmi3ActivateModelPartition(c, 0, 0.0),
                14 => fmi3GetOutputDerivatives(c, vr, 0, ptr::null(), out.cast(), 0),
                15 => fmi3EnterContinuousTimeMode(c),
                16 => fmi3CompletedIntegratorStep(c, false, out, out),
                17 => fmi3SetTime(c, 0.0),
                18 => fmi3GetContinuousStateDerivatives(c, out.cast(), 0),
                19 => fmi3GetNominalsOfContinuousStates(c, out.cast(), 0),
                20 => fmi3GetNumberOfContinuousStates(c, out.cast()),
                21 => fmi3GetFloat32(c, vr, 0, out.cast(), 0),
                22 => fmi3SetUInt64(c, vr, 0, ptr::null(), 0),
                _ => fmi3GetString(c, vr, 0, out.cast(), 0),
            }
        }
    }
    fn well_formed_message(message: &str) -> bool {
        // Plain text, as the core writes it (FMI 2 escapes are the FMI 2 shell's); the calls
        // named as FMI 3 names them.
        !message.contains("%%") && !message.contains("##") && !message.contains("fmi2")
    }
}

conformance_tests!(Fmi3);
