//! Levenberg–Marquardt least squares with box bounds (nalgebra), for any residual function.
//!
//! Minimises S(x) = Σ rᵢ(x)² over LOW ≤ x ≤ HIGH. Each step solves
//! (JᵀJ + λ diag(JᵀJ)) δ = −Jᵀr and projects x + δ onto the box; λ falls after a step that lowers
//! S and rises after one that does not (Marquardt 1963). The unknowns are scaled by their start
//! values so that all are of order one. The Jacobian is taken by finite differences of the model
//! (forward or central); a step is turned inwards at a bound. An unknown on a bound that the
//! descent pushes outwards is held there for the step, so that the others still converge.

use nalgebra::{DMatrix, DVector};

/// How the Jacobian is formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Jacobian {
    /// (r(x + h) − r(x)) / h, h = 1e-7 |x|: one evaluation per unknown.
    Forward,
    /// (r(x + h) − r(x − h)) / 2h, h = 1e-5 |x|: two evaluations per unknown.
    Central,
}

impl Jacobian {
    /// `forward` or `central`.
    pub fn from_name(name: &str) -> Option<Jacobian> {
        match name {
            "forward" => Some(Jacobian::Forward),
            "central" => Some(Jacobian::Central),
            _ => None,
        }
    }
}

/// Settings of a fit.
#[derive(Clone, Copy, Debug)]
pub struct Settings {
    pub jacobian: Jacobian,
    /// Most iterations before the fit is declared not converged.
    pub max_iterations: usize,
    /// Converged when S falls by less than this fraction in an accepted step, or a step moves no
    /// scaled unknown by more than this.
    pub tolerance: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            jacobian: Jacobian::Forward,
            max_iterations: 200,
            tolerance: 1e-10,
        }
    }
}

/// Where a fit ended.
#[derive(Clone, Debug)]
pub struct Solution {
    /// The unknowns at the end.
    pub x: DVector<f64>,
    /// The residuals there.
    pub residuals: DVector<f64>,
    /// Their Jacobian ∂r/∂x there.
    pub jacobian: DMatrix<f64>,
    /// Accepted and rejected steps taken.
    pub iterations: usize,
    /// Residual evaluations (one per operating point set, Jacobian columns included).
    pub evaluations: usize,
    /// Whether the tolerance was met within `max_iterations`.
    pub converged: bool,
    /// Why the iteration stopped.
    pub reason: String,
}

/// The box of the unknowns (infinite where unbounded).
#[derive(Clone, Debug)]
pub struct Bounds {
    pub low: DVector<f64>,
    pub high: DVector<f64>,
}

impl Bounds {
    fn project(&self, x: &DVector<f64>) -> DVector<f64> {
        x.zip_zip_map(&self.low, &self.high, |v, lo, hi| v.max(lo).min(hi))
    }
}

/// Minimises Σ r(x)² from `start` within `bounds`. `residuals` returns `None` where the model
/// refuses x; such a step is rejected as if it raised S.
pub fn minimise<F>(residuals: F, start: &DVector<f64>, bounds: &Bounds, s: &Settings) -> Solution
where
    F: Fn(&DVector<f64>) -> Option<DVector<f64>>,
{
    let scale = start.map(|v| if v != 0.0 { v.abs() } else { 1.0 });
    let mut evaluations = 0;
    let mut eval = |x: &DVector<f64>| {
        evaluations += 1;
        residuals(x)
    };
    let mut x = bounds.project(start);
    let Some(mut r) = eval(&x) else {
        return Solution {
            jacobian: DMatrix::zeros(0, x.len()),
            residuals: DVector::zeros(0),
            x,
            iterations: 0,
            evaluations,
            converged: false,
            reason: "the model refuses the start values".into(),
        };
    };
    let mut jac = jacobian(&mut eval, &x, &r, &scale, bounds, s.jacobian);
    let mut lambda = 1e-3;
    let mut iterations = 0;
    let mut cost = r.norm_squared();
    let (converged, reason) = loop {
        if iterations >= s.max_iterations {
            break (
                false,
                format!("{} iterations without convergence", iterations),
            );
        }
        let Some(ref j) = jac else {
            break (false, "the model refuses a finite-difference step".into());
        };
        iterations += 1;
        // In scaled unknowns u = x / scale: J_u = J diag(scale).
        let ju = j * DMatrix::from_diagonal(&scale);
        let normal = ju.transpose() * &ju;
        let gradient = ju.transpose() * &r;
        if gradient.amax() <= 1e-300 {
            break (true, "zero gradient".into());
        }
        // Unknowns on a bound that the descent pushes outwards stay there this step (active set).
        let free: Vec<usize> = (0..x.len())
            .filter(|&k| {
                let pinned_low = x[k] <= bounds.low[k] && gradient[k] > 0.0;
                let pinned_high = x[k] >= bounds.high[k] && gradient[k] < 0.0;
                !(pinned_low || pinned_high)
            })
            .collect();
        if free.is_empty() {
            break (true, "every unknown held on a bound".into());
        }
        let normal = normal.select_rows(&free).select_columns(&free);
        let gradient = DVector::from_iterator(free.len(), free.iter().map(|&k| gradient[k]));
        let floor = normal.diagonal().max() * 1e-12;
        let diag = normal.diagonal().map(|d| d.max(floor));
        let damped = &normal + DMatrix::from_diagonal(&(diag * lambda));
        let Some(reduced) = damped.cholesky().map(|c| c.solve(&(-&gradient))) else {
            lambda *= 10.0;
            continue;
        };
        let mut step = DVector::zeros(x.len());
        for (c, &k) in free.iter().enumerate() {
            step[k] = reduced[c];
        }
        let candidate = bounds.project(&(&x + step.component_mul(&scale)));
        let moved = (&candidate - &x).component_div(&scale).amax();
        match eval(&candidate).filter(|rc| rc.norm_squared() < cost) {
            Some(rc) => {
                let new_cost = rc.norm_squared();
                let fall = (cost - new_cost) / cost.max(1e-300);
                x = candidate;
                r = rc;
                cost = new_cost;
                lambda = (lambda / 3.0).max(1e-12);
                jac = jacobian(&mut eval, &x, &r, &scale, bounds, s.jacobian);
                if fall < s.tolerance || moved < s.tolerance {
                    break (true, "converged".into());
                }
            }
            None => {
                if moved < s.tolerance {
                    break (true, "no smaller step lowers the sum of squares".into());
                }
                lambda *= 4.0;
                if lambda > 1e16 {
                    break (false, "the damping grew without a better point".into());
                }
            }
        }
    };
    let jacobian = jac.unwrap_or_else(|| DMatrix::zeros(r.len(), x.len()));
    Solution {
        x,
        residuals: r,
        jacobian,
        iterations,
        evaluations,
        converged,
        reason,
    }
}

