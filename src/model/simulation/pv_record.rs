//! The recorded pV loop: the last completed revolution's p(θ_k), V_c(θ_k), V_e(θ_k) at the
//! [`PV_LOOP_POINTS`] crank angles θ_k = k·2π/360.
//!
//! The isothermal pressure at θ is a function of θ and the cycle constants alone, so a
//! revolution is recorded as which inputs were in force from which sample on: one
//! [`Segment`] per operating point the revolution ran at (one at constant inputs), O(1) per step
//! and a few bytes in the saved state. The loop is evaluated when it is read.
//!
//! Rules (the same revolution the cycle averages come from):
//! - a sample belongs to the inputs in force as the shaft leaves θ_k (a step from θ0 to θ1 owns
//!   the samples in [θ0, θ1) along the rotation);
//! - a revolution is complete when the shaft reaches the next boundary (θ = 2πm) having left the
//!   previous one with no restart in between (a crank-angle jump, a reversal, a rest, a step in
//!   `cycle_average` mode);
//! - before the first completed revolution the loop is the steady revolution at the start inputs,
//!   and in `cycle_average` mode the steady revolution at the inputs in force.

use super::super::cycle::pv_loop::PV_LOOP_POINTS;
use super::super::params::Inputs;
use serde::{Deserialize, Serialize};

/// The inputs in force from one sample of a revolution on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct Segment {
    /// The first sample, counted from the revolution's boundary along the rotation (forwards
    /// θ_j = B + j·2π/360, backwards B − j·2π/360), 0 ≤ `from` < [`PV_LOOP_POINTS`].
    pub from: u16,
    /// The inputs in force from that sample on (their crank angle is not used).
    pub inputs: Inputs,
}

/// The revolution shown and the one under way.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub(super) struct PvRecord {
    /// The revolution the pV outputs show: never empty, the first segment from sample 0.
    shown: Vec<Segment>,
    /// The revolution under way since its boundary; empty when it did not begin at one.
    under_way: Vec<Segment>,
}

/// One segment from sample 0: a revolution at constant inputs.
fn whole(inputs: Inputs) -> Vec<Segment> {
    vec![Segment { from: 0, inputs }]
}

impl PvRecord {
    /// At the start: the steady revolution at `inputs` shown, and one under way when the shaft
    /// starts on a boundary.
    pub fn new(inputs: Inputs, on_boundary: bool) -> PvRecord {
        PvRecord {
            shown: whole(inputs),
            under_way: if on_boundary { whole(inputs) } else { vec![] },
        }
    }

    /// The revolution shown.
    pub fn shown(&self) -> &[Segment] {
        &self.shown
    }

    /// Whether the revolution under way began at a boundary (it is whole when it closes).
    pub fn under_way_from_boundary(&self) -> bool {
        !self.under_way.is_empty()
    }

    /// A step at `inputs` leaves the shaft at `position`, the fraction of the revolution under
    /// way already turned (0 ≤ position < 1, along the rotation): from the first sample at or
    /// after it, `inputs` are in force.
    pub fn enter(&mut self, position: f64, inputs: Inputs) {
        let Some(last) = self.under_way.last_mut() else {
            return;
        };
        if last.inputs.same_operating_point(&inputs) {
            return;
        }
        let samples = PV_LOOP_POINTS as f64;
        let x = position * samples;
        // A position within round-off of a sample is that sample.
        let j = if (x - x.round()).abs() < 1e-9 {
            x.round()
        } else {
            x.ceil()
        };
        if j >= samples {
            return; // no sample before the boundary; the next revolution starts at `inputs`
        }
        let from = j as u16;
        if last.from == from {
            last.inputs = inputs;
        } else {
            self.under_way.push(Segment { from, inputs });
        }
    }

    /// Whether a step at `inputs` turns against the revolution under way (then that is no
    /// revolution). Compared with the revolution's own direction, not the last inputs', so that a
    /// reversal through a speed of 0 set but never stepped at counts too.
    pub fn reversed_by(&self, inputs: &Inputs) -> bool {
        self.under_way
            .last()
            .is_some_and(|s| s.inputs.speed * inputs.speed < 0.0)
    }

    /// The shaft reaches a boundary at `inputs`: the revolution under way is shown if it is
    /// complete (recorded from the previous boundary, so not empty), and a new one begins.
    pub fn close(&mut self, inputs: Inputs) {
        // The two records trade places and the new one reuses its storage: no allocation a
        // revolution (the regulating modes close one at every boundary).
        if !self.under_way.is_empty() {
            std::mem::swap(&mut self.shown, &mut self.under_way);
        }
        self.under_way.clear();
        self.under_way.push(Segment { from: 0, inputs });
    }

    /// The revolution under way is a whole one at `inputs` (skipped whole revolutions).
    pub fn begin_whole(&mut self, inputs: Inputs) {
        self.under_way = whole(inputs);
    }

    /// The revolution under way is no revolution (a jump, a reversal, a rest).
    pub fn restart(&mut self) {
        self.under_way.clear();
    }

    /// Shows the steady revolution at `inputs` (the cycle-averaged mode).
    pub fn show_steady(&mut self, inputs: Inputs) {
        self.shown = whole(inputs);
    }

    /// Checks a restored record: each revolution's segments from sample 0, strictly increasing,
    /// below [`PV_LOOP_POINTS`], with valid inputs turning one way.
    pub fn check(&self) -> Result<(), String> {
        let valid = |segments: &[Segment], empty_allowed: bool| {
            if segments.is_empty() {
                return empty_allowed;
            }
            segments[0].from == 0
                && segments.windows(2).all(|w| w[0].from < w[1].from)
                && !(backwards(segments) && segments.iter().any(|s| s.inputs.speed > 0.0))
                && segments
                    .iter()
                    .all(|s| usize::from(s.from) < PV_LOOP_POINTS && s.inputs.validate().is_ok())
        };
        if !valid(&self.shown, false) {
            return Err("the recorded pV loop shown is not a revolution".into());
        }
        if !valid(&self.under_way, true) {
            return Err("the recorded pV loop under way is not a revolution".into());
        }
        Ok(())
    }
}

/// Whether a revolution's segments turn backwards (one way only; a speed of 0 is either).
pub(super) fn backwards(segments: &[Segment]) -> bool {
    segments.iter().any(|s| s.inputs.speed < 0.0)
}

/// The sample at crank angle θ_k (k = 0..[`PV_LOOP_POINTS`]) in the order of a revolution turning
/// `forwards` (backwards from a boundary B, θ_k = B comes first, then θ_{n−1}, …).
pub(super) fn sample_of(k: usize, forwards: bool) -> usize {
    if forwards {
        k
    } else {
        (PV_LOOP_POINTS - k) % PV_LOOP_POINTS
    }
}

/// The index in `segments` (from sample 0, increasing) of the segment sample `j` belongs to.
pub(super) fn segment_of(segments: &[Segment], j: usize) -> usize {
    segments
        .partition_point(|s| usize::from(s.from) <= j)
        .saturating_sub(1)
}
