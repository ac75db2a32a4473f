"""3-D centroids (thesis 5.3.3) from the depth image, the intrinsics and the camera pose.

A piece's seen face lies in a plane of known orientation (the table's, for a piece resting
on it; square to the optical axis, for a piece held face on): its offset along the normal is
the median, over the blob's interior, of the depth points' coordinate along that normal,
which is robust to the noisy and mixed pixels at the blob's edge. The face's centroid is the
blob's centroid (from the rectified blob) in that plane; the piece's own centroid is half a
piece height behind it. A cavity's centre, where depth readings may fall inside the toy, is
the thesis's neighbourhood average: the mean of the points near the expected place that are
not much farther from the camera than the nearest ones.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from tamp.perception.geometry import Array, PinholeCamera, apply, inverse, transform
from tamp.perception.segmentation import Segment, disc


@dataclass(frozen=True, eq=False)
class FacePlane:
    """A family of planes: the x-y plane of frame X_WF0 shifted along its z axis. ``fallback``
    is the shift to use when no depth reading is available."""

    X_WF0: Array
    fallback: float

    def frame(self, offset: float) -> Array:
        """X_WF of the plane at ``offset`` along z."""
        out: Array = self.X_WF0 @ transform(np.eye(3), (0.0, 0.0, offset))
        return out


def table_plane(height: float) -> FacePlane:
    """Horizontal planes (world x, y axes), default at ``height``."""
    return FacePlane(np.eye(4), height)


def facing_plane(X_WC: Array, distance: float) -> FacePlane:
    """Planes square to the optical axis, with the camera's x and y axes and z along the
    optical axis (away from the camera), default ``distance`` ahead."""
    return FacePlane(X_WC.copy(), distance)


def interior(segment: Segment, radius: int = 1) -> npt.NDArray[np.bool_]:
    """The blob's mask eroded by a disc (the whole mask when erosion would leave nothing)."""
    padded = np.pad(segment.mask.astype(np.uint8), radius)
    eroded = cv2.erode(padded, disc(radius))[radius:-radius, radius:-radius] > 0
    return eroded if eroded.any() else segment.mask


def plane_offset(
    segment: Segment, depth: npt.NDArray[np.floating], camera: PinholeCamera, plane: FacePlane
) -> tuple[float, int]:
    """(offset of the face's plane along the family's normal, number of depth readings used):
    the median over the blob's interior; the fallback when it has no finite reading."""
    x0, y0, x1, y1 = segment.bbox
    pts_C = camera.points_C(depth[y0:y1, x0:x1], interior(segment), (x0, y0))
    if len(pts_C) == 0:
        return plane.fallback, 0
    pts_F0 = apply(inverse(plane.X_WF0) @ camera.X_WC, pts_C)
    return float(np.median(pts_F0[:, 2])), len(pts_F0)


def face_point_W(X_WF: Array, centre: tuple[float, float]) -> Array:
    """A point (x, y) of the plane frame F in the world."""
    return apply(X_WF, np.array([centre[0], centre[1], 0.0]))


def body_centroid_W(
    face_W: Array, X_WF: Array, camera: PinholeCamera, depth_behind: float
) -> Array:
    """The point ``depth_behind`` m behind the seen face, along its normal away from the
    camera (half a piece height: the prism's centroid)."""
    normal = X_WF[:3, 2]
    if float(normal @ (face_W - camera.X_WC[:3, 3])) < 0:
        normal = -normal
    out: Array = face_W + depth_behind * normal
    return out


def neighbourhood_centre(
    depth: npt.NDArray[np.floating],
    camera: PinholeCamera,
    pixel: tuple[float, float],
    radius_px: float,
    far_margin: float,
) -> tuple[Array | None, int]:
    """Thesis 5.3.3 for cavities: the mean world point of the pixels within ``radius_px`` of
    ``pixel`` whose depth is at most ``far_margin`` m beyond the 5th percentile there (points
    inside a hole, or behind the toy, are discarded). (None, 0) when no reading remains."""
    h, w = depth.shape
    u, v = pixel
    r = int(np.ceil(radius_px))
    x0, y0 = max(0, int(u) - r), max(0, int(v) - r)
    x1, y1 = min(w, int(u) + r + 1), min(h, int(v) + r + 1)
    if x1 <= x0 or y1 <= y0:
        return None, 0
    yy, xx = np.mgrid[y0:y1, x0:x1]
    near = (xx - u) ** 2 + (yy - v) ** 2 <= radius_px**2
    z = depth[y0:y1, x0:x1]
    finite = near & np.isfinite(z)
    if not finite.any():
        return None, 0
    limit = float(np.percentile(z[finite], 5)) + far_margin
    keep = finite & (z <= limit)
    pts = camera.points_C(z, keep, (x0, y0))
    return apply(camera.X_WC, pts).mean(axis=0), len(pts)
