"""Shape comparison (thesis 5.3.4, Algorithm 6) on a rectified canvas.

A blob is first *rectified*: its mask is warped, through the homography of the plane its face
lies in, onto a square canvas centred on its centroid and scaled so that its area is
``area_px``; every template outline (from ``tamp.shapes``, the single source) is drawn on the
same canvas scaled to the same area. The template is then rotated over its symmetry period
only, in steps of ``step_deg``; at each angle the differing pixels of template and blob (XOR)
are counted, and

    similarity = 1 - errors / (pi r^2)                                     (5.1)

with r the radius of the circle about the centroid that holds both shapes. The angle of the
fewest errors (refined by a parabola through its neighbours) is the rotation estimate, the
angle of the piece's x axis about the plane frame's z axis, modulo the period. Rotated
templates are drawn once, packed into bits, in a ``TemplateBank``; a comparison is then a
vectorised XOR and popcount.

Rectification makes the comparison independent of where the blob lies in the image: the
perspective of the oblique table view, and the scale of the distance, are undone exactly.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from tamp.domain.shapes import SHAPES, Shape
from tamp.errors import TampError
from tamp.perception.geometry import Array, PinholeCamera
from tamp.perception.segmentation import Segment

Mask = npt.NDArray[np.bool_]
_SHIFT = 4  # fixed-point bits for sub-pixel polygon filling
_NOMINAL_AREA_M2 = 0.35 * math.pi * 0.025**2  # a rough piece area, for the first warp only


@dataclass(frozen=True)
class MatchConfig:
    """Canvas side (pixels), the common area both shapes are scaled to (pixels^2), and the
    angular step (degrees) of the template's rotation."""

    canvas: int = 128
    area_px: float = 3000.0
    step_deg: float = 1.0

    def __post_init__(self) -> None:
        if self.canvas < 16 or self.area_px <= 0 or not 0 < self.step_deg <= 30:
            raise TampError(
                f"match config needs canvas >= 16, area_px > 0 and 0 < step_deg <= 30, got "
                f"{self.canvas}, {self.area_px}, {self.step_deg}"
            )
        if self.area_px > 0.3 * self.canvas**2:
            raise TampError(
                f"area_px {self.area_px} is too large for a {self.canvas}-pixel canvas "
                f"(at most {0.3 * self.canvas**2:.0f})"
            )

    @property
    def centre(self) -> float:
        return (self.canvas - 1) / 2.0


@dataclass(frozen=True)
class ShapeMatch:
    """A blob against one template: similarity (5.1), best angle in [0, period) degrees, and
    the differing pixels at that angle."""

    shape: str
    similarity: float
    rotation_deg: float
    errors: int


