//! The measured operating points: a CSV file in SI whose header names FMU variables.
//!
//! - a column named like an input or parameter sets it for that row (an empty cell keeps the
//!   preset's value);
//! - a `cycle.*` column is a measurement (an empty cell: not measured at that point), and
//!   `cycle.A/cycle.B` the ratio of two outputs (a loss's share of the input power);
//! - `sigma.NAME` is the standard uncertainty of measurement NAME, given for all measured outputs
//!   or for none.
//!
//! Units are SI: `scripts/calibrate` converts bracketed display units (`speed[rpm]`) first.

use super::{fittable, Measure, Point, Problem, Unknown};
use crate::model::params::{Inputs, Parameters};
use crate::variables::{self, BaseType, Causality, NamedValue, VariableInfo};

/// A parameter to fit, with bounds given on the command line (`None`: the declared min/max).
#[derive(Clone, Debug, PartialEq)]
pub struct FitSpec {
    pub name: String,
    pub bounds: Option<(f64, f64)>,
}

impl FitSpec {
    /// `NAME` or `NAME=LOW:HIGH` (SI).
    pub fn parse(text: &str) -> Result<FitSpec, String> {
        let Some((name, range)) = text.split_once('=') else {
            return Ok(FitSpec {
                name: text.trim().to_string(),
                bounds: None,
            });
        };
        let bad = || format!("--fit {text}: expected NAME=LOW:HIGH with numbers");
        let (low, high) = range.split_once(':').ok_or_else(bad)?;
        let low: f64 = low.trim().parse().map_err(|_| bad())?;
        let high: f64 = high.trim().parse().map_err(|_| bad())?;
        if low.is_nan() || high.is_nan() || low >= high {
            return Err(format!("--fit {text}: LOW must be below HIGH"));
        }
        Ok(FitSpec {
            name: name.trim().to_string(),
            bounds: Some((low, high)),
        })
    }
}

/// What a column of the file is.
enum Column {
    Setting(&'static VariableInfo),
    Measurement(usize),
    Sigma(usize),
}

/// The problem of a CSV text on top of `parameters` and `inputs`. Rows the model refuses at the
/// start values are an error, or with `skip_invalid` left out and returned as messages.
pub fn problem(
    csv: &str,
    parameters: Parameters,
    inputs: Inputs,
    fit: &[FitSpec],
    skip_invalid: bool,
) -> Result<(Problem, Vec<String>), String> {
    let unknowns = unknowns(fit)?;
    let mut lines = csv
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines.next().ok_or("the data file is empty")?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let mut outputs: Vec<Measure> = Vec::new();
    for name in &names {
        if name.starts_with("cycle.") {
            if outputs.iter().any(|m| m.name == *name) {
                return Err(format!("column '{name}' appears twice"));
            }
            outputs.push(Measure::parse(name)?);
        }
    }
    let mut columns = Vec::new();
    let mut varied = Vec::new();
    for name in &names {
        let column = if let Some(k) = outputs.iter().position(|v| v.name == *name) {
            Column::Measurement(k)
        } else if let Some(measured) = name.strip_prefix("sigma.") {
            let k = outputs
                .iter()
                .position(|v| v.name == measured)
                .ok_or_else(|| format!("column {name}: '{measured}' is not a measured column"))?;
            Column::Sigma(k)
        } else {
            if varied.iter().any(|v: &&VariableInfo| v.name == *name) {
                return Err(format!("column '{name}' appears twice"));
            }
            let v = variables::by_name(name)
                .ok_or_else(|| format!("column '{name}': no variable of that name"))?;
            if !matches!(v.causality, Causality::Input | Causality::Parameter) {
                return Err(format!(
                    "column '{name}': not an input, parameter or cycle.* output"
                ));
            }
            if unknowns.iter().any(|u| u.variable.name == *name) {
                return Err(format!(
                    "column '{name}' is also fitted: drop one of the two"
                ));
            }
            varied.push(v);
            Column::Setting(v)
        };
        columns.push(column);
    }
    if outputs.is_empty() {
        return Err("the data file has no cycle.* column: nothing is measured".into());
    }
    let with_sigma = columns.iter().any(|c| matches!(c, Column::Sigma(_)));
    let sigma_count = columns
        .iter()
        .filter(|c| matches!(c, Column::Sigma(_)))
        .count();
    if with_sigma && sigma_count != outputs.len() {
        return Err("give sigma.NAME for every measured column or for none".into());
    }
    let mut points = Vec::new();
    let mut first: Vec<Option<String>> = vec![None; columns.len()];
    let mut constant = vec![true; columns.len()];
    for (index, text) in lines {
        let line = index + 1;
        let cells: Vec<&str> = text.split(',').map(str::trim).collect();
        if cells.len() != columns.len() {
            return Err(format!(
                "line {line}: {} cells, the header has {}",
                cells.len(),
                columns.len()
            ));
        }
        let mut p = Point {
            line,
            parameters,
            inputs,
            measured: vec![f64::NAN; outputs.len()],
            sigma: vec![f64::NAN; outputs.len()],
        };
        for (c, cell) in cells.iter().enumerate() {
            match &first[c] {
                None if points.is_empty() => first[c] = Some(cell.to_string()),
                Some(f) if f == cell => {}
                _ => constant[c] = false,
            }
        }
        for (column, cell) in columns.iter().zip(&cells) {
            if cell.is_empty() {
                continue;
            }
            let number = || -> Result<f64, String> {
                cell.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| format!("line {line}: '{cell}' is not a number"))
            };
            match column {
                Column::Measurement(k) => p.measured[*k] = number()?,
                Column::Sigma(k) => {
                    let s = number()?;
                    if s <= 0.0 {
                        return Err(format!("line {line}: sigma {s} is not positive"));
                    }
                    p.sigma[*k] = s;
                }
                Column::Setting(v) => {
                    set(&mut p, v, cell).map_err(|e| format!("line {line}: {e}"))?
                }
            }
        }
        if with_sigma {
            if let Some(k) =
                (0..outputs.len()).find(|&k| p.measured[k].is_finite() && p.sigma[k].is_nan())
            {
                return Err(format!("line {line}: {} has no sigma", outputs[k].name));
            }
        }
        points.push(p);
    }
    let mut common = Vec::new();
    for (c, column) in columns.iter().enumerate() {
        if let (Column::Setting(v), true, Some(cell)) = (column, constant[c], &first[c]) {
            if !cell.is_empty() {
                common.push((v.name.to_string(), named(v.base, cell)?));
            }
        }
    }
    let mut problem = Problem {
        unknowns,
        outputs,
        varied,
        common,
        points,
    };
    let skipped = refused(&mut problem, skip_invalid)?;
    if problem.points.is_empty() {
        return Err("the data file has no operating point".into());
    }
    let n = problem.measurements().count();
    if n < problem.unknowns.len() {
        return Err(format!(
            "{n} measurements cannot determine {} fitted parameters",
            problem.unknowns.len()
        ));
    }
    Ok((problem, skipped))
}

