//! Regression tests of issue 11 in the FMI layer: notices that inform, bounded work per call,
//! refusals without a trace, whole-or-refused states, no non-finite value behind an OK, C-style
//! call traces.

use super::super::logger::tests::{memory_sink, Record};
use super::*;
use crate::model::params::{CrankAngleSource, NoticeStatus};
use crate::presets;
use std::sync::{Arc, Mutex};

type Records = Arc<Mutex<Vec<Record>>>;

fn instance() -> (Instance, Records) {
    let (sink, records) = memory_sink();
    let args = Instantiation::named("envelope", false);
    (Instance::instantiate(args, sink).unwrap(), records)
}

fn vr(name: &str) -> u32 {
    variables::by_name(name).unwrap().value_reference
}

/// An instance in Initialization Mode with the values of a built-in preset set.
fn with_preset(name: &str) -> (Instance, Records) {
    let (mut inst, records) = instance();
    assert_eq!(inst.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    let preset = presets::built_in(name).unwrap();
    inst.state.parameters = preset.parameters;
    inst.state.inputs = preset.inputs;
    (inst, records)
}

fn in_category(records: &Records, category: &str) -> Vec<Record> {
    records
        .lock()
        .unwrap()
        .iter()
        .filter(|r| r.1 == category)
        .cloned()
        .collect()
}

fn bytes(inst: &mut Instance) -> Vec<u8> {
    state::serialize(&inst.get_state().unwrap())
}

/// Each `notice_status` and the status a call that logs a notice returns with it.
const ESCALATIONS: [(NoticeStatus, Status); 4] = [
    (NoticeStatus::Ok, Status::Ok),
    (NoticeStatus::Warning, Status::Warning),
    (NoticeStatus::Discard, Status::Discard),
    (NoticeStatus::Error, Status::Error),
];

/// The PPG-102 leaves two ranges at initialization (the helium fits' pressure and the
/// regenerator Reynolds range): logged as notices, and by default fmi2OK (it was fmi2Warning).
#[test]
fn notices_inform_and_notice_status_escalates() {
    for (choice, expected) in ESCALATIONS {
        let (mut inst, records) = with_preset("ppg102");
        inst.state.parameters.notice_status = choice;
        assert_eq!(inst.exit_initialization_mode(), expected, "{choice:?}");
        assert_eq!(inst.phase(), StepComplete, "a notice is not a refusal");
        let notices = in_category(&records, "logNoticeRange");
        assert!(notices.len() >= 2, "{notices:?}");
        assert!(notices.iter().all(|r| r.0 == expected));
        assert!(
            in_category(&records, "logStatusWarning").is_empty(),
            "notices are not warnings"
        );
        // Each notice is logged once: the next steps are quiet.
        assert_eq!(inst.do_step(0.0, 0.01, false), Status::Ok);
        assert_eq!(in_category(&records, "logNoticeRange").len(), notices.len());
    }
}

#[test]
fn notice_status_is_an_enumeration_parameter_settable_before_initialization() {
    let (mut inst, _) = instance();
    let v = vr("notice_status");
    assert_eq!(inst.set_integer(&[v], &[2]), Status::Ok);
    assert_eq!(inst.state.parameters.notice_status, NoticeStatus::Warning);
    assert_eq!(inst.set_integer(&[v], &[5]), Status::Discard);
    let mut x = [0];
    inst.setup_experiment(None, 0.0, None);
    inst.enter_initialization_mode();
    assert_eq!(inst.get_integer(&[v], &mut x), Status::Ok);
    assert_eq!(x, [2]);
    assert_eq!(
        variables::start_parameters().notice_status,
        NoticeStatus::Ok
    );
}

/// An ignored crank_angle input (integrated source) and a crank-angle jump (input source) are
/// notices in their own categories, once each, with fmi2OK.
#[test]
fn crank_angle_notices_are_ok_and_once() {
    let (mut inst, records) = with_preset("omega");
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    for k in 0..3 {
        let t = k as f64 * 0.01;
        assert_eq!(inst.set_real(&[vr("crank_angle")], &[1.0 + t]), Status::Ok);
        assert_eq!(inst.do_step(t, 0.01, false), Status::Ok);
    }
    let ignored = in_category(&records, "logNoticeIgnoredInput");
    assert_eq!(ignored.len(), 1, "{ignored:?}");
    assert_eq!(ignored[0].0, Status::Ok);

    let (mut inst, records) = with_preset("omega");
    inst.state.parameters.crank_angle_source = CrankAngleSource::Input;
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    for k in 0..3 {
        let t = k as f64 * 0.01;
        assert_eq!(
            inst.set_real(&[vr("crank_angle")], &[3.0 * k as f64]),
            Status::Ok
        );
        assert_eq!(inst.do_step(t, 0.01, false), Status::Ok);
    }
    let jumps = in_category(&records, "logNoticeCrankAngleJump");
    assert_eq!(jumps.len(), 1, "{jumps:?}");
}

/// T_cold >= T_hot and a negative speed simulate: set through fmi2SetReal in Step Complete,
/// each regime is logged once, in its own category, by the model's notice (no second source in
/// the FMI layer), with the status notice_status chooses; the step's work is kept either way.
#[test]
fn regime_and_reversed_rotation_notices_are_logged_once_end_to_end() {
    for (choice, expected) in ESCALATIONS {
        let (mut inst, records) = with_preset("omega");
        inst.state.parameters.notice_status = choice;
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        let (mut t, h) = (0.0, 0.01);
        assert_eq!(inst.do_step(t, h, false), Status::Ok);
        t += h;
        let t_hot = inst.state.inputs.T_hot;
        assert_eq!(inst.set_real(&[vr("T_cold")], &[t_hot + 5.0]), Status::Ok);
        assert_eq!(inst.do_step(t, h, false), expected, "{choice:?}");
        t += h;
        assert_eq!(inst.time(), t, "the step was taken ({choice:?})");
        assert_eq!(inst.set_real(&[vr("speed")], &[-50.0]), Status::Ok);
        assert_eq!(inst.do_step(t, h, false), expected, "{choice:?}");
        t += h;
        for _ in 0..5 {
            assert_eq!(inst.do_step(t, h, false), Status::Ok, "once ({choice:?})");
            t += h;
        }
        let regime = in_category(&records, "logNoticeRegime");
        let reversed = in_category(&records, "logNoticeReversedRotation");
        assert_eq!(regime.len(), 1, "{regime:?}");
        assert_eq!(reversed.len(), 1, "{reversed:?}");
        assert!(regime[0].2.contains("T_cold"), "{regime:?}");
        assert!(reversed[0].2.contains("backwards"), "{reversed:?}");
        let mut x = [0.0];
        assert_eq!(
            inst.get_real(&[vr("cycle.net_cooling_power")], &mut x),
            Status::Ok
        );
        assert!(x[0].is_finite());
    }
}

/// A doStep refused after the inputs were looked at leaves no trace: before, the ignored-input
/// notice was recorded first and the state grew from 1216 to 1401 bytes.
#[test]
fn a_refused_step_leaves_the_state_byte_identical() {
    let (mut inst, records) = with_preset("omega");
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    assert_eq!(inst.do_step(0.0, 0.01, false), Status::Ok);
    let before = bytes(&mut inst);
    // A changed crank_angle (ignored: a notice on the way) and a temperature the model refuses
    // (set directly: no set call would accept it).
    inst.state.inputs.crank_angle = 2.0;
    inst.state.inputs.T_cold = -5.0;
    assert_eq!(inst.do_step(0.01, 0.01, false), Status::Error);
    assert!(last_message(&records).contains("input refused"));
    assert!(in_category(&records, "logNoticeIgnoredInput").is_empty());
    inst.state.inputs = presets::built_in("omega").unwrap().inputs;
    assert_eq!(bytes(&mut inst), before);
    for (t, h) in [
        (0.5, 0.01),
        (0.01, -1.0),
        (0.01, f64::NAN),
        (f64::INFINITY, 0.01),
    ] {
        assert_eq!(inst.do_step(t, h, false), Status::Error);
        assert_eq!(bytes(&mut inst), before, "doStep({t}, {h})");
    }
    assert_eq!(inst.do_step(0.01, 0.01, false), Status::Ok);
}

fn last_message(records: &Records) -> String {
    records.lock().unwrap().last().unwrap().2.clone()
}

/// Substeps marched by the instance so far (the model's count).
fn substeps_done(inst: &Instance) -> f64 {
    inst.substeps_marched()
}

/// A step that needs more substeps than the bound stops at the bound with fmi2Discard and the
/// time reached; the instance goes on from there. With the revolution cache whole revolutions
/// cost nothing, so the bound is reached with the cache off (every substep marched).
#[test]
fn work_per_call_is_bounded() {
    let (mut inst, records) = with_preset("omega");
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst.set_max_substeps(5_000.0);
    let sim = inst.state.simulation.as_mut().unwrap();
    sim.set_revolution_cache(false);
    for (speed, h) in [(188.5, 1e9), (1000.0, 1e9), (-1000.0, 1e9)] {
        let before = substeps_done(&inst);
        let t = inst.time();
        assert_eq!(inst.set_real(&[vr("speed")], &[speed]), Status::Ok);
        let status = inst.do_step(t, h, false);
        let reached = inst
            .get_real_status(StatusKind::LastSuccessfulTime)
            .unwrap();
        assert_eq!(status, Status::Discard, "speed {speed}, h {h}");
        assert!(last_message(&records).contains("bound of work per call"));
        assert!(reached > t && reached < t + h, "{t} {reached}");
        assert!(substeps_done(&inst) - before <= 5_000.0, "speed {speed}");
        assert_eq!(inst.get_boolean_status(StatusKind::Terminated), Ok(false));
        assert_eq!(inst.phase(), StepComplete);
    }
    // The importer may go on from the time reached, with a smaller step.
    assert_eq!(inst.set_real(&[vr("speed")], &[188.5]), Status::Ok);
    let t = inst.time();
    assert_eq!(inst.do_step(t, 0.01, false), Status::Ok);
    let mut x = [0.0];
    assert_eq!(inst.get_real(&[vr("pressure")], &mut x), Status::Ok);
    assert!(x[0].is_finite());
}

/// The default bound: a 1e9 s step at 3000 rpm marching every substep stops within it; with
/// the revolution cache (the default) the same step is whole revolutions, taken in full.
#[test]
fn the_default_bound_stops_a_huge_step() {
    for cache in [false, true] {
        let (mut inst, _) = with_preset("omega");
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        let sim = inst.state.simulation.as_mut().unwrap();
        sim.set_revolution_cache(cache);
        assert_eq!(inst.set_real(&[vr("speed")], &[314.159]), Status::Ok);
        let expected = if cache { Status::Ok } else { Status::Discard };
        assert_eq!(inst.do_step(0.0, 1e9, false), expected, "cache {cache}");
        assert!(
            substeps_done(&inst) <= MAX_SUBSTEPS_PER_STEP,
            "cache {cache}"
        );
        assert_eq!(inst.time() == 1e9, cache);
    }
}

/// OMEGA with its drive holding a lumped 0.1 kg copper tip at 80 K under 0.3 W from 300 K, in
/// `resolution`: every instant of a 0.05 s internal grid a new operating point.
fn lumped_instance(resolution: crate::model::params::TimeResolution) -> (Instance, Records) {
    use crate::model::cold_head::{ColdHeadModel, Material};
    let (mut inst, records) = with_preset("omega");
    let p = &mut inst.state.parameters;
    p.time_resolution = resolution;
    p.drive.model = crate::model::drive::DriveModel::Bldc;
    p.control.mode = crate::model::control::ControlMode::ColdTemperature;
    p.control.period = 0.05;
    p.cold_head.model = ColdHeadModel::Lumped;
    p.cold_head.material = Material::CopperOfhc;
    p.cold_head.mass = 0.1;
    p.cold_head.start_temperature = 300.0;
    inst.state.inputs.T_setpoint = 80.0;
    inst.state.inputs.heat_load = 0.3;
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    (inst, records)
}

/// On the internal grid (the lumped cold head, a regulating mode) the bound counts the
/// instants' work too: a step past it stops at an instant of the grid with fmi2Discard, and
/// the calls that go on from there end where one unbounded call ends, bit for bit (the state's
/// bytes). Both time resolutions; the default bound takes a 1000 s step at a control period
/// of 0.05 s whole.
#[test]
fn grid_steps_stop_at_the_bound_and_go_on_bit_for_bit() {
    use crate::model::params::TimeResolution;
    for resolution in [TimeResolution::CycleAverage, TimeResolution::CrankAngle] {
        let (mut whole, _) = lumped_instance(resolution);
        assert_eq!(
            whole.do_step(0.0, 100.0, false),
            Status::Ok,
            "{resolution:?}"
        );
        let (mut bounded, records) = lumped_instance(resolution);
        bounded.set_max_substeps(50_000.0);
        let (mut t, mut calls) = (0.0, 0);
        while t < 100.0 {
            let status = bounded.do_step(t, 100.0 - t, false);
            let reached = bounded.time();
            calls += 1;
            if status == Status::Discard {
                assert!(last_message(&records).contains("bound of work per call"));
                assert_eq!(
                    bounded.get_real_status(StatusKind::LastSuccessfulTime),
                    Ok(reached)
                );
                let k = reached / 0.05;
                assert!(
                    (k - k.round()).abs() < 1e-6,
                    "{resolution:?}: at {reached} s"
                );
            } else {
                assert_eq!(status, Status::Ok);
            }
            assert!(reached > t, "{resolution:?}: no progress at {t} s");
            t = reached;
        }
        assert!(calls >= 10, "{resolution:?}: {calls} calls");
        assert_eq!(bytes(&mut bounded), bytes(&mut whole), "{resolution:?}");
        let (mut long, _) = lumped_instance(resolution);
        assert_eq!(
            long.do_step(0.0, 1000.0, false),
            Status::Ok,
            "{resolution:?}"
        );
    }
}

/// Instants that keep the operating point count too: held at its set point in `crank_angle`
/// (where each instant ends a span), a long step stops at the bound on instants.
#[test]
fn cheap_instants_are_bounded_too() {
    use crate::model::params::TimeResolution;
    let (mut inst, records) = with_preset("omega");
    inst.state.parameters.time_resolution = TimeResolution::CrankAngle;
    inst.state.parameters.control.mode = crate::model::control::ControlMode::ColdTemperature;
    inst.state.parameters.control.period = 0.05;
    inst.state.inputs.T_setpoint = inst.state.inputs.T_cold;
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    inst.set_max_instants(1000);
    assert_eq!(inst.do_step(0.0, 1e9, false), Status::Discard);
    assert!(last_message(&records).contains("1000 control instants"));
    let reached = inst.time();
    assert!((reached - 1000.0 * 0.05).abs() < 1e-9, "{reached}");
    assert_eq!(inst.do_step(reached, 1.0, false), Status::Ok);
}

/// A driven crank angle far out (beyond the input's declared range; 1.6e17 rad and more is
/// beyond what a shaft position holds) is refused, never marched (it once looped for ever).
#[test]
fn huge_crank_angles_do_not_hang() {
    let (mut inst, _) = with_preset("omega");
    inst.state.parameters.crank_angle_source = CrankAngleSource::Input;
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    let before = bytes(&mut inst);
    for theta in [1.6e17, 2e17, 1e300, -1e300] {
        inst.state.inputs.crank_angle = theta;
        assert_eq!(inst.do_step(0.0, 0.01, false), Status::Error, "{theta}");
    }
    inst.state.inputs.crank_angle = 0.0;
    assert_eq!(bytes(&mut inst), before);
}

/// Replaces every occurrence of `old`'s bytes in a serialized state's payload by `new`'s and
/// recomputes the checksum: a crafted state that passes the CRC (None if `old` is not stored
/// as such: a derived output, or a total kept as a compensated sum).
fn craft(bytes: &[u8], old: f64, new: f64) -> Option<Vec<u8>> {
    let (old, new) = (old.to_le_bytes(), new.to_le_bytes());
    let body = bytes.len() - 4;
    let mut out = bytes[..body].to_vec();
    let mut found = 0;
    for i in 0..out.len().saturating_sub(7) {
        if out[i..i + 8] == old {
            out[i..i + 8].copy_from_slice(&new);
            found += 1;
        }
    }
    if found == 0 {
        return None;
    }
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Some(out)
}

/// States with a valid checksum but NaN or 1e300 in the simulation's own numbers are refused
/// with a reason; everything accepted steps and reads out finitely.
#[test]
fn crafted_states_are_refused() {
    let (mut inst, records) = with_preset("omega");
    assert_eq!(inst.exit_initialization_mode(), Status::Ok);
    // 31 steps of 140.4 substeps: the shaft between grid points.
    for k in 0..31 {
        assert_eq!(inst.do_step(k as f64 * 0.013, 0.013, false), Status::Ok);
    }
    let good = bytes(&mut inst);
    let sim = inst.state.simulation.as_ref().unwrap();
    let (shaft, out) = (sim.shaft(), *sim.outputs());
    assert!(
        shaft.fraction > 0.0,
        "the shaft between grid points: {shaft:?}"
    );
    let numbers = [
        ("shaft position", shaft.fraction),
        ("average", out.cycle.input_power),
        ("average", out.cycle.COP),
        ("total", out.energy.input),
        ("total", out.energy.net_cooling),
        ("time", sim.time()),
    ];
    for (what, x) in numbers {
        for bad in [f64::NAN, f64::INFINITY, 1e300, -1e300] {
            let Some(crafted) = craft(&good, x, bad) else {
                assert!(
                    !matches!(what, "shaft position" | "time"),
                    "{what} not in the state"
                );
                continue;
            };
            let result = inst.deserialize(&crafted);
            if what != "shaft position" && bad.is_finite() {
                // A huge but finite average, total or time is not refused as such (no
                // physical bound is declared for them); accepted, it must step and read out
                // finitely.
                if let Ok(s) = result {
                    check_steps_finitely(s);
                }
                continue;
            }
            assert!(result.is_err(), "{what} = {bad} accepted");
            assert!(last_message(&records).contains("refused"));
        }
    }
    assert!(inst.deserialize(&good).is_ok());
}

fn check_steps_finitely(state: InstanceState) {
    let (mut b, _) = instance();
    assert_eq!(b.set_state(&state), Status::Ok);
    let reals = real_value_references();
    let mut x = vec![0.0; reals.len()];
    let t = b.time();
    let step = b.do_step(t, 0.01, false);
    if b.get_real(&reals, &mut x) == Status::Ok {
        assert!(
            x.iter().all(|v| v.is_finite()),
            "after a step returning {step:?}"
        );
    }
}

/// fmi2SetupExperiment refuses a non-finite tolerance: such a state could not be restored.
#[test]
fn non_finite_tolerances_are_refused() {
    for tol in [f64::NAN, f64::INFINITY, -1.0] {
        let (mut inst, records) = instance();
        let before = bytes(&mut inst);
        assert_eq!(inst.setup_experiment(Some(tol), 0.0, None), Status::Error);
        assert!(last_message(&records).contains("tolerance"));
        assert_eq!(bytes(&mut inst), before);
    }
    let (mut inst, _) = instance();
    assert_eq!(inst.setup_experiment(Some(1e-6), 0.0, None), Status::Ok);
    let b = bytes(&mut inst);
    assert!(inst.deserialize(&b).is_ok());
}

/// Values inside the declared ranges that break the model (speed 1e200, T_hot 1e100, T_cold
/// 5e-324) never give a non-finite value with fmi2OK, before or after the failed step.
#[test]
fn no_non_finite_value_behind_an_ok() {
    let reals = real_value_references();
    for (name, x) in [("speed", 1e200), ("T_hot", 1e100), ("T_cold", 5e-324)] {
        let (mut inst, _) = with_preset("omega");
        assert_eq!(inst.exit_initialization_mode(), Status::Ok);
        let set = inst.set_real(&[vr(name)], &[x]);
        let step = inst.do_step(0.0, 0.01, false);
        let mut out = vec![0.0; reals.len()];
        let got = inst.get_real(&reals, &mut out);
        if got == Status::Ok {
            assert!(
                out.iter().all(|v| v.is_finite()),
                "{name} = {x}: {set:?} {step:?}"
            );
        }
    }
}

/// Call traces print values as a C/FMI user reads them, not Rust's Option and Debug forms.
#[test]
fn call_traces_read_like_c() {
    let (sink, records) = memory_sink();
    let args = Instantiation::named("trace", true);
    let mut inst = Instance::instantiate(args, sink).unwrap();
    inst.setup_experiment(None, 0.0, Some(1.0));
    inst.set_real(&[vr("speed")], &[200.0]);
    let log: Vec<String> = records
        .lock()
        .unwrap()
        .iter()
        .map(|r| r.2.clone())
        .collect();
    let all = log.join("\n");
    assert!(all.contains("instanceName = \"trace\""), "{all}");
    assert!(all.contains("fmuResourceLocation = NULL"), "{all}");
    assert!(all.contains("loggingOn = fmi2True"), "{all}");
    assert!(
        all.contains("tolerance = (none), startTime = 0, stopTime = 1)"),
        "{all}"
    );
    assert!(all.contains("value = {200})"), "{all}");
    for rust in ["None", "Some(", "1.0", "[", "true"] {
        assert!(!all.contains(rust), "{rust} in {all}");
    }
}
