//! What the model reports: field paths equal the FMU's structured output names
//! (`cycle.loss.shuttle` is `Outputs::cycle.loss.shuttle`).

use serde::{Deserialize, Serialize};

/// One value per loss mechanism, in the paper's order. Work losses first (charged to the input
/// power, eq. 10), heat losses last (charged to the cooling, eq. 11).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LossSet {
    /// Regenerator flow friction (§8.1) [W].
    pub regenerator_flow: f64,
    /// Cooler tube flow friction (§8.3) [W].
    pub cooler_flow: f64,
    /// Freezer tube flow friction (§8.3) [W].
    pub freezer_flow: f64,
    /// Compression-space-to-regenerator passage flow friction (§8.3) [W].
    pub passage_flow: f64,
    /// Piston finite speed (§8.4) [W].
    pub finite_speed: f64,
    /// Gas-spring hysteresis (§8.5) [W].
    pub hysteresis: f64,
    /// Mechanical friction (§8.6) [W].
    pub mechanical_friction: f64,
    /// Regenerator imperfection (§8.2) [W].
    pub regenerator_thermal: f64,
    /// Displacer shuttle heat (§8.7) [W].
    pub shuttle: f64,
    /// Clearance (appendix-gap) pump heat (§8.8) [W].
    pub pump: f64,
    /// Solid conduction (§8.9) [W].
    pub conduction: f64,
}

impl LossSet {
    /// Sum of the work losses (the terms of eq. 10 after W_i) [W].
    pub fn work(&self) -> f64 {
        self.regenerator_flow
            + self.cooler_flow
            + self.freezer_flow
            + self.passage_flow
            + self.finite_speed
            + self.hysteresis
            + self.mechanical_friction
    }

    /// Sum of the heat losses (the terms of eq. 11 after Q_i) [W].
    pub fn heat(&self) -> f64 {
        self.regenerator_thermal + self.shuttle + self.pump + self.conduction
    }

    /// Element-wise `self + factor × other`.
    pub fn add_scaled(&mut self, other: &LossSet, factor: f64) {
        self.zip_mut(other, |a, b| *a += factor * b);
    }

    /// Element-wise map.
    pub fn map(&self, f: impl Fn(f64) -> f64) -> LossSet {
        let mut out = *self;
        out.zip_mut(self, |a, b| *a = f(b));
        out
    }

    /// The values with their names, in order.
    pub fn named(&self) -> [(&'static str, f64); 11] {
        [
            ("regenerator_flow", self.regenerator_flow),
            ("cooler_flow", self.cooler_flow),
            ("freezer_flow", self.freezer_flow),
            ("passage_flow", self.passage_flow),
            ("finite_speed", self.finite_speed),
            ("hysteresis", self.hysteresis),
            ("mechanical_friction", self.mechanical_friction),
            ("regenerator_thermal", self.regenerator_thermal),
            ("shuttle", self.shuttle),
            ("pump", self.pump),
            ("conduction", self.conduction),
        ]
    }

    fn zip_mut(&mut self, other: &LossSet, f: impl Fn(&mut f64, f64)) {
        f(&mut self.regenerator_flow, other.regenerator_flow);
        f(&mut self.cooler_flow, other.cooler_flow);
        f(&mut self.freezer_flow, other.freezer_flow);
        f(&mut self.passage_flow, other.passage_flow);
        f(&mut self.finite_speed, other.finite_speed);
        f(&mut self.hysteresis, other.hysteresis);
        f(&mut self.mechanical_friction, other.mechanical_friction);
        f(&mut self.regenerator_thermal, other.regenerator_thermal);
        f(&mut self.shuttle, other.shuttle);
        f(&mut self.pump, other.pump);
        f(&mut self.conduction, other.conduction);
    }
}

/// Averages over one revolution (powers in W).
#[allow(non_snake_case)] // `COP` is the FMU variable name `cycle.COP`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CycleAverages {
    /// Shaft input power P_in, eq. (10) [W].
    pub input_power: f64,
    /// Net cooling power Q_net, eq. (11) [W].
    pub net_cooling_power: f64,
    /// Indicated power Ẇ_i, eq. (9) [W].
    pub indicated_power: f64,
    /// Indicated cooling power Q̇_i = n ∮ p dV_e, eq. (7) [W].
    pub indicated_cooling_power: f64,
    /// Heat rejected at the hot end, P_in + Q_net [W].
    pub heat_rejected: f64,
    /// Cycle-mean working-gas pressure [Pa].
    pub mean_pressure: f64,
    /// Coefficient of performance Q_net / P_in [1].
    pub COP: f64,
    /// COP / (T_c / (T_h − T_c)) [1].
    pub carnot_fraction: f64,
    /// Cooling exergy / input exergy [1].
    pub exergy_efficiency: f64,
    /// Loss rates [W].
    pub loss: LossSet,
    /// Exergy destroyed by each loss (§9) [W].
    pub exergy_loss: LossSet,
}

/// Running totals since the start of the simulation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyTotals {
    /// Shaft work put in [J].
    pub input: f64,
    /// Net heat taken from the cold end [J].
    pub net_cooling: f64,
}

/// Everything the model reports at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// Uniform working-gas pressure of the isothermal model (eq. 4) [Pa].
    pub pressure: f64,
    /// Compression-space pressure, p plus the flow pressure drops up to mid-regenerator [Pa].
    pub pressure_compression: f64,
    /// Expansion-space pressure, p minus the flow pressure drops from mid-regenerator [Pa].
    pub pressure_expansion: f64,
    /// Compression-space volume V_c [m³].
    pub volume_compression: f64,
    /// Expansion-space volume V_e [m³].
    pub volume_expansion: f64,
    /// Representative regenerator mass flow (positive towards the cold end) [kg/s].
    pub mass_flow_regenerator: f64,
    /// Heat absorbed by the expansion space, p dV_e/dt [W].
    pub heat_flow_expansion: f64,
    /// Heat absorbed by the compression space, p dV_c/dt (negative: rejected) [W].
    pub heat_flow_compression: f64,
    /// Torque the drive applies to the shaft [N m].
    pub shaft_torque: f64,
    /// Instantaneous loss rates [W].
    pub loss: LossSet,
    /// Averages over the last completed revolution.
    pub cycle: CycleAverages,
    /// Running totals.
    pub energy: EnergyTotals,
    /// Shaft revolutions since the start [1].
    pub revolutions: f64,
    /// Working-gas mass m_t [kg].
    pub gas_mass: f64,
}
