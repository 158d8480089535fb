//! The isothermal cycle (model reference §3–§7, §11): total mass, pressure, mass distribution and interface
//! mass flows at any crank angle, the cycle constants evaluated once on the crank-angle grid, and
//! every instantaneous heat flow and loss rate.

use super::gas::Gas;
pub use super::geometry::Geometry;
use super::kinematics::{Mechanism, Volumes};
use super::lanes::{Pair, Real};
use super::losses::{
    conduction, finite_speed, hysteresis, mechanical_friction, pump, regenerator_flow,
    regenerator_thermal, shuttle, tube_flow::TubeFlow, Loss, LossSet,
};
use super::params::*;
use std::f64::consts::PI;

mod constants;
mod flows;
pub mod pv_loop;
mod rate_sums;

/// A validated machine: parameters, gas, mechanism and derived geometry.
#[derive(Clone, Debug)]
pub struct Model {
    pub parameters: Parameters,
    pub gas: Gas,
    pub mechanism: Mechanism,
    pub geometry: Geometry,
    /// The volumes on the fixed crank-angle grid θ_k = k (2π/n), k = 0..n for n =
    /// `parameters.substeps`: the mechanism depends on the parameters only, so the march and the
    /// cycle constants read it instead of evaluating sines at every point (40 B a point).
    grid: Vec<Volumes>,
    /// The grid's points two by two side by side ([`Pair`]: points 2i and 2i + 1, the last
    /// point beside itself for an odd count), for the grid sums' lane pairs.
    grid_pairs: Vec<Volumes<Pair>>,
    /// Means over the grid that depend on the parameters only.
    volume_means: VolumeMeans,
}

/// Parameter-only means over the crank-angle grid.
#[derive(Clone, Copy, Debug)]
struct VolumeMeans {
    /// Mean volume of the whole working gas [m³].
    total: f64,
    /// Mean compression-space volume [m³].
    compression: f64,
    /// Mean of 1/(total volume) [1/m³].
    inverse_total: f64,
}

/// The angle of grid point `k` of `n` a revolution \[rad\]: k (2π/n), the one definition the
/// grid table and the march share (so that a grid point's volumes are bit for bit the table's).
#[inline]
pub fn grid_angle(k: i64, n: usize) -> f64 {
    k as f64 * (2.0 * PI / n as f64)
}

/// (sin θ_k, cos θ_k) of the `n` grid points of a revolution, k = 0..n − 1 \[1\]: what a model's
/// grid is built from, a function of `n` only.
pub fn grid_sines(n: usize) -> Vec<(f64, f64)> {
    (0..n as i64).map(|k| grid_angle(k, n).sin_cos()).collect()
}

/// The losses of the tube bundles, in the order of [`Flows::tubes`].
const TUBE_LOSSES: [Loss; 3] = [Loss::PassageFlow, Loss::CoolerFlow, Loss::FreezerFlow];

/// Gas properties of one space, at its temperature and the cycle-mean pressure.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpaceProperties {
    /// Temperature \[K\].
    pub temperature: f64,
    /// Viscosity [Pa s].
    pub viscosity: f64,
    /// Conductivity [W/(m K)].
    pub conductivity: f64,
    /// Isobaric specific heat [J/(kg K)].
    pub cp: f64,
}

