//! The calibration tool (feature `calibration`): fits real parameters of the model to measured
//! operating points and writes a calibrated `.ssv` preset and a JSON record of the fit.
//! `scripts/calibrate` launches it after converting display units to SI, and draws the report.
//!
//! ```text
//! calibrate --data POINTS.csv --fit NAME[=LOW:HIGH][,NAME...] [--preset P] [--set NAME=VALUE]...
//!           [--out NEW.ssv] [--json FIT.json] [--skip-invalid] [--jacobian forward|central]
//!           [--label DATA-NAME] [--name PRESET-NAME] [--max-iterations N]
//! ```
//!
//! Every value is SI. Exit status: 0 fitted, 1 bad input, 2 bad usage, 3 no convergence.

use std::process::ExitCode;
use stirling_fmu::calibration::batch;
use stirling_fmu::calibration::data::{self, FitSpec};
use stirling_fmu::calibration::fit::{calibrate, Calibration};
use stirling_fmu::calibration::lm::{Jacobian, Settings};
use stirling_fmu::calibration::{ssv, Problem};
use stirling_fmu::presets::Preset;
use stirling_fmu::variables::{self, NamedValue};

struct Args {
    data: String,
    fit: Vec<FitSpec>,
    preset: String,
    set: Vec<(String, String)>,
    out: Option<String>,
    json: Option<String>,
    skip_invalid: bool,
    label: Option<String>,
    name: Option<String>,
    settings: Settings,
}

fn usage(message: &str) -> ExitCode {
    eprintln!("calibrate: {message} (usage: calibrate --data POINTS.csv --fit NAME[,NAME...] [--preset P] [--set NAME=VALUE] [--out NEW.ssv] [--json FIT.json] [--skip-invalid] [--jacobian forward|central])");
    ExitCode::from(2)
}

fn parse_args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let mut args = Args {
        data: String::new(),
        fit: Vec::new(),
        preset: "omega".into(),
        set: Vec::new(),
        out: None,
        json: None,
        skip_invalid: false,
        label: None,
        name: None,
        settings: Settings::default(),
    };
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--data" => args.data = value()?,
            "--fit" => {
                for part in value()?.split(',').filter(|s| !s.trim().is_empty()) {
                    args.fit.push(FitSpec::parse(part)?);
                }
            }
            "--preset" => args.preset = value()?,
            "--set" => args.set.push(batch::parse_setting(&value()?)?),
            "--out" => args.out = Some(value()?),
            "--json" => args.json = Some(value()?),
            "--label" => args.label = Some(value()?),
            "--name" => args.name = Some(value()?),
            "--skip-invalid" => args.skip_invalid = true,
            "--jacobian" => {
                let v = value()?;
                args.settings.jacobian =
                    Jacobian::from_name(&v).ok_or(format!("--jacobian {v}: forward or central"))?;
            }
            "--max-iterations" => {
                let v = value()?;
                args.settings.max_iterations = v
                    .parse()
                    .map_err(|_| format!("--max-iterations {v}: not a count"))?;
            }
            other => return Err(format!("unknown argument '{other}'")),
        }
    }
    if args.data.is_empty() {
        return Err("--data is required".into());
    }
    Ok(args)
}

/// The preset with the `--set` values applied (and recorded in its value list).
fn base(args: &Args) -> Result<Preset, String> {
    batch::base_preset(&args.preset, &args.set)
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => return usage(&e),
    };
    match run(&args) {
        Ok(c) if c.converged => ExitCode::SUCCESS,
        Ok(c) => {
            let state: Vec<String> = c
                .fitted
                .iter()
                .map(|f| format!("{} = {:e}", f.name, f.value))
                .collect();
            eprintln!(
                "calibrate: the fit did not converge ({}); last state: {}, chi-square {:.6e}",
                c.reason,
                state.join(", "),
                c.chi_square
            );
            ExitCode::from(3)
        }
        Err(e) => {
            eprintln!("calibrate: {e}");
            ExitCode::from(1)
        }
    }
}

fn run(args: &Args) -> Result<Calibration, String> {
    let preset = base(args)?;
    let csv = std::fs::read_to_string(&args.data).map_err(|e| format!("{}: {e}", args.data))?;
    let (problem, skipped) = data::problem(
        &csv,
        preset.parameters,
        preset.inputs,
        &args.fit,
        args.skip_invalid,
    )?;
    for s in &skipped {
        eprintln!("calibrate: skipped {s}");
    }
    let c = calibrate(&problem, &args.settings);
    say(&table(&problem, &c, args.settings.jacobian));
    let label = args.label.clone().unwrap_or_else(|| args.data.clone());
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&record(&problem, &c, &label, &skipped, args))
            .expect("JSON of finite structures");
        std::fs::write(path, text).map_err(|e| format!("{path}: {e}"))?;
    }
    if let (Some(path), true) = (&args.out, c.converged) {
        let name = args.name.clone().unwrap_or_else(|| {
            std::path::Path::new(path)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "calibrated".into())
        });
        std::fs::write(path, preset_text(&preset, &problem, &c, &name, &label))
            .map_err(|e| format!("{path}: {e}"))?;
        say(&format!("wrote {path}\n"));
    }
    Ok(c)
}

/// Prints to stdout; a closed pipe (`| head`) is not an error of the fit.
fn say(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().write_all(text.as_bytes());
}

/// `value ± error unit`-style text of a fitted parameter.
fn estimate(f: &stirling_fmu::calibration::fit::Fitted) -> String {
    match (f.undetermined, f.error) {
        // at a bound the curvature says nothing about the error: no error bar
        _ if f.at_bound => format!("{:.6e} (at a bound of its range: no error bar)", f.value),
        (true, _) => format!("{:.6e} (undetermined by the data)", f.value),
        (false, Some(e)) => format!("{:.6e} ± {:.2e}", f.value, e),
        (false, None) => format!("{:.6e} (no error: no degrees of freedom)", f.value),
    }
}

