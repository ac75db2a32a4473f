"""Does contact physics decide an insertion as the outlines do? A sweep of the Drake world's
push over offsets along the pads and turns about the cavity's axis, each judged twice: by the
robot's sensed outcome (``tamp.worlds.drake.touch``) and by the geometric judgement of the
true start pose (``tamp.sim.insertion.judge``, kept as this oracle only).

One Drake world per shape: a one-piece episode's seed whose piece has that shape; the piece
is picked once by the world itself, then for each (offset, turn) it is brought to its cavity
that far off and pushed once (``DrakeWorld.probe_insertion``), and backed out still held.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from tamp.domain.actions import (
    NEUTRAL,
    SHOW,
    Action,
    AssumePose,
    ObserveTable,
    Pick,
    Robot,
    ShowBlob,
    cavity,
)
from tamp.domain.shapes import PIECE_HEIGHT
from tamp.errors import TampError
from tamp.sim.insertion import judge
from tamp.worlds.drake import DrakeConfig, DrakeWorld, kit_and_layout

OFFSETS_MM = (0.0, 0.5, 1.0, 2.0, 3.0, 4.0)
TURNS_DEG = (0.0, 2.0, 5.0, 10.0)
SHAPES = ("hexagon", "triangle", "cross", "star5")
"""Two convex shapes and two non-convex ones (the cross and a star)."""
SHOWS = 3


@dataclass(frozen=True)
class Trial:
    shape: str
    offset_mm: float
    """Commanded shift along the pads."""
    turn_deg: float
    """Commanded turn about the cavity's axis."""
    true_offset_mm: float
    true_angle_deg: float
    true_tilt_deg: float
    judged: str
    """The oracle's status on the true start pose (``InsertionStatus``)."""
    judged_upright: str
    """The oracle on the same pose with its tilt taken out (turned upright about the centre
    of its bottom face): what a wrist that lets the walls straighten the piece needs."""
    sensed_in: bool
    depth_mm: float
    stopped: bool
    true_depth_mm: float
    """How far the piece's bottom really got past the collar (from its true pose)."""
    sim_s: float

    @property
    def fits(self) -> bool:
        return self.judged == "fits"

    @property
    def agrees(self) -> bool:
        return self.fits == self.sensed_in

    @property
    def agrees_upright(self) -> bool:
        return (self.judged_upright == "fits") == self.sensed_in


def seed_for(shape: str, search: int = 500) -> int:
    """The first seed whose one-piece kit is ``shape``."""
    for seed in range(search):
        if kit_and_layout(1, seed)[0] == (shape,):
            return seed
    raise TampError(f"no one-piece seed below {search} lays out a {shape}")


def sweep_shape(
    shape: str,
    offsets_mm: Sequence[float] = OFFSETS_MM,
    turns_deg: Sequence[float] = TURNS_DEG,
    progress: Callable[[], None] | None = None,
) -> list[Trial]:
    """Every (offset, turn) for one shape (module docstring)."""
    out = []
    with DrakeWorld(DrakeConfig(pieces=1, seed=seed_for(shape))) as world:
        world.reset()
        world.execute(ObserveTable())
        picked = world.execute(Pick("d1"))
        if not picked.success:
            raise TampError(f"the sweep could not pick its {shape}: {picked.message}")
        # As an episode would: show the piece (the shows measure where it sits in the hand),
        # then present the cavity.
        steps: tuple[Action, ...] = (
            AssumePose(Robot.PICKER, SHOW), *([ShowBlob("d1")] * SHOWS),
            AssumePose(Robot.PICKER, NEUTRAL), AssumePose(Robot.CATCHER, cavity(shape)),
        )  # fmt: skip
        for step in steps:
            done = world.execute(step)
            if not done.success:
                raise TampError(f"the sweep could not {step}: {done.message}")
        for offset in offsets_mm:
            for turn in turns_deg:
                t0 = world.sim.time
                push, record = world.probe_insertion(shape, offset / 1000, turn)
                assert record.start_pose is not None and record.cavity_pose is not None
                verdict = judge(shape, record.start_pose, shape, record.cavity_pose)
                upright = judge(shape, _upright(record.start_pose, record.cavity_pose), shape,
                                record.cavity_pose)  # fmt: skip
                trial = Trial(
                    shape, offset, turn, record.offset_mm, record.angle_deg, record.tilt_deg,
                    verdict.status.value, upright.status.value, push.went_in, 1000 * push.depth, push.stopped,
                    record.true_depth_mm, world.sim.time - t0,
                )  # fmt: skip
                out.append(trial)
                if progress is not None:
                    progress()
    return out


def _upright(X_WP: RigidTransform, X_WC: RigidTransform) -> RigidTransform:
    """X_WP turned upright in the cavity frame about the centre of the piece's bottom face."""
    X_CP = X_WC.inverse().multiply(X_WP)
    R, p = X_CP.rotation().matrix(), np.asarray(X_CP.translation())
    bottom = p - R[:, 2] * PIECE_HEIGHT / 2
    yaw = RotationMatrix.MakeZRotation(math.atan2(R[1, 0], R[0, 0]))
    return X_WC.multiply(RigidTransform(yaw, bottom + np.array([0.0, 0.0, PIECE_HEIGHT / 2])))


def agreement(trials: Sequence[Trial], upright: bool = False) -> float:
    if not trials:
        return math.nan
    return sum(t.agrees_upright if upright else t.agrees for t in trials) / len(trials)


def as_rows(trials: Sequence[Trial]) -> list[dict[str, object]]:
    return [asdict(t) | {"agrees": t.agrees, "agrees_upright": t.agrees_upright} for t in trials]


def timed_sweep(
    shapes: Sequence[str] = SHAPES,
    offsets_mm: Sequence[float] = OFFSETS_MM,
    turns_deg: Sequence[float] = TURNS_DEG,
    progress: Callable[[], None] | None = None,
) -> tuple[list[Trial], float]:
    start = time.perf_counter()
    trials = [t for s in shapes for t in sweep_shape(s, offsets_mm, turns_deg, progress)]
    return trials, time.perf_counter() - start
