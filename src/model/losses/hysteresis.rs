//! Gas-spring hysteresis, eqs. (22)–(23) (Kornhauser & Smith; Lee): per cycle
//! W = π (γ−1)/γ · p_ave V_ave (p_a/p_ave)² F(Pe_ω), Pe_ω = ω D_h²/(4α).

/// Lee's conduction-limited slab function, y = √(Pe/8):
/// F = (sinh 2y − sin 2y) / (2y (cosh 2y + cos 2y)) → √(2/Pe) for Pe ≫ 1.
pub fn lee(peclet: f64) -> f64 {
    let y = (peclet / 8.0).sqrt();
    if y < 1e-3 {
        // Series: F ≈ (2/3) y² for small y (avoids cancellation).
        return 2.0 / 3.0 * y * y;
    }
    let two_y = 2.0 * y;
    if two_y > 700.0 {
        return 1.0 / two_y;
    }
    (two_y.sinh() - two_y.sin()) / (two_y * (two_y.cosh() + two_y.cos()))
}

/// Kornhauser & Smith's fit: F = Nu/Pe with Nu = 0.56 Pe^0.69 (fitted for Pe > 100).
pub fn kornhauser(peclet: f64) -> f64 {
    if peclet <= 0.0 {
        return 0.0;
    }
    0.56 * peclet.powf(0.69 - 1.0)
}

/// Oscillation Peclet number ω D_h²/(4α) \[1\] at angular speed `omega` [rad/s], hydraulic
/// diameter `hydraulic_diameter` \[m\] and thermal diffusivity `diffusivity` [m²/s].
pub fn peclet(omega: f64, hydraulic_diameter: f64, diffusivity: f64) -> f64 {
    omega * hydraulic_diameter * hydraulic_diameter / (4.0 * diffusivity)
}

/// Work lost per cycle \[J\]: `gamma` \[1\], mean pressure `p_ave` \[Pa\], mean volume `v_ave` \[m³\],
/// pressure amplitude `p_amplitude` \[Pa\] and the value `f` of the hysteresis function \[1\].
pub fn work_per_cycle(gamma: f64, p_ave: f64, v_ave: f64, p_amplitude: f64, f: f64) -> f64 {
    let ratio = p_amplitude / p_ave;
    std::f64::consts::PI * (gamma - 1.0) / gamma * p_ave * v_ave * ratio * ratio * f
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Model reference §8.5: F(10.9) ≈ 0.416, the maximum ≈ 0.417 near Pe = 10, and the √(2/Pe) limit.
    #[test]
    fn lee_function_values() {
        assert!((lee(10.9) - 0.416).abs() < 0.002);
        let max = (1..400).map(|k| lee(k as f64 * 0.1)).fold(0.0, f64::max);
        assert!((max - 0.417).abs() < 0.002);
        assert!((lee(1e6) / (2.0f64 / 1e6).sqrt() - 1.0).abs() < 1e-3);
        assert!((lee(1e-8) - lee(1.0001e-8) * 1e-8 / 1.0001e-8).abs() < 1e-12);
    }
}
