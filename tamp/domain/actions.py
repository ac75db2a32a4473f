"""The actions of the shape-sorter domain (docs/domain.md section 4), as a robot does them.

``observe_table``, ``pick(d1)``, ``assume_pose(catcher, cavity:star5)``, ...: the printed
form is what plans, logs and the CLI show; ``parse_action`` reads it back.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from tamp.errors import TampError

_ACTION_RE = re.compile(r"^\s*([a-z_]+)\s*(?:\(([^()]*)\))?\s*$")
_ARITY = {
    "observe_table": 0,
    "assume_pose": 2,
    "pick": 1,
    "show_blob": 1,
    "receive_feedback": 2,
    "insert": 2,
}


@dataclass(frozen=True)
class DomainAction:
    name: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return f"{self.name}({', '.join(self.args)})" if self.args else self.name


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
