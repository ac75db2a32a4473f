"""Blobs on the table as the Drake world has seen them: what each look reported, and which
perceived blob is which known one from one look to the next."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import linear_sum_assignment

from tamp.perception.observation import PerceivedBlob, resting_point

RELOCATE_DISTANCE = 0.2
"""m: a blob seen again this far from where it was is still taken for the same blob when its
colour leaves no other candidate (a dropped piece)."""


@dataclass
class Tracked:
    """What the world has seen of a blob on the table (its own looks, as reported)."""

    colour: str
    seen: list[tuple[float, float, float]] = field(default_factory=list)
    best: PerceivedBlob | None = None

    @property
    def position(self) -> tuple[float, float, float]:
        p = np.mean(np.asarray(self.seen), axis=0)
        return (float(p[0]), float(p[1]), float(p[2]))

    def restart(self, blob: PerceivedBlob) -> None:
        """The blob was found somewhere new (after a miss, a drop or a push): forget the
        looks from where it was."""
        self.seen = [resting_point(blob)]
        self.best = blob


def assign(blobs: Sequence[PerceivedBlob], known: dict[str, Tracked]) -> dict[str, PerceivedBlob]:
    """Known blob id -> the perceived blob taken for it: per colour, the assignment of least
    total distance; a pair farther than RELOCATE_DISTANCE is not made."""
    out: dict[str, PerceivedBlob] = {}
    for colour in sorted({t.colour for t in known.values()}):
        ids = [k for k, t in known.items() if t.colour == colour]
        seen = [b for b in blobs if b.colour == colour]
        if not ids or not seen:
            continue
        cost = np.array(
            [[np.linalg.norm(np.subtract(resting_point(b), known[k].position)) for b in seen]
             for k in ids]
        )  # fmt: skip
        for r, c in zip(*linear_sum_assignment(cost), strict=True):
            if cost[r, c] <= RELOCATE_DISTANCE:
                out[ids[r]] = seen[c]
    return out


def unclaimed(
    blobs: Sequence[PerceivedBlob], known: dict[str, Tracked], label: str
) -> PerceivedBlob | None:
    """A blob of ``label``'s colour that no other known blob accounts for, the nearest to
    where ``label`` was: a dropped piece can land farther than RELOCATE_DISTANCE away (from
    the SHOW pose, a third of a metre beyond the pieces). None when there is none."""
    found = assign(blobs, {k: t for k, t in known.items() if k != label})
    taken = {id(b) for b in found.values()}
    colour = known[label].colour
    free = [b for b in blobs if b.colour == colour and id(b) not in taken]
    if not free:
        return None
    where = np.asarray(known[label].position)
    return min(free, key=lambda b: float(np.linalg.norm(np.subtract(resting_point(b), where))))
