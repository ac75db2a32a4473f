"""The actions of the shape-sorter domain (docs/domain.md section 4), as a robot does them.

Each action is a small frozen dataclass with typed fields; ``Action`` is their union, so a
``match`` over it with ``assert_never`` in the last case is checked by mypy for a missing
action. Poses are ``Pose`` values, never sliced strings. The printed form,
``observe_table``, ``pick(d1)``, ``assume_pose(catcher, cavity:star5)``, is what logs and
the CLI show; ``parse_action`` reads it back (at the edges of processes and files only).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, fields
from enum import StrEnum
from typing import ClassVar, assert_never

from tamp.errors import TampError


class ActionName(StrEnum):
    ASSUME_POSE = "assume_pose"
    OBSERVE_TABLE = "observe_table"
    PICK = "pick"
    SHOW_BLOB = "show_blob"
    RECEIVE_FEEDBACK = "receive_feedback"
    INSERT = "insert"


class Robot(StrEnum):
    PICKER = "picker"
    CATCHER = "catcher"


_CAVITY = "cavity:"
PICKER_POSE_NAMES = ("neutral", "show", "overtable", "oversphere")


@dataclass(frozen=True, order=True)
class Pose:
    """A named pose of an arm: the picker's neutral, show, overtable or oversphere; the
    catcher's neutral, or ``cavity:<shape>`` (that shape's cavity turned to the picker)."""

    name: str
    cavity: str | None = None  # the shape, for a cavity pose

    def __post_init__(self) -> None:
        if (self.name == "cavity") != bool(self.cavity):
            raise TampError(f"a cavity pose needs a shape, got {self.name!r}, {self.cavity!r}")
        if self.name != "cavity" and self.name not in PICKER_POSE_NAMES:
            raise TampError(f"unknown pose {self.name!r}")

    @classmethod
    def parse(cls, text: str) -> Pose:
        """``neutral``, ``show``, ``overtable``, ``oversphere`` or ``cavity:<shape>``."""
        if text.startswith(_CAVITY):
            shape = text.removeprefix(_CAVITY)
            if not shape:
                raise TampError(f"a cavity pose names its shape, got {text!r}")
            return cls("cavity", shape)
        if text not in PICKER_POSE_NAMES:
            known = ", ".join((*PICKER_POSE_NAMES, "cavity:<shape>"))
            raise TampError(f"unknown pose {text!r} (known: {known})")
        return cls(text)

    def __str__(self) -> str:
        return f"{_CAVITY}{self.cavity}" if self.cavity is not None else self.name


NEUTRAL = Pose("neutral")
SHOW = Pose("show")
OVERTABLE = Pose("overtable")
OVERSPHERE = Pose("oversphere")
PICKER_POSES = (NEUTRAL, SHOW, OVERTABLE, OVERSPHERE)


def cavity(shape: str) -> Pose:
    """The catcher pose that turns ``shape``'s cavity towards the picker."""
    return Pose("cavity", shape)


@dataclass(frozen=True)
class _Printed:
    """Prints as ``name(arg, ...)``, or the bare name without arguments."""

    name: ClassVar[ActionName]

    @property
    def args(self) -> tuple[str, ...]:
        """The arguments in their printed form."""
        return tuple(str(getattr(self, f.name)) for f in fields(self))

    def __str__(self) -> str:
        args = self.args
        return f"{self.name}({', '.join(args)})" if args else str(self.name)


@dataclass(frozen=True)
class AssumePose(_Printed):
    robot: Robot
    pose: Pose
    name: ClassVar[ActionName] = ActionName.ASSUME_POSE


@dataclass(frozen=True)
class ObserveTable(_Printed):
    name: ClassVar[ActionName] = ActionName.OBSERVE_TABLE


@dataclass(frozen=True)
class Pick(_Printed):
    blob: str
    name: ClassVar[ActionName] = ActionName.PICK


@dataclass(frozen=True)
class ShowBlob(_Printed):
    blob: str
    name: ClassVar[ActionName] = ActionName.SHOW_BLOB


@dataclass(frozen=True)
class ReceiveFeedback(_Printed):
    blob: str
    shape: str  # the planner's guess
    name: ClassVar[ActionName] = ActionName.RECEIVE_FEEDBACK


@dataclass(frozen=True)
class Insert(_Printed):
    blob: str
    shape: str
    name: ClassVar[ActionName] = ActionName.INSERT


Action = AssumePose | ObserveTable | Pick | ShowBlob | ReceiveFeedback | Insert
"""A domain action. Dispatch with ``match``; ``assert_never`` makes mypy check that no
action is missing."""

_ACTION_RE = re.compile(r"^\s*([a-z_]+)\s*(?:\(([^()]*)\))?\s*$")
_ARITY = {
    ActionName.ASSUME_POSE: 2,
    ActionName.OBSERVE_TABLE: 0,
    ActionName.PICK: 1,
    ActionName.SHOW_BLOB: 1,
    ActionName.RECEIVE_FEEDBACK: 2,
    ActionName.INSERT: 2,
}


def parse_action(text: str) -> Action:
    """A domain action from its printed form, e.g. ``assume_pose(catcher, cavity:star5)``."""
    m = _ACTION_RE.match(text)
    if m is None:
        raise TampError(f"not an action: {text!r}")
    raw, inner = m.group(1), m.group(2)
    args = tuple(a.strip() for a in inner.split(",")) if inner and inner.strip() else ()
    try:
        name = ActionName(raw)
    except ValueError:
        known = ", ".join(ActionName)
        raise TampError(f"unknown action {raw!r} in {text!r} (known: {known})") from None
    if len(args) != _ARITY[name] or any(not a for a in args):
        raise TampError(f"{name} takes {_ARITY[name]} arguments, got {text!r}")
    match name:
        case ActionName.ASSUME_POSE:
            if args[0] not in tuple(Robot):
                raise TampError(f"unknown robot {args[0]!r} in {text!r} (known: picker, catcher)")
            return AssumePose(Robot(args[0]), Pose.parse(args[1]))
        case ActionName.OBSERVE_TABLE:
            return ObserveTable()
        case ActionName.PICK:
            return Pick(args[0])
        case ActionName.SHOW_BLOB:
            return ShowBlob(args[0])
        case ActionName.RECEIVE_FEEDBACK:
            return ReceiveFeedback(args[0], args[1])
        case ActionName.INSERT:
            return Insert(args[0], args[1])
        case _:
            assert_never(name)
