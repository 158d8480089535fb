//! Regenerator flow friction, eqs. (12)–(13), with the oscillating-flow wire-mesh friction
//! factor of Tanaka et al. (1990): f = 175/Re + 1.6 (Darcy form, model reference §8.1).

/// Tanaka's laminar coefficient [1].
const VISCOUS: f64 = 175.0;
/// Tanaka's inertial coefficient [1].
const INERTIAL: f64 = 1.6;

/// Signed pressure drop \[Pa\] across a matrix of length `length` \[m\] and hydraulic diameter
/// `hydraulic_diameter` \[m\] for the superficial-pore velocity `velocity` [m/s] of gas of density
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

/// The matrix constants of [`pressure_drop`] at one viscosity, evaluated once (per operating
/// point) for the time integration: [`Matrix::pressure_drop`] equals [`pressure_drop`] bit for bit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Matrix {
    /// 175 μ [Pa s].
    viscous_coefficient: f64,
    /// 2 d_h [m].
    twice_hydraulic_diameter: f64,
    /// L/d_h [1].
    length_ratio: f64,
}

impl Matrix {
    /// Gas of viscosity `viscosity` [Pa s] in a matrix of length `length` \[m\] and hydraulic
    /// diameter `hydraulic_diameter` \[m\].
    pub fn new(viscosity: f64, length: f64, hydraulic_diameter: f64) -> Matrix {
        Matrix {
            viscous_coefficient: VISCOUS * viscosity,
            twice_hydraulic_diameter: 2.0 * hydraulic_diameter,
            length_ratio: length / hydraulic_diameter,
        }
    }

    /// [`pressure_drop`] at `velocity` [m/s] and `density` [kg/m³] \[Pa\].
    #[inline]
    pub fn pressure_drop(&self, velocity: f64, density: f64) -> f64 {
        let viscous = self.viscous_coefficient * velocity / self.twice_hydraulic_diameter;
        let inertial = 0.5 * INERTIAL * density * velocity * velocity.abs();
        self.length_ratio * (viscous + inertial)
    }
}

/// Friction factor f = 175/Re + 1.6 \[1\] at Reynolds number `reynolds` \[1\].
pub fn friction_factor(reynolds: f64) -> f64 {
    VISCOUS / reynolds + INERTIAL
}

/// The paper's cycle-constant dissipation (`regen_flow_mode = max`) \[W\]:
/// Ẇ = ½ Δp_max u_max A0 with the engine-average density `mean_density` [kg/m³],
/// the largest regenerator mass flow `max_mass_flow` [kg/s] and the free-flow area `flow_area` \[m²\].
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

    /// The once-evaluated form is the direct one bit for bit.
    #[test]
    fn matrix_is_bit_identical() {
        let (mu, l, dh) = (1.2e-5, 0.04, 5e-5);
        let m = Matrix::new(mu, l, dh);
        for u in [0.0, -0.0, 1e-9, -0.7, 0.7, 3.3, -12.5, 1e3] {
            for rho in [0.3, 1.3, 20.0] {
                let a = pressure_drop(u, rho, mu, l, dh);
                assert_eq!(a.to_bits(), m.pressure_drop(u, rho).to_bits());
            }
        }
    }
}