/// Quantities the equations define over a whole cycle (model reference §11), computed on the crank-angle
/// grid for one operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleConstants {
    /// The inputs these constants are for (the crank angle does not enter them).
    pub operating_point: Inputs,
    /// Crank-angle grid points per revolution \[1\].
    pub substeps: usize,
    /// Log-mean regenerator temperature, eq. (3) \[K\].
    pub regenerator_temperature: f64,
    /// Total gas mass m_t \[kg\].
    pub gas_mass: f64,
    /// Cycle-mean pressure ⟨p⟩ \[Pa\] (also the buffer pressure).
    pub mean_pressure: f64,
    /// Largest and smallest pressure on the grid \[Pa\].
    pub max_pressure: f64,
    pub min_pressure: f64,
    /// Mean volume of the whole working gas \[m³\].
    pub mean_total_volume: f64,
    /// Mean compression-space volume \[m³\].
    pub mean_compression_volume: f64,
    /// Largest |ṁ_reg| on the grid [kg/s].
    pub max_regenerator_flow: f64,
    /// ⟨|ṁ_reg|⟩ [kg/s].
    pub mean_regenerator_flow: f64,
    /// Regenerator Reynolds numbers at the maximum and the mean flow \[1\].
    pub regenerator_reynolds_max: f64,
    pub regenerator_reynolds_mean: f64,
    /// Regenerator thermal effectiveness ε_reg \[1\].
    pub regenerator_effectiveness: f64,
    /// Oscillation Peclet number of the gas spring \[1\].
    pub hysteresis_peclet: f64,
    pub hot: SpaceProperties,
    pub regenerator: SpaceProperties,
    pub cold: SpaceProperties,
    /// At (T_h + T_c)/2: the gap gas.
    pub gap: SpaceProperties,
    /// γ at T_h \[1\].
    pub gamma_hot: f64,
    /// a/c of the finite-speed loss [s/m].
    pub finite_speed_a_over_c: f64,
    /// (1 − ε_reg) c_p ΔT (× ½ by option): regenerator loss per unit |ṁ_reg| [J/kg].
    pub regenerator_loss_per_mass: f64,
    /// Loss rates that are constant over a cycle \[W\] (zero for the time-resolved ones).
    pub constant_loss: LossSet,
    /// The constant factors of the instantaneous equations.
    pub instant: InstantConstants,
}

/// The products and quotients of the instantaneous equations that are constant at an operating
/// point, evaluated once: the instants need fewer divisions, and the inverse temperatures turn the
/// divisions by a temperature at each point into products (the same values to round-off). With
/// 1/(m_t r), 1/p comes without a division, and from it every space's inverse density r T/p,
/// which the flow losses are written in; with the flow offsets, every flow from ṁ_ck and dp/dθ
/// by one product and one difference.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InstantConstants {
    /// m_t r [J/K].
    pub mass_gas_constant: f64,
    /// 1/(m_t r) [K/J].
    pub inverse_mass_gas_constant: f64,
    /// ω/(r T_h): the compression space's outflow per unit p' V_c + p V_c' [kg/(J rad)].
    pub speed_over_rt_hot: f64,
    /// Where each flow is evaluated, from the compression side ([`FlowOffsets`]).
    pub flow_offsets: FlowOffsets,
    /// The regenerator's term V_r/T_r of Σ V_i/T_i [m³/K].
    pub regenerator_reduced_volume: f64,
    /// 1/T_h, 1/T_c \[1/K\]: the volumes multiply by them (a division fewer at each of four
    /// places a point; the same values to round-off).
    pub inverse_t_hot: f64,
    pub inverse_t_cold: f64,
    /// r T_h, r T_r, r T_c: pressure over density [J/kg].
    pub rt_hot: f64,
    pub rt_regenerator: f64,
    pub rt_cold: f64,
    /// The regenerator matrix at the regenerator viscosity.
    pub regenerator: regenerator_flow::Matrix,
    /// The tube bundles at the viscosity of their space (hot, hot, cold).
    pub passage: TubeFlow,
    pub cooler: TubeFlow,
    pub freezer: TubeFlow,
}

/// ω Σ V_i/(r T_i) over the dead spaces between the compression space and each place a flow is
/// evaluated [kg rad/(Pa s)]: the flow there is ṁ_ck − (dp/dθ) × the offset. A space's middle
/// counts half of it: the cooler's and the freezer's representative flows are the means of
/// their interfaces' (ṁ_ck + ṁ_kr)/2 and (ṁ_rf + ṁ_fe)/2, the regenerator's (ṁ_kr + ṁ_rf)/2.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlowOffsets {
    /// ½ ω V_k/(r T_h): the cooler's middle.
    pub cooler: f64,
    /// ω V_k/(r T_h): the cooler–regenerator interface.
    pub kr: f64,
    /// kr + ½ ω V_r/(r T_r): the regenerator's middle.
    pub regenerator: f64,
    /// kr + ω V_r/(r T_r): the regenerator–freezer interface.
    pub rf: f64,
    /// rf + ½ ω V_f/(r T_c): the freezer's middle.
    pub freezer: f64,
    /// rf + ω V_f/(r T_c): the freezer–expansion interface.
    pub fe: f64,
}

