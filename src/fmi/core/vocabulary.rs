//! How a standard names the core's calls and values in its messages. The core logs in terms of
//! [`Operation`]s; each shell gives the instance its [`Vocabulary`], so that an FMI 3 importer
//! reads `fmi3GetFloat64`, not `fmi2GetReal`. The call being made is named by the shell itself
//! (the name of its exported function,
//! [`Instance::set_call`](super::instance::Instance::set_call)): the vocabulary names the other
//! calls a message refers to, and the calls made outside the shell's functions (the core's own
//! tests).

pub use super::phase::Operation;
use std::sync::OnceLock;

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
    /// The full names, made once (indexed by operation).
    names: OnceLock<Vec<String>>,
}

impl Vocabulary {
    pub const fn new(
        prefix: &'static str,
        spelling: fn(Operation, &str) -> String,
        [instantiate, free_instance]: [&'static str; 2],
        booleans: [&'static str; 2],
        last_successful_time: &'static str,
    ) -> Vocabulary {
        Vocabulary {
            prefix,
            spelling,
            instantiate,
            free_instance,
            booleans,
            last_successful_time,
            names: OnceLock::new(),
        }
    }

    /// The standard's function that makes `operation`, with its prefix.
    pub fn function(&'static self, operation: Operation) -> &'static str {
        let names = self.names.get_or_init(|| {
            let name = |op: &Operation| {
                format!(
                    "{}{}",
                    self.prefix,
                    (self.spelling)(*op, &format!("{op:?}"))
                )
            };
            Operation::ALL.iter().map(name).collect()
        });
        &names[operation as usize]
    }
}
