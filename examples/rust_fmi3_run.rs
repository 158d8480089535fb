//! Runs the packaged FMI 3.0 FMU through rust-fmi's importer (the `fmi` crate with its `fmi3`
//! feature) on a fixed grid and prints the outputs as JSON, for `tests/python/test_fmi3.py`:
//!
//! ```text
//! cargo run --release --example rust_fmi3_run -- FMU3 PRESET STEPS STEP_SIZE OUTPUT...
//! ```
//!
//! Every parameter and input of the built-in preset is set in Initialization Mode (FMI 3 value
//! references: Integer and Enumeration moved by 100 000, Boolean by 200 000; enumerations as
//! Int64); then STEPS co-simulation steps of STEP_SIZE seconds from t = 0, reading the named
//! Float64 outputs after each, and at the end the pV-loop arrays in one fmi3GetFloat64 call. The
//! JSON holds `rows`, `pv` (the four arrays) and `statuses`: every call that did not return
//! fmi3OK, or a step with a flag set (empty when all were OK).
//!
//! rust-fmi 0.8's description parser (fmi-schema 0.8) is strict and incomplete for FMI 3.0: it
//! knows the `<BaseUnit>` attribute `K` as `k`, and a `<Float64>` variable without the `unit`,
//! `displayUnit`, `nominal`, `unbounded` and `relativeQuantity` attributes FMI 3.0 gives it, and
//! refuses what it does not know. So this importer unpacks the FMU itself and hands rust-fmi a
//! copy of the description with `K` lowered and those attributes of variables removed (only
//! rust-fmi's copy, which it reads for the token and the model identifier; the FMU and its
//! binary are the packaged ones).

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Error, Fmi3Model, Fmi3Res, GetSet};
use fmi::traits::FmiImport;
use stirling_fmu::model::cycle::pv_loop::PV_LOOP_POINTS;
use stirling_fmu::variables::{ARRAYS, BOOLEAN_OFFSET, INTEGER_OFFSET};

mod common;
use common::{start_values, Run, Start};

/// Notes a call that did not return fmi3OK.
fn note(statuses: &mut Vec<String>, call: &str, r: Result<Fmi3Res, Fmi3Error>) {
    if !matches!(r, Ok(Fmi3Res::OK)) {
        statuses.push(format!("{call}: {r:?}"));
    }
}

/// `xml` with the attributes `names` removed from every `<tag ...>` start tag.
fn strip_attributes(xml: &str, tag: &str, names: &[&str]) -> String {
    let open = format!("<{tag} ");
    let mut parts = xml.split(open.as_str());
    let mut out = parts.next().unwrap_or_default().to_string();
    for part in parts {
        let end = part.find('>').unwrap_or(part.len());
        let (head, rest) = part.split_at(end);
        let mut kept = String::new();
        // Attributes are `name="value"` separated by spaces; values hold no quotes here.
        for attribute in head.split_inclusive('"').collect::<Vec<_>>().chunks(2) {
            let text: String = attribute.concat();
            let name = text.trim_start().split('=').next().unwrap_or_default();
            if !names.contains(&name) {
                kept.push_str(&text);
            }
        }
        out.push_str(&open);
        out.push_str(kept.trim_start());
        out.push_str(rest);
    }
    out
}

/// The FMU at `path` unpacked, imported with the description rust-fmi 0.8 can read (see the
/// module doc).
fn unpack(path: &str) -> Fmi3Import {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let file = std::fs::File::open(path).expect("the FMU opens");
    zip::ZipArchive::new(file)
        .and_then(|mut z| z.extract(dir.path()))
        .expect("the FMU unpacks");
    let xml =
        std::fs::read_to_string(dir.path().join("modelDescription.xml")).expect("a description");
    let xml = xml
        .split("<BaseUnit ")
        .enumerate()
        .map(|(k, part)| match part.split_once("/>") {
            Some((head, rest)) if k > 0 => {
                format!(
                    "{}/>{rest}",
                    format!(" {head}")
                        .replace(" K=", " k=")
                        .replace(" A=", " a=")
                        .trim_start()
                )
            }
            _ => part.to_string(),
        })
        .collect::<Vec<_>>()
        .join("<BaseUnit ");
    let xml = strip_attributes(
        &xml,
        "Float64",
        &[
            "unit",
            "displayUnit",
            "nominal",
            "unbounded",
            "relativeQuantity",
        ],
    );
    Fmi3Import::new(dir, &xml).expect("rust-fmi reads the description")
}

fn main() {
    let run = Run::from_args("rust_fmi3_run");
    // Float64 value references are the same in FMI 2 and FMI 3.
    let (steps, h, outputs) = (run.steps, run.step_size, &run.outputs);
    let import = unpack(&run.fmu);
    let mut inst = import
        .instantiate_cs("rust-fmi3", false, false, false, false, &[])
        .expect("instantiate");
    let mut statuses = Vec::new();
    note(
        &mut statuses,
        "enter",
        inst.enter_initialization_mode(None, 0.0, None),
    );
    for (name, r, value) in start_values(&run.preset) {
        let status = match value {
            Start::Real(x) => inst.set_float64(&[r], &[x]),
            Start::Integer(x) => inst.set_int32(&[r + INTEGER_OFFSET], &[x]),
            Start::Enumeration(x) => inst.set_int64(&[r + INTEGER_OFFSET], &[i64::from(x)]),
            Start::Boolean(x) => inst.set_boolean(&[r + BOOLEAN_OFFSET], &[x]),
        };
        note(&mut statuses, name, status);
    }
    note(&mut statuses, "exit", inst.exit_initialization_mode());
    let mut rows = Vec::with_capacity(steps);
    for k in 0..steps {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        let t = k as f64 * h;
        let r = inst.do_step(
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        );
        note(&mut statuses, "do_step", r);
        if event || terminate || early {
            statuses.push(format!("do_step at {t}: flags {event} {terminate} {early}"));
        }
        let mut values = vec![0.0; outputs.len()];
        note(
            &mut statuses,
            "get_float64",
            inst.get_float64(outputs, &mut values),
        );
        rows.push(values);
    }
    let vrs: Vec<u32> = ARRAYS.iter().map(|a| a.value_reference).collect();
    let mut pv = vec![0.0; vrs.len() * PV_LOOP_POINTS];
    note(
        &mut statuses,
        "get_float64 (pV loop)",
        inst.get_float64(&vrs, &mut pv),
    );
    let pv: serde_json::Map<String, serde_json::Value> = ARRAYS
        .iter()
        .zip(pv.chunks(PV_LOOP_POINTS))
        .map(|(a, values)| (a.name.to_string(), serde_json::json!(values)))
        .collect();
    note(&mut statuses, "terminate", inst.terminate());
    let json = serde_json::json!({ "rows": rows, "pv": pv, "statuses": statuses });
    println!("{json}");
}
