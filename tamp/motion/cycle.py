"""The motions of one grasp-and-insert cycle, in the order the domain's actions need them:
pick (PRE_GRASP, GRASP, close, LIFT), show_blob (SHOW, then NEUTRAL), the catcher presents
the cavity, insert (PRE_INSERT, INSERT, open, RETREAT, NEUTRAL), the catcher back to
NEUTRAL. ``tamp motion`` shows it; the benchmark times it step by step.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from tamp.motion.planner import MotionPlanner
from tamp.motion.types import (
    Arm,
    Motion,
    MotionError,
    MotionFailure,
    MotionState,
    PoseKind,
    Target,
)


def cycle_steps(label: str, cavity: str) -> list[tuple[Arm, Target]]:
    return [
        (Arm.PICKER, Target.pre_grasp(label)),
        (Arm.PICKER, Target.grasp(label)),
        (Arm.PICKER, Target.lift()),
        (Arm.PICKER, Target.show()),
        (Arm.PICKER, Target.neutral()),
        (Arm.CATCHER, Target.present_cavity(cavity)),
        (Arm.PICKER, Target.pre_insert(cavity)),
        (Arm.PICKER, Target.insert(cavity)),
        (Arm.PICKER, Target.retreat()),
        (Arm.PICKER, Target.neutral()),
        (Arm.CATCHER, Target.neutral()),
    ]


def after(planner: MotionPlanner, state: MotionState, motion: Motion) -> MotionState:
    """The state once ``motion`` ran: the arm at its goal; a GRASP closes the fingers on the
    piece, an INSERT lets it go into the cavity."""
    state = state.with_arm(motion.arm, motion.goal)
    if motion.target.kind is PoseKind.GRASP:
        return planner.state_after_grasp(state, motion)
    if motion.target.kind is PoseKind.INSERT:
        return replace(state, held=None)
    return state


@dataclass(frozen=True)
class Cycle:
    motions: tuple[Motion, ...]
    final: MotionState

    @property
    def duration(self) -> float:
        return sum(m.duration for m in self.motions)


def grasp_and_insert(
    planner: MotionPlanner,
    state: MotionState,
    label: str,
    cavity: str | None = None,
    budget_s: float | None = None,
) -> Cycle:
    """Plan the whole cycle for table piece ``label`` into ``cavity`` (default: its shape);
    the first MotionError ends it (its message says which step)."""
    piece = state.piece(label)
    cavity = cavity or piece.shape
    if cavity is None:
        raise MotionError(MotionFailure.INVALID, f"piece {label!r} has no shape: name a cavity")
    motions = []
    for k, (arm, target) in enumerate(cycle_steps(label, cavity)):
        try:
            motion = planner.plan_motion(state, arm, target, budget_s)
        except MotionError as e:
            raise MotionError(e.failure, f"step {k + 1} ({arm.value} {target}): {e}") from None
        motions.append(motion)
        state = after(planner, state, motion)
    return Cycle(tuple(motions), state)
