//! The two standards' descriptions from the one source (`modelDescription/modelDescription.xml`,
//! an FMI 2.0 description without its ModelStructure, whose FMI 3-only array variables carry a
//! `<Dimension>` and some elements source-only attributes): the FMI 2.0 one (no arrays) and the
//! FMI 3.0 one (FMI 3.0 §2.4), each with its ModelStructure numbered from the variables, so that
//! no index or value reference of it is written by hand.
//!
//! FMI 3.0 mapping: Real -> Float64, Integer -> Int32, Boolean -> Boolean, Enumeration ->
//! Enumeration, each SimpleType the matching Float64Type, Int32Type, BooleanType or
//! EnumerationType; names, descriptions, causality, variability, initial, units, display units,
//! min, max and start copied. FMI 3 has one value-reference space where FMI 2 has one per type:
//! Integer and Enumeration references move by [`INTEGER_OFFSET`], Boolean ones by
//! [`BOOLEAN_OFFSET`], Real ones and the arrays' (FMI 3 only) stay. The guid becomes the
//! instantiationToken; the CoSimulation capabilities take FMI 3's names (no intermediate update,
//! no event mode); ModelStructure lists outputs by value reference instead of index.

use super::tree::Element;

/// The offset of Integer and Enumeration value references in the FMI 3 description.
pub const INTEGER_OFFSET: u32 = 100_000;
/// The offset of Boolean value references in the FMI 3 description.
pub const BOOLEAN_OFFSET: u32 = 200_000;

/// Attributes of the source that neither standard has (each element's own words for FMI 3, the
/// losses' labels): read by build.rs, written to neither description as attributes. A variable's
/// `label` reaches both as a standard annotation, `<Loss label>` of the tool [`TOOL`].
pub const SOURCE_ONLY: &[&str] = &["fmi3Description", "label"];
/// The tool name of this FMU's annotations.
pub const TOOL: &str = "stirling-fmu";

/// The FMI 3 annotation of a labelled variable: `<Annotation type="stirling-fmu.label">` with the
/// label as its text (rust-fmi's FMI 3 reader refuses child elements in an Annotation).
fn label_annotation(v: &Element) -> Option<Element> {
    let label = v.get("label")?;
    let mut annotations = Element::new("Annotations");
    let mut a = Element::new("Annotation").with(&[("type", &format!("{TOOL}.label"))]);
    a.text = Some(label.to_string());
    annotations.push(a);
    Some(annotations)
}

/// FMI 2's labels: `<VendorAnnotations><Tool name="stirling-fmu"><Labels>` with one `<Label
/// variable label>` per labelled variable (rust-fmi's FMI 2 reader refuses Annotations in a
/// ScalarVariable).
fn vendor_labels(scalars: &[Element]) -> Option<Element> {
    let mut labels = Element::new("Labels");
    for v in scalars {
        if let (Some(name), Some(label)) = (v.get("name"), v.get("label")) {
            labels.push(Element::new("Label").with(&[("variable", name), ("label", label)]));
        }
    }
    if labels.children.is_empty() {
        return None;
    }
    // FMI 2.0's Tool holds one element of the tool's own.
    let mut tool = Element::new("Tool").with(&[("name", TOOL)]);
    tool.push(labels);
    let mut vendor = Element::new("VendorAnnotations");
    vendor.push(tool);
    Some(vendor)
}

const TYPES: &[(&str, &str)] = &[
    ("Real", "Float64"),
    ("Integer", "Int32"),
    ("Boolean", "Boolean"),
    ("Enumeration", "Enumeration"),
];
const ATTRIBUTES: &[&str] = &[
    "declaredType",
    "unit",
    "displayUnit",
    "relativeQuantity",
    "min",
    "max",
    "nominal",
    "unbounded",
    "start",
];
const CAPABILITIES: &[(&str, &str)] = &[
    (
        "canHandleVariableCommunicationStepSize",
        "canHandleVariableCommunicationStepSize",
    ),
    ("canGetAndSetFMUstate", "canGetAndSetFMUState"),
    ("canSerializeFMUstate", "canSerializeFMUState"),
    (
        "providesDirectionalDerivative",
        "providesDirectionalDerivatives",
    ),
    (
        "canBeInstantiatedOnlyOncePerProcess",
        "canBeInstantiatedOnlyOncePerProcess",
    ),
    ("needsExecutionTool", "needsExecutionTool"),
    ("maxOutputDerivativeOrder", "maxOutputDerivativeOrder"),
];
const ROOT_ATTRIBUTES: &[&str] = &[
    "modelName",
    "description",
    "author",
    "version",
    "copyright",
    "license",
    "generationTool",
    "generationDateAndTime",
    "variableNamingConvention",
];
/// FMI 2 status names in descriptions, renamed one to one for FMI 3.
const STATUS_NAMES: &[&str] = &["OK", "Warning", "Discard", "Error", "Fatal"];