impl FlowOffsets {
    /// The offsets at speed over gas constant ω/r [kg K/(J s)] of the dead spaces' V_i/T_i
    /// (cooler at T_h, regenerator at T_r, freezer at T_c) [m³/K].
    pub fn new(speed_over_gas_constant: f64, cooler: f64, regenerator: f64, freezer: f64) -> Self {
        let w = speed_over_gas_constant;
        let (k, r, f) = (w * cooler, w * regenerator, w * freezer);
        let rf = k + r;
        FlowOffsets {
            cooler: 0.5 * k,
            kr: k,
            regenerator: k + 0.5 * r,
            rf,
            freezer: rf + 0.5 * f,
            fe: rf + f,
        }
    }
}

/// The integrands of the time integration ([`super::balance::Energies`]) at one crank angle:
/// the fields of [`Instant`] of the same names.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    pub pressure: f64,
    pub heat_flow_expansion: f64,
    pub heat_flow_compression: f64,
    pub indicated_power: f64,
    pub loss: LossSet,
    pub buffer_power: f64,
    pub shaft_torque: f64,
}

/// Everything at one crank angle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Instant {
    pub volumes: Volumes,
    /// Uniform pressure p \[Pa\].
    pub pressure: f64,
    /// Compression-space and expansion-space pressures with the flow drops \[Pa\].
    pub pressure_compression: f64,
    pub pressure_expansion: f64,
    /// Interface mass flows, positive towards the cold end [kg/s]:
    /// compression→cooler, cooler→regenerator, regenerator→freezer, freezer→expansion.
    pub flow_ck: f64,
    pub flow_kr: f64,
    pub flow_rf: f64,
    pub flow_fe: f64,
    /// Representative regenerator flow (ṁ_kr + ṁ_rf)/2 [kg/s].
    pub flow_regenerator: f64,
    /// p dV_e/dt and p dV_c/dt \[W\].
    pub heat_flow_expansion: f64,
    pub heat_flow_compression: f64,
    /// −p d(V_c + V_e)/dt \[W\].
    pub indicated_power: f64,
    /// Loss rates \[W\].
    pub loss: LossSet,
    /// Drive torque [N m].
    pub shaft_torque: f64,
    /// The buffer pressure's power ⟨p⟩ d(V_c + V_e)/dt \[W\]: the shaft's power is the indicated
    /// power, the work losses' and this (shaft_torque × ω), and over a revolution at constant
    /// inputs this one is 0.
    pub buffer_power: f64,
}

impl Instant {
    /// The integrands of this instant.
    #[inline]
    pub fn rates(&self) -> Rates {
        Rates {
            pressure: self.pressure,
            heat_flow_expansion: self.heat_flow_expansion,
            heat_flow_compression: self.heat_flow_compression,
            indicated_power: self.indicated_power,
            loss: self.loss,
            buffer_power: self.buffer_power,
            shaft_torque: self.shaft_torque,
        }
    }
}

fn switch<T: Real>(on: bool, value: T) -> T {
    if on {
        value
    } else {
        T::splat(0.0)
    }
}

/// Log-mean regenerator temperature, eq. (3): T_r = (T_h − T_c)/ln(T_h/T_c) \[K\], for any
/// positive `t_hot` and `t_cold` \[K\] in either order. Written as ΔT/ln_1p(ΔT/T_c), it tends
/// to T without cancellation as T_h → T_c, and equals T at T_h = T_c (the limit of the equation).
pub fn log_mean_temperature(t_hot: f64, t_cold: f64) -> f64 {
    let delta = t_hot - t_cold;
    if delta == 0.0 {
        t_cold
    } else {
        delta / (delta / t_cold).ln_1p()
    }
}

impl Model {
    /// Validates the parameters and derives the geometry.
    pub fn new(parameters: Parameters) -> Result<Model, ParameterError> {
        Model::with_grid_sines(parameters, &[])
    }

