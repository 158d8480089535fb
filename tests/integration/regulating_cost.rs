//! The regulating modes' shortcuts against the full evaluation: the last bus-power solve reused
//! at the same inputs and the operating point it evaluated taken instead of built again
//! (`Simulation::set_regulation_shortcuts`), the partial revolutions between control instants
//! from the grid's running sums (`Simulation::set_revolution_cache`). Over runs that cool down, hold the set point, step the
//! demand within and beyond reach and take steps of several lengths, in both time resolutions:
//! every output compared after every step to 1e-12 relative (ten times the bus-power solve's
//! tolerance), through the shaft's angle where the solves' round-off moves it.

use crate::common;
use common::preset;
use stirling_fmu::model::control::ControlMode;
use stirling_fmu::model::drive::DriveModel;
use stirling_fmu::model::outputs::Outputs;
use stirling_fmu::model::params::{Inputs, TimeResolution};
use stirling_fmu::model::simulation::Simulation;

/// The shortcuts' tolerance: the bus-power solve converges to 1e-13 of the demand, so that two
/// solves from different starts agree to this.
const TOLERANCE: f64 = 1e-12;

/// The inputs and step of each step of the run: a cooldown from 100 K, the set point held (a
/// constant, feasible demand), demand steps (one beyond the supply), odd step lengths, and the
/// set point held again.
fn schedule() -> Vec<(Inputs, f64)> {
    let (_, mut inputs) = preset("omega");
    inputs.T_setpoint = 80.0;
    inputs.bus_power_demand = 3.0;
    let mut steps = Vec::new();
    for k in 0..30 {
        inputs.T_cold = 100.0 - 0.7 * k as f64;
        steps.push((inputs, 1.0));
    }
    // Long enough for the sensor (τ = 1 s) to settle to the last bit.
    inputs.T_cold = 80.0;
    for _ in 0..60 {
        steps.push((inputs, 1.0));
    }
    for (demand, h) in [
        (2.0, 0.37),
        (2.0, 2.5),
        (40.0, 1.0),
        (40.0, 1.0),
        (3.0, 0.05),
    ] {
        inputs.bus_power_demand = demand;
        for _ in 0..5 {
            steps.push((inputs, h));
        }
    }
    for _ in 0..10 {
        steps.push((inputs, 1.0));
    }
    steps
}

/// Every output of a step that the shortcuts could change.
fn values(s: &Simulation) -> Vec<(&'static str, f64)> {
    let o: &Outputs = s.outputs();
    vec![
        ("speed_command", o.speed_command),
        ("crank_angle", s.crank_angle()),
        ("pressure", o.pressure),
        ("shaft_torque", o.shaft_torque),
        ("cycle.input_power", o.cycle.input_power),
        ("cycle.net_cooling_power", o.cycle.net_cooling_power),
        ("cycle.bus_power", o.cycle.bus_power),
        ("energy.input", o.energy.input),
        ("energy.net_cooling", o.energy.net_cooling),
        ("energy.bus", o.energy.bus),
        ("energy.motor_heat", o.energy.motor_heat),
        ("drive.current", o.drive.current),
        ("control.sensor_temperature", o.control.sensor_temperature),
    ]
}

/// The instantaneous outputs: functions of the shaft's angle at the operating point in force.
const AT_THE_ANGLE: [&str; 3] = ["pressure", "shaft_torque", "drive.current"];

/// The largest slope of an instantaneous output along the shaft's angle, in its scale per
/// radian (OMEGA: the pressure 0.2, the shaft torque and the motor current about 1.5).
const ANGLE_SLOPE: f64 = 4.0;

