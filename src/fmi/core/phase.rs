//! The co-simulation state machine: the phases an instance goes through and, in one table, which
//! call is allowed in which phase (as the Reference FMUs' `fmi2Functions.c` masks do). The
//! calls are named without the standard's prefix (`DoStep` for `fmi2DoStep` and `fmi3DoStep`),
//! so that every shell checks its calls against the same table.

use serde::{Deserialize, Serialize};

/// Where an instance is in the co-simulation state machine (FMI 2.0.5 §4.2.4; FMI 3.0 §4.2 has
/// the same states for co-simulation without intermediate update and event mode).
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
    /// The phase as the standard names it.
    pub fn describe(self) -> &'static str {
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
/// The getters: not in Instantiated (as the standard's table), for debugging also in Error.
const GET: &[Phase] = &[InitializationMode, StepComplete, Terminated, Error];
/// The setters: parameters in the first two, inputs also in Step Complete (checked by
/// causality in [`super::instance`]).
const SET: &[Phase] = &[Instantiated, InitializationMode, StepComplete];
const STATUS: &[Phase] = &[StepComplete, Terminated];

/// Which call is allowed in which phase: the one table of the state machine. The state functions
/// and fmi2Reset are allowed in Error, where the standard lets an importer restore a state.
const ALLOWED: &[(&str, &[Phase])] = &[
    ("SetDebugLogging", NOT_FATAL),
    ("SetupExperiment", &[Instantiated]),
    ("EnterInitializationMode", &[Instantiated]),
    ("ExitInitializationMode", &[InitializationMode]),
    ("Terminate", &[StepComplete]),
    ("Reset", NOT_FATAL),
    ("GetReal", GET),
    ("GetInteger", GET),
    ("GetBoolean", GET),
    ("GetString", GET),
    ("SetReal", SET),
    ("SetInteger", SET),
    ("SetBoolean", SET),
    ("SetString", SET),
    ("GetFMUstate", NOT_FATAL),
    ("SetFMUstate", NOT_FATAL),
    ("FreeFMUstate", NOT_FATAL),
    ("SerializedFMUstateSize", NOT_FATAL),
    ("SerializeFMUstate", NOT_FATAL),
    ("DeSerializeFMUstate", NOT_FATAL),
    ("DoStep", &[StepComplete]),
    ("GetStatus", STATUS),
    ("GetRealStatus", STATUS),
    ("GetIntegerStatus", STATUS),
    ("GetBooleanStatus", STATUS),
    ("GetStringStatus", STATUS),
];

/// The phases in which `function` (with or without its `fmi2`/`fmi3` prefix; in any case, as FMI 2
/// writes `FMUstate` and `DeSerialize` where FMI 3 writes `FMUState` and `Deserialize`) may be called;
/// none for a call the table does not know (a programming error, caught by a test).
pub fn allowed_in(function: &str) -> &'static [Phase] {
    let call = function
        .strip_prefix("fmi2")
        .or_else(|| function.strip_prefix("fmi3"))
        .unwrap_or(function);
    ALLOWED
        .iter()
        .find(|(name, _)| name.eq_ignore_ascii_case(call))
        .map_or(&[], |(_, phases)| phases)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_call_is_in_the_table_once() {
        for (k, (name, phases)) in ALLOWED.iter().enumerate() {
            assert!(!phases.is_empty(), "{name}");
            assert!(
                !phases.contains(&Fatal),
                "{name}: nothing but free in Fatal"
            );
            assert!(
                ALLOWED[k + 1..].iter().all(|(n, _)| n != name),
                "{name} twice"
            );
            assert_eq!(allowed_in(&format!("fmi2{name}")), *phases);
        }
        assert!(allowed_in("fmi2NoSuchCall").is_empty());
        assert_eq!(allowed_in("fmi3DeserializeFMUState"), NOT_FATAL);
    }
}
