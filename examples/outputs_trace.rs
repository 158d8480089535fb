//! Prints every output of a preset's simulation, one JSON line per step, in both time
//! resolutions, with T_cold changing along the run: a trace that two builds can compare bit for
//! bit (serde_json writes each f64 as its shortest exact decimal). Usage:
//! `cargo run --release --example outputs_trace -- PRESET > trace.jsonl`.

use stirling_fmu::model::params::TimeResolution;
use stirling_fmu::model::simulation::Simulation;
use stirling_fmu::presets;

fn main() {
    let which = std::env::args().nth(1).unwrap_or_else(|| "omega".into());
    let preset = presets::built_in(&which).unwrap_or_else(|| panic!("no preset {which}"));
    for resolution in [TimeResolution::CrankAngle, TimeResolution::CycleAverage] {
        let mut p = preset.parameters;
        p.time_resolution = resolution;
        let mut s = Simulation::new(p, preset.inputs, 0.0).expect("valid preset");
        let mut inputs = preset.inputs;
        for k in 0..60 {
            // Steps of 0.013 s (not a whole number of revolutions); T_cold changes every 10.
            if k % 10 == 9 {
                inputs.T_cold += 3.0;
            }
            s.advance(inputs, 0.013).expect("step");
            let line = serde_json::json!({ "step": k, "time": s.time(), "outputs": s.outputs() });
            println!("{line}");
        }
    }
}