/// The outputs of two runs compared step after step, each difference relative to the largest
/// magnitude the output has had so far (the shaft torque and the motor current cross zero in a
/// revolution: their scale is their swing, not their value at one angle).
///
/// The shaft's angle integrates the speed: two bus-power solves that meet the tolerance from
/// different starts give speeds some 1e-14 apart, and the angles then drift apart by that times
/// the angle turned since (1e-11 rad in a second at 200 rad/s; the angle itself is compared to
/// the tolerance of itself; below the resolution of a double, ε θ, once the speeds have
/// differed). What depends on where the shaft is is compared through the angle:
/// the instantaneous outputs to the tolerance plus [`ANGLE_SLOPE`] times the angles'
/// difference Δθ; the cycle means (of the last completed revolution, which may span two
/// operating points) to the tolerance plus Δθ/π (the share Δθ/2π of the revolution on the
/// other side of a change, times at most two scales). In the modes and resolutions where the
/// angles agree bit for bit, that is the tolerance alone.
#[derive(Default)]
struct Differences {
    largest: Vec<f64>,
    worst: f64,
    /// Whether the two runs may end a step's spans at different control instants
    /// (`cycle_average`): the shaft's angle then differs at its own round-off (ε θ, some
    /// 1e-12 rad after thousands of radians), which the instantaneous outputs amplify by their
    /// slope; they are compared through the angle (to 1e-12 of itself) and the cycle's means.
    spans_differ: bool,
    /// Whether the two runs' speeds have differed.
    speeds_differed: bool,
    /// The largest difference of the angles \[rad\].
    drift: f64,
    /// The largest relative difference of what is compared through the angle.
    through_the_angle: f64,
}

impl Differences {
    /// Asserts that `a` and `b` agree to the tolerance.
    fn check(&mut self, a: &Simulation, b: &Simulation, context: &str) {
        let (speed_a, speed_b) = (a.outputs().speed_command, b.outputs().speed_command);
        self.speeds_differed |= speed_a.to_bits() != speed_b.to_bits();
        let resolution = match self.speeds_differed {
            true => f64::EPSILON * a.crank_angle().abs(),
            false => 0.0,
        };
        let drift = (a.crank_angle() - b.crank_angle()).abs().max(resolution);
        self.drift = self.drift.max(drift);
        let (a, b) = (values(a), values(b));
        self.largest.resize(a.len(), 0.0);
        for (k, ((name, x), (_, y))) in a.into_iter().zip(b).enumerate() {
            let at_the_angle = AT_THE_ANGLE.contains(&name);
            if self.spans_differ && at_the_angle {
                continue;
            }
            let scale = &mut self.largest[k];
            *scale = scale.max(x.abs()).max(y.abs());
            let error = if x == y { 0.0 } else { (x - y).abs() / *scale };
            let allowed = if at_the_angle {
                TOLERANCE + ANGLE_SLOPE * drift
            } else if name.starts_with("cycle.") {
                TOLERANCE + drift / std::f64::consts::PI
            } else {
                TOLERANCE
            };
            if allowed == TOLERANCE {
                self.worst = self.worst.max(error);
            } else {
                self.through_the_angle = self.through_the_angle.max(error);
            }
            assert!(
                error <= allowed,
                "{context}: {name} {x} in the first run, {y} in the second (angles {drift:e} rad apart)"
            );
        }
    }
}

fn compare(mode: ControlMode, resolution: TimeResolution) {
    compare_with(mode, resolution, |s| s.set_regulation_shortcuts(false));
    for schedule in [held_from_the_start(), slow_cooldown()] {
        compare_schedule(mode, resolution, schedule, |s| {
            s.set_regulation_shortcuts(false)
        });
    }
}

/// A slow cooldown below the slew limit, T_cold down 0.003 K a step with scripts/bench's ripple
/// of 0.01 (k mod 7) K on it: every bus-power solve starts from the predicted root.
fn slow_cooldown() -> Vec<(Inputs, f64)> {
    let (_, mut inputs) = preset("omega");
    inputs.bus_power_demand = 3.0;
    let base = inputs.T_cold;
    let mut steps = vec![(inputs, 1.0); 20];
    for k in 0..60 {
        inputs.T_cold = base - 0.003 * k as f64 + 0.01 * (k % 7) as f64;
        steps.push((inputs, 1.0));
    }
    steps
}

/// Held at the set point from the start (the sensor settled from the first instant), a few
/// steps of odd lengths, then a new set point and demand.
fn held_from_the_start() -> Vec<(Inputs, f64)> {
    let (_, mut inputs) = preset("omega");
    inputs.T_setpoint = inputs.T_cold;
    inputs.bus_power_demand = 3.0;
    let mut steps = vec![(inputs, 1.0); 30];
    steps.extend([(inputs, 0.37), (inputs, 2.5), (inputs, 0.05)]);
    inputs.T_setpoint += 1.0;
    inputs.bus_power_demand = 2.5;
    steps.extend(vec![(inputs, 1.0); 20]);
    steps
}

