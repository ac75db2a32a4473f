"""The motion layer's vocabulary: arms, the station state it plans in, targets, results, errors.

Everything here is plain data (no pydrake objects except the returned trajectory), so the
Drake world can build a ``MotionState`` from its simulator and belief without touching the
planning models.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from tamp.errors import TampError

Joints = tuple[float, float, float, float, float, float, float]
"""A configuration of one WAM (joints 1..7, radians)."""


class Arm(StrEnum):
    """The two WAMs (their model instance names in the station)."""

    PICKER = "picker"
    CATCHER = "catcher"

    @property
    def other(self) -> Arm:
        return Arm.CATCHER if self is Arm.PICKER else Arm.PICKER


def joints(values: Iterable[float]) -> Joints:
    """Seven finite joint values as a ``Joints`` tuple; ValueError otherwise."""
    out = tuple(float(v) for v in values)
    if len(out) != 7 or not all(math.isfinite(v) for v in out):
        raise ValueError(f"expected 7 finite joint values, got {out!r}")
    return out  # type: ignore[return-value]


@dataclass(frozen=True)
class TablePiece:
    """A piece on the table where the belief puts it: centroid (x, y) in the world, yaw."""

    label: str
    x: float
    y: float
    yaw_deg: float = 0.0
    shape: str | None = None
    """The shape assumed for the grasp's symmetry (None: no symmetry but the gripper's)."""


@dataclass(frozen=True)
class HeldPiece:
    """The piece in the gripper: its shape and its pose in the gripper's TCP frame.

    ``yaw_deg`` is the angle about the TCP's z axis (the approach axis) from the TCP's x axis
    to the piece's x axis; the piece's z axis is opposite the TCP's (a top-down grasp) and its
    centroid lies ``offset`` from the TCP (zero when gripped at its middle).
    """

    label: str
    shape: str
    yaw_deg: float
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class MotionState:
    """What the motion layer needs to know of the station at the start of a motion."""

    picker: Joints
    catcher: Joints
    pieces: tuple[TablePiece, ...] = ()
    """The pieces on the table (not the held one), at their estimated poses."""
    held: HeldPiece | None = None
    gripper_opening: float = 0.035
    """Finger position (distance of each pad from the centre line), metres."""

    def arm(self, arm: Arm) -> Joints:
        return self.picker if arm is Arm.PICKER else self.catcher

    def with_arm(self, arm: Arm, q: Sequence[float]) -> MotionState:
        from dataclasses import replace

        if arm is Arm.PICKER:
            return replace(self, picker=joints(q))
        return replace(self, catcher=joints(q))

    def piece(self, label: str) -> TablePiece:
        for p in self.pieces:
            if p.label == label:
                return p
        known = ", ".join(p.label for p in self.pieces) or "none"
        raise MotionError(
            MotionFailure.INVALID, f"no piece {label!r} on the table (on the table: {known})"
        )


class PoseKind(StrEnum):
    """The qualitative poses (domain poses plus the steps of a grasp and an insertion)."""

    NEUTRAL = "neutral"
    SHOW = "show"
    PRE_GRASP = "pre_grasp"
    GRASP = "grasp"
    LIFT = "lift"
    RETREAT = "retreat"
    PRE_INSERT = "pre_insert"
    INSERT = "insert"
    CAVITY = "cavity"
    JOINTS = "joints"


PICKER_POSES = frozenset(
    {
        PoseKind.NEUTRAL,
        PoseKind.SHOW,
        PoseKind.PRE_GRASP,
        PoseKind.GRASP,
        PoseKind.LIFT,
        PoseKind.RETREAT,
        PoseKind.PRE_INSERT,
        PoseKind.INSERT,
        PoseKind.JOINTS,
    }
)
CATCHER_POSES = frozenset({PoseKind.NEUTRAL, PoseKind.CAVITY, PoseKind.JOINTS})


@dataclass(frozen=True)
class Target:
    """Where a motion should end. Build one with the class methods."""

    kind: PoseKind
    piece: str | None = None
    """Table piece label (PRE_GRASP, GRASP)."""
    cavity: str | None = None
    """Shape id of the cavity (PRE_INSERT, INSERT, CAVITY)."""
    q: Joints | None = None
    """Explicit configuration (JOINTS)."""

    @classmethod
    def neutral(cls) -> Target:
        return cls(PoseKind.NEUTRAL)

    @classmethod
    def show(cls) -> Target:
        return cls(PoseKind.SHOW)

    @classmethod
    def pre_grasp(cls, piece: str) -> Target:
        return cls(PoseKind.PRE_GRASP, piece=piece)

    @classmethod
    def grasp(cls, piece: str) -> Target:
        return cls(PoseKind.GRASP, piece=piece)

    @classmethod
    def lift(cls) -> Target:
        return cls(PoseKind.LIFT)

    @classmethod
    def retreat(cls) -> Target:
        """Back the TCP out along its approach axis (after releasing a piece into a cavity:
        the domain's "oversphere")."""
        return cls(PoseKind.RETREAT)

    @classmethod
    def pre_insert(cls, cavity: str) -> Target:
        return cls(PoseKind.PRE_INSERT, cavity=cavity)

    @classmethod
    def insert(cls, cavity: str) -> Target:
        return cls(PoseKind.INSERT, cavity=cavity)

    @classmethod
    def present_cavity(cls, cavity: str) -> Target:
        return cls(PoseKind.CAVITY, cavity=cavity)

    @classmethod
    def joints(cls, q: Sequence[float]) -> Target:
        return cls(PoseKind.JOINTS, q=joints(q))

    def __str__(self) -> str:
        arg = self.piece or self.cavity or (None if self.q is None else _fmt(self.q))
        return self.kind.value if arg is None else f"{self.kind.value}({arg})"


class MotionFailure(StrEnum):
    """Why a motion could not be planned (a closed set)."""

    INVALID = "invalid"
    """The request itself is wrong (unknown piece or cavity, a pose the arm has not)."""
    START_IN_COLLISION = "start_in_collision"
    UNREACHABLE = "unreachable"
    """No collision-free IK solution inside the joint limits."""
    GOAL_IN_COLLISION = "goal_in_collision"
    OPTIMISATION_FAILED = "optimisation_failed"
    """Every trajectory method failed within the budget."""
    TIMEOUT = "timeout"


class MotionError(TampError):
    """A motion cannot be planned; ``failure`` says which kind, the message what to change."""

    def __init__(self, failure: MotionFailure, message: str) -> None:
        self.failure = failure
        super().__init__(f"motion {failure.value}: {message}")


class Method(StrEnum):
    """How a trajectory was found."""

    STATIONARY = "stationary"
    """Start and goal coincide: a zero-length motion."""
    STRAIGHT = "straight"
    """The straight joint-space path (the optimum of the unconstrained problem) was clear."""
    KTO = "kto"
    """KinematicTrajectoryOptimization with collision constraints."""
    SAMPLED = "sampled"
    """A sampled (RRT-Connect) path, smoothed by KinematicTrajectoryOptimization."""


@dataclass(frozen=True)
class MotionChecks:
    """The checks a returned trajectory passed."""

    min_clearance: float
    """Smallest signed distance (m) between the moving arm (with what it holds) and anything
    else, over the fine check's samples."""
    samples: int
    """Configurations the fine collision check evaluated."""
    max_step: float
    """Largest bound (m) on how far any point of the arm moved between two samples."""
    max_velocity_ratio: float
    """max |qdot_i| / limit_i over the dense sampling of the retimed trajectory (<= 1)."""
    max_acceleration_ratio: float
    position_margin: float
    """Smallest distance (rad) of the path from a joint limit."""


@dataclass(frozen=True, eq=False)
class Motion:
    """A planned, checked, time-parameterised motion of one arm."""

    arm: Arm
    target: Target
    start: Joints
    goal: Joints
    trajectory: Any
    """A pydrake Trajectory (7 rows, time from 0 to ``duration``)."""
    path: Any
    """The geometric path it retimes: a pydrake Trajectory over s in [0, 1]."""
    duration: float
    optimal_duration: float
    """TOPPRA's time-optimal duration of the same path; ``duration`` exceeds it only when the
    dense limit check asked for a uniform slow-down."""
    method: Method
    tries: int
    """Trajectory optimisations run (0 for a straight or stationary motion)."""
    ik_time: float
    plan_time: float
    """Seconds for the goal's IK and for the path (optimisation, checks, retiming)."""
    checks: MotionChecks
    path_duration: float | None = None
    """The optimiser's own duration for its path (None for a straight path)."""
    grasp: HeldPiece | None = None
    """For PRE_GRASP and GRASP: the held piece the grasp gives (its planned yaw in the TCP)."""
    notes: tuple[str, ...] = field(default=())
    """What was tried before the method that succeeded."""

    def sample(self, t: float) -> tuple[float, ...]:
        """The arm's joints at time ``t`` (clamped to [0, duration])."""
        value = self.trajectory.value(min(max(t, 0.0), self.duration))
        return tuple(float(v) for v in value.ravel())


def _fmt(q: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:.3f}" for v in q) + ")"
