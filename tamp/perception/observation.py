"""What perception reports, one observation per frame window, and its conversion to the
executive's types (``tamp.domain.observations``: ``TableObservation`` for observe_table, ``Outcome``
for show_blob).

A ``PerceivedBlob`` is the domain's blob (belief-domain section 1): a colour, a 3-D centroid,
a rotation estimate and a row of similarities to the shapes of its colour. Its ``centroid``
is the piece's own centroid (the prism's centre) in the world; the instance's positions are
the point on the table under it, which ``table_observation`` reports.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from tamp.domain.observations import Outcome, Point, TableObservation
from tamp.domain.shapes import PIECE_HEIGHT
from tamp.errors import TampError

ViewKind = Literal["table", "show", "cavity"]
Status = Literal["found", "not_found"]


@dataclass(frozen=True)
class ShapeScore:
    """A blob against one shape: similarity (eq. 5.1) and the best rotation (degrees, in
    [0, the shape's period))."""

    shape: str
    similarity: float
    rotation_deg: float


@dataclass(frozen=True)
class PerceivedBlob:
    """One detected blob. ``centroid``: the piece's centroid (m, world; for a cavity, the
    neighbourhood average of 5.3.3); ``face``: the centroid of the face the camera sees;
    ``pixel``: its image centroid (u, v); ``scores``: one per candidate shape (the shapes of
    its colour; every shape for a cavity), in ``tamp.shapes.SHAPES`` order."""

    colour: str
    centroid: Point
    face: Point
    pixel: tuple[float, float]
    area_px: int
    scores: tuple[ShapeScore, ...]

    @property
    def best(self) -> ShapeScore:
        """The most similar shape (the first of equals)."""
        return max(self.scores, key=lambda s: s.similarity)

    def similarity(self, shape: str) -> float:
        return next((s.similarity for s in self.scores if s.shape == shape), 0.0)

    def to_json(self) -> dict[str, Any]:
        return {
            "colour": self.colour,
            "centroid": [round(v, 6) for v in self.centroid],
            "face": [round(v, 6) for v in self.face],
            "pixel": [round(v, 2) for v in self.pixel],
            "area_px": self.area_px,
            "best": self.best.shape,
            "rotation_deg": round(self.best.rotation_deg, 3),
            "similarity": {s.shape: round(s.similarity, 6) for s in self.scores},
            "rotations_deg": {s.shape: round(s.rotation_deg, 3) for s in self.scores},
        }


@dataclass(frozen=True)
class TableView:
    """Every blob found on the table in one observation."""

    blobs: tuple[PerceivedBlob, ...]

    def to_json(self) -> dict[str, Any]:
        return {"view": "table", "blobs": [b.to_json() for b in self.blobs]}


@dataclass(frozen=True)
class HeldView:
    """A single object looked for where it should be: a piece the picker shows (``show``) or
    a cavity the catcher presents (``cavity``); ``blob`` is None exactly when not found."""

    kind: ViewKind
    status: Status
    blob: PerceivedBlob | None

    def __post_init__(self) -> None:
        if (self.status == "found") != (self.blob is not None):
            raise TampError(f"a {self.kind} view is 'found' exactly when it has a blob")

    def to_json(self) -> dict[str, Any]:
        return {
            "view": self.kind,
            "status": self.status,
            "blob": None if self.blob is None else self.blob.to_json(),
        }


def resting_point(blob: PerceivedBlob, piece_height: float = PIECE_HEIGHT) -> Point:
    """The point on the table under a resting piece's centroid (the instance's position)."""
    x, y, z = blob.centroid
    return (x, y, z - piece_height / 2)


def assign_ids(
    view: TableView,
    known: Mapping[str, tuple[str, Point]] | None = None,
    max_distance: float = 0.03,
) -> dict[int, str]:
    """Blob index -> blob id. With ``known`` (id -> (colour, position)), each blob takes the
    id of the nearest known blob of its colour (an optimal assignment per colour, within
    ``max_distance`` m); the rest, and every blob without ``known``, get fresh ids d1, d2, ...
    in the view's order, skipping ids in use."""
    from scipy.optimize import linear_sum_assignment

    out: dict[int, str] = {}
    known = known or {}
    for colour in sorted({b.colour for b in view.blobs}):
        idx = [i for i, b in enumerate(view.blobs) if b.colour == colour]
        ids = [k for k, (c, _) in known.items() if c == colour]
        if not ids:
            continue
        cost = np.array(
            [[np.linalg.norm(np.subtract(resting_point(view.blobs[i]), known[k][1])) for k in ids]
             for i in idx]
        )  # fmt: skip
        for r, c in zip(*linear_sum_assignment(cost), strict=True):
            if cost[r, c] <= max_distance:
                out[idx[r]] = ids[c]
    used = set(out.values()) | set(known)
    n = 1
    for i in range(len(view.blobs)):
        if i in out:
            continue
        while f"d{n}" in used:
            n += 1
        out[i] = f"d{n}"
        used.add(out[i])
    return out


def table_observation(view: TableView, ids: Mapping[int, str]) -> TableObservation:
    """The executive's observe_table result: each blob's resting point under its id."""
    return TableObservation(
        tuple((ids[i], resting_point(b)) for i, b in enumerate(view.blobs) if i in ids)
    )


def show_outcome(view: HeldView, candidates: Sequence[str] | None = None) -> Outcome:
    """The executive's show_blob result: the rotation of the best of ``candidates`` (the shapes
    still to insert, of the blob's colour; default: every score) and their similarity row."""
    if view.kind != "show":
        raise TampError(f"show_outcome needs a show view, got a {view.kind} view")
    if view.blob is None:
        return Outcome(False, message="the shown piece was not found")
    scores = [s for s in view.blob.scores if candidates is None or s.shape in candidates]
    if not scores:
        return Outcome(False, message=f"no candidate shape is {view.blob.colour}")
    best = max(scores, key=lambda s: s.similarity)
    return Outcome(
        True,
        rotation_deg=best.rotation_deg,
        similarity=tuple((s.shape, s.similarity) for s in scores),
    )
