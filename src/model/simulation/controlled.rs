//! The regulating modes on top of the simulation ([`crate::model::control`]), and the internal
//! grid they share with the lumped cold head ([`super::cold_head`]): a step is a sequence of
//! steps at constant inputs between the instants t₀ + k Δ that fall inside it; at each instant
//! the controller sets the speed from the inputs of the step. With `control.mode = speed` and
//! the cold head's temperature an input, nothing here runs.

use super::electrical::{DriveTable, SteadyPoint};
use super::work::{Work, WorkBound};
use super::{ModelError, Simulation};
use crate::model::control::trend::RootTrend;
use crate::model::control::{self, Control, ControlLimit, ControlMode, Controller};
use crate::model::cycle::{CycleConstants, Rates};
use crate::model::envelope::NoticeKind;
use crate::model::params::{Inputs, TimeResolution};

/// What the regulating modes remember between control instants (derived, not part of the
/// state: a restored state starts without it). Each shortcut gives what the full evaluation
/// gives, to 1e-12 (ten times the bus-power solve's tolerance; tested in
/// tests/regulating_cost.rs with [`Simulation::set_regulation_shortcuts`]).
#[derive(Clone, Debug, Default)]
pub(super) struct Regulation {
    /// Shortcuts off: every instant solves again and builds what it needs (verification only).
    off: bool,
    /// The last bus-power solve: an instant with the same demand, temperatures and winding
    /// resistance has the same root (the guess only picks the path to it).
    solved: Option<Solved>,
    /// The last steady cycle the solve evaluated: its constants and drive table, taken when
    /// the command lands on its speed instead of building them again.
    prepared: Option<SteadyPoint>,
    /// Control instants passed without ending a span ([`Simulation::pass_settled_instants`]).
    passed: u64,
    /// The latest dP/dω [W/(rad/s)] a bus-power solve measured at its root.
    slope: Option<f64>,
    /// Parts that kept the operating point in force ([`Simulation::keep_operating_point`]).
    kept: u64,
    /// The roots and slopes of the solves since the demand, the hot end or the winding
    /// resistance last changed or a root was clipped ([`Simulation::predicted_start`]).
    trend: RootTrend,
    /// Steady cycles the bus-power solves evaluated \[1\] (for the tests and the profile).
    evaluations: u64,
}

/// How close [relative] a part's cold-head temperature and speed must be to the operating point
/// in force for it to be kept: some 450 ulps. A settled node moves by an ulp of its temperature
/// (1.4e-14 K at 80 K) from instant to instant, and its controller's command walks by K_p times
/// that, 2e-14 of itself an instant. The net cooling moves by this bound times
/// |d ln Q/d ln ω| + |d ln Q/d ln T| (1.6 + 0.9 for OMEGA lifting 0.3 W at 80 K): 2.5e-13,
/// within the shortcuts' 1e-12 (measured 2.3e-13; at 3e-14 the command walked out of it in 39 %
/// of the instants, at 1e-13 in 2.3 %).
const KEEP_RELATIVE: f64 = 1e-13;

/// A bus-power solve's inputs and result.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Solved {
    demand: f64,
    t_cold: f64,
    t_hot: f64,
    resistance: f64,
    speed: f64,
    saturated: bool,
}

impl Solved {
    fn is_for(&self, demand: f64, inputs: &Inputs, resistance: f64) -> bool {
        self.t_cold == inputs.T_cold && self.is_near(demand, inputs, resistance)
    }

    /// The same demand, hot end and resistance (the cold end may differ).
    fn is_near(&self, demand: f64, inputs: &Inputs, resistance: f64) -> bool {
        (self.demand, self.t_hot, self.resistance) == (demand, inputs.T_hot, resistance)
    }
}

