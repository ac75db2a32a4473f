"""The one exception root of tamp and its few specific kinds.

Every error a user can cause (a bad file, a bad option, an unsupported planner request)
is a ``TampError``; the CLI prints its message on one line and exits with code 2.
"""

from __future__ import annotations


def one_line(text: str) -> str:
    """``text`` with its control characters escaped, so an error stays one line."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


class TampError(Exception):
    """Root of every error tamp raises on purpose."""


class InputError(TampError):
    """Bad input: a file or text that cannot be read, parsed or accepted. The one error type
    of every loader (instances, scenarios, suites, noise models) and its one argument order:

        InputError(field, message, source)

    ``field`` is the dotted path of the bad field (None: the input as a whole), ``message``
    says what is wrong with which value, ``source`` names the file (None: a loader that
    learns it later adds it with ``at``). The text reads '<source>: field '<field>': <message>',
    one line whatever the input held.
    """

    noun = "field"
    """How the message names ``field`` (a scenario says 'scenario key', a suite 'key')."""

    def __init__(self, field: str | None, message: str, source: str | None = None) -> None:
        self.field = field
        self.detail = message
        self.source = source
        where = f"{one_line(source)}: " if source else ""
        what = f"{self.noun} '{one_line(field)}': " if field is not None else ""
        super().__init__(f"{where}{what}{one_line(message)}")

    @property
    def key(self) -> str | None:
        """``field``, by the name the YAML loaders use."""
        return self.field

    def at(self, source: str) -> InputError:
        """This error naming ``source``, unless it names one already (same class)."""
        if self.source is not None:
            return self
        return type(self)(self.field, self.detail, source)


class InstanceError(InputError):
    """A problem instance is malformed (docs/domain.md section 2)."""


class ScenarioError(InputError):
    """A Drake scenario is malformed (docs/inputs.md)."""

    noun = "scenario key"


class SuiteError(InputError):
    """A benchmark suite or its options are bad."""

    noun = "key"


class EncodingError(TampError):
    """An instance cannot be encoded (e.g. an impossible belief context)."""


class PlannerError(TampError):
    """A planner cannot be used as asked (unknown name, unsupported encoding)."""


class UnsupportedError(PlannerError):
    """A planner was asked to solve an encoding it cannot handle."""
