"""Every command that the documentation and the presets cite exists: each `scripts/VERB` with
the options given to it (in its --help), each `cargo run --example NAME` and `--bin NAME`, each
test file, each `python -m stirling.MODULE` and each console command (`stirling-VERB`). Read from
the README, the documentation pages' sources, the presets and the calibration data."""

import re
import subprocess
from functools import lru_cache
from pathlib import Path

import pytest

from support import ROOT

SOURCES = [ROOT / "README.md", *sorted((ROOT / "modelDescription").glob("documentation/*.md")),
           *sorted((ROOT / "modelDescription").glob("presets/*.ssv")),
           *sorted((ROOT / "modelDescription").glob("calibration/*.csv"))]


def citing_lines():
    for path in SOURCES:
        text = path.read_text()
        # a shell line continued with a backslash is one command
        text = re.sub(r"\\\n\s*", " ", text)
        for number, line in enumerate(text.splitlines(), 1):
            yield path.relative_to(ROOT), number, line


@lru_cache(maxsize=None)
def help_of(verb: str) -> str:
    r = subprocess.run([str(ROOT / "scripts" / verb), "--help"], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert r.returncode == 0, f"scripts/{verb} --help: {r.stderr}"
    return r.stdout


def verb_problems(lines) -> tuple[int, list[str]]:
    """(how many verbs are cited, what is wrong with them) in (where, line number, text) lines."""
    cited, problems = 0, []
    for where, number, line in lines:
        for m in re.finditer(r"(?:\./)?scripts/([a-z][a-z-]*)((?:\s+(?:'[^']*'|\"[^\"]*\"|[^\s`|;)]+))*)", line):
            verb = m.group(1)
            if verb == "lib":
                continue
            cited += 1
            if not (ROOT / "scripts" / verb).is_file():
                problems.append(f"{where}:{number}: scripts/{verb} does not exist")
                continue
            for option in re.findall(r"(?<![\w-])(--[a-z][a-z-]*)", m.group(2)):
                if option not in help_of(verb):
                    problems.append(f"{where}:{number}: scripts/{verb} has no option {option}")
    return cited, problems


def test_every_cited_verb_and_its_options_exist():
    cited, problems = verb_problems(citing_lines())
    assert cited > 10 and problems == [], "\n".join(problems)


def test_every_cited_example_binary_test_module_and_command_exists():
    scripts = (ROOT / "scripts" / "lib" / "pyproject.toml").read_text()
    for where, number, line in citing_lines():
        for name in re.findall(r"--example\s+([\w-]+)", line):
            assert (ROOT / "examples" / f"{name}.rs").is_file(), f"{where}:{number}: no example {name}"
        for name in re.findall(r"--bin\s+([\w-]+)", line):
            assert (ROOT / "src" / "bin" / f"{name}.rs").is_file(), f"{where}:{number}: no binary {name}"
        for path in re.findall(r"\btests/[\w/.-]+\.(?:rs|py|c)\b", line):
            assert (ROOT / path).is_file(), f"{where}:{number}: {path} does not exist"
        for module in re.findall(r"python -m (stirling\.[\w.]+)", line):
            assert (ROOT / "scripts" / "lib" / Path(*module.split("."))).with_suffix(".py").is_file(), \
                f"{where}:{number}: no module {module}"
        for command in re.findall(r"`(stirling-[a-z-]+)`", line):
            assert re.search(rf"^{command} = ", scripts, re.M), f"{where}:{number}: no console command {command}"


def test_the_check_finds_a_missing_verb_or_option():
    lines = [("cited.md", 1, "run `scripts/nosuch --x 1`"), ("cited.md", 2, "`./scripts/run --no-such-option 3`"),
             ("cited.md", 3, "`./scripts/run --stop-time 3`")]
    assert verb_problems(lines) == (3, ["cited.md:1: scripts/nosuch does not exist",
                                        "cited.md:2: scripts/run has no option --no-such-option"])
