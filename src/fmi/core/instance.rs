//! One FMU instance and its co-simulation state machine, in safe Rust: the C ABI (a shell, such
//! as [`crate::fmi::fmi2`]) only turns pointers into slices and strings and calls these methods.
//! The calls are version-neutral [`Operation`]s; messages name the shell's function being called
//! and, for the others they mention, the shell's [`Vocabulary`]. Below, the FMI 2.0 names.
//!
//! State machine (FMI 2.0.5 §4.2.4) and the choices made where the standard leaves room:
//!
//! - Phases: Instantiated → (fmi2SetupExperiment) fmi2EnterInitializationMode → Initialization
//!   Mode → fmi2ExitInitializationMode → Step Complete → fmi2Terminate → Terminated;
//!   fmi2Reset from any phase but Fatal → Instantiated with every start value.
//!   `fmi2DoStep` never returns Pending (stepInProgress never occurs); it returns Discard when
//!   the bound of work per call stopped it short (`step`), and the instance then stays in Step
//!   Complete (not stepFailed) so that the importer can go on from the time reached.
//! - Notices (a range left, an ignored or jumping crank_angle, T_cold ≥ T_hot, reversed
//!   rotation) are logged once each in their own category and return the status the
//!   `notice_status` parameter chooses, fmi2OK by default ([`super::notices`]).
//! - A *refused* call (a call in a phase where it is not allowed, a NULL pointer, an unknown value
//!   reference, a non-finite or out-of-range value, a step that does not continue the last one,
//!   invalid parameters at fmi2ExitInitializationMode) returns fmi2Error (fmi2Discard for a value
//!   outside the variable's min/max or enumeration), logs why, and leaves the instance exactly as
//!   it was: the importer can correct the call and go on. In particular invalid parameters keep
//!   the instance in Initialization Mode.
//! - The outputs are checked after initialization and after every step: a model outside its
//!   domain (non-finite outputs) refuses fmi2ExitInitializationMode (staying in Initialization
//!   Mode) or fails the step; an OK status never comes with a NaN or infinite output.
//! - Only a failure inside the model's step moves the instance to the Error phase (with the
//!   simulation as it was before that step), where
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

mod access;
pub mod arrays;
#[cfg(test)]
mod envelope_tests;
mod step;

pub use super::phase::{Operation, Phase};
pub use super::vocabulary::{Codes, FmuType, FunctionName, StatusKind, Variables, Vocabulary};

use super::logger::{Category, Logger, Sink, Status};
use super::state::{self, Experiment, InstanceState};
use crate::model::outputs::Outputs;
use crate::model::simulation::{Simulation, WorkBound};
use crate::variables::{self, BaseType, Causality, SetError, VariableInfo};

use Phase::*;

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

/// The arguments of `fmi2Instantiate` (and `fmi3InstantiateCoSimulation`), as safe values, and
/// the shell's names for messages.
#[derive(Clone, Copy, Debug)]
pub struct Instantiation<'a> {
    pub vocabulary: &'static Vocabulary,
    /// None when the pointer was NULL.
    pub instance_name: Option<&'a str>,
    /// The kind of instance asked for (only [`FmuType::CoSimulation`] is made).
    pub fmu_type: FmuType,
    pub guid: Option<&'a str>,
    /// Where the importer unpacked the FMU's resources, in its standard's form.
    pub resource_location: Option<Resources<'a>>,
    pub logging_on: bool,
}

/// The resource location an importer passes: FMI 2's `fmuResourceLocation` is a URI, FMI 3's
/// `resourcePath` a native directory path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Resources<'a> {
    /// A URI (`file:///…`), resolved to a directory by [`super::resource_uri`].
    Uri(&'a str),
    /// A native directory path, taken as it is.
    Path(&'a str),
}

impl<'a> Resources<'a> {
    /// The text the importer passed.
    pub fn text(self) -> &'a str {
        match self {
            Resources::Uri(s) | Resources::Path(s) => s,
        }
    }
}

