//! Flow friction in smooth tubes (cooler, freezer, passage), eqs. (17)–(19): Darcy friction
//! factor 64/Re in laminar flow (Re < 2000) and Blasius 0.3164 Re^−0.25 above.

use crate::model::lanes::{Pair, Real};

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

/// A bundle at one gas viscosity, with its constants evaluated once (per operating point) for the
/// time integration, in the mass flow ṁ and the inverse density 1/ρ = r T/p that the cycle
/// shares between its spaces. With u = ṁ/(ρ A) and Re = |ṁ| d/(A μ), the drop of eqs. (17)–(19),
/// Δp = f (L/d) ρ u|u|/2, is
/// - laminar (f = 64/Re): Δp = 32 μ L/(d² A) · ṁ/ρ (Hagen–Poiseuille);
/// - Blasius (f = 0.3164 Re^−0.25): Δp = 0.3164 (A μ/d)^¼ L/(2 d A²) · ṁ |ṁ|^¾/ρ;
///
/// and the power Δp ṁ/ρ: c ṁ² (1/ρ)² laminar, c |ṁ|^2.75 (1/ρ)² Blasius. No division at a
/// point. The branch is [`TubeBundle::pressure_drop`]'s exactly (the same Re < 2000 decision);
/// the values equal [`TubeBundle::pressure_drop`] and [`TubeBundle::power`] to round-off.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TubeFlow {
    pub bundle: TubeBundle,
    /// Gas viscosity μ [Pa s].
    pub viscosity: f64,
    /// A μ, the denominator of the Reynolds number |ṁ| d/(A μ) [m² Pa s].
    area_viscosity: f64,
    /// Below this, |ṁ| d is laminar without dividing for the Reynolds number [kg m/s] (−∞:
    /// never).
    laminar_bound: f64,
    /// Above this, |ṁ| d is turbulent without dividing for the Reynolds number [kg m/s]
    /// (+∞: never).
    turbulent_bound: f64,
    /// 32 μ L/(d² A): the laminar drop per unit ṁ/ρ [Pa s/m³].
    laminar_coefficient: f64,
    /// 0.3164 (A μ/d)^¼ L/(2 d A²): the Blasius drop per unit ṁ|ṁ|^¾/ρ [Pa kg/m³ (kg/s)^−1.75].
    blasius_coefficient: f64,
}

impl Default for TubeBundle {
    fn default() -> TubeBundle {
        TubeBundle::new(0, 0.0, 0.0)
    }
}

impl TubeFlow {
    /// `bundle` carrying gas of viscosity `viscosity` [Pa s].
    pub fn new(bundle: TubeBundle, viscosity: f64) -> TubeFlow {
        let TubeBundle {
            diameter: d,
            length: l,
            flow_area: a,
        } = bundle;
        let area_viscosity = a * viscosity;
        // Re = fl(x / y) with x = fl(|ṁ| d), y = fl(A μ) (as TubeBundle::reynolds) is < 2000
        // whenever x < fl(y · 2000 (1 − 1e-9)): then x/y < 2000 (1 − 1e-9)(1 + 2⁻⁵³), far below
        // the midpoint 2000 − 2⁻⁴³ under which the quotient rounds below 2000; and it is ≥ 2000
        // whenever x > fl(y · 2000 (1 + 1e-9)), the exact quotient being above 2000. Between the
        // two the quotient is evaluated. For a subnormal or non-positive y (no relative bound on
        // the product's rounding) the bounds are −∞ and +∞ and Re is always evaluated (and the
        // margin of `power_pair` is −∞ or NaN at every x); a NaN x fails both comparisons and
        // takes the exact path too.
        let (laminar_bound, turbulent_bound) = if area_viscosity.is_normal() && area_viscosity > 0.0
        {
            (
                area_viscosity * (TRANSITION_REYNOLDS * (1.0 - 1e-9)),
                area_viscosity * (TRANSITION_REYNOLDS * (1.0 + 1e-9)),
            )
        } else {
            (f64::NEG_INFINITY, f64::INFINITY)
        };
        // No bundle (no area): no loss is evaluated; coefficients of 0, not the 0/0 NaN, so that
        // the constants compare equal to themselves.
        let present = a > 0.0 && d > 0.0;
        let coefficient = |c: f64| if present { c } else { 0.0 };
        TubeFlow {
            bundle,
            viscosity,
            area_viscosity,
            laminar_bound,
            turbulent_bound,
            laminar_coefficient: coefficient(32.0 * viscosity * l / (d * d * a)),
            blasius_coefficient: coefficient(
                0.3164 * (area_viscosity / d).sqrt().sqrt() * l / (2.0 * d * a * a),
            ),
        }
    }

