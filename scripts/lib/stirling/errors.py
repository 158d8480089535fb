"""The one exception a user sees as a single line (standard library only)."""


class UserError(Exception):
    """A refusal, a bad value, a bad name or a bad file: the verbs print the message as one line
    on stderr and exit non-zero, without a traceback (unless --debug)."""
