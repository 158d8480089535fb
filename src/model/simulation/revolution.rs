//! Whole revolutions in O(1), and the cycle-averaged mode.
//!
//! At constant inputs the isothermal model is periodic, and the march makes every whole
//! revolution from a boundary bit for bit the same ([`super::march`]). A step therefore marches
//! only its partial revolutions at either end and adds k times the cached revolution in between:
//! the revolution's energies (the cycle averages after it) and the running totals' increments,
//! both compensated sums, so k × one revolution and k revolutions one at a time agree to a few
//! ulps of the total for any k.
//!
//! `time_resolution = cycle_average` never marches: the cycle averages are those of the cached
//! steady revolution at the inputs in force, and the totals grow by the step length times the
//! mean of the cycle-average powers at the step's start (the last step's inputs) and end (the
//! inputs in force): the trapezoid in the inputs' change.

use super::march::{revolution_integral, RevolutionIntegral};
use super::shaft::ShaftPosition;
use super::{balance, instant_at, Energies, Instant, Simulation};

/// The whole revolutions within a span: from the boundary `first` to the boundary `last` (grid
/// indices, multiples of the substeps), `count` ≥ 1 of them.
pub(super) struct WholeRevolutions {
    pub first: i64,
    pub last: i64,
    pub count: i64,
}

/// The whole revolutions of `n` substeps between `from` and `to` (in the direction from one to
/// the other), if any.
pub(super) fn whole_revolutions(
    n: usize,
    from: ShaftPosition,
    to: ShaftPosition,
) -> Option<WholeRevolutions> {
    let forwards = to >= from;
    let n = n as i64;
    let down = |k: i64| k.div_euclid(n) * n;
    let up = |k: i64| -((-k).div_euclid(n)) * n;
    // The grid index at or beyond a position along a direction.
    let beyond = |p: ShaftPosition, up: bool| p.index + i64::from(up && !p.on_grid());
    let (first, last) = if forwards {
        (up(beyond(from, true)), down(beyond(to, false)))
    } else {
        (down(beyond(from, false)), up(beyond(to, true)))
    };
    let count = (last - first) / n * if forwards { 1 } else { -1 };
    (count >= 1).then_some(WholeRevolutions { first, last, count })
}

/// The fraction of the revolution under way turned at `at` along the rotation (0 ≤ it < 1):
/// from the boundary behind it turning `forwards`, from the one ahead of it turning backwards.
pub(super) fn revolution_position(n: usize, at: ShaftPosition, forwards: bool) -> f64 {
    let turned = at.phase(n) as f64 + at.fraction;
    let turned = if forwards || turned == 0.0 {
        turned
    } else {
        n as f64 - turned
    };
    turned / n as f64
}

impl WholeRevolutions {
    /// The segments of the partial revolutions at the two ends of the span, from `from` to the
    /// first boundary and from the last one to `to` (each an upper bound).
    pub fn end_segments(&self, from: ShaftPosition, to: ShaftPosition) -> (f64, f64) {
        let head = from.substeps_to(ShaftPosition::grid(self.first)).abs();
        let tail = ShaftPosition::grid(self.last).substeps_to(to).abs();
        (head.ceil() + 1.0, tail.ceil() + 1.0)
    }
}

impl Simulation {
    /// One revolution's integrals at the constants in force, marched once per operating point.
    fn cached_revolution(&mut self) -> RevolutionIntegral {
        let (model, constants) = (&self.model, &self.constants);
        *self
            .revolution_cache
            .get_or_insert_with(|| revolution_integral(model, constants))
    }

    /// The shaft turns from `from` to `to` (either direction): the partial revolutions at the
    /// ends are marched, the whole ones in between come from the cache.
    pub(super) fn turn(&mut self, start: &Instant, from: ShaftPosition, to: ShaftPosition) {
        let n = self.constants.substeps;
        if self.state.pv.reversed_by(&self.state.inputs) {
            // Reversed: the revolution under way is no revolution; the next begins at the next
            // boundary (at rest, `rest` does the same).
            self.state.restart_revolution();
        }
        let position = revolution_position(n, from, to >= from);
        self.state.pv.enter(position, self.state.inputs);
        let whole = if self.use_revolution_cache {
            whole_revolutions(n, from, to)
        } else {
            None
        };
        let end = match whole {
            None => self.march_or_sum(start, from, to),
            Some(w) => {
                let at_boundary = self.march_or_sum(start, from, ShaftPosition::grid(w.first));
                self.skip_revolutions(w.count);
                self.march_or_sum(&at_boundary, ShaftPosition::grid(w.last), to)
            }
        };
        self.reach(from, to, end);
    }

    /// `count` whole revolutions from a boundary, as the march would leave them: the totals grow
    /// by `count` revolutions, and the averages are the last revolution's (unless the only one
    /// began without a complete revolution behind the boundary's flag, as the march does).
    fn skip_revolutions(&mut self, count: i64) {
        self.skip_drive_revolutions(count);
        let r = self.cached_revolution();
        let state = &mut self.state;
        let (mut input, mut net_cooling) = (state.input_total(), state.net_cooling_total());
        input.add_multiple(count as f64, &r.input);
        net_cooling.add_multiple(count as f64, &r.net_cooling);
        state.set_totals(input, net_cooling);
        state.revolution = r.energies;
        if count >= 2 {
            state.pv.begin_whole(state.inputs);
        }
        state.close_revolution();
    }

    /// A step of `h` \[s\] of the cycle-averaged model from `from` to `to` (turned by ω h): no
    /// march. The time-resolved outputs are the steady cycle's at `to`.
    pub(super) fn average_step(&mut self, from: ShaftPosition, to: ShaftPosition, h: f64) {
        let omega = self.state.inputs.speed;
        let op = self.state.inputs;
        let energies = if omega != 0.0 {
            self.cached_revolution().energies
        } else {
            // At rest: the constant rates over one second.
            let at = instant_at(&self.model, &self.constants, from);
            let mut e = Energies::default();
            e.add_trapezoid(&at, &at, 1.0);
            e
        };
        let averages = balance::averages(&energies, &self.state.parameters, &op).0;
        // With the lumped cold head the inputs are constant over each part of the grid by
        // construction: the totals grow by the averages in force (a rectangle), so that parts
        // cut anywhere add up to the same interval. Otherwise by the trapezoid in the inputs'
        // change between the last step's and this one's.
        let before = if self.lumped() {
            averages
        } else {
            self.state.averages
        };
        self.state.add_totals(
            0.5 * h * (before.input_power + averages.input_power),
            0.5 * h * (before.net_cooling_power + averages.net_cooling_power),
        );
        self.state.averages = averages;
        let drive_before = if self.lumped() { None } else { Some(before) };
        self.average_drive_step(drive_before, h);
        self.state.restart_revolution();
        self.state.pv.show_steady(op);
        let end = instant_at(&self.model, &self.constants, to);
        self.reach(from, to, end);
    }
}