    /// [`Model::new`] with the grid's sines given, [`grid_sines`]`(parameters.substeps)`, for a
    /// caller that builds many models on one grid (they were 29 % of a design point's
    /// instructions in the optimiser's evaluator); sines of another length are not used.
    pub fn with_grid_sines(
        parameters: Parameters,
        sines: &[(f64, f64)],
    ) -> Result<Model, ParameterError> {
        parameters.validate()?;
        let mechanism = Mechanism::new(&parameters);
        let n = parameters.substeps as usize;
        let own;
        let sines = if sines.len() == n {
            sines
        } else {
            own = grid_sines(n);
            &own
        };
        // Bit for bit mechanism.at(grid_angle(k, n)), which is at_trig of the same sin_cos.
        let grid: Vec<Volumes> = sines
            .iter()
            .map(|&(sin, cos)| mechanism.at_trig(sin, cos))
            .collect();
        let mut model = Model {
            gas: Gas::new(parameters.gas),
            geometry: Geometry::new(&parameters, &mechanism),
            mechanism,
            parameters,
            grid_pairs: grid
                .chunks(2)
                .map(|two| Volumes::pair(&two[0], two.last().expect("a chunk")))
                .collect(),
            grid,
            volume_means: VolumeMeans {
                total: 0.0,
                compression: 0.0,
                inverse_total: 0.0,
            },
        };
        model.volume_means = model.volume_means();
        Ok(model)
    }

    /// The grid's parameter-only means.
    fn volume_means(&self) -> VolumeMeans {
        let n = self.grid.len() as f64;
        let (mut total, mut compression, mut inverse_total) = (0.0, 0.0, 0.0);
        for v in &self.grid {
            let t = self.total_volume(v);
            total += t;
            inverse_total += 1.0 / t;
            compression += v.compression;
        }
        VolumeMeans {
            total: total / n,
            compression: compression / n,
            inverse_total: inverse_total / n,
        }
    }

    /// Grid points per revolution \[1\].
    pub fn substeps(&self) -> usize {
        self.grid.len()
    }

    /// Total working-gas volume at one crank angle [m³].
    fn total_volume(&self, v: &Volumes) -> f64 {
        let p = &self.parameters;
        let gap = switch(p.options.include_gap_volume, self.geometry.gap_volume);
        v.compression
            + p.dead_volume.cooler
            + self.geometry.regenerator_volume
            + gap
            + p.dead_volume.freezer
            + v.expansion
    }

    /// Everything at crank angle `theta` \[rad\] for the cycle constants `c`.
    #[inline]
    pub fn instant(&self, c: &CycleConstants, theta: f64) -> Instant {
        self.instant_at(c, &self.mechanism.at(theta))
    }

    /// Everything at grid point `k` (taken modulo the substeps) of the fixed grid: bit for bit
    /// [`Model::instant`] at [`grid_angle`]`(k)` reduced to one revolution.
    #[inline]
    pub fn instant_on_grid(&self, c: &CycleConstants, k: usize) -> Instant {
        self.evaluate(c, &self.grid[k % self.grid.len()])
    }

    /// The integrands at grid point `k` (< substeps): [`Model::instant_on_grid`]`.rates()`.
    #[inline]
    pub fn rates_on_grid(&self, c: &CycleConstants, k: usize) -> Rates {
        self.evaluate(c, &self.grid[k]).rates()
    }

    /// The sums over the grid's points (one revolution from a boundary, in grid order) of the
    /// integrands: the pressure \[Pa\], heat flows, indicated power and loss rates \[W\]. Over a
    /// periodic revolution the march's trapezoids add up to these sums times one substep's
    /// duration (each point weighs ½ + ½), so one revolution's integrals come from one
    /// rates-only pass with no per-segment energies. The constant loss rates enter once, n times
    /// each.
    pub fn grid_rate_sums(&self, c: &CycleConstants) -> Rates {
        let mut sum = self.resolved_rate_sums(c);
        sum.loss
            .add_scaled(&c.constant_loss, self.grid.len() as f64);
        sum
    }

    /// Everything at one set of volumes.
    pub fn instant_at(&self, c: &CycleConstants, v: &Volumes) -> Instant {
        self.evaluate(c, v)
    }