    /// Whether `mass_flow` [kg/s] is laminar (Re < 2000), as [`TubeBundle::pressure_drop`]
    /// decides it.
    #[inline(always)]
    fn laminar(&self, mass_flow: f64) -> bool {
        let x = mass_flow.abs() * self.bundle.diameter;
        if x < self.laminar_bound {
            true
        } else if x > self.turbulent_bound {
            false
        } else {
            x / self.area_viscosity < TRANSITION_REYNOLDS
        }
    }

    /// The signed pressure drop Δp \[Pa\] and the dissipated power Δp ṁ/ρ \[W\] of `mass_flow`
    /// [kg/s] of gas of inverse density `inverse_density` [m³/kg] (the type's equations).
    #[inline(always)]
    pub fn drop_and_power(&self, mass_flow: f64, inverse_density: f64) -> (f64, f64) {
        let per_density = mass_flow * inverse_density;
        let drop = if self.laminar(mass_flow) {
            self.laminar_drop(per_density)
        } else {
            self.blasius_drop(mass_flow, per_density)
        };
        (drop, drop * per_density)
    }

    /// The laminar drop 32 μ L/(d² A) · ṁ/ρ \[Pa\] of `per_density` = ṁ/ρ [m³/s].
    #[inline(always)]
    fn laminar_drop(&self, per_density: f64) -> f64 {
        self.laminar_coefficient * per_density
    }

    /// The Blasius drop 0.3164 (A μ/d)^¼ L/(2 d A²) · ṁ |ṁ|^¾/ρ \[Pa\] of `mass_flow` [kg/s] and
    /// `per_density` = ṁ/ρ [m³/s]; |ṁ|^¾ = √|ṁ| · √√|ṁ|.
    #[inline(always)]
    fn blasius_drop(&self, mass_flow: f64, per_density: f64) -> f64 {
        let root = mass_flow.abs().sqrt();
        self.blasius_coefficient * per_density * (root * root.sqrt())
    }

    /// [`TubeFlow::power`] of each of `mass_flows` [kg/s] at the inverse density `rt` × the
    /// matching one of `inverse_pressures` [J/kg × 1/Pa], into `powers` \[W\], bit for bit, for
    /// a bundle that is there (flow area > 0): [`TubeFlow::power_pair`] two points at a time, and
    /// a slice with a flow it leaves undecided through the exact decision again.
    pub fn powers(
        &self,
        mass_flows: &[f64],
        inverse_pressures: &[f64],
        rt: f64,
        powers: &mut [f64],
    ) {
        let n = powers
            .len()
            .min(mass_flows.len())
            .min(inverse_pressures.len());
        let (m, q) = (mass_flows, inverse_pressures);
        let mut margin = Pair::splat(f64::INFINITY);
        let mut j = 0;
        while j + 2 <= n {
            let (w, both) = self.power_pair(Pair([m[j], m[j + 1]]), Pair([q[j], q[j + 1]]) * rt);
            powers[j..j + 2].copy_from_slice(&w.0);
            margin = margin.min(both);
            j += 2;
        }
        if j < n {
            // An odd count's last point.
            powers[j] = self.drop_and_power(m[j], rt * q[j]).1;
        }
        if !margin.all_positive() {
            for ((w, &m), &q) in powers.iter_mut().zip(m).zip(q) {
                *w = self.drop_and_power(m, rt * q).1;
            }
        }
    }

    /// [`TubeFlow::power`] of two mass flows side by side [kg/s] at their inverse densities
    /// [m³/kg] \[W\], for a bundle that is there (flow area > 0), bit for bit where the shortcut
    /// bounds decide the branch, which the second value tells: each lane's margin
    /// (x − x_laminar)(x − x_turbulent) for x = |ṁ| d between the bounds, positive where x is
    /// outside them (decided). Where it is not positive, the power is to be taken from
    /// [`TubeFlow::power`] (a flow too near Re = 2000; it almost never happens; an underflowed
    /// product only costs that evaluation). A margin is NaN only at a NaN or infinite x, whose
    /// branch is Blasius here as in the exact decision: a caller's minimum may drop it.
    /// Both drops, then the branch's, in straight-line code without a branch that the compiler
    /// puts in SIMD lane pairs (SSE2 `sqrtpd`).
    #[inline(always)]
    pub fn power_pair(&self, mass_flow: Pair, inverse_density: Pair) -> (Pair, Pair) {
        self.lanes()
            .power(mass_flow, inverse_density, mass_flow.abs().sqrt())
    }

