"""The one Python reader of SSP 1.0 parameter sets (.ssv), standard library only.

Each value is checked against the model description: the variable must exist and be a parameter
or an input, the value must parse as the variable's type, and a `unit` attribute is converted to
SI (from the .ssv's own <ssv:Units> definition, or else from the description's display units, e.g.
unit="rpm" for speed). Enumerations keep their item names here; start_values() maps them to the
integer values fmpy sets.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from . import description as desc
from .errors import UserError
from .paths import PRESETS

SSV = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"
SSC = "{http://ssp-standard.org/SSP1/SystemStructureCommon}"
KINDS = {"Real", "Integer", "Boolean", "String", "Enumeration"}


@dataclass
class ParameterSet:
    name: str
    description: str
    path: Path
    values: dict  # variable name -> SI float, int, bool or enumeration item name


def preset_names() -> list[str]:
    return sorted(p.stem for p in PRESETS.glob("*.ssv"))


def preset_path(preset: str | Path) -> Path:
    """A built-in preset name (omega, omega-uncalibrated, ppg102) or a path to an .ssv file."""
    candidate = PRESETS / f"{preset}.ssv"
    if isinstance(preset, str) and "/" not in preset and not preset.endswith(".ssv") and candidate.exists():
        return candidate
    path = Path(preset)
    if path.is_file():
        return path
    if candidate.exists():
        return candidate
    raise UserError(f"no preset '{preset}': use one of {', '.join(preset_names())} or the path of an .ssv file")


def si_factor(unit: str, variable: desc.Variable, d: desc.Description,
              own: dict[str, tuple[float, float]]) -> tuple[float, float]:
    """(factor, offset) with SI = factor * value + offset for a value given in `unit`."""
    if unit in ("", variable.unit):
        return 1.0, 0.0
    if unit in own:
        return own[unit]
    for du in d.display_units(variable.unit):
        if du.name == unit or (unit in ("um", "μm") and du.name == "µm"):
            return 1.0 / du.factor, -du.offset / du.factor
    known = ", ".join([variable.unit or "1"] + [u.name for u in d.display_units(variable.unit)])
    raise UserError(f"{variable.name}: unknown unit '{unit}' (use one of {known})")


def read(preset: str | Path, d: desc.Description | None = None) -> ParameterSet:
    """A preset name or .ssv path, read and checked against the description `d`."""
    path = preset_path(preset)
    d = d or desc.read()
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise UserError(f"{path}: not a valid XML file ({e})") from None
    except OSError as e:
        raise UserError(f"{path}: {e.strerror}") from None
    if root.tag != f"{SSV}ParameterSet":
        raise UserError(f"{path}: not an SSP parameter set (the root element is {root.tag.split('}')[-1]}, "
                        "not ssv:ParameterSet)")
    own: dict[str, tuple[float, float]] = {}
    for u in root.iterfind(f"{SSV}Units/{SSC}Unit"):
        base = u.find(f"{SSC}BaseUnit")
        if base is not None:
            own[u.get("name")] = (float(base.get("factor", "1")), float(base.get("offset", "0")))
    values: dict = {}
    for p in root.iterfind(f"{SSV}Parameters/{SSV}Parameter"):
        name = p.get("name")
        elements = [c for c in p if c.tag.replace(SSV, "") in KINDS]
        if name is None or len(elements) != 1:
            raise UserError(f"{path}: a Parameter needs a name and one value element")
        element = elements[0]
        try:
            variable = d.variable(name)
        except UserError as e:
            raise UserError(f"{path.name}: {e}") from None
        if variable.causality not in ("parameter", "input"):
            raise UserError(f"{path.name}: '{name}' is an {variable.causality}, not a parameter or an input")
        text = element.get("value")
        if text is None:
            raise UserError(f"{path.name}: '{name}' has no value attribute")
        try:
            value = desc.parse(variable, text)
        except UserError as e:
            raise UserError(f"{path.name}: {e}") from None
        unit = element.get("unit")
        if unit is not None and variable.type == "Real":
            factor, offset = si_factor(unit, variable, d, own)
            value = factor * value + offset
        values[name] = value
    return ParameterSet(root.get("name") or path.stem, root.get("description", ""), path, values)