/// The run with the shortcuts against the same run with `full` applied to a second simulation.
fn compare_with(
    mode: ControlMode,
    resolution: TimeResolution,
    full_evaluation: fn(&mut Simulation),
) {
    compare_schedule(mode, resolution, schedule(), full_evaluation);
}

fn compare_schedule(
    mode: ControlMode,
    resolution: TimeResolution,
    schedule: Vec<(Inputs, f64)>,
    full_evaluation: fn(&mut Simulation),
) {
    let (mut p, _) = preset("omega");
    p.drive.model = DriveModel::Bldc;
    p.control.mode = mode;
    p.time_resolution = resolution;
    let start = schedule[0].0;
    let mut fast = Simulation::new(p, start, 0.0).unwrap();
    let mut full = Simulation::new(p, start, 0.0).unwrap();
    full_evaluation(&mut full);
    let mut differences = Differences {
        spans_differ: resolution == TimeResolution::CycleAverage,
        ..Differences::default()
    };
    for (k, (inputs, h)) in schedule.into_iter().enumerate() {
        fast.advance(inputs, h).unwrap();
        full.advance(inputs, h).unwrap();
        let limit = |s: &Simulation| (s.outputs().control.saturated, s.outputs().control.limit);
        assert_eq!(limit(&fast), limit(&full), "step {k}");
        differences.check(&fast, &full, &format!("{mode:?} {resolution:?} step {k}"));
    }
    eprintln!(
        "{mode:?} {resolution:?}: largest relative difference {:e}; of the angles {:e} rad, of what depends on them {:e}",
        differences.worst, differences.drift, differences.through_the_angle
    );
}

#[test]
fn bus_power_shortcuts_agree_with_the_full_evaluation_crank_angle() {
    compare(ControlMode::BusPower, TimeResolution::CrankAngle);
}

#[test]
fn bus_power_shortcuts_agree_with_the_full_evaluation_cycle_average() {
    compare(ControlMode::BusPower, TimeResolution::CycleAverage);
}

#[test]
fn cold_temperature_shortcuts_agree_with_the_full_evaluation_crank_angle() {
    compare(ControlMode::ColdTemperature, TimeResolution::CrankAngle);
}

#[test]
fn cold_temperature_shortcuts_agree_with_the_full_evaluation_cycle_average() {
    compare(ControlMode::ColdTemperature, TimeResolution::CycleAverage);
}

/// The partial revolutions from the grid's running sums (each control instant ends a span at
/// one operating point) against the march of every segment (the revolution cache off), in
/// every mode: the same trapezoids summed in another order.
#[test]
fn spans_from_running_sums_agree_with_the_march() {
    for mode in [
        ControlMode::Speed,
        ControlMode::ColdTemperature,
        ControlMode::BusPower,
    ] {
        compare_with(mode, TimeResolution::CrankAngle, |s| {
            s.set_revolution_cache(false)
        });
    }
}

/// A saved and restored state carries no shortcut (they are derived): the restored run solves
/// again and agrees with the continued one to the same tolerance.
#[test]
fn a_restored_state_starts_without_the_shortcuts_and_agrees() {
    let (mut p, _) = preset("omega");
    p.drive.model = DriveModel::Bldc;
    p.control.mode = ControlMode::BusPower;
    p.time_resolution = TimeResolution::CycleAverage;
    let schedule = schedule();
    let mut s = Simulation::new(p, schedule[0].0, 0.0).unwrap();
    for (inputs, h) in &schedule[..70] {
        s.advance(*inputs, *h).unwrap();
    }
    let state = serde_json::to_string(&s).unwrap();
    let mut restored: Simulation = serde_json::from_str(&state).unwrap();
    let mut differences = Differences {
        spans_differ: true,
        ..Differences::default()
    };
    for (inputs, h) in &schedule[70..] {
        s.advance(*inputs, *h).unwrap();
        restored.advance(*inputs, *h).unwrap();
        differences.check(&s, &restored, "continued, restored");
    }
}