impl Regulation {
    /// The drive table the last solve built at `op` and `resistance`, if it did.
    pub(super) fn take_table(&mut self, op: &Inputs, resistance: f64) -> Option<DriveTable> {
        let p = self.prepared.as_mut()?;
        match &p.table {
            Some(t) if t.is_for(op, resistance) => p.table.take(),
            _ => None,
        }
    }

    /// The integrands at the grid points the last solve evaluated at `op`, if it kept them.
    pub(super) fn take_rates(&mut self, op: &Inputs) -> Option<Vec<Rates>> {
        let p = self.prepared.as_mut()?;
        match p.constants.operating_point.same_operating_point(op) {
            true => p.rates.take(),
            false => None,
        }
    }
}

impl Simulation {
    /// Whether a regulating mode sets the speed.
    pub(super) fn controlled(&self) -> bool {
        self.state.parameters.control.mode != ControlMode::Speed
    }

    /// Whether a step runs on the internal grid t₀ + kΔ (Δ = `control.period`): in a regulating
    /// mode, or with the lumped cold head.
    pub(super) fn on_grid(&self) -> bool {
        self.controlled() || self.lumped()
    }

    /// [`Simulation::advance`] on the internal grid: a sequence of steps at constant inputs
    /// between the instants t₀ + kΔ inside it. At each instant the cold head's temperature is
    /// held for the interval ahead (with the lumped node) and the controller sets the speed (in
    /// a regulating mode); after each part the node takes what the part did. In a regulating mode
    /// `inputs.speed` is ignored, with the lumped node `inputs.T_cold` (a notice the first time
    /// each differs from its value at the start).
    pub(super) fn advance_on_grid(
        &mut self,
        inputs: Inputs,
        h: f64,
        bound: WorkBound,
    ) -> Result<Work, ModelError> {
        inputs.validate()?;
        if !(h.is_finite() && h > 0.0) {
            return Err(ModelError::Step(format!(
                "step size {h} s is invalid: allowed a finite value > 0"
            )));
        }
        self.notice_ignored_inputs(&inputs);
        let c = self.state.parameters.control;
        let end = self.state.time + h;
        // Instants within this of a step's end fall on it (the time's round-off).
        let slack = 1e-9 * c.period;
        let mut work = Work::default();
        loop {
            let instant = self.state.time >= self.state.control.next_update(&c) - slack;
            if instant && !work.instant_fits(&bound) {
                work.stopped_at = Some(self.state.time);
                return Ok(work);
            }
            if instant {
                work.instants += 1;
                self.hold_cold_head();
            }
            let mut at = inputs;
            at.T_cold = self.held_cold_temperature(&inputs);
            if instant && self.controlled() {
                self.update_command(&at)?;
                self.pass_settled_instants(&at, end - slack);
            } else if instant {
                self.state.control.updates += 1;
            }
            if self.controlled() {
                at.speed = self.state.control.speed;
            }
            self.keep_operating_point(&mut at);
            let next = self.state.control.next_update(&c);
            let until = if next < end - slack { next } else { end };
            let Some((dt, short, substeps)) =
                self.part_fits(&at, until - self.state.time, &work, &bound)
            else {
                work.stopped_at = Some(self.state.time);
                return Ok(work);
            };
            work.substeps += substeps;
            work.parts += 1;
            self.set_inputs(at)?;
            let before = self.state.net_cooling_total().value();
            self.step(dt)?;
            self.take_into_cold_head(&at, before, dt);
            if short {
                work.stopped_at = Some(self.state.time);
                return Ok(work);
            }
            if until == end {
                return Ok(work);
            }
        }
    }

    /// The notices of inputs a step ignores: the speed in a regulating mode.
    fn notice_ignored_inputs(&mut self, inputs: &Inputs) {
        if self.controlled() && inputs.speed.to_bits() != self.state.control.start_input.to_bits() {
            let mode = self.state.parameters.control.mode;
            self.state.notice(NoticeKind::SpeedIgnored, || format!(
                "the speed input is ignored with control.mode = {}: the controller sets the speed (output speed_command); set control.mode = speed to drive it",
                match mode { ControlMode::ColdTemperature => "cold_temperature", _ => "bus_power" }
            ));
        }
        self.notice_ignored_temperature(inputs);
    }

