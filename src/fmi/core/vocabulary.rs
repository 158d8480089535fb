//! How a standard names the core's calls and values in its messages. The core logs in terms of
//! [`Operation`]s; each shell gives the instance its [`Vocabulary`], so that an FMI 3 importer
//! reads `fmi3GetFloat64`, not `fmi2GetReal`. The call being made is named by the shell itself
//! (the name of its exported function,
//! [`Instance::set_call`](super::instance::Instance::set_call)): the vocabulary names the other
//! calls a message refers to, and the calls made outside the shell's functions (the core's own
//! tests).

pub use super::phase::Operation;
use crate::variables::BaseType;
use std::fmt;

/// A standard's names.
#[derive(Debug)]
pub struct Vocabulary {
    /// The prefix of the standard's functions (`fmi2`, `fmi3`).
    pub prefix: &'static str,
    /// The standard's name of an operation from the operation's own (its `Debug` form, such as
    /// `GetReal` or `GetFMUState`), without the prefix.
    pub spelling: fn(Operation, &str) -> String,
    /// The standard's instantiation and freeing functions, in full.
    pub instantiate: &'static str,
    pub free_instance: &'static str,
    /// False and true, as the standard's headers write them (`fmi2False`, `false`).
    pub booleans: [&'static str; 2],
    /// Where an importer reads the time a step reached.
    pub last_successful_time: &'static str,
    /// How the standard numbers and names the variables.
    pub variables: Variables,
    /// How the standard writes the core's kinds.
    pub codes: Codes,
}

/// How a standard writes the core's kinds in messages.
#[derive(Debug)]
pub struct Codes {
    /// The instantiation's kind argument (FMI 2's fmuType number).
    pub fmu_type: fn(FmuType) -> String,
    /// A status kind (FMI 2's fmi2StatusKind number).
    pub status_kind: fn(StatusKind) -> String,
}

/// A kind of the core's with a variant for a value its standard does not define; shells map the
/// others to their numbers with one table each.
pub trait Coded: Copy + PartialEq {
    /// The kind of a number the standard does not define.
    fn unknown(code: u32) -> Self;
    /// That number, for such a kind.
    fn unknown_code(self) -> Option<u32>;
}

macro_rules! coded {
    ($($kind:ident),*) => {$(
        impl Coded for $kind {
            fn unknown(code: u32) -> Self {
                $kind::Unknown(code)
            }
            fn unknown_code(self) -> Option<u32> {
                match self {
                    $kind::Unknown(code) => Some(code),
                    _ => None,
                }
            }
        }
    )*};
}
coded!(FmuType, StatusKind);

/// The status an importer asks a status getter for (FMI 2's `fmi2StatusKind`; FMI 3 has no
/// status getters). The FMU answers LastSuccessfulTime and Terminated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusKind {
    DoStepStatus,
    PendingStatus,
    LastSuccessfulTime,
    Terminated,
    /// A value the standard does not define, as the importer passed it.
    Unknown(u32),
}

/// The kind of instance an importer asks for (FMI 2's `fmuType`; FMI 3 has a function per kind).
/// The FMU is co-simulation only.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FmuType {
    CoSimulation,
    ModelExchange,
    /// A value the standard does not define, as the importer passed it.
    Unknown(u32),
}

/// How a standard numbers the core's variables and names their types.
#[derive(Debug)]
pub struct Variables {
    /// The standard's value reference of a core (FMI 2) one of a base type, as the importer
    /// passed it (FMI 3 moves the Integer and Boolean spaces).
    pub reference: fn(BaseType, u32) -> u32,
    /// The standard's name of a base type (`Real`, `Float64`).
    pub type_name: fn(BaseType) -> &'static str,
}

impl Vocabulary {
    pub const fn new(
        prefix: &'static str,
        spelling: fn(Operation, &str) -> String,
        [instantiate, free_instance]: [&'static str; 2],
        booleans: [&'static str; 2],
        last_successful_time: &'static str,
        variables: Variables,
        codes: Codes,
    ) -> Vocabulary {
        Vocabulary {
            prefix,
            spelling,
            instantiate,
            free_instance,
            booleans,
            last_successful_time,
            variables,
            codes,
        }
    }
}

/// A function's name in a message: the exported function being called, as its shell named it,
/// or the standard's function of an operation. Composed when the message is formatted: no
/// name is stored (a static cache would be lost memory once an importer unloads the library).
#[derive(Clone, Copy)]
pub enum FunctionName {
    Called(&'static str),
    Of(&'static Vocabulary, Operation),
}

impl fmt::Display for FunctionName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            FunctionName::Called(name) => f.write_str(name),
            FunctionName::Of(words, op) => {
                let name = (words.spelling)(op, &format!("{op:?}"));
                write!(f, "{}{name}", words.prefix)
            }
        }
    }
}
