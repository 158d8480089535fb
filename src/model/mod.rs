//! The physics: plain, safe Rust with no FFI. SI units everywhere.

pub mod gas;
