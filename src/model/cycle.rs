//! The isothermal cycle (spec §3–§7, §11): total mass, pressure, mass distribution and interface
//! mass flows at any crank angle, the cycle constants evaluated once on the crank-angle grid, and
//! every instantaneous heat flow and loss rate.

use super::gas::Gas;
pub use super::geometry::Geometry;
use super::kinematics::{Mechanism, Volumes};
use super::losses::{
    conduction, finite_speed, hysteresis, mechanical_friction, pump, regenerator_flow,
    regenerator_thermal, shuttle, tube_flow::TubeFlow, Loss, LossSet,
};
use super::params::*;
use std::f64::consts::PI;

/// A validated machine: parameters, gas, mechanism and derived geometry.
#[derive(Clone, Debug)]
pub struct Model {
    pub parameters: Parameters,
    pub gas: Gas,
    pub mechanism: Mechanism,
    pub geometry: Geometry,
}

/// Gas properties of one space, at its temperature and the cycle-mean pressure.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpaceProperties {
    /// Temperature [K].
    pub temperature: f64,
    /// Viscosity [Pa s].
    pub viscosity: f64,
    /// Conductivity [W/(m K)].
    pub conductivity: f64,
    /// Isobaric specific heat [J/(kg K)].
    pub cp: f64,
}

/// Quantities the equations define over a whole cycle (spec §11), computed on the crank-angle
/// grid for one operating point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CycleConstants {
    /// The inputs these constants are for (the crank angle does not enter them).
    pub operating_point: Inputs,
    /// Crank-angle grid points per revolution [1].
    pub substeps: usize,
    /// Log-mean regenerator temperature, eq. (3) [K].
    pub regenerator_temperature: f64,
    /// Total gas mass m_t [kg].
    pub gas_mass: f64,
    /// Cycle-mean pressure ⟨p⟩ [Pa] (also the buffer pressure).
    pub mean_pressure: f64,
    /// Largest and smallest pressure on the grid [Pa].
    pub max_pressure: f64,
    pub min_pressure: f64,
    /// Mean volume of the whole working gas [m³].
    pub mean_total_volume: f64,
    /// Mean compression-space volume [m³].
    pub mean_compression_volume: f64,
    /// Largest |ṁ_reg| on the grid [kg/s].
    pub max_regenerator_flow: f64,
    /// ⟨|ṁ_reg|⟩ [kg/s].
    pub mean_regenerator_flow: f64,
    /// Regenerator Reynolds numbers at the maximum and the mean flow [1].
    pub regenerator_reynolds_max: f64,
    pub regenerator_reynolds_mean: f64,
    /// Regenerator thermal effectiveness ε_reg [1].
    pub regenerator_effectiveness: f64,
    /// Oscillation Peclet number of the gas spring [1].
    pub hysteresis_peclet: f64,
    pub hot: SpaceProperties,
    pub regenerator: SpaceProperties,
    pub cold: SpaceProperties,
    /// At (T_h + T_c)/2: the gap gas.
    pub gap: SpaceProperties,
    /// γ at T_h [1].
    pub gamma_hot: f64,
    /// a/c of the finite-speed loss [s/m].
    pub finite_speed_a_over_c: f64,
    /// (1 − ε_reg) c_p ΔT (× ½ by option): regenerator loss per unit |ṁ_reg| [J/kg].
    pub regenerator_loss_per_mass: f64,
    /// Loss rates that are constant over a cycle [W] (zero for the time-resolved ones).
    pub constant_loss: LossSet,
    /// The constant factors of the instantaneous equations.
    pub instant: InstantConstants,
}

/// The products and quotients of the instantaneous equations that are constant at an operating
/// point, evaluated once with the operations and operands the equations use: every instant is bit
/// for bit what evaluating them at each crank angle gives, with fewer divisions.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InstantConstants {
    /// m_t r [J/K].
    pub mass_gas_constant: f64,
    /// ω/r [kg K/(J s)].
    pub speed_over_gas_constant: f64,
    /// The regenerator's term V_r/T_r of Σ V_i/T_i [m³/K].
    pub regenerator_reduced_volume: f64,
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

/// The integrands of the time integration ([`super::balance::Energies`]) at one crank angle:
/// the fields of [`Instant`] of the same names.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rates {
    pub pressure: f64,
    pub heat_flow_expansion: f64,
    pub heat_flow_compression: f64,
    pub indicated_power: f64,
    pub loss: LossSet,
}

