//! Model parameters (SI), the model alternatives of the model reference, and their validation.
//!
//! Field paths mirror the FMU's structured variable names: `regenerator.porosity` here is the
//! FMU parameter `regenerator.porosity`.

pub use super::control::{Control, ControlMode};
pub use super::drive::{CoreLoss, Drive, DriveModel, Electronics, Regeneration};
pub use super::gas::Species;
pub use super::losses::{Loss, LossSwitches};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Volume laws of model reference §2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Kinematics {
    /// Gamma machine, sinusoidal motion (OMEGA, model reference §2a).
    GammaSin,
    /// Alpha machine, sinusoidal motion: no displacer term in the compression space.
    AlphaSin,
    /// Beta machine (piston and displacer in one bore), sinusoidal motion.
    BetaSin,
    /// Beta machine with crank–connecting-rod motion (PPG-102, model reference §2b).
    BetaCrank,
    /// Alpha machine with crank–connecting-rod motion.
    AlphaCrank,
}

/// How `mean_pressure` fixes the gas charge (model reference §4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MeanPressureDefinition {
    /// Cycle average of p(θ) (default).
    Arithmetic,
    /// sqrt(p_max p_min).
    Geometric,
}

/// How the gas mass is set (issue #6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ChargeMode {
    /// The mass makes the cycle-mean pressure equal `mean_pressure` at the current temperatures.
    MeanPressure,
    /// Gas charged at `charge.fill_pressure` and `charge.fill_temperature`, then kept.
    FixedMass,
}

/// Regenerator flow-loss evaluation (model reference §8.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum RegeneratorFlowMode {
    /// ½ Δp_max u_max A0 with the engine-average density (default).
    Max,
    /// Time-resolved ⟨Δp u A0⟩ with the local density.
    Instant,
}

/// Piston finite-speed loss evaluation (model reference §8.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FiniteSpeedMode {
    /// ∮ p (a|w_p|/c) A_p |w_p| dt (default).
    Instant,
    /// 2 Δp_fs V_c0 with mean pressure and mean piston speed.
    Mean,
}

/// Gas-spring hysteresis function F(Pe_ω) (model reference §8.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum HysteresisFunction {
    /// Lee's conduction-limited slab solution (default).
    Lee,
    /// Kornhauser & Smith: Nu = 0.56 Pe^0.69, F = Nu/Pe.
    Kornhauser,
}

/// Which volume is the gas spring (model reference §8.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum HysteresisVolume {
    /// Mean compression-space volume (default).
    Compression,
    /// Mean volume of the whole working gas.
    Working,
}

/// Hydraulic diameter of the gas spring (model reference §8.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum HysteresisHydraulicDiameter {
    /// 4V / (2 A_p + 4V/D_p): a cylinder of the piston bore (default).
    Compression,
    /// 4V / (2 A_p): the piston faces only.
    PistonFaces,
}

/// Mechanical friction model (model reference §8.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FrictionMode {
    /// CAFS mean-pressure-loss correlation, eq. (24)–(25) (default).
    Correlation,
    /// (1/η_m − 1) × the other input terms, eq. (25').
    Efficiency,
}

/// Swept volume the friction pressure loss acts on (model reference §8.6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum FrictionVolume {
    /// Piston swept volume V_c0 (default).
    Piston,
    /// V_c0 + V_e0.
    PistonAndDisplacer,
}

/// Exergy reference (dead-state) temperature (model reference §9).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ExergyReference {
    /// T0 = T_hot (default).
    HotEnd,
    /// T0 = `exergy.reference_temperature`.
    Fixed,
}

/// Piston of the compressor.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Piston {
    /// Bore \[m\].
    pub diameter: f64,
    /// Full stroke \[m\] (twice the crank radius for crank kinematics).
    pub stroke: f64,
}

/// Displacer and its radial gap.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Displacer {
    /// Diameter \[m\].
    pub diameter: f64,
    /// Full stroke \[m\].
    pub stroke: f64,
    /// Length, over which the gap spans the temperature difference \[m\].
    pub length: f64,
    /// Radial displacer–cylinder gap (clearance) g_d \[m\].
    pub gap: f64,
    /// Rod diameter \[m\] (0: no rod).
    pub rod_diameter: f64,
}

/// Crank mechanism (crank kinematics only).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Crank {
    /// Connecting-rod length \[m\]; must exceed half of each stroke.
    pub rod_length: f64,
}

