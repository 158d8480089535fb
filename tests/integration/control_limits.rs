//! The regulating modes outside their defaults: no windup against whatever limits the command
//! (slew, speed range, supply), the sensor filter against the cycle's ripple, the supply limits
//! named by `control.limit`, and no limit cycle across the gains, slew rates, periods and loads
//! within the stable coupling the guide states.

use crate::common;
use common::preset;
use proptest::prelude::*;
use stirling_fmu::model::control::{ControlLimit, ControlMode};
use stirling_fmu::model::drive::DriveModel;
use stirling_fmu::model::params::{Parameters, TimeResolution};
use stirling_fmu::model::simulation::Simulation;

/// A closed loop: a cold mass of `capacity` J/K under a `load` W, coupled energy-exactly at
/// steps of `h` s (each step it gains the load and loses the change of `energy.net_cooling`),
/// from `start` K towards the 80 K set point; the temperatures and speeds after each step.
struct Run {
    temperature: Vec<f64>,
    speed: Vec<f64>,
    limit: Vec<ControlLimit>,
}

fn closed_loop(p: Parameters, capacity: f64, load: f64, start: f64, stop: f64, h: f64) -> Run {
    let (_, mut inputs) = preset("omega");
    inputs.T_cold = start;
    inputs.T_setpoint = 80.0;
    let mut s = Simulation::new(p, inputs, 0.0).unwrap();
    let mut run = Run {
        temperature: Vec::new(),
        speed: Vec::new(),
        limit: Vec::new(),
    };
    let steps = (stop / h).round() as usize;
    for _ in 0..steps {
        let before = s.outputs().energy.net_cooling;
        s.advance(inputs, h).unwrap();
        let delivered = s.outputs().energy.net_cooling - before;
        inputs.T_cold += (load * h - delivered) / capacity;
        run.temperature.push(inputs.T_cold);
        run.speed.push(s.outputs().speed_command);
        run.limit.push(s.outputs().control.limit);
    }
    run
}

/// OMEGA in `cold_temperature` mode with its drive on.
fn controlled(resolution: TimeResolution) -> Parameters {
    let (mut p, _) = preset("omega");
    p.time_resolution = resolution;
    p.drive.model = DriveModel::Bldc;
    p.control.mode = ControlMode::ColdTemperature;
    p
}

/// The largest |T − 80 K| over the last `tail` of a run.
fn swing(run: &Run, tail: f64) -> f64 {
    let n = run.temperature.len();
    let from = n - (tail * n as f64) as usize;
    run.temperature[from..]
        .iter()
        .fold(0.0f64, |m, &t| m.max((t - 80.0).abs()))
}

/// The windup case: a 2 J/K mass at 0.15 W, coupled at 0.1 s steps, slew 2 rad/s² (and 5):
/// before, back-calculation acted only against the speed range, and the tip limit-cycled by
/// ±2.27 K (±1.30 K); now it holds within 0.02 K after settling (the last third of 3000 s).
#[test]
fn the_slew_limit_does_not_wind_up() {
    for slew in [2.0, 5.0] {
        let mut p = controlled(TimeResolution::CycleAverage);
        p.control.slew_rate = slew;
        let run = closed_loop(p, 2.0, 0.15, 90.0, 3000.0, 0.1);
        let held = swing(&run, 1.0 / 3.0);
        eprintln!("slew {slew} rad/s²: within {held:.4} K over the last 1000 s");
        assert!(held < 0.02, "slew {slew}: {held} K");
    }
}

