"""The simulator's ground truth: what the simulation knows and a robot does not.

Drake's manipulation station marks such outputs as existing "in the simulation, but not on
the real robot" (contact results, true poses, labels). ``GroundTruth`` is this project's one
seam for them: the true pose and shape of every piece, which piece the finger pads touch, and
the experimenter's hand (putting a piece somewhere, pushing it). ``SimStation.truth`` is the
only way to it. The Drake world's decisions never use it: only its simulated user (who knows
the shape they see), its recorder and its metrics do, and a test checks every caller.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import RigidBody
from pydrake.systems.framework import Context

from tamp.errors import TampError
from tamp.sim.gripper import ContactWatch


class GroundTruth:
    """Read-only truth of a running ``SimStation`` plus the experimenter's hand (module
    docstring). Built by the station; ``place`` and ``wake`` are its callbacks."""

    def __init__(
        self,
        plant: MultibodyPlant,
        plant_context: Context,
        pieces: Mapping[str, RigidBody],
        shapes: Mapping[str, str],
        contacts: ContactWatch,
        place: Callable[[str, RigidTransform], None],
        asleep: Callable[[], frozenset[str]],
        parked: Callable[[], frozenset[str]],
    ) -> None:
        self._plant = plant
        self._context = plant_context
        self._pieces = pieces
        self._shapes = shapes
        self._contacts = contacts
        self._place = place
        self._asleep = asleep
        self._parked = parked

    @property
    def pieces(self) -> tuple[str, ...]:
        return tuple(self._pieces)

    def shape_of(self, label: str) -> str:
        self._body(label)
        return self._shapes[label]

    def piece_pose(self, label: str) -> RigidTransform:
        return self._body(label).EvalPoseInWorld(self._context)

    def piece_poses(self) -> dict[str, RigidTransform]:
        return {label: self.piece_pose(label) for label in self._pieces}

    def held_piece(self) -> str | None:
        """The piece both finger pads touch (by contact), or None."""
        results: Any = self._plant.get_contact_results_output_port().Eval(self._context)
        return self._contacts.held(results)

    def asleep(self) -> frozenset[str]:
        return self._asleep()

    def in_ball(self) -> frozenset[str]:
        """Pieces that have fallen inside the ball (and been parked there)."""
        return self._parked()

    def set_piece_pose(self, label: str, X_WP: RigidTransform) -> None:
        """Put a piece at X_WP at rest, awake (fault injection: a dropped piece)."""
        self._body(label)
        self._place(label, X_WP)

    def shift_piece(self, label: str, dx: float, dy: float) -> None:
        """Push a piece by (dx, dy) m across the table (a disturbance)."""
        X = self.piece_pose(label)
        self.set_piece_pose(
            label, RigidTransform(X.rotation(), X.translation() + np.array([dx, dy, 0.0]))
        )

    def _body(self, label: str) -> RigidBody:
        try:
            return self._pieces[label]
        except KeyError:
            known = ", ".join(self._pieces) or "none"
            raise TampError(f"no piece {label!r} in the scene (pieces: {known})") from None
