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

use super::march::{revolution_integral, Grid, RevolutionIntegral};
use super::{balance, instant_at, Energies, Instant, Simulation};

/// The whole revolutions within a span: from grid index `first` to `last` (both boundaries,
/// multiples of the substeps), `count` ≥ 1 of them.
pub(super) struct WholeRevolutions {
    pub first: i64,
    pub last: i64,
    pub count: i64,
}

/// The whole revolutions between θ0 and θ1 (in the direction from θ0 to θ1), if any.
pub(super) fn whole_revolutions(grid: &Grid, theta0: f64, theta1: f64) -> Option<WholeRevolutions> {
    let forwards = theta1 >= theta0;
    let n = grid.n as i64;
    let down = |k: i64| k.div_euclid(n) * n;
    let up = |k: i64| -((-k).div_euclid(n)) * n;
    let a = grid.at_or_beyond(theta0, forwards);
    let b = grid.at_or_beyond(theta1, !forwards);
    let (first, last) = if forwards {
        (up(a), down(b))
    } else {
        (down(a), up(b))
    };
    let count = (last - first) / n * if forwards { 1 } else { -1 };
    (count >= 1).then_some(WholeRevolutions { first, last, count })
}

/// The fraction of the revolution under way turned at θ along the rotation (0 ≤ it < 1): from
/// the boundary below θ turning `forwards`, from the one above it turning backwards.
pub(super) fn revolution_position(grid: &Grid, theta: f64, forwards: bool) -> f64 {
    let n = grid.n as i64;
    if let Some(k) = grid.index_of(theta) {
        let p = grid.phase(k) as i64;
        let p = if forwards { p } else { (n - p) % n };
        return p as f64 / n as f64;
    }
    let turns = theta / (2.0 * std::f64::consts::PI);
    let f = turns - turns.floor();
    if forwards {
        f
    } else {
        1.0 - f
    }
}

impl WholeRevolutions {
    /// The segments marched at the two ends of the span (an upper bound).
    pub fn marched_segments(&self, grid: &Grid, theta0: f64, theta1: f64) -> f64 {
        let head = (grid.angle(self.first) - theta0).abs() / grid.substep;
        let tail = (theta1 - grid.angle(self.last)).abs() / grid.substep;
        head.ceil() + tail.ceil() + 2.0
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

    /// The shaft turns from θ0 to θ1 (either direction): the partial revolutions at the ends are
    /// marched, the whole ones in between come from the cache.
    pub(super) fn turn(&mut self, start: &Instant, theta0: f64, theta1: f64) {
        let grid = Grid::new(self.constants.substeps);
        if self.state.pv.reversed_by(&self.state.inputs) {
            // Reversed: the revolution under way is no revolution; the next begins at the next
            // boundary (at rest, `rest` does the same).
            self.state.restart_revolution();
        }
        let position = revolution_position(&grid, theta0, theta1 >= theta0);
        self.state.pv.enter(position, self.state.inputs);
        let whole = if self.use_revolution_cache {
            whole_revolutions(&grid, theta0, theta1)
        } else {
            None
        };
        let end = match whole {
            None => self.march_span(start, theta0, theta1),
            Some(w) => {
                let at_boundary = if grid.index_of(theta0) == Some(w.first) {
                    *start
                } else {
                    self.march_span(start, theta0, grid.angle(w.first))
                };
                self.skip_revolutions(w.count);
                if grid.index_of(theta1) == Some(w.last) {
                    at_boundary
                } else {
                    self.march_span(&at_boundary, grid.angle(w.last), theta1)
                }
            }
        };
        self.reach(theta0, theta1, end);
    }

    /// `count` whole revolutions from a boundary, as the march would leave them: the totals grow
    /// by `count` revolutions, and the averages are the last revolution's (unless the only one
    /// began without a complete revolution behind the boundary's flag, as the march does).
    fn skip_revolutions(&mut self, count: i64) {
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

    /// A step of `h` \[s\] of the cycle-averaged model from θ0: no march. The time-resolved
    /// outputs are the steady cycle's at the step end's crank angle θ0 + ω h.
    pub(super) fn average_step(&mut self, theta0: f64, h: f64) {
        let omega = self.state.inputs.speed;
        let op = self.state.inputs;
        let energies = if omega != 0.0 {
            self.cached_revolution().energies
        } else {
            // At rest: the constant rates over one second.
            let at = instant_at(&self.model, &self.constants, theta0);
            let mut e = Energies::default();
            e.add_trapezoid(&at, &at, 1.0);
            e
        };
        let averages = balance::averages(&energies, &self.state.parameters, &op).0;
        let before = self.state.averages;
        self.state.add_totals(
            0.5 * h * (before.input_power + averages.input_power),
            0.5 * h * (before.net_cooling_power + averages.net_cooling_power),
        );
        self.state.averages = averages;
        self.state.restart_revolution();
        self.state.pv.show_steady(op);
        self.reach(theta0, theta0 + omega * h, self.instant);
        self.instant = instant_at(&self.model, &self.constants, self.state.theta);
    }
}
