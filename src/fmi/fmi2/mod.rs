//! The FMI 2.0 shell: the C types of the standard (`types`), the exported functions (`abi`,
//! written once each by a macro) and the importer's logger callback
//! (`logger`); the handles are `crate::fmi::handles`. Everything else is the core's.

pub mod abi;
#[cfg(test)]
mod conformance;
pub mod logger;
#[cfg(test)]
mod tests;
pub mod types;
