//! Clearance (appendix-gap) pump loss, eq. (27): the gap breathes gas in and out with the
//! pressure wave and exchanges heat with its walls like a counter-flow heat exchanger.

/// Inputs of the pump loss, all SI.
#[derive(Clone, Copy, Debug)]
pub struct Gap {
    /// Displacer diameter D_d \[m\].
    pub diameter: f64,
    /// Radial gap g_d \[m\].
    pub gap: f64,
    /// Gap length L_d \[m\].
    pub length: f64,
    /// Nusselt number of the gap flow \[1\].
    pub nusselt: f64,
    /// ṁ_gap = factor × n V_gap p_a/(r T_m) \[1\].
    pub mass_flow_factor: f64,
}

impl Gap {
    /// Gap volume π D_d g_d L_d \[m³\].
    pub fn volume(&self) -> f64 {
        std::f64::consts::PI * self.diameter * self.gap * self.length
    }

    /// Pump heat \[W\] at frequency `frequency` \[Hz\], pressure amplitude `p_amplitude` \[Pa\], gas
    /// constant `r` [J/(kg K)], mean gap temperature `t_mean` \[K\], gas conductivity `k` [W/(m K)]
    /// and specific heat `cp` [J/(kg K)] there, and end temperature difference `delta_t` \[K\].
    #[allow(clippy::too_many_arguments)]
    pub fn power(
        &self,
        frequency: f64,
        p_amplitude: f64,
        r: f64,
        t_mean: f64,
        k: f64,
        cp: f64,
        delta_t: f64,
    ) -> f64 {
        let mass_flow =
            self.mass_flow_factor * frequency * self.volume() * p_amplitude / (r * t_mean);
        if mass_flow <= 0.0 {
            return 0.0;
        }
        let h = self.nusselt * k / (2.0 * self.gap);
        let area = 2.0 * std::f64::consts::PI * self.diameter * self.length;
        let ntu = h * area / (mass_flow * cp);
        // (1 − η) with η = NTU/(1 + NTU).
        mass_flow * cp * delta_t / (1.0 + ntu)
    }
}
