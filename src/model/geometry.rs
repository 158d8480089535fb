//! Geometry derived once from the parameters: swept volumes, the regenerator's volumes, areas
//! and hydraulic diameter, the tube bundles.

use super::kinematics::Mechanism;
use super::losses::tube_flow::TubeBundle;
use super::params::Parameters;
use std::f64::consts::PI;

/// Geometry derived once from the parameters.
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Piston swept volume V_c0 \[m³\].
    pub piston_swept_volume: f64,
    /// Displacer swept volume V_e0 \[m³\].
    pub displacer_swept_volume: f64,
    /// Regenerator void volume V_r = ε A_front L_r \[m³\].
    pub regenerator_volume: f64,
    /// Regenerator free-flow area A0 = ε A_front \[m²\].
    pub regenerator_flow_area: f64,
    /// Regenerator hydraulic diameter d_h = 4ε/a_v \[m\].
    pub regenerator_hydraulic_diameter: f64,
    /// Regenerator wetted area a_v A_front L_r \[m²\].
    pub regenerator_wetted_area: f64,
    /// Displacer gap volume π D_d g_d L_d \[m³\].
    pub gap_volume: f64,
    /// The volume at T_r in the pressure: V_r, plus the gap volume with
    /// `options.include_gap_volume` \[m³\].
    pub regenerator_gas_volume: f64,
    pub cooler: TubeBundle,
    pub freezer: TubeBundle,
    pub passage: TubeBundle,
}

impl Geometry {
    /// The geometry of a machine and its mechanism.
    pub fn new(p: &Parameters, mechanism: &Mechanism) -> Geometry {
        let r = &p.regenerator;
        let frontal_area = PI * (r.outer_diameter.powi(2) - r.inner_diameter.powi(2)) / 4.0;
        let specific_area = if r.specific_area > 0.0 {
            r.specific_area
        } else {
            4.0 * (1.0 - r.porosity) / r.wire_diameter
        };
        let regenerator_volume = r.porosity * frontal_area * r.length;
        let gap_volume = PI * p.displacer.diameter * p.displacer.gap * p.displacer.length;
        let mut regenerator_gas_volume = regenerator_volume;
        if p.options.include_gap_volume {
            regenerator_gas_volume += gap_volume;
        }
        Geometry {
            piston_swept_volume: mechanism.piston_swept_volume(p.piston.stroke),
            displacer_swept_volume: mechanism.displacer_swept_volume(),
            regenerator_volume,
            regenerator_flow_area: r.porosity * frontal_area,
            regenerator_hydraulic_diameter: 4.0 * r.porosity / specific_area,
            regenerator_wetted_area: specific_area * frontal_area * r.length,
            gap_volume,
            regenerator_gas_volume,
            cooler: TubeBundle::new(p.cooler.count, p.cooler.diameter, p.cooler.length),
            freezer: TubeBundle::new(p.freezer.count, p.freezer.diameter, p.freezer.length),
            passage: TubeBundle::new(p.passage.count, p.passage.diameter, p.passage.length),
        }
    }
}
