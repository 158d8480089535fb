//! The array outputs (FMI 3 only; FMI 2 has no arrays): the pV loop of the last completed
//! revolution, [`PV_LOOP_POINTS`](crate::model::cycle::pv_loop::PV_LOOP_POINTS) crank angles over
//! one revolution.
//!
//! Refresh rule ([`Simulation::pv_loop`]): the revolution the cycle averages come from. It
//! changes when a revolution completes; before the first, it is the steady revolution at the
//! start inputs. It is part of the simulation state, so fmi3SetFMUState and deserialization
//! restore it with the rest.
//!
//! [`Simulation::pv_loop`]: crate::model::simulation::Simulation::pv_loop

use super::{Instance, Refused};
use crate::model::cycle::pv_loop::PvLoop;

impl Instance {
    /// The pV loop of the last completed revolution (for `function`, allowed where the Real
    /// getters are).
    pub fn pv_loop(&mut self, function: &str) -> Result<PvLoop, Refused> {
        self.allowed(super::Operation::GetReal)?;
        self.ensure_outputs(function)?;
        let sim = match self.state.simulation.as_mut() {
            Some(s) => Some(s),
            None => self.provisional.as_mut(),
        };
        let pv = match sim {
            Some(s) => s
                .pv_loop()
                .cloned()
                .map_err(|e| format!("the pV loop cannot be evaluated: {e}")),
            None => Err("no simulation to compute the pV loop from".to_string()),
        }
        .map_err(|why| self.refuse(super::Status::Error, format!("{function}: {why}")))?;
        self.trace(|| format!("{function}: the pV loop of the last completed revolution"));
        Ok(pv)
    }
}
