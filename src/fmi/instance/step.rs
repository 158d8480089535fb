//! `fmi2DoStep` and the notices of a call: the step is computed on a copy of the simulation and
//! committed only when it succeeded, so that a refused step leaves no trace (not even a notice
//! recorded on the way), and its work is bounded.
//!
//! - Bounded work: one call marches at most [`MAX_SUBSTEPS_PER_STEP`] crank-angle substeps
//!   (measured 0.13 to 0.21 s for such a call on the 2-core development machine). A
//!   longer step is taken up to the time the bound allows and returns fmi2Discard:
//!   `fmi2GetRealStatus(fmi2LastSuccessfulTime)` gives the time reached (FMI 2.0 §4.2.3),
//!   `fmi2GetBooleanStatus(fmi2Terminated)` stays false and the instance stays in Step Complete,
//!   so the importer may go on from the time reached (or restore a state) with smaller steps.
//! - A failure of the model inside the step (non-finite outputs) moves the instance to the Error
//!   phase and keeps the simulation as it was before the step: nothing non-finite is kept.

use super::{close, non_finite_outputs, Instance, Phase, Refused, Status};
use crate::fmi::notices::{self, Notice};
use crate::model::params::CrankAngleSource;
use crate::model::simulation::Simulation;

/// The most crank-angle substeps one `fmi2DoStep` marches (the bound of work per call).
pub const MAX_SUBSTEPS_PER_STEP: f64 = 1.0e6;

/// A step computed but not yet committed.
struct Outcome {
    simulation: Simulation,
    notices: Vec<Notice>,
    /// The time reached when the substep bound stopped the step short.
    stopped_at: Option<f64>,
}

impl Instance {
    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> Status {
        const F: &str = "fmi2DoStep";
        if let Err(s) = self.allowed(F, &[Phase::StepComplete]) {
            return s;
        }
        self.trace(|| format!("{F}(currentCommunicationPoint = {t}, communicationStepSize = {h}, noSetFMUStatePriorToCurrentPoint = {})", super::fmi_bool(no_set_prior)));
        let step = match self.check_step(t, h) {
            Ok(step) => step,
            Err(s) => return s,
        };
        let Some(current) = self.model.simulation.as_ref() else {
            return self.refuse(
                Status::Error,
                format!("{F}: no simulation in Step Complete"),
            );
        };
        // Everything is computed on a copy; the instance changes only below, on success.
        let mut simulation = current.clone();
        let mut input_notices = self.model.input_notices;
        let outcome = match self.compute_step(&mut simulation, &mut input_notices, step) {
            Ok((notices, stopped_at)) => Outcome {
                simulation,
                notices,
                stopped_at,
            },
            Err(s) => return s,
        };
        self.model.simulation = Some(outcome.simulation);
        self.model.input_notices = input_notices;
        let mut status = self.log_notices(F, outcome.notices);
        if let Some(reached) = outcome.stopped_at {
            let m = format!("{F}: the step from t = {t} by {h} needs more than {} crank-angle substeps, the bound of work per call: it stopped at t = {reached} (fmi2GetRealStatus(fmi2LastSuccessfulTime)); go on from there, or with smaller steps", self.max_substeps);
            status = status.max(self.refuse(Status::Discard, m));
        }
        status
    }

    /// Lowers the bound of work per call (tests that hit it cheaply).
    #[cfg(test)]
    pub fn set_max_substeps(&mut self, n: f64) {
        self.max_substeps = n;
    }

    /// Crank-angle substeps marched since the start (from the angle turned: the model's own
    /// count), for tests of the bound.
    #[cfg(test)]
    pub fn substeps_marched(&self) -> f64 {
        self.model.simulation.as_ref().map_or(0.0, |s| {
            s.outputs().revolutions.abs() * 2.0 * std::f64::consts::PI / s.substep_angle()
        })
    }

