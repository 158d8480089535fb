//! The calibrated OMEGA values are derived, not typed in (issue #2): the least-squares fit
//! reproduces `modelDescription/presets/omega.ssv`.

mod common;
use common::{preset, rel};
use stirling_fmu::model::calibration::{calibrate, OMEGA_TARGETS};
use stirling_fmu::model::params::RegeneratorFlowMode;

/// The preset stores the fit rounded to four significant digits: 0.05 % covers the rounding.
#[test]
fn fit_reproduces_the_calibrated_preset() {
    let (mut base, inputs) = preset("omega-uncalibrated");
    base.options.regenerator_flow_mode = RegeneratorFlowMode::Instant;
    let start = (base.regenerator.wire_diameter, base.friction.multiplier);
    let fit = calibrate(&base, inputs.operating_point(), &OMEGA_TARGETS, start);
    println!("{fit:?}");
    let (calibrated, _) = preset("omega");
    assert!(rel(fit.wire_diameter, calibrated.regenerator.wire_diameter) < 5e-4);
    assert!(rel(fit.friction_multiplier, calibrated.friction.multiplier) < 5e-4);
    // The three targets are met to within 1 % each (two unknowns, three targets).
    assert!(
        fit.residuals.iter().all(|r| r.abs() < 0.01),
        "{:?}",
        fit.residuals
    );
    // Exactly the three calibrated things differ from the uncalibrated preset.
    let mut undone = calibrated;
    undone.regenerator.wire_diameter = base.regenerator.wire_diameter;
    undone.friction.multiplier = base.friction.multiplier;
    assert_eq!(undone, base);
}

/// The fit does not depend on where it starts.
#[test]
fn fit_is_independent_of_the_start() {
    let (mut base, inputs) = preset("omega-uncalibrated");
    base.options.regenerator_flow_mode = RegeneratorFlowMode::Instant;
    let op = inputs.operating_point();
    let a = calibrate(&base, op, &OMEGA_TARGETS, (25e-6, 1.2));
    let b = calibrate(&base, op, &OMEGA_TARGETS, (50e-6, 2.5));
    assert!(rel(a.wire_diameter, b.wire_diameter) < 1e-6);
    assert!(rel(a.friction_multiplier, b.friction_multiplier) < 1e-6);
}
