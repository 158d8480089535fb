//! Calibration: weighted least squares of any real parameters of the model, named by their FMU
//! variable names, against measured operating points (feature `calibration`; the FMU does not
//! link it). The tool is `src/bin/calibrate.rs`, launched by `scripts/calibrate`.
//!
//! Each measured operating point sets its own inputs and parameters on top of a preset; each
//! measurement is a `cycle.*` output of the steady cycle at that point. The residual of a
//! measurement y with standard uncertainty σ is (model − y)/σ. Without uncertainties every output
//! gets σ = the root mean square of its measured values, so that outputs of different units weigh
//! alike, and the standard errors are scaled by the residual variance.

pub mod data;
pub mod fit;
pub mod lm;
pub mod ssv;

use crate::model::cycle::Model;
use crate::model::outputs::Outputs;
use crate::model::params::{Inputs, Parameters};
use crate::model::simulation::steady_cycle;
use crate::variables::{self, BaseType, Causality, VariableInfo};

/// One measured operating point.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Line of the data file (1: the header).
    pub line: usize,
    /// The point's parameters (preset, `--set` and the row's own columns).
    pub parameters: Parameters,
    /// The point's inputs.
    pub inputs: Inputs,
    /// The row's measured values, one per [`Problem::outputs`], in SI; NaN where the cell is
    /// empty.
    pub measured: Vec<f64>,
    /// Their standard uncertainties in SI (NaN: none given).
    pub sigma: Vec<f64>,
}

/// A real parameter to fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Unknown {
    pub variable: &'static VariableInfo,
    /// Lower bound in SI (−∞: none).
    pub low: f64,
    /// Upper bound in SI (+∞: none).
    pub high: f64,
}

/// A measured quantity: a `cycle.*` output, or the ratio of two (`cycle.A/cycle.B`, e.g. a
/// loss's share of the input power).
#[derive(Clone, Debug, PartialEq)]
pub struct Measure {
    /// The column's name.
    pub name: String,
    pub numerator: &'static VariableInfo,
    pub denominator: Option<&'static VariableInfo>,
}

impl Measure {
    /// `cycle.A` or `cycle.A/cycle.B`.
    pub fn parse(name: &str) -> Result<Measure, String> {
        let (a, b) = match name.split_once('/') {
            Some((a, b)) => (a, Some(b)),
            None => (name, None),
        };
        Ok(Measure {
            name: name.to_string(),
            numerator: measurable(a.trim())?,
            denominator: b.map(|b| measurable(b.trim())).transpose()?,
        })
    }

    fn of(&self, get: impl Fn(&VariableInfo) -> f64) -> f64 {
        let a = get(self.numerator);
        self.denominator.map_or(a, |d| a / get(d))
    }
}

/// A calibration problem: what to fit and the measured points.
#[derive(Clone, Debug)]
pub struct Problem {
    pub unknowns: Vec<Unknown>,
    /// The measured quantities, one column each.
    pub outputs: Vec<Measure>,
    /// The row's own input and parameter columns (what varies between points).
    pub varied: Vec<&'static VariableInfo>,
    /// The setting columns with one value in every row: part of the machine, not of the
    /// operating point, and so of the calibrated preset.
    pub common: Vec<(String, variables::NamedValue)>,
    pub points: Vec<Point>,
}

impl Problem {
    /// Whether the data give standard uncertainties.
    pub fn has_sigmas(&self) -> bool {
        self.points
            .iter()
            .any(|p| p.sigma.iter().any(|s| s.is_finite()))
    }

    /// The start values of the unknowns (those of the first point).
    pub fn start(&self) -> Vec<f64> {
        let p = &self.points[0];
        self.unknowns.iter().map(|u| real(u.variable, p)).collect()
    }

