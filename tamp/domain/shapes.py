"""The ten shape-sorter shapes: the single definition of every outline, colour and symmetry.

Piece meshes, cavity decals and perception templates all read their outlines from here, so
the three can never disagree (docs/scene.md section 6). Each outline is normalised: its area
centroid is at the origin, its farthest vertex lies exactly on the unit circle, and its
vertices run counter-clockwise with no repeated closing vertex.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from tamp.domain.colours import COLOUR_RGB, COLOURS

PIECE_HEIGHT = 0.03
"""Height of each prismatic piece, metres."""
PIECE_DIAMETER = 0.05
"""Diameter of the circle every piece outline fits, metres."""
PIECE_MASS = 0.05
"""Mass of each piece, kg."""
CAVITY_SCALE = 1.12
"""A cavity is the piece outline scaled by this factor, for insertion clearance."""


Outline = tuple[tuple[float, float], ...]


@dataclass(frozen=True)
class Shape:
    """One shape: its id, colour name, rotational symmetry order and normalised outline."""

    id: str
    colour: str
    symmetry: int
    outline: Outline

    def __post_init__(self) -> None:
        if self.colour not in COLOUR_RGB:
            raise ValueError(f"shape {self.id!r}: unknown colour {self.colour!r}")
        if self.symmetry < 1:
            raise ValueError(f"shape {self.id!r}: symmetry order must be >= 1")
        if len(self.outline) < 3:
            raise ValueError(f"shape {self.id!r}: outline needs at least 3 vertices")

    @property
    def period_deg(self) -> float:
        """Smallest rotation (degrees) mapping the outline onto itself: 360 / symmetry."""
        return 360.0 / self.symmetry

    @property
    def rgb(self) -> tuple[float, float, float]:
        """RGB (0..1) of this shape's colour."""
        return COLOUR_RGB[self.colour]

    def polygon(self, scale: float = 1.0) -> npt.NDArray[np.float64]:
        """Outline in metres, (N, 2), fitting a circle of diameter PIECE_DIAMETER * scale.

        Use ``scale=CAVITY_SCALE`` for a cavity.
        """
        return np.array(self.outline, dtype=np.float64) * (0.5 * PIECE_DIAMETER * scale)


