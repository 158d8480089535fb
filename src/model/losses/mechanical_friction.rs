//! Mechanical friction, eqs. (24)–(25): the CAFS mean-pressure-loss correlation of Hosseinzade &
//! Sayyaadi, or a mechanical efficiency (eq. 25'). The correlation's constants are recalled from
//! the literature and could not be verified (model reference §8.6, confidence C).

/// Friction mean-pressure loss Δp = C (0.94 + 0.045 w̄_p)·10⁵/(4√3) \[Pa\] at mean piston speed
/// `mean_piston_speed` [m/s] with multiplier `multiplier` \[1\].
pub fn pressure_loss(multiplier: f64, mean_piston_speed: f64) -> f64 {
    multiplier * (0.94 + 0.045 * mean_piston_speed) * 1.0e5 / (4.0 * 3.0f64.sqrt())
}

/// Correlation power Δp V n \[W\] for swept volume `swept_volume` \[m³\], piston stroke
/// `piston_stroke` \[m\] and cycle frequency `frequency` \[Hz\].
pub fn correlation_power(
    multiplier: f64,
    piston_stroke: f64,
    swept_volume: f64,
    frequency: f64,
) -> f64 {
    pressure_loss(multiplier, 2.0 * piston_stroke * frequency) * swept_volume * frequency
}

/// Efficiency form (1/η_m − 1) × |`other_input_power`| \[W\]: the mechanism dissipates a share of
/// the power it transmits, whichever way (a machine turned backwards can give work out).
pub fn efficiency_power(mechanical_efficiency: f64, other_input_power: f64) -> f64 {
    (1.0 / mechanical_efficiency - 1.0) * other_input_power.abs()
}