/// ∂r/∂x by finite differences; `None` where the model refuses a step.
fn jacobian<F>(
    eval: &mut F,
    x: &DVector<f64>,
    r: &DVector<f64>,
    scale: &DVector<f64>,
    bounds: &Bounds,
    kind: Jacobian,
) -> Option<DMatrix<f64>>
where
    F: FnMut(&DVector<f64>) -> Option<DVector<f64>>,
{
    let mut j = DMatrix::zeros(r.len(), x.len());
    for k in 0..x.len() {
        let relative = match kind {
            Jacobian::Forward => 1e-7,
            Jacobian::Central => 1e-5,
        };
        let h = relative * x[k].abs().max(scale[k]);
        let shifted = |d: f64| {
            let mut xs = x.clone();
            xs[k] += d;
            xs
        };
        let column = match kind {
            Jacobian::Central if x[k] - h >= bounds.low[k] && x[k] + h <= bounds.high[k] => {
                (eval(&shifted(h))? - eval(&shifted(-h))?) / (2.0 * h)
            }
            _ => {
                // Forward, turned inwards at the upper bound.
                let h = if x[k] + h > bounds.high[k] { -h } else { h };
                (eval(&shifted(h))? - r) / h
            }
        };
        j.set_column(k, &column);
    }
    Some(j)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An exponential decay y = a exp(−b t) is recovered from exact data.
    #[test]
    fn fits_an_exponential() {
        let t: Vec<f64> = (0..10).map(|k| k as f64 * 0.3).collect();
        let y: Vec<f64> = t.iter().map(|t| 2.5 * (-1.3 * t).exp()).collect();
        let f = |x: &DVector<f64>| {
            Some(DVector::from_iterator(
                t.len(),
                t.iter().zip(&y).map(|(t, y)| x[0] * (-x[1] * t).exp() - y),
            ))
        };
        let bounds = Bounds {
            low: DVector::from_vec(vec![0.0, 0.0]),
            high: DVector::from_vec(vec![10.0, 10.0]),
        };
        for kind in [Jacobian::Forward, Jacobian::Central] {
            let s = Settings {
                jacobian: kind,
                ..Settings::default()
            };
            let sol = minimise(f, &DVector::from_vec(vec![1.0, 0.5]), &bounds, &s);
            assert!(sol.converged, "{}", sol.reason);
            assert!((sol.x[0] - 2.5).abs() < 1e-6 && (sol.x[1] - 1.3).abs() < 1e-6);
        }
    }

    /// A bound that excludes the unconstrained optimum holds the fit on it.
    #[test]
    fn respects_the_bounds() {
        let f = |x: &DVector<f64>| Some(DVector::from_vec(vec![x[0] - 3.0, 0.1 * (x[0] - 3.0)]));
        let bounds = Bounds {
            low: DVector::from_vec(vec![0.0]),
            high: DVector::from_vec(vec![2.0]),
        };
        let sol = minimise(
            f,
            &DVector::from_vec(vec![1.0]),
            &bounds,
            &Settings::default(),
        );
        assert_eq!(sol.x[0], 2.0);
    }
}