/// Dead (clearance) volumes of the two variable spaces.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DeadVolume {
    /// Compression-space dead volume V_dc \[m³\].
    pub compression: f64,
    /// Expansion-space dead volume V_de \[m³\].
    pub expansion: f64,
    /// Cooler void volume V_k, at T_hot \[m³\] (0: no cooler).
    pub cooler: f64,
    /// Freezer void volume V_f, at T_cold \[m³\] (0: no freezer).
    pub freezer: f64,
}

/// Wire-mesh regenerator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Regenerator {
    /// Outer diameter of the matrix annulus \[m\].
    pub outer_diameter: f64,
    /// Inner diameter of the matrix annulus \[m\] (0: a full cylinder).
    pub inner_diameter: f64,
    /// Length \[m\].
    pub length: f64,
    /// Porosity ε \[1\]; the void (dead) volume is ε × frontal area × length.
    pub porosity: f64,
    /// Screen wire diameter d_w \[m\].
    pub wire_diameter: f64,
    /// Wetted area per matrix volume a_v [1/m]; 0 means screens, a_v = 4(1 − ε)/d_w.
    pub specific_area: f64,
}

/// A bundle of parallel smooth tubes (cooler, freezer or passage).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tubes {
    /// Number of tubes \[1\]; 0: no such component.
    pub count: i32,
    /// Inner diameter \[m\].
    pub diameter: f64,
    /// Length \[m\].
    pub length: f64,
}

/// Solid conduction path between the two ends (model reference §8.9): a cylinder wall.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Conduction {
    /// Mean thermal conductivity of the wall between T_cold and T_hot [W/(m K)].
    pub conductivity: f64,
    /// Outer diameter of the wall \[m\].
    pub outer_diameter: f64,
    /// Inner diameter of the wall \[m\].
    pub inner_diameter: f64,
    /// Length of the path \[m\].
    pub length: f64,
}

/// Gas charge of the fixed-mass mode (issue #6).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Charge {
    /// Fill pressure \[Pa\] (fixed-mass mode).
    pub fill_pressure: f64,
    /// Fill temperature \[K\] of the whole machine (fixed-mass mode).
    pub fill_temperature: f64,
}

/// Mechanical friction (model reference §8.6).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Friction {
    /// Correlation or mechanical efficiency.
    pub mode: FrictionMode,
    /// CAFS multiplier C_fric \[1\] (correlation mode).
    pub multiplier: f64,
    /// Swept volume the friction pressure acts on (correlation mode).
    pub volume: FrictionVolume,
    /// Mechanical efficiency η_m \[1\] (efficiency mode).
    pub mechanical_efficiency: f64,
}

/// Model alternatives (model reference §8), each with its default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Options {
    /// Mean-pressure definition (§4).
    pub mean_pressure_definition: MeanPressureDefinition,
    /// Regenerator flow loss (§8.1).
    pub regenerator_flow_mode: RegeneratorFlowMode,
    /// Factor ½ in the regenerator thermal loss (§8.2); false by default.
    pub regenerator_loss_half: bool,
    /// Finite-speed loss (§8.4).
    pub finite_speed_mode: FiniteSpeedMode,
    /// Hysteresis function (§8.5).
    pub hysteresis_function: HysteresisFunction,
    /// Hysteresis volume (§8.5).
    pub hysteresis_volume: HysteresisVolume,
    /// Hysteresis hydraulic diameter (§8.5).
    pub hysteresis_hydraulic_diameter: HysteresisHydraulicDiameter,
    /// Count the displacer gap volume (at T_r) in the pressure (§4); false by default.
    pub include_gap_volume: bool,
}

/// Clearance pump loss constants (model reference §8.8).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pump {
    /// Nusselt number of the gap flow \[1\] (8.23: laminar, parallel plates, both walls).
    pub gap_nusselt: f64,
    /// ṁ_gap = factor × n V_gap p_a/(r T_m) \[1\] (2 by default).
    pub mass_flow_factor: f64,
}

/// Exergy reference.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Exergy {
    /// Hot end or a fixed temperature.
    pub reference: ExergyReference,
    /// Fixed reference temperature T0 \[K\].
    pub reference_temperature: f64,
}

/// Where the crank angle comes from (FMU parameter `crank_angle_source`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CrankAngleSource {
    /// The `crank_angle` input at the start of each step.
    Input,
    /// Integrated from `speed`, starting at the `crank_angle` input's start value.
    Integrated,
}

