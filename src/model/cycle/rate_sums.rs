//! The sums of the time-resolved integrands over the crank-angle grid (what a steady revolution
//! and the efficiency-mode friction, eq. 25', are made of), over chunks of the grid, two points
//! at a time ([`Pair`]) in one software-pipelined loop per count of tube bundles, without a
//! branch at a point: the division, the bundles' square roots and the sums' additions of
//! successive pairs overlap ([`Model::chunk_sums`]). Each point's values are those of the
//! instantaneous equations ([`Model::instant_on_grid`]) bit for bit, and each sum adds them in
//! grid order.

use super::flows::Flows;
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
            sums: [0.0; TUBES],
            tube_sums: [0.0; N],
        };
        let lanes = bundles.map(|(bundle, rt, t)| (bundle.lanes(), Pair::splat(rt), t));
        let pairs = self.grid_pairs.chunks(CHUNK / 2);
        for (chunk, volumes) in self.grid.chunks(CHUNK).zip(pairs) {
            let before = st.tube_sums;
            let margin = self.chunk_sums(c, volumes, chunk.len().min(CHUNK), &mut st, &lanes);
            if !margin.all_positive() {
                // A flow too near Re = 2000 for the shortcut bounds: the bundles' sums of the
                // chunk again, by the exact decision.
                st.tube_sums = before;
                self.exact_tube_sums(c, chunk, &bundles, &mut st.tube_sums);
            }
        }
        // Bundles that are not there or not included: 0.
        let mut sums = [0.0; ROWS];
        sums[..TUBES].copy_from_slice(&st.sums);
        for ((_, _, t), sum) in bundles.iter().zip(st.tube_sums) {
            sums[TUBES + t] = sum;
        }
        sums
    }

    /// Adds the `n` points of a chunk, whose points two by two are `volumes`, to the sums of
    /// `st`; returns the smallest margin of the bundles' shortcut decisions
    /// ([`TubeFlow::power_pair`]). Two points at a time (an odd chunk's last point beside
    /// itself), in five stages a pair, each one pair behind the one before: the pressure; the
    /// flows and the rows before the bundles'; the bundles' first square roots; their second
    /// and the powers; the sums. Each stage's operations wait for no other's of the same
    /// iteration: the long chains of dependent operations (a division, two square roots, the
    /// additions of each sum) of successive pairs overlap.
    #[inline(always)]
    fn chunk_sums<const N: usize>(
        &self,
        c: &CycleConstants,
        volumes: &[Volumes<Pair>],
        n: usize,
        st: &mut Stages<N>,
        bundles: &[BundleLanes; N],
    ) -> Pair {
        let mut margin = Pair::splat(f64::INFINITY);
        for i in 0..n.div_ceil(2) + 4 {
            // The first point of the pair `behind` pairs behind this iteration's first.
            let j = |behind: usize| i.wrapping_sub(behind).wrapping_mul(2);
            if j(4) < n {
                st.add(j(4), n);
            }
            if j(3) < n {
                margin = margin.min(st.powers(bundles, j(3)));
            }
            if j(2) < n {
                st.roots(j(2));
            }
            if j(1) < n {
                let v = &volumes[j(1) / 2];
                let f = self.flows_at_pressure(c, v, st.pressure_at(j(1)));
                st.store_rows(j(1), &self.point_rows(c, v, &f), bundles, &f);
            }
            if j(0) < n {
                let p = self.pressure(c, &volumes[j(0) / 2]);
                for (row, value) in st.pressure.iter_mut().zip(p) {
                    store(row, j(0), value);
                }
            }
        }
        margin
    }

    /// Adds the bundles' powers at the points of `chunk` to `sums`, in grid order, as the
    /// instants evaluate them ([`TubeFlow::power`], one point at a time).
    fn exact_tube_sums<const N: usize>(
        &self,
        c: &CycleConstants,
        chunk: &[Volumes],
        bundles: &[Bundle; N],
        sums: &mut [f64; N],
    ) {
        for v in chunk {
            let f = self.flows(c, v);
            let tubes = f.tubes();
            for ((bundle, rt, t), sum) in bundles.iter().zip(sums.iter_mut()) {
                *sum += bundle.drop_and_power(tubes[*t], rt * f.inverse_pressure).1;
            }
        }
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
    /// The sums so far of the rows before the bundles' and of the bundles'.
    sums: [f64; TUBES],
    tube_sums: [f64; N],
}

impl<const N: usize> Stages<N> {
    #[inline(always)]
    fn pressure_at(&self, j: usize) -> [Pair; 3] {
        self.pressure.each_ref().map(|row| load(row, j))
    }

    /// Adds the rows at points `j` and `j + 1` (< `n`) to the sums, in grid order, side by side
    /// (independent chains of additions).
    #[inline(always)]
    fn add(&mut self, j: usize, n: usize) {
        for k in j..(j + 2).min(n) {
            for (sum, row) in self.sums.iter_mut().zip(&self.rows) {
                *sum += row[k];
            }
            for (sum, row) in self.tube_sums.iter_mut().zip(&self.tube_rows) {
                *sum += row[k];
            }
        }
    }

    /// The rows `rows` and the bundles' flows of `f` at points `j`, `j + 1`.
    #[inline(always)]
    fn store_rows(
        &mut self,
        j: usize,
        rows: &[Pair; TUBES],
        bundles: &[BundleLanes; N],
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    /// The exact decision's bundle sums, what a chunk with an undecided flow falls back to, are
    /// the pipeline's bit for bit where the shortcut bounds decide every point (the same values
    /// in grid order): at both machines' operating points, T_cold across the cryocooler range.
    #[test]
    fn the_exact_bundle_sums_are_the_pipelines() {
        let mut bundles_seen = 0;
        for ssv in [presets::PPG102_SSV, presets::OMEGA_SSV] {
            let preset = presets::parse(ssv).unwrap();
            let model = Model::new(preset.parameters).unwrap();
            for t_cold in [40.0, 80.0, 150.0] {
                let op = Inputs {
                    T_cold: t_cold,
                    ..preset.inputs
                };
                let c = model.cycle_constants(op).unwrap();
                let sums = model.resolved_rate_sums(&c);
                for (t, tube) in model.tubes(&c).into_iter().enumerate() {
                    let Some((bundle, rt)) = tube else { continue };
                    let mut exact = [0.0];
                    for chunk in model.grid.chunks(CHUNK) {
                        model.exact_tube_sums(&c, chunk, &[(bundle, rt, t)], &mut exact);
                    }
                    let pipeline = sums.loss[TUBE_LOSSES[t]];
                    assert_eq!(exact[0].to_bits(), pipeline.to_bits(), "{t_cold} K: {t}");
                    bundles_seen += 1;
                }
            }
        }
        // The PPG-102's cooler and freezer, OMEGA's bundles.
        assert!(bundles_seen >= 6, "{bundles_seen}");
    }
}
