//! Property tests (proptest) of a standard's C ABI: random call sequences with random values,
//! extreme and non-finite ones included, and crafted states with valid checksums. After every
//! call:
//!
//! - no DoStep marches more crank-angle substeps than the bound (counted from the angle the
//!   model turned, not from wall time);
//! - an OK getter (of every Real variable, of the arrays) never comes with a non-finite value,
//!   and every Real the core can read with OK is finite;
//! - a refused call (Discard or Error with its reason logged, other than the substep bound and a
//!   failure of the model, which are work done) leaves the serialized state byte-identical;
//! - a saved, stepped and restored state comes back byte for byte;
//! - nothing panics (no Fatal).
//!
//! Failures shrink to a minimal sequence. The case count (256 per standard) is small enough for
//! the valgrind memcheck of `scripts/test`, which lowers it further; `PROPTEST_CASES` sets it.

use super::{references, Abi, Call, Harness};
use crate::fmi::core::logger::Status;
use crate::variables::{self, BaseType};
use proptest::prelude::*;
use proptest::test_runner::TestRunner;

/// The bound of work per call in these tests (the default is 1e6; smaller keeps them fast).
const MAX_SUBSTEPS: f64 = 2_000.0;

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => prop::sample::select(vec![
            f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0, 5e-324, 1e-300, -1.0, 1.0,
            77.0, 150.0, 290.0, 400.0, 1000.0, 188.5, 314.159, 6e5, 1e9, 1.6e17, 2e17, 1e100,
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

fn call<A: Abi>() -> impl Strategy<Value = Call> {
    let integers = vec![-1, 0, 1, 2, 3, 4, 5, 36, 360, i64::from(i32::MAX), 1 << 40];
    prop_oneof![
        1 => (prop::option::of(value()), prop::option::of(step_size()))
            .prop_map(|(tolerance, stop)| Call::Setup { tolerance, start: 0.0, stop }),
        1 => Just(Call::Enter),
        2 => Just(Call::Exit),
        3 => Just(Call::Initialize),
        6 => (any::<usize>(), value()).prop_map(|(k, x)| Call::SetReals {
            vr: [real_target::<A>(k), 0],
            values: [x, 0.0],
            n: 1,
        }),
        1 => (any::<usize>(), prop::sample::select(integers), any::<bool>())
            .prop_map(|(k, value, wide)| Call::SetInteger { vr: pick(BaseType::Integer, k), value, wide }),
        1 => (any::<usize>(), any::<i32>())
            .prop_map(|(k, value)| Call::SetBoolean { vr: pick(BaseType::Boolean, k), value }),
        6 => (
            prop::sample::select(vec![0.0, 0.0, 0.0, 1e-6, -1.0, f64::NAN]),
            step_size(),
            prop::bool::weighted(0.1),
        )
            .prop_map(|(offset, h, null_outputs)| Call::DoStep {
                offset,
                h,
                no_set_prior: false,
                null_outputs,
            }),
        2 => Just(Call::GetAllReals),
        1 => (prop::collection::vec(0..8usize, 1..4), prop::sample::select(vec![0, 0, 0, -1, 1]))
            .prop_map(|(picks, miscount)| Call::GetArrays { picks, miscount }),
        1 => (any::<usize>(), any::<bool>()).prop_map(|(k, wide)| Call::GetInteger { vr: pick(BaseType::Integer, k), wide }),
        1 => Just(Call::Terminate),
        1 => Just(Call::Reset),
        2 => (any::<usize>(), value()).prop_map(|(offset, value)| Call::Crafted { offset, value }),
        1 => Just(Call::RoundTrip),
        1 => any::<usize>().prop_map(Call::Unsupported),
    ]
}

/// Makes one call and checks the properties after it.
fn check<A: Abi>(harness: &mut Harness<A>, call: &Call) -> Result<(), TestCaseError> {
    harness.prepare(call);
    let before = harness.serialized();
    let marched = harness.instance().substeps_marched();
    harness.take_log();
    let status = harness.run(call).map_err(TestCaseError::fail)?;
    let log = harness.take_log();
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
        .unwrap_or(256)
}

/// Random call sequences through the standard's ABI keep the properties of this module; most
/// get to Step Complete first (Setup, Enter, Exit after a short random prefix), where most of
/// the work is. Panics with the minimal failing sequence.
pub(crate) fn random_sequences_keep_the_properties<A: Abi>() {
    let config = ProptestConfig {
        cases: cases(),
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    let sequences = (
        prop::collection::vec(call::<A>(), 0..4),
        prop::collection::vec(call::<A>(), 1..24),
    );
    let start = Call::to_step_complete();
    let result = TestRunner::new(config).run(&sequences, |(prefix, calls)| {
        let mut harness = Harness::<A>::new(c"props", false);
        harness.instance().set_max_substeps(MAX_SUBSTEPS);
        for call in prefix.iter().chain(&start).chain(&calls) {
            check(&mut harness, call)?;
        }
        Ok(())
    });
    if let Err(e) = result {
        panic!("{}: {e}", A::STANDARD);
    }
}
