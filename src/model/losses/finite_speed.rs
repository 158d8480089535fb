//! Piston finite-speed loss of Petrescu et al., eqs. (20)–(21): the gas pressure on a moving
//! piston differs from the bulk pressure by Δp = p a |w_p| / c, a = √(3γ), c = √(3 r T).

use crate::model::lanes::Real;

/// a/c [s/m] for a gas of ratio of specific heats `gamma` \[1\], gas constant `gas_constant`
/// [J/(kg K)] at the piston-side temperature `temperature` \[K\].
pub fn a_over_c(gamma: f64, gas_constant: f64, temperature: f64) -> f64 {
    (3.0 * gamma).sqrt() / (3.0 * gas_constant * temperature).sqrt()
}

/// Instantaneous loss rate p (a/c) w_p² A_p \[W\] at pressure `pressure` \[Pa\], piston speed
/// `piston_speed` [m/s] and piston area `piston_area` \[m²\], for one point or two side by side
/// ([`crate::model::lanes`]).
#[inline]
pub fn instant_power<T: Real>(pressure: T, a_over_c: f64, piston_speed: T, piston_area: f64) -> T {
    pressure * a_over_c * piston_speed * piston_speed * piston_area
}

/// Mean-value variant: W = 2 Δp V_c0 per cycle with Δp = p_mean (a/c) w̄_p, w̄_p = 2 Z_p n;
/// returns the power \[W\] at cycle frequency `frequency` \[Hz\].
pub fn mean_power(
    mean_pressure: f64,
    a_over_c: f64,
    piston_stroke: f64,
    swept_volume: f64,
    frequency: f64,
) -> f64 {
    let mean_speed = 2.0 * piston_stroke * frequency;
    2.0 * mean_pressure * a_over_c * mean_speed * swept_volume * frequency
}
