//! Calibration of the OMEGA preset (model reference §13.2): Levenberg–Marquardt least squares (nalgebra) of
//! the regenerator wire diameter and the friction multiplier against the paper's OMEGA results:
//! input power 1.35 W, net cooling 80.5 mW and a 17.0 % friction share of the input exergy.

use super::cycle::Model;
use super::params::{OperatingPoint, Parameters};
use super::simulation::steady_cycle;
use nalgebra::{Matrix2, Matrix3x2, Vector2, Vector3};

/// What the paper's text and figures fix for OMEGA (model reference §13.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Targets {
    /// Input power [W].
    pub input_power: f64,
    /// Net cooling power [W].
    pub net_cooling_power: f64,
    /// Mechanical-friction share of the input exergy [1].
    pub friction_exergy_share: f64,
}

/// The OMEGA targets of model reference §13.2.
pub const OMEGA_TARGETS: Targets = Targets {
    input_power: 1.35,
    net_cooling_power: 0.0805,
    friction_exergy_share: 0.170,
};

/// The fitted values and how well they meet the targets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// Regenerator wire diameter [m].
    pub wire_diameter: f64,
    /// Friction multiplier [1].
    pub friction_multiplier: f64,
    /// Relative residuals (input power, net cooling, friction share) at the fit [1].
    pub residuals: [f64; 3],
    /// Levenberg–Marquardt iterations taken.
    pub iterations: usize,
}

fn residuals(base: &Parameters, op: OperatingPoint, x: Vector2<f64>, t: &Targets) -> Vector3<f64> {
    let mut p = *base;
    p.regenerator.wire_diameter = x[0] * 1e-6;
    p.friction.multiplier = x[1];
    let Ok(model) = Model::new(p) else {
        return Vector3::repeat(1e3);
    };
    let Ok(c) = model.cycle_constants(op) else {
        return Vector3::repeat(1e3);
    };
    let a = steady_cycle(&model, &c).1;
    let share = a.exergy_loss.mechanical_friction / a.input_power;
    Vector3::new(
        a.input_power / t.input_power - 1.0,
        a.net_cooling_power / t.net_cooling_power - 1.0,
        share / t.friction_exergy_share - 1.0,
    )
}

/// Fits wire diameter and friction multiplier of `base` at `op` to `targets`, from
/// `start` = (wire diameter [m], multiplier [1]).
pub fn calibrate(
    base: &Parameters,
    op: OperatingPoint,
    targets: &Targets,
    start: (f64, f64),
) -> Calibration {
    // Work in µm so that both unknowns are of order one.
    let mut x = Vector2::new(start.0 * 1e6, start.1);
    let mut r = residuals(base, op, x, targets);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    for _ in 0..100 {
        iterations += 1;
        let mut jacobian = Matrix3x2::zeros();
        for j in 0..2 {
            let h = 1e-6 * x[j].abs().max(1.0);
            let mut xh = x;
            xh[j] += h;
            jacobian.set_column(j, &((residuals(base, op, xh, targets) - r) / h));
        }
        let jt = jacobian.transpose();
        let normal = jt * jacobian;
        let gradient = jt * r;
        let mut improved = false;
        for _ in 0..20 {
            let damped = normal + Matrix2::from_diagonal(&normal.diagonal()) * lambda;
            let Some(step) = damped.lu().solve(&(-gradient)) else {
                lambda *= 10.0;
                continue;
            };
            let candidate = x + step;
            let rc = residuals(base, op, candidate, targets);
            if rc.norm_squared() < r.norm_squared() {
                let small = step.norm() < 1e-12 * x.norm().max(1.0);
                x = candidate;
                r = rc;
                lambda = (lambda * 0.3).max(1e-12);
                improved = !small;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    Calibration {
        wire_diameter: x[0] * 1e-6,
        friction_multiplier: x[1],
        residuals: [r[0], r[1], r[2]],
        iterations,
    }
}
