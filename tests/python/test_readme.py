"""The README's variable table is the model description's (regenerate with scripts/docs)."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts" / "lib"))

from stirling.description import markdown_table, variables  # noqa: E402


def test_readme_variable_table_is_the_descriptions():
    readme = (ROOT / "README.md").read_text()
    assert markdown_table() in readme, "README.md is stale: run scripts/docs"


def test_every_variable_is_in_the_table_with_a_description():
    table = markdown_table()
    for v in variables():
        if v["causality"] == "independent":
            continue
        assert f"| `{v['name']}` |" in table
        assert v["description"], v["name"]


def test_readme_fmpy_example_runs(capsys):
    from support import FMU

    readme = (ROOT / "README.md").read_text()
    code = readme.split("```python\n", 1)[1].split("```", 1)[0]
    code = code.replace('"target/fmu/StirlingCryocooler.fmu"', repr(str(FMU)))
    exec(compile(code, "README.md", "exec"), {})
    printed = capsys.readouterr().out
    assert " mW for " in printed and " W" in printed, printed
