//! The FMI 2.0 co-simulation interface: the C ABI, the instance and its state machine, the
//! logger and the FMU state, split as in the Reference FMUs. The physics ([`crate::model`])
//! knows nothing of it; the variables come from [`crate::variables`], generated from
//! `modelDescription/modelDescription.xml`.
//!
//! - [`types`]: the C types of the standard's headers.
//! - [`abi`]: every exported `fmi2…` function; the only `unsafe` code of the crate.
//! - [`instance`]: the instance and its state machine (safe Rust).
//! - [`logger`]: log categories and the importer's logger callback.
//! - [`state`]: the FMU state and its serialized form.
//! - [`resource_uri`]: the `fmuResourceLocation` URI as a directory path.
//! - [`notices`]: the notices a call logs without refusing, and the `notice_status` parameter.

pub mod abi;
pub mod instance;
pub mod logger;
pub mod notices;
#[cfg(test)]
mod properties;
pub mod resource_uri;
pub mod state;
pub mod types;
