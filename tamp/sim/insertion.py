"""Does a released piece go into a cavity? A judgement from the two poses and the outlines.

A cavity is the piece's outline scaled by ``CAVITY_SCALE`` (1.12) about its area centroid,
drawn in the tangent plane of the ball (frame ``cavity_<id>``: origin at the tangent point,
z the outward normal; drake_models/README.md). The cavities have no contact geometry, so
whether a piece passes is decided here rather than by contact: the piece is pushed in along
the cavity's normal, and it passes when

* its bottom face points into the cavity (the piece's z axis within 90 degrees of the
  cavity's normal),
* its lowest point lies between ``-DEPTH_TOLERANCE`` and ``MAX_STANDOFF`` above the
  tangent plane (it has been brought to the cavity, not released somewhere else), and
* its shadow along the normal (the union of the projected bottom and top faces and of the
  side walls between them: the prism as it slides in) lies inside the cavity outline.

The third test is exact for any pose: it uses the true outlines, so it knows the symmetry of
each shape (a pentagon turned by 72 degrees fits again). Geometry alone lets some pieces
through other shapes' cavities (the five-pointed star's tips are the pentagon's corners;
within a colour: the triangle through the hexagon's cavity, the trapezoid through the
pentagon's and the trapezium's at some angles); the domain counts an insertion into another
shape's cavity as a failure, so ``judge`` reports ``WRONG_SHAPE`` for those unless asked to
accept them. For a person, ``tolerances`` condenses it into two
numbers per shape, both from the outlines alone: the largest centring error that fits in
every direction at the exact angle (the largest disc by which the outline can be grown
inside the cavity), and the largest turn either way that fits when centred. The table in
drake_models/README.md lists them; a pose error within both is not always enough together,
so the judgement never uses them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from functools import cache
from typing import Any

import numpy as np
from pydrake.math import RigidTransform
from shapely import affinity
from shapely.geometry import MultiPolygon, Polygon
from shapely.ops import unary_union

from tamp.arrays import Array
from tamp.domain.shapes import CAVITY_SCALE, PIECE_HEIGHT, get_shape

MAX_STANDOFF = 0.03
"""m: the piece's lowest point may be this far outside the tangent plane when released (the
motion layer's insertion pose leaves 0.01)."""
DEPTH_TOLERANCE = 0.002
"""m: or this far inside it (the decal reaches 6 mm in)."""
_EPS = 1e-9


class InsertionStatus(StrEnum):
    """The judgement's outcome (a closed set)."""

    FITS = "fits"
    MISALIGNED = "misaligned"
    """Its shadow leaves the cavity outline (off centre, turned, tilted or the wrong shape)."""
    TOO_FAR = "too_far"
    """Not at the cavity: beyond MAX_STANDOFF, or sunk more than DEPTH_TOLERANCE into it."""
    WRONG_FACE = "wrong_face"
    """The piece's bottom face does not face the cavity."""
    WRONG_SHAPE = "wrong_shape"
    """Another shape's piece that would pass (the domain counts it as a failed insertion)."""


@dataclass(frozen=True)
class Insertion:
    """The judgement, with the pose errors of the piece in the cavity frame."""

    status: InsertionStatus
    piece_shape: str
    cavity_shape: str
    offset: float
    """m: the piece centroid's distance from the cavity's axis."""
    angle_deg: float
    """The piece's turn about the normal from the nearest symmetric equivalent of alignment."""
    tilt_deg: float
    """Angle between the piece's z axis and the cavity's normal."""
    standoff: float
    """m: height of the piece's lowest point above the tangent plane."""

    @property
    def fits(self) -> bool:
        return self.status is InsertionStatus.FITS


@cache
def outline(shape: str, scale: float = 1.0) -> Polygon:
    """The shape's outline (m) in its own frame, as a shapely polygon."""
    return Polygon([tuple(p) for p in get_shape(shape).polygon(scale)])


def cavity_outline(shape: str) -> Polygon:
    return outline(shape, CAVITY_SCALE)


