"""The FMI 3.0 model description, generated from the FMI 2.0 one (the single source of the
variables, modelDescription/modelDescription.xml), so that the two cannot drift.

The mapping (FMI 3.0 §2.4): Real -> Float64, Integer -> Int32, Boolean -> Boolean, Enumeration ->
Enumeration, and each SimpleType to the matching Float64Type, Int32Type, BooleanType or
EnumerationType; names, descriptions, causality, variability,
initial, units, display units, min, max and start are copied as they are. FMI 3 has one value
reference space where FMI 2 has one per type: Integer and Enumeration references move by 100 000,
Boolean ones by 200 000 (Real ones stay). The guid
becomes the instantiationToken; the CoSimulation capabilities are renamed to FMI 3's (no
intermediate update, no event mode); ModelStructure lists Output and InitialUnknown by value
reference instead of index.

FMI 3 adds array variables, and the FMU uses them for the pV loop (the FMI 2 FMU has none):
PV_LOOP, Float64 outputs of PV_LOOP_POINTS elements each, value references from PV_LOOP_VR
(above every moved FMI 2 space; the Rust shell, src/fmi/fmi3/abi.rs, serves the same numbers).

    python -m stirling.fmi3 FMI2_XML > FMI3_XML
"""

from __future__ import annotations

import re
import sys
import xml.etree.ElementTree as ET

# FMI 2.0 numbers value references per type (Integer and Enumeration share theirs); FMI 3.0 has
# one space for all variables (§2.4.7). Each FMI 2 space is moved by its offset here.
VR_OFFSET = {"Real": 0, "Integer": 100_000, "Enumeration": 100_000, "Boolean": 200_000}
TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "Enumeration": "Enumeration"}
ATTRIBUTES = ("declaredType", "unit", "displayUnit", "relativeQuantity", "min", "max", "nominal", "unbounded", "start")
CAPABILITIES = {
    "canHandleVariableCommunicationStepSize": "canHandleVariableCommunicationStepSize",
    "canGetAndSetFMUstate": "canGetAndSetFMUState",
    "canSerializeFMUstate": "canSerializeFMUState",
    "providesDirectionalDerivative": "providesDirectionalDerivatives",
    "canBeInstantiatedOnlyOncePerProcess": "canBeInstantiatedOnlyOncePerProcess",
    "needsExecutionTool": "needsExecutionTool",
    "maxOutputDerivativeOrder": "maxOutputDerivativeOrder",
}

# Descriptions that name FMI 2 functions: the status names map one to one; the FMI 2 warning for
# initialization without fmi2SetupExperiment has no FMI 3 counterpart (its arguments are
# fmi3EnterInitializationMode's). convert() refuses any other "fmi2" left in the FMI 3 text.
STATUS_NAME = re.compile(r"\bfmi2(OK|Warning|Discard|Error|Fatal)\b")
CATEGORY_DESCRIPTIONS = {"logStatusWarning": "Warnings: notices when notice_status = warning"}


def fmi3_text(text: str) -> str:
    """A description of the FMI 2 one in FMI 3's names."""
    return STATUS_NAME.sub(r"fmi3\1", text)


def category_description(name: str, description: str) -> str:
    """The FMI 3 description of the log category `name` (its FMI 2 one is `description`)."""
    return fmi3_text(CATEGORY_DESCRIPTIONS.get(name, description))


def reference(kind: str, vr: int, name: str = "") -> int:
    """The FMI 3 value reference of the FMI 2 one `vr` of type `kind` (Real, Integer, ...);
    ValueError when it does not fit below the type offsets."""
    if vr >= min(o for o in VR_OFFSET.values() if o > 0):
        raise ValueError(f"{name}: value reference {vr} does not fit below the type offsets")
    return vr + VR_OFFSET[kind]


# The pV-loop arrays: name, unit, display unit, description. Value references PV_LOOP_VR + index.
PV_LOOP_VR = 300_000
PV_LOOP_POINTS = 360
PV_REFRESH = (" of the last completed revolution at the crank angles pv.crank_angle, each at the inputs"
              " in force as the shaft passed it (the revolution the cycle.* averages come from; before the"
              " first one completes, the steady revolution at the start inputs; in cycle_average mode, the"
              " steady revolution at the inputs in force); restored with the FMU state")
PV_LOOP = (
    ("pv.crank_angle", "rad", "deg",
     f"Crank angles of the pV-loop arrays: theta_k = k 2 pi/{PV_LOOP_POINTS}, k = 0..{PV_LOOP_POINTS - 1},"
     " one revolution (independent of substeps)"),
    ("pv.pressure", "Pa", "bar", "Uniform working-gas pressure p(theta_k)" + PV_REFRESH),
    ("pv.compression_volume", "m3", "mm3", "Compression-space volume V_c(theta_k)" + PV_REFRESH),
    ("pv.expansion_volume", "m3", "mm3", "Expansion-space volume V_e(theta_k)" + PV_REFRESH),
)


