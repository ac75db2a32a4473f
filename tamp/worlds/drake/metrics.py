"""What the experimenter sees and does: the simulator's truth about each insertion (for the
report: where the piece really was, whether it really went in) and the disturbances.

With the simulated user (``tamp.worlds.drake.user``) and the recorder, this is the only
reader of ``tamp.sim.truth``; nothing here feeds a decision of the robot.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
from pydrake.math import RigidTransform

from tamp.domain.scene import TABLE_TOP_Z
from tamp.domain.shapes import PIECE_HEIGHT, get_shape
from tamp.sim.insertion import tilt_deg
from tamp.sim.truth import GroundTruth
from tamp.worlds.disturbances import Disturbances
from tamp.worlds.drake.touch import Search

ON_TABLE = 0.01
"""m: a piece whose centroid is within this of its resting height lies on the table."""
REST_Z = TABLE_TOP_Z + PIECE_HEIGHT / 2
"""m: the centroid height of a piece lying flat on the table."""


@dataclass
class InsertionRecord:
    """One insertion attempt: what the robot sensed beside the truth."""

    blob: str
    cavity: str
    true_shape: str | None
    offset_mm: float
    """The true piece centroid's distance from the cavity axis at the insertion pose."""
    angle_deg: float
    """Its true turn about the axis from the nearest symmetric equivalent of alignment."""
    tilt_deg: float
    sensed_in: bool = False
    partial: bool = False
    pushes: int = 0
    deepest_mm: float = 0.0
    true_in: bool = False
    """The piece was really inside the ball at the release check (``RELEASE_WAIT`` after the
    fingers opened)."""
    true_depth_mm: float = math.nan
    """How far the piece's bottom really got past the collar (at that check)."""
    in_ball_at_end: bool = False
    """The piece was inside the ball when the episode ended (``Metrics.finish``): one that
    was still sliding through the hole at the check may have fallen in since."""
    start_pose: RigidTransform | None = field(default=None, repr=False, compare=False)
    """X_WP at the start of the search (the true pose; not in ``as_dict``)."""
    cavity_pose: RigidTransform | None = field(default=None, repr=False, compare=False)
    piece: str | None = field(default=None, repr=False, compare=False)
    """The true piece held at the start (its scene label; not in ``as_dict``)."""

    @property
    def wrong_cavity(self) -> bool:
        return self.true_in and self.true_shape != self.cavity

    def as_dict(self) -> dict[str, Any]:
        out = asdict(self)
        del out["start_pose"], out["cavity_pose"], out["piece"]
        return out


class Metrics:
    """The experimenter (module docstring)."""

    def __init__(
        self, truth: GroundTruth, disturbances: Disturbances, rng: np.random.Generator
    ) -> None:
        self.truth = truth
        self.disturbances = disturbances
        self.rng = rng
        self.insertions: list[InsertionRecord] = []
        self.losses: list[dict[str, str]] = []
        """Every drop and every piece given up: where it truly lies (for the report)."""
        self._labels: dict[str, str] = {}  # blob -> the true piece it was when last held

    def before_insert(self, blob: str, cavity: str, X_WC: RigidTransform) -> InsertionRecord:
        label = self.truth.held_piece()
        if label is None:
            record = InsertionRecord(blob, cavity, None, math.nan, math.nan, math.nan)
        else:
            shape = self.truth.shape_of(label)
            X_WP = self.truth.piece_pose(label)
            X_CP = X_WC.inverse().multiply(X_WP)
            R, p = X_CP.rotation().matrix(), X_CP.translation()
            period = get_shape(shape).period_deg
            yaw = math.degrees(math.atan2(R[1, 0], R[0, 0]))
            record = InsertionRecord(
                blob, cavity, shape,
                offset_mm=1000 * float(math.hypot(p[0], p[1])),
                angle_deg=(yaw + period / 2) % period - period / 2,
                tilt_deg=tilt_deg(R[2, 2]),
                start_pose=X_WP, cavity_pose=X_WC, piece=label,
            )  # fmt: skip
        self.insertions.append(record)
        return record

    def finish(self) -> None:
        """At the episode's end: which inserted pieces are inside the ball now."""
        inside = self.truth.in_ball()
        for record in self.insertions:
            record.in_ball_at_end = record.piece is not None and record.piece in inside

    def after_insert(self, record: InsertionRecord, search: Search) -> InsertionRecord:
        record.sensed_in = search.went_in
        record.partial = search.partial
        record.pushes = len(search.pushes)
        record.deepest_mm = 1000 * search.deepest
        label = record.piece
        record.true_in = label is not None and label in self.truth.in_ball()
        if label is not None and record.cavity_pose is not None and not record.true_in:
            X_CP = record.cavity_pose.inverse().multiply(self.truth.piece_pose(label))
            bottom = float(X_CP.translation()[2]) - PIECE_HEIGHT / 2
            record.true_depth_mm = -1000 * bottom
        return record

    def picked(self, blob: str) -> None:
        """A grasp of ``blob`` held: remember which true piece it is."""
        label = self.truth.held_piece()
        if label is not None:
            self._labels[blob] = label

    def lost(self, blob: str, event: str) -> None:
        """Record where ``blob``'s piece truly lies after ``event`` (a drop, a give-up)."""
        label = self._labels.get(blob)
        if label is None:
            where = "never held, so not identified"
        elif label in self.truth.in_ball():
            where = "inside the ball"
        else:
            X = self.truth.piece_pose(label)
            x, y, z = (float(v) for v in X.translation())
            if z < TABLE_TOP_Z - PIECE_HEIGHT:
                where = "fallen off the table"
            elif abs(z - REST_Z) < ON_TABLE:
                tilt = tilt_deg(X.rotation().matrix()[2, 2])
                where = f"on the table at ({x:.3f}, {y:.3f}) m, tilted {tilt:.0f} deg"
            else:
                where = (
                    f"{1000 * (z - TABLE_TOP_Z):.0f} mm above the table top at ({x:.3f}, {y:.3f}) m"
                )
        shape = self.truth.shape_of(label) if label is not None else ""
        self.losses.append({"blob": blob, "event": event, "true_shape": shape, "where": where})

    def disturb(self) -> bool:
        """Maybe push one piece on the table (``Disturbances``); True if one was pushed."""
        d = self.disturbances
        if d.push <= 0.0 or d.rate <= 0.0 or self.rng.random() >= d.rate:
            return False
        held = self.truth.held_piece()
        on_table = [
            label
            for label, X in self.truth.piece_poses().items()
            if label != held and abs(float(X.translation()[2]) - REST_Z) < ON_TABLE
        ]
        if not on_table:
            return False
        victim = on_table[int(self.rng.integers(len(on_table)))]
        angle, size = self.rng.uniform(0.0, 2 * math.pi), self.rng.uniform(0.0, d.push)
        self.truth.shift_piece(victim, size * math.cos(angle), size * math.sin(angle))
        return True