/// The status an FMU call returns when it logs a notice (FMU parameter `notice_status`). The
/// model itself only raises notices; this is how strict the caller wants to be about them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum NoticeStatus {
    /// Notices inform only (default).
    Ok,
    /// A call that logs a notice returns a warning.
    Warning,
    /// A call that logs a notice returns a discard.
    Discard,
    /// A call that logs a notice returns an error.
    Error,
}

/// How time is resolved (FMU parameter `time_resolution`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TimeResolution {
    /// The crank-angle march (whole revolutions at constant inputs from one cached revolution).
    CrankAngle,
    /// The quasi-steady model: the steady cycle at the inputs, never marched.
    CycleAverage,
}

/// Every parameter of the model. Temperatures and speed are inputs ([`Inputs`]), not
/// parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Parameters {
    pub gas: Species,
    pub kinematics: Kinematics,
    /// Phase by which the displacer leads the piston φ \[rad\].
    pub phase_shift: f64,
    /// Cycle-mean pressure \[Pa\] (mean-pressure charge mode).
    pub mean_pressure: f64,
    /// How the gas mass is set (FMU parameter `charge_mode`, named by issue #6).
    pub charge_mode: ChargeMode,
    pub charge: Charge,
    pub piston: Piston,
    pub displacer: Displacer,
    pub crank: Crank,
    pub dead_volume: DeadVolume,
    pub regenerator: Regenerator,
    pub cooler: Tubes,
    pub freezer: Tubes,
    pub passage: Tubes,
    pub conduction: Conduction,
    pub friction: Friction,
    pub pump: Pump,
    pub exergy: Exergy,
    pub options: Options,
    pub losses: LossSwitches,
    /// The electrical drive (model reference §15); `drive.model = none` by default.
    pub drive: Drive,
    /// What sets the speed (model reference §16); `control.mode = speed` by default.
    pub control: Control,
    /// Substeps per revolution of the crank-angle integration (grid of the cycle constants) \[1\].
    pub substeps: i32,
    /// Where the crank angle comes from.
    pub crank_angle_source: CrankAngleSource,
    /// How a caller reports notices (not used by the physics).
    pub notice_status: NoticeStatus,
    /// Crank-angle march or cycle averages.
    pub time_resolution: TimeResolution,
}

/// The inputs of the FMU, named as its variables: where the machine runs (the temperatures and
/// the speed, which the cycle constants depend on) and the crank angle (which only the time
/// marching reads). The one input type of the model and the FMU.
#[allow(non_snake_case)]
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// Unwrapped shaft angle θ \[rad\], 0 with the displacer at top dead centre.
    pub crank_angle: f64,
    /// Shaft speed ω [rad/s].
    pub speed: f64,
    /// Expansion-space (cold-end) temperature \[K\].
    pub T_cold: f64,
    /// Compression-space (hot-end) temperature \[K\].
    pub T_hot: f64,
    /// Cold-tip set point of `control.mode = cold_temperature` \[K\].
    pub T_setpoint: f64,
    /// Commanded bus power of `control.mode = bus_power` \[W\].
    pub bus_power_demand: f64,
}

impl Inputs {
    /// Whether `other` is at the same operating point: the same temperatures and speed (the
    /// crank angle aside).
    pub fn same_operating_point(&self, other: &Inputs) -> bool {
        (self.T_cold, self.T_hot, self.speed) == (other.T_cold, other.T_hot, other.speed)
    }
}

/// A parameter outside its allowed range.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{name} = {value} is invalid: allowed {allowed}")]
pub struct ParameterError {
    /// Structured name of the parameter (the FMU variable name).
    pub name: &'static str,
    /// The refused value.
    pub value: f64,
    /// The allowed range, in words.
    pub allowed: String,
}

/// `Ok` when `ok`, else the error naming the parameter, its value and the allowed range.
fn require(
    ok: bool,
    name: &'static str,
    value: f64,
    allowed: impl FnOnce() -> String,
) -> Result<(), ParameterError> {
    if ok {
        Ok(())
    } else {
        Err(ParameterError {
            name,
            value,
            allowed: allowed(),
        })
    }
}

fn below(name: &'static str, value: f64, limit: f64, what: &str) -> Result<(), ParameterError> {
    require(value < limit, name, value, || format!("< {limit} ({what})"))
}

