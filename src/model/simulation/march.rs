//! The crank-angle march: trapezoids between the grid points of the fixed crank-angle grid and
//! the step ends. Grid points are evaluated on the model's grid table, at the angle reduced to
//! one revolution, and the segments between two grid points last exactly one substep: every
//! whole revolution from a boundary is bit for bit the same, which is what lets
//! [`super::revolution`] replace k of them by k times one.

use super::super::balance::{self, Balance, Energies};
use super::super::cycle::{grid_angle, CycleConstants, Instant, Model, Rates};
use super::super::outputs::CycleAverages;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A crank angle within this fraction of a substep of a grid point is that grid point: step
/// ends computed as θ + ω h land on the grid up to round-off.
const SNAP: f64 = 1e-9;

/// The largest grid index a step may reach: 2⁵³, below which every integer is a double, far
/// from `i64`'s limits. The declared ranges keep the start of a step below 1.6e14; only a step
/// of more than about 1e15 substeps (years of computing) would reach it, and is refused.
pub const MAX_GRID_INDEX: f64 = 9_007_199_254_740_992.0;

/// Where a crank angle lies on the grid of `n` points a revolution.
pub(super) struct Grid {
    pub n: usize,
    pub substep: f64,
}

impl Grid {
    pub fn new(n: usize) -> Grid {
        Grid {
            n,
            substep: 2.0 * PI / n as f64,
        }
    }

    /// The grid index of θ when θ is (within [`SNAP`]) a grid point.
    pub fn index_of(&self, theta: f64) -> Option<i64> {
        let k = (theta / self.substep).round();
        ((theta / self.substep - k).abs() < SNAP).then_some(k as i64)
    }

    /// The nearest grid index beyond θ: above it (`up`) or below it.
    pub fn beyond(&self, theta: f64, up: bool) -> i64 {
        let x = theta / self.substep;
        (if up { x.ceil() } else { x.floor() }) as i64
    }

    pub fn angle(&self, k: i64) -> f64 {
        grid_angle(k, self.n)
    }

    /// Grid index `k` within one revolution.
    pub fn phase(&self, k: i64) -> usize {
        k.rem_euclid(self.n as i64) as usize
    }

    /// Whether every grid index up to |θ| is exact (|θ|/substep ≤ [`MAX_GRID_INDEX`]).
    pub fn holds(&self, theta: f64) -> bool {
        (theta / self.substep).abs() <= MAX_GRID_INDEX
    }

    /// The first grid index at or after θ along the direction (`forwards`: increasing).
    pub fn at_or_beyond(&self, theta: f64, forwards: bool) -> i64 {
        self.index_of(theta)
            .unwrap_or_else(|| self.beyond(theta, forwards))
    }
}

/// The instant at θ: on the grid table when θ is a grid point (so that it is the instant the
/// march evaluates there), else at θ itself.
pub(super) fn instant_at(model: &Model, c: &CycleConstants, theta: f64) -> Instant {
    let grid = Grid::new(c.substeps);
    match grid.index_of(theta) {
        Some(k) => model.instant_on_grid(c, grid.phase(k)),
        None => model.instant(c, theta),
    }
}

/// A sum with its running round-off error (Neumaier's compensated summation): the totals of a
/// long run keep the precision of a single addition, so that k revolutions summed one segment at
/// a time and k times one revolution agree to a few ulps however large k.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CompensatedSum {
    pub sum: f64,
    pub compensation: f64,
}

impl CompensatedSum {
    /// Adds `x` (Knuth's two-sum, branch-free).
    #[inline(always)]
    pub fn add(&mut self, x: f64) {
        let t = self.sum + x;
        let b = t - self.sum;
        self.compensation += (self.sum - (t - b)) + (x - b);
        self.sum = t;
    }

    /// Adds `k` × `other`, with the rounding error of the product (exact by a fused multiply-add).
    pub fn add_multiple(&mut self, k: f64, other: &CompensatedSum) {
        let product = k * other.sum;
        let error = k.mul_add(other.sum, -product);
        self.add(product);
        self.add(error + k * other.compensation);
    }

    /// The best estimate of the sum.
    pub fn value(&self) -> f64 {
        self.sum + self.compensation
    }
}

