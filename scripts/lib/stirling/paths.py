"""Where the project's files are (standard library only: build-fmu imports it)."""

from __future__ import annotations

import os
from pathlib import Path

# The package is installed editable from scripts/lib/stirling, so the repository is three up.
ROOT = Path(__file__).resolve().parents[3]
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
# STIRLING_FMU names another package: the tests' full build, or the verbs' host-only one.
FMU_PATH = Path(os.environ.get("STIRLING_FMU") or TARGET / "fmu" / "StirlingCryocooler.fmu")
DESCRIPTION = ROOT / "modelDescription" / "modelDescription.xml"
PRESETS = ROOT / "modelDescription" / "presets"
DOCUMENTATION = ROOT / "modelDescription" / "documentation"
