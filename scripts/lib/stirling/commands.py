"""The console commands of the installed package (pyproject.toml's [project.scripts]): each runs a
verb's main() as scripts/VERB does, with one-line errors (stirling.cli.run_main), from any
folder. Installed from the wheel, they use the FMU the package carries and write report/ under
the current folder."""

from __future__ import annotations

from importlib import import_module


def _verb(module: str, name: str):
    def entry() -> None:
        from .cli import run_main

        run_main(import_module(f"stirling.{module}").main, name)

    entry.__name__ = name.replace("-", "_")
    entry.__doc__ = f"stirling-{name}: python -m stirling.{module}"
    return entry


run = _verb("run", "run")
sweep = _verb("sweep", "sweep")
cooldown = _verb("cooldown", "cooldown")
reproduce = _verb("reproduce", "reproduce")
docs = _verb("docs", "docs")
