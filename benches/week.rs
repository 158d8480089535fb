//! The FMU's own time for a simulated week at 1 s steps (604 800 doSteps), in each control mode
//! and time resolution, held at the set point and during a cooldown: the sum of the fmi2DoStep
//! durations on the FMI core (the C ABI's shell adds a guard of a few ns), timed call by call
//! with no Python and no input handling inside the timing. `scripts/bench` runs it (`cargo bench
//! --features bench --bench week -- OUT.json`) and prints the figures from OUT.json.
//!
//! The settings are those of `scripts/bench`'s fmpy figures, the same in every mode so that the
//! modes compare: the FMU's start values (the calibrated OMEGA preset) with `drive.model = bldc`,
//! T_cold = T_setpoint = 80 K, and in `bus_power` mode a demand equal to the `cycle.bus_power`
//! of the speed mode at that point (constant and feasible: the speed it gives is the speed
//! input's).
//! - `steady`: the inputs constant all week.
//! - `cooldown`: T_cold changed before every step (fmi2SetReal, outside the timing) to
//!   T_setpoint + 0.01 (k mod 7) K, as the fmpy figures `us_per_dostep_1s_changing_*` do: every
//!   step at a new operating point, as during a cooldown, with the controller near its set point.
//!
//! The figure is the sum of the doSteps' wall durations, as a master would see them; on a shared
//! machine other processes preempt some steps and inflate it, so the record also holds this
//! thread's CPU time over the loop (the doSteps and the fmi2SetReal calls, a few ns each): what
//! the FMU itself costs.
//!
//! - `lumped_steady`, `lumped_cooldown`: the FMU's own cold head (`cold_head.model = lumped`,
//!   0.1 kg of OFHC copper, 0.3 W of heat load, T_cold ignored), in `speed` and
//!   `cold_temperature` mode: settled (started at 80 K and run 20 000 s before the timing: at its
//!   set point, or in `speed` mode near its own equilibrium) or cooling down from 300 K. Every
//!   instant of the node's grid (`control.period`, 0.05 s) holds a new temperature while it
//!   moves.
//!
//! A run stops at a simulated week, or at a wall-time budget: the first simulated hour is always
//! run; if the week would take more than `BUDGET_S` of FMU time at that rate, the rest is not run
//! and the week is extrapolated from the hour (both input sequences repeat within a minute, so
//! the hour is representative), and the record says so.

use std::fs;
use std::time::Instant as Clock;
use stirling_fmu::fmi::core::instance::{FmuType, Instance, Instantiation};
use stirling_fmu::fmi::core::logger::Status;
use stirling_fmu::fmi::fmi2::abi::VOCABULARY;
use stirling_fmu::model::cold_head::ColdHeadModel;
use stirling_fmu::model::params::{ControlMode, DriveModel, TimeResolution};
use stirling_fmu::variables;

/// A week of 1 s steps.
const WEEK_STEPS: usize = 7 * 24 * 3600;
/// Steps always run before the week is extrapolated: one simulated hour.
const HOUR_STEPS: usize = 3600;
/// 1 s steps run before a settled node's week: the loop's slowest mode decays a decade in some
/// 1000 s, and the node settles to its last bits in about 12 000 s.
const SETTLE_STEPS: usize = 20_000;
/// A week projected to take longer than this [s] of FMU time is extrapolated from its first hour.
const BUDGET_S: f64 = 60.0;

fn vr(name: &str) -> u32 {
    variables::by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference
}

/// An instance in Step Complete at t = 0 with the bench's settings in `mode` and `resolution`.
fn started(
    mode: ControlMode,
    resolution: TimeResolution,
    bus_power_demand: f64,
    node: Node,
) -> Instance {
    let args = Instantiation {
        vocabulary: &VOCABULARY,
        instance_name: Some("week"),
        fmu_type: FmuType::CoSimulation,
        guid: Some(variables::GUID),
        resource_location: None,
        logging_on: false,
    };
    let mut inst = Instance::instantiate(args, Box::new(|_, _, _| {})).expect("instantiated");
    assert_eq!(inst.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    let integers = [
        (vr("control.mode"), mode.to_fmi()),
        (vr("time_resolution"), resolution.to_fmi()),
        (vr("drive.model"), DriveModel::Bldc.to_fmi()),
    ];
    for (r, value) in integers {
        assert_eq!(inst.set_integer(&[r], &[value]), Status::Ok);
    }
    let reals = [
        (vr("T_cold"), set_point()),
        (vr("bus_power_demand"), bus_power_demand),
    ];
    for (r, value) in reals {
        assert_eq!(inst.set_real(&[r], &[value]), Status::Ok);
    }
    if node != Node::Input {
        let lumped = ColdHeadModel::Lumped.to_fmi();
        assert_eq!(
            inst.set_integer(&[vr("cold_head.model")], &[lumped]),
            Status::Ok
        );
        let start = match node {
            Node::Cooldown => 300.0,
            _ => set_point(),
        };
        for (name, value) in [("cold_head.start_temperature", start), ("heat_load", 0.3)] {
            assert_eq!(inst.set_real(&[vr(name)], &[value]), Status::Ok);
        }
    }
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    if node == Node::Settled {
        for k in 0..SETTLE_STEPS {
            assert!(matches!(
                inst.do_step(k as f64, 1.0, true),
                Status::Ok | Status::Warning
            ));
        }
    }
    inst
}

/// The cold head: the T_cold input, or the FMU's lumped node settled or cooling down.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Node {
    Input,
    Settled,
    Cooldown,
}

