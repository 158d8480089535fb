//! Writes a calibrated parameter set in the format of `modelDescription/presets/*.ssv` (SSP 1.0
//! parameter values), which `crate::presets` reads back.

use crate::variables::NamedValue;

/// An `.ssv` document of `values` in order, named `name`, with `description`; `notes` puts a
/// comment before the named values.
pub fn write(
    name: &str,
    description: &str,
    values: &[(String, NamedValue)],
    notes: &[(String, String)],
) -> String {
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str(
        "<ssv:ParameterSet xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\"\n",
    );
    out.push_str(&format!(
        "    version=\"1.0\" name=\"{}\"\n    description=\"{}\">\n  <ssv:Parameters>\n",
        escape(name),
        escape(description)
    ));
    for (variable, value) in values {
        for (_, note) in notes.iter().filter(|(n, _)| n == variable) {
            out.push_str(&format!("    <!-- {} -->\n", note.replace("--", "- -")));
        }
        let (kind, text) = match value {
            NamedValue::Real(x) => ("Real", format!("{x:?}")),
            NamedValue::Integer(x) => ("Integer", x.to_string()),
            NamedValue::Boolean(x) => ("Boolean", x.to_string()),
            NamedValue::Enumeration(x) => ("Enumeration", escape(x)),
        };
        out.push_str(&format!(
            "    <ssv:Parameter name=\"{}\"><ssv:{kind} value=\"{text}\"/></ssv:Parameter>\n",
            escape(variable)
        ));
    }
    out.push_str("  </ssv:Parameters>\n</ssv:ParameterSet>\n");
    out
}

/// Replaces or appends `name`'s value.
pub fn assign(values: &mut Vec<(String, NamedValue)>, name: &str, value: NamedValue) {
    match values.iter_mut().find(|(n, _)| n == name) {
        Some(slot) => slot.1 = value,
        None => values.push((name.to_string(), value)),
    }
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::presets;

    /// A preset written back is read as the same parameter set.
    #[test]
    fn round_trips_through_the_reader() {
        let omega = presets::built_in("omega").unwrap();
        let text = write("copy", "a \"copy\" & <test>", &omega.values, &[]);
        let back = presets::parse(&text).unwrap();
        assert_eq!(back.parameters, omega.parameters);
        assert_eq!(back.inputs, omega.inputs);
        assert_eq!(back.description, "a \"copy\" & <test>");
    }
}
