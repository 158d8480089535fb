//! `fmi2DoStep` and the notices of a call. A refused step leaves no trace (not even a notice
//! recorded on the way): the arguments, the inputs and the step are all checked before anything
//! changes ([`Simulation::advance`]), and the step's work is bounded.
//!
//! [`Simulation::advance`]: crate::model::simulation::Simulation::advance
//! [`Simulation::advance_within`]: crate::model::simulation::Simulation::advance_within
//!
//! - Bounded work: one call marches at most [`MAX_SUBSTEPS_PER_STEP`](super::MAX_SUBSTEPS_PER_STEP)
//!   crank-angle substeps and evaluates at most
//!   [`MAX_INSTANTS_PER_STEP`](super::MAX_INSTANTS_PER_STEP) instants of the internal grid
//!   ([`Simulation::advance_within`]). A longer step is taken up to the time the bound allows
//!   (on the internal grid: to an instant of it) and returns fmi2Discard:
//!   `fmi2GetRealStatus(fmi2LastSuccessfulTime)` gives the time reached (FMI 2.0 §4.2.3),
//!   `fmi2GetBooleanStatus(fmi2Terminated)` stays false and the instance stays in Step Complete,
//!   so the importer may go on from the time reached (or restore a state) with smaller steps.
//! - A failure of the model inside the step (non-finite outputs) moves the instance to the Error
//!   phase (the standard's: only fmi2Reset, fmi2SetFMUstate or fmi2FreeInstance go on from
//!   there); its non-finite outputs read with fmi2Error, never with fmi2OK.

use super::{close, non_finite_outputs, Instance, Operation, Phase, Refused, Status};
use crate::fmi::core::notices;
use crate::model::envelope::Notice;
use crate::model::simulation::ModelError;

impl Instance {
    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> Status {
        const OP: Operation = Operation::DoStep;
        if let Err(s) = self.allowed(OP) {
            return s;
        }
        let (f, no_set) = (self.called(OP), self.boolean(no_set_prior));
        self.trace(|| format!("{f}(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = {no_set})"));
        let step = match self.check_step(t, h) {
            Ok(step) => step,
            Err(s) => return s,
        };
        let (raised, stopped_at) = match self.take_step(step) {
            Ok(done) => done,
            Err(s) => return s,
        };
        let mut status = self.log_notices(f, raised);
        if let Some(reached) = stopped_at {
            let read = self.vocabulary.last_successful_time;
            let b = self.bound;
            let m = format!("{f}: the step from t = {t} by {h} needs more than {} crank-angle substeps or {} control instants, the bound of work per call: it stopped at t = {reached} ({read}); go on from there, or with smaller steps", b.substeps, b.instants);
            status = status.max(self.refuse(Status::Discard, m));
        }
        status
    }

    /// Lowers the bound of work per call (tests that hit it cheaply).
    #[cfg(test)]
    pub fn set_max_substeps(&mut self, n: f64) {
        self.bound.substeps = n;
    }

    /// Lowers the bound on control instants per call (tests that hit it cheaply).
    #[cfg(test)]
    pub fn set_max_instants(&mut self, n: u64) {
        self.bound.instants = n;
    }

    /// Crank-angle substeps the steps of this instance marched, by the model's count (whole
    /// revolutions from its cache are free), for tests of the bound.
    #[cfg(test)]
    pub fn substeps_marched(&self) -> f64 {
        self.marched
    }

    /// Checks the arguments; the length of the step to take from the simulation's time.
    fn check_step(&mut self, t: f64, h: f64) -> Result<f64, Refused> {
        let f = self.called(Operation::DoStep);
        if !(h.is_finite() && h > 0.0) {
            return Err(self.refuse(
                Status::Error,
                format!("{f}: communicationStepSize = {h} refused: it must be finite and > 0"),
            ));
        }
        let now = self.time();
        if !(t.is_finite() && close(t, now)) {
            return Err(self.refuse(
                Status::Error,
                format!("{f}: currentCommunicationPoint = {t} does not continue the last step, which ended at t = {now}"),
            ));
        }
        let target = t + h;
        if let Some(stop) = self.state.experiment.stop_time {
            if target > stop && !close(target, stop) {
                return Err(self.refuse(
                    Status::Error,
                    format!("{f}: the step from t = {t} by {h} ends at {target}, past stopTime = {stop}"),
                ));
            }
        }
        // Step to t + h itself, so that the time does not drift from the importer's clock.
        let step = target - now;
        if !(step.is_finite() && step > 0.0) {
            return Err(self.refuse(
                Status::Error,
                format!(
                    "{f}: communicationStepSize = {h} is below the time resolution at t = {now}"
                ),
            ));
        }
        Ok(step)
    }

    /// Sets the inputs and steps the simulation by at most `step`; the notices raised and the
    /// time reached when the bound stopped it short. A refusal is logged here and changes
    /// nothing; a model failure moves the instance to the Error phase.
    fn take_step(&mut self, step: f64) -> Result<(Vec<Notice>, Option<f64>), Refused> {
        let f = self.called(Operation::DoStep);
        let go_on = [Operation::Reset, Operation::SetFMUState].map(|op| self.named(op));
        let inputs = self.state.inputs;
        let bound = self.bound;
        let Some(simulation) = self.state.simulation.as_mut() else {
            return Err(self.refuse(
                Status::Error,
                format!("{f}: no simulation in Step Complete"),
            ));
        };
        let t = simulation.time();
        let (done, failure) = match simulation.advance_within(inputs, step, bound) {
            Err(ModelError::Parameter(e)) => {
                return Err(self.refuse(
                    Status::Error,
                    format!("{f}: input refused: {e}; the step was not taken, set a valid input and call {f} again"),
                ))
            }
            Err(ModelError::Step(e)) => {
                return Err(self.refuse(
                    Status::Error,
                    format!("{f}: {e}; the step was not taken"),
                ))
            }
            Ok(work) => (
                work,
                non_finite_outputs(simulation).map(|bad| format!("non-finite outputs {bad}")),
            ),
        };
        let raised = simulation.take_notices();
        let reached = simulation.time();
        #[cfg(test)]
        {
            self.marched += done.substeps;
        }
        if let Some(e) = failure {
            self.state.phase = Phase::Error;
            return Err(self.refuse(
                Status::Error,
                format!("{f}: the model failed in the step from t = {t} by {step}: {e}; the instance is in the Error state ({} or {} to go on)", go_on[0], go_on[1]),
            ));
        }
        Ok((raised, done.stopped_at.map(|_| reached)))
    }

    /// Logs each notice in its category with the status `notice_status` chooses; that status
    /// when there was a notice, fmi2OK otherwise.
    pub(super) fn log_notices(
        &mut self,
        function: impl std::fmt::Display,
        raised: Vec<Notice>,
    ) -> Status {
        if raised.is_empty() {
            return Status::Ok;
        }
        let status = notices::status_of(self.state.parameters.notice_status);
        for notice in raised {
            let category = notices::category_of(&notice);
            self.logger
                .log_in(category, status, &format!("{function}: {}", notice.message));
        }
        status
    }
}