    /// The integrands at crank angle `theta` \[rad\]: [`Model::instant`]`.rates()` without the
    /// quantities only the outputs need (shaft torque, space pressures).
    #[inline]
    pub fn rates(&self, c: &CycleConstants, theta: f64) -> Rates {
        self.evaluate(c, &self.mechanism.at(theta)).rates()
    }

    /// The instantaneous equations, inlined into each caller so that what a caller does not
    /// use is not computed.
    #[inline(always)]
    fn evaluate(&self, c: &CycleConstants, v: &Volumes) -> Instant {
        let omega = c.operating_point.speed;
        let flows = self.flows(c, v);
        let (pressure, ck, regen_flow) = (flows.pressure, flows.ck, flows.regenerator);
        let o = &c.instant.flow_offsets;
        let (kr, rf, fe) = (flows.at(o.kr), flows.at(o.rf), flows.at(o.fe));
        let mut loss = c.constant_loss;
        let point = self.point_losses(c, v, &flows);
        if let Some(w) = point.regenerator_flow {
            loss[Loss::RegeneratorFlow] = w;
        }
        loss[Loss::RegeneratorThermal] = point.regenerator_thermal;
        if let Some(w) = point.finite_speed {
            loss[Loss::FiniteSpeed] = w;
        }
        let dp_regen = point.regenerator_drop;
        // Only the bundles that are there, at 1/ρ = r T/p of their space.
        let mut drops = [0.0; 3];
        for (((tube, drop), flow), which) in self
            .tubes(c)
            .iter()
            .zip(&mut drops)
            .zip(flows.tubes())
            .zip(TUBE_LOSSES)
        {
            if let Some((bundle, rt)) = tube {
                (*drop, loss[which]) = bundle.drop_and_power(flow, rt * flows.inverse_pressure);
            }
        }
        let [dp_pass, dp_cool, dp_frz] = drops;

        let heat_flow_expansion = omega * pressure * v.d_expansion;
        let heat_flow_compression = omega * pressure * v.d_compression;
        let gas_torque = -(pressure - c.mean_pressure) * (v.d_compression + v.d_expansion);
        // The loss torque opposes the motion in either direction: torque × ω = the loss power.
        let loss_torque = if omega != 0.0 {
            loss.work() / omega
        } else {
            0.0
        };
        Instant {
            volumes: *v,
            pressure,
            pressure_compression: pressure + dp_pass + dp_cool + 0.5 * dp_regen,
            pressure_expansion: pressure - 0.5 * dp_regen - dp_frz,
            flow_ck: ck,
            flow_kr: kr,
            flow_rf: rf,
            flow_fe: fe,
            flow_regenerator: regen_flow,
            heat_flow_expansion,
            heat_flow_compression,
            indicated_power: -(heat_flow_expansion + heat_flow_compression),
            loss,
            shaft_torque: gas_torque + loss_torque,
            buffer_power: omega * c.mean_pressure * (v.d_compression + v.d_expansion),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Given or computed, the sines give every grid point the volumes of `Mechanism::at` at its
    /// angle, bit for bit; sines of another grid are not used.
    #[test]
    fn grid_from_given_sines_is_the_direct_evaluation() {
        let mut parameters = crate::presets::omega();
        let direct = |model: &Model| {
            let n = model.substeps();
            (0..n as i64)
                .map(|k| model.mechanism.at(grid_angle(k, n)))
                .collect::<Vec<_>>()
        };
        let bits = |grid: &[Volumes]| {
            grid.iter()
                .flat_map(|v| {
                    [
                        v.compression,
                        v.expansion,
                        v.d_compression,
                        v.d_expansion,
                        v.d_piston,
                    ]
                })
                .map(f64::to_bits)
                .collect::<Vec<_>>()
        };
        let sines = grid_sines(360);
        for substeps in [360, 7, 1000] {
            parameters.substeps = substeps;
            let given = Model::with_grid_sines(parameters, &sines).unwrap();
            assert_eq!(bits(&given.grid), bits(&direct(&given)), "{substeps}");
            assert_eq!(
                bits(&given.grid),
                bits(&Model::new(parameters).unwrap().grid)
            );
        }
    }
}
