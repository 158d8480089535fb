//! The co-simulation state machine: the phases an instance goes through and, in one table, which
//! call is allowed in which phase (as the Reference FMUs' `fmi2Functions.c` masks do). The
//! calls are version-neutral [`Operation`]s (`DoStep` for `fmi2DoStep` and `fmi3DoStep`), so
//! that every shell checks its calls against the same table.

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

/// Declares [`Operation`] and [`Operation::ALL`] from one list.
macro_rules! operations {
    ($($op:ident,)*) => {
        /// The calls of the core, whatever a standard names them (`GetReal` is `fmi2GetReal`
        /// and `fmi3GetFloat64`): the phase table is keyed by them, and a shell's
        /// [`Vocabulary`](super::vocabulary::Vocabulary) names them in messages. Each is named
        /// as FMI 2 or FMI 3 does, without the prefix (the FMU state functions as FMI 3 does).
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub enum Operation {
            $($op,)*
        }

        impl Operation {
            /// Every operation, in declaration order (`op as usize` is its index).
            pub const ALL: &'static [Operation] = &[$(Operation::$op,)*];
        }
    };
}

operations! {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUState,
    SetFMUState,
    FreeFMUState,
    SerializedFMUStateSize,
    SerializeFMUState,
    DeserializeFMUState,
    DoStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

/// Which call is allowed in which phase: the one table of the state machine (a new operation is
/// a compile error until it has its row). The state functions and Reset are allowed in Error,
/// where the standard lets an importer restore a state. (FreeInstance is allowed everywhere,
/// Fatal included, and is no operation on an instance.)
pub fn allowed_in(operation: Operation) -> &'static [Phase] {
    use Operation::*;
    match operation {
        SetDebugLogging | Reset => NOT_FATAL,
        SetupExperiment | EnterInitializationMode => &[Instantiated],
        ExitInitializationMode => &[InitializationMode],
        Terminate | DoStep => &[StepComplete],
        GetReal | GetInteger | GetBoolean | GetString => GET,
        SetReal | SetInteger | SetBoolean | SetString => SET,
        GetFMUState
        | SetFMUState
        | FreeFMUState
        | SerializedFMUStateSize
        | SerializeFMUState
        | DeserializeFMUState => NOT_FATAL,
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => STATUS,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every operation is allowed somewhere, never in Fatal; `ALL` lists each once, in order.
    #[test]
    fn every_operation_has_phases_but_not_fatal() {
        for (k, &op) in Operation::ALL.iter().enumerate() {
            assert_eq!(op as usize, k, "{op:?}");
            assert!(!allowed_in(op).is_empty(), "{op:?}");
            assert!(
                !allowed_in(op).contains(&Fatal),
                "{op:?}: only free in Fatal"
            );
        }
    }
}
