"""The FMU's documentation/index.html: the model reference (modelDescription/documentation/model.md,
rendered from Markdown, its SVG figures inlined so that the page needs nothing else), then the
variables, presets and log categories from the model description and the .ssv files. The FMI 3
FMU's page (`fmi_version="3.0"`, from the FMI 3 description that build.rs generates) names its
types, value references and functions, and lists its pV-loop arrays.

Used by scripts/build-fmu; `python -m stirling.docs OUT.html` writes the page from the repository's
description (for a look in a browser without building the FMU).
"""

from __future__ import annotations

import html
import re
from pathlib import Path

from . import description as desc
from . import ssv
from .paths import DOCUMENTATION, PRESETS

MODEL_REFERENCE = DOCUMENTATION / "model.md"

STYLE = """
body{font-family:system-ui,sans-serif;max-width:62em;margin:auto;padding:1em 1.5em;line-height:1.45;color:#222}
table{border-collapse:collapse;font-size:90%;margin:.6em 0;display:block;overflow-x:auto;max-width:100%}td,th{border:1px solid #bbb;padding:2px 6px;vertical-align:top}
th{background:#eee}code{background:#f4f4f4;padding:0 2px}pre{background:#f6f6f6;border-left:3px solid #9ab;
padding:.5em .8em;overflow-x:auto;line-height:1.35}pre code{background:none}.cal{background:#fff3c4;font-weight:bold}
h1{border-bottom:2px solid #9ab}h2{border-bottom:1px solid #ccc;margin-top:1.6em}figure{margin:1em 0;text-align:center}
svg{max-width:100%;height:auto}.toc ul{columns:2}nav.toc{background:#f8f8f8;padding:.3em 1em;border:1px solid #ddd}
"""


def text(value) -> str:
    return html.escape("" if value is None else str(value))


def render_markdown(source: str, base: Path = DOCUMENTATION) -> str:
    """Markdown to HTML (python-markdown: tables, fenced code, header ids, table of contents); an
    image whose file is an SVG next to the Markdown is inlined."""
    import markdown

    body = markdown.markdown(source, extensions=["tables", "fenced_code", "toc", "attr_list"],
                             extension_configs={"toc": {"toc_depth": "2-3"}}, output_format="html")

    def inline(m):
        src = m.group("src")
        path = base / src
        if src.endswith(".svg") and path.is_file():
            svg = path.read_text()
            svg = re.sub(r"^<\?xml[^>]*>\s*", "", svg)
            return f'<figure>{svg}<figcaption>{m.group("alt")}</figcaption></figure>'
        return m.group(0)

    return re.sub(r'<img alt="(?P<alt>[^"]*)" src="(?P<src>[^"]+)"\s*/?>', inline, body)


def _value(variable: desc.Variable | None, value) -> str:
    if variable is not None and variable.items and value is not None:
        name = value if isinstance(value, str) else next((i.name for i in variable.items if i.value == value), value)
        return f"{name} ({variable.item_value(name)})" if isinstance(name, str) else str(name)
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:.10g}"
    return "" if value is None else str(value)


