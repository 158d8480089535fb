//! The physics: plain, safe Rust with no FFI. SI units everywhere.
//!
//! - [`gas`]: working gases; [`kinematics`]: volumes; [`cycle`]: the isothermal cycle and every
//!   instantaneous quantity; [`losses`]: one file per loss; [`balance`]: energy and exergy;
//!   [`simulation`]: time marching for the FMU; [`presets`]: the `.ssv` machines.

pub mod balance;
pub mod cycle;
pub mod envelope;
pub mod gas;
pub mod geometry;
pub mod kinematics;
pub mod losses;
pub mod outputs;
pub mod params;
pub mod presets;
pub mod simulation;
