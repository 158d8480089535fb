//! The sums of the time-resolved integrands over the crank-angle grid (what a steady revolution
//! and the efficiency-mode friction, eq. 25', are made of), over chunks of the grid: first every
//! integrand of each point, two points at a time ([`Pair`]) in one loop without branches, in
//! which the tube bundles' square roots overlap the rest; then every sum at once, in grid
//! order. Each point's values are those of the instantaneous equations
//! ([`Model::instant_on_grid`]) bit for bit, and each sum adds them in grid order.

use super::*;
use crate::model::losses::tube_flow::TubeLanes;

/// Grid points per chunk: the chunk's values live on the stack, in the L1 cache.
const CHUNK: usize = 64;

/// The summed integrands, one row of a chunk each: the pressure, the heat flows, the indicated
/// power, the time-resolved losses of [`PointLosses`] and the tube bundles' (in the order of
/// [`TUBE_LOSSES`]).
const PRESSURE: usize = 0;
const HEAT_FLOW_EXPANSION: usize = 1;
const HEAT_FLOW_COMPRESSION: usize = 2;
const INDICATED_POWER: usize = 3;
const REGENERATOR_FLOW: usize = 4;
const REGENERATOR_THERMAL: usize = 5;
const FINITE_SPEED: usize = 6;
const TUBES: usize = 7;
const ROWS: usize = TUBES + TUBE_LOSSES.len();

/// A bundle whose loss is evaluated: its constants, r T of its space [J/kg] and its index in
/// [`TUBE_LOSSES`].
type Bundle<'a> = (&'a TubeFlow, f64, usize);

/// A [`Bundle`] for the lane pairs: its constants and r T in both lanes.
type BundleLanes = (TubeLanes, Pair, usize);

impl Model {
    /// [`Model::grid_rate_sums`] without the constant loss rates (those sums are 0).
    pub(super) fn resolved_rate_sums(&self, c: &CycleConstants) -> Rates {
        let mut resolved = *c;
        resolved.constant_loss = LossSet::default();
        let c = &resolved;
        // The bundles that are there and whose loss is included, a loop for each count: no
        // branch at a point.
        let mut bundles = [None; 3];
        let mut count = 0;
        for (t, tube) in self.tubes(c).into_iter().enumerate() {
            if let Some((bundle, rt)) = tube {
                bundles[count] = Some((bundle, rt, t));
                count += 1;
            }
        }
        let pick = |i: usize| bundles[i].expect("counted");
        let sums = match count {
            0 => self.sums_with::<0>(c, []),
            1 => self.sums_with(c, [pick(0)]),
            2 => self.sums_with(c, [pick(0), pick(1)]),
            _ => self.sums_with(c, [pick(0), pick(1), pick(2)]),
        };
        let mut sum = Rates {
            pressure: sums[PRESSURE],
            heat_flow_expansion: sums[HEAT_FLOW_EXPANSION],
            heat_flow_compression: sums[HEAT_FLOW_COMPRESSION],
            indicated_power: sums[INDICATED_POWER],
            ..Rates::default()
        };
        sum.loss[Loss::RegeneratorFlow] = sums[REGENERATOR_FLOW];
        sum.loss[Loss::RegeneratorThermal] = sums[REGENERATOR_THERMAL];
        sum.loss[Loss::FiniteSpeed] = sums[FINITE_SPEED];
        for (t, which) in TUBE_LOSSES.into_iter().enumerate() {
            sum.loss[which] = sums[TUBES + t];
        }
        sum
    }

    /// The sums of every row with the `N` bundles `bundles` (the others' sums 0).
    fn sums_with<const N: usize>(&self, c: &CycleConstants, bundles: [Bundle; N]) -> [f64; ROWS] {
        let mut st = Stages::<N> {
            pressure: [[0.0; CHUNK + 1]; 3],
            rows: [[0.0; CHUNK + 1]; TUBES],
            tube_flows: [[0.0; CHUNK + 1]; N],
            roots: [[0.0; CHUNK + 1]; N],
            tube_rows: [[0.0; CHUNK + 1]; N],
        };
        let (mut sums, mut tube_sums) = ([0.0; TUBES], [0.0; N]);
        let lanes = bundles.map(|(bundle, rt, t)| (bundle.lanes(), Pair::splat(rt), t));
        for (chunk, volumes) in self
            .grid
            .chunks(CHUNK)
            .zip(self.grid_pairs.chunks(CHUNK / 2))
        {
            let n = chunk.len().min(CHUNK);
            // Two points at a time (an odd chunk's last point beside itself), in four stages a
            // pair, each one pair behind the one before: the pressure; the flows and the rows
            // before the bundles'; the bundles' first square roots; their second and the
            // powers. Each stage's operations wait for no other's of the same iteration: the
            // long chains of dependent operations (a division, two square roots) of successive
            // pairs overlap.
            let pairs = n.div_ceil(2);
            let mut margin = Pair::splat(f64::INFINITY);
            for i in 0..pairs + 3 {
                let j = |behind: usize| i.wrapping_sub(behind).wrapping_mul(2);
                if j(3) < n {
                    margin = margin.min(st.powers(&lanes, j(3)));
                }
                if j(2) < n {
                    st.roots(j(2));
                }
                if j(1) < n {
                    let v = &volumes[j(1) / 2];
                    let f = self.flows_at_pressure(c, v, st.pressure_at(j(1)));
                    st.store_rows(j(1), &self.point_rows(c, v, &f), &bundles, &f);
                }
                if j(0) < n {
                    let p = self.pressure(c, &volumes[j(0) / 2]);
                    for (row, value) in st.pressure.iter_mut().zip(p) {
                        store(row, j(0), value);
                    }
                }
            }
            if !margin.all_positive() {
                // A flow too near Re = 2000 for the shortcut bounds: the exact decision.
                for (k, v) in chunk.iter().enumerate() {
                    let f = self.flows(c, v);
                    let tubes = f.tubes();
                    for ((bundle, rt, t), row) in bundles.iter().zip(&mut st.tube_rows) {
                        row[k] = bundle.drop_and_power(tubes[*t], rt * f.inverse_pressure).1;
                    }
                }
            }
            // Every sum in grid order, side by side (independent chains of additions).
            for j in 0..n {
                for (sum, row) in sums.iter_mut().zip(&st.rows) {
                    *sum += row[j];
                }
                for (sum, row) in tube_sums.iter_mut().zip(&st.tube_rows) {
                    *sum += row[j];
                }
            }
        }
        // Bundles that are not there or not included: 0.
        let mut all_sums = [0.0; ROWS];
        all_sums[..TUBES].copy_from_slice(&sums);
        for ((_, _, t), sum) in bundles.iter().zip(tube_sums) {
            all_sums[TUBES + t] = sum;
        }
        all_sums
    }

