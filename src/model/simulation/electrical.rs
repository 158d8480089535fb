//! The electrical drive on top of the simulation ([`crate::model::drive`]): the drive reads the
//! shaft torque the cycle gives and adds its own quantities, so that with `drive.model = none`
//! nothing here runs and every other output is unchanged.
//!
//! - The drive is evaluated where the cycle is: at the ends of every marched segment, so that
//!   `energy.bus`, `energy.motor_heat` and `energy.electronics_heat` are the trapezoids of
//!   `drive.bus_power` and the drive's losses on the crank-angle grid, exact within a
//!   revolution as over many; whole revolutions from the cache add the steady revolution's
//!   integrals (its `DriveTable`), and `cycle_average` the trapezoid of the cycle means.
//! - The cycle means (`cycle.bus_power`, `cycle.current_rms`, …) are those of the revolution the
//!   other `cycle.*` outputs come from: the last completed one, or in `cycle_average` the steady
//!   one at the inputs in force.
//! - The torque the current follows with the large flywheel is the mean of the steady
//!   revolution at the inputs in force.
//! - The winding's node, when it has one, moves at the end of each step with the step's mean
//!   motor heat; its resistance holds over a step.

use super::march::{CompensatedSum, GridSums, RevolutionIntegral};
use super::Simulation;
use crate::model::balance;
use crate::model::control::{ControlLimit, SupplyBound};
use crate::model::cycle::{CycleConstants, Model, Rates};
use crate::model::drive::{motor, Drive, DriveIntegrals, DriveModel, DrivePoint, TorqueRipple};
use crate::model::outputs::CycleAverages;
use crate::model::params::Inputs;
use serde::{Deserialize, Serialize};

/// The drive's part of the state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct DriveState {
    /// Energy drawn from the bus, the motor's heat and the electronics' since the start \[J\].
    bus: CompensatedSum,
    motor_heat: CompensatedSum,
    electronics_heat: CompensatedSum,
    /// The drive's integrals over the revolution under way.
    pub revolution: DriveIntegrals,
    /// The winding's temperature \[K\] (its node's state; without a node the temperature its
    /// resistance is taken at when the drive started).
    pub winding_temperature: f64,
}

/// The drive's running totals \[J\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct DriveTotals {
    pub bus: f64,
    pub motor_heat: f64,
    pub electronics_heat: f64,
}

impl DriveState {
    pub fn new(drive: &Drive, t_hot: f64) -> DriveState {
        DriveState {
            winding_temperature: drive.start_winding_temperature(t_hot),
            ..DriveState::default()
        }
    }

    /// The trapezoid between two drive points `dt` \[s\] apart, into the totals and the
    /// revolution.
    #[inline]
    pub fn add_segment(&mut self, a: &DrivePoint, b: &DrivePoint, dt: f64) {
        let mut d = DriveIntegrals::default();
        d.add_trapezoid(a, b, dt);
        self.add_part(&d);
    }

    /// A part of the revolution under way: its integrals into the totals and the revolution.
    pub fn add_part(&mut self, d: &DriveIntegrals) {
        self.add_span(d);
        accumulate(&mut self.revolution, d);
    }

    /// `k` times a revolution's integrals into the totals.
    fn add_revolutions(&mut self, k: f64, d: &DriveIntegrals) {
        let exact = |sum| CompensatedSum {
            sum,
            compensation: 0.0,
        };
        self.bus.add_multiple(k, &exact(d.bus));
        self.motor_heat.add_multiple(k, &exact(d.motor_heat()));
        self.electronics_heat.add_multiple(k, &exact(d.electronics));
    }

    /// A span's integrals into the totals (not the revolution).
    pub fn add_span(&mut self, d: &DriveIntegrals) {
        self.bus.add(d.bus);
        self.motor_heat.add(d.motor_heat());
        self.electronics_heat.add(d.electronics);
    }

    pub fn totals(&self) -> DriveTotals {
        DriveTotals {
            bus: self.bus.value(),
            motor_heat: self.motor_heat.value(),
            electronics_heat: self.electronics_heat.value(),
        }
    }

    /// The drive's numbers finite and the winding's temperature positive (restored states).
    pub fn check(&self, drive: &Drive) -> Result<(), String> {
        let sums = [self.bus, self.motor_heat, self.electronics_heat];
        let finite = sums
            .iter()
            .all(|s| s.sum.is_finite() && s.compensation.is_finite());
        if !finite || !self.revolution.all_finite() {
            return Err("the drive's energy totals are not finite".into());
        }
        let t = self.winding_temperature;
        if drive.model == DriveModel::Bldc && !(t.is_finite() && t > 0.0 && t <= 1e4) {
            return Err(format!(
                "the winding temperature {t} K is not a temperature (finite, in (0, 1e4] K)"
            ));
        }
        Ok(())
    }
}