/// The FMI 2 type element of a variable (Real, Integer, Boolean or Enumeration).
pub fn typed(variable: &Element) -> &Element {
    variable
        .children
        .iter()
        .find(|c| TYPES.iter().any(|(t, _)| *t == c.name))
        .unwrap_or_else(|| panic!("{}: no type element", variable.get("name").unwrap_or("?")))
}

/// Whether a source variable is an array (FMI 3 only).
pub fn is_array(variable: &Element) -> bool {
    variable.child("Dimension").is_some()
}

/// The FMI 3 value reference of a source variable.
pub fn fmi3_reference(variable: &Element) -> u32 {
    let name = variable.get("name").unwrap_or("?");
    let vr: u32 = variable
        .get("valueReference")
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("{name}: valueReference"));
    if is_array(variable) {
        return vr;
    }
    assert!(
        vr < INTEGER_OFFSET,
        "{name}: value reference {vr} does not fit below the FMI 3 type offsets"
    );
    vr + match typed(variable).name.as_str() {
        "Integer" | "Enumeration" => INTEGER_OFFSET,
        "Boolean" => BOOLEAN_OFFSET,
        _ => 0,
    }
}

/// The source's root with its ModelVariables' variables (a forbidden ModelStructure refused).
fn variables(source: &Element) -> &[Element] {
    assert!(
        source.child("ModelStructure").is_none(),
        "the source description has a ModelStructure: build.rs generates it from the variables; remove it"
    );
    &source
        .child("ModelVariables")
        .expect("ModelVariables")
        .children
}

/// Whether a variable is an initial unknown: an output or calculated parameter that is not
/// `initial="exact"` (FMI 2.0 §2.2.8, FMI 3.0 §2.4.8; this FMU has no states).
fn initial_unknown(v: &Element) -> bool {
    matches!(v.get("causality"), Some("output" | "calculatedParameter"))
        && v.get("initial") != Some("exact")
}

/// Drops the source-only attributes (not inside annotations, which are the tool's own).
fn strip_source_only(e: &mut Element) {
    e.attributes
        .retain(|(k, _)| !SOURCE_ONLY.contains(&k.as_str()));
    let tool_own =
        |c: &&mut Element| !matches!(c.name.as_str(), "Annotations" | "VendorAnnotations");
    for c in e.children.iter_mut().filter(tool_own) {
        strip_source_only(c);
    }
}

/// The FMI 2.0 description: the source without its arrays, with the GUID and ModelStructure.
pub fn fmi2(source: &Element, guid: &str) -> Element {
    let scalars: Vec<Element> = variables(source)
        .iter()
        .filter(|v| !is_array(v))
        .cloned()
        .collect();
    let mut root = source.clone();
    root.set("guid", guid);
    let mut structure = Element::new("ModelStructure");
    let index = |keep: &dyn Fn(&Element) -> bool| -> Vec<Element> {
        (1..)
            .zip(&scalars)
            .filter(|(_, v)| keep(v))
            .map(|(i, _)| Element::new("Unknown").with(&[("index", &i.to_string())]))
            .collect()
    };
    let outputs = index(&|v| v.get("causality") == Some("output"));
    let initial = index(&initial_unknown);
    if !outputs.is_empty() {
        structure.push(Element::new("Outputs")).children = outputs;
    }
    if !initial.is_empty() {
        structure.push(Element::new("InitialUnknowns")).children = initial;
    }
    let at = root
        .children
        .iter()
        .position(|c| c.name == "ModelVariables")
        .expect("ModelVariables");
    root.children[at].children = scalars.clone();
    if let Some(vendor) = vendor_labels(&scalars) {
        root.children.insert(at, vendor);
    }
    root.push(structure);
    strip_source_only(&mut root);
    root
}

/// FMI 3's words for an FMI 2 description: the status names renamed.
pub fn fmi3_text(text: &str) -> String {
    let mut out = text.to_string();
    for status in STATUS_NAMES {
        out = replace_word(&out, &format!("fmi2{status}"), &format!("fmi3{status}"));
    }
    out
}

fn replace_word(text: &str, word: &str, by: &str) -> String {
    let is_word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
    let mut out = String::new();
    let mut rest = text;
    while let Some(at) = rest.find(word) {
        let before = match at {
            0 => out.chars().last(),
            _ => rest[..at].chars().last(),
        };
        let after = rest[at + word.len()..].chars().next();
        out.push_str(&rest[..at]);
        if is_word(before) || is_word(after) {
            out.push_str(word);
        } else {
            out.push_str(by);
        }
        rest = &rest[at + word.len()..];
    }
    out.push_str(rest);
    out
}

