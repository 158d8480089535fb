//! Solid conduction, eq. (28): Q = k A ΔT / L through a cylinder wall.

/// Conducted heat \[W\] through a wall of conductivity `conductivity` [W/(m K)] between diameters
/// `inner_diameter` and `outer_diameter` \[m\] over length `length` \[m\] for `delta_t` \[K\].
pub fn power(
    conductivity: f64,
    outer_diameter: f64,
    inner_diameter: f64,
    length: f64,
    delta_t: f64,
) -> f64 {
    let area = std::f64::consts::PI
        * (outer_diameter * outer_diameter - inner_diameter * inner_diameter)
        / 4.0;
    conductivity * area * delta_t / length
}