fn accumulate(total: &mut DriveIntegrals, d: &DriveIntegrals) {
    total.duration += d.duration;
    total.bus += d.bus;
    total.copper += d.copper;
    total.core += d.core;
    total.electronics += d.electronics;
    total.charge += d.charge;
    total.charge_squared += d.charge_squared;
}

/// The drive at one operating point and winding resistance (derived, rebuilt when either
/// changes): the torque of the steady revolution and that revolution's integrals.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct DriveTable {
    operating_point: Inputs,
    resistance: f64,
    pub ripple: TorqueRipple,
    /// The ripple's largest torque [N m] (read at every control instant for the supply bound).
    peak: f64,
    /// The revolution's mean loss torque over the speed [N m/(rad/s)] (0 at rest).
    loss_slope: f64,
    /// The steady revolution's integrals (at rest: one second held).
    pub revolution: DriveIntegrals,
}

impl DriveTable {
    fn new(model: &Model, constants: &CycleConstants, resistance: f64) -> DriveTable {
        DriveTable::with_rate_sums(model, constants, resistance, |_| {})
    }

    /// [`DriveTable::new`], handing each grid point's integrands to `rates` on the way (one
    /// pass for the table and the revolution's integrals).
    pub(super) fn with_rate_sums(
        model: &Model,
        constants: &CycleConstants,
        resistance: f64,
        mut rates: impl FnMut(&Rates),
    ) -> DriveTable {
        let drive = &model.parameters.drive;
        let op = constants.operating_point;
        let n = model.substeps();
        let mut loss_work = 0.0;
        // The integrands alone (what the table reads: the loss and the shaft torque), as the
        // instants have them.
        let ripple = TorqueRipple::new((0..n).map(|k| {
            let r = model.rates_on_grid(constants, k);
            loss_work += r.loss.work();
            rates(&r);
            r.shaft_torque
        }));
        let loss_slope = if op.speed != 0.0 {
            loss_work / n as f64 / (op.speed * op.speed)
        } else {
            0.0
        };
        let revolution = if op.speed != 0.0 {
            drive.steady_revolution(&ripple, op.speed, resistance)
        } else {
            DriveIntegrals::default()
        };
        DriveTable {
            operating_point: op,
            resistance,
            peak: ripple.peak(),
            ripple,
            loss_slope,
            revolution,
        }
    }

    /// The winding resistance the table is for \[Ω\].
    pub(super) fn resistance(&self) -> f64 {
        self.resistance
    }

    pub(super) fn is_for(&self, op: &Inputs, resistance: f64) -> bool {
        self.operating_point.same_operating_point(op) && self.resistance == resistance
    }

    /// The drive delivering the shaft torque `shaft_torque` [N m] (the mean with the flywheel).
    #[inline]
    pub fn point(&self, drive: &Drive, shaft_torque: f64) -> DrivePoint {
        let omega = self.operating_point.speed;
        drive.point(
            drive.motor_torque(shaft_torque, self.ripple.mean),
            omega,
            self.resistance,
        )
    }

    /// The highest speed the supply drives at this operating point.
    pub fn supply(&self, drive: &Drive) -> SupplyBound {
        let peak = if drive.flywheel {
            self.ripple.mean
        } else {
            self.peak
        };
        let speed = self.operating_point.speed;
        drive.supply_speed(peak, speed, self.loss_slope, self.resistance)
    }
}

impl super::State {
    /// The drive's cycle means of the revolution just closed into the averages.
    pub(super) fn drive_means(&mut self) {
        let drive = &self.parameters.drive;
        if drive.model == DriveModel::None {
            return;
        }
        let carnot_factor = balance::reference_temperature(&self.parameters, &self.inputs)
            / self.inputs.T_cold
            - 1.0;
        drive.cycle_means(&mut self.averages, &self.drive.revolution, carnot_factor);
    }
}

impl Simulation {
    fn has_drive(&self) -> bool {
        self.state.parameters.drive.model == DriveModel::Bldc
    }

    /// The winding's resistance now \[Ω\]: at its node's temperature, or at
    /// `drive.winding_temperature` (`T_hot` when 0).
    pub(super) fn winding_resistance(&self) -> f64 {
        self.state
            .parameters
            .drive
            .resistance_at_winding(self.winding_temperature())
    }

