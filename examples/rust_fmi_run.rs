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

mod common;
use common::{start_values, Run, Start};

/// Notes a call that did not return fmi2OK.
fn note(statuses: &mut Vec<String>, call: &str, r: Result<Fmi2Res, Fmi2Error>) {
    if !matches!(r, Ok(Fmi2Res::OK)) {
        statuses.push(format!("{call}: {r:?}"));
    }
}

fn main() {
    let run = Run::from_args("rust_fmi_run");
    let (steps, h, outputs) = (run.steps, run.step_size, &run.outputs);
    let import: Fmi2Import = fmi::import::from_path(&run.fmu).expect("the FMU imports");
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
    for (name, r, value) in start_values(&run.preset) {
        let status = match value {
            Start::Real(x) => inst.set_real(&[r], &[x]),
            Start::Integer(x) | Start::Enumeration(x) => inst.set_integer(&[r], &[x]),
            Start::Boolean(x) => inst.set_boolean(&[r], &[i32::from(x)]),
        };
        note(&mut statuses, name, status);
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
            inst.get_real(outputs, &mut values),
        );
        rows.push(values);
    }
    note(&mut statuses, "terminate", inst.terminate());
    let json = serde_json::json!({ "rows": rows, "statuses": statuses });
    println!("{json}");
}
