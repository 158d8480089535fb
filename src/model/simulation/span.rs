//! Partial revolutions in O(1): the march's trapezoids between grid points from running sums.
//!
//! Between two grid points a and b of one revolution, the march's trapezoids of one substep
//! Δt each add up to Δt (Σ_{k=a}^{b−1} r_k) + ½ Δt (r_b − r_a): the running sums of the
//! integrands over the grid give it at once, for the cycle's energies as for the drive's. Only
//! the segments from the step's ends to the grid are evaluated, as the march does. The same
//! trapezoids summed in another order: equal to the march to round-off (1e-12 relative,
//! tested with [`Simulation::set_revolution_cache`] off, which marches every segment). Where
//! the control instants of the regulating modes split a step into many short spans at one
//! operating point, each span then costs two segments instead of hundreds.

use super::electrical::DriveTable;
use super::march::{accumulate, instant_at, Grid, GridSums, RevolutionIntegral};
use super::shaft::ShaftPosition;
use super::{Energies, Instant, Simulation};
use crate::model::cycle::{CycleConstants, Rates};
use crate::model::drive::{Drive, DriveIntegrals, DrivePoint};
use crate::model::losses::{Loss, LossSet};
use crate::model::params::{Inputs, TimeResolution};

/// Spans with fewer grid points inside are marched (the sums' bookkeeping would not pay).
const MIN_GRID_POINTS: i64 = 8;

/// The most segments a span summed from the table evaluates (an upper bound: one span marched
/// below [`MIN_GRID_POINTS`] grid points, two end segments and the end's instant above).
pub(super) const SUMMED_SPAN_SEGMENTS: f64 = MIN_GRID_POINTS as f64 + 2.0;

/// The integrands at the grid points of one operating point and their running sums.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct SpanTable {
    operating_point: Inputs,
    /// r_k at the grid points k = 0..n.
    rates: Vec<Rates>,
    /// Σ_{j<k} r_j, k = 0..=n.
    sums: Vec<Rates>,
    /// The drive's points and running sums at the drive table's resistance.
    drive: Option<DriveSpans>,
}

#[derive(Clone, Debug, PartialEq)]
struct DriveSpans {
    resistance: f64,
    points: Vec<DrivePoint>,
    /// Σ_{j<k} of each point's integrands (in the fields of the same names; no duration).
    sums: Vec<DriveIntegrals>,
}

fn add(a: &Rates, b: &Rates) -> Rates {
    let mut loss = a.loss;
    loss.add_scaled(&b.loss, 1.0);
    Rates {
        pressure: a.pressure + b.pressure,
        heat_flow_expansion: a.heat_flow_expansion + b.heat_flow_expansion,
        heat_flow_compression: a.heat_flow_compression + b.heat_flow_compression,
        indicated_power: a.indicated_power + b.indicated_power,
        loss,
        buffer_power: a.buffer_power + b.buffer_power,
        shaft_torque: a.shaft_torque + b.shaft_torque,
    }
}

/// The integral of one quantity over grid phases a..b: Δt (S_b − S_a) + ½ Δt (r_b − r_a).
#[inline]
fn integral(sum_b: f64, sum_a: f64, r_b: f64, r_a: f64, dt: f64) -> f64 {
    dt * (sum_b - sum_a) + 0.5 * dt * (r_b - r_a)
}

impl SpanTable {
    /// The table of the integrands `rates` at the grid points of `c`.
    fn from_rates(c: &CycleConstants, rates: Vec<Rates>) -> SpanTable {
        let n = rates.len();
        let mut sums = Vec::with_capacity(n + 1);
        sums.push(Rates::default());
        for r in &rates {
            let next = add(sums.last().expect("one"), r);
            sums.push(next);
        }
        SpanTable {
            operating_point: c.operating_point,
            rates,
            sums,
            drive: None,
        }
    }

