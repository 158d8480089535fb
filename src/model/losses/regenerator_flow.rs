//! Regenerator flow friction, eqs. (12)–(13), with the oscillating-flow wire-mesh friction
//! factor of Tanaka et al. (1990): f = 175/Re + 1.6 (Darcy form, spec §8.1).

/// Tanaka's laminar coefficient [1].
const VISCOUS: f64 = 175.0;
/// Tanaka's inertial coefficient [1].
const INERTIAL: f64 = 1.6;

/// Signed pressure drop [Pa] across a matrix of length `length` [m] and hydraulic diameter
/// `hydraulic_diameter` [m] for the superficial-pore velocity `velocity` [m/s] of gas of density
/// `density` [kg/m³] and viscosity `viscosity` [Pa s]:
/// Δp = f (L/d_h) ρ u|u|/2, written without 1/Re so that it is finite at u = 0.
#[inline]
pub fn pressure_drop(
    velocity: f64,
    density: f64,
    viscosity: f64,
    length: f64,
    hydraulic_diameter: f64,
) -> f64 {
    let viscous = VISCOUS * viscosity * velocity / (2.0 * hydraulic_diameter);
    let inertial = 0.5 * INERTIAL * density * velocity * velocity.abs();
    length / hydraulic_diameter * (viscous + inertial)
}

/// Friction factor f = 175/Re + 1.6 [1] at Reynolds number `reynolds` [1].
pub fn friction_factor(reynolds: f64) -> f64 {
    VISCOUS / reynolds + INERTIAL
}

/// The paper's cycle-constant dissipation (`regen_flow_mode = max`) [W]:
/// Ẇ = ½ Δp_max u_max A0 with the engine-average density `mean_density` [kg/m³],
/// the largest regenerator mass flow `max_mass_flow` [kg/s] and the free-flow area `flow_area` [m²].
pub fn max_mode_power(
    max_mass_flow: f64,
    mean_density: f64,
    viscosity: f64,
    flow_area: f64,
    length: f64,
    hydraulic_diameter: f64,
) -> f64 {
    if max_mass_flow <= 0.0 {
        return 0.0;
    }
    let u_max = max_mass_flow / (mean_density * flow_area);
    let dp_max = pressure_drop(u_max, mean_density, viscosity, length, hydraulic_diameter);
    0.5 * dp_max * u_max * flow_area
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The 1/Re-free form equals f (L/d_h) ρu²/2 with f from the Reynolds number (to round-off).
    #[test]
    fn pressure_drop_is_the_tanaka_form() {
        let (u, rho, mu, l, dh) = (0.7, 1.3, 1.2e-5, 0.04, 5e-5);
        let re = rho * u * dh / mu;
        let expected = friction_factor(re) * l / dh * rho * u * u / 2.0;
        assert!((pressure_drop(u, rho, mu, l, dh) / expected - 1.0).abs() < 1e-14);
        assert_eq!(
            pressure_drop(-u, rho, mu, l, dh),
            -pressure_drop(u, rho, mu, l, dh)
        );
        assert_eq!(pressure_drop(0.0, rho, mu, l, dh), 0.0);
    }
}
