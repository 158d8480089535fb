//! The physics: plain, safe Rust with no FFI. SI units everywhere.

pub mod gas;
pub mod kinematics;
pub mod outputs;
pub mod params;
pub mod presets;
pub mod simulation;
