//! The pV loop of a steady revolution: the pressure and the two working-space volumes at evenly
//! spaced crank angles, from which an indicator (pV) diagram is drawn with no post-processing.
//!
//! The isothermal pressure depends on the crank angle and the cycle constants only (eq. of the
//! uniform pressure, p = m_t r / Σ V_i/T_i), so the steady revolution at given inputs is one
//! evaluation per angle. The loop's area ∮p dV_c + ∮p dV_e is the work the gas does in a
//! revolution \[J\]: minus the indicated work (the model's indicated power is −p dV/dt, the power
//! a cooler takes in).

use super::{grid_angle, CycleConstants, Model};

/// Crank angles of a revolution's pV loop: θ_k = k·2π/360, k = 0..360 (independent of the
/// march's `substeps`).
pub const PV_LOOP_POINTS: usize = 360;

/// One revolution's pV loop on `n` crank angles θ_k = k (2π/n), k = 0..n.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PvLoop {
    /// Crank angles θ_k \[rad\].
    pub crank_angle: Vec<f64>,
    /// Uniform pressure p(θ_k) \[Pa\].
    pub pressure: Vec<f64>,
    /// Compression-space volume V_c(θ_k) \[m³\].
    pub compression_volume: Vec<f64>,
    /// Expansion-space volume V_e(θ_k) \[m³\].
    pub expansion_volume: Vec<f64>,
}

impl Model {
    /// The pV loop of the steady revolution at the cycle constants `c` on `n` crank angles
    /// θ_k = k (2π/n), k = 0..n (independent of the march's `substeps`).
    pub fn pv_loop(&self, c: &CycleConstants, n: usize) -> PvLoop {
        self.pv_loop_with(n, |_| c)
    }

    /// The pV loop on `n` crank angles θ_k = k (2π/n) with the cycle constants `constants_at(k)`
    /// at θ_k: a revolution during which the operating point changed.
    pub fn pv_loop_with<'c>(
        &self,
        n: usize,
        constants_at: impl Fn(usize) -> &'c CycleConstants,
    ) -> PvLoop {
        let mut pv = PvLoop {
            crank_angle: Vec::with_capacity(n),
            pressure: Vec::with_capacity(n),
            compression_volume: Vec::with_capacity(n),
            expansion_volume: Vec::with_capacity(n),
        };
        for k in 0..n {
            let theta = grid_angle(k as i64, n);
            let at = self.instant(constants_at(k), theta);
            pv.crank_angle.push(theta);
            pv.pressure.push(at.pressure);
            pv.compression_volume.push(at.volumes.compression);
            pv.expansion_volume.push(at.volumes.expansion);
        }
        pv
    }
}

impl PvLoop {
    /// The loop's area ∮p dV_c + ∮p dV_e by trapezoids, closing the loop \[J\].
    pub fn indicated_work(&self) -> f64 {
        let n = self.pressure.len();
        (0..n)
            .map(|k| {
                let j = (k + 1) % n;
                let p = 0.5 * (self.pressure[k] + self.pressure[j]);
                let dv = self.compression_volume[j] - self.compression_volume[k]
                    + self.expansion_volume[j]
                    - self.expansion_volume[k];
                p * dv
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use crate::model::cycle::Model;
    use crate::model::params::Inputs;
    use std::f64::consts::PI;

    /// The trapezoid loop area on 360 angles against minus the model's indicated power over a
    /// revolution (a sum over the `substeps` grid, spectrally exact for a periodic integrand):
    /// the trapezoid's error is O((2π/n)²)/12 ≈ 2.5e-5 times the ratio of the swing terms to the
    /// net work (a few), so 1e-3 relative holds it with margin (measured 5e-5).
    #[test]
    fn loop_area_is_the_indicated_work() {
        let model = Model::new(crate::presets::omega()).unwrap();
        let inputs = Inputs {
            crank_angle: 0.0,
            speed: 2.0 * PI * 50.0,
            T_cold: 80.0,
            T_hot: 300.0,
            ..crate::variables::start_inputs()
        };
        let c = model.cycle_constants(inputs).unwrap();
        let pv = model.pv_loop(&c, 360);
        let sums = model.grid_rate_sums(&c);
        let n = model.substeps() as f64;
        // ∫P dt over a revolution = Σ P_k (2π/n)/ω.
        let speed = c.operating_point.speed;
        let work = sums.indicated_power * (2.0 * PI / n) / speed;
        let area = pv.indicated_work();
        assert!(
            ((area + work) / work).abs() < 1e-3,
            "area {area} J, indicated work {work} J"
        );
        assert!(pv.pressure.iter().all(|p| p.is_finite() && *p > 0.0));
    }
}
