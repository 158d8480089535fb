//! The weighted fit and its statistics: standard errors, correlations, residuals, reduced χ².
//!
//! With weighted residuals rᵢ = (modelᵢ − yᵢ)/σᵢ and their Jacobian J at the optimum, the
//! covariance of the fitted values is C = (JᵀJ)⁻¹, times the reduced χ² = Σrᵢ²/(n − p) when the
//! data give no σ. A parameter that the data do not determine makes JᵀJ singular: it is found from
//! the eigenvectors of the column-normalised JᵀJ whose eigenvalue is below 1e-10 of the largest
//! (a singular-value ratio of 1e-5), named as undetermined, and left out of C.

use super::lm::{self, Bounds, Settings};
use super::Problem;
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use std::time::Instant;

/// Eigenvalue ratio of the normalised JᵀJ below which a direction is undetermined.
const UNDETERMINED: f64 = 1e-10;

/// One fitted parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Fitted {
    pub name: &'static str,
    pub start: f64,
    /// Fitted value (SI).
    pub value: f64,
    /// Standard error (SI); `None` when undetermined or without degrees of freedom.
    pub error: Option<f64>,
    pub low: f64,
    pub high: f64,
    /// The fit ended on a bound (its error is then a local one).
    pub at_bound: bool,
    /// The data do not determine it.
    pub undetermined: bool,
}

/// One measurement.
#[derive(Clone, Debug, PartialEq)]
pub struct Residual {
    /// Index into the problem's points.
    pub point: usize,
    /// Index into the problem's outputs.
    pub output: usize,
    pub measured: f64,
    pub model: f64,
    /// The σ the fit used (given, or the output's RMS).
    pub sigma: f64,
}

/// The result of a calibration.
#[derive(Clone, Debug)]
pub struct Calibration {
    pub fitted: Vec<Fitted>,
    /// Correlations of the determined parameters (NaN rows and columns for the others).
    pub correlation: DMatrix<f64>,
    pub residuals: Vec<Residual>,
    /// Σ rᵢ² with the σ the fit used.
    pub chi_square: f64,
    /// n − p, p counting the determined parameters.
    pub degrees_of_freedom: usize,
    /// Whether σ came from the data (otherwise errors are scaled by the reduced χ²).
    pub sigmas_given: bool,
    pub iterations: usize,
    pub evaluations: usize,
    pub converged: bool,
    pub reason: String,
    /// Wall time of the fit (s).
    pub seconds: f64,
}

impl Calibration {
    /// χ²/(n − p); NaN without degrees of freedom.
    pub fn reduced_chi_square(&self) -> f64 {
        if self.degrees_of_freedom == 0 {
            f64::NAN
        } else {
            self.chi_square / self.degrees_of_freedom as f64
        }
    }

    /// The names of the undetermined parameters.
    pub fn undetermined(&self) -> Vec<&'static str> {
        self.fitted
            .iter()
            .filter(|f| f.undetermined)
            .map(|f| f.name)
            .collect()
    }
}