    /// The winding's temperature now \[K\].
    fn winding_temperature(&self) -> f64 {
        let drive = &self.state.parameters.drive;
        if drive.has_winding_node() {
            self.state.drive.winding_temperature
        } else {
            drive.start_winding_temperature(self.state.inputs.T_hot)
        }
    }

    /// Builds the drive's table for the operating point and resistance in force (with a drive).
    pub(super) fn ensure_drive_table(&mut self) {
        if !self.has_drive() {
            return;
        }
        let resistance = self.winding_resistance();
        let op = self.constants.operating_point;
        if !matches!(&self.drive_table, Some(t) if t.is_for(&op, resistance)) {
            let table = match self.regulation.take_table(&op, resistance) {
                Some(t) => t,
                None => self.drive_table_in_one_pass(resistance),
            };
            self.drive_table = Some(table);
            self.check_supply();
        }
    }

    /// The table (with a drive), built if needed.
    pub(super) fn drive_table(&mut self) -> Option<&DriveTable> {
        self.ensure_drive_table();
        self.drive_table.as_ref()
    }

    /// At the start: the drive's means of the steady cycle the averages start from.
    pub(super) fn start_drive(&mut self) {
        if self.drive_table().is_some() {
            self.steady_drive_means();
            self.refresh_outputs();
        }
    }

    /// The averages' drive terms from the steady revolution at the inputs in force (at rest,
    /// from the torque held).
    pub(super) fn steady_drive_means(&mut self) {
        let (turning, torque) = (self.state.inputs.speed != 0.0, self.instant.shaft_torque);
        let d = self.state.parameters.drive;
        let Some(t) = self.drive_table() else {
            return;
        };
        let revolution = if turning {
            t.revolution
        } else {
            d.at_rest(torque, t.resistance, 1.0)
        };
        self.state.drive.revolution = revolution;
        self.state.drive_means();
        self.state.drive.revolution = Default::default();
    }

    /// The drive holding `torque` [N m] at rest for `h` \[s\] (None without a drive).
    pub(super) fn drive_at_rest(&mut self, torque: f64, h: f64) -> Option<DriveIntegrals> {
        let d = self.state.parameters.drive;
        self.drive_table()
            .map(|t| d.at_rest(torque, t.resistance, h))
    }

    /// `count` whole revolutions from the cache: the drive's totals, and the revolution the
    /// averages close on.
    pub(super) fn skip_drive_revolutions(&mut self, count: i64) {
        if let Some(t) = self.drive_table() {
            let r = t.revolution;
            self.state.drive.add_revolutions(count as f64, &r);
            self.state.drive.revolution = r;
        }
    }

    /// A `cycle_average` step of `h` \[s\] whose averages were `before`: the drive's totals grow
    /// by the trapezoid of its cycle means (by the means in force without `before`).
    pub(super) fn average_drive_step(&mut self, before: Option<CycleAverages>, h: f64) {
        if !self.has_drive() {
            return;
        }
        self.steady_drive_means();
        let after = self.state.averages;
        let before = &before.unwrap_or(after);
        let mean = |a: f64, b: f64| 0.5 * h * (a + b);
        let d = DriveIntegrals {
            duration: h,
            bus: mean(before.bus_power, after.bus_power),
            copper: mean(before.drive_loss.copper, after.drive_loss.copper),
            core: mean(before.drive_loss.core, after.drive_loss.core),
            electronics: mean(before.electronics_heat, after.electronics_heat),
            charge: 0.0,
            charge_squared: 0.0,
        };
        self.state.drive.add_span(&d);
    }

    /// After a step of `h` \[s\] that began with the drive's totals `before`: the winding's node
    /// moves with the step's mean motor heat.
    pub(super) fn after_drive_step(&mut self, before: &DriveTotals, h: f64) {
        let d = self.state.parameters.drive;
        if !d.has_winding_node() {
            return;
        }
        let heat = (self.state.drive.totals().motor_heat - before.motor_heat) / h;
        let w = &mut self.state.drive.winding_temperature;
        *w = motor::winding_node(
            *w,
            heat,
            self.state.inputs.T_hot,
            d.winding.thermal_resistance,
            d.winding.heat_capacity,
            h,
        );
    }

    /// Fills the drive's instantaneous outputs (nothing without a drive).
    pub(super) fn apply_drive(&mut self) {
        let torque = self.outputs.shaft_torque;
        let omega = self.state.inputs.speed;
        let winding = self.winding_temperature();
        let d = self.state.parameters.drive;
        let Some(t) = self.drive_table() else {
            return;
        };
        let mut drive = d.outputs_at(torque, &t.ripple, omega, t.resistance);
        drive.winding.temperature = winding;
        self.outputs.drive = drive;
    }