/// The value references of every Real variable (the tests read them all at once).
#[cfg(test)]
pub(crate) fn real_value_references() -> Vec<u32> {
    variables::VARIABLES
        .iter()
        .filter(|v| v.base == BaseType::Real)
        .map(|v| v.value_reference)
        .collect()
}

/// An instance of the FMU.
pub struct Instance {
    name: String,
    resource_location: Option<std::path::PathBuf>,
    logger: Logger,
    /// Everything the FMU state (fmi2GetFMUstate) saves.
    state: InstanceState,
    /// Built on demand in Initialization Mode to answer output getters; dropped on any set.
    provisional: Option<Simulation>,
    /// The most work one fmi2DoStep does ([`MAX_SUBSTEPS_PER_STEP`], [`MAX_INSTANTS_PER_STEP`]).
    bound: WorkBound,
    /// Substeps marched by the steps so far, by the model's count: test builds only (the tests
    /// of the bound read it; the FMU does not keep it).
    #[cfg(test)]
    marched: f64,
    /// The shell's names of the calls.
    vocabulary: &'static Vocabulary,
    /// The exported function being called, as its shell names it (None outside a shell).
    call: Option<&'static str>,
}

/// An optional number as a C/FMI user reads it: the number, or `(none)`.
fn or_none(x: Option<f64>) -> String {
    x.map_or_else(|| "(none)".to_string(), |v| v.to_string())
}

/// An optional string as a C user reads it: quoted, or `NULL`.
fn quoted(s: Option<&str>) -> String {
    s.map_or_else(|| "NULL".to_string(), |s| format!("\"{s}\""))
}

/// A list of values as C writes an array initializer: `{1, 2.5}`.
fn list<T: std::fmt::Display>(values: &[T]) -> String {
    let items: Vec<String> = values.iter().map(T::to_string).collect();
    format!("{{{}}}", items.join(", "))
}

/// The most crank-angle substeps one step call (`fmi2DoStep`, `fmi3DoStep`) marches, by the
/// model's count ([`Simulation::substeps_for`]: the segments evaluated, 45–90 ns each at the
/// default grid): the bound of work per call, about 1–2 s. It admits a 1000 s step with the
/// lumped cold head even at a `control.period` of 0.05 s (up to 1.1e7 substeps: a new
/// operating point at every instant of the grid; 5.5e5 at the default 1 s).
pub const MAX_SUBSTEPS_PER_STEP: f64 = 2.5e7;

/// The most control instants one step call evaluates on the internal grid (the regulating modes
/// and the lumped cold head; settled instants passed in `cycle_average` do not count): 11.6
/// days at the default `control.period` of 1 s (50 000 s at 0.05 s), about 0.6 s where each
/// instant keeps the operating point (what costs more counts in substeps).
pub const MAX_INSTANTS_PER_STEP: u64 = 1_000_000;

/// What a refused call returns after logging.
type Refused = Status;