def prism_vertices(shape: str) -> tuple[Array, Array]:
    """(bottom, top) vertices (N, 3) of the piece in its body frame (centroid origin)."""
    pts = get_shape(shape).polygon()
    h = PIECE_HEIGHT / 2
    n = len(pts)
    return np.column_stack([pts, np.full(n, -h)]), np.column_stack([pts, np.full(n, h)])


def shadow(shape: str, X_CP: RigidTransform) -> Polygon | MultiPolygon:
    """The piece's shadow on the cavity frame's x-y plane along its z axis."""
    R, p = X_CP.rotation().matrix(), X_CP.translation()
    bottom, top = (((R @ v.T).T + p)[:, :2] for v in prism_vertices(shape))
    parts = [Polygon(bottom).buffer(0), Polygon(top).buffer(0)]
    n = len(bottom)
    for i in range(n):
        j = (i + 1) % n
        quad = Polygon([bottom[i], bottom[j], top[j], top[i]])
        if quad.area > _EPS**2:
            parts.append(quad.buffer(0))
    return unary_union(parts)


def tilt_deg(r_zz: float) -> float:
    """Degrees between a rotated frame's z axis and the original's, from the rotation
    matrix's zz entry (clipped: rounding can put it a hair past 1)."""
    return math.degrees(math.acos(max(-1.0, min(1.0, float(r_zz)))))


def judge(
    piece_shape: str,
    X_WP: RigidTransform,
    cavity_shape: str,
    X_WC: RigidTransform,
    accept_other_shapes: bool = False,
) -> Insertion:
    """Whether the piece at X_WP passes into the cavity at X_WC (module docstring). A piece
    of another shape whose shadow fits is ``WRONG_SHAPE`` unless ``accept_other_shapes``."""
    X_CP = X_WC.inverse().multiply(X_WP)
    R, p = X_CP.rotation().matrix(), X_CP.translation()
    tilt = tilt_deg(R[2, 2])
    bottom, top = prism_vertices(piece_shape)
    lowest = float(min(((R @ v.T).T + p)[:, 2].min() for v in (bottom, top)))
    period = 360.0 / get_shape(piece_shape).symmetry
    yaw = math.degrees(math.atan2(R[1, 0], R[0, 0]))
    angle = (yaw + period / 2) % period - period / 2
    offset = float(math.hypot(p[0], p[1]))

    def result(status: InsertionStatus) -> Insertion:
        return Insertion(status, piece_shape, cavity_shape, offset, angle, tilt, lowest)

    if R[2, 2] <= 0.0:
        return result(InsertionStatus.WRONG_FACE)
    if not -DEPTH_TOLERANCE <= lowest <= MAX_STANDOFF:
        return result(InsertionStatus.TOO_FAR)
    inside = cavity_outline(cavity_shape).buffer(_EPS).contains(shadow(piece_shape, X_CP))
    if not inside:
        return result(InsertionStatus.MISALIGNED)
    if piece_shape != cavity_shape and not accept_other_shapes:
        return result(InsertionStatus.WRONG_SHAPE)
    return result(InsertionStatus.FITS)


@dataclass(frozen=True)
class Tolerance:
    """What a shape's cavity forgives (module docstring)."""

    shape: str
    offset: float
    """m: any centring error up to this fits at the exact angle."""
    angle_deg: float
    """Any turn up to this either way fits when centred."""


@cache
def tolerances(shape: str) -> Tolerance:
    piece, cavity = outline(shape), cavity_outline(shape).buffer(_EPS)

    def bisect(fits: Any, hi: float) -> float:
        lo = 0.0
        for _ in range(40):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if fits(mid) else (lo, mid)
        return lo

    offset = bisect(lambda r: cavity.contains(piece.buffer(r, quad_segs=32)), 0.01)

    def turned(a: float) -> bool:
        return all(
            cavity.contains(affinity.rotate(piece, s * a, origin=(0, 0), use_radians=True))
            for s in (1, -1)
        )

    angle = bisect(turned, math.radians(min(30.0, 180.0 / get_shape(shape).symmetry)))
    return Tolerance(shape, offset, math.degrees(angle))