/// The declared range `[min, max]` of every numeric parameter, inclusive, as the model
/// description declares it (a test checks that the two agree). Parameters::validate accepts every
/// value inside; what a range cannot say (an inner diameter below its outer one, one bore for a
/// beta machine, a rod longer than half a stroke, some dead volume) is checked as consistency.
/// Lengths stop at 10 m and volumes at 1 m³ so that no derived quantity overflows; strictly
/// positive quantities start at a small positive value because FMI 2.0 bounds are inclusive.
pub const PARAMETER_RANGES: &[(&str, f64, f64)] = &[
    ("phase_shift", -PI, PI),
    ("mean_pressure", 1000.0, 1e8),
    ("charge.fill_pressure", 1000.0, 1e8),
    ("charge.fill_temperature", 1.0, 1000.0),
    ("piston.diameter", 1e-4, 10.0),
    ("piston.stroke", 1e-4, 10.0),
    ("displacer.diameter", 1e-4, 10.0),
    ("displacer.stroke", 1e-4, 10.0),
    ("displacer.length", 1e-4, 10.0),
    ("displacer.gap", 1e-7, 0.1),
    ("displacer.rod_diameter", 0.0, 10.0),
    ("crank.rod_length", 1e-4, 100.0),
    ("dead_volume.compression", 0.0, 1.0),
    ("dead_volume.expansion", 0.0, 1.0),
    ("dead_volume.cooler", 0.0, 1.0),
    ("dead_volume.freezer", 0.0, 1.0),
    ("regenerator.outer_diameter", 1e-4, 10.0),
    ("regenerator.inner_diameter", 0.0, 10.0),
    ("regenerator.length", 1e-4, 10.0),
    ("regenerator.porosity", 0.01, 0.99),
    ("regenerator.wire_diameter", 1e-7, 0.01),
    ("regenerator.specific_area", 0.0, 1e7),
    ("cooler.count", 0.0, 1000000.0),
    ("cooler.diameter", 0.0, 1.0),
    ("cooler.length", 0.0, 10.0),
    ("freezer.count", 0.0, 1000000.0),
    ("freezer.diameter", 0.0, 1.0),
    ("freezer.length", 0.0, 10.0),
    ("passage.count", 0.0, 1000000.0),
    ("passage.diameter", 0.0, 1.0),
    ("passage.length", 0.0, 10.0),
    ("conduction.conductivity", 0.0, 1e4),
    ("conduction.outer_diameter", 1e-4, 10.0),
    ("conduction.inner_diameter", 0.0, 10.0),
    ("conduction.length", 1e-4, 10.0),
    ("friction.multiplier", 0.0, 100.0),
    ("friction.mechanical_efficiency", 0.01, 1.0),
    ("pump.gap_nusselt", 1e-3, 1e3),
    ("pump.mass_flow_factor", 0.0, 100.0),
    ("exergy.reference_temperature", 1.0, 1000.0),
    ("substeps", 4.0, 1000000.0),
    ("drive.torque_constant", 1e-6, 100.0),
    ("drive.resistance", 0.0, 1000.0),
    ("drive.resistance_temperature_coefficient", 0.0, 0.01),
    ("drive.winding_temperature", 0.0, 1000.0),
    ("drive.core.hysteresis", 0.0, 1000.0),
    ("drive.core.eddy", 0.0, 1000.0),
    ("drive.electronics.standby", 0.0, 1e6),
    ("drive.electronics.proportional", 0.0, 1e4),
    ("drive.electronics.resistive", 0.0, 1000.0),
    ("control.proportional_gain", 0.0, 1e6),
    ("control.integral_gain", 0.0, 1e6),
    ("control.speed_min", 0.0, 1000.0),
    ("control.speed_max", 0.0, 1000.0),
    ("control.slew_rate", 1e-3, 1e9),
    ("control.period", 1e-4, 100.0),
];

/// The declared range of a parameter in [`PARAMETER_RANGES`].
pub fn parameter_range(name: &str) -> Option<(f64, f64)> {
    PARAMETER_RANGES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, lo, hi)| (lo, hi))
}

/// `value` within the declared range of the parameter `name`.
fn ranged(name: &'static str, value: f64) -> Result<(), ParameterError> {
    let (lo, hi) = parameter_range(name).expect("every checked parameter has a declared range");
    require(value >= lo && value <= hi, name, value, || {
        format!("[{lo}, {hi}]")
    })
}