/// The results as a text table.
fn table(problem: &Problem, c: &Calibration, jacobian: Jacobian) -> String {
    let mut out = format!(
        "fit: {} after {} iterations ({} model evaluations, {:.3} s, {} finite-difference Jacobian)\n",
        c.reason,
        c.iterations,
        c.evaluations,
        c.seconds,
        format!("{jacobian:?}").to_lowercase()
    );
    for f in &c.fitted {
        let bound = if f.at_bound { "  [at a bound]" } else { "" };
        out.push_str(&format!("  {:<34} {}{bound}\n", f.name, estimate(f)));
    }
    let undetermined = c.undetermined();
    if !undetermined.is_empty() {
        out.push_str(&format!(
            "undetermined: {} (the data do not fix them: JᵀJ is singular there)\n",
            undetermined.join(", ")
        ));
    }
    out.push_str("correlation:\n");
    for a in 0..c.fitted.len() {
        let row: Vec<String> = (0..c.fitted.len())
            .map(|b| format!("{:>7.3}", c.correlation[(a, b)]))
            .collect();
        out.push_str(&format!("  {:<34}{}\n", c.fitted[a].name, row.join(" ")));
    }
    out.push_str(&format!(
        "chi-square {:.4e} over {} degrees of freedom: reduced chi-square {:.4} ({})\n",
        c.chi_square,
        c.degrees_of_freedom,
        c.reduced_chi_square(),
        if c.sigmas_given {
            "sigmas from the data"
        } else {
            "no sigmas: errors scaled by the residual variance"
        }
    ));
    out.push_str("residuals (model − measured):\n");
    let per = if c.sigmas_given { "sigma" } else { "RMS" };
    for r in &c.residuals {
        out.push_str(&format!(
            "  line {:>3} {:<34} measured {:.6e} model {:.6e} ({:+.3} {per})\n",
            problem.points[r.point].line,
            problem.outputs[r.output].name,
            r.measured,
            r.model,
            (r.model - r.measured) / r.sigma
        ));
    }
    out
}

/// The calibrated preset: the base preset's values with the fitted ones, described.
fn preset_text(
    preset: &Preset,
    problem: &Problem,
    c: &Calibration,
    name: &str,
    label: &str,
) -> String {
    let mut values = preset.values.clone();
    let mut notes = Vec::new();
    for (n, value) in &problem.common {
        ssv::assign(&mut values, n, value.clone());
        notes.push((n.clone(), format!("set by every row of {label}")));
    }
    for f in &c.fitted {
        ssv::assign(&mut values, f.name, NamedValue::Real(f.value));
        notes.push((
            f.name.to_string(),
            format!(
                "CALIBRATED by scripts/calibrate from {label}: {}",
                estimate(f)
            ),
        ));
    }
    let fitted: Vec<String> = c
        .fitted
        .iter()
        .map(|f| format!("{} = {}", f.name, estimate(f)))
        .collect();
    let quality = if c.sigmas_given {
        format!(", reduced chi-square {:.3}", c.reduced_chi_square())
    } else {
        String::new()
    };
    let description = format!(
        "CALIBRATED on {} by scripts/calibrate from {label} ({} point(s){quality}): {}. Base preset '{}': {}",
        today(),
        problem.points.len(),
        fitted.join("; "),
        preset.name,
        preset.description
    );
    ssv::write(name, &description, &values, &notes)
}

/// The record of the fit that the report is drawn from.
fn record(
    problem: &Problem,
    c: &Calibration,
    label: &str,
    skipped: &[String],
    args: &Args,
) -> serde_json::Value {
    use serde_json::json;
    let correlation: Vec<Vec<f64>> = (0..c.fitted.len())
        .map(|a| (0..c.fitted.len()).map(|b| c.correlation[(a, b)]).collect())
        .collect();
    json!({
        "data": label,
        "preset": args.preset,
        "date": today(),
        "jacobian": format!("{:?}", args.settings.jacobian).to_lowercase(),
        "converged": c.converged,
        "reason": c.reason,
        "iterations": c.iterations,
        "evaluations": c.evaluations,
        "seconds": c.seconds,
        "chi_square": c.chi_square,
        "degrees_of_freedom": c.degrees_of_freedom,
        "reduced_chi_square": c.reduced_chi_square(),
        "sigmas_given": c.sigmas_given,
        "skipped": skipped,
        "fitted": c.fitted.iter().map(|f| json!({
            "name": f.name, "start": f.start, "value": f.value, "error": f.error,
            "low": f.low, "high": f.high, "at_bound": f.at_bound, "undetermined": f.undetermined,
        })).collect::<Vec<_>>(),
        "correlation": correlation,
        "outputs": problem.outputs.iter().map(|m| m.name.as_str()).collect::<Vec<_>>(),
        "varied": problem.varied.iter().map(|v| v.name).collect::<Vec<_>>(),
        "points": problem.points.iter().map(|p| json!({
            "line": p.line,
            "settings": problem.varied.iter().map(|v| {
                variables::get_real(v.value_reference, &p.parameters, &p.inputs,
                    &Default::default(), 0.0)
            }).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
        "residuals": c.residuals.iter().map(|r| json!({
            "point": r.point, "output": r.output, "measured": r.measured,
            "model": r.model, "sigma": r.sigma,
        })).collect::<Vec<_>>(),
    })
}

/// Today's UTC date, YYYY-MM-DD (civil from days, H. Hinnant's algorithm).
fn today() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let z = (secs / 86_400) as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}