impl Instance {
    /// `fmi2Instantiate`: None (after logging why) for a missing name, a Model Exchange request
    /// or a GUID of another build. Any resource location is accepted: the FMU reads no resources
    /// (the presets in `resources/` are for the user; they are compiled in).
    pub fn instantiate(args: Instantiation<'_>, sink: Sink) -> Option<Instance> {
        let words = args.vocabulary;
        let f = words.instantiate;
        let mut logger = Logger::new(sink, args.logging_on);
        if logger.enabled(Category::FmiCalls) {
            logger.log(
                Status::Ok,
                &format!(
                    "{f}(instanceName = {}, fmuType = {}, fmuGUID = {}, fmuResourceLocation = {}, loggingOn = {})",
                    quoted(args.instance_name), (words.codes.fmu_type)(args.fmu_type), quoted(args.guid), quoted(args.resource_location.map(Resources::text)), words.booleans[usize::from(args.logging_on)]
                ),
            );
        }
        let name = match args.instance_name {
            Some(n) if !n.is_empty() => n,
            _ => {
                logger.log(
                    Status::Error,
                    &format!("{f}: instanceName is NULL or empty"),
                );
                return None;
            }
        };
        if args.fmu_type != FmuType::CoSimulation {
            let kind = match args.fmu_type {
                FmuType::Unknown(code) => format!("the unknown fmuType {code}"),
                _ => "Model Exchange".to_string(),
            };
            logger.log(
                Status::Error,
                &format!("{f}: {kind} requested, but this FMU supports Co-Simulation only"),
            );
            return None;
        }
        if args.guid != Some(variables::GUID) {
            logger.log(
                Status::Error,
                &format!(
                    "{f}: fmuGUID {} is not this binary's {}: the modelDescription.xml and the shared library come from different builds",
                    quoted(args.guid),
                    variables::GUID
                ),
            );
            return None;
        }
        Some(Instance {
            name: name.to_string(),
            resource_location: match args.resource_location {
                Some(Resources::Uri(uri)) => {
                    super::resource_uri::for_instance(f, Some(uri), &mut logger)
                }
                Some(Resources::Path(path)) if !path.is_empty() => Some(path.into()),
                _ => None,
            },
            logger,
            state: InstanceState::start(),
            provisional: None,
            bound: WorkBound {
                substeps: MAX_SUBSTEPS_PER_STEP,
                instants: MAX_INSTANTS_PER_STEP,
            },
            #[cfg(test)]
            marched: 0.0,
            vocabulary: words,
            call: None,
        })
    }

    /// The shell's exported function that is being called: messages name it (set by the shell
    /// before each call; the same core method serves, say, fmi3GetInt32 and fmi3GetInt64).
    pub fn set_call(&mut self, function: &'static str) {
        self.call = Some(function);
    }

    /// The name of the call being made, which makes `operation`: the shell's function.
    fn called(&self, operation: Operation) -> FunctionName {
        match self.call {
            Some(function) => FunctionName::Called(function),
            None => self.named(operation),
        }
    }

    /// The standard's function of `operation`, for messages that refer to it.
    fn named(&self, operation: Operation) -> FunctionName {
        FunctionName::Of(self.vocabulary, operation)
    }

    /// A Boolean as the standard's headers write it.
    fn boolean(&self, b: bool) -> &'static str {
        self.vocabulary.booleans[usize::from(b)]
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
        let f = self.vocabulary.free_instance;
        self.trace(|| format!("{f}()"));
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.state.phase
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

