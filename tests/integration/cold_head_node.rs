//! The lumped cold head through the simulation (`cold_head.model = lumped`): the cooler holds its
//! own cold tip whatever the communication step, its energy balance closes, and with the default
//! `input_temperature` nothing changes.

use crate::common;
use common::preset;
use stirling_fmu::model::cold_head::{ColdHeadModel, Material};
use stirling_fmu::model::control::ControlMode;
use stirling_fmu::model::drive::DriveModel;
use stirling_fmu::model::outputs::Outputs;
use stirling_fmu::model::params::{Inputs, Parameters, TimeResolution};
use stirling_fmu::model::simulation::Simulation;

/// OMEGA with its drive on holding a lumped 0.1 kg OFHC copper tip from 300 K at 80 K under
/// 0.3 W, the node and the controller on a 0.5 s grid.
fn lumped(resolution: TimeResolution) -> (Parameters, Inputs) {
    let (mut p, mut i) = preset("omega");
    p.time_resolution = resolution;
    p.drive.model = DriveModel::Bldc;
    p.control.mode = ControlMode::ColdTemperature;
    p.control.period = 0.5;
    p.cold_head.model = ColdHeadModel::Lumped;
    p.cold_head.material = Material::CopperOfhc;
    p.cold_head.mass = 0.1;
    p.cold_head.start_temperature = 300.0;
    i.T_setpoint = 80.0;
    i.heat_load = 0.3;
    (p, i)
}

/// The cold head's temperature at every `h` over `stop` s.
fn trajectory(p: Parameters, i: Inputs, h: f64, stop: f64) -> (Vec<f64>, Outputs) {
    let mut s = Simulation::new(p, i, 0.0).unwrap();
    let steps = (stop / h).round() as usize;
    let mut t = Vec::with_capacity(steps);
    for _ in 0..steps {
        s.advance(i, h).unwrap();
        t.push(s.outputs().cold_head.temperature);
    }
    (t, *s.outputs())
}

/// The first time [s] the temperature is at or below `level`, interpolated within the step.
fn time_to(t: &[f64], h: f64, level: f64) -> f64 {
    let k = t
        .iter()
        .position(|&x| x <= level)
        .expect("reaches the level");
    let before = if k == 0 { 300.0 } else { t[k - 1] };
    h * (k as f64 + (before - level) / (before - t[k]))
}

/// The cooldown does not depend on the communication step: the node's temperature at the
/// common points of 0.1, 10, 100 and 1000 s steps agrees to 1e-4 K (the node and the
/// controller run on the FMU's own grid; in `crank_angle` the march's trapezoid split at each
/// step end is the one difference, 1e-8 of a segment, 1e-6 K after 4 h), so the time to 80 K agrees to 0.1 % between the steps that resolve it (0.1 and
/// 10 s, interpolated), and a 100 or 1000 s step sees the crossing at its end, in the step the
/// fine run says (the cooldown takes about 4 h); after settling the tip holds within 0.01 K
/// over the last 2000 s. Both time resolutions.
fn cooldown_does_not_depend_on_the_step(resolution: TimeResolution) {
    {
        let (p, i) = lumped(resolution);
        let stop = 20_000.0;
        let runs: Vec<(f64, Vec<f64>)> = [0.1, 10.0, 100.0, 1000.0]
            .into_iter()
            .map(|h| (h, trajectory(p, i, h, stop).0))
            .collect();
        let fine = &runs[0].1;
        let reached = time_to(fine, 0.1, 80.0);
        eprintln!("{resolution:?}: 80 K at {reached:.2} s");
        for (h, t) in &runs[1..] {
            let every = (h / 0.1).round() as usize;
            for (k, x) in t.iter().enumerate() {
                let y = fine[(k + 1) * every - 1];
                assert!((x - y).abs() < 1e-4, "{resolution:?} h {h}: {x} vs {y} K");
            }
        }
        let coarse = time_to(&runs[1].1, 10.0, 80.0);
        assert!(
            (coarse / reached - 1.0).abs() < 1e-3,
            "{coarse} vs {reached} s"
        );
        for (h, t) in &runs[2..] {
            let k = t.iter().position(|&x| x <= 80.0 + 0.01).unwrap();
            assert_eq!(k, (reached / h).floor() as usize, "{resolution:?} h {h}");
        }
        let settled = &fine[fine.len() - 20_000..];
        let swing = settled.iter().fold(0.0f64, |m, &x| m.max((x - 80.0).abs()));
        eprintln!("{resolution:?}: within {swing:.5} K over the last 2000 s");
        assert!(swing < 0.01, "{resolution:?}: {swing} K");
    }
}

#[test]
fn the_cooldown_does_not_depend_on_the_step_cycle_average() {
    cooldown_does_not_depend_on_the_step(TimeResolution::CycleAverage);
}

#[test]
fn the_cooldown_does_not_depend_on_the_step_crank_angle() {
    cooldown_does_not_depend_on_the_step(TimeResolution::CrankAngle);
}