    /// The supply bound at the operating point in force (None without a drive).
    pub(super) fn supply_bound(&mut self) -> Option<SupplyBound> {
        let d = self.state.parameters.drive;
        self.drive_table().map(|t| t.supply(&d))
    }

    /// In `speed` mode, whether the supply drives the speed input: `control.limit` names the
    /// limit it passes, with a notice the first time.
    fn check_supply(&mut self) {
        if self.controlled() {
            return;
        }
        let d = self.state.parameters.drive;
        let Some(t) = self.drive_table.as_ref() else {
            return;
        };
        let omega = self.state.inputs.speed.abs();
        let bound = t.supply(&d);
        let peak = t.point(&d, t.ripple.peak());
        let limit = if omega > bound.speed {
            bound.limit
        } else {
            ControlLimit::None
        };
        self.state.control.limit = limit;
        if limit != ControlLimit::None {
            let needed = d.needed_voltage(&peak);
            self.state.notice(super::controlled::limit_notice(limit), || match limit {
                ControlLimit::Current => format!(
                    "the speed input {omega} rad/s needs a peak motor current of {:.4} A, above drive.current_limit = {} A: the supply cannot drive it (control.limit = current)",
                    peak.current, d.current_limit
                ),
                _ => format!(
                    "the speed input {omega} rad/s needs {needed:.4} V at the peak current (back-EMF, winding and converter drops), above drive.bus_voltage = {} V: the supply drives at most {:.4} rad/s (control.limit = voltage)",
                    d.bus_voltage, bound.speed
                ),
            });
        }
    }
}

impl Simulation {
    /// The steady cycle's mean bus power at `inputs` \[W\] with the winding as it is now (what
    /// `cycle_average` shows; what the bus-power mode solves on).
    pub fn steady_bus_power(
        &self,
        inputs: &Inputs,
    ) -> Result<f64, crate::model::simulation::ModelError> {
        let constants = self.model.cycle_constants(*inputs)?;
        let (_, averages, _) = super::march::steady_cycle(&self.model, &constants);
        let resistance = self.winding_resistance();
        Ok(with_drive(&self.model, &constants, averages, resistance).bus_power)
    }
}

/// A steady cycle evaluated for the bus-power solve ([`Simulation::steady_point`]): the cycle
/// constants (and grid sums) a later `set_inputs` at that operating point would build, and the
/// drive table [`Simulation::ensure_drive_table`] would build, so that the speed the solve
/// settles on is not built a second time.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct SteadyPoint {
    pub constants: CycleConstants,
    /// [`Model::grid_rate_sums`] at the constants, bit for bit.
    pub sums: Option<Rates>,
    pub table: Option<DriveTable>,
    /// The integrands at the grid points, when asked for: the span table's
    /// ([`Simulation::ensure_span_table`]), bit for bit.
    pub rates: Option<Vec<Rates>>,
    /// The steady cycle's mean bus power \[W\].
    pub bus_power: f64,
}

impl Simulation {
    /// [`Simulation::steady_bus_power`] in one pass over the grid (the drive's table and the
    /// revolution's integrals from the same instants; the same sums in another order, so equal
    /// to round-off), keeping what it built, with the grid's integrands if `keep_rates`. At
    /// rest, the full evaluation.
    pub(super) fn steady_point(
        &self,
        inputs: &Inputs,
        keep_rates: bool,
    ) -> Result<SteadyPoint, super::ModelError> {
        let (constants, sums) = self.model.cycle_constants_and_sums(*inputs)?;
        let resistance = self.winding_resistance();
        if inputs.speed == 0.0 {
            let bus_power = self.steady_bus_power(inputs)?;
            return Ok(SteadyPoint {
                constants,
                sums,
                table: None,
                rates: None,
                bus_power,
            });
        }
        let constant = constants.constant_loss;
        let mut grid = GridSums::default();
        let mut rates = Vec::with_capacity(if keep_rates { constants.substeps } else { 0 });
        let table = DriveTable::with_rate_sums(&self.model, &constants, resistance, |r| {
            grid.add(r, &constant);
            if keep_rates {
                rates.push(*r);
            }
        });
        let total = grid.finish(&constant, self.model.substeps());
        debug_assert!(sums.is_none_or(|s| s == total));
        let energies = RevolutionIntegral::from_rate_sums(&constants, &total).energies;
        let p = &self.model.parameters;
        let averages = balance::averages(&energies, p, inputs).0;
        let bus_power = drive_means_of(p, &constants, averages, &table.revolution).bus_power;
        Ok(SteadyPoint {
            constants,
            sums: Some(total),
            table: Some(table),
            rates: keep_rates.then_some(rates),
            bus_power,
        })
    }
}

