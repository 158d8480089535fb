//! The FMI 3.0 co-simulation shell on the same core as FMI 2.0: the C types (`types`) and the
//! exported `fmi3…` functions (`abi`). Its description is generated from the FMI 2 one
//! (`stirling.fmi3`), whose value references it maps back ([`abi::to_fmi2`]).

pub mod abi;
#[cfg(test)]
mod conformance;
#[cfg(test)]
mod tests;
pub mod types;