    /// Whether the regulating modes reuse what an earlier control instant computed at the same
    /// inputs (the default): the last bus-power solve, and the operating point it evaluated at
    /// the speed it chose. The same results to the solve's tolerance (1e-12 relative, tested);
    /// off only to verify the shortcuts against the full evaluation and to benchmark it.
    pub fn set_regulation_shortcuts(&mut self, on: bool) {
        self.regulation = Regulation {
            off: !on,
            ..Regulation::default()
        };
    }

    /// The cycle constants (and grid sums) at `inputs` for `set_inputs`: those the last
    /// bus-power solve built at that operating point, or new ones.
    pub(super) fn constants_for(
        &mut self,
        inputs: &Inputs,
    ) -> Result<(CycleConstants, Option<Rates>), ModelError> {
        if let Some(p) = &self.regulation.prepared {
            if p.constants.operating_point.same_operating_point(inputs) {
                let mut constants = p.constants;
                constants.operating_point = *inputs;
                return Ok((constants, p.sums));
            }
        }
        Ok(self.model.cycle_constants_and_sums(*inputs)?)
    }

    /// The speed in [speed_min, speed_max] at which the steady cycle's bus power is the demand,
    /// and whether a limit binds ([`control::solve_speed`] from the speed in force); the last
    /// solve's when its inputs are those of this instant.
    fn solve_bus_power(&mut self, inputs: &Inputs) -> Result<(f64, bool), ModelError> {
        let c = self.state.parameters.control;
        let demand = inputs.bus_power_demand;
        let resistance = self.winding_resistance();
        if self.regulation.off {
            return control::solve_speed(&c, demand, self.state.control.speed, |omega| {
                let mut at = *inputs;
                at.speed = omega;
                self.steady_bus_power(&at)
            });
        }
        if let Some(s) = self.regulation.solved {
            if s.is_for(demand, inputs, resistance) {
                return Ok((s.speed, s.saturated));
            }
        }
        let mut last = None;
        let (guess, slope) = self.predicted_start(demand, inputs, resistance);
        let mut evaluations = 0;
        // In `crank_angle` the speed the solve settles on needs the span table's integrands
        // (from a predicted start the first evaluation is usually the root).
        let spans = self.state.parameters.time_resolution == TimeResolution::CrankAngle;
        let (speed, saturated, measured) =
            control::solve_speed_with_slope(&c, demand, guess, slope, |omega| {
                let mut at = *inputs;
                at.speed = omega;
                let point = self.steady_point(&at, spans)?;
                let bus_power = point.bus_power;
                last = Some(point);
                evaluations += 1;
                Ok::<_, ModelError>(bus_power)
            })?;
        let solved = Solved {
            demand,
            t_cold: inputs.T_cold,
            t_hot: inputs.T_hot,
            resistance,
            speed,
            saturated,
        };
        let r = &mut self.regulation;
        r.evaluations += evaluations;
        r.prepared = last;
        r.slope = measured.or(r.slope);
        let near = |b: Solved| !b.saturated && b.is_near(demand, inputs, resistance);
        if saturated || !r.solved.is_some_and(near) {
            r.trend = RootTrend::default();
        }
        if !saturated {
            r.trend.add_root(solved.t_cold, speed);
            if let Some(k) = measured {
                r.trend.add_slope(solved.t_cold, k);
            }
        }
        r.solved = Some(solved);
        Ok((speed, saturated))
    }

