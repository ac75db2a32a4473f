"""Between encoded action instances and the domain's actions (docs/domain.md section 4).

An encoded action carries bookkeeping parameters (belief levels, contexts, steps,
the pose it leaves); the domain action is what a robot or the executive does:
``observe_table``, ``pick(d1)``, ``assume_pose(catcher, cavity:star5)``, ...
"""

from __future__ import annotations

from dataclasses import dataclass

from tamp.domain.actions import DomainAction


@dataclass(frozen=True)
class GroundAction:
    """An encoded action instance as plain names (safe to send between processes)."""

    name: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f"{self.name}({', '.join(self.args)})"

    @classmethod
    def parse(cls, text: str) -> GroundAction:
        """The action ``str`` printed, e.g. ``pick(d1, k2)``."""
        name, _, inner = text.strip().removesuffix(")").partition("(")
        return cls(name.strip(), tuple(a.strip() for a in inner.split(",") if a.strip()))


def _pose(obj: str) -> str:
    return f"cavity:{obj[len('cavity_') :]}" if obj.startswith("cavity_") else obj


def to_domain(action: GroundAction) -> DomainAction:
    """Drop the bookkeeping parameters of an encoded action."""
    n, a = action.name, action.args
    if n == "assume_pose":
        return DomainAction(n, (a[0], _pose(a[2])))
    if n == "observe_table":
        return DomainAction(n)
    if n in ("pick", "show_blob"):
        return DomainAction(n, (a[0],))
    if n == "receive_feedback":
        return DomainAction(n, (a[0], a[1]))
    if n in ("insert", "insert_committed"):
        return DomainAction("insert", (a[0], a[1]))
    raise ValueError(f"not an action of the shape-sorter domain: {action}")
