//! Pressure and interface mass flows at a crank angle (model reference §4–§6), and the loss rates
//! at that point that follow them, for one point or two grid points side by side ([`Pair`]).
//!
//! With s = Σ V_i/T_i, p = m_t r/s and dp/dθ = −p s'/s. The compression space's outflow is
//! ṁ_ck = −ω (p' V_c + p V_c')/(r T_h), and each dead space i that the gas passes on its way to
//! the expansion space stores ω p' V_i/(r T_i) of it, so that the flow at any place is
//! ṁ_ck − p' × ω Σ V_i/(r T_i) over the spaces before that place: one product and one difference
//! a place, with the sums ([`FlowOffsets`]) evaluated once per operating point.

use super::*;

/// Pressure and mass flows at one crank angle (or two grid points: [`Pair`]).
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Flows<T = f64> {
    /// Uniform pressure p [Pa].
    pub pressure: T,
    /// 1/p [1/Pa]: the spaces' inverse densities r T/p follow from it by a product.
    pub inverse_pressure: T,
    /// dp/dθ [Pa/rad].
    pub pressure_derivative: T,
    /// Compression space → cooler ṁ_ck, positive towards the cold end [kg/s].
    pub ck: T,
    /// The regenerator's, the cooler's and the freezer's representative flows [kg/s].
    pub regenerator: T,
    pub cooler: T,
    pub freezer: T,
}

impl<T: Real> Flows<T> {
    /// The mass flows through the passage (ṁ_ck), the cooler and the freezer [kg/s], in the
    /// order of [`TUBE_LOSSES`].
    #[inline(always)]
    pub fn tubes(&self) -> [T; 3] {
        [self.ck, self.cooler, self.freezer]
    }

    /// The flow at the place of offset `offset` ([`FlowOffsets`]) [kg/s].
    #[inline(always)]
    pub fn at(&self, offset: f64) -> T {
        self.ck - self.pressure_derivative * offset
    }
}

/// The time-resolved loss rates of one point other than the tube bundles' \[W\]: each of the
/// modes that make it time-resolved (`None` otherwise: the constant rate holds), and the
/// regenerator's pressure drop \[Pa\].
#[derive(Clone, Copy, Debug)]
pub(super) struct PointLosses<T = f64> {
    pub regenerator_flow: Option<T>,
    pub regenerator_thermal: T,
    pub finite_speed: Option<T>,
    pub regenerator_drop: T,
}

impl Model {
    /// Σ V_i/T_i and its θ-derivative at one crank angle [m³/K, m³/(K rad)], with the
    /// regenerator's constant term `regen_reduced` = V_r/T_r and the inverse temperatures.
    #[inline(always)]
    fn reduced_volume<T: Real>(
        &self,
        v: &Volumes<T>,
        inverse_t_hot: f64,
        regen_reduced: f64,
        inverse_t_cold: f64,
    ) -> (T, T) {
        let p = &self.parameters;
        let s = (v.compression + p.dead_volume.cooler) * inverse_t_hot
            + regen_reduced
            + (v.expansion + p.dead_volume.freezer) * inverse_t_cold;
        let ds = v.d_compression * inverse_t_hot + v.d_expansion * inverse_t_cold;
        (s, ds)
    }

    /// Pressure and the mass flows at one set of volumes (a product of two factors is the same
    /// either way round: the pressure is bit for bit m_t r/s).
    #[inline(always)]
    pub(super) fn flows<T: Real>(&self, c: &CycleConstants, v: &Volumes<T>) -> Flows<T> {
        self.flows_at_pressure(c, v, self.pressure(c, v))
    }

