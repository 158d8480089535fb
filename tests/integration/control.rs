//! The regulating modes through the simulation, with a lumped cold mass driven by the master as
//! `scripts/cooldown` does (model reference §16): the cold tip held at its set point, load
//! steps within and beyond capacity, no windup, independence of the communication step; the
//! bus-power mode against its demand. The FMU-level tests (fmpy) are in
//! tests/python/test_control.py.

use crate::common;
use common::preset;
use stirling_fmu::model::control::{ControlLimit, ControlMode};
use stirling_fmu::model::drive::DriveModel;
use stirling_fmu::model::params::{Parameters, TimeResolution};
use stirling_fmu::model::simulation::Simulation;

/// A cold mass of `capacity` J/K under `load(t)` W, coupled energy-exactly: each step it gains
/// the load and loses the change of the FMU's `energy.net_cooling`.
struct Run {
    time: Vec<f64>,
    temperature: Vec<f64>,
    saturated: Vec<bool>,
    speed: Vec<f64>,
}

fn closed_loop(p: Parameters, start: f64, stop: f64, h: f64, load: impl Fn(f64) -> f64) -> Run {
    let (_, mut inputs) = preset("omega");
    inputs.T_cold = start;
    inputs.T_setpoint = 80.0;
    let capacity = 2.0;
    let mut s = Simulation::new(p, inputs, 0.0).unwrap();
    let mut run = Run {
        time: vec![0.0],
        temperature: vec![start],
        saturated: vec![false],
        speed: vec![inputs.speed],
    };
    let mut temperature = start;
    let steps = (stop / h).round() as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        inputs.T_cold = temperature;
        let before = s.outputs().energy.net_cooling;
        s.advance(inputs, h).unwrap();
        let delivered = s.outputs().energy.net_cooling - before;
        temperature += (load(t) * h - delivered) / capacity;
        run.time.push(t + h);
        run.temperature.push(temperature);
        run.saturated.push(s.outputs().control.saturated);
        run.speed.push(s.outputs().speed_command);
    }
    run
}

fn omega_controlled() -> Parameters {
    let (mut p, _) = preset("omega");
    p.time_resolution = TimeResolution::CycleAverage;
    p.control.mode = ControlMode::ColdTemperature;
    p
}

/// The time [s] the temperature first reaches `level`, interpolated between steps.
fn time_to(run: &Run, level: f64) -> f64 {
    let k = run.temperature.iter().position(|&t| t <= level).unwrap();
    let (t0, t1) = (run.time[k - 1], run.time[k]);
    let (y0, y1) = (run.temperature[k - 1], run.temperature[k]);
    t0 + (t1 - t0) * (y0 - level) / (y0 - y1)
}

fn window(run: &Run, from: f64, to: f64) -> impl Iterator<Item = usize> + '_ {
    (0..run.time.len()).filter(move |&k| run.time[k] >= from && run.time[k] <= to)
}

#[test]
fn cold_temperature_holds_the_set_point_and_recovers() {
    let load = |t: f64| match t {
        t if t < 600.0 => 0.15,
        t if t < 1000.0 => 0.30,
        t if t < 1300.0 => 0.60,
        _ => 0.15,
    };
    let run = closed_loop(omega_controlled(), 120.0, 1800.0, 0.1, load);
    let reached = time_to(&run, 80.0);
    let err = |k: usize| (run.temperature[k] - 80.0).abs();
    // Held within 0.05 K once settled, before and after the step within capacity.
    let worst = window(&run, 450.0, 600.0).map(err).fold(0.0, f64::max);
    assert!(worst < 0.05, "held to {worst} K (reached at {reached} s)");
    let worst = window(&run, 850.0, 1000.0).map(err).fold(0.0, f64::max);
    assert!(worst < 0.05, "after the step: {worst} K");
    // Beyond capacity: saturated at full speed, and the tip drifts up.
    let beyond: Vec<usize> = window(&run, 1100.0, 1300.0).collect();
    assert!(beyond.iter().all(|&k| run.saturated[k]));
    assert!(run.temperature[*beyond.last().unwrap()] > 81.0);
    // Back within capacity: it recovers with no windup overshoot beyond 0.5 K below the set point.
    let undershoot = window(&run, 1300.0, 1800.0)
        .map(|k| 80.0 - run.temperature[k])
        .fold(0.0, f64::max);
    assert!(undershoot < 0.5, "overshoot {undershoot} K");
    let worst = window(&run, 1650.0, 1800.0).map(err).fold(0.0, f64::max);
    assert!(worst < 0.05, "after recovery: {worst} K");
    eprintln!("reached 80 K at {reached:.2} s; undershoot after saturation {undershoot:.4} K");
}

