//! The array outputs (the description's arrays; FMI 3 has them, FMI 2 none): the pV loop of the
//! last completed revolution, [`PV_LOOP_POINTS`] crank angles over one revolution, read with the
//! scalars by one Float64 getter that counts values (FMI 3.0 §2.2.6.2: row-major, nValues counts
//! elements).
//!
//! Refresh rule ([`Simulation::pv_loop`]): the revolution the cycle averages come from. It
//! changes when a revolution completes; before the first, it is the steady revolution at the
//! start inputs. It is part of the simulation state, so fmi3SetFMUState and deserialization
//! restore it with the rest.
//!
//! [`Simulation::pv_loop`]: crate::model::simulation::Simulation::pv_loop

use super::{Instance, Refused, Status};
use crate::model::cycle::pv_loop::{PvLoop, PV_LOOP_POINTS};
use crate::variables;

include!(concat!(env!("OUT_DIR"), "/arrays.rs"));

/// The number of values `vr` names: one per scalar, an array's length per array.
pub fn elements(vr: &[u32]) -> usize {
    vr.iter()
        .map(|&r| variables::array(r).map_or(1, |a| a.length))
        .sum()
}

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

impl Instance {
    /// Refuses a call whose nValues is not the number of elements its value references name
    /// (`wanted`; nValueReferences for scalars): the values array holds nValues elements, so
    /// reading or writing another count would go past the importer's buffer.
    pub fn counted(
        &mut self,
        function: &str,
        n_values: usize,
        wanted: usize,
    ) -> Result<(), Status> {
        if n_values == wanted {
            return Ok(());
        }
        let what = format!("nValues = {n_values}, but the value references name {wanted} elements");
        Err(self.invalid_argument(function, &what))
    }

    /// Float64 values with arrays native: scalars through the Real getter, each array's elements
    /// in place of its reference; `out` holds [`elements`]`(vr)` values.
    pub fn get_float64(&mut self, function: &str, vr: &[u32], out: &mut [f64]) -> Status {
        if !vr.iter().any(|&r| variables::array(r).is_some()) {
            return self.get_real(vr, out);
        }
        let pv = match self.pv_loop(function) {
            Ok(pv) => pv,
            Err(status) => return status,
        };
        let mut at = 0;
        for &r in vr {
            let end = at + variables::array(r).map_or(1, |a| a.length);
            let status = match (variables::array(r), array_values(r, &pv)) {
                (Some(_), Some(values)) if values.iter().all(|x| x.is_finite()) => {
                    out[at..end].copy_from_slice(values);
                    Status::Ok
                }
                (Some(a), _) => self.invalid_argument(
                    function,
                    &format!(
                        "'{}' is not finite (the model is outside its domain)",
                        a.name
                    ),
                ),
                (None, _) => self.get_real(&[r], &mut out[at..end]),
            };
            if status > Status::Warning {
                return status;
            }
            at = end;
        }
        Status::Ok
    }
}