/// The node's energy balance closes: E(T_end) − E(T_start) = energy.heat_load +
/// energy.parasitic − energy.net_cooling to 1e-9 relative (of the energy moved), with
/// conduction and radiation to T_hot on, in both time resolutions, at steps that cut the grid.
#[test]
fn the_node_closes_its_energy_balance() {
    for resolution in [TimeResolution::CycleAverage, TimeResolution::CrankAngle] {
        let (mut p, i) = lumped(resolution);
        p.cold_head.conductance = 2e-3;
        p.cold_head.radiating_area = 0.01;
        p.cold_head.emissivity = 0.03;
        let (_, o) = trajectory(p, i, 7.3, 3000.0);
        let head = p.cold_head;
        let stored = head.energy(o.cold_head.temperature) - head.energy(300.0);
        let e = o.energy;
        let moved = e.heat_load + e.parasitic - e.net_cooling;
        assert!(e.parasitic > 0.0 && e.heat_load > 0.0 && e.net_cooling > 0.0);
        let scale = e.net_cooling.abs().max(stored.abs());
        assert!(
            (stored - moved).abs() < 1e-9 * scale,
            "{resolution:?}: {stored} vs {moved} J"
        );
    }
}

/// With the default `input_temperature` the node's parameters and the heat load change nothing:
/// every output is bit for bit the one of the defaults, in a regulating mode too.
#[test]
fn the_input_temperature_default_changes_nothing() {
    for mode in [ControlMode::Speed, ControlMode::ColdTemperature] {
        let (mut p, mut i) = preset("omega");
        p.control.mode = mode;
        i.T_setpoint = 80.0;
        let (a, oa) = trajectory(p, i, 0.0173, 2.0);
        p.cold_head.mass = 3.0;
        p.cold_head.conductance = 0.5;
        p.cold_head.start_temperature = 40.0;
        i.heat_load = 7.0;
        let (b, ob) = trajectory(p, i, 0.0173, 2.0);
        assert_eq!(a, b, "{mode:?}");
        assert_eq!(oa, ob, "{mode:?}");
        assert_eq!(oa.cold_head.temperature, i.T_cold);
        assert_eq!((oa.energy.heat_load, oa.energy.parasitic), (0.0, 0.0));
    }
}

/// With the lumped node the `T_cold` input is ignored, with one notice.
#[test]
fn the_t_cold_input_is_ignored_with_a_notice() {
    let (p, mut i) = lumped(TimeResolution::CycleAverage);
    let mut s = Simulation::new(p, i, 0.0).unwrap();
    s.advance(i, 1.0).unwrap();
    let before = s.outputs().cold_head.temperature;
    assert!(s
        .take_warnings()
        .iter()
        .all(|n| !n.contains("T_cold input")));
    i.T_cold = 20.0;
    s.advance(i, 1.0).unwrap();
    let notices = s.take_warnings();
    assert!(
        notices
            .iter()
            .any(|n| n.contains("T_cold input is ignored")),
        "{notices:?}"
    );
    assert!((s.outputs().cold_head.temperature - before).abs() < 1.0);
}

/// Settled at its set point the node and its controller move by a few ulps an instant, and a
/// part then keeps the operating point in force (`Simulation::set_regulation_shortcuts`): every
/// output agrees with the full evaluation, which builds each new one, to 1e-12 relative (the
/// shortcuts' tolerance; the kept point differs by 1e-13 of itself, the rates by their slopes
/// times that). Started at the set point on a 0.5 s grid (so that it settles within 10 000 s in a
/// short test), 10 s steps, then a load step; both resolutions (in `crank_angle` the node moves
/// with the cycle's ripple and nothing is kept: the comparison shows that nothing else changed).
#[test]
fn a_settled_node_keeps_its_operating_point_and_agrees() {
    for resolution in [TimeResolution::CycleAverage, TimeResolution::CrankAngle] {
        let (mut p, mut i) = lumped(resolution);
        p.cold_head.start_temperature = 80.0;
        let mut fast = Simulation::new(p, i, 0.0).unwrap();
        let mut full = Simulation::new(p, i, 0.0).unwrap();
        full.set_regulation_shortcuts(false);
        let mut largest = [0.0_f64; 8];
        let mut worst = 0.0_f64;
        for k in 0..1200 {
            if k == 1100 {
                i.heat_load = 0.35;
            }
            fast.advance(i, 10.0).unwrap();
            full.advance(i, 10.0).unwrap();
            let v = |s: &Simulation| {
                let o = s.outputs();
                [
                    o.cold_head.temperature,
                    o.speed_command,
                    o.cycle.net_cooling_power,
                    o.cycle.bus_power,
                    o.energy.net_cooling,
                    o.energy.bus,
                    o.energy.heat_load,
                    o.energy.parasitic,
                ]
            };
            for (j, (x, y)) in v(&fast).into_iter().zip(v(&full)).enumerate() {
                largest[j] = largest[j].max(x.abs()).max(y.abs());
                let error = if x == y {
                    0.0
                } else {
                    (x - y).abs() / largest[j]
                };
                worst = worst.max(error);
                assert!(
                    error <= 1e-12,
                    "{resolution:?} step {k}, output {j}: {x} vs {y}"
                );
            }
        }
        eprintln!("{resolution:?}: largest relative difference {worst:e}");
    }
}