def _signed_area_and_centroid(pts: npt.NDArray[np.float64]) -> tuple[float, np.ndarray]:
    """Shoelace signed area (positive when counter-clockwise) and area centroid."""
    x, y = pts[:, 0], pts[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * float(cross.sum())
    cx = float(((x + xn) * cross).sum()) / (6.0 * area)
    cy = float(((y + yn) * cross).sum()) / (6.0 * area)
    return area, np.array([cx, cy])


def _normalise(raw: list[tuple[float, float]]) -> Outline:
    """Centre on the area centroid, scale to max vertex radius 1, make counter-clockwise."""
    pts = np.array(raw, dtype=np.float64)
    area, centroid = _signed_area_and_centroid(pts)
    if area < 0.0:
        pts = pts[::-1]
    pts = pts - centroid
    pts = pts / float(np.max(np.hypot(pts[:, 0], pts[:, 1])))
    return tuple((float(x), float(y)) for x, y in pts)


def _regular(n: int) -> list[tuple[float, float]]:
    """Regular n-gon of circumradius 1 with a vertex pointing up (+y)."""
    return [
        (math.cos(math.pi / 2 + 2 * math.pi * k / n), math.sin(math.pi / 2 + 2 * math.pi * k / n))
        for k in range(n)
    ]


def _star(n: int, inner: float = 0.5) -> list[tuple[float, float]]:
    """n-pointed star: outer radius 1 at the tips, ``inner`` between them, a tip pointing up."""
    pts = []
    for k in range(2 * n):
        r = 1.0 if k % 2 == 0 else inner
        a = math.pi / 2 + math.pi * k / n
        pts.append((r * math.cos(a), r * math.sin(a)))
    return pts


def _cross(width: float = 0.4) -> list[tuple[float, float]]:
    """Plus sign of arm width ``width``; arm length chosen so the 8 arm-end corners lie on the
    unit circle, so the width survives normalisation exactly (12 vertices)."""
    h = width / 2
    tip = math.sqrt(1.0 - h * h)
    return [
        (tip, -h), (tip, h), (h, h), (h, tip), (-h, tip), (-h, h),
        (-tip, h), (-tip, -h), (-h, -h), (-h, -tip), (h, -tip), (h, -h),
    ]  # fmt: skip


def _circular_sector(segments: int = 16) -> list[tuple[float, float]]:
    """90-degree sector, apex at the origin, bisector pointing up, arc in ``segments`` chords."""
    arc = [
        (math.cos(math.pi / 4 + math.pi / 2 * k / segments),
         math.sin(math.pi / 4 + math.pi / 2 * k / segments))
        for k in range(segments + 1)
    ]  # fmt: skip
    return [(0.0, 0.0), *arc]


def _trapezium() -> list[tuple[float, float]]:
    """Isosceles trapezium: parallel sides 1.6 (bottom) and 0.8 (top), height 1.0."""
    return [(-0.8, 0.0), (0.8, 0.0), (0.4, 1.0), (-0.4, 1.0)]


def _trapezoid() -> list[tuple[float, float]]:
    """Irregular trapezoid with no symmetry of any kind (our choice): a right-angled trapezoid
    with parallel sides 1.6 and 0.6, height 1.0 and slanted side sqrt(2) -- four distinct
    side lengths, so neither a rotation nor a reflection maps it onto itself."""
    return [(0.0, 0.0), (1.6, 0.0), (0.6, 1.0), (0.0, 1.0)]


SHAPES: tuple[Shape, ...] = (
    Shape("cross", "yellow", 4, _normalise(_cross())),
    Shape("circular_sector", "yellow", 1, _normalise(_circular_sector())),
    Shape("pentagon", "blue", 5, _normalise(_regular(5))),
    Shape("trapezium", "blue", 1, _normalise(_trapezium())),
    Shape("trapezoid", "blue", 1, _normalise(_trapezoid())),
    Shape("star5", "red", 5, _normalise(_star(5))),
    Shape("star6", "red", 6, _normalise(_star(6))),
    Shape("star8", "red", 8, _normalise(_star(8))),
    Shape("triangle", "green", 3, _normalise(_regular(3))),
    Shape("hexagon", "green", 6, _normalise(_regular(6))),
)
"""The ten shapes in a fixed order (grouped by colour, as in docs/domain.md section 1)."""

SHAPE_IDS: tuple[str, ...] = tuple(s.id for s in SHAPES)

_BY_ID: Mapping[str, Shape] = MappingProxyType({s.id: s for s in SHAPES})


def get_shape(shape_id: str) -> Shape:
    """The shape with this id; KeyError naming the valid ids otherwise."""
    try:
        return _BY_ID[shape_id]
    except KeyError:
        raise KeyError(
            f"unknown shape id {shape_id!r}; valid ids: {', '.join(SHAPE_IDS)}"
        ) from None


def shapes_of_colour(colour: str) -> tuple[Shape, ...]:
    """Shapes of the given colour, in SHAPES order; KeyError for an unknown colour."""
    if colour not in COLOUR_RGB:
        raise KeyError(f"unknown colour {colour!r}; valid colours: {', '.join(COLOURS)}")
    return tuple(s for s in SHAPES if s.colour == colour)


def squeeze_angle(shape_id: str) -> float:
    """Direction (rad in (-pi, pi], piece frame) across which the outline is narrowest: a
    parallel gripper closes along it. The narrowest width of a convex hull is across one of
    its edges, so the normal of that edge."""
    from shapely.geometry import MultiPoint  # only grasping needs it; keeps imports light

    hull = MultiPoint([tuple(p) for p in get_shape(shape_id).polygon()]).convex_hull
    pts = np.asarray(hull.exterior.coords)[:-1]
    best, angle = math.inf, 0.0
    for i in range(len(pts)):
        edge = pts[(i + 1) % len(pts)] - pts[i]
        normal = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
        width = float(np.ptp(pts @ normal))
        if width < best - 1e-12:
            best, angle = width, math.atan2(normal[1], normal[0])
    return angle
