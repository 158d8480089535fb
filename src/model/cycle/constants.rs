//! The cycle constants of an operating point (model reference §11): one pass over the fixed crank-angle
//! grid for the pressure and flow extremes and means, then the gas properties and the
//! cycle-constant losses, each built by a function that returns its values.

use super::*;

/// What one pass over the grid gives at an operating point, per unit gas mass where the
/// quantity scales with it (pressure and flows are proportional to m_t, the flows to ω).
struct GridPass {
    /// Mean of 1/Σ(V_i/T_i) [K/m³].
    mean_inverse_reduced: f64,
    /// Smallest and largest Σ V_i/T_i [m³/K].
    reduced_min: f64,
    reduced_max: f64,
    /// Largest and mean |ṁ_reg| / (m_t ω) [1/rad].
    max_flow_per_mass_speed: f64,
    mean_flow_per_mass_speed: f64,
}

/// The thermodynamic state of the cycle: what the losses and the instants are built from.
struct CycleBase {
    op: Inputs,
    regenerator_temperature: f64,
    gas_mass: f64,
    mean_pressure: f64,
    max_pressure: f64,
    min_pressure: f64,
    max_regenerator_flow: f64,
    mean_regenerator_flow: f64,
    hot: SpaceProperties,
    regenerator: SpaceProperties,
    cold: SpaceProperties,
    gap: SpaceProperties,
    gamma_hot: f64,
}

/// The regenerator's cycle quantities.
struct RegeneratorTerms {
    reynolds_max: f64,
    reynolds_mean: f64,
    effectiveness: f64,
    loss_per_mass: f64,
}

impl Model {
    /// The cycle constants at an operating point on the grid of `parameters.substeps` points.
    pub fn cycle_constants(&self, op: Inputs) -> Result<CycleConstants, ParameterError> {
        Ok(self.cycle_constants_and_sums(op)?.0)
    }

    /// [`Model::cycle_constants`], and the grid sums of the integrands at them
    /// ([`Model::grid_rate_sums`]) when the constants needed that pass: efficiency-mode friction
    /// (eq. 25') is the cycle mean of the other input terms, so its constants come with one
    /// revolution's integrals that a caller can keep instead of a second pass.
    pub fn cycle_constants_and_sums(
        &self,
        op: Inputs,
    ) -> Result<(CycleConstants, Option<Rates>), ParameterError> {
        op.validate()?;
        let base = self.cycle_base(op);
        let regenerator = self.regenerator_terms(&base);
        let (hysteresis_work, hysteresis_peclet) = self.hysteresis_work(&base);
        let constant_loss = self.constant_losses(&base, hysteresis_work);
        let mut c = CycleConstants {
            operating_point: op,
            substeps: self.substeps(),
            regenerator_temperature: base.regenerator_temperature,
            gas_mass: base.gas_mass,
            mean_pressure: base.mean_pressure,
            max_pressure: base.max_pressure,
            min_pressure: base.min_pressure,
            mean_total_volume: self.volume_means.total,
            mean_compression_volume: self.volume_means.compression,
            max_regenerator_flow: base.max_regenerator_flow,
            mean_regenerator_flow: base.mean_regenerator_flow,
            regenerator_reynolds_max: regenerator.reynolds_max,
            regenerator_reynolds_mean: regenerator.reynolds_mean,
            regenerator_effectiveness: regenerator.effectiveness,
            hysteresis_peclet,
            hot: base.hot,
            regenerator: base.regenerator,
            cold: base.cold,
            gap: base.gap,
            gamma_hot: base.gamma_hot,
            finite_speed_a_over_c: finite_speed::a_over_c(
                base.gamma_hot,
                self.gas.gas_constant(),
                op.T_hot,
            ),
            regenerator_loss_per_mass: regenerator.loss_per_mass,
            constant_loss,
            instant: self.instant_constants(&base),
        };
        let p = &self.parameters;
        if p.friction.mode == FrictionMode::Efficiency && p.losses[Loss::MechanicalFriction] {
            // Eq. (25') needs the cycle average of every other input term: the grid sums at the
            // constants built so far, friction 0. The time-resolved sums do not depend on the
            // constant rates, so the same pass gives the sums at the final constants.
            let resolved = self.resolved_rate_sums(&c);
            let n = self.grid.len() as f64;
            let with_constants = |c: &CycleConstants| {
                let mut sums = resolved;
                sums.loss.add_scaled(&c.constant_loss, n);
                sums
            };
            let friction = self.efficiency_friction(&c, &with_constants(&c));
            c.constant_loss[Loss::MechanicalFriction] = friction;
            // Bit for bit Model::grid_rate_sums at the final constants.
            return Ok((c, Some(with_constants(&c))));
        }
        Ok((c, None))
    }