def add_pv_loop(variables: ET.Element) -> list[str]:
    """Appends the pV-loop arrays to ModelVariables; their value references."""
    refs = []
    for k, (name, unit, display, description) in enumerate(PV_LOOP):
        vr = str(PV_LOOP_VR + k)
        v = ET.SubElement(variables, "Float64", {
            "name": name, "description": description, "causality": "output", "variability": "continuous",
            "valueReference": vr, "unit": unit, "displayUnit": display})
        ET.SubElement(v, "Dimension", {"start": str(PV_LOOP_POINTS)})
        refs.append(vr)
    return refs


def convert(fmi2_xml: str | bytes) -> str:
    """The FMI 3.0 modelDescription.xml of an FMI 2.0 one."""
    src = ET.fromstring(fmi2_xml)
    if src.get("fmiVersion") != "2.0":
        raise ValueError(f"not an FMI 2.0 description (fmiVersion {src.get('fmiVersion')!r})")
    root = ET.Element("fmiModelDescription", {"fmiVersion": "3.0"})
    for key in ("modelName", "description", "author", "version", "copyright", "license", "generationTool",
                "generationDateAndTime", "variableNamingConvention"):
        if src.get(key) is not None:
            root.set(key, src.get(key))
    root.set("instantiationToken", src.get("guid"))
    cs2 = src.find("CoSimulation")
    cs = ET.SubElement(root, "CoSimulation", {"modelIdentifier": cs2.get("modelIdentifier")})
    for old, new in CAPABILITIES.items():
        if cs2.get(old) is not None:
            cs.set(new, cs2.get(old))
    cs.set("canReturnEarlyAfterIntermediateUpdate", "false")
    cs.set("hasEventMode", "false")
    units = src.find("UnitDefinitions")
    if units is not None:
        root.append(units)
    types = src.find("TypeDefinitions")
    if types is not None:
        out = ET.SubElement(root, "TypeDefinitions")
        for simple in types.findall("SimpleType"):
            (kind,) = [c for c in simple if c.tag in TYPES]
            t = ET.SubElement(out, f"{TYPES[kind.tag]}Type", {"name": simple.get("name")})
            if simple.get("description"):
                t.set("description", simple.get("description"))
            for key, value in kind.attrib.items():
                t.set(key, value)
            for item in kind.findall("Item"):
                t.append(item)
    for tag in ("LogCategories", "DefaultExperiment"):
        if src.find(tag) is not None:
            root.append(src.find(tag))
    for category in root.iterfind("LogCategories/Category"):
        category.set("description", category_description(category.get("name"), category.get("description", "")))
    variables = ET.SubElement(root, "ModelVariables")
    by_index = {}
    for index, sv in enumerate(src.find("ModelVariables").findall("ScalarVariable"), start=1):
        (typed,) = [c for c in sv if c.tag in TYPES]
        v = ET.SubElement(variables, TYPES[typed.tag])
        for key in ("name", "description", "causality", "variability", "initial"):
            if sv.get(key) is not None:
                v.set(key, sv.get(key))
        v.set("valueReference", str(reference(typed.tag, int(sv.get("valueReference")), sv.get("name"))))
        for key in ATTRIBUTES:
            if typed.get(key) is not None:
                v.set(key, typed.get(key))
        if typed.tag == "Real" and sv.get("causality") == "independent":
            v.attrib.pop("start", None)
        by_index[index] = v.get("valueReference")
    arrays = add_pv_loop(variables)
    structure = ET.SubElement(root, "ModelStructure")
    s2 = src.find("ModelStructure")
    for group, tag in (("Outputs", "Output"), ("InitialUnknowns", "InitialUnknown")):
        for unknown in s2.findall(f"{group}/Unknown") if s2 is not None else []:
            ET.SubElement(structure, tag, {"valueReference": by_index[int(unknown.get("index"))]})
        for vr in arrays:
            ET.SubElement(structure, tag, {"valueReference": vr})
    for element in root.iter():
        if element.get("description") is not None:
            element.set("description", fmi3_text(element.get("description")))
    ET.indent(root, space="  ")
    body = ET.tostring(root, encoding="unicode")
    left = sorted(set(re.findall(r"fmi2\w*", body)))
    if left:
        raise ValueError(f"FMI 2 names in the FMI 3 description with no FMI 3 wording: {', '.join(left)}")
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            "<!-- Generated from the FMI 2.0 modelDescription.xml by stirling.fmi3: do not edit. -->\n"
            + body + "\n")


def main(argv=None) -> None:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        raise SystemExit("usage: python -m stirling.fmi3 FMI2_XML > FMI3_XML")
    with open(args[0], "rb") as f:
        sys.stdout.write(convert(f.read()))


if __name__ == "__main__":
    main()