    /// The drive's points at the drive table `t`'s resistance (built when it changes).
    fn ensure_drive(&mut self, drive: &Drive, t: &DriveTable) {
        if matches!(&self.drive, Some(d) if d.resistance == t.resistance()) {
            return;
        }
        let points: Vec<DrivePoint> = self
            .rates
            .iter()
            .map(|r| t.point(drive, r.shaft_torque))
            .collect();
        let mut sums = Vec::with_capacity(points.len() + 1);
        let mut s = DriveIntegrals::default();
        sums.push(s);
        for p in &points {
            s.bus += p.bus_power;
            s.copper += p.loss.copper;
            s.core += p.loss.core;
            s.electronics += p.loss.electronics;
            s.charge += p.current;
            s.charge_squared += p.current * p.current;
            sums.push(s);
        }
        self.drive = Some(DriveSpans {
            resistance: t.resistance(),
            points,
            sums,
        });
    }

    /// The energies of the trapezoids from grid phase `a` to `b` (a < b ≤ n; phase n is the
    /// revolution's end, whose integrands are those of phase 0), `dt` \[s\] each.
    fn energies(&self, a: usize, b: usize, dt: f64) -> Energies {
        let n = self.rates.len();
        let (sa, sb) = (&self.sums[a], &self.sums[b]);
        let (ra, rb) = (&self.rates[a], &self.rates[b % n]);
        let f = |sb: f64, sa: f64, rb: f64, ra: f64| integral(sb, sa, rb, ra, dt);
        let mut loss = LossSet::default();
        for l in Loss::ALL {
            loss[l] = f(sb.loss[l], sa.loss[l], rb.loss[l], ra.loss[l]);
        }
        Energies {
            duration: (b - a) as f64 * dt,
            indicated_work: f(
                sb.indicated_power,
                sa.indicated_power,
                rb.indicated_power,
                ra.indicated_power,
            ),
            expansion_heat: f(
                sb.heat_flow_expansion,
                sa.heat_flow_expansion,
                rb.heat_flow_expansion,
                ra.heat_flow_expansion,
            ),
            compression_heat: f(
                sb.heat_flow_compression,
                sa.heat_flow_compression,
                rb.heat_flow_compression,
                ra.heat_flow_compression,
            ),
            pressure_time: f(sb.pressure, sa.pressure, rb.pressure, ra.pressure),
            loss,
            buffer_work: f(
                sb.buffer_power,
                sa.buffer_power,
                rb.buffer_power,
                ra.buffer_power,
            ),
        }
    }

    /// The drive's integrals over the same trapezoids (with a drive).
    fn drive_integrals(&self, a: usize, b: usize, dt: f64) -> Option<DriveIntegrals> {
        let d = self.drive.as_ref()?;
        let n = d.points.len();
        let (sa, sb) = (&d.sums[a], &d.sums[b]);
        let (pa, pb) = (&d.points[a], &d.points[b % n]);
        let f = |sb: f64, sa: f64, rb: f64, ra: f64| integral(sb, sa, rb, ra, dt);
        Some(DriveIntegrals {
            duration: (b - a) as f64 * dt,
            bus: f(sb.bus, sa.bus, pb.bus_power, pa.bus_power),
            copper: f(sb.copper, sa.copper, pb.loss.copper, pa.loss.copper),
            core: f(sb.core, sa.core, pb.loss.core, pa.loss.core),
            electronics: f(
                sb.electronics,
                sa.electronics,
                pb.loss.electronics,
                pa.loss.electronics,
            ),
            charge: f(sb.charge, sa.charge, pb.current, pa.current),
            charge_squared: f(
                sb.charge_squared,
                sa.charge_squared,
                pb.current * pb.current,
                pa.current * pa.current,
            ),
        })
    }
}

