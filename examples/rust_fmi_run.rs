//! Runs the packaged FMU through rust-fmi's importer (the `fmi` crate, as fmi-sim uses it) on a
//! fixed grid and prints the outputs as JSON, for the importer comparison of
//! `tests/python/test_importers.py`:
//!
//! ```text
//! cargo run --release --example rust_fmi_run -- FMU PRESET STEPS STEP_SIZE OUTPUT...
//! ```
//!
//! Every parameter and input of the built-in preset is set in Initialization Mode; then STEPS
//! steps of STEP_SIZE seconds from t = 0, reading the named Real outputs after each. The JSON
//! holds `rows` (one list of outputs per step) and `statuses`: every call that did not return
//! fmi2OK, as "call: status" (empty when all were OK).

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use stirling_fmu::model::outputs::Outputs;
use stirling_fmu::presets;
use stirling_fmu::variables::{self, BaseType, Causality};

/// Notes a call that did not return fmi2OK.
fn note(statuses: &mut Vec<String>, call: &str, r: Result<Fmi2Res, Fmi2Error>) {
    if !matches!(r, Ok(Fmi2Res::OK)) {
        statuses.push(format!("{call}: {r:?}"));
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 5 {
        eprintln!("usage: rust_fmi_run FMU PRESET STEPS STEP_SIZE OUTPUT...");
        std::process::exit(2);
    }
    let preset = presets::built_in(&args[1]).expect("a built-in preset");
    let steps: usize = args[2].parse().expect("STEPS");
    let h: f64 = args[3].parse().expect("STEP_SIZE");
    let outputs: Vec<u32> = args[4..]
        .iter()
        .map(|n| variables::by_name(n).expect("an output").value_reference)
        .collect();
    let import: Fmi2Import = fmi::import::from_path(&args[0]).expect("the FMU imports");
    let mut inst = import
        .instantiate_cs("rust-fmi", false, false)
        .expect("instantiate");
    let mut statuses = Vec::new();
    note(
        &mut statuses,
        "setup",
        inst.setup_experiment(None, 0.0, None),
    );
    note(&mut statuses, "enter", inst.enter_initialization_mode());
    let (p, i) = (&preset.parameters, &preset.inputs);
    for v in variables::VARIABLES
        .iter()
        .filter(|v| matches!(v.causality, Causality::Parameter | Causality::Input))
    {
        let r = v.value_reference;
        let status = match v.base {
            BaseType::Real => {
                let x = variables::get_real(r, p, i, &Outputs::default(), 0.0).unwrap();
                inst.set_real(&[r], &[x])
            }
            BaseType::Integer | BaseType::Enumeration => {
                inst.set_integer(&[r], &[variables::get_integer(r, p).unwrap()])
            }
            BaseType::Boolean => {
                let x = variables::get_boolean(r, p).unwrap();
                inst.set_boolean(&[r], &[i32::from(x)])
            }
        };
        note(&mut statuses, v.name, status);
    }
    note(&mut statuses, "exit", inst.exit_initialization_mode());
    let mut rows = Vec::with_capacity(steps);
    for k in 0..steps {
        note(
            &mut statuses,
            "do_step",
            inst.do_step(k as f64 * h, h, true),
        );
        let mut values = vec![0.0; outputs.len()];
        note(
            &mut statuses,
            "get_real",
            inst.get_real(&outputs, &mut values),
        );
        rows.push(values);
    }
    note(&mut statuses, "terminate", inst.terminate());
    let json = serde_json::json!({ "rows": rows, "statuses": statuses });
    println!("{json}");
}
