//! Prints the library's steady cycle of a preset as JSON: the reference the FMU tests compare
//! with. Usage: `cargo run --release --example cycle -- [PRESET|FILE.ssv] [name=value ...]`.

use stirling_fmu::model::cycle::Model;
use stirling_fmu::model::simulation::steady_cycle;
use stirling_fmu::presets;
use stirling_fmu::variables::{by_name, BaseType, NamedValue};

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "omega".into());
    let preset = presets::built_in(&which)
        .map(Ok)
        .unwrap_or_else(|| presets::load(std::path::Path::new(&which)))
        .unwrap_or_else(|e| panic!("{e}"));
    let (mut parameters, mut inputs) = (preset.parameters, preset.inputs);
    for arg in args {
        let (name, text) = arg.split_once('=').expect("name=value");
        let info = by_name(name).unwrap_or_else(|| panic!("no variable {name}"));
        let value = match info.base {
            BaseType::Real => NamedValue::Real(text.parse().expect("a number")),
            BaseType::Integer => NamedValue::Integer(text.parse().expect("an integer")),
            BaseType::Boolean => NamedValue::Boolean(text == "true" || text == "1"),
            BaseType::Enumeration => NamedValue::Enumeration(text.to_string()),
        };
        let set = if matches!(name, "crank_angle" | "speed" | "T_cold" | "T_hot") {
            inputs.set_named(name, &value)
        } else {
            parameters.set_named(name, &value)
        };
        set.unwrap_or_else(|e| panic!("{e}"));
    }
    let model = Model::new(parameters).unwrap_or_else(|e| panic!("{e}"));
    let constants = model
        .cycle_constants(inputs)
        .unwrap_or_else(|e| panic!("{e}"));
    let (_, averages, balance) = steady_cycle(&model, &constants);
    let json = serde_json::json!({
        "preset": which,
        "cycle": averages,
        "gas_mass": constants.gas_mass,
        "max_pressure": constants.max_pressure,
        "min_pressure": constants.min_pressure,
        "regenerator_reynolds_max": constants.regenerator_reynolds_max,
        "regenerator_effectiveness": constants.regenerator_effectiveness,
        "hysteresis_peclet": constants.hysteresis_peclet,
        "energy_residual": balance.energy_residual,
        "exergy_residual": balance.exergy_residual,
    });
    println!("{}", serde_json::to_string_pretty(&json).expect("json"));
}