    /// A part of the grid whose held cold-head temperature and speed command are within
    /// [`KEEP_RELATIVE`] of the operating point in force (in `crank_angle` the same speed), all
    /// its other inputs equal, keeps that operating point instead of building a new one (a pass
    /// over the grid): what a settled node and its controller do, moving by a few ulps from
    /// instant to instant. The cycle's rates then differ from the full evaluation's by that much
    /// times their logarithmic slopes in T_cold and ω (2.5 for the net cooling at 80 K); the
    /// controller's command, its sensor (which reads the node) and the node's energy go on
    /// exactly. Without the node the T_cold input must be the same (the sensor reads it).
    /// During a cooldown the node moves by 1e-5 of itself an instant: nothing is kept.
    fn keep_operating_point(&mut self, at: &mut Inputs) {
        if *at != self.state.inputs && self.keeps(at) {
            *at = self.state.inputs;
            self.regulation.kept += 1;
        }
    }

    /// Whether a part at `at` keeps the operating point in force
    /// ([`Simulation::keep_operating_point`]; not with the shortcuts off).
    fn keeps(&self, at: &Inputs) -> bool {
        let now = self.state.inputs;
        let close = |a: f64, b: f64| (a - b).abs() <= KEEP_RELATIVE * b.abs();
        // In `crank_angle` the instantaneous outputs follow the shaft's angle, which a kept
        // speed would move by 1e-14 of the angle turned: the speed must be the same.
        let crank_angle = self.state.parameters.time_resolution == TimeResolution::CrankAngle;
        if crank_angle && at.speed != now.speed {
            return false;
        }
        // The sensor reads the node's temperature, or the operating point's T_cold input.
        if !self.lumped() && at.T_cold != now.T_cold {
            return false;
        }
        let mut kept = *at;
        (kept.T_cold, kept.speed) = (now.T_cold, now.speed);
        !self.regulation.off
            && kept == now
            && close(at.T_cold, now.T_cold)
            && close(at.speed, now.speed)
    }

    /// Where this instant's bus-power solve starts: the speed in force and the latest slope
    /// dP/dω; after a solve at the same demand, hot end and resistance whose root ω*₀ was within
    /// the limits, the root and slope the [`RootTrend`] of the solves since expects at this
    /// T_cold (unless that root is more than 5 % from ω*₀). Only where the solve starts: it
    /// ends at the same tolerance from anywhere ([`control::solve_speed`]); from there, during
    /// a cooldown of 0.01 K a step, in one or two evaluations instead of three or four.
    fn predicted_start(&self, demand: f64, inputs: &Inputs, resistance: f64) -> (f64, Option<f64>) {
        let r = &self.regulation;
        let plain = (self.state.control.speed, r.slope);
        let Some(s) = r
            .solved
            .filter(|s| !s.saturated && s.is_near(demand, inputs, resistance))
        else {
            return plain;
        };
        let t = inputs.T_cold;
        let Some(root) = r
            .trend
            .root_at(t)
            .filter(|w| (w - s.speed).abs() <= 0.05 * s.speed)
        else {
            return plain;
        };
        (root, r.trend.slope_at(t).filter(|&k| k > 0.0).or(r.slope))
    }