def _polygon_area(pts: Array) -> float:
    x, y = pts[:, 0], pts[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def template_mask(shape: Shape, angle_deg: float, config: MatchConfig) -> Mask:
    """The outline rotated by ``angle_deg`` (counter-clockwise in plane coordinates, canvas
    columns along x and rows along y), area ``config.area_px``, centred on the canvas."""
    pts = np.array(shape.outline, dtype=np.float64)
    k = math.sqrt(config.area_px / _polygon_area(pts))
    t = math.radians(angle_deg)
    c, s = math.cos(t), math.sin(t)
    rot = pts @ np.array([[c, s], [-s, c]])
    canvas = np.zeros((config.canvas, config.canvas), dtype=np.uint8)
    fixed = np.rint((rot * k + config.centre) * (1 << _SHIFT)).astype(np.int32)
    cv2.fillPoly(canvas, [fixed], 1, lineType=cv2.LINE_8, shift=_SHIFT)
    return canvas.astype(bool)


@dataclass(frozen=True, eq=False)
class _Templates:
    angles: Array
    packed: npt.NDArray[np.uint64]
    radius_px: float
    period: float


class TemplateBank:
    """Every shape's rotated templates over its symmetry period, drawn once."""

    def __init__(self, config: MatchConfig | None = None, shapes: Iterable[Shape] = SHAPES) -> None:
        self.config = config or MatchConfig()
        self._shapes = {s.id: s for s in shapes}
        self._templates = {sid: self._draw(s) for sid, s in self._shapes.items()}

    def _draw(self, shape: Shape) -> _Templates:
        cfg = self.config
        n = max(1, round(shape.period_deg / cfg.step_deg))
        angles = np.arange(n, dtype=np.float64) * (shape.period_deg / n)
        stack = np.stack([template_mask(shape, float(a), cfg) for a in angles])
        pts = np.array(shape.outline, dtype=np.float64)
        radius = math.sqrt(cfg.area_px / _polygon_area(pts))  # outlines have circumradius 1
        return _Templates(angles, _pack(stack.reshape(n, -1)), radius, shape.period_deg)

    @property
    def shape_ids(self) -> tuple[str, ...]:
        return tuple(self._shapes)

    def compare(self, blob: Rectified, shape_id: str) -> ShapeMatch:
        """Algorithm 6 of a rectified blob against one shape."""
        t = self._templates[shape_id]
        packed = _pack(blob.canvas.reshape(1, -1))
        errors = np.bitwise_count(t.packed ^ packed).sum(axis=1, dtype=np.int64).astype(np.float64)
        i = int(np.argmin(errors))
        angle = float(t.angles[i])
        n = len(errors)
        if n >= 3:
            # Parabola through the minimum and its cyclic neighbours: a sub-step angle.
            e0, e1, e2 = errors[(i - 1) % n], errors[i], errors[(i + 1) % n]
            denom = e0 - 2 * e1 + e2
            if denom > 0:
                angle += 0.5 * (e0 - e2) / denom * (t.period / n)
        radius = max(t.radius_px, blob.radius_px) + 0.5
        sim = 1.0 - float(errors[i]) / (math.pi * radius * radius)
        return ShapeMatch(shape_id, max(0.0, sim), float(angle % t.period), int(errors[i]))

    def compare_all(self, blob: Rectified, shape_ids: Sequence[str]) -> tuple[ShapeMatch, ...]:
        return tuple(self.compare(blob, s) for s in shape_ids)


def _pack(rows: Mask) -> npt.NDArray[np.uint64]:
    """Boolean rows packed into 64-bit words (zero-padded), for XOR and popcount."""
    packed = np.packbits(rows, axis=1)
    pad = (-packed.shape[1]) % 8
    if pad:
        packed = np.pad(packed, ((0, 0), (0, pad)))
    return np.ascontiguousarray(packed).view(np.uint64)


@dataclass(frozen=True, eq=False)
class Rectified:
    """A blob on the canvas: its mask, its centroid (x, y) in the plane frame (m), its area in
    the plane (m^2) and the radius (canvas pixels) of the circle about the canvas centre that
    holds it."""

    canvas: Mask
    centre: tuple[float, float]
    area_m2: float
    radius_px: float


def rectify(segment: Segment, camera: PinholeCamera, X_CF: Array, config: MatchConfig) -> Rectified:
    """Warp a blob's mask onto the canvas through the homography of the plane frame F (whose
    x-y plane holds the blob's face), centred on the blob's centroid in F and scaled to
    ``config.area_px``. Two warps: the first at a rough scale measures the area and centroid,
    the second is exact."""
    H = camera.plane_to_image(X_CF)
    shift = np.array([[1.0, 0.0, -segment.x0], [0.0, 1.0, -segment.y0], [0.0, 0.0, 1.0]])
    H_crop = shift @ H  # plane -> the segment's cropped mask
    mask = segment.mask.astype(np.float32)
    ((cx, cy),) = camera.pixel_to_plane(X_CF, np.array([segment.centroid()]))
    scale = math.sqrt(config.area_px / _NOMINAL_AREA_M2)  # canvas pixels per metre
    c = config.centre
    size = (config.canvas, config.canvas)
    flags = cv2.INTER_LINEAR | cv2.WARP_INVERSE_MAP
    for _ in range(2):
        warped = cv2.warpPerspective(
            mask, H_crop @ _canvas_to_plane(cx, cy, scale, c), size, flags=flags
        )
        m = cv2.moments(warped)
        if m["m00"] <= 0:
            raise TampError("a blob vanished on rectification (degenerate plane?)")
        du, dv = m["m10"] / m["m00"] - c, m["m01"] / m["m00"] - c
        area_m2 = m["m00"] / scale**2
        cx, cy = cx + du / scale, cy + dv / scale
        scale = math.sqrt(config.area_px / area_m2)
    warped = cv2.warpPerspective(
        mask, H_crop @ _canvas_to_plane(cx, cy, scale, c), size, flags=flags
    )
    canvas = warped >= 0.5
    v, u = np.nonzero(canvas)
    radius = float(np.sqrt(np.max((u - c) ** 2 + (v - c) ** 2))) if len(u) else 0.0
    return Rectified(canvas, (cx, cy), area_m2, radius)


def _canvas_to_plane(cx: float, cy: float, scale: float, c: float) -> Array:
    """Canvas pixel (column, row, 1) -> plane (x, y, 1): (cx, cy) at the canvas centre c."""
    return np.array([[1 / scale, 0.0, cx - c / scale], [0.0, 1 / scale, cy - c / scale], [0, 0, 1]])
