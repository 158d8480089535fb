"""pytest puts this folder (no __init__.py) on the import path itself, so the tests import
support.py directly; the project's package (stirling) is installed in the venv (scripts/setup)."""

import support


def pytest_sessionfinish(session, exitstatus):
    support.cleanup()
