"""Display units of the FMU's variables, from the model description's UnitDefinitions.

The FMU works in SI; each unit may carry display units (FMI 2.0: display = factor * SI + offset),
e.g. rpm for rad/s, um for m, mW for W, bar and MPa for Pa. A few aliases and SI prefixes are
accepted on top (µm for um, kW for W, % for dimensionless outputs)."""

from __future__ import annotations

import re
from dataclasses import dataclass

from . import fmu

ALIASES = {"µm": "um", "μm": "um", "°": "deg", "°C": "degC", "mm³": "mm3", "cm³": "cm3"}
PREFIXES = {"G": 1e-9, "M": 1e-6, "k": 1e-3, "c": 1e2, "m": 1e3, "u": 1e6, "µ": 1e6, "μ": 1e6, "n": 1e9}
# What the axes and the CSV headers show for a unit name.
PRETTY = {"um": "µm", "mm3": "mm³", "cm3": "cm³", "mm2": "mm²", "m3": "m³", "m2": "m²", "deg": "°",
          "degC": "°C"}


@dataclass(frozen=True)
class Unit:
    """SI value x is shown as factor * x + offset."""
    name: str
    factor: float = 1.0
    offset: float = 0.0

    def show(self, si):
        return si * self.factor + self.offset

    def si(self, shown):
        return (shown - self.offset) / self.factor

    @property
    def label(self) -> str:
        return PRETTY.get(self.name, self.name)


def variable(name: str, fmu_path=fmu.FMU_PATH):
    md = fmu.model_description(fmu_path)
    for v in md.modelVariables:
        if v.name == name:
            return v
    raise SystemExit(f"the FMU has no variable '{name}'")


def si_unit(name: str, fmu_path=fmu.FMU_PATH) -> str:
    v = variable(name, fmu_path)
    return v.unit or (v.declaredType.unit if v.declaredType is not None else None) or ""


def unit(name: str, wanted: str | None = None, fmu_path=fmu.FMU_PATH) -> Unit:
    """The display unit `wanted` of variable `name` (None: the variable's own display unit, or
    SI when it has none; "SI" or its SI unit name: SI)."""
    v = variable(name, fmu_path)
    base = si_unit(name, fmu_path)
    if wanted is None:
        wanted = v.displayUnit or (v.declaredType.displayUnit if v.declaredType is not None else None)
        if not wanted:
            return Unit(base)
    wanted = ALIASES.get(wanted, wanted)
    if wanted in ("SI", base):
        return Unit(base)
    md = fmu.model_description(fmu_path)
    for u in md.unitDefinitions:
        if u.name == base:
            for d in u.displayUnits:
                if d.name == wanted:
                    return Unit(d.name, float(d.factor), float(d.offset or 0.0))
    if base == "" and wanted == "%":
        return Unit("%", 100.0)
    # an SI prefix on a unit without powers (W, Pa, m, ...)
    if base and not re.search(r"\d", base) and wanted.endswith(base) and wanted[:-len(base)] in PREFIXES:
        return Unit(wanted, PREFIXES[wanted[:-len(base)]])
    known = [d.name for u in md.unitDefinitions if u.name == base for d in u.displayUnits]
    raise SystemExit(f"{name}: unknown unit '{wanted}' (SI: '{base or '1'}'"
                     + (f"; display units {', '.join(known)}" if known else "") + ")")


def split(spec: str) -> tuple[str, str | None]:
    """'speed[rpm]' -> ('speed', 'rpm'); 'speed' -> ('speed', None)."""
    m = re.fullmatch(r"\s*([^\[\]=\s]+)\s*(?:\[\s*([^\]]*?)\s*\])?\s*", spec)
    if not m:
        raise SystemExit(f"cannot read '{spec}': expected NAME or NAME[UNIT]")
    return m.group(1), m.group(2) or None


SHORT = {
    "T_cold": "Cold end temperature", "T_hot": "Hot end temperature", "speed": "Speed",
    "crank_angle": "Crank angle", "phase_shift": "Phase shift", "mean_pressure": "Mean pressure",
    "piston.diameter": "Piston diameter", "piston.stroke": "Piston stroke",
    "displacer.diameter": "Displacer diameter", "displacer.stroke": "Displacer stroke",
    "displacer.length": "Displacer length", "displacer.gap": "Displacer clearance",
    "regenerator.wire_diameter": "Regenerator wire diameter", "regenerator.porosity": "Regenerator porosity",
    "regenerator.length": "Regenerator length", "conduction.conductivity": "Wall conductivity",
    "friction.multiplier": "Friction multiplier",
    "cycle.net_cooling_power": "Net cooling power", "cycle.input_power": "Input power", "cycle.COP": "COP",
    "cycle.indicated_power": "Indicated power", "cycle.indicated_cooling_power": "Indicated cooling power",
    "cycle.heat_rejected": "Heat rejected", "cycle.mean_pressure": "Mean pressure",
    "cycle.carnot_fraction": "Fraction of Carnot COP", "cycle.exergy_efficiency": "Exergy efficiency",
}


def short(name: str) -> str:
    """A plot label for a variable: a short description, else the name."""
    if name in SHORT:
        return SHORT[name]
    for prefix, what in (("cycle.loss.", "loss"), ("cycle.exergy_loss.", "exergy loss")):
        if name.startswith(prefix):
            return f"{name[len(prefix):].replace('_', ' ').capitalize()} {what}"
    return name


def axis_label(name: str, u: Unit, description: str | None = None) -> str:
    """'name (unit)'; dimensionless: 'name (-)'."""
    text = description or name
    return f"{text} ({u.label or '-'})"