/// The FMI 3.0 description of the source.
pub fn fmi3(source: &Element, guid: &str) -> Element {
    let mut root = Element::new("fmiModelDescription").with(&[("fmiVersion", "3.0")]);
    for key in ROOT_ATTRIBUTES {
        if let Some(v) = source.get(key) {
            root.set(key, v);
        }
    }
    root.set("instantiationToken", guid);
    let cs2 = source.child("CoSimulation").expect("CoSimulation");
    let mut cs = Element::new("CoSimulation").with(&[(
        "modelIdentifier",
        cs2.get("modelIdentifier").expect("modelIdentifier"),
    )]);
    for (old, new) in CAPABILITIES {
        if let Some(v) = cs2.get(old) {
            cs.set(new, v);
        }
    }
    cs.set("canReturnEarlyAfterIntermediateUpdate", "false");
    cs.set("hasEventMode", "false");
    root.push(cs);
    if let Some(units) = source.child("UnitDefinitions") {
        root.push(units.clone());
    }
    if let Some(types) = source.child("TypeDefinitions") {
        let out = root.push(Element::new("TypeDefinitions"));
        for simple in types.all("SimpleType") {
            let kind = typed(simple);
            let mut t = Element::new(&format!("{}Type", fmi3_type(&kind.name)))
                .with(&[("name", simple.get("name").expect("SimpleType name"))]);
            if let Some(d) = simple.get("description") {
                t.set("description", d);
            }
            t.attributes.extend(kind.attributes.iter().cloned());
            t.children = kind.all("Item").cloned().collect();
            out.push(t);
        }
    }
    if let Some(categories) = source.child("LogCategories") {
        let mut categories = categories.clone();
        for c in &mut categories.children {
            if let Some(own) = c.get("fmi3Description").map(str::to_string) {
                c.set("description", &own);
            }
        }
        root.push(categories);
    }
    if let Some(experiment) = source.child("DefaultExperiment") {
        root.push(experiment.clone());
    }
    let vars = variables(source);
    let model_variables = root.push(Element::new("ModelVariables"));
    for sv in vars {
        model_variables.push(fmi3_variable(sv));
    }
    let mut structure = Element::new("ModelStructure");
    let refs = |keep: &dyn Fn(&Element) -> bool| -> Vec<String> {
        vars.iter()
            .filter(|v| keep(v))
            .map(|v| fmi3_reference(v).to_string())
            .collect()
    };
    for vr in refs(&|v| v.get("causality") == Some("output")) {
        structure.push(Element::new("Output").with(&[("valueReference", &vr)]));
    }
    for vr in refs(&initial_unknown) {
        structure.push(Element::new("InitialUnknown").with(&[("valueReference", &vr)]));
    }
    root.push(structure);
    rename_texts(&mut root);
    strip_source_only(&mut root);
    root
}

fn fmi3_type(fmi2: &str) -> &'static str {
    TYPES
        .iter()
        .find(|(t, _)| *t == fmi2)
        .map(|(_, t3)| *t3)
        .unwrap_or_else(|| panic!("no FMI 3 type for {fmi2}"))
}

fn fmi3_variable(sv: &Element) -> Element {
    let kind = typed(sv);
    let mut v = Element::new(fmi3_type(&kind.name));
    for key in ["name", "description", "causality", "variability", "initial"] {
        if let Some(x) = sv.get(key) {
            v.set(key, x);
        }
    }
    v.set("valueReference", &fmi3_reference(sv).to_string());
    for key in ATTRIBUTES {
        if let Some(x) = kind.get(key) {
            v.set(key, x);
        }
    }
    if kind.name == "Real" && sv.get("causality") == Some("independent") {
        v.remove("start");
    }
    v.children = label_annotation(sv).into_iter().collect();
    v.children.extend(sv.all("Dimension").cloned());
    v
}

fn rename_texts(e: &mut Element) {
    if let Some(d) = e.get("description").map(fmi3_text) {
        e.set("description", &d);
    }
    for c in &mut e.children {
        rename_texts(c);
    }
}

/// Every `fmi2…` word left in `xml`: the FMI 3 description must have none.
pub fn fmi2_names(xml: &str) -> Vec<String> {
    let mut found: Vec<String> = Vec::new();
    let mut rest = xml;
    while let Some(at) = rest.find("fmi2") {
        let word: String = rest[at..]
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        rest = &rest[at + word.len()..];
        if !found.contains(&word) {
            found.push(word);
        }
    }
    found.sort();
    found
}