/// The sensor filter's default (1 s) keeps the cycle's ripple out of the command in
/// `crank_angle` resolution: a 1.2 J/K mass coupled every 10° of crank angle, settled at the set
/// point for 40 s; the speed command's peak to peak about its trend over the last ten
/// revolutions ≤ 1 rpm, against several rpm unfiltered (τ = 0), which shows the test can fail.
#[test]
fn the_sensor_filter_removes_the_ripple() {
    let speed_ripple = |tau: f64| {
        let mut p = controlled(TimeResolution::CrankAngle);
        p.control.sensor_time_constant = tau;
        // Instants every 0.05 s, 1.5 revolutions apart: the ripple they would alias.
        p.control.period = 0.05;
        let h = 10.0f64.to_radians() / 188.5;
        let run = closed_loop(p, 1.2, 0.15, 80.0, 40.0, h);
        // Less the line through their ends: the ripple, not the loop's slow drift.
        let tail = &run.speed[run.speed.len() - 360..];
        let (first, last) = (tail[0], tail[tail.len() - 1]);
        let (lo, hi) = tail
            .iter()
            .enumerate()
            .fold((f64::MAX, f64::MIN), |(a, b), (k, &x)| {
                let trend = first + (last - first) * k as f64 / (tail.len() - 1) as f64;
                (a.min(x - trend), b.max(x - trend))
            });
        (hi - lo) * 30.0 / std::f64::consts::PI
    };
    let filtered = speed_ripple(1.0);
    let raw = speed_ripple(0.0);
    eprintln!("speed command peak to peak: {filtered:.4} rpm filtered, {raw:.3} rpm raw");
    assert!(filtered <= 1.0, "{filtered} rpm");
    assert!(raw > 3.0 * filtered, "{raw} rpm unfiltered");
}

/// A supply too small for the load: with a 9 V bus the command stops at the speed the bus
/// drives (back-EMF and drops at the peak current within 9 V), named `voltage`; with a 1 A
/// converter limit, at the speed that keeps the peak current within it (the core loss torque
/// rises with speed), named `current`. In `speed` mode the same supply leaves the speed input
/// as it is and names the limit it passes.
#[test]
fn the_supply_clips_and_names_its_limit() {
    for (volts, amps, expected) in [
        (9.0, 10.0, ControlLimit::Voltage),
        (28.0, 1.0, ControlLimit::Current),
    ] {
        let mut p = controlled(TimeResolution::CycleAverage);
        p.drive.bus_voltage = volts;
        p.drive.current_limit = amps;
        let run = closed_loop(p, 2.0, 0.4, 120.0, 300.0, 0.5);
        let last = *run.limit.last().unwrap();
        assert_eq!(last, expected, "{volts} V, {amps} A");
        let top = *run.speed.last().unwrap();
        assert!(top < p.control.speed_max, "{top}");
        // In speed mode the same supply drives a little less (the bound is estimated with the
        // peak torque at the speed in force: within 2 %), and names the limit just above.
        let (_, mut i) = preset("omega");
        i.T_cold = *run.temperature.last().unwrap();
        let mut speed_mode = p;
        speed_mode.control.mode = ControlMode::Speed;
        i.speed = top * 0.98;
        let within = Simulation::new(speed_mode, i, 0.0).unwrap();
        assert_eq!(
            within.outputs().control.limit,
            ControlLimit::None,
            "{volts} V: {top}"
        );
        i.speed = top * 1.02;
        let mut over = Simulation::new(speed_mode, i, 0.0).unwrap();
        assert_eq!(over.outputs().control.limit, expected, "{volts} V");
        assert_eq!(over.outputs().speed_command, i.speed);
        let notices = over.take_warnings();
        assert!(
            notices
                .iter()
                .any(|n| n.contains("supply cannot") || n.contains("drives at most")),
            "{notices:?}"
        );
    }
}

