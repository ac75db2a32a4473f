"""What the executive needs from a world: observe the table, execute a domain action.

The same ``World`` protocol serves the abstract world (which samples the stochastic
model of belief-domain.md section 5) and a physical simulation; the executive never
reads a world's truth, only the ``Outcome`` of what it did.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Protocol

from tamp.encodings.actions import DomainAction
from tamp.errors import TampError
from tamp.instance import Instance

Point = tuple[float, float, float]

_ACTION_RE = re.compile(r"^\s*([a-z_]+)\s*(?:\(([^()]*)\))?\s*$")
_ARITY = {
    "observe_table": 0,
    "assume_pose": 2,
    "pick": 1,
    "show_blob": 1,
    "receive_feedback": 2,
    "insert": 2,
}


def parse_action(text: str) -> DomainAction:
    """A domain action from its printed form, e.g. ``assume_pose(catcher, cavity:star5)``."""
    m = _ACTION_RE.match(text)
    if m is None:
        raise TampError(f"not an action: {text!r}")
    name, inner = m.group(1), m.group(2)
    args = tuple(a.strip() for a in inner.split(",")) if inner and inner.strip() else ()
    if name not in _ARITY:
        raise TampError(f"unknown action {name!r} in {text!r} (known: {', '.join(_ARITY)})")
    if len(args) != _ARITY[name] or any(not a for a in args):
        raise TampError(f"{name} takes {_ARITY[name]} arguments, got {text!r}")
    return DomainAction(name, args)


@dataclass(frozen=True)
class TableObservation:
    """One look at the table: a noisy 3-D centroid (m) for every blob lying on it."""

    centroids: tuple[tuple[str, Point], ...]


@dataclass(frozen=True)
class Outcome:
    """What came of one executed action.

    ``success``: the action did what it should (the grasp held, the piece fitted);
    ``table``: the observation of observe_table; ``rotation_deg`` and ``similarity``
    (shape id -> value, the held blob's fresh row) come with show_blob; ``answer`` is
    the user's reply to receive_feedback.
    """

    success: bool
    table: TableObservation | None = None
    rotation_deg: float | None = None
    similarity: tuple[tuple[str, float], ...] = ()
    answer: str | None = None
    message: str = ""


class World(Protocol):
    """A world the executive acts in."""

    def reset(self, instance: Instance) -> None:
        """Start an episode on ``instance`` (a world may read its truth; planners do not)."""
        ...

    def observe_table(self) -> TableObservation:
        """Look at the table."""
        ...

    def execute(self, action: DomainAction) -> Outcome:
        """Do one domain action and report what happened."""
        ...
