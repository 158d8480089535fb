//! The FMI 2.0 shell: the C types of the standard (`types`), the exported functions (`abi`,
//! written once each by a macro), the handles behind `fmi2Component` and `fmi2FMUstate`
//! (`handles`) and the importer's logger callback (`logger`). Everything else is the core's.

pub mod abi;
mod handles;
pub mod logger;
#[cfg(test)]
mod properties;
#[cfg(test)]
mod tests;
pub mod types;