/// Integrates from `theta0` to `theta1` along the direction of the speed `omega` (forwards,
/// θ1 > θ0, for ω > 0; backwards, θ1 < θ0, for ω < 0), calling `node` with each segment's energies
/// and whether the segment ends on a revolution boundary (a grid point whose index is a multiple
/// of the substeps). Returns the final instant. The caller keeps |θ|/substep within
/// [`MAX_GRID_INDEX`], so every index is exact and no arithmetic on it overflows.
///
/// The hot path of the FMU: the grid points in between are evaluated as their integrands only
/// ([`Model::rates_on_grid`]), the final point as a whole [`Instant`] for the outputs; each
/// segment is one [`Energies::trapezoid`] (its duration is positive in either direction; one
/// substep over |ω| between two grid points), and the boundary test follows the grid index
/// without a division.
pub(super) fn march(
    model: &Model,
    c: &CycleConstants,
    start: &Instant,
    theta0: f64,
    theta1: f64,
    mut node: impl FnMut(&Energies, bool),
) -> Instant {
    let grid = Grid::new(c.substeps);
    let n = c.substeps;
    let omega = c.operating_point.speed;
    let forwards = theta1 >= theta0;
    let dir: i64 = if forwards { 1 } else { -1 };
    let substep_time = grid.substep / omega.abs();
    // The first grid point strictly after θ0 and the last strictly before θ1, along `dir`.
    let start_index = grid.index_of(theta0);
    let first = match start_index {
        Some(k) => k + dir,
        None => grid.beyond(theta0, forwards),
    };
    let end = grid.index_of(theta1);
    let last = end
        .map(|k| k - dir)
        .unwrap_or_else(|| grid.beyond(theta1, !forwards));
    let count = (last - first) * dir + 1;
    let segment = Energies::trapezoid;
    let mut a = start.rates();
    // Whether the segment's start is a grid point (then a segment to a grid point is a substep).
    let mut a_on_grid = start_index.is_some();
    // k.rem_euclid(n) of the grid index k, stepped along with k.
    let mut phase = grid.phase(first);
    for _ in 0..count.max(0) {
        let b = model.rates_on_grid(c, phase);
        let dt = if a_on_grid {
            substep_time
        } else {
            (grid.angle(first) - theta0) / omega
        };
        node(&segment(&a, &b, dt), phase == 0);
        if forwards {
            phase = if phase + 1 == n { 0 } else { phase + 1 };
        } else {
            phase = if phase == 0 { n - 1 } else { phase - 1 };
        }
        a = b;
        a_on_grid = true;
    }
    let theta_a = if count > 0 { grid.angle(last) } else { theta0 };
    let (b, dt, boundary) = match end {
        Some(k) => {
            // A step shorter than the snap tolerance starts and ends on the same point.
            let dt = if a_on_grid && count >= 0 {
                substep_time
            } else {
                (grid.angle(k) - theta_a) / omega
            };
            let phase = grid.phase(k);
            (model.instant_on_grid(c, phase), dt, phase == 0)
        }
        None => (model.instant(c, theta1), (theta1 - theta_a) / omega, false),
    };
    node(&segment(&a, &b.rates(), dt), boundary);
    b
}

/// The integrals of one revolution from a boundary, in the direction of rotation: the energies
/// (what the revolution's averages come from) and the running totals' increments.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RevolutionIntegral {
    pub energies: Energies,
    pub input: CompensatedSum,
    pub net_cooling: CompensatedSum,
}

impl RevolutionIntegral {
    /// One revolution at constant inputs from θ = 0 (speed ≠ 0), from the sums of the
    /// integrands over the grid ([`Model::grid_rate_sums`]): the march's n trapezoids of one
    /// substep each weigh every grid point by one substep's duration, so the revolution is the
    /// sums times that duration. It equals the march to round-off (a few ulps, the summation
    /// order), without building an instant or a segment's energies per point.
    pub fn from_rate_sums(c: &CycleConstants, sums: &Rates) -> RevolutionIntegral {
        let n = c.substeps;
        let dt = Grid::new(n).substep / c.operating_point.speed.abs();
        let energies = Energies {
            duration: n as f64 * dt,
            indicated_work: dt * sums.indicated_power,
            expansion_heat: dt * sums.heat_flow_expansion,
            compression_heat: dt * sums.heat_flow_compression,
            pressure_time: dt * sums.pressure,
            loss: sums.loss.map(|x| dt * x),
        };
        let exact = |sum| CompensatedSum {
            sum,
            compensation: 0.0,
        };
        RevolutionIntegral {
            input: exact(energies.input()),
            net_cooling: exact(energies.net_cooling()),
            energies,
        }
    }
}

/// One revolution at constant inputs from θ = 0 (speed ≠ 0): one rates-only pass over the grid.
pub(super) fn revolution_integral(model: &Model, c: &CycleConstants) -> RevolutionIntegral {
    RevolutionIntegral::from_rate_sums(c, &model.grid_rate_sums(c))
}

/// One revolution at constant inputs from θ = 0 on the grid: the library's cycle totals.
pub fn steady_cycle(model: &Model, c: &CycleConstants) -> (Energies, CycleAverages, Balance) {
    let total = if c.operating_point.speed != 0.0 {
        revolution_integral(model, c).energies
    } else {
        // At rest nothing turns: the constant rates over one second.
        let i = model.instant(c, 0.0);
        let mut e = Energies::default();
        e.add_trapezoid(&i, &i, 1.0);
        e
    };
    let (averages, balance) = balance::averages(&total, &model.parameters, &c.operating_point);
    (total, averages, balance)
}

pub(super) fn accumulate(total: &mut Energies, e: &Energies) {
    total.duration += e.duration;
    total.indicated_work += e.indicated_work;
    total.expansion_heat += e.expansion_heat;
    total.compression_heat += e.compression_heat;
    total.pressure_time += e.pressure_time;
    total.loss.add_scaled(&e.loss, 1.0);
}