    /// The values at two points of the rows before the tube bundles' as
    /// [`Model::instant_on_grid`] evaluates them, from their flows `f` (0 where that loss's
    /// rate is constant).
    #[inline(always)]
    fn point_rows(&self, c: &CycleConstants, v: &Volumes<Pair>, f: &Flows<Pair>) -> [Pair; TUBES] {
        let loss = self.point_losses(c, v, f);
        let omega = c.operating_point.speed;
        let heat_flow_expansion = f.pressure * omega * v.d_expansion;
        let heat_flow_compression = f.pressure * omega * v.d_compression;
        let zero = Pair::splat(0.0);
        let mut rows = [zero; TUBES];
        rows[PRESSURE] = f.pressure;
        rows[HEAT_FLOW_EXPANSION] = heat_flow_expansion;
        rows[HEAT_FLOW_COMPRESSION] = heat_flow_compression;
        rows[INDICATED_POWER] = -(heat_flow_expansion + heat_flow_compression);
        rows[REGENERATOR_FLOW] = loss.regenerator_flow.unwrap_or(zero);
        rows[REGENERATOR_THERMAL] = loss.regenerator_thermal;
        rows[FINITE_SPEED] = loss.finite_speed.unwrap_or(zero);
        rows
    }
}

/// Lane 0 and lane 1 of `x` into columns `j`, `j + 1` of `row`.
#[inline(always)]
fn store(row: &mut [f64; CHUNK + 1], j: usize, x: Pair) {
    row[j..j + 2].copy_from_slice(&x.0);
}

/// Columns `j`, `j + 1` of `row`.
#[inline(always)]
fn load(row: &[f64; CHUNK + 1], j: usize) -> Pair {
    Pair([row[j], row[j + 1]])
}

/// A chunk's values of each stage, column k for its point k (one column more for the second
/// lane of an odd chunk's last pair).
struct Stages<const N: usize> {
    /// p, 1/p, dp/dθ.
    pressure: [[f64; CHUNK + 1]; 3],
    /// The rows before the bundles'.
    rows: [[f64; CHUNK + 1]; TUBES],
    /// Each bundle's flow, √|ṁ| and power.
    tube_flows: [[f64; CHUNK + 1]; N],
    roots: [[f64; CHUNK + 1]; N],
    tube_rows: [[f64; CHUNK + 1]; N],
}

impl<const N: usize> Stages<N> {
    #[inline(always)]
    fn pressure_at(&self, j: usize) -> [Pair; 3] {
        self.pressure.each_ref().map(|row| load(row, j))
    }

    /// The rows `rows` and the bundles' flows of `f` at points `j`, `j + 1`.
    #[inline(always)]
    fn store_rows(
        &mut self,
        j: usize,
        rows: &[Pair; TUBES],
        bundles: &[Bundle; N],
        f: &Flows<Pair>,
    ) {
        for (row, value) in self.rows.iter_mut().zip(rows) {
            store(row, j, *value);
        }
        let tubes = f.tubes();
        for ((_, _, t), row) in bundles.iter().zip(&mut self.tube_flows) {
            store(row, j, tubes[(*t).min(2)]);
        }
    }

    /// √|ṁ| of each bundle's flow at points `j`, `j + 1`.
    #[inline(always)]
    fn roots(&mut self, j: usize) {
        for (flows, roots) in self.tube_flows.iter().zip(&mut self.roots) {
            store(roots, j, load(flows, j).abs().sqrt());
        }
    }

    /// Each bundle's power at points `j`, `j + 1`; the smallest margin of the shortcut
    /// bounds' decisions ([`TubeFlow::power_pair`]).
    #[inline(always)]
    fn powers(&mut self, bundles: &[BundleLanes; N], j: usize) -> Pair {
        let inverse_pressure = load(&self.pressure[1], j);
        let mut margin = Pair::splat(f64::INFINITY);
        for (i, (bundle, rt, _)) in bundles.iter().enumerate() {
            let (flow, root) = (load(&self.tube_flows[i], j), load(&self.roots[i], j));
            let (power, decided) = bundle.power(flow, inverse_pressure * *rt, root);
            margin = margin.min(decided);
            store(&mut self.tube_rows[i], j, power);
        }
        margin
    }
}
