//! Property tests (proptest) of a standard's C ABI: random call sequences with random, often
//! invalid, values (extreme and non-finite ones included), states saved, restored, corrupted and
//! crafted with valid checksums, logging on. The project's one random call-sequence generator:
//! failures shrink to a minimal sequence. After every call:
//!
//! - no DoStep marches more crank-angle substeps than the bound (counted from the angle the
//!   model turned, not from wall time);
//! - an OK getter (of every Real variable, of the arrays) never comes with a non-finite value,
//!   and every Real the core can read with OK is finite;
//! - a refused call (Discard or Error with its reason logged, other than the substep bound and a
//!   failure of the model, which are work done) leaves the serialized state byte-identical;
//! - a saved, stepped and restored state comes back byte for byte;
//! - nothing panics (no Fatal);
//! - every message logged has a declared category, a status the standard has (never Pending),
//!   and the standard's form (FMI 2: a printf format, every `%` escaped).
//!
//! And over all the cases, every kind of outcome is reached (OK, Warning, Discard, Error), not
//! only refusals.
//!
//! It replaced two generators (a hand-rolled one with the message checks, logging on; this one
//! with the state checks, logging off), which found different defects. Injected one at a time:
//! FMI 2's `%` left unescaped was found by the hand-rolled one only, SetFMUstate not rewinding
//! the simulation by this one only, and a refused two-value Set that kept the first value by
//! neither (it needs two values and the state check together); this generator finds all three. The case count (2048 per standard, about 0.2 s) is small enough for the
//! valgrind memcheck of `scripts/test`, which halves it; `PROPTEST_CASES` sets it.

use super::{references, Abi, Call, Harness};
use crate::fmi::core::logger::{Status, DECLARED_CATEGORIES};
use crate::variables::{self, BaseType};
use proptest::prelude::*;
use proptest::test_runner::{TestRng, TestRunner};
use std::cell::Cell;

/// The bound of work per call in these tests (the default is 1e6; smaller keeps them fast).
const MAX_SUBSTEPS: f64 = 2_000.0;

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![
            f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, 5e-324, 1e-300, -1.0, 1.0,
            77.0, 150.0, 290.0, 400.0, 1000.0, 188.5, -188.5, 314.159, 6e5, 1e9, 1.6e17, 2e17, 1e100,
            1e200, 1e300, -1e300,
        ]),
        1 => any::<f64>(),
        2 => 0.0..1000.0f64,
    ]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![1e-3, 0.01, 0.1, 1.0, 1e3, 1e9]),
        1 => value(),
    ]
}

/// Which of the inputs, the other Real variables and the arrays a SetReal picks (the inputs most
/// often).
fn real_target<A: Abi>(k: usize) -> u32 {
    let inputs = ["speed", "T_cold", "T_hot", "crank_angle"];
    let mut others = references(BaseType::Real);
    others.extend(A::ARRAYS);
    if k % 8 != 0 {
        variables::by_name(inputs[k % inputs.len()])
            .unwrap()
            .value_reference
    } else {
        others[k % others.len()]
    }
}

fn pick(base: BaseType, k: usize) -> u32 {
    let v = references(base);
    v[k % v.len()]
}

/// A value reference of `base`: a variable's most often, else an unknown one.
fn reference(base: BaseType) -> impl Strategy<Value = u32> {
    prop_oneof![
        15 => any::<usize>().prop_map(move |k| pick(base, k)),
        1 => prop::sample::select(vec![9_999, u32::MAX]),
    ]
}

fn call<A: Abi>() -> impl Strategy<Value = Call> {
    let integers = vec![
        -1,
        0,
        1,
        2,
        3,
        4,
        5,
        36,
        360,
        i64::from(i32::MAX),
        -(1 << 31),
        1 << 40,
    ];
    prop_oneof![
        1 => (prop::option::of(value()), prop::sample::select(vec![0.0, 0.5, -1.0, f64::NAN]),
              prop::option::of(step_size()))
            .prop_map(|(tolerance, start, stop)| Call::Setup { tolerance, start, stop }),
        1 => Just(Call::Enter),
        2 => Just(Call::Exit),
        3 => Just(Call::Initialize),
        6 => (any::<[usize; 2]>(), value(), value(), 0..3usize).prop_map(|(k, x, y, n)| Call::SetReals {
            vr: [real_target::<A>(k[0]), real_target::<A>(k[1])],
            values: [x, y],
            n,
        }),
        1 => (reference(BaseType::Integer), prop::sample::select(integers), any::<bool>())
            .prop_map(|(vr, value, wide)| Call::SetInteger { vr, value, wide }),
        1 => (reference(BaseType::Boolean), prop::sample::select(vec![0, 1, -7]))
            .prop_map(|(vr, value)| Call::SetBoolean { vr, value }),
        6 => (
            prop::sample::select(vec![0.0, 0.0, 0.0, 1e-13, 1e-6, 0.3, -1.0, f64::NAN]),
            step_size(),
            prop::bool::weighted(0.1),
            prop::bool::weighted(0.1),
        )
            .prop_map(|(offset, h, no_set_prior, null_outputs)| Call::DoStep {
                offset,
                h,
                no_set_prior,
                null_outputs,
            }),
        2 => Just(Call::GetAllReals),
        1 => (prop::collection::vec(0..8usize, 1..4), prop::sample::select(vec![0, 0, 0, -1, 1]))
            .prop_map(|(picks, miscount)| Call::GetArrays { picks, miscount }),
        1 => (reference(BaseType::Integer), any::<bool>()).prop_map(|(vr, wide)| Call::GetInteger { vr, wide }),
        1 => reference(BaseType::Boolean).prop_map(|vr| Call::GetBoolean { vr }),
        1 => Just(Call::GetState),
        1 => Just(Call::SetState),
        1 => (prop::option::of(any::<usize>()), prop::option::weighted(0.25, any::<usize>()))
            .prop_map(|(flip, cut)| Call::Reserialize { flip, cut }),
        1 => Just(Call::Terminate),
        1 => Just(Call::Reset),
        1 => (any::<bool>(), 0..2usize, 0..3usize).prop_map(|(on, n, from)| Call::DebugLogging { on, n, from }),
        1 => prop::sample::select(vec![2, 0]).prop_map(|kind| Call::GetRealStatus { kind }),
        2 => (any::<usize>(), value()).prop_map(|(offset, value)| Call::Crafted { offset, value }),
        1 => Just(Call::RoundTrip),
        1 => any::<usize>().prop_map(Call::Unsupported),
    ]
}