/// The net cooling's slopes ∂Q/∂T [W/K] and ∂Q/∂ω [W/(rad/s)] of OMEGA at 80 K at the speed
/// where it lifts `load` W (bisection on the steady cycle).
fn slopes(load: f64) -> (f64, f64) {
    let (p, mut i) = preset("omega");
    let mut q = |t: f64, w: f64| {
        i.T_cold = t;
        i.speed = w;
        common::cycle(&p, &i).0.net_cooling_power
    };
    let (mut lo, mut hi) = (p.control.speed_min, p.control.speed_max);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if q(80.0, mid) < load {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let w = 0.5 * (lo + hi);
    (q(81.0, w) - q(80.0, w), q(80.0, w + 1.0) - q(80.0, w))
}

/// The longest communication step that keeps the loop with an external cold mass of heat
/// capacity C stable (the guide's rule, from the sampled loop's characteristic equation):
/// h_max = 2 C / (∂Q/∂T + K_p ∂Q/∂ω).
fn longest_stable_step(capacity: f64, proportional_gain: f64, load: f64) -> f64 {
    let (d_temperature, d_speed) = slopes(load);
    2.0 * capacity / (d_temperature + proportional_gain * d_speed)
}

/// The slowest decay rate \[1/s\] of the linear loop C s² + (∂Q/∂T + K_p ∂Q/∂ω) s + K_i ∂Q/∂ω.
fn decay_rate(capacity: f64, kp: f64, ki: f64, load: f64) -> f64 {
    let (d_temperature, d_speed) = slopes(load);
    let (a, b, c) = (capacity, d_temperature + kp * d_speed, ki * d_speed);
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        b / (2.0 * a)
    } else {
        (b - disc.sqrt()) / (2.0 * a)
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]
    /// No limit cycle across the gains, slew rates, control periods and loads below saturation,
    /// with the coupling step within half the stable one: once the linear loop's slowest mode
    /// has decayed 12 times (and the slew-limited ramp is over), the tip swings no more than
    /// 0.01 K (the cycle's own ripple is 0 in `cycle_average`).
    #[test]
    fn no_limit_cycle_within_the_stable_coupling(
        proportional_gain in 20.0f64..400.0,
        integral_ratio in 0.02f64..0.2,
        slew in 0.5f64..1000.0,
        period in 0.05f64..1.0,
        load in 0.05f64..0.3,
        capacity in 1.0f64..5.0,
    ) {
        let mut p = controlled(TimeResolution::CycleAverage);
        p.drive.model = DriveModel::None;
        p.control.proportional_gain = proportional_gain;
        p.control.integral_gain = proportional_gain * integral_ratio;
        p.control.slew_rate = slew;
        p.control.period = period;
        let h = (0.5 * longest_stable_step(capacity, proportional_gain, load)).min(1.0);
        let rate = decay_rate(capacity, proportional_gain, p.control.integral_gain, load);
        let settle = 12.0 / rate + 400.0 / slew + 100.0;
        let run = closed_loop(p, capacity, load, 82.0, settle / 0.8, h);
        let held = swing(&run, 0.2);
        prop_assert!(held < 0.01, "{held} K (h {h} s, settle {settle} s)");
    }
}

/// The guide's longest stable step predicts the loop: a 2 J/K mass at 0.15 W with the default
/// gains settles within 0.01 K at half of h_max and limit-cycles by more than 0.1 K at 1.5 h_max
/// (the printed figures are the guide's).
#[test]
fn the_longest_stable_step_is_the_guides() {
    let p = controlled(TimeResolution::CycleAverage);
    let h_max = longest_stable_step(2.0, p.control.proportional_gain, 0.15);
    let (d_temperature, d_speed) = slopes(0.15);
    eprintln!("dQ/dT {d_temperature:.4} W/K, dQ/dw {d_speed:.3e} W/(rad/s), h_max {h_max:.2} s");
    let held = |h: f64| swing(&closed_loop(p, 2.0, 0.15, 82.0, 4000.0, h), 0.25);
    let (stable, unstable) = (held(0.5 * h_max), held(1.5 * h_max));
    eprintln!("swing {stable:.4} K at h_max/2, {unstable:.3} K at 1.5 h_max");
    assert!(stable < 0.01, "{stable} K at {} s", 0.5 * h_max);
    assert!(unstable > 0.1, "{unstable} K at {} s", 1.5 * h_max);
}
