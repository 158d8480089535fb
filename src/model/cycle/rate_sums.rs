//! The sums of the time-resolved integrands over the crank-angle grid (what a steady revolution
//! and the efficiency-mode friction, eq. 25', are made of), over chunks of the grid: first every
//! integrand of each point, two points at a time ([`Pair`]) in one loop without branches, in
//! which the tube bundles' square roots overlap the rest; then every sum at once, in grid
//! order. Each point's values are those of the instantaneous equations
//! ([`Model::instant_on_grid`]) bit for bit, and each sum adds them in grid order.

use super::*;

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

/// A chunk's rows, one column more for the second lane of an odd chunk's last pair.
type Rows<const R: usize> = [[f64; CHUNK + 1]; R];

/// A bundle whose loss is evaluated: its flows, r T of its space [J/kg] and its index in
/// [`TUBE_LOSSES`].
type Bundle<'a> = (&'a TubeFlow, f64, usize);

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
        let mut rows: Rows<TUBES> = [[0.0; CHUNK + 1]; TUBES];
        let mut tube_rows: Rows<N> = [[0.0; CHUNK + 1]; N];
        let (mut sums, mut tube_sums) = ([0.0; TUBES], [0.0; N]);
        for chunk in self.grid.chunks(CHUNK) {
            let n = chunk.len();
            // Two points at a time; an odd chunk's last point beside itself. The bundles'
            // powers of a pair follow one pair later: they then do not wait for the pair's own
            // pressure and flows (a long chain of dependent operations), and their square
            // roots overlap the next pair's chain.
            let mut margin = Pair::splat(f64::INFINITY);
            let mut pending = ([Pair::default(); N], Pair::default());
            let mut j = 0;
            while j < n {
                let v = Volumes::pair(&chunk[j], &chunk[(j + 1).min(n - 1)]);
                let (f, point) = self.point_rows(c, &v);
                for (row, value) in rows.iter_mut().zip(&point) {
                    row[j..j + 2].copy_from_slice(&value.0);
                }
                if j >= 2 {
                    margin = margin.min(bundle_powers(&bundles, &mut tube_rows, j - 2, pending));
                }
                let tubes = f.tubes();
                pending = (bundles.map(|(_, _, t)| tubes[t.min(2)]), f.inverse_pressure);
                j += 2;
            }
            if n > 0 {
                let last = bundle_powers(&bundles, &mut tube_rows, (n - 1) & !1, pending);
                margin = margin.min(last);
            }
            if !margin.all_positive() {
                // A flow too near Re = 2000 for the shortcut bounds: the exact decision.
                for (k, v) in chunk.iter().enumerate() {
                    let f = self.flows(c, v);
                    let tubes = f.tubes();
                    for ((bundle, rt, t), row) in bundles.iter().zip(&mut tube_rows) {
                        row[k] = bundle.drop_and_power(tubes[*t], rt * f.inverse_pressure).1;
                    }
                }
            }
            // Every sum in grid order, side by side (independent chains of additions).
            for j in 0..n {
                for (sum, row) in sums.iter_mut().zip(&rows) {
                    *sum += row[j];
                }
                for (sum, row) in tube_sums.iter_mut().zip(&tube_rows) {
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

    /// The flows at two points, and their values of the rows before the tube bundles' as
    /// [`Model::instant_on_grid`] evaluates them (0 where that loss's rate is constant).
    #[inline(always)]
    fn point_rows(&self, c: &CycleConstants, v: &Volumes<Pair>) -> (Flows<Pair>, [Pair; TUBES]) {
        let f = self.flows(c, v);
        let loss = self.point_losses(c, v, &f);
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
        (f, rows)
    }
}

/// The powers of `bundles` at the pair of points `j`, `j + 1` whose bundle flows and 1/p are
/// `pending`, into `rows`; the smallest margin of the shortcut bounds' decisions
/// ([`TubeFlow::power_pair`]).
#[inline(always)]
fn bundle_powers<const N: usize>(
    bundles: &[Bundle; N],
    rows: &mut Rows<N>,
    j: usize,
    (flows, inverse_pressure): ([Pair; N], Pair),
) -> Pair {
    let mut margin = Pair::splat(f64::INFINITY);
    for (((bundle, rt, _), flow), row) in bundles.iter().zip(flows).zip(rows) {
        let (power, decided) = bundle.power_pair(flow, inverse_pressure * *rt);
        margin = margin.min(decided);
        row[j..j + 2].copy_from_slice(&power.0);
    }
    margin
}
