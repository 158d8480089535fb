//! The FMI interface: a version-neutral core under a thin shell per standard. The physics
//! ([`crate::model`]) knows nothing of it; the variables come from [`crate::variables`],
//! generated from `modelDescription/modelDescription.xml`.
//!
//! - [`core`]: the instance (safe Rust): value storage, checked get/set, the state machine as
//!   one table of allowed calls per phase, stepping with bounded work, notices, logging, the
//!   FMU state and its serialized form.
//! - [`fmi2`]: the FMI 2.0 shell: the C types of the standard's headers and every exported
//!   `fmi2…` function.
//! - [`fmi3`]: the FMI 3.0 co-simulation shell, on the same core.
//! - `handles`: the instance and state handles and C arrays, shared by the shells; with the
//!   shells the only `unsafe` code of the crate.
//! - `conformance` (tests): the call alphabet, invariants and generators of the random-sequence
//!   and property tests, run through each shell by a small adapter (`fmi2::conformance`,
//!   `fmi3::conformance`).

#[cfg(test)]
mod conformance;
pub mod core;
pub mod fmi2;
pub mod fmi3;
mod handles;

pub use handles::{Busy, Entered};
