"""Start values: presets and `NAME[UNIT]=VALUE` assignments, in SI, for fmpy (standard library only).

    >>> import stirling
    >>> stirling.start_values("ppg102")["gas"]      # the enumeration item 'helium' as its value
    1
"""

from __future__ import annotations

from pathlib import Path

from . import description as desc
from . import ssv, units
from .errors import UserError


def _description(fmu: str | Path | None) -> desc.Description:
    return desc.read(fmu) if fmu is not None else desc.read()


def start_values(preset: str | Path = "omega", overrides: dict | None = None,
                 fmu: str | Path | None = None) -> dict:
    """The fmpy start values of a preset (a built-in name such as "ppg102", or an .ssv path) with
    `overrides` on top: SI values (the .ssv's unit attributes converted), enumerations as their
    integer values (items may be given by name), Booleans as bool. An override's key may carry a
    unit, {"speed[rpm]": 1500}. Variables the preset does not set keep the FMU's start values.
    `fmu`: read the variables from this .fmu instead of the repository's model description."""
    d = _description(fmu)
    values = dict(ssv.read(preset, d).values)
    for key, value in (overrides or {}).items():
        name, unit_name = units.split(key)
        variable = d.variable(name)
        value = desc.parse(variable, value) if isinstance(value, str) else value
        if unit_name is not None:
            value = units.unit(name, unit_name, d).si(float(value))
        values[name] = value
    return {name: _fmpy_value(d.variable(name), value) for name, value in values.items()}


def _fmpy_value(variable: desc.Variable, value):
    if variable.type == "Enumeration":
        return variable.item_value(value) if isinstance(value, str) else int(value)
    if variable.type == "Integer":
        return int(value)
    if variable.type == "Real":
        return float(value)
    return value


def resolved(values: dict, fmu: str | Path | None = None) -> dict:
    """Every parameter and input: `values` where given, else the FMU's start value (what the FMU
    will use), enumerations as integer values."""
    d = _description(fmu)
    out = {}
    for v in d.variables:
        if v.causality in ("parameter", "input") and v.start is not None:
            out[v.name] = _fmpy_value(v, v.start)
    out.update(values)
    return out


def assignment(text: str, fmu: str | Path | None = None) -> tuple[str, object]:
    """`NAME=VALUE` or `NAME[UNIT]=VALUE` (the value in UNIT, a display unit of the variable such
    as rpm, um, bar, deg) -> (name, SI value or item name); bad input is a one-line UserError."""
    left, sep, right = text.partition("=")
    if not sep or not right.strip():
        raise UserError(f"cannot read '{text}': expected NAME=VALUE or NAME[UNIT]=VALUE")
    d = _description(fmu)
    name, unit_name = units.split(left)
    variable = d.variable(name)
    if variable.causality not in ("parameter", "input"):
        raise UserError(f"'{name}' is an {variable.causality}: only parameters and inputs can be set")
    value = desc.parse(variable, right)
    if unit_name is not None:
        if variable.type != "Real":
            raise UserError(f"{name} is {variable.type.lower()}: it takes no unit")
        value = units.unit(name, unit_name, d).si(value)
    return name, value