    /// In `cycle_average`, after a control instant that left the operating point as it was:
    /// when the next instant would leave the controller exactly as it is (the sensor settled,
    /// the same command, integral and limit; in `bus_power` the same solve), so would every
    /// later one of this step (its inputs are constant), and the instants before `before` \[s\]
    /// are counted as passed instead of each ending a span. The step's cycle-average energies
    /// over one span or many at one operating point are the same to round-off; the sensor over
    /// a longer span rounds at most once more. Not with a winding node (its resistance moves
    /// the supply bound and the solve from span to span), nor in `crank_angle`, where each
    /// span's end is a node of the trapezoids.
    fn pass_settled_instants(&mut self, inputs: &Inputs, before: f64) {
        let p = &self.state.parameters;
        // The lumped cold head moves at every instant: none is passed.
        if self.regulation.off
            || p.time_resolution != TimeResolution::CycleAverage
            || p.drive.has_winding_node()
            || self.lumped()
        {
            return;
        }
        let c = p.control;
        let mut at = *inputs;
        at.speed = self.state.control.speed;
        if !self.keeps(&at) {
            return;
        }
        let supply = self.supply_bound();
        let now = self.state.control;
        let mut next = now;
        match c.mode {
            ControlMode::Speed => return,
            ControlMode::ColdTemperature => {
                next.sense(&c, inputs.T_cold, c.period);
                if next.sensor.to_bits() != now.sensor.to_bits() {
                    return;
                }
                next.update_pi(&c, next.sensor - inputs.T_setpoint, supply);
            }
            ControlMode::BusPower => {
                let resistance = self.winding_resistance();
                let demand = inputs.bus_power_demand;
                let Some(s) = self
                    .regulation
                    .solved
                    .filter(|s| s.is_for(demand, inputs, resistance))
                else {
                    return;
                };
                let clipped = clipped_by(&c, s.speed, s.saturated);
                next.set_solved(&c, s.speed, clipped, supply);
            }
        }
        let same = (next.speed.to_bits(), next.integral.to_bits(), next.limit)
            == (now.speed.to_bits(), now.integral.to_bits(), now.limit);
        if same {
            let updates = first_instant_at_or_after(&c, &now, before);
            self.regulation.passed += updates - now.updates;
            self.state.control.updates = updates;
        }
    }

    /// One control instant: the PI update from the sensor's T_cold − T_setpoint, or the
    /// bus-power solve; within the supply's and the slew rate's limits (a notice the first time
    /// each binds).
    fn update_command(&mut self, inputs: &Inputs) -> Result<(), ModelError> {
        let c = self.state.parameters.control;
        let supply = self.supply_bound();
        match c.mode {
            ControlMode::Speed => return Ok(()),
            ControlMode::ColdTemperature => {
                let error = self.state.control.sensor - inputs.T_setpoint;
                self.state.control.update_pi(&c, error, supply);
            }
            ControlMode::BusPower => {
                let (speed, saturated) = self.solve_bus_power(inputs)?;
                let clipped = clipped_by(&c, speed, saturated);
                self.state.control.set_solved(&c, speed, clipped, supply);
            }
        }
        let limit = self.state.control.limit;
        if limit != ControlLimit::None {
            let speed = self.state.control.speed;
            self.state.notice(limit_notice(limit), || {
                format!(
                    "control.limit = {}: the speed command {speed} rad/s is held by {} (control.saturated is true while a limit binds; the first time for this limit)",
                    limit.name(),
                    match limit {
                        ControlLimit::SpeedMin => "control.speed_min",
                        ControlLimit::SpeedMax => "control.speed_max",
                        ControlLimit::Slew => "control.slew_rate",
                        ControlLimit::Voltage => "the bus voltage drive.bus_voltage (back-EMF, winding and converter drops at the peak current)",
                        ControlLimit::Current => "the converter's current limit drive.current_limit at the peak current",
                        ControlLimit::None => "nothing",
                    }
                )
            });
        }
        Ok(())
    }
}

/// The notice of a limit binding the speed command.
pub(super) fn limit_notice(limit: crate::model::control::ControlLimit) -> NoticeKind {
    use crate::model::control::ControlLimit::*;
    match limit {
        None | SpeedMin => NoticeKind::SpeedMinBinds,
        SpeedMax => NoticeKind::SpeedMaxBinds,
        Slew => NoticeKind::SlewBinds,
        Voltage => NoticeKind::VoltageBinds,
        Current => NoticeKind::CurrentBinds,
    }
}

/// The limit a bus-power solve's `speed` [rad/s] sits at when it is `saturated`.
fn clipped_by(c: &Control, speed: f64, saturated: bool) -> ControlLimit {
    match saturated {
        false => ControlLimit::None,
        true if speed <= c.speed_min => ControlLimit::SpeedMin,
        true => ControlLimit::SpeedMax,
    }
}

