"""Disturbances of the Drake world (plain data: the CLI reads their ranges without loading
Drake): the thesis's "small displacements", seeded."""

from __future__ import annotations

import math
from dataclasses import dataclass

from tamp.errors import TampError

MAX_DISTURBANCE = 0.02
"""m: the largest push a disturbance may give a piece (beyond it, a push is a new layout)."""
DEFAULT_DISTURBANCE = 0.005
"""m: the documented default level of ``--disturbance``: pushes of up to 5 mm, the thesis's
"small displacements"."""
DEFAULT_DISTURBANCE_RATE = 0.1
"""Chance, after each action, that a disturbance pushes one piece on the table."""


@dataclass(frozen=True)
class Disturbances:
    """What the world does to itself between actions, seeded (the thesis's small
    displacements): after each action, with probability ``rate``, one piece on the table is
    pushed by up to ``push`` metres in a random direction."""

    push: float = 0.0
    rate: float = DEFAULT_DISTURBANCE_RATE

    def __post_init__(self) -> None:
        if not (math.isfinite(self.push) and 0.0 <= self.push <= MAX_DISTURBANCE):
            raise TampError(
                f"disturbance: push must lie in [0, {MAX_DISTURBANCE}] m, got {self.push}"
            )
        if not (math.isfinite(self.rate) and 0.0 <= self.rate <= 1.0):
            raise TampError(f"disturbance: rate must lie in [0, 1], got {self.rate}")

    @property
    def active(self) -> bool:
        return self.push > 0.0 and self.rate > 0.0
