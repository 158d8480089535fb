//! One FMU instance and its FMI 2.0 co-simulation state machine, in safe Rust: the C ABI
//! ([`super::abi`]) only turns pointers into slices and strings and calls these methods.
//!
//! State machine (FMI 2.0.5 §4.2.4) and the choices made where the standard leaves room:
//!
//! - Phases: Instantiated → (fmi2SetupExperiment) fmi2EnterInitializationMode → Initialization
//!   Mode → fmi2ExitInitializationMode → Step Complete → fmi2Terminate → Terminated;
//!   fmi2Reset from any phase but Fatal → Instantiated with every start value.
//!   `fmi2DoStep` never returns Discard or Pending, so stepFailed and stepInProgress never occur.
//! - A *refused* call (a call in a phase where it is not allowed, a NULL pointer, an unknown value
//!   reference, a non-finite or out-of-range value, a step that does not continue the last one,
//!   invalid parameters at fmi2ExitInitializationMode) returns fmi2Error (fmi2Discard for a value
//!   outside the variable's min/max or enumeration), logs why, and leaves the instance exactly as
//!   it was: the importer can correct the call and go on. In particular invalid parameters keep
//!   the instance in Initialization Mode.
//! - The outputs are checked after initialization and after every step: a model outside its
//!   domain (non-finite outputs) refuses fmi2ExitInitializationMode (staying in Initialization
//!   Mode) or fails the step; an OK status never comes with a NaN or infinite output.
//! - Only a failure inside the model's step moves the instance to the Error phase, where
//!   fmi2Reset, fmi2SetFMUstate, the other state functions, fmi2SetDebugLogging, fmi2FreeInstance
//!   and (for debugging) the getters are allowed. A panic moves it to Fatal: only
//!   fmi2FreeInstance remains.
//! - Getters are allowed in Initialization Mode, Step Complete, Terminated and Error (not in
//!   Instantiated, as in the standard's table). In Initialization Mode outputs come from a
//!   provisional simulation built from the values set so far (and reused at
//!   fmi2ExitInitializationMode when nothing changed since).
//! - Parameters (all `fixed`) are settable in Instantiated and Initialization Mode; inputs in
//!   Instantiated (the compatible choice), Initialization Mode and Step Complete. An input takes
//!   effect at the next fmi2DoStep, which validates the whole operating point then (so inputs that
//!   depend on each other, such as T_cold < T_hot, may be set one at a time); getting an input
//!   returns the value set.
//! - A batched set is all or nothing: the first refused element refuses the whole call.
//! - fmi2DoStep(t, h): t must equal the instance time within 1e-9·max(1, |time|); h must be finite
//!   and > 0; with a defined stopTime, t + h must not pass it (same tolerance). The model steps to
//!   exactly t + h (not an accumulated sum), with the inputs in force at t.
//! - fmi2GetRealStatus(fmi2LastSuccessfulTime) and fmi2GetBooleanStatus(fmi2Terminated) (true
//!   once terminated) answer; every other kind returns fmi2Discard.

use super::logger::{Category, Logger, Sink, Status};
use super::state::{self, Experiment, ModelState};
use super::types::{fmi2CoSimulation, fmi2ModelExchange, fmi2Type};
use crate::model::outputs::Outputs;
use crate::model::simulation::{ModelError, Simulation};
use crate::variables::{self, BaseType, Causality, SetError, VariableInfo};
use serde::{Deserialize, Serialize};

/// Where an instance is in the FMI 2.0 co-simulation state machine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
    Fatal,
}

impl Phase {
    fn describe(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "Initialization Mode",
            Phase::StepComplete => "Step Complete",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
            Phase::Fatal => "Fatal",
        }
    }
}

use Phase::*;

/// Every phase but Fatal.
const NOT_FATAL: &[Phase] = &[
    Instantiated,
    InitializationMode,
    StepComplete,
    Terminated,
    Error,
];
const GET: &[Phase] = &[InitializationMode, StepComplete, Terminated, Error];
const SET: &[Phase] = &[Instantiated, InitializationMode, StepComplete];
const STATUS: &[Phase] = &[StepComplete, Terminated];

/// Relative tolerance of time comparisons (communication points, stop time).
const TIME_TOLERANCE: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * b.abs().max(1.0)
}

/// The outputs of a simulation that are not finite ("name = value", at most five), if any: a
/// model outside its domain (parameters that pass validation but overflow, say) must not hand
/// NaN or infinity to the importer with an OK status.
fn non_finite_outputs(sim: &Simulation) -> Option<String> {
    // The fast path of every step; the slow one below only names what is not finite.
    if sim.outputs().all_finite() {
        return None;
    }
    let bad: Vec<String> = variables::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output && v.base == BaseType::Real)
        .filter_map(|v| {
            let x = variables::get_real(
                v.value_reference,
                sim.parameters(),
                sim.inputs(),
                sim.outputs(),
                sim.time(),
            )?;
            (!x.is_finite()).then(|| format!("{} = {x}", v.name))
        })
        .collect();
    if bad.is_empty() {
        None
    } else {
        let more = if bad.len() > 5 {
            format!(" and {} more", bad.len() - 5)
        } else {
            String::new()
        };
        Some(format!("{}{more}", bad[..bad.len().min(5)].join(", ")))
    }
}

