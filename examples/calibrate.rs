//! Runs the OMEGA calibration (model reference §13.2) and prints the fitted values in the form of
//! `modelDescription/presets/omega.ssv`. Usage: `cargo run --release --example calibrate`.

use stirling_fmu::model::calibration::{calibrate, OMEGA_TARGETS};
use stirling_fmu::model::params::RegeneratorFlowMode;
use stirling_fmu::model::presets;

fn main() {
    let preset = presets::parse(presets::OMEGA_UNCALIBRATED_SSV).expect("preset");
    let mut base = preset.parameters;
    // The calibration's discrete choice: the regenerator flow loss evaluated time-resolved.
    base.options.regenerator_flow_mode = RegeneratorFlowMode::Instant;
    let start = (base.regenerator.wire_diameter, base.friction.multiplier);
    let fit = calibrate(
        &base,
        preset.inputs.operating_point(),
        &OMEGA_TARGETS,
        start,
    );
    println!("regenerator.wire_diameter = {:.6e} m", fit.wire_diameter);
    println!("friction.multiplier = {:.6}", fit.friction_multiplier);
    println!(
        "relative residuals: input power {:+.3e}, net cooling {:+.3e}, friction share {:+.3e} ({} iterations)",
        fit.residuals[0], fit.residuals[1], fit.residuals[2], fit.iterations
    );
}
