"""The one Python reader of the model description (modelDescription.xml), standard library only.

It reads the repository's modelDescription/modelDescription.xml, an .fmu (its modelDescription.xml)
or XML text, and answers what the verbs, build-fmu and the tests ask: the variables with their
types, units, ranges and start values, the enumerations, the unit definitions, the losses and their
labels. `python -m stirling.description --update-readme` regenerates the README's variable table.
"""

from __future__ import annotations

import difflib
import re
import sys
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

from .errors import UserError
from .paths import DESCRIPTION, ROOT

TYPES = ("Real", "Integer", "Boolean", "String", "Enumeration")
# The declared types of the `losses.*` switches: the loss registry's kinds.
LOSS_KINDS = {"WorkLossSwitch": "work", "HeatLossSwitch": "heat"}


@dataclass(frozen=True)
class Item:
    name: str
    value: int
    description: str


@dataclass(frozen=True)
class Variable:
    name: str
    value_reference: int
    causality: str
    variability: str
    description: str
    type: str                      # Real, Integer, Boolean, String or Enumeration
    declared_type: str | None
    unit: str                      # the SI unit ("" for dimensionless)
    display_unit: str | None
    start_text: str | None         # the start attribute as written
    min: float | None
    max: float | None
    items: tuple[Item, ...] = ()   # enumerations
    min_text: str | None = None    # min and max as written
    max_text: str | None = None

    @property
    def start(self):
        """The start value as Python: float, int, bool or the enumeration item's name."""
        return None if self.start_text is None else parse(self, self.start_text, enum_by_value=True)

    def item_value(self, name: str) -> int:
        for i in self.items:
            if i.name == name:
                return i.value
        raise UserError(f"{self.name}: '{name}' is not one of {', '.join(i.name for i in self.items)}")


@dataclass(frozen=True)
class DisplayUnit:
    """display = factor * SI + offset (FMI 2.0)."""
    name: str
    factor: float = 1.0
    offset: float = 0.0


@dataclass
class Description:
    model_name: str
    identifier: str
    guid: str
    attributes: dict
    variables: list[Variable]
    units: dict[str, list[DisplayUnit]]
    types: dict[str, tuple[Item, ...]]
    categories: list[tuple[str, str]]
    experiment: dict
    by_name: dict[str, Variable] = field(default_factory=dict)

    def __post_init__(self):
        self.by_name = {v.name: v for v in self.variables}

    def variable(self, name: str) -> Variable:
        """The variable `name`, or a one-line error that names the closest ones."""
        v = self.by_name.get(name)
        if v is None:
            close = difflib.get_close_matches(name, self.by_name, n=3)
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            raise UserError(f"the FMU has no variable '{name}'{hint}")
        return v

    @property
    def loss_kinds(self) -> list[tuple[str, str]]:
        """The loss registry: (name, "work" or "heat") of each `losses.*` switch, in the description's
        order; the kind is the switch's declared type (build.rs generates the Rust `Loss` enum from
        the same switches)."""
        return [(v.name.removeprefix("losses."), LOSS_KINDS[v.declared_type])
                for v in self.variables if v.name.startswith("losses.")]

    @property
    def losses(self) -> list[str]:
        """The loss names, in the description's order."""
        return [name for name, _ in self.loss_kinds]

    def loss_label(self, name: str) -> str:
        """A short label of a loss from its description: "regenerator flow friction"."""
        text = self.variable(f"cycle.loss.{name}").description
        text = re.sub(r"^Mean\s+", "", text)
        text = re.sub(r"\s+over the last completed revolution.*$", "", text)
        return re.sub(r"\s+loss$", "", text)

    def display_units(self, unit: str) -> list[DisplayUnit]:
        return self.units.get(unit, [])


def parse(variable: Variable, text, enum_by_value: bool = False):
    """A value of `variable` from text (an .ssv, a start attribute or the command line); a bad
    value is a one-line UserError. Enumerations give the item name."""
    t = variable.type
    s = str(text).strip()
    if t == "Real":
        try:
            return float(s)
        except ValueError:
            raise UserError(f"{variable.name}: '{s}' is not a number") from None
    if t == "Integer":
        try:
            return int(s)
        except ValueError:
            try:
                f = float(s)
            except ValueError:
                f = None
            if f is None or f != int(f):
                raise UserError(f"{variable.name}: '{s}' is not an integer") from None
            return int(f)
    if t == "Boolean":
        if s.lower() in ("true", "1"):
            return True
        if s.lower() in ("false", "0"):
            return False
        raise UserError(f"{variable.name}: '{s}' is not true or false")
    if t == "Enumeration":
        names = [i.name for i in variable.items]
        if s in names:
            return s
        if enum_by_value or s.isdigit():
            for i in variable.items:
                if str(i.value) == s:
                    return i.name
        raise UserError(f"{variable.name}: '{s}' is not one of {', '.join(names)}")
    return s


def _float(text):
    return None if text is None else float(text)