    /// The constants of [`TubeFlow::power_pair`] in both lanes, for a loop to hold.
    #[inline(always)]
    pub fn lanes(&self) -> TubeLanes {
        TubeLanes {
            diameter: Pair::splat(self.bundle.diameter),
            laminar_coefficient: Pair::splat(self.laminar_coefficient),
            blasius_coefficient: Pair::splat(self.blasius_coefficient),
            laminar_bound: Pair::splat(self.laminar_bound),
            turbulent_bound: Pair::splat(self.turbulent_bound),
        }
    }
    /// The signed pressure drop \[Pa\] (see [`TubeFlow::drop_and_power`]).
    #[inline]
    pub fn pressure_drop(&self, mass_flow: f64, inverse_density: f64) -> f64 {
        self.drop_and_power(mass_flow, inverse_density).0
    }

    /// The dissipated power Δp ṁ/ρ \[W\], never negative; 0 without tubes (see
    /// [`TubeFlow::drop_and_power`]).
    #[inline]
    pub fn power(&self, mass_flow: f64, inverse_density: f64) -> f64 {
        if self.bundle.flow_area <= 0.0 {
            return 0.0;
        }
        self.drop_and_power(mass_flow, inverse_density).1
    }
}

/// A [`TubeFlow`]'s constants of [`TubeFlow::power_pair`] in both lanes ([`TubeFlow::lanes`]).
#[derive(Clone, Copy, Debug)]
pub struct TubeLanes {
    diameter: Pair,
    laminar_coefficient: Pair,
    blasius_coefficient: Pair,
    laminar_bound: Pair,
    turbulent_bound: Pair,
}

impl TubeLanes {
    /// [`TubeFlow::power_pair`] with `root` = √|ṁ| evaluated before (by a caller that takes
    /// the two square roots of |ṁ|^¾ apart, so that neither waits for the other): the same
    /// operations.
    #[inline(always)]
    pub fn power(&self, mass_flow: Pair, inverse_density: Pair, root: Pair) -> (Pair, Pair) {
        let per_density = mass_flow * inverse_density;
        let x = mass_flow.abs() * self.diameter;
        let laminar = per_density * self.laminar_coefficient;
        // blasius_drop's operations, lane by lane.
        let blasius = per_density * self.blasius_coefficient * (root * root.sqrt());
        let laminar_side = x.less(self.laminar_bound);
        let drop = Pair::from_fn(|k| {
            if laminar_side[k] {
                laminar.0[k]
            } else {
                blasius.0[k]
            }
        });
        let margin = (x - self.laminar_bound) * (x - self.turbulent_bound);
        (drop * per_density, margin)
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

    /// |a − b| within `tolerance` of the larger, or both NaN, or both below 1e-290 (a power of
    /// a 1e-300 flow underflows in either form).
    fn close(a: f64, b: f64, tolerance: f64) -> bool {
        a == b
            || (a.is_nan() && b.is_nan())
            || (a - b).abs() <= tolerance * a.abs().max(b.abs())
            || a.abs().max(b.abs()) < 1e-290
    }

    /// The once-evaluated form in ṁ and 1/ρ equals the direct one with ρ and Re to 1e-14
    /// relative (a few roundings apart), on both sides of the transition and at it: the branch
    /// is the same one (a wrong branch is 30 % off: 64/2000 against 0.3164/2000^¼).
    #[test]
    fn tube_flow_is_the_bundle_to_round_off() {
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
                    let b = flow.pressure_drop(mdot, 1.0 / rho);
                    assert!(close(a, b, 1e-14), "{mdot} {rho}: {a} {b}");
                    let a = t.power(mdot, rho, mu);
                    let b = flow.power(mdot, 1.0 / rho);
                    assert!(close(a, b, 1e-14), "{mdot} {rho}: {a} {b}");
                }
            }
        }
    }

    /// The slice form is [`TubeFlow::power`] point by point, bit for bit: flows on both sides of
    /// the transition and between the shortcut bounds (evaluated again exactly), an odd count.
    #[test]
    fn powers_are_the_power_of_each_point() {
        let t = TubeBundle::new(200, 1.6e-3, 0.1);
        let (mu, rt) = (2.0e-5, 2077.0 * 80.0);
        let flow = TubeFlow::new(t, mu);
        let transition = 2000.0 * t.flow_area * mu / t.diameter;
        for near in [false, true] {
            // Far from the transition, then with one flow at it (between the bounds).
            let mut m: Vec<f64> = (0..37)
                .map(|k| transition * (k as f64 / 9.0 - 2.0))
                .collect();
            if near {
                // Laminar by the exact decision, above the laminar shortcut's bound.
                m[17] = transition * (1.0 - 1e-12);
                m[18] = -transition;
            }
            let q: Vec<f64> = (0..37).map(|k| 1.0 / (2.0e6 + 1e4 * k as f64)).collect();
            let mut w = vec![0.0; m.len()];
            flow.powers(&m, &q, rt, &mut w);
            for ((w, &m), &q) in w.iter().zip(&m).zip(&q) {
                assert_eq!(w.to_bits(), flow.power(m, rt * q).to_bits(), "{m}");
            }
        }
    }
}
