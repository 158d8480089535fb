//! The array outputs (FMI 3 only; FMI 2 has no arrays): the pV loop of the steady revolution at
//! the operating point in force, [`PV_LOOP_POINTS`] crank angles over one revolution.
//!
//! Refresh rule: the loop is that of the cycle constants the simulation steps with, i.e. the
//! inputs in force over the last step (before the first step: the start inputs). It is derived
//! from the simulation state, so fmi3SetFMUState and deserialization restore it with the rest.

use super::{Instance, Refused};
use crate::model::cycle::PvLoop;

/// Crank angles of the pV-loop arrays: θ_k = k·2π/360, k = 0..360 (independent of `substeps`).
pub const PV_LOOP_POINTS: usize = 360;

impl Instance {
    /// The pV loop of the steady revolution at the operating point in force (for `function`,
    /// allowed where the Real getters are).
    pub fn pv_loop(&mut self, function: &str) -> Result<PvLoop, Refused> {
        self.allowed(super::Operation::GetReal)?;
        self.ensure_outputs(function)?;
        let sim = self.state.simulation.as_ref().or(self.provisional.as_ref());
        let Some(pv) = sim.map(|s| s.model().pv_loop(s.constants(), PV_LOOP_POINTS)) else {
            let why = format!("{function}: no simulation to compute the pV loop from");
            return Err(self.refuse(super::Status::Error, why));
        };
        self.trace(|| format!("{function}: the pV loop at the operating point in force"));
        Ok(pv)
    }
}
