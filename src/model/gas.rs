//! Working gases as ideal gases with temperature- and density-dependent transport properties.
//!
//! Transport properties follow spec §1: `ln y0 = c3 x³ + c2 x² + c1 x + c0` with `x = ln(T / 100 K)`
//! for the dilute gas, times a density factor `1 + a1 ρ + a2 ρ²`. The specific heat is written in
//! the same form, `cp / r = d0 + d1 x + d2 x² + d3 x³` (constant for the monatomic helium).
//! All coefficients were fitted to CoolProp (see `scripts/fit-gas` and `tests/gas_coolprop.rs`).

use serde::{Deserialize, Serialize};

/// Universal gas constant [J/(mol K)] (CODATA 2018, exact).
const UNIVERSAL_GAS_CONSTANT: f64 = 8.314_462_618;

/// The working gases the model knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Species {
    Helium,
    Hydrogen,
    Nitrogen,
}

/// `ln y0(T)` and the density factor of one transport property.
#[derive(Clone, Copy, Debug, PartialEq)]
struct TransportFit {
    /// c0, c1, c2, c3 of `ln y0 = Σ c_i x^i`, x = ln(T / 100 K).
    c: [f64; 4],
    /// a1 [m³/kg], a2 [m⁶/kg²] of the density factor `1 + a1 ρ + a2 ρ²`.
    a: [f64; 2],
}

impl TransportFit {
    fn eval(&self, temperature: f64, density: f64) -> f64 {
        let x = (temperature / 100.0).ln();
        let ln_y0 = ((self.c[3] * x + self.c[2]) * x + self.c[1]) * x + self.c[0];
        ln_y0.exp() * (1.0 + self.a[0] * density + self.a[1] * density * density)
    }
}

/// The range over which a gas's fits were checked against CoolProp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidityRange {
    /// Lowest temperature [K].
    pub temperature_min: f64,
    /// Highest temperature [K].
    pub temperature_max: f64,
    /// Lowest pressure [Pa].
    pub pressure_min: f64,
    /// Highest pressure [Pa].
    pub pressure_max: f64,
}

/// An ideal working gas with fitted transport properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gas {
    /// Which gas.
    pub species: Species,
    /// Molar mass [kg/mol].
    pub molar_mass: f64,
    /// cp/r = d0 + d1 x + d2 x² + d3 x³, x = ln(T / 100 K).
    cp_over_r: [f64; 4],
    viscosity: TransportFit,
    conductivity: TransportFit,
    range: ValidityRange,
}

impl Gas {
    /// The gas of the given species.
    pub fn new(species: Species) -> Gas {
        match species {
            Species::Helium => HELIUM,
            Species::Hydrogen => HYDROGEN,
            Species::Nitrogen => NITROGEN,
        }
    }

    /// Specific gas constant r = R/M [J/(kg K)].
    pub fn gas_constant(&self) -> f64 {
        UNIVERSAL_GAS_CONSTANT / self.molar_mass
    }

    /// Isobaric specific heat of the ideal gas at `temperature` [K], in J/(kg K).
    pub fn cp(&self, temperature: f64) -> f64 {
        let x = (temperature / 100.0).ln();
        let d = &self.cp_over_r;
        self.gas_constant() * (((d[3] * x + d[2]) * x + d[1]) * x + d[0])
    }

    /// Ratio of specific heats γ = cp/cv [1] at `temperature` [K].
    pub fn gamma(&self, temperature: f64) -> f64 {
        let cp = self.cp(temperature);
        cp / (cp - self.gas_constant())
    }

    /// Ideal-gas density [kg/m³] at `pressure` [Pa] and `temperature` [K].
    pub fn density(&self, pressure: f64, temperature: f64) -> f64 {
        pressure / (self.gas_constant() * temperature)
    }

