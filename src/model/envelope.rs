//! The validity envelope and the regimes: where an operating point leaves the range a correlation
//! or the gas data were made for, or enters a regime other than cooling (T_cold ≥ T_hot, reversed
//! rotation). The model still evaluates there; these are notices, data for the caller to report
//! once, never errors.

use super::cycle::{CycleConstants, Model};
use super::params::HysteresisFunction;
use serde::{Deserialize, Serialize};

/// What a notice is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Category {
    /// A correlation's or the gas fits' range left.
    Validity,
    /// A regime other than cooling: T_cold ≥ T_hot, or the machine turning backwards.
    Regime,
    /// An input that is ignored or does not continue the path (the crank angle).
    Input,
}

impl Category {
    /// Every category.
    pub const ALL: [Category; 3] = [Category::Validity, Category::Regime, Category::Input];

    /// The category's name (lower case, one word).
    pub fn name(self) -> &'static str {
        match self {
            Category::Validity => "validity",
            Category::Regime => "regime",
            Category::Input => "input",
        }
    }
}

/// A notice a simulation raised: its category, the key it is raised once under, and the reason.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Notice {
    pub category: Category,
    /// What it is about (each key is raised once per simulation).
    pub key: String,
    /// The full reason.
    pub message: String,
}

/// Regenerator Reynolds numbers of Tanaka et al.'s oscillating-flow wire-mesh data (about 10 to
/// 2000, based on the hydraulic diameter), within which eqs. (12) and (16) were fitted.
pub const REGENERATOR_REYNOLDS: (f64, f64) = (10.0, 2000.0);
/// Blasius' friction factor holds up to about this Reynolds number.
pub const BLASIUS_MAX_REYNOLDS: f64 = 1.0e5;
/// Kornhauser & Smith fitted their Nusselt correlation for Pe_ω above this.
pub const KORNHAUSER_MIN_PECLET: f64 = 100.0;

/// One reason to warn.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    pub category: Category,
    /// What is out of range (warned once per simulation).
    pub key: &'static str,
    /// The full reason.
    pub message: String,
}

/// Every envelope violation and regime notice at these cycle constants.
pub fn check(model: &Model, c: &CycleConstants) -> Vec<Warning> {
    let mut out = regimes(c);
    let gas = model.gas.validity();
    let op = c.operating_point;
    let species = || format!("{:?}", model.gas.species).to_lowercase();
    for (key, name, t) in [
        ("T_cold", "T_cold", op.T_cold),
        ("T_hot", "T_hot", op.T_hot),
    ] {
        if t < gas.temperature_min || t > gas.temperature_max {
            out.push(Warning {
                category: Category::Validity,
                key,
                message: format!(
                    "{name} = {t} K is outside the {} property fits' range {}..{} K",
                    species(),
                    gas.temperature_min,
                    gas.temperature_max
                ),
            });
        }
    }
    if c.min_pressure < gas.pressure_min || c.max_pressure > gas.pressure_max {
        out.push(Warning {
            category: Category::Validity,
            key: "pressure",
            message: format!(
                "the pressure swing {:.4e}..{:.4e} Pa leaves the {} property fits' range {:.1e}..{:.1e} Pa",
                c.min_pressure,
                c.max_pressure,
                species(),
                gas.pressure_min,
                gas.pressure_max
            ),
        });
    }
    let (lo, hi) = REGENERATOR_REYNOLDS;
    let re = c.regenerator_reynolds_max;
    if op.speed != 0.0 && (re < lo || re > hi) {
        out.push(Warning {
            category: Category::Validity,
            key: "regenerator_reynolds",
            message: format!(
                "the regenerator Reynolds number (at the largest flow) {re:.3} is outside {lo}..{hi}, the range of Tanaka's wire-mesh correlations"
            ),
        });
    }
    let p = &model.parameters;
    if p.options.hysteresis_function == HysteresisFunction::Kornhauser
        && op.speed != 0.0
        && c.hysteresis_peclet < KORNHAUSER_MIN_PECLET
    {
        out.push(Warning {
            category: Category::Validity,
            key: "hysteresis_peclet",
            message: format!(
                "the gas-spring Peclet number {:.3} is below {KORNHAUSER_MIN_PECLET}, where Kornhauser & Smith's fit was made",
                c.hysteresis_peclet
            ),
        });
    }
    for (key, name, bundle, viscosity) in [
        (
            "cooler_reynolds",
            "cooler",
            &model.geometry.cooler,
            c.hot.viscosity,
        ),
        (
            "freezer_reynolds",
            "freezer",
            &model.geometry.freezer,
            c.cold.viscosity,
        ),
        (
            "passage_reynolds",
            "passage",
            &model.geometry.passage,
            c.hot.viscosity,
        ),
    ] {
        if bundle.flow_area <= 0.0 {
            continue;
        }
        let re = bundle.reynolds(c.max_regenerator_flow, viscosity);
        if re > BLASIUS_MAX_REYNOLDS {
            out.push(Warning {
                category: Category::Validity,
                key,
                message: format!(
                    "the {name} Reynolds number {re:.4e} exceeds {BLASIUS_MAX_REYNOLDS:e}, the range of the Blasius friction factor"
                ),
            });
        }
    }
    out
}

/// The regime notices: T_cold ≥ T_hot (keys `T_cold_not_below_T_hot`) and a negative speed
/// (`reversed_rotation`).
fn regimes(c: &CycleConstants) -> Vec<Warning> {
    let op = c.operating_point;
    let mut out = Vec::new();
    if op.T_cold >= op.T_hot {
        out.push(Warning {
            category: Category::Regime,
            key: "T_cold_not_below_T_hot",
            message: format!(
                "T_cold = {} K is not below T_hot = {} K: the same equations run (the leaks between the ends vanish at equal temperatures and reverse beyond; the Carnot fraction is then <= 0 by its convention)",
                op.T_cold, op.T_hot
            ),
        });
    }
    if op.speed < 0.0 {
        out.push(Warning {
            category: Category::Regime,
            key: "reversed_rotation",
            message: format!(
                "speed = {} rad/s: the machine turns backwards (the crank angle decreases, the phase relation reverses, the expansion end is heated by the cycle)",
                op.speed
            ),
        });
    }
    out
}