    /// Checks the arguments; the length of the step to take from the simulation's time.
    fn check_step(&mut self, t: f64, h: f64) -> Result<f64, Refused> {
        const F: &str = "fmi2DoStep";
        if !(h.is_finite() && h > 0.0) {
            return Err(self.refuse(
                Status::Error,
                format!("{F}: communicationStepSize = {h} refused: it must be finite and > 0"),
            ));
        }
        let now = self.time();
        if !(t.is_finite() && close(t, now)) {
            return Err(self.refuse(
                Status::Error,
                format!("{F}: currentCommunicationPoint = {t} does not continue the last step, which ended at t = {now}"),
            ));
        }
        let target = t + h;
        if let Some(stop) = self.model.experiment.stop_time {
            if target > stop && !close(target, stop) {
                return Err(self.refuse(
                    Status::Error,
                    format!("{F}: the step from t = {t} by {h} ends at {target}, past stopTime = {stop}"),
                ));
            }
        }
        // Step to t + h itself, so that the time does not drift from the importer's clock.
        let step = target - now;
        if !(step.is_finite() && step > 0.0) {
            return Err(self.refuse(
                Status::Error,
                format!(
                    "{F}: communicationStepSize = {h} is below the time resolution at t = {now}"
                ),
            ));
        }
        Ok(step)
    }

    /// Sets the inputs and steps `simulation` (a copy) by at most `step`; the notices raised and
    /// the time reached when the bound stopped it short. A refusal or a model failure is logged
    /// here and leaves the instance as it was (a failure moves it to the Error phase).
    fn compute_step(
        &mut self,
        simulation: &mut Simulation,
        input_notices: &mut notices::InputNotices,
        step: f64,
    ) -> Result<(Vec<Notice>, Option<f64>), Refused> {
        const F: &str = "fmi2DoStep";
        let (t, inputs) = (simulation.time(), self.model.inputs);
        if let Err(e) = simulation.set_inputs(inputs) {
            return Err(self.refuse(
                Status::Error,
                format!("{F}: input refused: {e}; the step was not taken, set a valid input and call {F} again"),
            ));
        }
        let bounded = simulation.substeps_in(step) > self.max_substeps;
        let run = if bounded {
            simulation.step_for_substeps(self.max_substeps).min(step)
        } else {
            step
        };
        // The grid index of the path must stay an exact integer (and far from i64 overflow).
        let start = match simulation.parameters().crank_angle_source {
            CrankAngleSource::Input => simulation.inputs().crank_angle,
            CrankAngleSource::Integrated => simulation.crank_angle(),
        };
        let end = start.abs() + simulation.inputs().speed.abs() * run;
        let limit = crate::fmi::state::max_shaft_angle(simulation);
        if end.is_nan() || end > limit {
            return Err(self.refuse(
                Status::Error,
                format!("{F}: the shaft angle would reach {end:e} rad, beyond the {limit:e} rad the crank-angle grid resolves; the step was not taken"),
            ));
        }
        let failure = match simulation.step(run) {
            Err(e) => Some(e.to_string()),
            Ok(()) => non_finite_outputs(simulation).map(|bad| format!("non-finite outputs {bad}")),
        };
        if let Some(e) = failure {
            self.model.phase = Phase::Error;
            return Err(self.refuse(
                Status::Error,
                format!("{F}: the model failed in the step from t = {t} by {step}: {e}; the instance is in the Error state with the values before the step (fmi2Reset or fmi2SetFMUstate to go on)"),
            ));
        }
        let mut raised: Vec<Notice> = simulation
            .take_notices()
            .into_iter()
            .map(|(key, message)| (notices::category_of_key(&key), message))
            .collect();
        raised.extend(input_notices.check(simulation.inputs()));
        Ok((raised, bounded.then(|| simulation.time())))
    }

    /// Logs each notice in its category with the status `notice_status` chooses; that status
    /// when there was a notice, fmi2OK otherwise.
    pub(super) fn log_notices(&mut self, function: &str, raised: Vec<Notice>) -> Status {
        if raised.is_empty() {
            return Status::Ok;
        }
        let status = notices::status_of(self.model.parameters.notice_status);
        for (category, message) in raised {
            self.logger
                .log_in(category, status, &format!("{function}: {message}"));
        }
        status
    }
}