def from_xml(text: bytes | str) -> Description:
    root = ET.fromstring(text)
    cs = root.find("CoSimulation")
    if cs is None:
        raise UserError("the model description has no <CoSimulation>")
    types: dict[str, tuple[Item, ...]] = {}
    type_units: dict[str, tuple[str, str | None]] = {}
    for st in root.iterfind("TypeDefinitions/SimpleType"):
        enum = st.find("Enumeration")
        if enum is not None:
            types[st.get("name")] = tuple(Item(i.get("name"), int(i.get("value")), i.get("description", ""))
                                          for i in enum.iterfind("Item"))
        real = st.find("Real")
        if real is not None:
            type_units[st.get("name")] = (real.get("unit", ""), real.get("displayUnit"))
    units = {}
    for u in root.iterfind("UnitDefinitions/Unit"):
        units[u.get("name")] = [DisplayUnit(d.get("name"), float(d.get("factor", "1")), float(d.get("offset", "0")))
                                for d in u.iterfind("DisplayUnit")]
    variables = []
    for sv in root.iterfind("ModelVariables/ScalarVariable"):
        (kind,) = [c for c in sv if c.tag in TYPES]
        declared = kind.get("declaredType")
        unit, display = kind.get("unit"), kind.get("displayUnit")
        if declared in type_units:
            unit = unit if unit is not None else type_units[declared][0]
            display = display if display is not None else type_units[declared][1]
        variables.append(Variable(
            name=sv.get("name"), value_reference=int(sv.get("valueReference")),
            causality=sv.get("causality", "local"), variability=sv.get("variability", "continuous"),
            description=sv.get("description", ""), type=kind.tag, declared_type=declared,
            unit=unit or "", display_unit=display, start_text=kind.get("start"),
            min=_float(kind.get("min")), max=_float(kind.get("max")), items=types.get(declared, ()),
            min_text=kind.get("min"), max_text=kind.get("max"),
        ))
    experiment = root.find("DefaultExperiment")
    return Description(
        model_name=root.get("modelName"), identifier=cs.get("modelIdentifier"), guid=root.get("guid"),
        attributes=dict(root.attrib), variables=variables, units=units, types=types,
        categories=[(c.get("name"), c.get("description", "")) for c in root.iterfind("LogCategories/Category")],
        experiment=dict(experiment.attrib) if experiment is not None else {},
    )


@lru_cache(maxsize=8)
def _read_cached(path: str, mtime: float) -> Description:
    p = Path(path)
    try:
        if p.suffix == ".fmu":
            with zipfile.ZipFile(p) as z:
                return from_xml(z.read("modelDescription.xml"))
        return from_xml(p.read_bytes())
    except (OSError, zipfile.BadZipFile, KeyError, ET.ParseError) as e:
        raise UserError(f"cannot read the model description of {p}: {e}") from None


def read(source: Path | str | None = None) -> Description:
    """The description of the repository (default), of an .fmu, or of an XML file (cached)."""
    p = Path(source) if source is not None else DESCRIPTION
    if not p.exists():
        raise UserError(f"{p} does not exist" + (" (build it: scripts/build-fmu)" if p.suffix == ".fmu" else ""))
    return _read_cached(str(p.resolve()), p.stat().st_mtime)


# --- the README's variable table ---------------------------------------------------------------

def markdown_table(source: Path | None = None) -> str:
    """The variables as Markdown tables, one per causality."""
    d = read(source)
    parts = []
    for causality, title in [("input", "Inputs"), ("parameter", "Parameters (start values: the OMEGA preset)"),
                             ("output", "Outputs")]:
        parts.append(f"#### {title}\n")
        parts.append("| name | type | unit (display) | start | description |")
        parts.append("|---|---|---|---|---|")
        for v in d.variables:
            if v.causality != causality:
                continue
            unit = v.unit + (f" ({v.display_unit})" if v.display_unit else "")
            kind = (v.declared_type or v.type) + (f": {' / '.join(i.name for i in v.items)}" if v.items else "")
            start = (v.start if v.items else v.start_text) or ""
            if v.min_text or v.max_text:
                start += f" [{v.min_text or '-inf'}, {v.max_text or 'inf'}]"
            parts.append(f"| `{v.name}` | {kind} | {unit} | {start} | {v.description} |")
        parts.append("")
    return "\n".join(parts)


def main(argv=None) -> None:
    from .cli import parser

    p = parser("scripts/docs", __doc__)
    p.add_argument("--update-readme", action="store_true", help="rewrite the variable table in README.md")
    args = p.parse_args(argv)
    if not args.update_readme:
        print(markdown_table())
        return
    readme = ROOT / "README.md"
    text = readme.read_text()
    begin, end = "<!-- variables:begin -->", "<!-- variables:end -->"
    if begin not in text or end not in text:
        raise UserError(f"{readme} has no {begin} ... {end} markers")
    head, rest = text.split(begin)
    _, tail = rest.split(end)
    readme.write_text(f"{head}{begin}\n{markdown_table()}{end}{tail}")
    print(f"updated {readme}")


if __name__ == "__main__":
    from .cli import run_main

    run_main(main, "docs")
    sys.exit(0)