/// The arguments of `fmi2Instantiate`, as safe values.
#[derive(Clone, Copy, Debug)]
pub struct Instantiation<'a> {
    /// None when the pointer was NULL.
    pub instance_name: Option<&'a str>,
    pub fmu_type: fmi2Type,
    pub guid: Option<&'a str>,
    pub resource_location: Option<&'a str>,
    pub logging_on: bool,
}

/// An instance of the FMU.
pub struct Instance {
    name: String,
    resource_location: Option<std::path::PathBuf>,
    logger: Logger,
    model: ModelState,
    /// Built on demand in Initialization Mode to answer output getters; dropped on any set.
    provisional: Option<Simulation>,
}

/// What a refused call returns after logging.
type Refused = Status;

impl Instance {
    /// `fmi2Instantiate`: None (after logging why) for a missing name, a Model Exchange request
    /// or a GUID of another build. Any resource location is accepted: the FMU reads no resources
    /// (the presets in `resources/` are for the user; they are compiled in).
    pub fn instantiate(args: Instantiation<'_>, sink: Sink) -> Option<Instance> {
        const F: &str = "fmi2Instantiate";
        let mut logger = Logger::new(sink, args.logging_on);
        if logger.enabled(Category::FmiCalls) {
            logger.log(
                Status::Ok,
                &format!(
                    "{F}(instanceName = {:?}, fmuType = {}, fmuGUID = {:?}, fmuResourceLocation = {:?}, loggingOn = {})",
                    args.instance_name, args.fmu_type, args.guid, args.resource_location, args.logging_on
                ),
            );
        }
        let name = match args.instance_name {
            Some(n) if !n.is_empty() => n,
            _ => {
                logger.log(
                    Status::Error,
                    &format!("{F}: instanceName is NULL or empty"),
                );
                return None;
            }
        };
        if args.fmu_type != fmi2CoSimulation {
            let kind = if args.fmu_type == fmi2ModelExchange {
                "fmi2ModelExchange".to_string()
            } else {
                format!("the unknown fmuType {}", args.fmu_type)
            };
            logger.log(
                Status::Error,
                &format!("{F}: {kind} requested, but this FMU supports Co-Simulation only"),
            );
            return None;
        }
        if args.guid != Some(variables::GUID) {
            logger.log(
                Status::Error,
                &format!(
                    "{F}: fmuGUID {:?} is not this binary's {}: the modelDescription.xml and the shared library come from different builds",
                    args.guid,
                    variables::GUID
                ),
            );
            return None;
        }
        Some(Instance {
            name: name.to_string(),
            resource_location: super::resource_uri::for_instance(
                args.resource_location,
                &mut logger,
            ),
            logger,
            model: ModelState::start(),
            provisional: None,
        })
    }

    /// The instance name given at instantiation.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The resources directory given at instantiation (None if absent or unusable).
    pub fn resource_location(&self) -> Option<&std::path::Path> {
        self.resource_location.as_deref()
    }

    /// Logs `fmi2FreeInstance` (the ABI then drops the instance).
    pub fn freed(&mut self) {
        self.trace(|| "fmi2FreeInstance()".to_string());
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.model.phase
    }

    /// Logs a message of `status` and returns the status.
    fn refuse(&mut self, status: Status, message: String) -> Refused {
        self.logger.log(status, &message);
        status
    }

    /// Logs a call under logFmiCalls (formatting only when that category is on).
    fn trace(&mut self, message: impl FnOnce() -> String) {
        if self.logger.enabled(Category::FmiCalls) {
            let m = message();
            self.logger.log(Status::Ok, &m);
        }
    }

    /// Ok when `function` may be called in the current phase; otherwise logs and refuses.
    fn allowed(&mut self, function: &str, phases: &[Phase]) -> Result<(), Refused> {
        let phase = self.model.phase;
        if phases.contains(&phase) {
            return Ok(());
        }
        let message = if phase == Fatal {
            format!("{function}: illegal call: the instance is in the Fatal state after an internal error; only fmi2FreeInstance is allowed")
        } else {
            let allowed: Vec<_> = phases.iter().map(|p| p.describe()).collect();
            format!(
                "{function}: illegal call sequence: not allowed in {} (allowed in: {})",
                phase.describe(),
                allowed.join(", ")
            )
        };
        Err(self.refuse(Status::Error, message))
    }

    /// A NULL pointer argument (the ABI found it).
    pub fn null_argument(&mut self, function: &str, argument: &str) -> Status {
        self.refuse(Status::Error, format!("{function}: {argument} is NULL"))
    }

    /// A function the FMU exports but does not support.
    pub fn unsupported(&mut self, function: &str, why: &str) -> Status {
        self.refuse(Status::Error, format!("{function}: not supported: {why}"))
    }

    /// A pointer that is not what it should be (the ABI found it).
    pub fn invalid_argument(&mut self, function: &str, what: &str) -> Status {
        self.refuse(Status::Error, format!("{function}: {what}"))
    }

    /// After a panic in `function`: the instance becomes unusable.
    pub fn panicked(&mut self, function: &str, message: &str) {
        self.model.phase = Fatal;
        self.provisional = None;
        self.logger.log(
            Status::Fatal,
            &format!("{function}: internal error (panic: {message}); the instance is unusable, free it with fmi2FreeInstance"),
        );
    }

