//! Flow friction in smooth tubes (cooler, freezer, passage), eqs. (17)–(19): Darcy friction
//! factor 64/Re in laminar flow (Re < 2000) and Blasius 0.3164 Re^−0.25 above.

/// Laminar–turbulent switch of eq. (18) [1].
pub const TRANSITION_REYNOLDS: f64 = 2000.0;

/// A bundle of parallel tubes with its constants computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TubeBundle {
    /// Inner diameter d [m].
    pub diameter: f64,
    /// Length L [m].
    pub length: f64,
    /// Total free-flow area N π d²/4 [m²].
    pub flow_area: f64,
}

impl TubeBundle {
    /// `count` tubes of inner diameter `diameter` [m] and length `length` [m].
    pub fn new(count: i32, diameter: f64, length: f64) -> TubeBundle {
        TubeBundle {
            diameter,
            length,
            flow_area: count.max(0) as f64 * std::f64::consts::PI * diameter * diameter / 4.0,
        }
    }

    /// Reynolds number [1] of the mass flow `mass_flow` [kg/s] at viscosity `viscosity` [Pa s].
    #[inline]
    pub fn reynolds(&self, mass_flow: f64, viscosity: f64) -> f64 {
        mass_flow.abs() * self.diameter / (self.flow_area * viscosity)
    }

    /// Signed pressure drop Δp = f (L/d) ρ u|u|/2 [Pa] for `mass_flow` [kg/s] of gas of
    /// `density` [kg/m³] and `viscosity` [Pa s].
    #[inline]
    pub fn pressure_drop(&self, mass_flow: f64, density: f64, viscosity: f64) -> f64 {
        let u = mass_flow / (density * self.flow_area);
        let re = self.reynolds(mass_flow, viscosity);
        if re < TRANSITION_REYNOLDS {
            // 64/Re · (L/d) ρ u|u|/2 = 32 μ L u / d² (Hagen–Poiseuille), finite at u = 0.
            32.0 * viscosity * self.length * u / (self.diameter * self.diameter)
        } else {
            let f = 0.3164 / re.sqrt().sqrt();
            f * self.length / self.diameter * density * u * u.abs() / 2.0
        }
    }

    /// Dissipated power Δp u A = Δp ṁ/ρ [W] (never negative).
    #[inline]
    pub fn power(&self, mass_flow: f64, density: f64, viscosity: f64) -> f64 {
        if self.flow_area <= 0.0 {
            return 0.0;
        }
        self.pressure_drop(mass_flow, density, viscosity) * mass_flow / density
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both branches against f (L/d) ρu²/2 written with the Reynolds number.
    #[test]
    fn laminar_and_blasius_branches() {
        let t = TubeBundle::new(200, 1.6e-3, 0.1);
        let (rho, mu) = (4.0, 2.0e-5);
        for mdot in [1e-4, 0.05] {
            let u = mdot / (rho * t.flow_area);
            let re = t.reynolds(mdot, mu);
            let f = if re < 2000.0 {
                64.0 / re
            } else {
                0.3164 * re.powf(-0.25)
            };
            let expected = f * t.length / t.diameter * rho * u * u / 2.0;
            assert!((t.pressure_drop(mdot, rho, mu) / expected - 1.0).abs() < 1e-12);
            assert!(t.power(-mdot, rho, mu) > 0.0);
        }
    }
}
