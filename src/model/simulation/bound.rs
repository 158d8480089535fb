//! Bounded work per call: a step taken only as far as a budget of work allows, for a caller
//! that must return within a bounded time whatever step it is asked for (the FMU's doStep).
//!
//! Work is counted in the two units that cost: crank-angle substeps marched (the model's count,
//! about 55 ns each; whole revolutions from the cache are free) and control instants evaluated
//! on the internal grid (each one a controller update, and with the lumped cold head or a
//! changed command a new operating point: up to one grid pass, about 20 µs for OMEGA with its
//! drive). Instants passed as settled ([`Simulation::advance`] in `cycle_average`) cost nothing
//! and count nothing. A step stopped by the budget ends at a control instant or at the substep
//! the budget reached, so that the calls that go on from there give what one call would have
//! given (tested bit for bit).

use super::march::Grid;
use super::span::SUMMED_SPAN_SEGMENTS;
use super::work::{Work, WorkBound};
use super::{revolution, ModelError, Simulation};
use crate::model::params::{Inputs, TimeResolution};

impl Simulation {
    /// Grid segments a step of `h` \[s\] marches at the inputs in force, about 55 ns each: the
    /// work a [`Simulation::step`] does, and what a caller that bounds its work per call counts
    /// (infinite or NaN for an invalid `h`). Only the segments actually evaluated count: the
    /// partial revolutions at the step's ends (at most 10 segments each where a
    /// span table sums them), plus one revolution when the revolution cache must be built for
    /// new inputs; whole revolutions from the cache are free, and in `cycle_average` nothing is
    /// marched but that one revolution. An upper bound of the work.
    pub fn substeps_in(&self, h: f64) -> f64 {
        self.substeps_for(&self.state.inputs, h)
    }

    /// As [`Simulation::substeps_in`], for a step with `inputs` set first (the cache counts only
    /// if they keep the operating point): what [`Simulation::advance`] will march.
    pub fn substeps_for(&self, inputs: &Inputs, h: f64) -> f64 {
        let grid = Grid::new(self.constants.substeps);
        let omega = inputs.speed;
        let cached =
            self.revolution_cache.is_some() && inputs.same_operating_point(&self.state.inputs);
        let build = if cached || omega == 0.0 {
            0.0
        } else {
            grid.n as f64
        };
        if self.state.parameters.time_resolution == TimeResolution::CycleAverage {
            return if h.is_finite() && h > 0.0 {
                build
            } else {
                h / 0.0
            };
        }
        let all = (omega.abs() * h / grid.substep).ceil() + 1.0;
        if !(self.use_revolution_cache && all.is_finite() && omega != 0.0) {
            return all;
        }
        let summed = self.spans_summed(inputs);
        let span = |segments: f64| match summed {
            true => segments.min(SUMMED_SPAN_SEGMENTS),
            false => segments,
        };
        let (from, _) = self.start_for(inputs);
        let Some(to) = from.advanced(grid.substeps(omega * h)) else {
            return all;
        };
        match revolution::whole_revolutions(grid.n, from, to) {
            Some(w) => {
                let (head, tail) = w.end_segments(from, to);
                span(head) + span(tail) + build
            }
            None => span(all) + build,
        }
    }

    /// [`Simulation::advance`] within `bound`: the same step, or its part up to where the budget
    /// runs out (then [`Work::stopped_at`] says the time reached; the simulation is consistent
    /// there and a further step goes on from it). Refused with nothing changed as `advance` is.
    pub fn advance_within(
        &mut self,
        inputs: Inputs,
        h: f64,
        bound: WorkBound,
    ) -> Result<Work, ModelError> {
        if self.on_grid() {
            return self.advance_on_grid(inputs, h, bound);
        }
        let (run, stopped, substeps) = self.part_within(&inputs, h, bound.substeps);
        self.advance(inputs, run)?;
        Ok(Work {
            substeps,
            instants: 0,
            parts: 1,
            stopped_at: stopped.then_some(self.state.time),
        })
    }

    /// The part of a step of `h` \[s\] at `inputs` that marches at most `substeps` grid substeps
    /// (the whole step when it fits), whether that is short of `h`, and its substeps. Counted as
    /// if every substep were marched, so the part never needs more than the budget.
    pub(super) fn part_within(&self, inputs: &Inputs, h: f64, substeps: f64) -> (f64, bool, f64) {
        let needed = self.substeps_for(inputs, h);
        if needed <= substeps {
            return (h, false, needed);
        }
        let run = (substeps - 1.0).max(0.0) * self.substep_angle() / inputs.speed.abs();
        let run = run.min(h);
        (run, true, self.substeps_for(inputs, run))
    }

    /// A part of the internal grid of `h` \[s\] at `inputs` after `work` in this call: the
    /// whole part when its substeps fit in what is left of `bound`; None when they do not and
    /// the call has done work (it stops at the part's start, an instant of the grid); the part's
    /// share of the bound when it is the call's first (so that a call always moves on); with
    /// its substeps.
    pub(super) fn part_fits(
        &self,
        inputs: &Inputs,
        h: f64,
        work: &Work,
        bound: &WorkBound,
    ) -> Option<(f64, bool, f64)> {
        let left = bound.substeps - work.substeps;
        let first = work.parts == 0;
        match self.part_within(inputs, h, left) {
            (_, true, _) if !first => None,
            part if part.0 > 0.0 => Some(part),
            _ => None,
        }
    }
}
