//! One file per loss mechanism of the paper (model reference §8). Each is a plain function of the
//! quantities it needs, in SI units; the cycle decides where they are evaluated.

pub mod conduction;
pub mod finite_speed;
pub mod hysteresis;
pub mod mechanical_friction;
pub mod pump;
pub mod regenerator_flow;
pub mod regenerator_thermal;
pub mod shuttle;
pub mod tube_flow;
