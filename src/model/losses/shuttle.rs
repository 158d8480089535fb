//! Displacer shuttle heat, eq. (26), the classic first-term formula:
//! Q = π Z_d² k_g D_d ΔT / (8 g_d L_d).
//!
//! The formula has no speed in it: it holds for a displacer that moves, in either direction, and
//! the model sets it to 0 at speed 0, where the displacer stands still. That is the one place
//! where the losses are not continuous through speed 0: a step of the whole shuttle heat (about
//! 29 mW on the calibrated OMEGA). ΔT = T_h − T_c carries its sign: with T_c > T_h the heat flows
//! out of the cold end.

/// Shuttle heat \[W\]: displacer stroke `stroke` \[m\], gas conductivity `gas_conductivity`
/// [W/(m K)], displacer diameter `diameter` \[m\], temperature difference `delta_t` \[K\], radial gap
/// `gap` \[m\] and displacer length `length` \[m\].
pub fn power(
    stroke: f64,
    gas_conductivity: f64,
    diameter: f64,
    delta_t: f64,
    gap: f64,
    length: f64,
) -> f64 {
    std::f64::consts::PI * stroke * stroke * gas_conductivity * diameter * delta_t
        / (8.0 * gap * length)
}