    /// The one pass over the grid at an operating point. Pressure and flows are evaluated for a
    /// unit m_t r and ω/r (they scale with m_t and ω), so the pass needs no gas mass.
    fn grid_pass(&self, op: &Inputs, t_r: f64) -> GridPass {
        let p = &self.parameters;
        let g = &self.geometry;
        let (inv_h, inv_c) = (1.0 / op.T_hot, 1.0 / op.T_cold);
        let regen_reduced = g.regenerator_gas_volume / t_r;
        // ṁ_kr + ṁ_rf = −2 dm_c − 2 dm_k − dm_r per unit m_t ω, with dp = −p ds/s.
        let cooler = p.dead_volume.cooler * inv_h;
        let (mut sum_inverse, mut s_min, mut s_max) = (0.0, f64::INFINITY, 0.0f64);
        let (mut max_flow, mut sum_flow) = (0.0f64, 0.0);
        for v in &self.grid {
            let s = (v.compression + p.dead_volume.cooler) * inv_h
                + regen_reduced
                + (v.expansion + p.dead_volume.freezer) * inv_c;
            let ds = v.d_compression * inv_h + v.d_expansion * inv_c;
            let pressure = 1.0 / s;
            let dp = -pressure * ds * pressure;
            let dm_c = (dp * v.compression + pressure * v.d_compression) * inv_h;
            let flow = (-dm_c - dp * cooler - 0.5 * dp * regen_reduced).abs();
            sum_inverse += pressure;
            s_min = s_min.min(s);
            s_max = s_max.max(s);
            max_flow = max_flow.max(flow);
            sum_flow += flow;
        }
        let n = self.grid.len() as f64;
        GridPass {
            mean_inverse_reduced: sum_inverse / n,
            reduced_min: s_min,
            reduced_max: s_max,
            max_flow_per_mass_speed: max_flow,
            mean_flow_per_mass_speed: sum_flow / n,
        }
    }

    /// The gas mass of the charge mode [kg].
    fn gas_mass(&self, pass: &GridPass) -> f64 {
        let p = &self.parameters;
        let r = self.gas.gas_constant();
        match p.charge_mode {
            ChargeMode::FixedMass => {
                let mean_inverse_fill = p.charge.fill_temperature * self.volume_means.inverse_total;
                p.charge.fill_pressure / (r * mean_inverse_fill)
            }
            ChargeMode::MeanPressure => match p.options.mean_pressure_definition {
                MeanPressureDefinition::Arithmetic => {
                    p.mean_pressure / (r * pass.mean_inverse_reduced)
                }
                MeanPressureDefinition::Geometric => {
                    p.mean_pressure * (pass.reduced_min * pass.reduced_max).sqrt() / r
                }
            },
        }
    }

    /// Gas properties at temperature `t` \[K\] and the mean pressure `mean_pressure` \[Pa\].
    fn space_properties(&self, mean_pressure: f64, t: f64) -> SpaceProperties {
        let rho = self.gas.density(mean_pressure, t);
        SpaceProperties {
            temperature: t,
            viscosity: self.gas.viscosity(t, rho),
            conductivity: self.gas.conductivity(t, rho),
            cp: self.gas.cp(t),
        }
    }