/// T_setpoint's start value [K].
fn set_point() -> f64 {
    variables::start_inputs().T_setpoint
}

/// The speed mode's cycle.bus_power at the set point after a minute [W]: the bus_power demand.
fn feasible_demand(resolution: TimeResolution) -> f64 {
    let mut inst = started(ControlMode::Speed, resolution, 0.0, Node::Input);
    for k in 0..60 {
        assert_eq!(inst.do_step(k as f64, 1.0, true), Status::Ok);
    }
    let mut power = [0.0];
    assert_eq!(
        inst.get_real(&[vr("cycle.bus_power")], &mut power),
        Status::Ok
    );
    assert!(power[0] > 0.0, "bus power {}", power[0]);
    power[0]
}

/// This thread's CPU time [s].
fn thread_cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec, which `t` is; the clock exists on Linux.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    assert_eq!(status, 0, "clock_gettime(CLOCK_THREAD_CPUTIME_ID)");
    t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64
}

/// One run: the FMU time of the week [s], the steps run, and whether the week is extrapolated,
/// with the cold head `node`.
fn week(
    mode: ControlMode,
    resolution: TimeResolution,
    cooldown: bool,
    demand: f64,
    node: Node,
) -> Record {
    let mut inst = started(mode, resolution, demand, node);
    let t0 = inst.time();
    let t_cold = [vr("T_cold")];
    let mut fmu = 0.0;
    let mut steps = 0;
    let cpu_start = thread_cpu_seconds();
    while steps < WEEK_STEPS {
        if cooldown && node == Node::Input {
            let value = set_point() + 0.01 * (steps % 7) as f64;
            assert_eq!(inst.set_real(&t_cold, &[value]), Status::Ok);
        }
        let start = Clock::now();
        let status = inst.do_step(t0 + steps as f64, 1.0, true);
        fmu += start.elapsed().as_secs_f64();
        assert!(matches!(status, Status::Ok | Status::Warning), "{status:?}");
        steps += 1;
        if steps == HOUR_STEPS && fmu * (WEEK_STEPS / HOUR_STEPS) as f64 > BUDGET_S {
            break;
        }
    }
    Record {
        name: format!(
            "week_fmu_s_{}_{}_{}{}",
            mode.name(),
            resolution.name(),
            if node == Node::Input { "" } else { "lumped_" },
            if cooldown { "cooldown" } else { "steady" }
        ),
        seconds: fmu * WEEK_STEPS as f64 / steps as f64,
        cpu_seconds: (thread_cpu_seconds() - cpu_start) * WEEK_STEPS as f64 / steps as f64,
        steps,
    }
}

struct Record {
    name: String,
    /// FMU time of the week [s] (measured, or extrapolated from `steps`).
    seconds: f64,
    /// This thread's CPU time over the loop, for the week [s] (likewise).
    cpu_seconds: f64,
    steps: usize,
}

fn main() {
    // `cargo bench` passes `--bench`; the output file is the first other argument.
    let out = std::env::args()
        .skip(1)
        .find(|a| !a.starts_with("--"))
        .unwrap_or_else(|| "target/bench/week.json".into());
    let mut lines = Vec::new();
    for resolution in [TimeResolution::CrankAngle, TimeResolution::CycleAverage] {
        let demand = feasible_demand(resolution);
        for mode in [
            ControlMode::Speed,
            ControlMode::ColdTemperature,
            ControlMode::BusPower,
        ] {
            let nodes: &[Node] = match mode {
                ControlMode::BusPower => &[Node::Input],
                _ => &[Node::Input, Node::Settled, Node::Cooldown],
            };
            for (cooldown, node) in nodes.iter().flat_map(|&n| match n {
                Node::Input => vec![(false, n), (true, n)],
                Node::Settled => vec![(false, n)],
                Node::Cooldown => vec![(true, n)],
            }) {
                let r = week(mode, resolution, cooldown, demand, node);
                eprintln!(
                    "{}: {:.3} s, CPU {:.3} s ({} steps{})",
                    r.name,
                    r.seconds,
                    r.cpu_seconds,
                    r.steps,
                    if r.steps < WEEK_STEPS {
                        ", extrapolated"
                    } else {
                        ""
                    }
                );
                lines.push(format!(
                    "  \"{}\": {{\"seconds\": {}, \"cpu_seconds\": {}, \"steps\": {}, \"week_steps\": {WEEK_STEPS}, \"bus_power_demand\": {demand}}}",
                    r.name, r.seconds, r.cpu_seconds, r.steps
                ));
            }
        }
    }
    fs::write(&out, format!("{{\n{}\n}}\n", lines.join(",\n"))).expect("written");
}
