//! Many random call sequences from a fixed-seed generator (a failure reproduces), with random,
//! often invalid, arguments: cheap enough for thousands of sequences, also under valgrind.

use super::{references, Abi, Call, Harness};
use crate::fmi::core::logger::{Status, DECLARED_CATEGORIES};
use crate::variables::BaseType;

/// xorshift64*: a fixed-seed generator, so that a failure reproduces.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[self.below(items.len())]
    }
    fn coin(&mut self) -> bool {
        self.below(2) == 0
    }
}

/// The references a call picks from: every variable of the type, the standard's arrays, and
/// two unknown ones.
fn pool<A: Abi>(base: BaseType) -> Vec<u32> {
    let arrays = if base == BaseType::Real {
        A::ARRAYS
    } else {
        &[]
    };
    let mut vr = references(base);
    vr.extend(arrays.iter().chain(&[9_999, u32::MAX]));
    vr
}

/// The value reference of a variable.
fn named(name: &str) -> u32 {
    crate::variables::by_name(name)
        .expect("declared")
        .value_reference
}

/// How many sequences [`random_call_sequences_never_crash`] runs per standard (10 000;
/// `RANDOM_SEQUENCES` sets it, as the memory check of `scripts/test` does).
fn count() -> usize {
    std::env::var("RANDOM_SEQUENCES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(10_000)
}

/// One random call (weights as the FMU's users make them: steps and sets most often).
fn call<A: Abi>(rng: &mut Rng, reals: &[u32], integers: &[u32], booleans: &[u32]) -> Call {
    let real_values = [
        f64::NAN,
        f64::INFINITY,
        -1.0,
        0.0,
        1e-300,
        1e-4,
        0.002,
        0.014,
        0.5,
        0.9,
        1.0,
        60.0,
        77.0,
        150.0,
        188.5,
        290.0,
        400.0,
        6e5,
        1e9,
    ];
    let int_values = [
        -1,
        0,
        1,
        2,
        3,
        4,
        5,
        6,
        36,
        360,
        1_000_001,
        -(1 << 31),
        1 << 40,
    ];
    let step_sizes = [
        0.01,
        1.0 / 30.0,
        0.07,
        1e-7,
        0.0,
        -0.01,
        f64::NAN,
        f64::INFINITY,
    ];
    match rng.below(24) {
        0 => Call::Setup {
            tolerance: None,
            start: rng.pick(&[0.0, 0.5, -1.0, f64::NAN]),
            stop: rng.coin().then(|| rng.pick(&[0.0, 0.2, 10.0])),
        },
        1 => Call::Enter,
        2 | 3 => Call::Exit,
        4..=7 => Call::DoStep {
            offset: rng.pick(&[0.0, 0.0, 1e-13, 0.3, f64::NAN]),
            h: rng.pick(&step_sizes),
            no_set_prior: rng.coin(),
            null_outputs: rng.below(16) == 0,
        },
        // An input half of the time, with values in its range that often raise a notice (a
        // reversed rotation, a cold end at or above the hot one, a range left): what
        // notice_status escalates.
        8 | 9 => {
            let inputs = [
                ("speed", [-188.5, 0.0, 188.5, 1000.0]),
                ("T_cold", [77.0, 290.0, 400.0, 1.0]),
                ("T_hot", [290.0, 77.0, 1000.0, 320.0]),
                ("crank_angle", [0.0, 1.0, -3.0, 1e9]),
            ];
            let mut target = || match rng.coin() {
                true => {
                    let (name, values) = rng.pick(&inputs);
                    (named(name), rng.pick(&values))
                }
                false => (rng.pick(reals), rng.pick(&real_values)),
            };
            let (a, b) = (target(), target());
            Call::SetReals {
                vr: [a.0, b.0],
                values: [a.1, b.1],
                n: rng.below(3),
            }
        }
        10 => Call::SetInteger {
            vr: rng.pick(integers),
            value: rng.pick(&int_values),
            wide: rng.coin(),
        },
        11 => Call::SetBoolean {
            vr: rng.pick(booleans),
            value: rng.pick(&[0, 1, -7]),
        },
        12 => Call::GetAllReals,
        13 => Call::GetState,
        14 => Call::SetState,
        15 => Call::Reserialize {
            flip: rng.coin().then(|| rng.next() as usize),
            cut: (rng.below(4) == 0).then(|| rng.next() as usize),
        },
        16 => Call::Reset,
        17 => Call::Terminate,
        18 => Call::DebugLogging {
            on: rng.coin(),
            n: rng.below(2),
            from: rng.below(3),
        },
        19 => Call::GetRealStatus {
            kind: rng.pick(&[2, 0]),
        },
        20 => Call::GetArrays {
            picks: (0..rng.below(3) + 1).map(|_| rng.below(6)).collect(),
            miscount: rng.pick(&[0, 0, 0, -1, 1]),
        },
        21 => match rng.coin() {
            true => Call::GetInteger {
                vr: rng.pick(integers),
                wide: rng.coin(),
            },
            false => Call::GetBoolean {
                vr: rng.pick(booleans),
            },
        },
        22 => Call::Unsupported(rng.below(A::UNSUPPORTED)),
        _ => Call::GetAllReals,
    }
}

/// Random sequences of calls through the standard's C ABI, logging on: no panic (no Fatal), no
/// crash, no non-finite value after an OK getter, every message with a declared category and in
/// the standard's form (FMI 2: `%` escaped), and every kind of outcome reached, not only
/// refusals.
pub(crate) fn random_call_sequences_never_crash<A: Abi>() {
    let (reals, integers, booleans) = (
        pool::<A>(BaseType::Real),
        pool::<A>(BaseType::Integer),
        pool::<A>(BaseType::Boolean),
    );
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut statuses = [0usize; 5];
    let sequences = count();
    for sequence in 0..sequences {
        let mut harness = Harness::<A>::new(c"abi", true);
        // Half of the sequences start in Step Complete, with a notice_status of their own (its
        // escalations are the only Warnings of FMI 3, whose EnterInitializationMode has the
        // experiment).
        let mut start = Vec::new();
        if rng.coin() {
            start.push(Call::SetInteger {
                vr: named("notice_status"),
                value: rng.pick(&[1, 2, 2, 3, 4]),
                wide: true,
            });
            start.extend(Call::to_step_complete());
        }
        let random: Vec<Call> = (0..rng.below(24) + 1)
            .map(|_| call::<A>(&mut rng, &reals, &integers, &booleans))
            .collect();
        for call in start.into_iter().chain(random) {
            match harness.run(&call) {
                Ok(Some(s)) => statuses[s as usize] += 1,
                Ok(None) => {}
                Err(e) => panic!("{}, sequence {sequence}: {e}", A::STANDARD),
            }
        }
        for (s, category, message) in harness.take_log() {
            assert!(
                DECLARED_CATEGORIES.contains(&category.as_str()),
                "{category}"
            );
            assert!(s < 5, "status {s} logged (fmi2Pending never is): {message}");
            assert!(A::well_formed_message(&message), "{message}");
        }
    }
    // The thresholds are those of 10 000 sequences (about 150 000 calls), scaled to the count.
    // Warnings are rarer in FMI 3: only an escalated notice warns there (FMI 2 also warns at an
    // EnterInitializationMode without SetupExperiment).
    let per = |n: usize| n * sequences / 10_000;
    eprintln!(
        "{}: {sequences} sequences; OK, Warning, Discard, Error, Fatal: {statuses:?}",
        A::STANDARD
    );
    let at_least = [
        (Status::Ok, per(10_000)),
        (Status::Error, per(10_000)),
        (Status::Discard, per(100)),
        (Status::Warning, per(10)),
    ];
    for (outcome, n) in at_least {
        assert!(
            statuses[outcome as usize] > n,
            "{}: {outcome:?} only {} times: {statuses:?}",
            A::STANDARD,
            statuses[outcome as usize]
        );
    }
}
