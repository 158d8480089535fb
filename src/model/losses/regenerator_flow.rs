//! Regenerator flow friction, eqs. (12)–(13), with the oscillating-flow wire-mesh friction
//! factor of Tanaka et al. (1990): f = 175/Re + 1.6 (Darcy form, model reference §8.1).

use crate::model::lanes::Real;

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
/// point) for the time integration, in the mass flow ṁ and the inverse density 1/ρ = r T/p
/// that the cycle shares: with u = ṁ/(ρ A) over the free-flow area A,
/// Δp = (L/d_h) (175 μ/(2 d_h A) + 0.8 |ṁ|/A²) ṁ/ρ and the power Δp ṁ/ρ, with no division at a
/// point; [`Matrix::pressure_drop`] equals [`pressure_drop`] at u and ρ to round-off.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Matrix {
    /// (L/d_h) 175 μ/(2 d_h A): the viscous drop per unit ṁ/ρ [Pa s/m³].
    viscous_coefficient: f64,
    /// (L/d_h) 0.8/A²: the inertial drop per unit ṁ|ṁ|/ρ [1/m⁴].
    inertial_coefficient: f64,
}

impl Matrix {
    /// Gas of viscosity `viscosity` [Pa s] in a matrix of length `length` \[m\], hydraulic
    /// diameter `hydraulic_diameter` \[m\] and free-flow area `flow_area` \[m²\].
    pub fn new(viscosity: f64, length: f64, hydraulic_diameter: f64, flow_area: f64) -> Matrix {
        let length_ratio = length / hydraulic_diameter;
        Matrix {
            viscous_coefficient: length_ratio * VISCOUS * viscosity
                / (2.0 * hydraulic_diameter * flow_area),
            inertial_coefficient: length_ratio * 0.5 * INERTIAL / (flow_area * flow_area),
        }
    }

    /// [`pressure_drop`] of the mass flow `mass_flow` [kg/s] at the inverse density
    /// `inverse_density` [m³/kg] \[Pa\].
    /// For one point or two side by side ([`crate::model::lanes`]).
    #[inline]
    pub fn pressure_drop<T: Real>(&self, mass_flow: T, inverse_density: T) -> T {
        (mass_flow.abs() * self.inertial_coefficient + self.viscous_coefficient)
            * (mass_flow * inverse_density)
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

    /// The once-evaluated form in ṁ and 1/ρ is the direct one in u and ρ to 1e-14 relative (a
    /// few roundings apart).
    #[test]
    fn matrix_is_the_direct_form_to_round_off() {
        let (mu, l, dh, area) = (1.2e-5, 0.04, 5e-5, 3e-4);
        let m = Matrix::new(mu, l, dh, area);
        for u in [0.0, -0.0, 1e-9, -0.7, 0.7, 3.3, -12.5, 1e3] {
            for rho in [0.3, 1.3, 20.0] {
                let a = pressure_drop(u, rho, mu, l, dh);
                let b = m.pressure_drop(u * rho * area, 1.0 / rho);
                assert!((a - b).abs() <= 1e-14 * a.abs(), "{u} {rho}: {a} {b}");
            }
        }
    }
}