    // --- logging, experiment, initialization, termination, reset -------------------------

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        const F: &str = "fmi2SetDebugLogging";
        if let Err(s) = self.allowed(F, NOT_FATAL) {
            return s;
        }
        self.trace(|| format!("{F}(loggingOn = {on}, categories = {categories:?})"));
        match self.logger.set_debug_logging(on, categories) {
            Ok(()) => Status::Ok,
            Err(unknown) => self.refuse(
                Status::Error,
                format!(
                    "{F}: unknown log category '{unknown}' (declared: {}); nothing changed",
                    super::logger::DECLARED_CATEGORIES.join(", ")
                ),
            ),
        }
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        const F: &str = "fmi2SetupExperiment";
        if let Err(s) = self.allowed(F, &[Instantiated]) {
            return s;
        }
        self.trace(|| format!("{F}(tolerance = {tolerance:?}, startTime = {start_time}, stopTime = {stop_time:?})"));
        if !start_time.is_finite() {
            return self.refuse(
                Status::Error,
                format!("{F}: startTime = {start_time} is not finite"),
            );
        }
        if let Some(stop) = stop_time {
            if !stop.is_finite() || stop < start_time {
                return self.refuse(
                    Status::Error,
                    format!("{F}: stopTime = {stop} refused: it must be finite and >= startTime = {start_time}"),
                );
            }
        }
        self.model.experiment = Experiment {
            set_up: true,
            tolerance,
            start_time,
            stop_time,
        };
        self.provisional = None;
        Status::Ok
    }

    /// `fmi2EnterInitializationMode`. Without a prior fmi2SetupExperiment the default experiment
    /// (start 0, no stop time) is used and a warning says so.
    pub fn enter_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2EnterInitializationMode";
        if let Err(s) = self.allowed(F, &[Instantiated]) {
            return s;
        }
        self.trace(|| format!("{F}()"));
        self.model.phase = InitializationMode;
        if self.model.experiment.set_up {
            Status::Ok
        } else {
            self.refuse(
                Status::Warning,
                format!("{F}: fmi2SetupExperiment was not called: startTime = 0, no stopTime"),
            )
        }
    }

    /// `fmi2ExitInitializationMode`: builds the simulation, which validates every parameter and
    /// the operating point; if one is invalid the call is refused and the instance stays in
    /// Initialization Mode.
    pub fn exit_initialization_mode(&mut self) -> Status {
        const F: &str = "fmi2ExitInitializationMode";
        if let Err(s) = self.allowed(F, &[InitializationMode]) {
            return s;
        }
        self.trace(|| format!("{F}()"));
        let simulation = match self.provisional.take() {
            Some(s) => s,
            None => match Simulation::new(
                self.model.parameters,
                self.model.inputs,
                self.model.experiment.start_time,
            ) {
                Ok(s) => s,
                Err(e) => {
                    return self.refuse(
                        Status::Error,
                        format!("{F}: {e}; the instance stays in Initialization Mode: set a valid value and call {F} again"),
                    )
                }
            },
        };
        if let Some(bad) = non_finite_outputs(&simulation) {
            return self.refuse(
                Status::Error,
                format!("{F}: the model is outside its domain with these parameters and inputs: {bad}; the instance stays in Initialization Mode"),
            );
        }
        self.model.simulation = Some(simulation);
        self.model.phase = StepComplete;
        self.log_model_warnings(F)
    }

    /// Logs the model's new validity-envelope warnings; Warning if there were any.
    fn log_model_warnings(&mut self, function: &str) -> Status {
        let warnings = match self.model.simulation.as_mut() {
            Some(s) => s.take_warnings(),
            None => Vec::new(),
        };
        for w in &warnings {
            self.logger
                .log(Status::Warning, &format!("{function}: {w}"));
        }
        if warnings.is_empty() {
            Status::Ok
        } else {
            Status::Warning
        }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        const F: &str = "fmi2Terminate";
        if let Err(s) = self.allowed(F, &[StepComplete]) {
            return s;
        }
        self.trace(|| format!("{F}()"));
        self.model.phase = Terminated;
        Status::Ok
    }

    /// `fmi2Reset`: every start value, time, phase and flag as after fmi2Instantiate (the logging
    /// settings are kept).
    pub fn reset(&mut self) -> Status {
        const F: &str = "fmi2Reset";
        if let Err(s) = self.allowed(F, NOT_FATAL) {
            return s;
        }
        self.trace(|| format!("{F}()"));
        self.model = ModelState::start();
        self.provisional = None;
        Status::Ok
    }

    // --- getters ---------------------------------------------------------------------------

    /// The current time: the simulation's once initialized, the start time before.
    fn time(&self) -> f64 {
        match &self.model.simulation {
            Some(s) => s.time(),
            None => self.model.experiment.start_time,
        }
    }

    /// Makes outputs available before initialization (a provisional simulation).
    fn ensure_outputs(&mut self, function: &str) -> Result<(), Refused> {
        if self.model.simulation.is_some() || self.provisional.is_some() {
            return Ok(());
        }
        match Simulation::new(
            self.model.parameters,
            self.model.inputs,
            self.model.experiment.start_time,
        ) {
            Ok(s) => match non_finite_outputs(&s) {
                None => {
                    self.provisional = Some(s);
                    Ok(())
                }
                Some(bad) => Err(self.refuse(
                    Status::Error,
                    format!("{function}: the model is outside its domain with the values set so far: {bad}"),
                )),
            },
            Err(e) => Err(self.refuse(
                Status::Error,
                format!(
                    "{function}: the outputs cannot be computed from the values set so far: {e}"
                ),
            )),
        }
    }

    fn unknown(&mut self, function: &str, base: &str, vr: u32) -> Refused {
        self.refuse(
            Status::Error,
            format!("{function}: unknown {base} value reference {vr}"),
        )
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vr: &[u32], value: &mut [f64]) -> Status {
        const F: &str = "fmi2GetReal";
        if let Err(s) = self.allowed(F, GET) {
            return s;
        }
        let wants_outputs = vr.iter().any(|&r| {
            variables::lookup(BaseType::Real, r).is_some_and(|v| v.causality == Causality::Output)
        });
        if wants_outputs {
            if let Err(s) = self.ensure_outputs(F) {
                return s;
            }
        }
        let time = self.time();
        let none = Outputs::default();
        let outputs = match (&self.model.simulation, &self.provisional) {
            (Some(s), _) | (None, Some(s)) => s.outputs(),
            (None, None) => &none,
        };
        let mut unknown = None;
        for (k, &r) in vr.iter().enumerate() {
            match variables::get_real(r, &self.model.parameters, &self.model.inputs, outputs, time)
            {
                Some(x) => value[k] = x,
                None => {
                    unknown = Some(r);
                    break;
                }
            }
        }
        if let Some(r) = unknown {
            return self.unknown(F, "Real", r);
        }
        self.trace(|| format!("{F}(vr = {vr:?}) -> {value:?}"));
        Status::Ok
    }

    /// `fmi2GetInteger` (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vr: &[u32], value: &mut [i32]) -> Status {
        const F: &str = "fmi2GetInteger";
        if let Err(s) = self.allowed(F, GET) {
            return s;
        }
        for (k, &r) in vr.iter().enumerate() {
            match variables::get_integer(r, &self.model.parameters) {
                Some(x) => value[k] = x,
                None => return self.unknown(F, "Integer", r),
            }
        }
        self.trace(|| format!("{F}(vr = {vr:?}) -> {value:?}"));
        Status::Ok
    }

    /// `fmi2GetBoolean`: writes exactly 0 or 1.
    pub fn get_boolean(&mut self, vr: &[u32], value: &mut [i32]) -> Status {
        const F: &str = "fmi2GetBoolean";
        if let Err(s) = self.allowed(F, GET) {
            return s;
        }
        for (k, &r) in vr.iter().enumerate() {
            match variables::get_boolean(r, &self.model.parameters) {
                Some(x) => value[k] = i32::from(x),
                None => return self.unknown(F, "Boolean", r),
            }
        }
        self.trace(|| format!("{F}(vr = {vr:?}) -> {value:?}"));
        Status::Ok
    }

    /// `fmi2GetString` and `fmi2SetString`: the FMU has no String variables.
    pub fn string_access(&mut self, function: &str, vr: &[u32]) -> Status {
        let phases = if function == "fmi2GetString" {
            GET
        } else {
            SET
        };
        if let Err(s) = self.allowed(function, phases) {
            return s;
        }
        self.trace(|| format!("{function}(vr = {vr:?})"));
        match vr.first() {
            None => Status::Ok,
            Some(&r) => self.refuse(
                Status::Error,
                format!("{function}: unknown String value reference {r}: the FMU has no String variables"),
            ),
        }
    }

    // --- setters ---------------------------------------------------------------------------

    /// Whether `v` may be set now; a refusal names the variable and the rule.
    fn settable(&mut self, function: &str, v: &VariableInfo) -> Result<(), Refused> {
        let why = match v.causality {
            Causality::Output => Some("an output".to_string()),
            Causality::Independent => Some("the independent variable".to_string()),
            Causality::Parameter if self.model.phase == StepComplete => Some(format!(
                "a {} parameter: it can only be set before fmi2ExitInitializationMode",
                format!("{:?}", v.variability).to_lowercase()
            )),
            Causality::Parameter | Causality::Input => None,
        };
        match why {
            None => Ok(()),
            Some(why) => Err(self.refuse(
                Status::Error,
                format!(
                    "{function}: '{}' (vr {}) is {why}; nothing was set",
                    v.name, v.value_reference
                ),
            )),
        }
    }

    /// A value outside the variable's declared min/max is refused with Discard.
    fn in_range(&mut self, function: &str, v: &VariableInfo, x: f64) -> Result<(), Refused> {
        let problem = match (v.min, v.max) {
            (Some(min), _) if x < min => Some(format!("below its minimum {min}")),
            (_, Some(max)) if x > max => Some(format!("above its maximum {max}")),
            _ => None,
        };
        match problem {
            None => Ok(()),
            Some(p) => Err(self.refuse(
                Status::Discard,
                format!(
                    "{function}: '{}' (vr {}) = {x} refused: {p}; nothing was set",
                    v.name, v.value_reference
                ),
            )),
        }
    }

    /// Commits a fully checked batch of values.
    fn commit(
        &mut self,
        parameters: crate::model::params::Parameters,
        inputs: crate::model::params::Inputs,
    ) {
        if parameters != self.model.parameters || inputs != self.model.inputs {
            self.provisional = None;
        }
        self.model.parameters = parameters;
        self.model.inputs = inputs;
    }

    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vr: &[u32], value: &[f64]) -> Status {
        const F: &str = "fmi2SetReal";
        if let Err(s) = self.allowed(F, SET) {
            return s;
        }
        self.trace(|| format!("{F}(vr = {vr:?}, value = {value:?})"));
        let (mut p, mut i) = (self.model.parameters, self.model.inputs);
        for (&r, &x) in vr.iter().zip(value) {
            let Some(v) = variables::lookup(BaseType::Real, r) else {
                return self.unknown(F, "Real", r);
            };
            if let Err(s) = self.settable(F, v) {
                return s;
            }
            if !x.is_finite() {
                return self.refuse(
                    Status::Error,
                    format!(
                        "{F}: '{}' (vr {r}) = {x} refused: not a finite number; nothing was set",
                        v.name
                    ),
                );
            }
            if let Err(s) = self.in_range(F, v, x) {
                return s;
            }
            if variables::set_real(r, &mut p, &mut i, x).is_none() {
                return self.unknown(F, "Real", r);
            }
        }
        self.commit(p, i);
        Status::Ok
    }

    /// `fmi2SetInteger` (Integer and Enumeration variables).
    pub fn set_integer(&mut self, vr: &[u32], value: &[i32]) -> Status {
        const F: &str = "fmi2SetInteger";
        if let Err(s) = self.allowed(F, SET) {
            return s;
        }
        self.trace(|| format!("{F}(vr = {vr:?}, value = {value:?})"));
        let (mut p, i) = (self.model.parameters, self.model.inputs);
        for (&r, &x) in vr.iter().zip(value) {
            let Some(v) = variables::lookup(BaseType::Integer, r) else {
                return self.unknown(F, "Integer", r);
            };
            if let Err(s) = self.settable(F, v) {
                return s;
            }
            if let Err(s) = self.in_range(F, v, f64::from(x)) {
                return s;
            }
            match variables::set_integer(r, &mut p, x) {
                Ok(()) => {}
                Err(SetError::NoSuchItem { type_name, allowed }) => {
                    let allowed: Vec<String> = allowed.iter().map(i32::to_string).collect();
                    return self.refuse(
                        Status::Discard,
                        format!(
                            "{F}: '{}' (vr {r}) = {x} refused: not an item of {type_name} (allowed: {}); nothing was set",
                            v.name,
                            allowed.join(", ")
                        ),
                    );
                }
                Err(SetError::Unknown) => return self.unknown(F, "Integer", r),
            }
        }
        self.commit(p, i);
        Status::Ok
    }

    /// `fmi2SetBoolean`: any non-zero value is true.
    pub fn set_boolean(&mut self, vr: &[u32], value: &[i32]) -> Status {
        const F: &str = "fmi2SetBoolean";
        if let Err(s) = self.allowed(F, SET) {
            return s;
        }
        self.trace(|| format!("{F}(vr = {vr:?}, value = {value:?})"));
        let (mut p, i) = (self.model.parameters, self.model.inputs);
        for (&r, &x) in vr.iter().zip(value) {
            let Some(v) = variables::lookup(BaseType::Boolean, r) else {
                return self.unknown(F, "Boolean", r);
            };
            if let Err(s) = self.settable(F, v) {
                return s;
            }
            if variables::set_boolean(r, &mut p, x != 0).is_none() {
                return self.unknown(F, "Boolean", r);
            }
        }
        self.commit(p, i);
        Status::Ok
    }

    // --- stepping and status ---------------------------------------------------------------

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> Status {
        const F: &str = "fmi2DoStep";
        if let Err(s) = self.allowed(F, &[StepComplete]) {
            return s;
        }
        self.trace(|| format!("{F}(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = {no_set_prior})"));
        if !(h.is_finite() && h > 0.0) {
            return self.refuse(
                Status::Error,
                format!("{F}: communicationStepSize = {h} refused: it must be finite and > 0"),
            );
        }
        let stop = self.model.experiment.stop_time;
        let Some(now) = self.model.simulation.as_ref().map(Simulation::time) else {
            return self.refuse(
                Status::Error,
                format!("{F}: no simulation in Step Complete"),
            );
        };
        if !(t.is_finite() && close(t, now)) {
            return self.refuse(
                Status::Error,
                format!("{F}: currentCommunicationPoint = {t} does not continue the last step, which ended at t = {now}"),
            );
        }
        let target = t + h;
        if let Some(stop) = stop {
            if target > stop && !close(target, stop) {
                return self.refuse(
                    Status::Error,
                    format!("{F}: the step from t = {t} by {h} ends at {target}, past stopTime = {stop}"),
                );
            }
        }
        // Step to t + h itself, so that the time does not drift from the importer's clock.
        let step = target - now;
        if step.is_nan() || step <= 0.0 {
            return self.refuse(
                Status::Error,
                format!(
                    "{F}: communicationStepSize = {h} is below the time resolution at t = {now}"
                ),
            );
        }
        let inputs = self.model.inputs;
        let outcome = self.model.simulation.as_mut().map(|sim| {
            sim.set_inputs(inputs).map_err(|e| (false, e))?;
            sim.step(step).map_err(|e| (true, e))?;
            match non_finite_outputs(sim) {
                None => Ok(()),
                Some(bad) => Err((true, ModelError::Step(format!("non-finite outputs {bad}")))),
            }
        });
        match outcome {
            None | Some(Ok(())) => {}
            Some(Err((false, e))) => {
                return self.refuse(
                    Status::Error,
                    format!("{F}: input refused: {e}; the step was not taken, set a valid input and call {F} again"),
                )
            }
            Some(Err((true, e))) => {
                self.model.phase = Error;
                return self.refuse(
                    Status::Error,
                    format!("{F}: the model failed in the step from t = {t} by {h}: {e}; the instance is in the Error state (fmi2Reset or fmi2SetFMUstate to go on)"),
                );
            }
        }
        self.log_model_warnings(F)
    }

    /// Refuses a status kind this FMU does not answer.
    fn no_such_status(&mut self, function: &str, kind: u32) -> Status {
        self.refuse(
            Status::Discard,
            format!("{function}: status kind {kind} is not answered by this function (only fmi2GetRealStatus(fmi2LastSuccessfulTime = 2) and fmi2GetBooleanStatus(fmi2Terminated = 3); fmi2DoStep is never asynchronous)"),
        )
    }

    /// `fmi2GetStatus`, `fmi2GetIntegerStatus`, `fmi2GetStringStatus`: no kind is answered.
    pub fn get_other_status(&mut self, function: &str, kind: u32) -> Status {
        if let Err(s) = self.allowed(function, STATUS) {
            return s;
        }
        self.trace(|| format!("{function}(kind = {kind})"));
        self.no_such_status(function, kind)
    }

    /// `fmi2GetRealStatus`: fmi2LastSuccessfulTime is the time the last step reached.
    pub fn get_real_status(&mut self, kind: u32) -> Result<f64, Status> {
        const F: &str = "fmi2GetRealStatus";
        self.allowed(F, STATUS)?;
        self.trace(|| format!("{F}(kind = {kind})"));
        if kind == super::types::fmi2LastSuccessfulTime {
            Ok(self.time())
        } else {
            Err(self.no_such_status(F, kind))
        }
    }

    /// `fmi2GetBooleanStatus`: fmi2Terminated is true once fmi2Terminate was called (the FMU
    /// itself never asks to stop).
    pub fn get_boolean_status(&mut self, kind: u32) -> Result<bool, Status> {
        const F: &str = "fmi2GetBooleanStatus";
        self.allowed(F, STATUS)?;
        self.trace(|| format!("{F}(kind = {kind})"));
        if kind == super::types::fmi2Terminated {
            Ok(self.model.phase == Terminated)
        } else {
            Err(self.no_such_status(F, kind))
        }
    }

    // --- FMU state -------------------------------------------------------------------------

    /// `fmi2GetFMUstate`: a copy of everything.
    pub fn get_state(&mut self) -> Result<ModelState, Status> {
        const F: &str = "fmi2GetFMUstate";
        self.allowed(F, NOT_FATAL)?;
        self.trace(|| format!("{F}()"));
        Ok(self.model.clone())
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&mut self, state: &ModelState) -> Status {
        const F: &str = "fmi2SetFMUstate";
        if let Err(s) = self.allowed(F, NOT_FATAL) {
            return s;
        }
        self.trace(|| format!("{F}(phase = {:?})", state.phase));
        self.model = state.clone();
        self.provisional = None;
        Status::Ok
    }

    /// Checks that the state functions (free, size, serialize) may be called.
    pub fn state_function(&mut self, function: &str) -> Result<(), Status> {
        self.allowed(function, NOT_FATAL)?;
        self.trace(|| format!("{function}()"));
        Ok(())
    }

    /// `fmi2SerializeFMUstate` / `fmi2SerializedFMUstateSize`: the bytes of a state.
    pub fn serialize(&mut self, function: &str, state: &ModelState) -> Result<Vec<u8>, Status> {
        self.state_function(function)?;
        Ok(state::serialize(state))
    }

    /// `fmi2DeSerializeFMUstate`.
    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<ModelState, Status> {
        const F: &str = "fmi2DeSerializeFMUstate";
        self.state_function(F)?;
        state::deserialize(bytes).map_err(|why| {
            self.refuse(
                Status::Error,
                format!("{F}: the {} bytes are refused: {why}", bytes.len()),
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::logger::tests::{memory_sink, Record};
    use super::*;
    use std::sync::{Arc, Mutex};

    fn instance(logging_on: bool) -> (Instance, Arc<Mutex<Vec<Record>>>) {
        let (sink, records) = memory_sink();
        let args = Instantiation {
            instance_name: Some("test"),
            fmu_type: fmi2CoSimulation,
            guid: Some(variables::GUID),
            resource_location: None,
            logging_on,
        };
        (
            Instance::instantiate(args, sink).expect("instance"),
            records,
        )
    }

    fn last(records: &Arc<Mutex<Vec<Record>>>) -> Record {
        records.lock().unwrap().last().cloned().expect("a message")
    }

    fn vr(name: &str) -> u32 {
        variables::by_name(name).unwrap().value_reference
    }

    #[test]
    fn instance_is_send() {
        fn send<T: Send>() {}
        send::<Instance>();
    }

    #[test]
    fn instantiate_refuses_with_a_reason() {
        let base = Instantiation {
            instance_name: Some("x"),
            fmu_type: fmi2CoSimulation,
            guid: Some(variables::GUID),
            resource_location: Some("file:///nowhere/resources/"),
            logging_on: false,
        };
        let cases = [
            (
                Instantiation {
                    guid: Some("{wrong}"),
                    ..base
                },
                "different builds",
            ),
            (Instantiation { guid: None, ..base }, "different builds"),
            (
                Instantiation {
                    fmu_type: fmi2ModelExchange,
                    ..base
                },
                "Co-Simulation only",
            ),
            (
                Instantiation {
                    fmu_type: 7,
                    ..base
                },
                "unknown fmuType 7",
            ),
            (
                Instantiation {
                    instance_name: Some(""),
                    ..base
                },
                "instanceName",
            ),
            (
                Instantiation {
                    instance_name: None,
                    ..base
                },
                "instanceName",
            ),
        ];
        for (args, why) in cases {
            let (sink, records) = memory_sink();
            assert!(Instance::instantiate(args, sink).is_none());
            let (status, category, message) = last(&records);
            assert_eq!((status, category), (Status::Error, "logStatusError"));
            assert!(message.contains(why), "{message}");
        }
        for location in [None, Some(""), Some("file:/a%20b"), Some("file:///x/")] {
            let (sink, _) = memory_sink();
            let args = Instantiation {
                resource_location: location,
                ..base
            };
            assert!(Instance::instantiate(args, sink).is_some(), "{location:?}");
        }
    }

    #[test]
    fn illegal_sequences_are_refused_and_change_nothing() {
        let (mut inst, records) = instance(false);
        assert_eq!(inst.do_step(0.0, 0.1, false), Status::Error);
        assert!(last(&records).2.contains("illegal call sequence"));
        assert_eq!(inst.exit_initialization_mode(), Status::Error);
        assert_eq!(inst.terminate(), Status::Error);
        let mut x = [0.0];
        assert_eq!(
            inst.get_real(&[vr("piston.diameter")], &mut x),
            Status::Error
        );
        assert_eq!(inst.get_real_status(2), Err(Status::Error));
        assert_eq!(inst.phase(), Instantiated);
        assert_eq!(inst.setup_experiment(None, 0.0, Some(1.0)), Status::Ok);
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(inst.setup_experiment(None, 0.0, None), Status::Error);
        assert_eq!(inst.enter_initialization_mode(), Status::Error);
        assert_eq!(inst.phase(), InitializationMode);
        assert_eq!(inst.get_real(&[vr("piston.diameter")], &mut x), Status::Ok);
        assert_eq!(x[0], 0.014);
    }

    #[test]
    fn enter_without_setup_warns() {
        let (mut inst, records) = instance(false);
        assert_eq!(inst.enter_initialization_mode(), Status::Warning);
        assert_eq!(last(&records).1, "logStatusWarning");
    }

    #[test]
    fn bad_values_are_refused_whole_and_named() {
        let (mut inst, records) = instance(false);
        let before = (inst.model.parameters, inst.model.inputs);
        let d = vr("piston.diameter");
        let speed = vr("speed");
        assert_eq!(inst.set_real(&[d, speed], &[0.02, f64::NAN]), Status::Error);
        let m = last(&records).2;
        assert!(m.contains("'speed'") && m.contains("NaN"), "{m}");
        assert_eq!(
            (inst.model.parameters, inst.model.inputs),
            before,
            "all or nothing"
        );
        assert_eq!(inst.set_real(&[d], &[f64::INFINITY]), Status::Error);
        assert_eq!(inst.set_real(&[d], &[-1.0]), Status::Discard);
        assert!(last(&records).2.contains("below its minimum 0"));
        assert_eq!(
            inst.set_real(&[vr("regenerator.porosity")], &[1.5]),
            Status::Discard
        );
        assert_eq!(inst.set_real(&[9999], &[1.0]), Status::Error);
        assert!(last(&records)
            .2
            .contains("unknown Real value reference 9999"));
        assert_eq!(inst.set_real(&[vr("pressure")], &[1.0]), Status::Error);
        assert!(last(&records).2.contains("is an output"));
        assert_eq!(inst.set_real(&[vr("time")], &[1.0]), Status::Error);
        assert_eq!(inst.set_integer(&[vr("gas")], &[7]), Status::Discard);
        assert!(last(&records)
            .2
            .contains("not an item of Species (allowed: 1, 2, 3)"));
        assert_eq!(inst.set_integer(&[vr("substeps")], &[3]), Status::Discard);
        assert_eq!(inst.set_integer(&[9999], &[3]), Status::Error);
        assert_eq!(inst.set_boolean(&[9999], &[1]), Status::Error);
        assert_eq!(inst.string_access("fmi2SetString", &[0]), Status::Error);
        assert_eq!(inst.string_access("fmi2SetString", &[]), Status::Ok);
        assert_eq!((inst.model.parameters, inst.model.inputs), before);
        assert_eq!(inst.set_real(&[d, d], &[0.02, 0.03]), Status::Ok);
        assert_eq!(inst.model.parameters.piston.diameter, 0.03);
        assert_eq!(inst.set_boolean(&[vr("losses.pump")], &[-5]), Status::Ok);
        assert!(inst.model.parameters.losses[crate::model::losses::Loss::Pump]);
        assert_eq!(inst.set_boolean(&[vr("losses.pump")], &[0]), Status::Ok);
        assert!(!inst.model.parameters.losses[crate::model::losses::Loss::Pump]);
    }

    #[test]
    fn reset_restores_every_start_value() {
        let (mut inst, _) = instance(false);
        assert_eq!(inst.setup_experiment(None, 3.0, Some(5.0)), Status::Ok);
        assert_eq!(
            inst.set_real(&[vr("piston.diameter"), vr("T_cold")], &[0.02, 60.0]),
            Status::Ok
        );
        assert_eq!(inst.set_boolean(&[vr("losses.shuttle")], &[0]), Status::Ok);
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(inst.reset(), Status::Ok);
        let fresh = ModelState::start();
        assert_eq!(inst.model.phase, Instantiated);
        assert_eq!(inst.model.experiment, fresh.experiment);
        assert_eq!(inst.model.parameters, fresh.parameters);
        assert_eq!(inst.model.inputs, fresh.inputs);
        assert!(inst.model.simulation.is_none() && inst.provisional.is_none());
    }

    #[test]
    fn debug_logging_controls_call_traces_and_refuses_unknown_categories() {
        let (mut inst, records) = instance(false);
        inst.reset();
        assert!(records.lock().unwrap().is_empty());
        assert_eq!(
            inst.set_debug_logging(true, &["logFmiCalls".into()]),
            Status::Ok
        );
        inst.reset();
        assert_eq!(
            last(&records),
            (Status::Ok, "logFmiCalls", "fmi2Reset()".into())
        );
        assert_eq!(
            inst.set_debug_logging(true, &["bogus%s".into()]),
            Status::Error
        );
        let (_, category, message) = last(&records);
        assert_eq!(category, "logStatusError");
        assert!(message.contains("'bogus%%s'"), "escaped: {message}");
    }

    #[test]
    fn a_panic_leaves_the_instance_fatal() {
        let (mut inst, records) = instance(false);
        inst.panicked("fmi2DoStep", "boom");
        assert_eq!(last(&records).0, Status::Fatal);
        assert_eq!(last(&records).1, "logStatusFatal");
        assert_eq!(inst.reset(), Status::Error);
        assert!(last(&records).2.contains("only fmi2FreeInstance"));
        assert_eq!(inst.get_state().err(), Some(Status::Error));
    }

    fn initialized() -> (Instance, Arc<Mutex<Vec<Record>>>) {
        let (mut inst, records) = instance(false);
        assert_eq!(inst.setup_experiment(None, 0.0, None), Status::Ok);
        assert_eq!(inst.enter_initialization_mode(), Status::Ok);
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        (inst, records)
    }

    fn all_reals(inst: &mut Instance) -> Vec<u64> {
        let vrs: Vec<u32> = variables::VARIABLES
            .iter()
            .filter(|v| v.base == BaseType::Real)
            .map(|v| v.value_reference)
            .collect();
        let mut out = vec![0.0; vrs.len()];
        assert_eq!(inst.get_real(&vrs, &mut out), Status::Ok);
        out.iter().map(|x| x.to_bits()).collect()
    }

    #[test]
    fn serialized_state_continues_bit_identically() {
        let (mut a, _) = initialized();
        for k in 0..7 {
            assert_eq!(a.do_step(k as f64 * 0.013, 0.013, false), Status::Ok);
        }
        let bytes = state::serialize(&a.get_state().unwrap());
        let mut expected = Vec::new();
        for k in 7..14 {
            assert_eq!(a.do_step(k as f64 * 0.013, 0.013, false), Status::Ok);
            expected.push(all_reals(&mut a));
        }
        let (mut b, _) = instance(false);
        let restored = b.deserialize(&bytes).unwrap();
        assert_eq!(b.set_state(&restored), Status::Ok);
        assert_eq!(b.phase(), StepComplete);
        let mut got = Vec::new();
        for k in 7..14 {
            assert_eq!(b.do_step(k as f64 * 0.013, 0.013, false), Status::Ok);
            got.push(all_reals(&mut b));
        }
        assert_eq!(got, expected);
    }

    #[test]
    fn invalid_parameters_keep_initialization_mode() {
        let (mut inst, records) = instance(false);
        inst.setup_experiment(None, 0.0, None);
        inst.enter_initialization_mode();
        // Inside the declared ranges but inconsistent: an inner diameter above the outer one.
        let inner = vr("regenerator.inner_diameter");
        assert_eq!(inst.set_real(&[inner], &[0.005]), Status::Ok);
        let mut x = [0.0];
        assert_eq!(inst.get_real(&[vr("pressure")], &mut x), Status::Error);
        assert!(last(&records)
            .2
            .contains("regenerator.inner_diameter = 0.005"));
        assert_eq!(inst.exit_initialization_mode(), Status::Error);
        let m = last(&records).2;
        assert!(
            m.contains("regenerator.inner_diameter = 0.005 is invalid: allowed < 0.0031"),
            "{m}"
        );
        assert_eq!(inst.phase(), InitializationMode);
        assert_eq!(inst.set_real(&[inner], &[0.0]), Status::Ok);
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    }

    #[test]
    fn do_step_lands_on_the_importers_clock() {
        let (mut inst, _) = initialized();
        let h = 0.1;
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(inst.do_step(t, h, false), Status::Ok);
            t += h;
        }
        assert_eq!(
            inst.time(),
            t,
            "t + h of the last call, not an accumulated sum"
        );
        assert_eq!(inst.do_step(t * (1.0 + 1e-10), h, false), Status::Ok);
        assert_eq!(inst.do_step(t + h + 1e-6, h, false), Status::Error);
    }

    /// One instance's memory (reported in issue 4): the struct and the heap of its state.
    #[test]
    fn an_instance_is_small() {
        let (mut inst, _) = initialized();
        inst.do_step(0.0, 0.01, false);
        let bytes = state::serialize(&inst.get_state().unwrap()).len();
        let size = std::mem::size_of::<Instance>();
        eprintln!("size_of::<Instance>() = {size} B, serialized state = {bytes} B");
        assert!(size < 32 * 1024, "{size}");
        assert!(bytes < 8 * 1024, "{bytes}");
    }
}
