"""Between encoded action instances and the domain's actions (docs/domain.md section 4).

An encoded action carries bookkeeping parameters (belief levels, contexts, steps,
the pose it leaves); the domain action is what a robot or the executive does:
``observe_table``, ``pick(d1)``, ``assume_pose(catcher, cavity:star5)``, ...
"""

from __future__ import annotations

from dataclasses import dataclass

from tamp.domain.actions import (
    Action,
    ActionName,
    AssumePose,
    Insert,
    ObserveTable,
    Pick,
    Pose,
    ReceiveFeedback,
    Robot,
    ShowBlob,
    cavity,
)
from tamp.errors import TampError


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


def _pose(obj: str) -> Pose:
    """The pose a PDDL pose object stands for (``cavity_star5`` is ``cavity:star5``)."""
    return cavity(obj.removeprefix("cavity_")) if obj.startswith("cavity_") else Pose.parse(obj)


def to_domain(action: GroundAction) -> Action:
    """Drop the bookkeeping parameters of an encoded action."""
    a = action.args
    match action.name:  # the encodings name their primitives as the domain's actions
        case ActionName.ASSUME_POSE:
            return AssumePose(Robot(a[0]), _pose(a[2]))
        case ActionName.OBSERVE_TABLE:
            return ObserveTable()
        case ActionName.PICK:
            return Pick(a[0])
        case ActionName.SHOW_BLOB:
            return ShowBlob(a[0])
        case ActionName.RECEIVE_FEEDBACK:
            return ReceiveFeedback(a[0], a[1])
        case ActionName.INSERT | "insert_committed":
            return Insert(a[0], a[1])
    raise TampError(f"not an action of the shape-sorter domain: {action}")