impl Simulation {
    /// The shaft turned from `from` to `to` at the inputs in force into the revolution and the
    /// totals: [`Simulation::span_from_sums`], or where that does not apply the march.
    pub(super) fn march_or_sum(
        &mut self,
        start: &Instant,
        from: ShaftPosition,
        to: ShaftPosition,
    ) -> Instant {
        match self.span_from_sums(start, from, to) {
            Some(end) => end,
            None => self.march_span(start, from, to),
        }
    }

    /// The march from `from` to `to` (forwards, turning forwards) with the grid points in
    /// between from the running sums, as [`Simulation::march_span`] leaves it; None when the
    /// span is short, turns backwards, or the revolution cache is off (everything marched).
    pub(super) fn span_from_sums(
        &mut self,
        start: &Instant,
        from: ShaftPosition,
        to: ShaftPosition,
    ) -> Option<Instant> {
        let n = self.constants.substeps;
        let omega = self.constants.operating_point.speed;
        let first = from.index + 1;
        let last = if to.on_grid() { to.index - 1 } else { to.index };
        // A span too short to pay for a new table (a pass over the grid) is marched; the
        // regulating modes end many spans at each operating point.
        let least = if self.has_span_table() || self.controlled() {
            MIN_GRID_POINTS
        } else {
            (n / 3) as i64
        };
        if !(self.use_revolution_cache && omega > 0.0 && to > from) || last - first < least {
            return None;
        }
        self.ensure_drive_table();
        self.ensure_span_table();
        let drive = self.state.parameters.drive;
        let table = self.span_table.as_ref().expect("built");
        let drive_table = self.drive_table.as_ref();
        let state = &mut self.state;
        let substep_time = Grid::new(n).substep / omega;
        let phase = |k: i64| ShaftPosition::grid(k).phase(n);
        // The drive at a grid point: the table's (the same point of the same drive table).
        let grid_point = |k: i64, t: &DriveTable| match &table.drive {
            Some(d) => d.points[phase(k)],
            None => t.point(&drive, table.rates[phase(k)].shaft_torque),
        };
        // From `from` to the first grid point: one trapezoid into the revolution, the totals
        // and the drive's, as the march's node.
        let dt_first = if from.on_grid() {
            substep_time
        } else {
            (1.0 - from.fraction) * substep_time
        };
        let (a, b) = (start.rates(), table.rates[phase(first)]);
        let e = Energies::trapezoid(&a, &b, dt_first);
        accumulate(&mut state.revolution, &e);
        state.add_totals(e.input() + e.buffer_work, e.net_cooling());
        if let Some(t) = drive_table {
            let (pa, pb) = (t.point(&drive, a.shaft_torque), grid_point(first, t));
            state.drive.add_segment(&pa, &pb, dt_first);
        }
        if phase(first) == 0 {
            state.close_revolution();
        }
        // The grid points between, a revolution's part at a time.
        let mut k = first;
        while k < last {
            let a = phase(k);
            let b = (a + (last - k) as usize).min(n);
            let e = table.energies(a, b, substep_time);
            accumulate(&mut state.revolution, &e);
            state.add_totals(e.input() + e.buffer_work, e.net_cooling());
            if let Some(d) = table.drive_integrals(a, b, substep_time) {
                state.drive.add_part(&d);
            }
            if b == n {
                state.close_revolution();
            }
            k += (b - a) as i64;
        }
        // From the last grid point to `to`.
        let dt_last = if to.on_grid() {
            substep_time
        } else {
            ShaftPosition::grid(last).substeps_to(to).abs() * substep_time
        };
        let last_drive = drive_table.map(|t| grid_point(last, t));
        let last_rates = table.rates[phase(last)];
        let end = instant_at(&self.model, &self.constants, to);
        let state = &mut self.state;
        let e = Energies::trapezoid(&last_rates, &end.rates(), dt_last);
        accumulate(&mut state.revolution, &e);
        state.add_totals(e.input() + e.buffer_work, e.net_cooling());
        if let (Some(t), Some(pa)) = (self.drive_table.as_ref(), last_drive) {
            state
                .drive
                .add_segment(&pa, &t.point(&drive, end.shaft_torque), dt_last);
        }
        if to.on_boundary(n) {
            state.close_revolution();
        }
        Some(end)
    }

