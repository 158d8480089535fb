//! Where the next bus-power solve's root is expected, from the last ones ([`RootTrend`]).
//!
//! During a cooldown the bus-power mode solves P(ω, T_cold) = demand at every change of the
//! cold end, and the root ω*(T_cold) is a smooth curve: Newton's interpolation through the last
//! few roots, extrapolated to the new T_cold, lands within ~1e-12 of the demand when T_cold
//! moves by 0.01 K a step; the solve then needs one evaluation (the check), or two with a
//! Newton step on the slope dP/dω extrapolated alike. Only where a solve starts: it ends at the
//! same tolerance from anywhere.

/// The roots kept: a cubic through the last four.
const ROOTS: usize = 4;

/// The last roots of solves at one demand, hot end and winding resistance (the caller starts
/// a new trend when one of those changes) and the slopes they measured.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RootTrend {
    /// (T_cold \[K\], ω* [rad/s]), oldest first, distinct T_cold; `count` of them.
    roots: [(f64, f64); ROOTS],
    count: usize,
    /// (T_cold \[K\], dP/dω [W/(rad/s)]) of the last two slopes measured, oldest first.
    slopes: [(f64, f64); 2],
    slope_count: usize,
}

impl RootTrend {
    /// A root `root` [rad/s] at `t_cold` \[K\] (replacing one at the same T_cold).
    pub fn add_root(&mut self, t_cold: f64, root: f64) {
        add(&mut self.roots, &mut self.count, (t_cold, root));
    }

    /// A slope dP/dω `slope` [W/(rad/s)] measured at the root at `t_cold` \[K\].
    pub fn add_slope(&mut self, t_cold: f64, slope: f64) {
        add(&mut self.slopes, &mut self.slope_count, (t_cold, slope));
    }

    /// The root expected at `t_cold` \[K\] [rad/s]: Newton's interpolation through the roots
    /// (newest first), ω*₀ + f\[T₀,T₁\](T − T₀) + f\[T₀,T₁,T₂\](T − T₀)(T − T₁) + …, with its
    /// terms while each is smaller than the one before (the series converges; with roots close
    /// together the higher differences are round-off). None with fewer than two roots.
    pub fn root_at(&self, t_cold: f64) -> Option<f64> {
        let n = self.count;
        if n < 2 {
            return None;
        }
        // Newest first: the interpolation is centred on the latest root.
        let mut t = [0.0; ROOTS];
        let mut d = [0.0; ROOTS];
        for (k, &(tk, wk)) in self.roots[..n].iter().rev().enumerate() {
            (t[k], d[k]) = (tk, wk);
        }
        // The divided differences in place: d[k] = f[T₀, …, T_k].
        for j in 1..n {
            for k in (j..n).rev() {
                d[k] = (d[k] - d[k - 1]) / (t[k] - t[k - j]);
            }
        }
        let (mut root, mut product, mut previous) = (d[0], 1.0, f64::INFINITY);
        for k in 1..n {
            product *= t_cold - t[k - 1];
            let term = d[k] * product;
            // Also stops at a NaN term.
            if term.abs().partial_cmp(&previous.abs()) != Some(std::cmp::Ordering::Less) {
                break;
            }
            root += term;
            previous = term;
        }
        root.is_finite().then_some(root)
    }

    /// The slope expected at `t_cold` \[K\] [W/(rad/s)]: the last one moved along the secant of
    /// the last two; None before one was measured.
    pub fn slope_at(&self, t_cold: f64) -> Option<f64> {
        let [(t0, k0), (t1, k1)] = self.slopes;
        match self.slope_count {
            0 => None,
            1 => Some(k0),
            _ => Some(k1 + (k1 - k0) / (t1 - t0) * (t_cold - t1)).filter(|k| k.is_finite()),
        }
    }
}

/// `point` into the newest-last `points` (`count` of them), dropping one at the same abscissa
/// and the oldest when full.
fn add<const N: usize>(points: &mut [(f64, f64); N], count: &mut usize, point: (f64, f64)) {
    let mut n = 0;
    for k in 0..*count {
        if points[k].0 != point.0 {
            points[n] = points[k];
            n += 1;
        }
    }
    if n == N {
        points.copy_within(1.., 0);
        n -= 1;
    }
    points[n] = point;
    *count = n + 1;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cubic through four roots is found exactly (to round-off) at a fifth point, a line
    /// through two; one root predicts nothing; a root at the same T_cold replaces the earlier.
    #[test]
    fn newton_interpolation_extrapolates_the_roots() {
        let cubic = |t: f64| {
            200.0 + 1.8 * (t - 77.0) - 0.3 * (t - 77.0).powi(2) + 0.05 * (t - 77.0).powi(3)
        };
        let mut trend = RootTrend::default();
        trend.add_root(77.0, cubic(77.0));
        assert_eq!(trend.root_at(77.1), None);
        trend.add_root(77.01, cubic(77.01));
        let line = cubic(77.01) + (cubic(77.01) - cubic(77.0)) / 0.01 * 0.01;
        assert!((trend.root_at(77.02).unwrap() - line).abs() < 1e-10);
        for t in [77.02, 77.04, 77.03, 77.05] {
            trend.add_root(t, cubic(t));
        }
        for t in [77.06, 77.0, 76.9] {
            let w = trend.root_at(t).unwrap();
            assert!(
                (w / cubic(t) - 1.0).abs() < 1e-13,
                "{t}: {w} for {}",
                cubic(t)
            );
        }
        trend.add_root(77.05, 1.0);
        assert_eq!(trend.count, 4);
        assert_eq!(trend.roots[3], (77.05, 1.0));
    }

    /// The slope moves along the secant of the last two.
    #[test]
    fn the_slope_moves_along_its_secant() {
        let mut trend = RootTrend::default();
        assert_eq!(trend.slope_at(80.0), None);
        trend.add_slope(80.0, 0.01);
        assert_eq!(trend.slope_at(79.0), Some(0.01));
        trend.add_slope(79.0, 0.011);
        assert!((trend.slope_at(78.0).unwrap() - 0.012).abs() < 1e-15);
    }
}
