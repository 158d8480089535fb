"""What every verb shares: one-line errors, the argument parser, the FMU's messages.

A verb's main() raises UserError (or lets the FMU's refusal through); run_main prints one line on
stderr, `VERB: message`, and exits non-zero. `--debug` (any verb) shows the traceback instead.
"""

from __future__ import annotations

import argparse
import os
import sys

from .errors import UserError


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors: `VERB: message (see --help)`."""

    def error(self, message):
        print(f"{self.prog}: {message} (see --help)", file=sys.stderr)
        sys.exit(2)


def parser(prog: str, doc: str | None, **kwargs) -> Parser:
    p = Parser(prog=prog, description=doc, formatter_class=argparse.RawDescriptionHelpFormatter, **kwargs)
    p.add_argument("--debug", action="store_true", help="show Python tracebacks (for bug reports)")
    return p


def one_line(text: str) -> str:
    return " ".join(str(text).split())


def run_main(main, verb: str) -> None:
    """Runs main() and turns every failure into one line on stderr and a non-zero exit."""
    debug = "--debug" in sys.argv[1:] or os.environ.get("STIRLING_DEBUG") == "1"
    try:
        main()
    except KeyboardInterrupt:
        print(f"{verb}: interrupted", file=sys.stderr)
        sys.exit(130)
    except SystemExit:
        raise
    except BaseException as e:  # noqa: BLE001 - every failure becomes one line
        if debug:
            raise
        print(f"{verb}: {message_of(e)}", file=sys.stderr)
        sys.exit(2 if isinstance(e, UserError) else 1)


def message_of(e: BaseException) -> str:
    if isinstance(e, UserError):
        return one_line(e)
    name = type(e).__name__
    if name == "FMICallException":
        return one_line(f"the FMU refused: {e}")
    if isinstance(e, (FileNotFoundError, PermissionError, IsADirectoryError)):
        return one_line(f"{e.strerror}: {e.filename}")
    if isinstance(e, OSError):
        return one_line(str(e))
    return one_line(f"internal error ({name}: {e}); run again with --debug for the traceback")


# The FMU logs its notices (a correlation's range left, an ignored input, ...) under the
# description's logNotice* categories, with fmi2OK unless notice_status escalates them.
NOTICE_CATEGORY_PREFIX = "logNotice"


def is_notice(status: int, category) -> bool:
    """Whether a log message is a notice for the user: a logNotice* category at any status below
    fmi2Error, or an fmi2Warning."""
    name = category.decode(errors="replace") if isinstance(category, bytes) else str(category or "")
    return status == 1 or (status == 0 and name.startswith(NOTICE_CATEGORY_PREFIX))


class FmuLog:
    """An fmpy logger that keeps the FMU's notices (see `is_notice`) and errors (status >=
    fmi2Error)."""

    def __init__(self):
        self.notices: list[str] = []
        self.errors: list[str] = []

    def __call__(self, component, instance_name, status, category, message):
        text = message.decode(errors="replace") if isinstance(message, bytes) else str(message)
        if status >= 2:
            self.errors.append(text)
        elif is_notice(status, category):
            self.notices.append(text)

    def refusal(self, e: BaseException) -> UserError:
        """The FMU's own reason for a refused call, as a UserError."""
        reason = "; ".join(dict.fromkeys(self.errors)) or str(e)
        return UserError(f"the FMU refused: {reason}")