/// The unknowns of `--fit`, with their bounds.
fn unknowns(fit: &[FitSpec]) -> Result<Vec<Unknown>, String> {
    if fit.is_empty() {
        return Err("nothing to fit: give --fit NAME[,NAME...]".into());
    }
    let mut out: Vec<Unknown> = Vec::new();
    for spec in fit {
        let variable = fittable(&spec.name)?;
        if out.iter().any(|u| u.variable.name == variable.name) {
            return Err(format!("--fit names {} twice", spec.name));
        }
        let (low, high) = spec.bounds.unwrap_or((
            variable.min.unwrap_or(f64::NEG_INFINITY),
            variable.max.unwrap_or(f64::INFINITY),
        ));
        out.push(Unknown {
            variable,
            low,
            high,
        });
    }
    Ok(out)
}

/// Sets a setting column's value at a point.
fn set(p: &mut Point, v: &VariableInfo, cell: &str) -> Result<(), String> {
    let value = named(v.base, cell).map_err(|e| format!("{}: {e}", v.name))?;
    if v.causality == Causality::Input {
        p.inputs.set_named(v.name, &value)
    } else {
        p.parameters.set_named(v.name, &value)
    }
    .map_err(|e| format!("{}: {e}", v.name))
}

/// A cell as a value of a base type.
pub fn named(base: BaseType, text: &str) -> Result<NamedValue, String> {
    Ok(match base {
        BaseType::Real => NamedValue::Real(
            text.parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| format!("'{text}' is not a number"))?,
        ),
        BaseType::Integer => NamedValue::Integer(
            text.parse()
                .map_err(|_| format!("'{text}' is not an integer"))?,
        ),
        BaseType::Boolean => NamedValue::Boolean(match text {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return Err(format!("'{text}' is not true or false")),
        }),
        BaseType::Enumeration => NamedValue::Enumeration(text.to_string()),
    })
}

/// Removes (with `skip`) or reports the points the model refuses at the start values.
fn refused(problem: &mut Problem, skip: bool) -> Result<Vec<String>, String> {
    let start = problem.start();
    for (u, x) in problem.unknowns.iter().zip(&start) {
        if *x < u.low || *x > u.high {
            return Err(format!(
                "{}: the start value {x} is outside the bounds {}:{}",
                u.variable.name, u.low, u.high
            ));
        }
    }
    let mut messages = Vec::new();
    let mut kept = Vec::new();
    for p in problem.points.drain(..) {
        match super::evaluate(&p.parameters, &p.inputs, &problem.outputs) {
            Ok(_) => kept.push(p),
            Err(e) => messages.push(format!("line {}: {e}", p.line)),
        }
    }
    problem.points = kept;
    if !messages.is_empty() && !skip {
        return Err(format!(
            "the model refuses {} row(s) ({}); fix them or pass --skip-invalid",
            messages.len(),
            messages.join("; ")
        ));
    }
    Ok(messages)
}