/// The calls before the random ones: half of the sequences set a notice_status of their own
/// (its escalations are the only Warnings of FMI 3, whose EnterInitializationMode has the
/// experiment); most then go to Step Complete, where most of the work is.
fn start() -> impl Strategy<Value = Vec<Call>> {
    let notice_status = variables::by_name("notice_status").unwrap().value_reference;
    (
        prop::option::of(prop::sample::select(vec![1, 2, 2, 3, 4])),
        prop::bool::weighted(0.9),
    )
        .prop_map(move |(escalate, step_complete)| {
            let mut calls: Vec<Call> = escalate
                .map(|value| Call::SetInteger {
                    vr: notice_status,
                    value,
                    wide: true,
                })
                .into_iter()
                .collect();
            if step_complete {
                calls.extend(Call::to_step_complete());
            }
            calls
        })
}

/// Makes one call and checks the properties after it; counts its status in `outcomes`.
fn check<A: Abi>(
    harness: &mut Harness<A>,
    call: &Call,
    outcomes: &[Cell<usize>; 5],
) -> Result<(), TestCaseError> {
    harness.prepare(call);
    let before = harness.serialized();
    let marched = harness.instance().substeps_marched();
    harness.take_log();
    let status = harness.run(call).map_err(TestCaseError::fail)?;
    let log = harness.take_log();
    if let Some(s) = status {
        outcomes[s as usize].set(outcomes[s as usize].get() + 1);
    }
    for (s, category, message) in &log {
        prop_assert!(
            DECLARED_CATEGORIES.contains(&category.as_str()),
            "{}",
            category
        );
        prop_assert!(
            *s < 5,
            "status {} logged (Pending never is): {}",
            s,
            message
        );
        prop_assert!(
            A::well_formed_message(message),
            "after {:?}: {}",
            call,
            message
        );
    }
    let inst = harness.instance();
    if let Call::DoStep { .. } = call {
        let done = inst.substeps_marched() - marched;
        prop_assert!(
            done <= MAX_SUBSTEPS + 1.0,
            "{:?} marched {} substeps",
            call,
            done
        );
    }
    // Every value readable with OK is finite.
    let v = references(BaseType::Real);
    let mut out = vec![0.0; v.len()];
    if inst.get_real(&v, &mut out) == Status::Ok {
        prop_assert!(out.iter().all(|x| x.is_finite()), "after {:?}", call);
    }
    // A refusal logs its reason under logStatusDiscard or logStatusError; the bound of work and
    // a failure of the model log there too but are work done, and a notice escalated by
    // notice_status logs under its logNotice* category.
    let refused = matches!(status, Some(Status::Discard | Status::Error))
        && log.iter().any(|(_, category, message)| {
            (category == "logStatusDiscard" || category == "logStatusError")
                && !message.contains("bound of work per call")
                && !message.contains("the model failed")
        });
    if refused {
        let after = harness.serialized();
        prop_assert!(
            after == before,
            "{:?} refused ({:?}) but changed the state: {:?}",
            call,
            status,
            log
        );
    }
    Ok(())
}

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2048)
}

/// Random call sequences through the standard's ABI keep the properties of this module, and
/// reach every kind of outcome. Panics with the minimal failing sequence.
pub(crate) fn random_sequences_keep_the_properties<A: Abi>() {
    let cases = cases();
    let config = ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    let sequences = (
        prop::collection::vec(call::<A>(), 0..4),
        start(),
        prop::collection::vec(call::<A>(), 1..24),
    );
    let outcomes: [Cell<usize>; 5] = Default::default();
    // A fixed seed: a failure and the outcome counts reproduce.
    let rng = TestRng::deterministic_rng(config.rng_algorithm);
    let result = TestRunner::new_with_rng(config, rng).run(&sequences, |(prefix, start, calls)| {
        let mut harness = Harness::<A>::new(c"props", true);
        harness.instance().set_max_substeps(MAX_SUBSTEPS);
        for call in prefix.iter().chain(&start).chain(&calls) {
            check(&mut harness, call, &outcomes)?;
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{}: {e}", A::STANDARD);
    }
    let outcomes = outcomes.map(Cell::into_inner);
    eprintln!(
        "{}: {cases} cases; OK, Warning, Discard, Error, Fatal: {outcomes:?}",
        A::STANDARD
    );
    // Thresholds per case, far below those of 2048 cases: every kind of outcome is reached.
    let per = |n: f64| (n * f64::from(cases)) as usize;
    for (outcome, n) in [
        (Status::Ok, per(1.0)),
        (Status::Error, per(1.0)),
        (Status::Discard, per(0.05)),
        (Status::Warning, per(0.005)),
    ] {
        assert!(
            outcomes[outcome as usize] > n,
            "{}: {outcome:?} only {} times: {outcomes:?}",
            A::STANDARD,
            outcomes[outcome as usize]
        );
    }
}
