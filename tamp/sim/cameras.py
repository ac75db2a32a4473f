"""The cameras a scene can be rendered from, as plain data (no pydrake, no NumPy).

``kinect`` is the robot's camera above the table (its intrinsics and mounting are the
scenario's ``CameraParams``); ``overview`` is a virtual camera farther away that sees the
whole scene.
"""

from __future__ import annotations

CAMERAS = ("kinect", "overview")
OVERVIEW_EYE_W = (0.9, -1.6, 2.0)
OVERVIEW_TARGET_W = (1.0, 0.15, 0.9)
"""The overview camera looks from OVERVIEW_EYE_W (in front of the table's -y side, above
it) at OVERVIEW_TARGET_W (above the table's centre), world z up in the image."""
OVERVIEW_SIZE = (960, 720)
OVERVIEW_FOV = 1.0472
"""Horizontal field of view of the overview camera, rad."""