impl Parameters {
    /// Checks every parameter against its declared range and the consistency conditions; the
    /// first invalid one is returned with its allowed range.
    pub fn validate(&self) -> Result<(), ParameterError> {
        for (name, value) in self.numeric_values() {
            ranged(name, value)?;
        }
        below(
            "displacer.rod_diameter",
            self.displacer.rod_diameter,
            self.displacer.diameter,
            "the displacer diameter",
        )?;
        require(
            self.dead_volume.compression + self.dead_volume.expansion > 0.0,
            "dead_volume.compression",
            self.dead_volume.compression,
            || "> 0 when dead_volume.expansion is 0 (the pressure must stay finite)".into(),
        )?;
        self.check_kinematics()?;
        below(
            "regenerator.inner_diameter",
            self.regenerator.inner_diameter,
            self.regenerator.outer_diameter,
            "regenerator.outer_diameter",
        )?;
        below(
            "conduction.inner_diameter",
            self.conduction.inner_diameter,
            self.conduction.outer_diameter,
            "conduction.outer_diameter",
        )?;
        self.check_control()
    }

    fn check_control(&self) -> Result<(), ParameterError> {
        let c = &self.control;
        require(
            c.speed_min <= c.speed_max,
            "control.speed_min",
            c.speed_min,
            || format!("<= control.speed_max ({} rad/s)", c.speed_max),
        )?;
        let bus = c.mode == ControlMode::BusPower;
        require(
            !bus || self.drive.model == DriveModel::Bldc,
            "control.mode",
            3.0, // the item's value in the description
            || {
                "bus_power only with drive.model = bldc (without a drive there is no bus power)"
                    .into()
            },
        )?;
        // A regulating mode sets the speed, so the shaft angle follows from it.
        require(
            c.mode == ControlMode::Speed || self.crank_angle_source == CrankAngleSource::Integrated,
            "control.mode",
            if bus { 3.0 } else { 2.0 }, // the item's value in the description
            || {
                "cold_temperature and bus_power only with crank_angle_source = integrated (they set the speed; the angle follows from it)".into()
            },
        )?;
        Ok(())
    }

