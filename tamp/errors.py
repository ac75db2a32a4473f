"""The one exception root of tamp and its few specific kinds.

Every error a user can cause (a bad file, a bad option, an unsupported planner request)
is a ``TampError``; the CLI prints its message on one line and exits with code 2.
"""


def one_line(text: str) -> str:
    """``text`` with its control characters escaped, so an error stays one line."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class TampError(Exception):
    """Root of every error tamp raises on purpose."""


class InstanceError(TampError):
    """A problem instance is malformed; the message names the file, field and value."""

    def __init__(self, field: str, message: str, source: str | None = None) -> None:
        self.field = field
        self.source = source
        where = f"{one_line(source)}: " if source else ""
        super().__init__(f"{where}field '{one_line(field)}': {one_line(message)}")


class EncodingError(TampError):
    """An instance cannot be encoded (e.g. an impossible belief context)."""


class PlannerError(TampError):
    """A planner cannot be used as asked (unknown name, unsupported encoding)."""


class UnsupportedError(PlannerError):
    """A planner was asked to solve an encoding it cannot handle."""