    /// The pressure p, 1/p and dp/dθ at one set of volumes (the first part of
    /// [`Model::flows`]).
    #[inline(always)]
    pub(super) fn pressure<T: Real>(&self, c: &CycleConstants, v: &Volumes<T>) -> [T; 3] {
        let k = &c.instant;
        let (inv_h, inv_c) = (k.inverse_t_hot, k.inverse_t_cold);
        let (s, ds) = self.reduced_volume(v, inv_h, k.regenerator_reduced_volume, inv_c);
        // p = m_t r/s; dp/dθ = −p s'/s = −p s' p/(m_t r) and 1/p = s/(m_t r), without
        // another division.
        let pressure = T::splat(k.mass_gas_constant) / s;
        let dp = -(pressure * ds) * (pressure * k.inverse_mass_gas_constant);
        [pressure, s * k.inverse_mass_gas_constant, dp]
    }

    /// The mass flows at one set of volumes and its [`Model::pressure`] (the second part of
    /// [`Model::flows`]).
    #[inline(always)]
    pub(super) fn flows_at_pressure<T: Real>(
        &self,
        c: &CycleConstants,
        v: &Volumes<T>,
        [pressure, inverse_pressure, dp]: [T; 3],
    ) -> Flows<T> {
        let k = &c.instant;
        let ck = -(dp * v.compression + pressure * v.d_compression) * k.speed_over_rt_hot;
        let o = &k.flow_offsets;
        // Flows::at, which the instants use for the interfaces.
        let at = |offset: f64| ck - dp * offset;
        Flows {
            pressure,
            inverse_pressure,
            pressure_derivative: dp,
            ck,
            regenerator: at(o.regenerator),
            cooler: at(o.cooler),
            freezer: at(o.freezer),
        }
    }

    /// The tube bundles of [`TUBE_LOSSES`] that are there and whose loss is included, each with
    /// r T of its space (hot, hot, cold) [J/kg].
    #[inline(always)]
    pub(super) fn tubes<'a>(&self, c: &'a CycleConstants) -> [Option<(&'a TubeFlow, f64)>; 3] {
        let k = &c.instant;
        let on = &self.parameters.losses;
        let tube = |bundle: &'a TubeFlow, loss: Loss, rt: f64| {
            (on[loss] && bundle.bundle.flow_area > 0.0).then_some((bundle, rt))
        };
        [
            tube(&k.passage, Loss::PassageFlow, k.rt_hot),
            tube(&k.cooler, Loss::CoolerFlow, k.rt_hot),
            tube(&k.freezer, Loss::FreezerFlow, k.rt_cold),
        ]
    }

    /// The loss rates at one point other than the tube bundles': the regenerator's flow loss
    /// (instant mode) and imperfection, the finite-speed loss (instant mode), and the
    /// regenerator's pressure drop \[Pa\].
    #[inline(always)]
    pub(super) fn point_losses<T: Real>(
        &self,
        c: &CycleConstants,
        v: &Volumes<T>,
        f: &Flows<T>,
    ) -> PointLosses<T> {
        let p = &self.parameters;
        let k = &c.instant;
        let on = &p.losses;
        // Regenerator: time-resolved pressure drop at the local density, 1/ρ_r = r T_r/p.
        let inverse_rho_r = f.inverse_pressure * k.rt_regenerator;
        let regenerator_drop = switch(
            on[Loss::RegeneratorFlow],
            k.regenerator.pressure_drop(f.regenerator, inverse_rho_r),
        );
        let instant = p.options.regenerator_flow_mode == RegeneratorFlowMode::Instant;
        let finite_speed = p.options.finite_speed_mode == FiniteSpeedMode::Instant;
        PointLosses {
            regenerator_flow: instant.then(|| regenerator_drop * f.regenerator * inverse_rho_r),
            regenerator_thermal: f.regenerator.abs() * c.regenerator_loss_per_mass,
            finite_speed: finite_speed.then(|| {
                let piston_speed = v.d_piston * c.operating_point.speed;
                switch(
                    on[Loss::FiniteSpeed],
                    finite_speed::instant_power(
                        f.pressure,
                        c.finite_speed_a_over_c,
                        piston_speed,
                        self.mechanism.piston_area,
                    ),
                )
            }),
            regenerator_drop,
        }
    }
}
