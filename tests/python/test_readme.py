"""The README: its variable table is the model description's (regenerate with scripts/docs), and
its fmpy example runs exactly as printed, with the venv's python, from the repository root."""

import os
import subprocess
import sys
from pathlib import Path

from stirling.description import markdown_table, read

from support import FMU

ROOT = Path(__file__).resolve().parents[2]


def test_readme_variable_table_is_the_descriptions():
    readme = (ROOT / "README.md").read_text()
    assert markdown_table() in readme, "README.md is stale: run scripts/docs"


def test_every_variable_is_in_the_table_with_a_description():
    table = markdown_table()
    for v in read().variables:
        if v.causality == "independent":
            continue
        assert f"| `{v.name}` |" in table
        assert v.description, v.name


def test_readme_fmpy_example_runs_as_printed(tmp_path):
    readme = (ROOT / "README.md").read_text()
    code = readme.split("```python\n", 1)[1].split("```", 1)[0]
    script = tmp_path / "example.py"
    script.write_text(code)  # exactly as printed
    # The snippet opens target/fmu/StirlingCryocooler.fmu relative to where it runs: the repository
    # root, or a folder that has the FMU under test at that path.
    where = ROOT
    if (ROOT / "target" / "fmu" / "StirlingCryocooler.fmu").resolve() != FMU.resolve():
        where = tmp_path / "root"
        (where / "target" / "fmu").mkdir(parents=True)
        (where / "target" / "fmu" / "StirlingCryocooler.fmu").symlink_to(FMU.resolve())
    venv_python = ROOT / ".venv" / "bin" / "python"
    python = str(venv_python) if venv_python.exists() else sys.executable
    run = subprocess.run([python, str(script)], cwd=where, capture_output=True, text=True,
                         env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
    assert run.returncode == 0, run.stderr
    assert run.stderr == "", run.stderr
    assert " W of cooling for " in run.stdout and "COP 0." in run.stdout, run.stdout