def index_html(d: desc.Description, model_reference: Path = MODEL_REFERENCE, presets: Path = PRESETS,
               fmi_version: str = "2.0") -> str:
    """The documentation page of the FMU described by `d`: FMI 2.0, or FMI 3.0 (`d` then the FMI 3
    description)."""
    if fmi_version not in ("2.0", "3.0"):
        raise ValueError(f"fmi_version {fmi_version!r}: 2.0 or 3.0")
    v3 = fmi_version == "3.0"
    if d.fmi_version != fmi_version:
        raise ValueError(f"an FMI {fmi_version} page needs the FMI {fmi_version} description, not {d.fmi_version}")
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>{text(d.model_name)}</title>",
        f"<style>{STYLE}</style>",
        "</head><body>",
        f"<h1>{text(d.model_name)} &mdash; FMI {fmi_version} co-simulation FMU</h1>",
        f"<p>{text(d.attributes.get('description'))}</p>",
        "<table>",
        f"<tr><th>modelIdentifier</th><td><code>{text(d.identifier)}</code></td></tr>",
        f"<tr><th>{'instantiationToken' if v3 else 'GUID'}</th><td><code>{text(d.guid)}</code></td></tr>",
        f"<tr><th>version</th><td>{text(d.attributes.get('version'))}</td></tr>",
        f"<tr><th>license</th><td>{text(d.attributes.get('license'))}</td></tr>",
    ]
    if d.experiment:
        parts.append("<tr><th>default experiment</th><td>"
                     + ", ".join(f"{k} = {text(v)}" for k, v in d.experiment.items()) + "</td></tr>")
    parts.append("</table>")
    parts.append(
        "<h2>Use from fmpy</h2><pre><code>import fmpy\nimport stirling   # the project's Python package "
        "(scripts/setup installs it in .venv)\n\n"
        "result = fmpy.simulate_fmu('StirlingCryocooler.fmu', stop_time=1.0,\n"
        "                           start_values=stirling.start_values('omega', {'T_cold': 80.0}),\n"
        "                           output=['cycle.net_cooling_power', 'cycle.input_power', 'cycle.COP'])\n"
        "print(result['cycle.COP'][-1])</code></pre>"
        "<p>Without the package, give SI values and enumerations as their integer values (the tables below); "
        "the presets in <code>resources/</code> are SSP parameter sets.</p>"
    )
    if v3:
        first, points = d.arrays[0].value_reference, d.arrays[0].dimension
        parts.append(
            f"<p>The pV loop of the last completed revolution is {len(d.arrays)} Float64 arrays of "
            f"{points} elements (value references {first} to "
            f"{d.arrays[-1].value_reference}, the end of the variable table); one "
            "<code>fmi3GetFloat64</code> call reads them all, row-major, with nValues = "
            f"{len(d.arrays)} &times; {points}:</p><pre><code>"
            "from fmpy import extract, read_model_description\nfrom fmpy.fmi3 import FMU3Slave\n\n"
            "md = read_model_description('StirlingCryocooler.fmu')\n"
            "fmu = FMU3Slave(guid=md.guid, unzipDirectory=extract('StirlingCryocooler.fmu'),\n"
            "                modelIdentifier=md.coSimulation.modelIdentifier)\n"
            "fmu.instantiate(); fmu.enterInitializationMode(); fmu.exitInitializationMode()\n"
            "fmu.doStep(0.0, 0.1)\n"
            f"p, v_c, v_e = (fmu.getFloat64([{first} + k], nValues={points}) "
            "for k in (1, 2, 3))</code></pre>")
    parts.append(render_markdown(model_reference.read_text(), model_reference.parent))
    parts += variables_section(d, v3)
    parts += presets_section(d, presets)
    parts.append("<h2 id=\"log-categories\">Log categories</h2><table><tr><th>name</th><th>description</th></tr>")
    for name, description in d.categories:
        parts.append(f"<tr><td><code>{text(name)}</code></td><td>{text(description)}</td></tr>")
    parts.append("</table><p>Status messages (warnings, errors, fatal) are on by default; <code>logFmiCalls</code> "
                 f"follows <code>loggingOn</code>; <code>fmi{fmi_version[0]}SetDebugLogging</code> switches any of "
                 "them.</p>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def variables_section(d: desc.Description, v3: bool = False) -> list[str]:
    """The variable table; for the FMI 3 FMU with its types, value references and arrays."""
    parts = ['<h2 id="variables">Variables</h2><table><tr><th>name</th><th>vr</th><th>causality</th>'
             "<th>variability</th><th>type</th><th>unit (display)</th><th>start</th><th>min</th><th>max</th>"
             "<th>description</th></tr>"]
    for v in d.variables:
        unit = v.unit + (f" ({v.display_unit})" if v.display_unit else "")
        kind = v.fmi_type + (f" {v.declared_type}" if v.declared_type else "")
        description = text(v.description)
        if v.items:
            description += "<br>" + "; ".join(f"{text(i.name)} = {i.value}: {text(i.description)}"
                                              for i in v.items)
        parts.append(
            f"<tr><td><code>{text(v.name)}</code></td><td>{v.value_reference}</td><td>{text(v.causality)}</td>"
            f"<td>{text(v.variability)}</td><td>{text(kind)}</td><td>{text(unit)}</td>"
            f"<td>{text(_value(v, v.start) if v.start is not None else '')}</td><td>{text(v.min_text)}</td>"
            f"<td>{text(v.max_text)}</td><td>{description}</td></tr>")
    for a in d.arrays if v3 else ():
        parts.append(
            f"<tr><td><code>{text(a.name)}</code></td><td>{a.value_reference}</td><td>{text(a.causality)}</td>"
            f"<td>{text(a.variability)}</td><td>{text(a.fmi_type)}[{a.dimension}]</td>"
            f"<td>{text(a.unit)} ({text(a.display_unit)})</td><td></td><td></td><td></td>"
            f"<td>{text(a.description)}</td></tr>")
    parts.append("</table>")
    return parts


def presets_section(d: desc.Description, folder: Path) -> list[str]:
    sets = [ssv.read(p, d) for p in sorted(folder.glob("*.ssv"))]
    parts = ['<h2 id="presets">Presets</h2><p>The files in <code>resources/</code> are SSP 1.0 parameter sets '
             "(<code>.ssv</code>) with the variable names of this description, in SI; the start values of the "
             "description are the <code>omega</code> preset.</p><ul>"]
    for s in sets:
        mark = ' class="cal"' if "CALIBRATED" in s.description.upper() and "UNCALIBRATED" not in s.description.upper() else ""
        parts.append(f"<li><b><code>resources/{text(s.path.name)}</code></b>: <span{mark}>{text(s.description)}</span></li>")
    parts.append("</ul>")
    by_name = {s.name: s.values for s in sets}
    if "omega" in by_name and "omega-uncalibrated" in by_name:
        changed = [k for k in by_name["omega"] if by_name["omega"][k] != by_name["omega-uncalibrated"].get(k)]
        parts.append('<h3 id="calibrated-parameters">Calibrated parameters</h3><p>The <code>omega</code> preset '
                     "differs from <code>omega-uncalibrated</code> only in these parameters (the calibration, "
                     "section 14 of the model reference above):</p><table><tr><th>parameter</th>"
                     "<th>omega (calibrated)</th><th>omega-uncalibrated</th></tr>")
        for k in changed:
            v = d.by_name.get(k)
            parts.append(f'<tr class="cal"><td><code>{text(k)}</code></td><td>{text(_value(v, by_name["omega"][k]))}</td>'
                         f'<td>{text(_value(v, by_name["omega-uncalibrated"].get(k)))}</td></tr>')
        parts.append("</table>")
    names = [s.name for s in sets]
    parts.append('<h3 id="preset-values">Preset values (SI)</h3><table><tr><th>variable</th>'
                 + "".join(f"<th>{text(n)}</th>" for n in names) + "</tr>")
    keys: list[str] = []
    for s in sets:
        keys += [k for k in s.values if k not in keys]
    for k in keys:
        v = d.by_name.get(k)
        parts.append(f"<tr><td><code>{text(k)}</code></td>"
                     + "".join(f"<td>{text(_value(v, by_name[n].get(k)))}</td>" for n in names) + "</tr>")
    parts.append("</table>")
    return parts


def main(argv=None) -> None:
    from .cli import parser

    p = parser("python -m stirling.docs", __doc__)
    p.add_argument("out", type=Path, help="the HTML file to write")
    args = p.parse_args(argv)
    args.out.write_text(index_html(desc.read()))
    print(args.out)


if __name__ == "__main__":
    from .cli import run_main

    run_main(main, "docs")
