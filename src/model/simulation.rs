//! Time marching of the model for the FMU: the shaft turns along the actual crank-angle path of
//! each step, the instantaneous quantities are integrated at the substep grid, and revolutions
//! are closed into cycle averages.

use super::outputs::Outputs;
use super::params::{Inputs, ParameterError, Parameters};
use serde::{Deserialize, Serialize};
use std::fmt;

/// Why the model refused.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// An invalid parameter or input.
    Parameter(ParameterError),
    /// A step that cannot be taken.
    Step(String),
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Parameter(e) => e.fmt(f),
            ModelError::Step(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for ModelError {}

impl From<ParameterError> for ModelError {
    fn from(e: ParameterError) -> Self {
        ModelError::Parameter(e)
    }
}

/// A running simulation.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Simulation {
    parameters: Parameters,
    inputs: Inputs,
    time: f64,
    outputs: Outputs,
}

impl Simulation {
    /// Validates the parameters and inputs and starts at `start_time` [s].
    pub fn new(
        parameters: Parameters,
        inputs: Inputs,
        start_time: f64,
    ) -> Result<Simulation, ModelError> {
        let _ = (parameters, inputs, start_time);
        todo!("being written")
    }

    /// The parameters.
    pub fn parameters(&self) -> &Parameters {
        &self.parameters
    }

    /// The inputs in force.
    pub fn inputs(&self) -> &Inputs {
        &self.inputs
    }

    /// Sets the inputs for the next step; refused (and nothing changed) when invalid.
    pub fn set_inputs(&mut self, inputs: Inputs) -> Result<(), ModelError> {
        let _ = inputs;
        todo!("being written")
    }

    /// Advances by `h` [s] (> 0) with the inputs in force.
    pub fn step(&mut self, h: f64) -> Result<(), ModelError> {
        let _ = h;
        todo!("being written")
    }

    /// Current time [s].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The outputs at the current time.
    pub fn outputs(&self) -> &Outputs {
        &self.outputs
    }

    /// Warnings raised since the last call (an operating point outside a correlation's range);
    /// each reason is raised once per simulation.
    pub fn take_warnings(&mut self) -> Vec<String> {
        Vec::new()
    }
}