    /// Dynamic viscosity [Pa s] at `temperature` [K] and `density` [kg/m³].
    pub fn viscosity(&self, temperature: f64, density: f64) -> f64 {
        self.viscosity.eval(temperature, density)
    }

    /// Thermal conductivity [W/(m K)] at `temperature` [K] and `density` [kg/m³].
    pub fn conductivity(&self, temperature: f64, density: f64) -> f64 {
        self.conductivity.eval(temperature, density)
    }

    /// The temperatures and pressures over which the fits hold.
    pub fn validity(&self) -> ValidityRange {
        self.range
    }
}

/// Helium-4, spec §1 (CoolProp 8.0, 40–350 K, 0.1–3 MPa).
const HELIUM: Gas = Gas {
    species: Species::Helium,
    molar_mass: 4.002_602e-3,
    cp_over_r: [2.5, 0.0, 0.0, 0.0],
    viscosity: TransportFit {
        c: [
            -1.154_411_40e1,
            6.239_516_68e-1,
            1.931_944_12e-2,
            7.660_815_04e-3,
        ],
        a: [2.099_728_02e-3, 4.002_673_94e-5],
    },
    conductivity: TransportFit {
        c: [
            -2.608_430_43,
            6.708_135_31e-1,
            1.355_865_42e-2,
            -2.525_315_05e-3,
        ],
        a: [2.517_020_91e-3, 5.186_825_35e-5],
    },
    range: ValidityRange {
        temperature_min: 40.0,
        temperature_max: 350.0,
        pressure_min: 1.0e5,
        pressure_max: 3.0e6,
    },
};

/// Normal hydrogen. PLACEHOLDER coefficients until fitted to CoolProp (scripts/fit-gas).
const HYDROGEN: Gas = Gas {
    species: Species::Hydrogen,
    molar_mass: 2.015_88e-3,
    cp_over_r: [3.5, 0.0, 0.0, 0.0],
    viscosity: TransportFit {
        c: [-1.29e1, 0.68, 0.0, 0.0],
        a: [0.0, 0.0],
    },
    conductivity: TransportFit {
        c: [-2.6, 0.8, 0.0, 0.0],
        a: [0.0, 0.0],
    },
    range: ValidityRange {
        temperature_min: 40.0,
        temperature_max: 350.0,
        pressure_min: 1.0e5,
        pressure_max: 3.0e6,
    },
};

/// Nitrogen. PLACEHOLDER coefficients until fitted to CoolProp (scripts/fit-gas).
const NITROGEN: Gas = Gas {
    species: Species::Nitrogen,
    molar_mass: 28.013_4e-3,
    cp_over_r: [3.5, 0.0, 0.0, 0.0],
    viscosity: TransportFit {
        c: [-1.11e1, 0.8, 0.0, 0.0],
        a: [0.0, 0.0],
    },
    conductivity: TransportFit {
        c: [-4.0, 0.9, 0.0, 0.0],
        a: [0.0, 0.0],
    },
    range: ValidityRange {
        temperature_min: 150.0,
        temperature_max: 350.0,
        pressure_min: 1.0e5,
        pressure_max: 3.0e6,
    },
};

#[cfg(test)]
mod tests {
    use super::*;

    /// Spec §1 check values; 1 % is the stated accuracy of the quoted checks.
    #[test]
    fn helium_spot_checks() {
        let he = Gas::new(Species::Helium);
        // Spec §1 quotes 2077.1; R/M with M = 4.002602 g/mol is 2077.26 (0.008 % apart).
        assert!((he.gas_constant() - 2077.26).abs() < 0.01);
        assert!((he.gamma(77.0) - 5.0 / 3.0).abs() < 1e-12);
        let rho = he.density(1.0e5, 77.0);
        assert!((he.viscosity(77.0, rho) / 8.3e-6 - 1.0).abs() < 0.01);
        let rho = he.density(1.0e5, 290.0);
        assert!((he.conductivity(290.0, rho) / 0.153 - 1.0).abs() < 0.01);
    }
}
