//! Regenerator imperfection, eqs. (14)–(16): ε = NTU/(1 + NTU), NTU = h A_w/(ṁ c_p), with
//! Tanaka's wire-mesh heat transfer Nu = 0.33 Re^0.67, h = Nu k/d_h.

/// Tanaka's coefficient C1 [1].
const C1: f64 = 0.33;
/// Tanaka's exponent C2 [1].
const C2: f64 = 0.67;

/// Thermal effectiveness ε \[1\] of the regenerator at the mean absolute mass flow
/// `mean_mass_flow` [kg/s] through free-flow area `flow_area` \[m²\] with hydraulic diameter
/// `hydraulic_diameter` \[m\], wetted area `wetted_area` \[m²\] and the gas's viscosity [Pa s],
/// conductivity [W/(m K)] and specific heat [J/(kg K)].
pub fn effectiveness(
    mean_mass_flow: f64,
    flow_area: f64,
    hydraulic_diameter: f64,
    wetted_area: f64,
    viscosity: f64,
    conductivity: f64,
    cp: f64,
) -> f64 {
    if mean_mass_flow <= 0.0 {
        return 1.0;
    }
    let reynolds = mean_mass_flow * hydraulic_diameter / (flow_area * viscosity);
    let h = C1 * reynolds.powf(C2) * conductivity / hydraulic_diameter;
    let ntu = h * wetted_area / (mean_mass_flow * cp);
    ntu / (1.0 + ntu)
}
