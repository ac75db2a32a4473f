"""Pinhole geometry: intrinsics, camera pose, back-projection and plane homographies.

Frames follow Drake's camera convention: the camera frame C has z forward (the optical axis),
x right and y down in the image; ``X_AB`` is a 4x4 homogeneous transform, the pose of frame
B in frame A. A *plane frame* F carries a flat face of a piece (or a cavity) in its x-y plane
with z along the piece's own z axis, so the face's outline in F is the shape's outline rotated
about z: no mirroring has to be undone, whichever face the camera sees.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from tamp.arrays import Array


def transform(R: npt.ArrayLike, p: npt.ArrayLike) -> Array:
    """The 4x4 transform with rotation ``R`` (3x3) and translation ``p`` (3,)."""
    X = np.eye(4)
    X[:3, :3] = np.asarray(R, dtype=np.float64)
    X[:3, 3] = np.asarray(p, dtype=np.float64)
    return X


def inverse(X: Array) -> Array:
    """The inverse of a rigid 4x4 transform."""
    R, p = X[:3, :3], X[:3, 3]
    return transform(R.T, -R.T @ p)


def rot_z(angle_deg: float) -> Array:
    """Rotation (3x3) by ``angle_deg`` about z."""
    t = np.radians(angle_deg)
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def apply(X: Array, points: npt.ArrayLike) -> Array:
    """Points (N, 3) or (3,) mapped by the transform X."""
    pts = np.asarray(points, dtype=np.float64)
    out: Array = pts @ X[:3, :3].T + X[:3, 3]
    return out


@dataclass(frozen=True, eq=False)
class PinholeCamera:
    """Intrinsics (pixels; square pixels not assumed) and the pose X_WC of the camera frame."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    X_WC: Array

    @property
    def K(self) -> Array:
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def project(self, points_W: npt.ArrayLike) -> Array:
        """Pixel coordinates (N, 2) (u right, v down) of world points (N, 3)."""
        p_C = apply(inverse(self.X_WC), np.atleast_2d(points_W))
        return np.column_stack(
            [self.fx * p_C[:, 0] / p_C[:, 2] + self.cx, self.fy * p_C[:, 1] / p_C[:, 2] + self.cy]
        )

    def points_C(
        self,
        depth: npt.NDArray[np.floating],
        mask: npt.NDArray[np.bool_],
        origin: tuple[int, int] = (0, 0),
    ) -> Array:
        """The camera-frame points (N, 3) of the pixels in ``mask`` with a finite depth
        (Drake's depth is the z coordinate in C, not the range along the ray); ``depth`` and
        ``mask`` may be a window whose top-left pixel is ``origin`` (x, y) of the image."""
        v, u = np.nonzero(mask)
        z = depth[v, u].astype(np.float64)
        ok = np.isfinite(z)
        u, v, z = u[ok] + origin[0], v[ok] + origin[1], z[ok]
        return np.column_stack([(u - self.cx) * z / self.fx, (v - self.cy) * z / self.fy, z])

    def plane_to_image(self, X_CF: Array) -> Array:
        """Homography H (3x3) taking plane coordinates (x, y, 1) of frame F (metres) to
        homogeneous pixel coordinates."""
        H: Array = self.K @ np.column_stack([X_CF[:3, 0], X_CF[:3, 1], X_CF[:3, 3]])
        return H

    def pixel_to_plane(self, X_CF: Array, pixels: npt.ArrayLike) -> Array:
        """Plane coordinates (N, 2) in F of pixels (N, 2): their rays meet F's x-y plane."""
        H_inv = np.linalg.inv(self.plane_to_image(X_CF))
        uv1 = np.column_stack([np.atleast_2d(pixels), np.ones(len(np.atleast_2d(pixels)))])
        xyw = uv1 @ H_inv.T
        out: Array = xyw[:, :2] / xyw[:, 2:3]
        return out
