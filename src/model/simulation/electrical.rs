//! The electrical drive on top of the simulation ([`crate::model::drive`]): the drive reads the
//! outputs the cycle gives (shaft torque, cycle averages) and adds its own, so that with
//! `drive.model = none` nothing here runs and every other output is unchanged. The torque ripple
//! the current follows is that of the steady revolution at the inputs in force (rebuilt when the
//! operating point changes); the drive's losses are integrated into `energy.bus` at their cycle
//! means, trapezoidal over each step.

use super::Simulation;
use crate::model::balance;
use crate::model::cycle::{CycleConstants, Model};
use crate::model::drive::{DriveModel, TorqueRipple};
use crate::model::outputs::{CycleAverages, Outputs};

impl Simulation {
    fn has_drive(&self) -> bool {
        self.state.parameters.drive.model == DriveModel::Bldc
    }

    /// Fills the drive's outputs (nothing without a drive).
    pub(super) fn apply_drive(&mut self) {
        if !self.has_drive() {
            return;
        }
        let op = self.constants.operating_point;
        let fresh = matches!(&self.drive_ripple, Some((at, _)) if at.same_operating_point(&op));
        if !fresh {
            let n = self.model.substeps();
            let ripple = TorqueRipple::new(
                (0..n).map(|k| self.model.instant_on_grid(&self.constants, k).shaft_torque),
            );
            self.drive_ripple = Some((op, ripple));
        }
        let ripple = &self.drive_ripple.as_ref().expect("built above").1;
        let p = &self.state.parameters;
        let inputs = &self.state.inputs;
        let carnot_factor = balance::reference_temperature(p, inputs) / inputs.T_cold - 1.0;
        p.drive.apply(
            &mut self.outputs,
            ripple,
            inputs.speed,
            inputs.T_hot,
            carnot_factor,
        );
        self.outputs.energy.bus = self.outputs.energy.input + self.state.drive_energy.value();
    }

    /// The drive's mean loss rate shown \[W\] (0 without a drive): read before a step.
    pub(super) fn drive_loss_rate(&self) -> f64 {
        self.outputs.cycle.drive_loss.total()
    }

    /// After a step of `h` \[s\] that began with the drive loss rate `before` \[W\]: the
    /// trapezoid into the total, and `energy.bus`.
    pub(super) fn integrate_drive(&mut self, before: f64, h: f64) {
        if !self.has_drive() {
            return;
        }
        let after = self.drive_loss_rate();
        self.state.drive_energy.add(0.5 * h * (before + after));
        self.outputs.energy.bus = self.outputs.energy.input + self.state.drive_energy.value();
    }
}

/// The averages of a steady cycle (`averages`, at `constants`) with the drive's cycle terms
/// added from the ripple of that cycle: what `cycle_average` shows, what the bus-power mode
/// solves on and what a calibration compares with. Unchanged without a drive.
pub fn steady_cycle_with_drive(
    model: &Model,
    constants: &CycleConstants,
    averages: CycleAverages,
) -> CycleAverages {
    let p = &model.parameters;
    if p.drive.model == DriveModel::None {
        return averages;
    }
    let op = &constants.operating_point;
    let ripple = TorqueRipple::new(
        (0..model.substeps()).map(|k| model.instant_on_grid(constants, k).shaft_torque),
    );
    let carnot_factor = balance::reference_temperature(p, op) / op.T_cold - 1.0;
    let mut o = Outputs {
        cycle: averages,
        ..Outputs::default()
    };
    p.drive
        .apply(&mut o, &ripple, op.speed, op.T_hot, carnot_factor);
    o.cycle
}
