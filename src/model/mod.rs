//! The physics: plain, safe Rust with no FFI. SI units everywhere.
//!
//! - [`gas`]: working gases; [`kinematics`]: volumes; [`cycle`]: the isothermal cycle and every
//!   instantaneous quantity; [`losses`]: one file per loss; [`balance`]: energy and exergy;
//!   [`drive`]: the motor and electronics that turn the shaft from the bus; [`control`]: what
//!   sets the speed; [`cold_head`]: the lumped cold-tip node and its materials; [`lanes`]: the
//!   equations evaluated for one point or two side by side;
//!   [`simulation`]: time marching for the FMU. The `.ssv` machines are read by
//!   `crate::presets`, outside this module: the model knows nothing of the FMU.

pub mod balance;
pub mod cold_head;
pub mod control;
pub mod cycle;
pub mod drive;
pub mod envelope;
pub mod gas;
pub mod geometry;
pub mod kinematics;
pub mod lanes;
pub mod losses;
pub mod outputs;
pub mod params;
pub mod simulation;
