//! The electrical drive (model reference §15): the brushless DC motor that turns the shaft
//! ([`motor`]) and the electronics that feed it from the bus ([`electronics`]). Opt-in
//! (`drive.model = bldc`); with `none` nothing here is evaluated and every drive output is 0.
//!
//! The motor holds the speed, so it supplies the shaft torque T(θ) the cycle computes, whose
//! ripple over a revolution the current follows: the mean copper loss is R·mean(i²), not
//! R·mean(i)². The large-flywheel option takes the current from the mean torque instead
//! (mean(i²) = mean(i)²).
//!
//! The budget of a revolution, in its means (each term a `cycle.*` output):
//!
//! - motor input = P_shaft + P_core + P_copper, with P_shaft the cycle's input power P_in
//!   (eq. 10), P_core = T_core ω, P_copper = R mean(i²);
//! - bus power = motor input + P_electronics, with P_electronics = a + b mean|i| + c mean(i²),
//!   plus, when regenerated power is dissipated, the braking loss mean(max(−v i, 0));
//! - heat rejected in total = the cold head's P_in + Q_net + the motor's P_core + P_copper + the
//!   electronics' P_electronics = bus power + Q_net;
//! - COP_bus = Q_net / bus power; the bus exergy efficiency = cooling exergy / bus power (the
//!   motor's and the electronics' heat, rejected at T0 = T_hot, carries no exergy).

pub mod electronics;
pub mod motor;
pub mod quantities;

pub use quantities::{DriveLosses, DriveOutputs};

use super::outputs::{CycleAverages, Outputs};
use serde::{Deserialize, Serialize};

/// Which drive turns the shaft (FMU parameter `drive.model`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum DriveModel {
    /// None: the model stops at the shaft (default); every drive output is 0.
    None,
    /// A brushless DC motor with its drive electronics.
    Bldc,
}

/// What the converter does with the power the motor generates when the gas drives the shaft
/// (FMU parameter `drive.regeneration`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Regeneration {
    /// Returned to the bus (a four-quadrant converter): the bus power dips below 0 over that part.
    Returned,
    /// Burned in the electronics' brake resistor: counted in `loss.electronics`.
    Dissipated,
}

/// Core (iron) and windage loss of the motor ([`motor::core_torque`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CoreLoss {
    /// Hysteresis coefficient k_h: power k_h |ω| [N m = W/(rad/s)].
    pub hysteresis: f64,
    /// Eddy-current (and windage) coefficient k_ed: power k_ed ω² [N m s = W/(rad/s)²].
    pub eddy: f64,
}

/// Drive electronics' loss a + b |i| + c i² ([`electronics::converter_loss`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Electronics {
    /// Standby loss a \[W\].
    pub standby: f64,
    /// Loss per ampere of motor current b \[W/A\].
    pub proportional: f64,
    /// Resistive loss coefficient c [W/A² = Ω].
    pub resistive: f64,
}

/// The drive's parameters (FMU parameters `drive.*`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Drive {
    /// None or a BLDC motor.
    pub model: DriveModel,
    /// Torque constant k_t = back-EMF constant k_e [N m/A = V s/rad].
    pub torque_constant: f64,
    /// Winding resistance R₂₀ at 293.15 K \[Ω\] (line to line as the DC side sees it).
    pub resistance: f64,
    /// Temperature coefficient α of the winding resistance \[1/K\] (copper: 3.93e-3).
    pub resistance_temperature_coefficient: f64,
    /// Winding temperature \[K\]; 0: at `T_hot`.
    pub winding_temperature: f64,
    /// Core and windage loss.
    pub core: CoreLoss,
    /// Drive electronics' loss.
    pub electronics: Electronics,
    /// Large-flywheel limit: the current follows the revolution's mean torque, not T(θ).
    pub flywheel: bool,
    /// Regenerated power returned to the bus or dissipated.
    pub regeneration: Regeneration,
}

/// The shaft torque over one revolution of the crank-angle grid, less its mean [N m]: what the
/// motor current follows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TorqueRipple {
    /// T(θ_k) − mean(T) at the grid points θ_k = k 2π/n [N m].
    pub samples: Vec<f64>,
}

impl TorqueRipple {
    /// The ripple of the torque samples `torque` [N m] of one revolution on a uniform grid (a
    /// periodic trapezoid is the plain mean of the points).
    pub fn new(torque: impl Iterator<Item = f64>) -> TorqueRipple {
        let mut samples: Vec<f64> = torque.collect();
        let n = samples.len().max(1) as f64;
        let mean = samples.iter().sum::<f64>() / n;
        samples.iter_mut().for_each(|t| *t -= mean);
        TorqueRipple { samples }
    }
}