    /// Ok when `operation` may be called in the current phase (the table of
    /// [`super::phase::allowed_in`]); otherwise logs and refuses.
    fn allowed(&mut self, operation: Operation) -> Result<(), Refused> {
        let phase = self.state.phase;
        let phases = super::phase::allowed_in(operation);
        if phases.contains(&phase) {
            return Ok(());
        }
        let function = self.called(operation);
        let message = if phase == Fatal {
            let free = self.vocabulary.free_instance;
            format!("{function}: illegal call: the instance is in the Fatal state after an internal error; only {free} is allowed")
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

    /// The start of a call without arguments: allowed in this phase, and traced.
    fn begin(&mut self, operation: Operation) -> Result<(), Refused> {
        self.allowed(operation)?;
        let function = self.called(operation);
        self.trace(|| format!("{function}()"));
        Ok(())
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
        self.state.phase = Fatal;
        self.provisional = None;
        let free = self.vocabulary.free_instance;
        self.logger.log(
            Status::Fatal,
            &format!("{function}: internal error (panic: {message}); the instance is unusable, free it with {free}"),
        );
    }

    // --- logging, experiment, initialization, termination, reset -------------------------

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[String]) -> Status {
        const OP: Operation = Operation::SetDebugLogging;
        if let Err(s) = self.allowed(OP) {
            return s;
        }
        let (f, on_word) = (self.called(OP), self.boolean(on));
        self.trace(|| {
            let names: Vec<String> = categories.iter().map(|c| format!("\"{c}\"")).collect();
            format!("{f}(loggingOn = {on_word}, categories = {})", list(&names))
        });
        match self.logger.set_debug_logging(on, categories) {
            Ok(()) => Status::Ok,
            Err(unknown) => self.refuse(
                Status::Error,
                format!(
                    "{f}: unknown log category '{unknown}' (declared: {}); nothing changed",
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
        const OP: Operation = Operation::SetupExperiment;
        if let Err(s) = self.allowed(OP) {
            return s;
        }
        let f = self.called(OP);
        self.trace(|| {
            format!(
                "{f}(tolerance = {}, startTime = {start_time}, stopTime = {})",
                or_none(tolerance),
                or_none(stop_time)
            )
        });
        // A tolerance is refused rather than ignored: it is part of the FMU state, which must
        // serialize into bytes that fmi2DeSerializeFMUstate takes back.
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol >= 0.0) {
                return self.refuse(
                    Status::Error,
                    format!("{f}: tolerance = {tol} refused: it must be finite and >= 0 (the FMU does not use it); nothing changed"),
                );
            }
        }
        if !start_time.is_finite() {
            return self.refuse(
                Status::Error,
                format!("{f}: startTime = {start_time} is not finite"),
            );
        }
        if let Some(stop) = stop_time {
            if !stop.is_finite() || stop < start_time {
                return self.refuse(
                    Status::Error,
                    format!("{f}: stopTime = {stop} refused: it must be finite and >= startTime = {start_time}"),
                );
            }
        }
        self.state.experiment = Experiment {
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
        const OP: Operation = Operation::EnterInitializationMode;
        if let Err(s) = self.begin(OP) {
            return s;
        }
        self.state.phase = InitializationMode;
        if self.state.experiment.set_up {
            Status::Ok
        } else {
            let (f, setup) = (self.called(OP), self.named(Operation::SetupExperiment));
            self.refuse(
                Status::Warning,
                format!("{f}: {setup} was not called: startTime = 0, no stopTime"),
            )
        }
    }

    /// `fmi2ExitInitializationMode`: builds the simulation, which validates every parameter and
    /// the operating point; if one is invalid the call is refused and the instance stays in
    /// Initialization Mode.
    pub fn exit_initialization_mode(&mut self) -> Status {
        const OP: Operation = Operation::ExitInitializationMode;
        if let Err(s) = self.begin(OP) {
            return s;
        }
        let f = self.called(OP);
        let simulation = match self.provisional.take() {
            Some(s) => s,
            None => match Simulation::new(
                self.state.parameters,
                self.state.inputs,
                self.state.experiment.start_time,
            ) {
                Ok(s) => s,
                Err(e) => {
                    return self.refuse(
                        Status::Error,
                        format!("{f}: {e}; the instance stays in Initialization Mode: set a valid value and call {f} again"),
                    )
                }
            },
        };
        if let Some(bad) = non_finite_outputs(&simulation) {
            return self.refuse(
                Status::Error,
                format!("{f}: the model is outside its domain with these parameters and inputs: {bad}; the instance stays in Initialization Mode"),
            );
        }
        let mut simulation = simulation;
        let raised = simulation.take_notices();
        self.state.simulation = Some(simulation);
        self.state.phase = StepComplete;
        self.log_notices(f, raised)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.begin(Operation::Terminate) {
            return s;
        }
        self.state.phase = Terminated;
        Status::Ok
    }

    /// `fmi2Reset`: every start value, time, phase and flag as after fmi2Instantiate (the logging
    /// settings are kept).
    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.begin(Operation::Reset) {
            return s;
        }
        self.state = InstanceState::start();
        self.provisional = None;
        Status::Ok
    }

    // --- stepping and status ---------------------------------------------------------------

    /// Refuses a status kind this FMU does not answer.
    fn no_such_status(&mut self, operation: Operation, kind: StatusKind) -> Status {
        let function = self.called(operation);
        let [real, boolean, step] = [
            Operation::GetRealStatus,
            Operation::GetBooleanStatus,
            Operation::DoStep,
        ]
        .map(|op| self.named(op));
        let code = self.vocabulary.codes.status_kind;
        let (kind, time, terminated) = (
            code(kind),
            code(StatusKind::LastSuccessfulTime),
            code(StatusKind::Terminated),
        );
        self.refuse(
            Status::Discard,
            format!("{function}: status kind {kind} is not answered by this function (only {real}(LastSuccessfulTime = {time}) and {boolean}(Terminated = {terminated}); {step} is never asynchronous)"),
        )
    }

    /// The start of a status getter: allowed in this phase, traced, and `kind` the one it
    /// answers (None: it answers none).
    fn status_kind(
        &mut self,
        operation: Operation,
        kind: StatusKind,
        answered: Option<StatusKind>,
    ) -> Result<(), Status> {
        self.allowed(operation)?;
        let function = self.called(operation);
        let code = (self.vocabulary.codes.status_kind)(kind);
        self.trace(|| format!("{function}(kind = {code})"));
        match answered == Some(kind) {
            true => Ok(()),
            false => Err(self.no_such_status(operation, kind)),
        }
    }

    /// `fmi2GetStatus`, `fmi2GetIntegerStatus`, `fmi2GetStringStatus` (the `operation`): no kind
    /// is answered.
    pub fn get_other_status(&mut self, operation: Operation, kind: StatusKind) -> Status {
        self.status_kind(operation, kind, None)
            .err()
            .unwrap_or(Status::Discard)
    }

    /// `fmi2GetRealStatus`: fmi2LastSuccessfulTime is the time the last step reached.
    pub fn get_real_status(&mut self, kind: StatusKind) -> Result<f64, Status> {
        let answered = Some(StatusKind::LastSuccessfulTime);
        self.status_kind(Operation::GetRealStatus, kind, answered)?;
        Ok(self.time())
    }

    /// `fmi2GetBooleanStatus`: fmi2Terminated is true once fmi2Terminate was called (the FMU
    /// itself never asks to stop).
    pub fn get_boolean_status(&mut self, kind: StatusKind) -> Result<bool, Status> {
        let answered = Some(StatusKind::Terminated);
        self.status_kind(Operation::GetBooleanStatus, kind, answered)?;
        Ok(self.state.phase == Terminated)
    }

    // --- FMU state -------------------------------------------------------------------------

    /// `fmi2GetFMUstate`: a copy of everything.
    pub fn get_state(&mut self) -> Result<InstanceState, Status> {
        self.begin(Operation::GetFMUState)?;
        Ok(self.state.clone())
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&mut self, state: &InstanceState) -> Status {
        const OP: Operation = Operation::SetFMUState;
        if let Err(s) = self.allowed(OP) {
            return s;
        }
        let f = self.called(OP);
        self.trace(|| format!("{f}(phase = {})", state.phase.describe()));
        self.state = state.clone();
        self.provisional = None;
        Status::Ok
    }

    /// Checks that the state function `operation` (free, size, serialize) may be called.
    pub fn state_function(&mut self, operation: Operation) -> Result<(), Status> {
        self.begin(operation)
    }

    /// `fmi2SerializeFMUstate` / `fmi2SerializedFMUstateSize` (the `operation`): the bytes of a
    /// state.
    pub fn serialize(
        &mut self,
        operation: Operation,
        state: &InstanceState,
    ) -> Result<Vec<u8>, Status> {
        self.state_function(operation)?;
        Ok(state::serialize(state))
    }

    /// `fmi2DeSerializeFMUstate`.
    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<InstanceState, Status> {
        const OP: Operation = Operation::DeserializeFMUState;
        self.state_function(OP)?;
        let f = self.called(OP);
        state::deserialize(bytes).map_err(|why| {
            self.refuse(
                Status::Error,
                format!("{f}: the {} bytes are refused: {why}", bytes.len()),
            )
        })
    }
}

#[cfg(test)]
mod tests;
