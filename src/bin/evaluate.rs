//! The batch evaluator of the design optimiser (feature `calibration`): the steady cycle of many
//! design points on top of one preset, served over a pipe so that Python pays the model's cost
//! and not a process start or an FMU instance per point. `scripts/optimize` runs it.
//!
//! ```text
//! evaluate [--preset P] [--set NAME=VALUE]... --vary NAME[=A|B|...][,...] --outputs NAME[,...]
//!          [--threads N]
//! evaluate ... --write-preset OUT.ssv --at X1,X2,... --name NAME --description TEXT
//! ```
//!
//! Every value is SI; a choice's row value is the index of its item. On start it prints
//! `ready K M` (K varied variables, M outputs) on stdout, or one line on stderr and exits 1.
//! Then, until stdin closes, each request is a little-endian u64 n and n·K f64 (the rows); the
//! answer is n·(M+1) f64: each row's outputs, NaN where refused, and its flags (1 refused, 2 a
//! correlation's range left, 4 another regime). A request n = 2^64 − 1 with one row asks why that
//! row is refused or which notices it raises: the answer is a u64 length and that UTF-8 text.

use std::io::{BufReader, BufWriter, Read, Write};
use std::process::ExitCode;
use stirling_fmu::calibration::batch::{self, Batch, Varied};
use stirling_fmu::calibration::{ssv, Measure};

const EXPLAIN: u64 = u64::MAX;

#[derive(Default)]
struct Args {
    preset: String,
    set: Vec<(String, String)>,
    vary: Vec<String>,
    outputs: Vec<String>,
    threads: Option<usize>,
    write_preset: Option<String>,
    at: Vec<f64>,
    name: String,
    description: String,
}

fn parse_args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let mut args = Args {
        preset: "omega".into(),
        ..Args::default()
    };
    let list = |v: String| -> Vec<String> {
        v.split(',')
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty())
            .collect()
    };
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--preset" => args.preset = value()?,
            "--set" => args.set.push(batch::parse_setting(&value()?)?),
            "--vary" => args.vary.extend(list(value()?)),
            "--outputs" => args.outputs.extend(list(value()?)),
            "--threads" => {
                let v = value()?;
                let n: usize = v
                    .parse()
                    .map_err(|_| format!("--threads {v}: not a count"))?;
                args.threads = Some(n.max(1));
            }
            "--write-preset" => args.write_preset = Some(value()?),
            "--at" => {
                args.at = list(value()?)
                    .iter()
                    .map(|x| {
                        x.parse()
                            .map_err(|_| format!("--at: '{x}' is not a number"))
                    })
                    .collect::<Result<_, _>>()?
            }
            "--name" => args.name = value()?,
            "--description" => args.description = value()?,
            other => return Err(format!("unknown argument '{other}'")),
        }
    }
    if args.outputs.is_empty() && args.write_preset.is_none() {
        return Err("--outputs is required".into());
    }
    Ok(args)
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("evaluate: {e}");
            ExitCode::from(1)
        }
    }
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let base = batch::base_preset(&args.preset, &args.set)?;
    let varied = args
        .vary
        .iter()
        .map(|v| Varied::parse(v))
        .collect::<Result<Vec<_>, _>>()?;
    let outputs = args
        .outputs
        .iter()
        .map(|o| Measure::parse(o))
        .collect::<Result<Vec<_>, _>>()?;
    let b = Batch {
        parameters: base.parameters,
        inputs: base.inputs,
        varied,
        outputs,
    };
    if let Some(path) = &args.write_preset {
        if args.at.len() != b.varied.len() {
            return Err(format!(
                "--at: {} values for {} varied",
                args.at.len(),
                b.varied.len()
            ));
        }
        b.point(&args.at)?;
        let values = b.preset_values(&base.values, &args.at)?;
        let text = ssv::write(&args.name, &args.description, &values, &[]);
        return std::fs::write(path, text).map_err(|e| format!("{path}: {e}"));
    }
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    serve(&b, threads).map_err(|e| format!("the pipe: {e}"))
}

/// Answers requests until stdin closes.
fn serve(b: &Batch, threads: usize) -> std::io::Result<()> {
    let (k, w) = (b.varied.len(), b.width());
    let mut input = BufReader::new(std::io::stdin().lock());
    let mut output = BufWriter::new(std::io::stdout().lock());
    writeln!(output, "ready {k} {}", b.outputs.len())?;
    output.flush()?;
    let mut word = [0u8; 8];
    let (mut rows, mut out, mut bytes) = (Vec::new(), Vec::new(), Vec::new());
    loop {
        match input.read_exact(&mut word) {
            Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return Ok(()),
            r => r?,
        }
        let n = u64::from_le_bytes(word);
        let count = if n == EXPLAIN { 1 } else { n as usize };
        bytes.resize(count * k * 8, 0);
        input.read_exact(&mut bytes)?;
        rows.clear();
        rows.extend(
            bytes
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes"))),
        );
        if n == EXPLAIN {
            let text = b.explain(&rows);
            output.write_all(&(text.len() as u64).to_le_bytes())?;
            output.write_all(text.as_bytes())?;
        } else {
            out.resize(count * w, 0.0);
            b.evaluate_rows(&rows, &mut out, threads);
            for y in &out {
                output.write_all(&y.to_le_bytes())?;
            }
        }
        output.flush()?;
    }
}