/// `averages` with the drive's cycle means of the steady revolution `revolution` added.
fn drive_means_of(
    p: &crate::model::params::Parameters,
    constants: &CycleConstants,
    averages: CycleAverages,
    revolution: &DriveIntegrals,
) -> CycleAverages {
    let op = &constants.operating_point;
    let carnot_factor = balance::reference_temperature(p, op) / op.T_cold - 1.0;
    let mut cycle = averages;
    p.drive.cycle_means(&mut cycle, revolution, carnot_factor);
    cycle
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
    let resistance = p.drive.resistance_at(constants.operating_point.T_hot);
    with_drive(model, constants, averages, resistance)
}

/// [`steady_cycle_with_drive`] with the winding resistance `resistance` \[Ω\].
fn with_drive(
    model: &Model,
    constants: &CycleConstants,
    averages: CycleAverages,
    resistance: f64,
) -> CycleAverages {
    let p = &model.parameters;
    let op = &constants.operating_point;
    let table = DriveTable::new(model, constants, resistance);
    let revolution = if op.speed != 0.0 {
        table.revolution
    } else {
        let torque = model.instant(constants, op.crank_angle).shaft_torque;
        p.drive.at_rest(torque, resistance, 1.0)
    };
    drive_means_of(p, constants, averages, &revolution)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::TimeResolution;

    /// The solve's one-pass steady cycle is bit for bit the full evaluation, for every preset,
    /// from the lowest speed to the highest and hotter and colder than the preset.
    #[test]
    fn the_one_pass_steady_cycle_is_the_full_one() {
        use crate::model::params::{FiniteSpeedMode, RegeneratorFlowMode};
        let modes = [
            (RegeneratorFlowMode::Max, FiniteSpeedMode::Instant),
            (RegeneratorFlowMode::Instant, FiniteSpeedMode::Mean),
        ];
        for ((name, _), (regenerator, finite_speed)) in crate::presets::BUILT_IN
            .iter()
            .flat_map(|n| modes.iter().map(move |m| (n, *m)))
        {
            let preset = crate::presets::built_in(name).unwrap();
            let mut p = preset.parameters;
            p.drive.model = DriveModel::Bldc;
            p.time_resolution = TimeResolution::CycleAverage;
            p.options.regenerator_flow_mode = regenerator;
            p.options.finite_speed_mode = finite_speed;
            let s = Simulation::new(p, preset.inputs, 0.0).unwrap();
            for speed in [30.0, 188.0, 300.0, 450.0] {
                for t_cold in [40.0, preset.inputs.T_cold, 150.0] {
                    let mut at = preset.inputs;
                    (at.speed, at.T_cold) = (speed, t_cold);
                    let full = s.steady_bus_power(&at).unwrap();
                    let point = s.steady_point(&at, true).unwrap();
                    assert_eq!(
                        point.bus_power.to_bits(),
                        full.to_bits(),
                        "{name} at {at:?}"
                    );
                    let (constants, sums) = s.model.cycle_constants_and_sums(at).unwrap();
                    assert_eq!(point.constants, constants);
                    let grid = s.model.grid_rate_sums(&constants);
                    assert_eq!(point.sums, Some(grid), "{name} at {at:?}");
                    assert!(sums.is_none_or(|s| s == grid));
                    let table = DriveTable::new(&s.model, &constants, s.winding_resistance());
                    assert_eq!(point.table, Some(table));
                    let n = constants.substeps;
                    let rates = (0..n).map(|k| s.model.rates_on_grid(&constants, k));
                    assert_eq!(point.rates, Some(rates.collect()), "{name} at {at:?}");
                }
            }
        }
    }

    /// k revolutions added at once are k revolutions added one at a time, to round-off.
    #[test]
    fn revolutions_add_as_their_sum() {
        let r = DriveIntegrals {
            duration: 0.03,
            bus: 0.1,
            copper: 0.01,
            core: 0.002,
            electronics: 0.03,
            charge: 0.01,
            charge_squared: 0.02,
        };
        let (mut once, mut each) = (DriveState::default(), DriveState::default());
        once.add_revolutions(1000.0, &r);
        for _ in 0..1000 {
            each.add_span(&r);
        }
        let (a, b) = (once.totals(), each.totals());
        assert!((a.bus / b.bus - 1.0).abs() < 1e-15);
        assert!((a.motor_heat / b.motor_heat - 1.0).abs() < 1e-15);
    }
}