/// Everything at one crank angle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Instant {
    pub volumes: Volumes,
    /// Uniform pressure p [Pa].
    pub pressure: f64,
    /// Compression-space and expansion-space pressures with the flow drops [Pa].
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
    /// p dV_e/dt and p dV_c/dt [W].
    pub heat_flow_expansion: f64,
    pub heat_flow_compression: f64,
    /// −p d(V_c + V_e)/dt [W].
    pub indicated_power: f64,
    /// Loss rates [W].
    pub loss: LossSet,
    /// Drive torque [N m].
    pub shaft_torque: f64,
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
        }
    }
}

/// `x / t` for a positive finite `t`, without the division when `x` is a zero (±0/t is ±0):
/// the quotient bit for bit. The dead volumes of a machine without a cooler or freezer are 0.
#[inline(always)]
fn per_temperature(x: f64, t: f64) -> f64 {
    if x == 0.0 {
        x
    } else {
        x / t
    }
}

fn switch(on: bool, value: f64) -> f64 {
    if on {
        value
    } else {
        0.0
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
        parameters.validate()?;
        let mechanism = Mechanism::new(&parameters);
        Ok(Model {
            gas: Gas::new(parameters.gas),
            geometry: Geometry::new(&parameters, &mechanism),
            mechanism,
            parameters,
        })
    }

    /// Σ V_i/T_i and its θ-derivative at one crank angle [m³/K, m³/(K rad)], with the
    /// regenerator's constant term `regen_reduced` = V_r/T_r.
    #[inline(always)]
    fn reduced_volume(
        &self,
        v: &Volumes,
        t_hot: f64,
        regen_reduced: f64,
        t_cold: f64,
    ) -> (f64, f64) {
        let p = &self.parameters;
        let s = (v.compression + p.dead_volume.cooler) / t_hot
            + regen_reduced
            + (v.expansion + p.dead_volume.freezer) / t_cold;
        let ds = v.d_compression / t_hot + v.d_expansion / t_cold;
        (s, ds)
    }

    /// The volumes at the `n` grid angles θ_k = 2πk/n.
    fn grid(&self, n: usize) -> impl Iterator<Item = Volumes> + '_ {
        (0..n).map(move |k| self.mechanism.at(2.0 * PI * k as f64 / n as f64))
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

    /// The cycle constants at an operating point on a grid of `parameters.substeps` points.
    pub fn cycle_constants(&self, op: Inputs) -> Result<CycleConstants, ParameterError> {
        op.validate_operating_point()?;
        let p = &self.parameters;
        let n = p.substeps as usize;
        let (t_h, t_c) = (op.T_hot, op.T_cold);
        let t_r = log_mean_temperature(t_h, t_c);
        let r = self.gas.gas_constant();
        let regen_reduced = self.geometry.regenerator_gas_volume / t_r;
        // One pass over the grid for the geometric means (no allocation: the grid is recomputed
        // in each pass, which is cheaper than storing it when the inputs change every step).
        let (mut sum_inverse, mut s_min, mut s_max) = (0.0, f64::INFINITY, 0.0f64);
        let (mut sum_total, mut sum_compression, mut sum_inverse_total) = (0.0, 0.0, 0.0);
        for v in self.grid(n) {
            let s = self.reduced_volume(&v, t_h, regen_reduced, t_c).0;
            sum_inverse += 1.0 / s;
            s_min = s_min.min(s);
            s_max = s_max.max(s);
            let total = self.total_volume(&v);
            sum_total += total;
            sum_inverse_total += 1.0 / total;
            sum_compression += v.compression;
        }
        let mean_inverse = sum_inverse / n as f64;
        let gas_mass = match p.charge_mode {
            ChargeMode::FixedMass => {
                let mean_inverse_fill = p.charge.fill_temperature * sum_inverse_total / n as f64;
                p.charge.fill_pressure / (r * mean_inverse_fill)
            }
            ChargeMode::MeanPressure => match p.options.mean_pressure_definition {
                MeanPressureDefinition::Arithmetic => p.mean_pressure / (r * mean_inverse),
                MeanPressureDefinition::Geometric => p.mean_pressure * (s_min * s_max).sqrt() / r,
            },
        };
        let mut c = CycleConstants {
            operating_point: op,
            substeps: n,
            regenerator_temperature: t_r,
            gas_mass,
            mean_pressure: gas_mass * r * mean_inverse,
            max_pressure: gas_mass * r / s_min,
            min_pressure: gas_mass * r / s_max,
            mean_total_volume: sum_total / n as f64,
            mean_compression_volume: sum_compression / n as f64,
            max_regenerator_flow: 0.0,
            mean_regenerator_flow: 0.0,
            regenerator_reynolds_max: 0.0,
            regenerator_reynolds_mean: 0.0,
            regenerator_effectiveness: 1.0,
            hysteresis_peclet: 0.0,
            hot: SpaceProperties::default(),
            regenerator: SpaceProperties::default(),
            cold: SpaceProperties::default(),
            gap: SpaceProperties::default(),
            gamma_hot: self.gas.gamma(t_h),
            finite_speed_a_over_c: finite_speed::a_over_c(self.gas.gamma(t_h), r, t_h),
            regenerator_loss_per_mass: 0.0,
            constant_loss: LossSet::default(),
            instant: InstantConstants::default(),
        };
        let properties = |t: f64| {
            let rho = self.gas.density(c.mean_pressure, t);
            SpaceProperties {
                temperature: t,
                viscosity: self.gas.viscosity(t, rho),
                conductivity: self.gas.conductivity(t, rho),
                cp: self.gas.cp(t),
            }
        };
        c.hot = properties(t_h);
        c.regenerator = properties(t_r);
        c.cold = properties(t_c);
        c.gap = properties(0.5 * (t_h + t_c));
        let g = &self.geometry;
        c.instant = InstantConstants {
            mass_gas_constant: gas_mass * r,
            speed_over_gas_constant: op.speed / r,
            regenerator_reduced_volume: regen_reduced,
            rt_hot: r * t_h,
            rt_regenerator: r * t_r,
            rt_cold: r * t_c,
            regenerator: regenerator_flow::Matrix::new(
                c.regenerator.viscosity,
                p.regenerator.length,
                g.regenerator_hydraulic_diameter,
            ),
            passage: TubeFlow::new(g.passage, c.hot.viscosity),
            cooler: TubeFlow::new(g.cooler, c.hot.viscosity),
            freezer: TubeFlow::new(g.freezer, c.cold.viscosity),
        };
        let (mut max_flow, mut sum_flow) = (0.0f64, 0.0);
        for v in self.grid(n) {
            let flow = self.flows(&c, &v).3.abs();
            max_flow = max_flow.max(flow);
            sum_flow += flow;
        }
        c.max_regenerator_flow = max_flow;
        c.mean_regenerator_flow = sum_flow / n as f64;
        self.set_constant_losses(&mut c);
        if p.friction.mode == FrictionMode::Efficiency && p.losses[Loss::MechanicalFriction] {
            // Eq. (25'): (1/η_m − 1) × the cycle average of every other input term. Turning
            // backwards, the indicated power changes sign while the mechanism transmits as much:
            // it counts with the sign of the speed, so friction is the same either way.
            let direction = if op.speed < 0.0 { -1.0 } else { 1.0 };
            let other = self
                .grid(n)
                .map(|v| {
                    let i = self.instant_at(&c, &v);
                    direction * i.indicated_power + i.loss.work()
                })
                .sum::<f64>()
                / n as f64;
            c.constant_loss[Loss::MechanicalFriction] =
                mechanical_friction::efficiency_power(p.friction.mechanical_efficiency, other);
        }
        Ok(c)
    }

    /// The cycle-constant loss rates of spec §8.10.
    fn set_constant_losses(&self, c: &mut CycleConstants) {
        let p = &self.parameters;
        let g = &self.geometry;
        let op = c.operating_point;
        // Every loss below is a dissipation: it depends on how fast the machine turns, not on
        // the direction.
        let frequency = op.speed.abs() / (2.0 * PI);
        let delta_t = op.T_hot - op.T_cold;
        let on = &p.losses;
        let area = g.regenerator_flow_area;
        let d_h = g.regenerator_hydraulic_diameter;
        let mu_r = c.regenerator.viscosity;
        c.regenerator_reynolds_max = c.max_regenerator_flow * d_h / (area * mu_r);
        c.regenerator_reynolds_mean = c.mean_regenerator_flow * d_h / (area * mu_r);
        let loss = &mut c.constant_loss;

        if p.options.regenerator_flow_mode == RegeneratorFlowMode::Max {
            let mean_density = c.gas_mass / c.mean_total_volume;
            loss[Loss::RegeneratorFlow] = switch(
                on[Loss::RegeneratorFlow],
                regenerator_flow::max_mode_power(
                    c.max_regenerator_flow,
                    mean_density,
                    mu_r,
                    area,
                    p.regenerator.length,
                    d_h,
                ),
            );
        }

        c.regenerator_effectiveness = regenerator_thermal::effectiveness(
            c.mean_regenerator_flow,
            area,
            d_h,
            g.regenerator_wetted_area,
            mu_r,
            c.regenerator.conductivity,
            c.regenerator.cp,
        );
        let half = if p.options.regenerator_loss_half {
            0.5
        } else {
            1.0
        };
        c.regenerator_loss_per_mass = switch(
            on[Loss::RegeneratorThermal],
            half * (1.0 - c.regenerator_effectiveness) * c.regenerator.cp * delta_t,
        );

        if p.options.finite_speed_mode == FiniteSpeedMode::Mean {
            loss[Loss::FiniteSpeed] = switch(
                on[Loss::FiniteSpeed],
                finite_speed::mean_power(
                    c.mean_pressure,
                    c.finite_speed_a_over_c,
                    p.piston.stroke,
                    g.piston_swept_volume,
                    frequency,
                ),
            );
        }

        let (hys_work, peclet) = self.hysteresis_work(c);
        c.hysteresis_peclet = peclet;
        let loss = &mut c.constant_loss;
        loss[Loss::Hysteresis] = switch(on[Loss::Hysteresis], hys_work * frequency);

        if p.friction.mode == FrictionMode::Correlation {
            let volume = match p.friction.volume {
                FrictionVolume::Piston => g.piston_swept_volume,
                FrictionVolume::PistonAndDisplacer => {
                    g.piston_swept_volume + g.displacer_swept_volume
                }
            };
            loss[Loss::MechanicalFriction] = switch(
                on[Loss::MechanicalFriction],
                mechanical_friction::correlation_power(
                    p.friction.multiplier,
                    p.piston.stroke,
                    volume,
                    frequency,
                ),
            );
        }

        let d = &p.displacer;
        // The classic shuttle formula has no speed in it; a displacer at rest shuttles nothing
        // (a step at speed 0, documented in the shuttle loss).
        loss[Loss::Shuttle] = switch(
            on[Loss::Shuttle] && op.speed != 0.0,
            shuttle::power(
                d.stroke,
                c.gap.conductivity,
                d.diameter,
                delta_t,
                d.gap,
                d.length,
            ),
        );
        let gap = pump::Gap {
            diameter: d.diameter,
            gap: d.gap,
            length: d.length,
            nusselt: p.pump.gap_nusselt,
            mass_flow_factor: p.pump.mass_flow_factor,
        };
        let p_amplitude = 0.5 * (c.max_pressure - c.min_pressure);
        loss[Loss::Pump] = switch(
            on[Loss::Pump],
            gap.power(
                frequency,
                p_amplitude,
                self.gas.gas_constant(),
                c.gap.temperature,
                c.gap.conductivity,
                c.gap.cp,
                delta_t,
            ),
        );
        let k = &p.conduction;
        loss[Loss::Conduction] = switch(
            on[Loss::Conduction],
            conduction::power(
                k.conductivity,
                k.outer_diameter,
                k.inner_diameter,
                k.length,
                delta_t,
            ),
        );
    }

    /// Hysteresis work per cycle [J] and the Peclet number, eqs. (22)–(23).
    fn hysteresis_work(&self, c: &CycleConstants) -> (f64, f64) {
        let p = &self.parameters;
        let op = c.operating_point;
        let volume = match p.options.hysteresis_volume {
            HysteresisVolume::Compression => c.mean_compression_volume,
            HysteresisVolume::Working => c.mean_total_volume,
        };
        let a_p = self.mechanism.piston_area;
        let hydraulic_diameter = match p.options.hysteresis_hydraulic_diameter {
            HysteresisHydraulicDiameter::Compression => {
                4.0 * volume / (2.0 * a_p + 4.0 * volume / p.piston.diameter)
            }
            HysteresisHydraulicDiameter::PistonFaces => 4.0 * volume / (2.0 * a_p),
        };
        let density = self.gas.density(c.mean_pressure, op.T_hot);
        let diffusivity = c.hot.conductivity / (density * c.hot.cp);
        let peclet = hysteresis::peclet(op.speed.abs(), hydraulic_diameter, diffusivity);
        let f = match p.options.hysteresis_function {
            HysteresisFunction::Lee => hysteresis::lee(peclet),
            HysteresisFunction::Kornhauser => hysteresis::kornhauser(peclet),
        };
        let p_amplitude = 0.5 * (c.max_pressure - c.min_pressure);
        let work = hysteresis::work_per_cycle(c.gamma_hot, c.mean_pressure, volume, p_amplitude, f);
        (work, peclet)
    }

    /// Pressure, dp/dθ and the interface flows (ck, kr, rf, fe, regenerator) at one angle.
    #[inline(always)]
    fn flows(&self, c: &CycleConstants, v: &Volumes) -> (f64, f64, [f64; 4], f64, f64) {
        let op = &c.operating_point;
        let (t_h, t_r, t_c) = (op.T_hot, c.regenerator_temperature, op.T_cold);
        let p = &self.parameters;
        let k = &c.instant;
        let (s, ds) = self.reduced_volume(v, t_h, k.regenerator_reduced_volume, t_c);
        let pressure = k.mass_gas_constant / s;
        let dp = -pressure * ds / s;
        // dm_i/dt = ω (p' V_i + p V_i')/(r T_i); flows follow from the compression side.
        let w = k.speed_over_gas_constant;
        let dm_c = w * (dp * v.compression + pressure * v.d_compression) / t_h;
        let dm_k = per_temperature(w * dp * p.dead_volume.cooler, t_h);
        let dm_r = w * dp * self.geometry.regenerator_gas_volume / t_r;
        let dm_f = per_temperature(w * dp * p.dead_volume.freezer, t_c);
        let ck = -dm_c;
        let kr = ck - dm_k;
        let rf = kr - dm_r;
        let fe = rf - dm_f;
        (pressure, dp, [ck, kr, rf, fe], 0.5 * (kr + rf), s)
    }

    /// Everything at crank angle `theta` [rad] for the cycle constants `c`.
    #[inline]
    pub fn instant(&self, c: &CycleConstants, theta: f64) -> Instant {
        self.instant_at(c, &self.mechanism.at(theta))
    }

    /// Everything at one set of volumes.
    pub fn instant_at(&self, c: &CycleConstants, v: &Volumes) -> Instant {
        self.evaluate(c, v)
    }

    /// The integrands at crank angle `theta` [rad]: [`Model::instant`]`.rates()` without the
    /// quantities only the outputs need (shaft torque, space pressures).
    #[inline]
    pub fn rates(&self, c: &CycleConstants, theta: f64) -> Rates {
        self.evaluate(c, &self.mechanism.at(theta)).rates()
    }

    /// The instantaneous equations, inlined into each caller so that what a caller does not
    /// use is not computed.
    #[inline(always)]
    fn evaluate(&self, c: &CycleConstants, v: &Volumes) -> Instant {
        let p = &self.parameters;
        let g = &self.geometry;
        let k = &c.instant;
        let on = &p.losses;
        let op = &c.operating_point;
        let omega = op.speed;
        let (pressure, _dp, [ck, kr, rf, fe], regen_flow, _s) = self.flows(c, v);

        let mut loss = c.constant_loss;
        // Regenerator: time-resolved pressure drop at the local density.
        let rho_r = pressure / k.rt_regenerator;
        let u_r = regen_flow / (rho_r * g.regenerator_flow_area);
        let dp_regen = switch(
            on[Loss::RegeneratorFlow],
            k.regenerator.pressure_drop(u_r, rho_r),
        );
        if p.options.regenerator_flow_mode == RegeneratorFlowMode::Instant {
            loss[Loss::RegeneratorFlow] = dp_regen * regen_flow / rho_r;
        }
        loss[Loss::RegeneratorThermal] = c.regenerator_loss_per_mass * regen_flow.abs();

        // The densities are evaluated only for the bundles that are there.
        let tube = |flow_model: &TubeFlow, included: bool, flow: f64, rt: f64| {
            if included && flow_model.bundle.flow_area > 0.0 {
                let rho = pressure / rt;
                (
                    flow_model.pressure_drop(flow, rho),
                    flow_model.power(flow, rho),
                )
            } else {
                (0.0, 0.0)
            }
        };
        let (dp_pass, w_pass) = tube(&k.passage, on[Loss::PassageFlow], ck, k.rt_hot);
        let cooler_flow = 0.5 * (ck + kr);
        let (dp_cool, w_cool) = tube(&k.cooler, on[Loss::CoolerFlow], cooler_flow, k.rt_hot);
        let freezer_flow = 0.5 * (rf + fe);
        let (dp_frz, w_frz) = tube(&k.freezer, on[Loss::FreezerFlow], freezer_flow, k.rt_cold);
        loss[Loss::PassageFlow] = w_pass;
        loss[Loss::CoolerFlow] = w_cool;
        loss[Loss::FreezerFlow] = w_frz;

        if p.options.finite_speed_mode == FiniteSpeedMode::Instant {
            let piston_speed = omega * v.d_piston;
            loss[Loss::FiniteSpeed] = switch(
                on[Loss::FiniteSpeed],
                finite_speed::instant_power(
                    pressure,
                    c.finite_speed_a_over_c,
                    piston_speed,
                    self.mechanism.piston_area,
                ),
            );
        }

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
        }
    }
}
