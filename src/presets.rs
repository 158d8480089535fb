//! Presets in the SSP 1.0 parameter-values format (`.ssv`), the one source of every machine's data
//! for the Rust tests, the FMU and the scripts. Names are the FMU's variable names, resolved to
//! model fields through the table generated from the model description ([`crate::variables`]):
//! this is why the presets live outside [`crate::model`], which knows nothing of the FMU.

use crate::model::params::{Inputs, Parameters};
use crate::variables::{self, NamedValue};
use quick_xml::events::Event;
use quick_xml::Reader;
use std::path::Path;

/// The calibrated OMEGA preset (the default everywhere), as shipped.
pub const OMEGA_SSV: &str = include_str!("../modelDescription/presets/omega.ssv");
/// The OMEGA preset with the uncalibrated defaults of model reference §10.3.
pub const OMEGA_UNCALIBRATED_SSV: &str =
    include_str!("../modelDescription/presets/omega-uncalibrated.ssv");
/// The Philips PPG-102 of the paper's Tables 2–3.
pub const PPG102_SSV: &str = include_str!("../modelDescription/presets/ppg102.ssv");

/// The presets shipped with the FMU, by name.
pub const BUILT_IN: &[(&str, &str)] = &[
    ("omega", OMEGA_SSV),
    ("omega-uncalibrated", OMEGA_UNCALIBRATED_SSV),
    ("ppg102", PPG102_SSV),
];

/// A parameter set applied on top of the description's start values.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    /// The set's `name` attribute.
    pub name: String,
    /// The set's `description` attribute.
    pub description: String,
    /// Every parameter (start values where the set is silent).
    pub parameters: Parameters,
    /// The operating point (start values where the set is silent).
    pub inputs: Inputs,
    /// The (name, value) pairs of the file, in order.
    pub values: Vec<(String, NamedValue)>,
}

/// Reads an `.ssv` document.
pub fn parse(ssv: &str) -> Result<Preset, String> {
    let mut reader = Reader::from_str(ssv);
    let mut preset = Preset {
        name: String::new(),
        description: String::new(),
        parameters: variables::start_parameters(),
        inputs: variables::start_inputs(),
        values: Vec::new(),
    };
    let mut current: Option<String> = None;
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("malformed .ssv at byte {}: {e}", reader.buffer_position()))?;
        match event {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |key: &[u8]| -> Result<Option<String>, String> {
                    for a in e.attributes() {
                        let a = a.map_err(|err| err.to_string())?;
                        if a.key.as_ref() == key {
                            let v = a.unescape_value().map_err(|err| err.to_string())?;
                            return Ok(Some(v.into_owned()));
                        }
                    }
                    Ok(None)
                };
                match e.local_name().as_ref() {
                    b"ParameterSet" => {
                        preset.name = attr(b"name")?.unwrap_or_default();
                        preset.description = attr(b"description")?.unwrap_or_default();
                    }
                    b"Parameter" => current = attr(b"name")?,
                    kind @ (b"Real" | b"Integer" | b"Boolean" | b"Enumeration") => {
                        let name = current.take().ok_or("a value outside ssv:Parameter")?;
                        let text = attr(b"value")?
                            .ok_or_else(|| format!("{name}: a value element without value"))?;
                        let value = typed(kind, &text).map_err(|e| format!("{name}: {e}"))?;
                        preset.values.push((name, value));
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    for (name, value) in &preset.values {
        let applied = match variables::by_name(name).map(|v| v.causality) {
            Some(variables::Causality::Input) => preset.inputs.set_named(name, value),
            _ => preset.parameters.set_named(name, value),
        };
        applied.map_err(|e| format!("{}: {name}: {e}", preset.name))?;
    }
    Ok(preset)
}

fn typed(kind: &[u8], text: &str) -> Result<NamedValue, String> {
    Ok(match kind {
        b"Real" => NamedValue::Real(text.parse().map_err(|_| format!("'{text}' is no Real"))?),
        b"Integer" => NamedValue::Integer(
            text.parse()
                .map_err(|_| format!("'{text}' is no Integer"))?,
        ),
        b"Boolean" => NamedValue::Boolean(match text {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return Err(format!("'{text}' is no Boolean")),
        }),
        _ => NamedValue::Enumeration(text.to_string()),
    })
}

/// Reads an `.ssv` file.
pub fn load(path: &Path) -> Result<Preset, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse(&text)
}

/// A built-in preset by name (`omega`, `omega-uncalibrated`, `ppg102`).
pub fn built_in(name: &str) -> Option<Preset> {
    BUILT_IN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| parse(text).expect("built-in presets are valid"))
}

/// The calibrated OMEGA parameters.
pub fn omega() -> Parameters {
    parse(OMEGA_SSV).expect("omega.ssv").parameters
}

/// The PPG-102 parameters.
pub fn ppg102() -> Parameters {
    parse(PPG102_SSV).expect("ppg102.ssv").parameters
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The description's start values are the OMEGA preset (issue #3).
    #[test]
    fn start_values_are_the_omega_preset() {
        let omega = parse(OMEGA_SSV).unwrap();
        assert_eq!(omega.parameters, variables::start_parameters());
        assert_eq!(omega.inputs, variables::start_inputs());
    }

    /// Every preset names every parameter and input, and each is valid.
    #[test]
    fn presets_are_complete_and_valid() {
        let settable = variables::VARIABLES
            .iter()
            .filter(|v| {
                matches!(
                    v.causality,
                    variables::Causality::Parameter | variables::Causality::Input
                )
            })
            .count();
        for (name, text) in BUILT_IN {
            let p = parse(text).unwrap();
            assert_eq!(p.name, *name);
            assert_eq!(p.values.len(), settable, "{name} names every variable");
            p.parameters.validate().unwrap();
            p.inputs.validate_operating_point().unwrap();
        }
    }

    #[test]
    fn unknown_names_and_bad_values_are_refused() {
        let bad = OMEGA_SSV.replace("\"piston.diameter\"", "\"piston.diametre\"");
        assert!(parse(&bad).unwrap_err().contains("piston.diametre"));
        let bad = OMEGA_SSV.replace("value=\"gamma_sin\"", "value=\"delta\"");
        assert!(parse(&bad).unwrap_err().contains("delta"));
    }
}
