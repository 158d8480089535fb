"""The variable table of modelDescription/modelDescription.xml, for the README and the FMU's
documentation page (one source: the XML)."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from .fmu import ROOT

SOURCE = ROOT / "modelDescription" / "modelDescription.xml"


def variables(source: Path = SOURCE) -> list[dict]:
    """Each ScalarVariable as a dict: name, causality, type, unit, display, start, min, max,
    description, items (enumerations)."""
    root = ET.parse(source).getroot()
    enums = {}
    for t in root.iterfind("TypeDefinitions/SimpleType"):
        e = t.find("Enumeration")
        if e is not None:
            enums[t.get("name")] = {i.get("value"): i.get("name") for i in e.iterfind("Item")}
    out = []
    for sv in root.iterfind("ModelVariables/ScalarVariable"):
        (typ,) = [c for c in sv if c.tag in ("Real", "Integer", "Boolean", "Enumeration")]
        start = typ.get("start")
        declared = typ.get("declaredType")
        if typ.tag == "Enumeration" and start is not None:
            start = enums[declared][start]
        out.append({
            "name": sv.get("name"),
            "causality": sv.get("causality", "local"),
            "type": typ.tag if declared is None else f"{declared}",
            "unit": typ.get("unit", ""),
            "display": typ.get("displayUnit", ""),
            "start": start or "",
            "min": typ.get("min", ""),
            "max": typ.get("max", ""),
            "description": sv.get("description", ""),
            "items": list(enums.get(declared, {}).values()),
        })
    return out


LOSS_KINDS = {"WorkLossSwitch": "work", "HeatLossSwitch": "heat"}


def losses(source: Path = SOURCE) -> list[tuple[str, str]]:
    """The loss registry: (name, "work" or "heat") of each `losses.*` switch, in the description's
    order (build.rs generates the Rust `Loss` enum from the same switches)."""
    return [(v["name"].removeprefix("losses."), LOSS_KINDS[v["type"]])
            for v in variables(source) if v["name"].startswith("losses.")]


def markdown_table(source: Path = SOURCE) -> str:
    """The variables as Markdown tables, one per causality."""
    rows = variables(source)
    parts = []
    for causality, title in [("input", "Inputs"), ("parameter", "Parameters (start values: the OMEGA preset)"),
                             ("output", "Outputs")]:
        parts.append(f"#### {title}\n")
        parts.append("| name | type | unit (display) | start | description |")
        parts.append("|---|---|---|---|---|")
        for v in rows:
            if v["causality"] != causality:
                continue
            unit = v["unit"] + (f" ({v['display']})" if v["display"] else "")
            kind = v["type"] + (f": {' / '.join(v['items'])}" if v["items"] else "")
            start = v["start"]
            if v["min"] or v["max"]:
                start += f" [{v['min'] or '-inf'}, {v['max'] or 'inf'}]"
            parts.append(f"| `{v['name']}` | {kind} | {unit} | {start} | {v['description']} |")
        parts.append("")
    return "\n".join(parts)


if __name__ == "__main__":
    print(markdown_table())