    fn cycle_base(&self, op: Inputs) -> CycleBase {
        let (t_h, t_c) = (op.T_hot, op.T_cold);
        let t_r = log_mean_temperature(t_h, t_c);
        let r = self.gas.gas_constant();
        let pass = self.grid_pass(&op, t_r);
        let gas_mass = self.gas_mass(&pass);
        let mean_pressure = gas_mass * r * pass.mean_inverse_reduced;
        let flow_scale = gas_mass * op.speed.abs();
        let properties = |t| self.space_properties(mean_pressure, t);
        CycleBase {
            op,
            regenerator_temperature: t_r,
            gas_mass,
            mean_pressure,
            max_pressure: gas_mass * r / pass.reduced_min,
            min_pressure: gas_mass * r / pass.reduced_max,
            max_regenerator_flow: flow_scale * pass.max_flow_per_mass_speed,
            mean_regenerator_flow: flow_scale * pass.mean_flow_per_mass_speed,
            hot: properties(t_h),
            regenerator: properties(t_r),
            cold: properties(t_c),
            gap: properties(0.5 * (t_h + t_c)),
            gamma_hot: self.gas.gamma(t_h),
        }
    }

    fn instant_constants(&self, b: &CycleBase) -> InstantConstants {
        let p = &self.parameters;
        let g = &self.geometry;
        let r = self.gas.gas_constant();
        let op = &b.op;
        InstantConstants {
            mass_gas_constant: b.gas_mass * r,
            inverse_mass_gas_constant: 1.0 / (b.gas_mass * r),
            speed_over_rt_hot: op.speed / r / op.T_hot,
            flow_offsets: FlowOffsets::new(
                op.speed / r,
                p.dead_volume.cooler / op.T_hot,
                g.regenerator_gas_volume / b.regenerator_temperature,
                p.dead_volume.freezer / op.T_cold,
            ),
            regenerator_reduced_volume: g.regenerator_gas_volume / b.regenerator_temperature,
            inverse_t_hot: 1.0 / op.T_hot,
            inverse_t_cold: 1.0 / op.T_cold,
            rt_hot: r * op.T_hot,
            rt_regenerator: r * b.regenerator_temperature,
            rt_cold: r * op.T_cold,
            regenerator: regenerator_flow::Matrix::new(
                b.regenerator.viscosity,
                p.regenerator.length,
                g.regenerator_hydraulic_diameter,
                g.regenerator_flow_area,
            ),
            passage: TubeFlow::new(g.passage, b.hot.viscosity),
            cooler: TubeFlow::new(g.cooler, b.hot.viscosity),
            freezer: TubeFlow::new(g.freezer, b.cold.viscosity),
        }
    }

    /// Reynolds numbers, thermal effectiveness and the imperfection loss per unit flow.
    fn regenerator_terms(&self, b: &CycleBase) -> RegeneratorTerms {
        let p = &self.parameters;
        let g = &self.geometry;
        let area = g.regenerator_flow_area;
        let d_h = g.regenerator_hydraulic_diameter;
        let mu_r = b.regenerator.viscosity;
        let effectiveness = regenerator_thermal::effectiveness(
            b.mean_regenerator_flow,
            area,
            d_h,
            g.regenerator_wetted_area,
            mu_r,
            b.regenerator.conductivity,
            b.regenerator.cp,
        );
        let half = if p.options.regenerator_loss_half {
            0.5
        } else {
            1.0
        };
        let delta_t = b.op.T_hot - b.op.T_cold;
        RegeneratorTerms {
            reynolds_max: b.max_regenerator_flow * d_h / (area * mu_r),
            reynolds_mean: b.mean_regenerator_flow * d_h / (area * mu_r),
            effectiveness,
            loss_per_mass: switch(
                p.losses[Loss::RegeneratorThermal],
                half * (1.0 - effectiveness) * b.regenerator.cp * delta_t,
            ),
        }
    }

