//! What a 1 s step costs in each control mode and time resolution, through
//! `Simulation::advance` (what the FMU's doStep calls, without fmpy around it): OMEGA with its
//! drive on, at steady state (T_cold = T_setpoint, a constant feasible bus-power demand) and with
//! T_cold changed before each step as scripts/bench does (a cooldown's inputs), and held at the
//! set point after a cooldown to it (`held`). Prints one
//! `name: median µs (min–max of the repeats)` line a case. A benchmark, not a test.
//! Usage: `cargo run --release --example regulating_cost -- [STEPS] [REPEATS] [FILTER]`, or
//! `-- split` for what ending a span at each control instant changes in `crank_angle`.
//! REGPERF_FULL=1 turns the regulating modes' shortcuts off.

use std::hint::black_box;
use std::time::Instant as Clock;
use stirling_fmu::model::control::ControlMode;
use stirling_fmu::model::drive::DriveModel;
use stirling_fmu::model::params::TimeResolution;
use stirling_fmu::model::simulation::Simulation;
use stirling_fmu::presets;

#[derive(Clone, Copy, PartialEq)]
enum Case {
    Steady,
    Changing,
    Regulating,
    /// Cooled down to the set point, then held there (the sensor must settle on T_cold).
    Held,
}

/// The median of one run's 1 s steps \[µs\], after a warm-up.
fn median_us(
    mode: ControlMode,
    resolution: TimeResolution,
    case: Case,
    shortcuts: bool,
    steps: usize,
) -> f64 {
    let changing = matches!(case, Case::Changing | Case::Regulating);
    let preset = presets::built_in("omega").expect("omega");
    let (mut p, mut inputs) = (preset.parameters, preset.inputs);
    p.drive.model = DriveModel::Bldc;
    p.control.mode = mode;
    p.time_resolution = resolution;
    let base = inputs.T_cold;
    // Steady: held at the set point. Changing: scripts/bench's case (T_setpoint stays 80 K, the
    // PI at speed_min). Regulating: T_cold about the set point, the PI moving every instant.
    match case {
        Case::Steady => inputs.T_setpoint = base,
        Case::Changing => {}
        Case::Regulating => inputs.T_setpoint = base + 0.03,
        Case::Held => inputs.T_setpoint = base,
    }
    let mut s = Simulation::new(p, inputs, 0.0).expect("valid");
    s.set_regulation_shortcuts(shortcuts);
    if case == Case::Held {
        // From 5 K above, 0.5 K a step, then a minute for the sensor (τ = 1 s) to settle.
        for k in 0..70 {
            let mut at = inputs;
            at.T_cold = base + (5.0 - 0.5 * k as f64).max(0.0);
            s.advance(at, 1.0).expect("a step");
        }
    }
    let warm_up = 20;
    let mut times = Vec::with_capacity(steps);
    for k in 0..steps + warm_up {
        if changing {
            inputs.T_cold = base + 0.01 * (k % 7) as f64;
        }
        let t0 = Clock::now();
        s.advance(black_box(inputs), 1.0).expect("a step");
        let dt = t0.elapsed();
        if k >= warm_up {
            times.push(dt.as_secs_f64() * 1e6);
        }
    }
    if std::env::var("REGPERF_VERBOSE").is_ok() {
        let o = s.outputs();
        eprintln!(
            "  {mode:?} {resolution:?}: speed {} rad/s, limit {:?}, bus power {} W",
            o.speed_command, o.control.limit, o.cycle.bus_power
        );
    }
    black_box(s.outputs().cycle.bus_power);
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

/// What ending a span at every control instant changes in `crank_angle` (why an instant that
/// changes nothing still ends a span there): `speed` mode, 60 s in 1 s steps against the same
/// in 0.05 s steps, the relative differences of the energies and the cycle means.
fn split_difference() {
    let preset = presets::built_in("omega").expect("omega");
    let (mut p, mut inputs) = (preset.parameters, preset.inputs);
    p.drive.model = DriveModel::Bldc;
    inputs.speed = 200.0;
    let run = |h: f64| {
        let mut s = Simulation::new(p, inputs, 0.0).expect("valid");
        for _ in 0..(60.0 / h).round() as usize {
            s.advance(inputs, h).expect("a step");
        }
        *s.outputs()
    };
    let (whole, split) = (run(1.0), run(0.05));
    let rel = |a: f64, b: f64| (a / b - 1.0).abs();
    println!(
        "split_0.05s_vs_1s: energy.input {:.1e}, energy.net_cooling {:.1e}, energy.bus {:.1e}, cycle.net_cooling_power {:.1e}",
        rel(split.energy.input, whole.energy.input),
        rel(split.energy.net_cooling, whole.energy.net_cooling),
        rel(split.energy.bus, whole.energy.bus),
        rel(split.cycle.net_cooling_power, whole.cycle.net_cooling_power),
    );
}

fn main() {
    if std::env::args().nth(1).as_deref() == Some("split") {
        return split_difference();
    }
    let mut args = std::env::args().skip(1);
    let steps: usize = args.next().map_or(200, |a| a.parse().expect("STEPS"));
    let repeats: usize = args.next().map_or(3, |a| a.parse().expect("REPEATS"));
    // An optional filter: only the cases whose name contains it, and the speed mode's unless it
    // ends in '!' (for perf).
    let only = args.next().unwrap_or_default();
    let pattern = only.trim_end_matches('!').to_string();
    let modes = [
        ("speed", ControlMode::Speed),
        ("cold_temperature", ControlMode::ColdTemperature),
        ("bus_power", ControlMode::BusPower),
    ];
    let resolutions = [
        ("crank_angle", TimeResolution::CrankAngle),
        ("cycle_average", TimeResolution::CycleAverage),
    ];
    // REGPERF_FULL=1: the regulating modes' shortcuts off (the full evaluation).
    let shortcuts = std::env::var("REGPERF_FULL").map_or(true, |v| v != "1");
    let cases = [
        ("steady", Case::Steady),
        ("changing", Case::Changing),
        ("regulating", Case::Regulating),
        ("held", Case::Held),
    ];
    for (case, kind) in cases {
        for (rname, resolution) in resolutions {
            let mut speed_mode = 0.0;
            for (mname, mode) in modes {
                let name = format!("us_per_step_1s_{case}_{mname}_{rname}");
                if !name.contains(&pattern) && (mode != ControlMode::Speed || only.contains('!')) {
                    continue;
                }
                let mut runs: Vec<f64> = (0..repeats)
                    .map(|_| median_us(mode, resolution, kind, shortcuts, steps))
                    .collect();
                runs.sort_by(f64::total_cmp);
                let median = runs[runs.len() / 2];
                if mode == ControlMode::Speed {
                    speed_mode = median;
                }
                println!(
                    "{name}: {median:.2} ({:.2}–{:.2}; {:.2}x speed)",
                    runs[0],
                    runs[runs.len() - 1],
                    median / speed_mode
                );
            }
        }
    }
}