    /// Every numeric parameter by its name, in the order of [`PARAMETER_RANGES`].
    pub fn numeric_values(&self) -> [(&'static str, f64); 56] {
        let (d, r, k) = (&self.displacer, &self.regenerator, &self.conduction);
        let m = &self.drive;
        let v = &self.dead_volume;
        [
            ("phase_shift", self.phase_shift),
            ("mean_pressure", self.mean_pressure),
            ("charge.fill_pressure", self.charge.fill_pressure),
            ("charge.fill_temperature", self.charge.fill_temperature),
            ("piston.diameter", self.piston.diameter),
            ("piston.stroke", self.piston.stroke),
            ("displacer.diameter", d.diameter),
            ("displacer.stroke", d.stroke),
            ("displacer.length", d.length),
            ("displacer.gap", d.gap),
            ("displacer.rod_diameter", d.rod_diameter),
            ("crank.rod_length", self.crank.rod_length),
            ("dead_volume.compression", v.compression),
            ("dead_volume.expansion", v.expansion),
            ("dead_volume.cooler", v.cooler),
            ("dead_volume.freezer", v.freezer),
            ("regenerator.outer_diameter", r.outer_diameter),
            ("regenerator.inner_diameter", r.inner_diameter),
            ("regenerator.length", r.length),
            ("regenerator.porosity", r.porosity),
            ("regenerator.wire_diameter", r.wire_diameter),
            ("regenerator.specific_area", r.specific_area),
            ("cooler.count", self.cooler.count as f64),
            ("cooler.diameter", self.cooler.diameter),
            ("cooler.length", self.cooler.length),
            ("freezer.count", self.freezer.count as f64),
            ("freezer.diameter", self.freezer.diameter),
            ("freezer.length", self.freezer.length),
            ("passage.count", self.passage.count as f64),
            ("passage.diameter", self.passage.diameter),
            ("passage.length", self.passage.length),
            ("conduction.conductivity", k.conductivity),
            ("conduction.outer_diameter", k.outer_diameter),
            ("conduction.inner_diameter", k.inner_diameter),
            ("conduction.length", k.length),
            ("friction.multiplier", self.friction.multiplier),
            (
                "friction.mechanical_efficiency",
                self.friction.mechanical_efficiency,
            ),
            ("pump.gap_nusselt", self.pump.gap_nusselt),
            ("pump.mass_flow_factor", self.pump.mass_flow_factor),
            (
                "exergy.reference_temperature",
                self.exergy.reference_temperature,
            ),
            ("substeps", self.substeps as f64),
            ("drive.torque_constant", m.torque_constant),
            ("drive.resistance", m.resistance),
            (
                "drive.resistance_temperature_coefficient",
                m.resistance_temperature_coefficient,
            ),
            ("drive.winding_temperature", m.winding_temperature),
            ("drive.core.hysteresis", m.core.hysteresis),
            ("drive.core.eddy", m.core.eddy),
            ("drive.electronics.standby", m.electronics.standby),
            ("drive.electronics.proportional", m.electronics.proportional),
            ("drive.electronics.resistive", m.electronics.resistive),
            ("control.proportional_gain", self.control.proportional_gain),
            ("control.integral_gain", self.control.integral_gain),
            ("control.speed_min", self.control.speed_min),
            ("control.speed_max", self.control.speed_max),
            ("control.slew_rate", self.control.slew_rate),
            ("control.period", self.control.period),
        ]
    }

    fn check_kinematics(&self) -> Result<(), ParameterError> {
        let crank = matches!(
            self.kinematics,
            Kinematics::BetaCrank | Kinematics::AlphaCrank
        );
        if crank {
            let half = 0.5 * self.piston.stroke.max(self.displacer.stroke);
            require(
                self.crank.rod_length > half,
                "crank.rod_length",
                self.crank.rod_length,
                || format!("> {half} m (half the longer stroke)"),
            )?;
        }
        let beta = matches!(self.kinematics, Kinematics::BetaSin | Kinematics::BetaCrank);
        if beta {
            let (dp, dd) = (self.piston.diameter, self.displacer.diameter);
            require(
                (dp - dd).abs() <= 1e-9 * dp,
                "displacer.diameter",
                dd,
                || format!("= piston.diameter ({dp} m) for a beta machine (one bore)"),
            )?;
        }
        Ok(())
    }
}

/// Declared range of `T_cold` and `T_hot` (K), inclusive: from a few kelvin (below any
/// cryocooler's cold end) to well above ambient. The gas property fits and the loss correlations
/// hold on narrower ranges; leaving those is a notice ([`super::envelope`]), not a refusal.
pub const TEMPERATURE_RANGE: (f64, f64) = (1.0, 1000.0);
/// Declared range of `speed` (rad/s), inclusive, either sign (negative: the machine turns
/// backwards): ±1000 rad/s, about ±9549 rpm or ±159 Hz, above the drive frequency of any rotary or
/// linear Stirling cryocooler (tens of hertz).
pub const SPEED_RANGE: (f64, f64) = (-1000.0, 1000.0);
/// Declared range of the `bus_power_demand` input (W), inclusive.
pub const BUS_POWER_RANGE: (f64, f64) = (0.0, 1e6);
/// Declared range of the `crank_angle` input (rad), inclusive: ±1e9 rad (about 1.6e8
/// revolutions). At its ends the spacing of doubles is 1.2e-7 rad, a fiftieth of the finest
/// substep (2π/1e6); the grid index stays below 1.6e14, exact in a double and far from `i64`'s
/// limits. The integrated angle that would leave it wraps by whole revolutions.
pub const CRANK_ANGLE_RANGE: (f64, f64) = (-1.0e9, 1.0e9);

fn within(
    name: &'static str,
    value: f64,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Result<(), ParameterError> {
    require(value >= lo && value <= hi, name, value, || {
        format!("[{lo}, {hi}] {unit}")
    })
}

impl Inputs {
    /// Checks the temperatures and the speed against their declared ranges
    /// ([`TEMPERATURE_RANGE`], [`SPEED_RANGE`]), the crank angle aside. Any order of the
    /// temperatures and either sign of the speed simulates; the regimes they enter are notices
    /// ([`super::envelope`]).
    pub fn validate_operating_point(&self) -> Result<(), ParameterError> {
        within("T_cold", self.T_cold, TEMPERATURE_RANGE, "K")?;
        within("T_hot", self.T_hot, TEMPERATURE_RANGE, "K")?;
        within("T_setpoint", self.T_setpoint, TEMPERATURE_RANGE, "K")?;
        within(
            "bus_power_demand",
            self.bus_power_demand,
            BUS_POWER_RANGE,
            "W",
        )?;
        within("speed", self.speed, SPEED_RANGE, "rad/s")
    }

    /// Checks the crank angle ([`CRANK_ANGLE_RANGE`]) and the operating point against their
    /// declared ranges.
    pub fn validate(&self) -> Result<(), ParameterError> {
        within("crank_angle", self.crank_angle, CRANK_ANGLE_RANGE, "rad")?;
        self.validate_operating_point()
    }
}