    /// Whether the spans of a step at `inputs` in `crank_angle` will be summed from a span
    /// table (the regulating modes build one with each operating point's drive table; otherwise
    /// only the one in force counts), so that each costs at most [`SUMMED_SPAN_SEGMENTS`].
    pub(super) fn spans_summed(&self, inputs: &Inputs) -> bool {
        let kept = self.has_span_table() && inputs.same_operating_point(&self.state.inputs);
        self.use_revolution_cache && inputs.speed > 0.0 && (self.controlled() || kept)
    }

    /// Whether the span table is for the constants in force.
    fn has_span_table(&self) -> bool {
        let op = self.constants.operating_point;
        matches!(&self.span_table, Some(t) if t.operating_point.same_operating_point(&op))
    }

    /// The span table at the constants in force, with the drive's points at the drive table's;
    /// its integrands those the bus-power solve evaluated at this operating point when it kept
    /// them (the same grid points at the same constants: bit for bit), else a pass over the grid.
    pub(super) fn ensure_span_table(&mut self) {
        if !self.has_span_table() {
            let revolution = self.lacks_revolution();
            let (model, c) = (&self.model, &self.constants);
            let mut sums = GridSums::default();
            let rates = match self.regulation.take_rates(&c.operating_point) {
                Some(rates) => {
                    if revolution {
                        rates.iter().for_each(|r| sums.add(r, &c.constant_loss));
                    }
                    rates
                }
                None => (0..c.substeps)
                    .map(|k| {
                        let r = model.rates_on_grid(c, k);
                        if revolution {
                            sums.add(&r, &c.constant_loss);
                        }
                        r
                    })
                    .collect(),
            };
            self.keep_pass(Some(rates), revolution.then_some(sums));
        }
        if let (Some(s), Some(t)) = (self.span_table.as_mut(), self.drive_table.as_ref()) {
            s.ensure_drive(&self.state.parameters.drive, t);
        }
    }
}

impl Simulation {
    /// A new drive table at the constants in force and `resistance` \[Ω\], with what else the
    /// same pass over the grid gives and the operating point still lacks: the revolution cache
    /// (from the [`GridSums`], bit for bit what the cache builds itself) and, in a regulating
    /// mode in `crank_angle`, the span table.
    pub(super) fn drive_table_in_one_pass(&mut self, resistance: f64) -> DriveTable {
        // The regulating modes end spans at every control instant: they need the table.
        let crank_angle = self.state.parameters.time_resolution == TimeResolution::CrankAngle;
        let spans = crank_angle && self.controlled() && !self.has_span_table();
        let revolution = self.lacks_revolution();
        let constant = self.constants.constant_loss;
        let (mut sums, mut rates) = (GridSums::default(), Vec::new());
        let table = DriveTable::with_rate_sums(&self.model, &self.constants, resistance, |r| {
            if revolution {
                sums.add(r, &constant);
            }
            if spans {
                rates.push(*r);
            }
        });
        self.keep_pass(spans.then_some(rates), revolution.then_some(sums));
        table
    }

    /// Whether the revolution cache is missing at a speed that has one.
    fn lacks_revolution(&self) -> bool {
        self.revolution_cache.is_none() && self.constants.operating_point.speed != 0.0
    }

    /// What a pass over the grid gave: the span table's integrands, the revolution's sums.
    fn keep_pass(&mut self, rates: Option<Vec<Rates>>, sums: Option<GridSums>) {
        let c = &self.constants;
        if let Some(s) = sums {
            let total = s.finish(&c.constant_loss, c.substeps);
            self.revolution_cache = Some(RevolutionIntegral::from_rate_sums(c, &total));
        }
        if let Some(r) = rates {
            self.span_table = Some(SpanTable::from_rates(c, r));
        }
    }
}
