"""Locating the FMU, reading the .ssv presets and simulating with fmpy."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import fmpy
import numpy as np

ROOT = Path(__file__).resolve().parents[3]
FMU_PATH = ROOT / "target" / "fmu" / "StirlingCryocooler.fmu"
PRESETS = ROOT / "modelDescription" / "presets"
SSV_NS = {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}

_description_cache: dict[str, object] = {}


def model_description(fmu: Path = FMU_PATH):
    """fmpy's model description of the FMU (cached)."""
    key = str(fmu)
    if key not in _description_cache:
        _description_cache[key] = fmpy.read_model_description(str(fmu))
    return _description_cache[key]


def preset_path(preset: str) -> Path:
    """A built-in preset name (omega, omega-uncalibrated, ppg102) or a path to an .ssv file."""
    candidate = PRESETS / f"{preset}.ssv"
    path = candidate if candidate.exists() else Path(preset)
    if not path.exists():
        names = ", ".join(sorted(p.stem for p in PRESETS.glob("*.ssv")))
        raise SystemExit(f"no preset '{preset}': use one of {names} or an .ssv file")
    return path


def read_ssv(path: Path) -> dict[str, object]:
    """name -> value of an SSP 1.0 parameter set (Real float, Integer int, Boolean bool,
    Enumeration the item name)."""
    values: dict[str, object] = {}
    root = ET.parse(path).getroot()
    for parameter in root.iterfind("ssv:Parameters/ssv:Parameter", SSV_NS):
        (element,) = list(parameter)
        kind = element.tag.split("}")[1]
        text = element.get("value")
        values[parameter.get("name")] = {
            "Real": float,
            "Integer": int,
            "Boolean": lambda s: s in ("true", "1"),
            "Enumeration": str,
        }[kind](text)
    return values


def start_values(preset: str = "omega", overrides: dict | None = None, fmu: Path = FMU_PATH) -> dict:
    """fmpy start values of a preset with `overrides`; enumeration items become integers."""
    values = read_ssv(preset_path(preset))
    values.update(overrides or {})
    md = model_description(fmu)
    by_name = {v.name: v for v in md.modelVariables}
    out = {}
    for name, value in values.items():
        variable = by_name.get(name)
        if variable is None:
            raise SystemExit(f"the FMU has no variable '{name}'")
        if variable.type == "Enumeration" and isinstance(value, str):
            items = {item.name: item.value for item in variable.declaredType.items}
            if value not in items:
                raise SystemExit(f"{name}: '{value}' is not one of {', '.join(items)}")
            value = items[value]
        out[name] = value
    return out


def speed(values: dict) -> float:
    """Shaft speed [rad/s] of a set of start values."""
    return float(values["speed"])


def period(values: dict) -> float:
    """One revolution [s]."""
    return 2.0 * math.pi / speed(values)


def simulate(preset: str = "omega", stop_time: float = 1.0, steps_per_revolution: int = 72,
             overrides: dict | None = None, outputs: list[str] | None = None, fmu: Path = FMU_PATH,
             **kwargs) -> np.ndarray:
    """Simulates a preset with fmpy at a communication step of 1/steps_per_revolution of a
    revolution and returns fmpy's structured result array."""
    values = start_values(preset, overrides, fmu)
    step = period(values) / steps_per_revolution
    return fmpy.simulate_fmu(
        str(fmu),
        start_time=0.0,
        stop_time=stop_time,
        step_size=step,
        output_interval=step,
        start_values=values,
        output=outputs,
        **kwargs,
    )


def __getattr__(name: str):
    """LOSSES, WORK_LOSSES and HEAT_LOSSES: the names of the description's `losses.*` switches, all
    of them and by kind (read on first use; description.py imports this module)."""
    if name in ("LOSSES", "WORK_LOSSES", "HEAT_LOSSES"):
        from .description import losses

        registry = losses()
        globals().update(LOSSES=[n for n, _ in registry],
                         WORK_LOSSES=[n for n, k in registry if k == "work"],
                         HEAT_LOSSES=[n for n, k in registry if k == "heat"])
        return globals()[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def cycle_names() -> list[str]:
    """Every cycle-average output name."""
    base = ["input_power", "net_cooling_power", "indicated_power", "indicated_cooling_power",
            "heat_rejected", "mean_pressure", "COP", "carnot_fraction", "exergy_efficiency"]
    losses = __getattr__("LOSSES")
    return ([f"cycle.{n}" for n in base] + [f"cycle.loss.{n}" for n in losses]
            + [f"cycle.exergy_loss.{n}" for n in losses])