/// The time to reach the set point agrees to 0.5 % between 0.1 s and 1 s communication steps:
/// the controller acts at its own fixed period.
#[test]
fn the_time_to_the_set_point_does_not_depend_on_the_step() {
    let fine = time_to(
        &closed_loop(omega_controlled(), 120.0, 600.0, 0.1, |_| 0.15),
        80.0,
    );
    let coarse = time_to(
        &closed_loop(omega_controlled(), 120.0, 600.0, 1.0, |_| 0.15),
        80.0,
    );
    eprintln!("time to 80 K: {fine:.3} s at 0.1 s steps, {coarse:.3} s at 1 s");
    assert!((coarse / fine - 1.0).abs() < 5e-3, "{fine} vs {coarse}");
}

/// Over a demand ramp `cycle.bus_power` equals the demand to 1e-9 relative up to the speed
/// limit; beyond it `control.limit` is speed_max and the speed is the limit. A ramp faster
/// than the slew rate lets the speed follow at the slew rate (control.limit = slew, the bus
/// power below the rising demand) and catch up once the demand holds.
#[test]
fn bus_power_follows_the_demand() {
    for slew_rate in [100.0, 5.0] {
        let (mut p, mut inputs) = preset("omega");
        p.time_resolution = TimeResolution::CycleAverage;
        p.drive.model = DriveModel::Bldc;
        p.control.mode = ControlMode::BusPower;
        p.control.slew_rate = slew_rate;
        // An instant at every 0.1 s step, so that each step's demand is the one solved.
        p.control.period = 0.1;
        let mut s = Simulation::new(p, inputs, 0.0).unwrap();
        let (mut at_max, mut slewed) = (false, false);
        for k in 0..160 {
            inputs.bus_power_demand = 2.0 + 0.05 * k.min(80) as f64;
            let before = s.outputs().speed_command;
            s.advance(inputs, 0.1).unwrap();
            let o = s.outputs();
            match o.control.limit {
                ControlLimit::SpeedMax => {
                    at_max = true;
                    assert_eq!(o.speed_command, p.control.speed_max);
                    assert!(o.cycle.bus_power < inputs.bus_power_demand);
                }
                ControlLimit::Slew => {
                    slewed = true;
                    let most = slew_rate * 0.1 * (1.0 + 1e-12);
                    assert!((o.speed_command - before).abs() <= most);
                    // Behind the demand, on the side the speed is moving from.
                    let rising = o.speed_command > before;
                    assert_eq!(o.cycle.bus_power < inputs.bus_power_demand, rising);
                }
                limit => {
                    assert_eq!(limit, ControlLimit::None);
                    let rel = (o.cycle.bus_power / inputs.bus_power_demand - 1.0).abs();
                    assert!(rel < 1e-9, "demand {}: {rel}", inputs.bus_power_demand);
                }
            }
            assert_eq!(o.control.saturated, o.control.limit != ControlLimit::None);
        }
        if slew_rate == 100.0 {
            assert!(at_max, "{slew_rate}");
        } else {
            assert!(slewed, "{slew_rate}");
        }
    }
}

/// The regulating modes are refused where they cannot work: bus_power without a drive, either
/// with a driven crank angle, and speed limits the wrong way round.
#[test]
fn inconsistent_control_parameters_are_refused() {
    use stirling_fmu::model::params::CrankAngleSource;
    let (p, i) = preset("omega");
    let mut bus = p;
    bus.control.mode = ControlMode::BusPower;
    assert!(Simulation::new(bus, i, 0.0).is_err());
    bus.drive.model = DriveModel::Bldc;
    assert!(Simulation::new(bus, i, 0.0).is_ok());
    bus.crank_angle_source = CrankAngleSource::Input;
    assert!(Simulation::new(bus, i, 0.0).is_err());
    let mut limits = omega_controlled();
    limits.control.speed_min = 500.0;
    assert!(Simulation::new(limits, i, 0.0).is_err());
}