/// Fits the problem's unknowns.
pub fn calibrate(problem: &Problem, settings: &Settings) -> Calibration {
    let clock = Instant::now();
    let measurements: Vec<(usize, usize)> = problem.measurements().collect();
    let sigma = problem.weights();
    let measured: Vec<f64> = measurements
        .iter()
        .map(|&(i, k)| problem.points[i].measured[k])
        .collect();
    let model = |x: &[f64]| -> Option<Vec<f64>> {
        let m = problem.model(x).ok()?;
        Some(measurements.iter().map(|&(i, k)| m[i][k]).collect())
    };
    let residuals = |x: &DVector<f64>| {
        let m = model(x.as_slice())?;
        Some(DVector::from_iterator(
            m.len(),
            m.iter()
                .zip(&measured)
                .zip(&sigma)
                .map(|((m, y), s)| (m - y) / s),
        ))
    };
    let start = DVector::from_vec(problem.start());
    let bounds = Bounds {
        low: DVector::from_iterator(start.len(), problem.unknowns.iter().map(|u| u.low)),
        high: DVector::from_iterator(start.len(), problem.unknowns.iter().map(|u| u.high)),
    };
    let solution = lm::minimise(residuals, &start, &bounds, settings);
    let chi_square = solution.residuals.norm_squared();
    let p = start.len();
    let n = measured.len();
    let (undetermined, covariance) = covariance(&solution.jacobian);
    // An undetermined parameter takes no degree of freedom from the data.
    let determined = undetermined.iter().filter(|u| !**u).count();
    let degrees_of_freedom = n.saturating_sub(determined);
    let sigmas_given = problem.has_sigmas();
    let scale = if sigmas_given {
        1.0
    } else if degrees_of_freedom > 0 {
        chi_square / degrees_of_freedom as f64
    } else {
        f64::NAN
    };
    let at_optimum = model(solution.x.as_slice()).unwrap_or_else(|| vec![f64::NAN; n]);
    let fitted = problem
        .unknowns
        .iter()
        .enumerate()
        .map(|(j, u)| {
            let value = solution.x[j];
            let variance = covariance[(j, j)] * scale;
            Fitted {
                name: u.variable.name,
                start: start[j],
                value,
                error: (!undetermined[j] && variance.is_finite()).then(|| variance.sqrt()),
                low: u.low,
                high: u.high,
                at_bound: value <= u.low || value >= u.high,
                undetermined: undetermined[j],
            }
        })
        .collect();
    let correlation = DMatrix::from_fn(p, p, |a, b| {
        covariance[(a, b)] / (covariance[(a, a)] * covariance[(b, b)]).sqrt()
    });
    Calibration {
        fitted,
        correlation,
        residuals: measurements
            .iter()
            .enumerate()
            .map(|(m, &(point, output))| Residual {
                point,
                output,
                measured: measured[m],
                model: at_optimum[m],
                sigma: sigma[m],
            })
            .collect(),
        chi_square,
        degrees_of_freedom,
        sigmas_given,
        iterations: solution.iterations,
        evaluations: solution.evaluations,
        converged: solution.converged,
        reason: solution.reason,
        seconds: clock.elapsed().as_secs_f64(),
    }
}

/// Which unknowns are undetermined, and (JᵀJ)⁻¹ of the others (NaN for the undetermined).
fn covariance(j: &DMatrix<f64>) -> (Vec<bool>, DMatrix<f64>) {
    let p = j.ncols();
    let norms: Vec<f64> = (0..p).map(|k| j.column(k).norm()).collect();
    let mut undetermined: Vec<bool> = norms.iter().map(|n| *n == 0.0 || n.is_nan()).collect();
    // Near-singular directions of the normalised JᵀJ among the columns that have an effect.
    let live: Vec<usize> = (0..p).filter(|&k| !undetermined[k]).collect();
    if !live.is_empty() {
        let jn = DMatrix::from_fn(j.nrows(), live.len(), |r, c| {
            j[(r, live[c])] / norms[live[c]]
        });
        let eigen = SymmetricEigen::new(jn.transpose() * &jn);
        let largest = eigen.eigenvalues.max();
        for (e, value) in eigen.eigenvalues.iter().enumerate() {
            if *value < UNDETERMINED * largest {
                let v = eigen.eigenvectors.column(e);
                let big = v.amax();
                for (c, &k) in live.iter().enumerate() {
                    if v[c].abs() > 0.3 * big {
                        undetermined[k] = true;
                    }
                }
            }
        }
    }
    let kept: Vec<usize> = (0..p).filter(|&k| !undetermined[k]).collect();
    let mut covariance = DMatrix::from_element(p, p, f64::NAN);
    if !kept.is_empty() {
        let jk = DMatrix::from_fn(j.nrows(), kept.len(), |r, c| j[(r, kept[c])]);
        if let Some(inverse) = (jk.transpose() * &jk).try_inverse() {
            for (a, &ka) in kept.iter().enumerate() {
                for (b, &kb) in kept.iter().enumerate() {
                    covariance[(ka, kb)] = inverse[(a, b)];
                }
            }
        }
    }
    (undetermined, covariance)
}
