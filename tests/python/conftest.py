import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

import support  # noqa: E402


def pytest_sessionfinish(session, exitstatus):
    support.cleanup()
