//! stirling-fmu: the isothermal (second-order) Stirling cryocooler model with losses of
//! Li & Grosu, "Parameter effect analysis for a Stirling cryocooler", Int. J. Refrigeration 2017,
//! as a plain Rust library ([`model`]) and an FMI 2.0 and FMI 3.0 co-simulation FMU ([`fmi`]).
//!
//! The steady cycle of a preset (the README's example):
//!
//! ```
//! use stirling_fmu::model::{cycle::Model, simulation::steady_cycle};
//! use stirling_fmu::presets;
//!
//! let preset = presets::built_in("omega").unwrap();
//! let model = Model::new(preset.parameters)?;
//! let constants = model.cycle_constants(preset.inputs)?;
//! let (_, averages, balance) = steady_cycle(&model, &constants);
//! println!("{} W in, {} W of cooling", averages.input_power, averages.net_cooling_power);
//! assert!((averages.input_power - 1.358).abs() < 0.01);
//! assert!(balance.energy_residual.abs() < 1e-9);
//! # Ok::<(), stirling_fmu::model::params::ParameterError>(())
//! ```

#[cfg(feature = "calibration")]
pub mod calibration;
pub mod fmi;
pub mod model;
pub mod presets;
pub mod variables;
