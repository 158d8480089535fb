"""The README serves a newcomer: short, no internal issue numbers, the fmpy snippets set
output_interval (fmpy's co-simulation steps at it and ignores step_size) and run exactly as
printed, with the venv's python, from the repository root."""

import os
import re
import subprocess
import sys
from pathlib import Path

from support import FMU

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
MAX_LINES = 250


def python_blocks():
    return re.findall(r"```python\n(.*?)```", README, re.S)


def test_readme_is_short_and_has_no_internal_issue_numbers():
    lines = README.count("\n")
    assert lines <= MAX_LINES, f"README.md has {lines} lines; the details belong in the documentation pages"
    found = re.findall(r"(?i)\bissues? #?\d+|#\d+\b", README)
    assert not found, found


def test_every_fmpy_snippet_sets_output_interval_and_no_step_size():
    blocks = python_blocks()
    assert len(blocks) >= 2
    for code in blocks:
        if "simulate_fmu" in code:
            assert "output_interval=" in code, code
            assert "step_size" not in code.replace("step_size has no effect", ""), code


def test_readme_fmpy_examples_run_as_printed(tmp_path):
    # The snippets open target/fmu/StirlingCryocooler.fmu (or stirling.fmu_path(), which is
    # $STIRLING_FMU in the tests) relative to where they run: the repository root, or a folder
    # that has the FMU under test at that path.
    where = ROOT
    if (ROOT / "target" / "fmu" / "StirlingCryocooler.fmu").resolve() != FMU.resolve():
        where = tmp_path / "root"
        (where / "target" / "fmu").mkdir(parents=True)
        (where / "target" / "fmu" / "StirlingCryocooler.fmu").symlink_to(FMU.resolve())
    venv_python = ROOT / ".venv" / "bin" / "python"
    python = str(venv_python) if venv_python.exists() else sys.executable
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    for k, code in enumerate(python_blocks()):
        script = tmp_path / f"example{k}.py"
        script.write_text(code)  # exactly as printed
        run = subprocess.run([python, str(script)], cwd=where, capture_output=True, text=True, env=env)
        assert run.returncode == 0, run.stderr
        assert run.stderr == "", run.stderr
        if k == 0:
            assert " W of cooling for " in run.stdout and "COP 0." in run.stdout, run.stdout