    /// The σ of every measurement, point by point and output by output (the residuals' order).
    pub fn weights(&self) -> Vec<f64> {
        let rms: Vec<f64> = (0..self.outputs.len())
            .map(|k| {
                let v: Vec<f64> = self
                    .points
                    .iter()
                    .map(|p| p.measured[k])
                    .filter(|y| y.is_finite())
                    .collect();
                let rms = (v.iter().map(|y| y * y).sum::<f64>() / v.len().max(1) as f64).sqrt();
                if rms > 0.0 {
                    rms
                } else {
                    1.0
                }
            })
            .collect();
        let given = self.has_sigmas();
        self.measurements()
            .map(|(i, k)| {
                if given {
                    self.points[i].sigma[k]
                } else {
                    rms[k]
                }
            })
            .collect()
    }

    /// (point, output) of every measurement (cells with a value).
    pub fn measurements(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.points.iter().enumerate().flat_map(|(i, p)| {
            (0..self.outputs.len())
                .filter(move |&k| p.measured[k].is_finite())
                .map(move |k| (i, k))
        })
    }

    /// The model's outputs at every point for the unknowns `x` (SI); `Err` names the first point
    /// the model refuses and why.
    pub fn model(&self, x: &[f64]) -> Result<Vec<Vec<f64>>, String> {
        self.points
            .iter()
            .map(|p| {
                let (pars, inputs) = self.with(p, x);
                evaluate(&pars, &inputs, &self.outputs).map_err(|e| format!("line {}: {e}", p.line))
            })
            .collect()
    }

    /// The parameters and inputs of point `p` with the unknowns set to `x`.
    pub fn with(&self, p: &Point, x: &[f64]) -> (Parameters, Inputs) {
        let (mut pars, mut inputs) = (p.parameters, p.inputs);
        for (u, v) in self.unknowns.iter().zip(x) {
            variables::set_real(u.variable.value_reference, &mut pars, &mut inputs, *v)
                .expect("unknowns are settable reals");
        }
        (pars, inputs)
    }
}

/// The real value of a variable at a point.
pub fn real(v: &VariableInfo, p: &Point) -> f64 {
    variables::get_real(
        v.value_reference,
        &p.parameters,
        &p.inputs,
        &Outputs::default(),
        0.0,
    )
    .expect("a real variable")
}

/// The steady-cycle values of `outputs` (SI) at a parameter set and operating point.
pub fn evaluate(
    parameters: &Parameters,
    inputs: &Inputs,
    outputs: &[Measure],
) -> Result<Vec<f64>, String> {
    let model = Model::new(*parameters).map_err(|e| e.to_string())?;
    let constants = model.cycle_constants(*inputs).map_err(|e| e.to_string())?;
    let (_, averages, _) = steady_cycle(&model, &constants);
    let o = Outputs {
        cycle: crate::model::simulation::electrical::steady_cycle_with_drive(
            &model, &constants, averages,
        ),
        ..Outputs::default()
    };
    let values: Vec<f64> = outputs
        .iter()
        .map(|m| {
            m.of(|v| {
                variables::get_real(v.value_reference, parameters, inputs, &o, 0.0)
                    .expect("cycle outputs are reals")
            })
        })
        .collect();
    if values.iter().all(|v| v.is_finite()) {
        Ok(values)
    } else {
        Err("the model gives a non-finite output".into())
    }
}

/// A variable that may be fitted: a real parameter.
pub fn fittable(name: &str) -> Result<&'static VariableInfo, String> {
    let v = variables::by_name(name).ok_or_else(|| format!("no variable named '{name}'"))?;
    if v.base != BaseType::Real || v.causality != Causality::Parameter {
        return Err(format!(
            "'{name}' is not a real parameter and cannot be fitted"
        ));
    }
    Ok(v)
}

/// A variable that may be measured: a real `cycle.*` output.
pub fn measurable(name: &str) -> Result<&'static VariableInfo, String> {
    match variables::by_name(name) {
        Some(v) if name.starts_with("cycle.") && v.causality == Causality::Output => Ok(v),
        Some(_) => Err(format!(
            "'{name}' is not a cycle.* output: only cycle averages can be measurements"
        )),
        None => Err(format!("no variable named '{name}'")),
    }
}
