//! stirling-fmu: the isothermal (second-order) Stirling cryocooler model with losses of
//! Li & Grosu, "Parameter effect analysis for a Stirling cryocooler", Int. J. Refrigeration 2017,
//! as a plain Rust library ([`model`]) and an FMI 2.0 co-simulation FMU.

pub mod fmi;
pub mod model;
pub mod variables;