    /// The cycle-constant loss rates of model reference §8.10 (zero for the time-resolved ones).
    fn constant_losses(&self, b: &CycleBase, hysteresis_work: f64) -> LossSet {
        let p = &self.parameters;
        let g = &self.geometry;
        let op = b.op;
        // Every loss below is a dissipation: it depends on how fast the machine turns, not on
        // the direction.
        let frequency = op.speed.abs() / (2.0 * PI);
        let delta_t = op.T_hot - op.T_cold;
        let on = &p.losses;
        let mut loss = LossSet::default();
        if p.options.regenerator_flow_mode == RegeneratorFlowMode::Max {
            let mean_density = b.gas_mass / self.volume_means.total;
            loss[Loss::RegeneratorFlow] = switch(
                on[Loss::RegeneratorFlow],
                regenerator_flow::max_mode_power(
                    b.max_regenerator_flow,
                    mean_density,
                    b.regenerator.viscosity,
                    g.regenerator_flow_area,
                    p.regenerator.length,
                    g.regenerator_hydraulic_diameter,
                ),
            );
        }
        if p.options.finite_speed_mode == FiniteSpeedMode::Mean {
            loss[Loss::FiniteSpeed] = switch(
                on[Loss::FiniteSpeed],
                finite_speed::mean_power(
                    b.mean_pressure,
                    finite_speed::a_over_c(b.gamma_hot, self.gas.gas_constant(), op.T_hot),
                    p.piston.stroke,
                    g.piston_swept_volume,
                    frequency,
                ),
            );
        }
        loss[Loss::Hysteresis] = switch(on[Loss::Hysteresis], hysteresis_work * frequency);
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
                b.gap.conductivity,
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
        loss[Loss::Pump] = switch(
            on[Loss::Pump],
            gap.power(
                frequency,
                0.5 * (b.max_pressure - b.min_pressure),
                self.gas.gas_constant(),
                b.gap.temperature,
                b.gap.conductivity,
                b.gap.cp,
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
        loss
    }

    /// Hysteresis work per cycle [J] and the Peclet number, eqs. (22)–(23).
    fn hysteresis_work(&self, b: &CycleBase) -> (f64, f64) {
        let p = &self.parameters;
        let op = b.op;
        let volume = match p.options.hysteresis_volume {
            HysteresisVolume::Compression => self.volume_means.compression,
            HysteresisVolume::Working => self.volume_means.total,
        };
        let a_p = self.mechanism.piston_area;
        let hydraulic_diameter = match p.options.hysteresis_hydraulic_diameter {
            HysteresisHydraulicDiameter::Compression => {
                4.0 * volume / (2.0 * a_p + 4.0 * volume / p.piston.diameter)
            }
            HysteresisHydraulicDiameter::PistonFaces => 4.0 * volume / (2.0 * a_p),
        };
        let density = self.gas.density(b.mean_pressure, op.T_hot);
        let diffusivity = b.hot.conductivity / (density * b.hot.cp);
        let peclet = hysteresis::peclet(op.speed.abs(), hydraulic_diameter, diffusivity);
        let f = match p.options.hysteresis_function {
            HysteresisFunction::Lee => hysteresis::lee(peclet),
            HysteresisFunction::Kornhauser => hysteresis::kornhauser(peclet),
        };
        let p_amplitude = 0.5 * (b.max_pressure - b.min_pressure);
        let work = hysteresis::work_per_cycle(b.gamma_hot, b.mean_pressure, volume, p_amplitude, f);
        (work, peclet)
    }

    /// Eq. (25'): (1/η_m − 1) × the cycle average of every other input term \[W\]. Turning
    /// backwards, the indicated power changes sign while the mechanism transmits as much: it
    /// counts with the sign of the speed, so friction is the same either way.
    fn efficiency_friction(&self, c: &CycleConstants, sums: &Rates) -> f64 {
        let direction = if c.operating_point.speed < 0.0 {
            -1.0
        } else {
            1.0
        };
        // `sums`: the grid sums of the integrands at `c`, whose friction is still 0.
        let other = (direction * sums.indicated_power + sums.loss.work()) / self.grid.len() as f64;
        mechanical_friction::efficiency_power(self.parameters.friction.mechanical_efficiency, other)
    }
}