/// The count of control instants before `time` \[s\] on the grid of `k` (at least those it
/// has passed): the index of the first instant at or after `time`.
fn first_instant_at_or_after(c: &Control, k: &Controller, time: f64) -> u64 {
    let at = |n: u64| k.origin + n as f64 * c.period;
    let mut n = ((time - k.origin) / c.period).ceil().max(k.updates as f64) as u64;
    while n > k.updates && at(n - 1) >= time {
        n -= 1;
    }
    while at(n) < time {
        n += 1;
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::drive::DriveModel;

    /// A lumped node settled at its set point in `cycle_average` keeps its operating point in
    /// most parts; while it moves, in none. In `crank_angle` the node takes each part's
    /// share of the cycle's ripple and moves by some 1e-4 K from instant to instant: nothing
    /// is kept (0.5 s grid, so that it settles within 10 000 s in a short test).
    #[test]
    fn a_settled_node_keeps_its_operating_point() {
        use crate::model::cold_head::ColdHeadModel;
        for resolution in [TimeResolution::CycleAverage, TimeResolution::CrankAngle] {
            let preset = crate::presets::built_in("omega").unwrap();
            let (mut p, mut inputs) = (preset.parameters, preset.inputs);
            p.drive.model = DriveModel::Bldc;
            p.control.mode = ControlMode::ColdTemperature;
            p.control.period = 0.5;
            p.time_resolution = resolution;
            p.cold_head.model = ColdHeadModel::Lumped;
            p.cold_head.start_temperature = 80.0;
            inputs.T_setpoint = 80.0;
            inputs.heat_load = 0.3;
            let mut s = Simulation::new(p, inputs, 0.0).unwrap();
            s.advance(inputs, 100.0).unwrap();
            // The bumpless start may round the first command by an ulp: that part keeps.
            assert!(s.regulation.kept <= 1, "{resolution:?}: settling");
            s.advance(inputs, 9900.0).unwrap();
            let before = s.regulation.kept;
            s.advance(inputs, 1000.0).unwrap();
            let kept = s.regulation.kept - before;
            let held = s.outputs.cold_head.temperature - 80.0;
            match resolution {
                TimeResolution::CycleAverage => {
                    assert!(kept > 1000, "{kept} of 2000 parts kept");
                    assert!(held.abs() < 1e-9, "{held} K");
                }
                TimeResolution::CrankAngle => {
                    assert_eq!(kept, 0);
                    assert!(held.abs() < 1e-2, "{held} K");
                }
            }
        }
    }

    /// During a cooldown (T_cold down 0.003 K a step with the bench's ripple of 0.01 (k mod 7) K
    /// on it), each bus-power solve starts where the trend of the last roots expects the root
    /// and takes one or two steady cycles (76 in 60 solves; three or four from the speed in
    /// force); its speeds are the full evaluation's to 1e-12 (the solve's tolerance is 1e-13 of
    /// the demand, some 2e-13 of the speed), in both resolutions.
    #[test]
    fn a_cooldown_solves_in_one_or_two_evaluations() {
        for resolution in [TimeResolution::CycleAverage, TimeResolution::CrankAngle] {
            let run = |shortcuts: bool| {
                let preset = crate::presets::built_in("omega").unwrap();
                let (mut p, mut inputs) = (preset.parameters, preset.inputs);
                p.drive.model = DriveModel::Bldc;
                p.control.mode = ControlMode::BusPower;
                p.control.period = 0.05;
                p.time_resolution = resolution;
                let mut s = Simulation::new(p, inputs, 0.0).unwrap();
                s.set_regulation_shortcuts(shortcuts);
                let base = inputs.T_cold;
                // The first steps slew to the root.
                for _ in 0..20 {
                    s.advance(inputs, 1.0).unwrap();
                }
                let before = s.regulation.evaluations;
                let mut speeds = Vec::new();
                for k in 0..60 {
                    inputs.T_cold = base - 0.003 * k as f64 + 0.01 * (k % 7) as f64;
                    s.advance(inputs, 1.0).unwrap();
                    assert_eq!(s.state.control.limit, ControlLimit::None);
                    speeds.push(s.state.control.speed);
                }
                (speeds, s.regulation.evaluations - before)
            };
            let ((fast, evaluations), (full, _)) = (run(true), run(false));
            assert!(evaluations <= 80, "{evaluations} in 60 solves");
            for (a, b) in fast.iter().zip(&full) {
                assert!((a / b - 1.0).abs() <= 1e-12, "{a} against {b} rad/s");
            }
        }
    }

    /// A cooldown to the set point, then T_cold held there: the sensor reaches T_cold bit for
    /// bit (its filter's exact update stalls some ten ulps short), the error is 0, the command
    /// settles, and the settled instants are passed again (19 of the 20 a 1 s step).
    #[test]
    fn instants_are_passed_after_a_cooldown() {
        let preset = crate::presets::built_in("omega").unwrap();
        let (mut p, mut inputs) = (preset.parameters, preset.inputs);
        p.drive.model = DriveModel::Bldc;
        p.control.mode = ControlMode::ColdTemperature;
        p.control.period = 0.05;
        p.time_resolution = TimeResolution::CycleAverage;
        inputs.T_setpoint = 80.0;
        inputs.T_cold = 85.0;
        let mut s = Simulation::new(p, inputs, 0.0).unwrap();
        for k in 0..10 {
            inputs.T_cold = 85.0 - 0.5 * k as f64;
            s.advance(inputs, 1.0).unwrap();
        }
        inputs.T_cold = inputs.T_setpoint;
        // τ = 1 s: the sensor is within an ulp of T_cold after some 40 s.
        for _ in 0..100 {
            s.advance(inputs, 1.0).unwrap();
        }
        let (before, speed) = (s.regulation.passed, s.state.control.speed);
        for _ in 0..20 {
            s.advance(inputs, 1.0).unwrap();
        }
        assert_eq!(s.regulation.passed - before, 19 * 20);
        assert_eq!(s.state.control.speed, speed);
        assert_eq!(s.state.control.sensor, inputs.T_cold);
    }

    /// Held at the set point (cold_temperature) or at a constant demand (bus_power), a
    /// `cycle_average` step of 1 s ends one span, not twenty: the instants after the first
    /// are passed; with the shortcuts off, none; in `crank_angle`, none.
    #[test]
    fn settled_instants_are_passed_only_in_cycle_average() {
        for mode in [ControlMode::ColdTemperature, ControlMode::BusPower] {
            for (resolution, shortcuts, passed) in [
                (TimeResolution::CycleAverage, true, 19 * 10),
                (TimeResolution::CycleAverage, false, 0),
                (TimeResolution::CrankAngle, true, 0),
            ] {
                let preset = crate::presets::built_in("omega").unwrap();
                let (mut p, mut inputs) = (preset.parameters, preset.inputs);
                p.drive.model = DriveModel::Bldc;
                p.control.mode = mode;
                p.control.period = 0.05;
                p.time_resolution = resolution;
                inputs.T_setpoint = inputs.T_cold;
                let mut s = Simulation::new(p, inputs, 0.0).unwrap();
                s.set_regulation_shortcuts(shortcuts);
                // bus_power: the first steps slew to the solved speed.
                for _ in 0..10 {
                    s.advance(inputs, 1.0).unwrap();
                }
                let before = s.regulation.passed;
                for _ in 0..10 {
                    s.advance(inputs, 1.0).unwrap();
                }
                assert_eq!(
                    s.regulation.passed - before,
                    passed,
                    "{mode:?} {resolution:?}"
                );
                assert_eq!(s.state.control.updates, 400);
            }
        }
    }
}
