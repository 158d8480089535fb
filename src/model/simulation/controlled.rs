//! The regulating modes on top of the simulation ([`crate::model::control`]): a step of a
//! controlled simulation is a sequence of steps at constant speed between the control instants
//! t₀ + k Δ that fall inside it; at each instant the controller sets the speed from the inputs
//! of the step. With `control.mode = speed` nothing here runs.

use super::electrical::steady_cycle_with_drive;
use super::march::steady_cycle;
use super::{ModelError, Simulation};
use crate::model::control::{self, ControlMode};
use crate::model::envelope::NoticeKind;
use crate::model::params::Inputs;

impl Simulation {
    /// Whether a regulating mode sets the speed.
    pub(super) fn controlled(&self) -> bool {
        self.state.parameters.control.mode != ControlMode::Speed
    }

    /// [`Simulation::advance`] in a regulating mode: `inputs.speed` is ignored (a notice the
    /// first time it differs from its value at the start).
    pub(super) fn advance_controlled(&mut self, inputs: Inputs, h: f64) -> Result<(), ModelError> {
        inputs.validate()?;
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::Step(format!(
                "step size {h} s is invalid: allowed a finite value > 0"
            )));
        }
        if inputs.speed.to_bits() != self.state.control.start_input.to_bits() {
            let mode = self.state.parameters.control.mode;
            self.state.notice(NoticeKind::SpeedIgnored, || format!(
                "the speed input is ignored with control.mode = {}: the controller sets the speed (output speed_command); set control.mode = speed to drive it",
                match mode { ControlMode::ColdTemperature => "cold_temperature", _ => "bus_power" }
            ));
        }
        let c = self.state.parameters.control;
        let end = self.state.time + h;
        // Control instants within this of a step's end fall on it (the time's round-off).
        let slack = 1e-9 * c.period;
        loop {
            if self.state.time >= self.state.control.next_update(&c) - slack {
                self.update_command(&inputs)?;
            }
            let next = self.state.control.next_update(&c);
            let until = if next < end - slack { next } else { end };
            let mut at = inputs;
            at.speed = self.state.control.speed;
            self.set_inputs(at)?;
            self.step(until - self.state.time)?;
            if until == end {
                return Ok(());
            }
        }
    }

    /// One control instant: the PI update from T_cold − T_setpoint, or the bus-power solve.
    fn update_command(&mut self, inputs: &Inputs) -> Result<(), ModelError> {
        let c = self.state.parameters.control;
        match c.mode {
            ControlMode::Speed => Ok(()),
            ControlMode::ColdTemperature => {
                self.state
                    .control
                    .update_pi(&c, inputs.T_cold - inputs.T_setpoint);
                Ok(())
            }
            ControlMode::BusPower => {
                let guess = self.state.control.speed;
                let (speed, saturated) =
                    control::solve_speed(&c, inputs.bus_power_demand, guess, |omega| {
                        let mut at = *inputs;
                        at.speed = omega;
                        self.steady_bus_power(&at)
                    })?;
                self.state.control.set_solved(speed, saturated);
                Ok(())
            }
        }
    }

    /// The steady cycle's mean bus power at `inputs` \[W\] (what `cycle_average` shows).
    pub fn steady_bus_power(&self, inputs: &Inputs) -> Result<f64, ModelError> {
        let constants = self.model.cycle_constants(*inputs)?;
        let (_, averages, _) = steady_cycle(&self.model, &constants);
        Ok(steady_cycle_with_drive(&self.model, &constants, averages).bus_power)
    }
}
