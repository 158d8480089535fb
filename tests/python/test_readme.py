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
