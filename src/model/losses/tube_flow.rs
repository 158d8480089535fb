//! Flow friction in smooth tubes (cooler, freezer, passage), eqs. (17)–(19): Darcy friction
//! factor 64/Re in laminar flow (Re < 2000) and Blasius 0.3164 Re^−0.25 above.

/// Laminar–turbulent switch of eq. (18) \[1\].
pub const TRANSITION_REYNOLDS: f64 = 2000.0;

/// A bundle of parallel tubes with its constants computed once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TubeBundle {
    /// Inner diameter d \[m\].
    pub diameter: f64,
    /// Length L \[m\].
    pub length: f64,
    /// Total free-flow area N π d²/4 \[m²\].
    pub flow_area: f64,
}

impl TubeBundle {
    /// `count` tubes of inner diameter `diameter` \[m\] and length `length` \[m\].
    pub fn new(count: i32, diameter: f64, length: f64) -> TubeBundle {
        TubeBundle {
            diameter,
            length,
            flow_area: count.max(0) as f64 * std::f64::consts::PI * diameter * diameter / 4.0,
        }
    }

    /// Reynolds number \[1\] of the mass flow `mass_flow` [kg/s] at viscosity `viscosity` [Pa s].
    #[inline]
    pub fn reynolds(&self, mass_flow: f64, viscosity: f64) -> f64 {
        mass_flow.abs() * self.diameter / (self.flow_area * viscosity)
    }

    /// Signed pressure drop Δp = f (L/d) ρ u|u|/2 \[Pa\] for `mass_flow` [kg/s] of gas of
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

    /// Dissipated power Δp u A = Δp ṁ/ρ \[W\] (never negative).
    #[inline]
    pub fn power(&self, mass_flow: f64, density: f64, viscosity: f64) -> f64 {
        if self.flow_area <= 0.0 {
            return 0.0;
        }
        self.pressure_drop(mass_flow, density, viscosity) * mass_flow / density
    }
}

/// A bundle at one gas viscosity, with the products its pressure drop uses evaluated once (per
/// operating point) for the time integration: [`TubeFlow::pressure_drop`] and
/// [`TubeFlow::power`] equal [`TubeBundle::pressure_drop`] and [`TubeBundle::power`] bit for bit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TubeFlow {
    pub bundle: TubeBundle,
    /// Gas viscosity μ [Pa s].
    pub viscosity: f64,
    /// A μ, the denominator of the Reynolds number |ṁ| d/(A μ) [m² Pa s].
    area_viscosity: f64,
    /// 32 μ L of the Hagen–Poiseuille drop [Pa s m].
    laminar_coefficient: f64,
    /// d² [m²].
    diameter_squared: f64,
    /// Below this, |ṁ| d is laminar without dividing for the Reynolds number [kg m/s] (0: never).
    laminar_bound: f64,
}

impl Default for TubeBundle {
    fn default() -> TubeBundle {
        TubeBundle::new(0, 0.0, 0.0)
    }
}

impl TubeFlow {
    /// `bundle` carrying gas of viscosity `viscosity` [Pa s].
    pub fn new(bundle: TubeBundle, viscosity: f64) -> TubeFlow {
        let area_viscosity = bundle.flow_area * viscosity;
        // Re = fl(x / y) with x = fl(|ṁ| d), y = fl(A μ) (as TubeBundle::reynolds) is < 2000
        // whenever x < fl(y · 2000 (1 − 1e-9)): then x/y < 2000 (1 − 1e-9)(1 + 2⁻⁵³), far below
        // the midpoint 2000 − 2⁻⁴³ under which the quotient rounds below 2000. For a subnormal
        // or non-positive y (no relative bound on the product's rounding) the bound is 0 and Re
        // is always evaluated; a NaN x fails the comparison and takes the exact path too.
        let laminar_bound = if area_viscosity.is_normal() && area_viscosity > 0.0 {
            area_viscosity * (TRANSITION_REYNOLDS * (1.0 - 1e-9))
        } else {
            0.0
        };
        TubeFlow {
            bundle,
            viscosity,
            area_viscosity,
            laminar_coefficient: 32.0 * viscosity * bundle.length,
            diameter_squared: bundle.diameter * bundle.diameter,
            laminar_bound,
        }
    }

    /// [`TubeBundle::pressure_drop`] at this viscosity \[Pa\].
    #[inline]
    pub fn pressure_drop(&self, mass_flow: f64, density: f64) -> f64 {
        let b = &self.bundle;
        let u = mass_flow / (density * b.flow_area);
        let x = mass_flow.abs() * b.diameter;
        if x < self.laminar_bound {
            return self.laminar_coefficient * u / self.diameter_squared;
        }
        let re = x / self.area_viscosity;
        if re < TRANSITION_REYNOLDS {
            self.laminar_coefficient * u / self.diameter_squared
        } else {
            let f = 0.3164 / re.sqrt().sqrt();
            f * b.length / b.diameter * density * u * u.abs() / 2.0
        }
    }

    /// [`TubeBundle::power`] at this viscosity \[W\].
    #[inline]
    pub fn power(&self, mass_flow: f64, density: f64) -> f64 {
        if self.bundle.flow_area <= 0.0 {
            return 0.0;
        }
        self.pressure_drop(mass_flow, density) * mass_flow / density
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

    /// The once-evaluated form equals the direct one bit for bit, on both sides of the
    /// transition and at it (the laminar shortcut must never change a branch).
    #[test]
    fn tube_flow_is_bit_identical_to_the_bundle() {
        for (count, d, l, mu) in [(200, 1.6e-3, 0.1, 2.0e-5), (1, 1.2e-3, 0.01, 1.9e-5)] {
            let t = TubeBundle::new(count, d, l);
            let flow = TubeFlow::new(t, mu);
            let re_to_mdot = t.flow_area * mu / d;
            let mut cases = vec![0.0, -0.0, 1e-300, f64::NAN];
            for re in [1.0, 1999.0, 2000.0, 2001.0, 5e4, 1e7] {
                let m = re * re_to_mdot;
                for k in -40..=40 {
                    let x = m * (1.0 + k as f64 * 1e-16);
                    cases.push(x);
                    cases.push(-x);
                }
                let mut x = m;
                for _ in 0..5 {
                    x = f64::from_bits(x.to_bits() + 1);
                    cases.push(x);
                }
            }
            for mdot in cases {
                for rho in [0.5, 4.0, 37.0] {
                    let a = t.pressure_drop(mdot, rho, mu);
                    let b = flow.pressure_drop(mdot, rho);
                    assert!(
                        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                        "{mdot}"
                    );
                    let a = t.power(mdot, rho, mu);
                    let b = flow.power(mdot, rho);
                    assert!(
                        a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()),
                        "{mdot}"
                    );
                }
            }
        }
    }
}