/// The electrical operating point of the drive at one shaft torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrivePoint {
    pub current: f64,
    pub voltage: f64,
    /// Electrical input of the motor v i \[W\].
    pub motor_power: f64,
    pub loss: DriveLosses,
    /// Power drawn from the bus \[W\].
    pub bus_power: f64,
}

impl Drive {
    /// Winding resistance at `t_hot` \[K\] or at `winding_temperature` when that is set \[Ω\].
    pub fn resistance_at(&self, t_hot: f64) -> f64 {
        let t = if self.winding_temperature > 0.0 {
            self.winding_temperature
        } else {
            t_hot
        };
        motor::winding_resistance(self.resistance, self.resistance_temperature_coefficient, t)
    }

    /// The drive delivering `torque` [N m] at `omega` [rad/s] with winding resistance
    /// `resistance` \[Ω\].
    pub fn point(&self, torque: f64, omega: f64, resistance: f64) -> DrivePoint {
        let core_torque = motor::core_torque(self.core.hysteresis, self.core.eddy, omega);
        let i = motor::current(torque, core_torque, self.torque_constant);
        let v = motor::voltage(self.torque_constant, omega, resistance, i);
        let motor_power = v * i;
        let e = &self.electronics;
        let braking = match self.regeneration {
            Regeneration::Returned => 0.0,
            Regeneration::Dissipated => electronics::braking_loss(motor_power),
        };
        let loss = DriveLosses {
            copper: motor::copper_loss(resistance, i),
            core: core_torque * omega,
            electronics: electronics::converter_loss(e.standby, e.proportional, e.resistive, i)
                + braking,
        };
        DrivePoint {
            current: i,
            voltage: v,
            motor_power,
            bus_power: motor_power + loss.electronics,
            loss,
        }
    }

    /// Fills the drive's instantaneous and cycle outputs of `o` (at the inputs `omega` [rad/s],
    /// `t_hot` \[K\], with the cold end's Carnot factor T0/T_c − 1 `carnot_factor` \[1\]) from
    /// the ripple of the revolution.
    pub fn apply(
        &self,
        o: &mut Outputs,
        ripple: &TorqueRipple,
        omega: f64,
        t_hot: f64,
        carnot_factor: f64,
    ) {
        let r = self.resistance_at(t_hot);
        // The revolution's mean torque: P_in/ω turning, the holding torque at rest.
        let mean_torque = if omega != 0.0 {
            o.cycle.input_power / omega
        } else {
            o.shaft_torque
        };
        let torque = if self.flywheel {
            mean_torque
        } else {
            o.shaft_torque
        };
        let now = self.point(torque, omega, r);
        o.drive = DriveOutputs {
            current: now.current,
            voltage: now.voltage,
            bus_power: now.bus_power,
            loss: now.loss,
        };
        self.apply_cycle(&mut o.cycle, ripple, mean_torque, omega, r, carnot_factor);
    }

    /// The cycle means of the drive (module doc) into `c`.
    fn apply_cycle(
        &self,
        c: &mut CycleAverages,
        ripple: &TorqueRipple,
        mean_torque: f64,
        omega: f64,
        resistance: f64,
        carnot_factor: f64,
    ) {
        let flat = self.flywheel || omega == 0.0 || ripple.samples.is_empty();
        let (mut abs_i, mut i2, mut braking, mut mean_i) = (0.0, 0.0, 0.0, 0.0);
        let mut add = |ripple: f64| {
            let p = self.point(mean_torque + ripple, omega, resistance);
            mean_i += p.current;
            abs_i += p.current.abs();
            i2 += p.current * p.current;
            if self.regeneration == Regeneration::Dissipated {
                braking += electronics::braking_loss(p.motor_power);
            }
        };
        let n = if flat {
            add(0.0);
            1.0
        } else {
            ripple.samples.iter().for_each(|&x| add(x));
            ripple.samples.len() as f64
        };
        let (mean_i, abs_i, i2, braking) = (mean_i / n, abs_i / n, i2 / n, braking / n);
        let e = &self.electronics;
        let loss = DriveLosses {
            copper: resistance * i2,
            core: motor::core_torque(self.core.hysteresis, self.core.eddy, omega) * omega,
            electronics: e.standby + e.proportional * abs_i + e.resistive * i2 + braking,
        };
        let bus_power = c.input_power + loss.total();
        let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { 0.0 };
        c.drive_loss = loss;
        c.bus_power = bus_power;
        c.motor_heat = loss.copper + loss.core;
        c.electronics_heat = loss.electronics;
        c.heat_rejected_total = c.heat_rejected + loss.total();
        c.COP_bus = ratio(c.net_cooling_power, bus_power);
        c.exergy_efficiency_bus = ratio(c.net_cooling_power * carnot_factor, bus_power);
        c.current_mean = mean_i;
        c.current_rms = i2.sqrt();
    }
}

#[cfg(test)]
mod tests;
