"""Named arm configurations of the station, for pictures: ``neutral`` and ``present``.

``neutral`` is the start pose of ``tamp.sim.station`` (both arms out of the camera's view).
``present`` shows both arms to the Kinect without hiding any piece on the table: the catcher
holds the sphere with its ``PRESENT_CAVITY`` cavity at the insertion point, turned towards
the picker (normal along -x), and the picker reaches over the table, its open gripper in the
camera's view and pointing at the sphere, as when it brings a piece to a cavity.

The two ``present`` joint vectors were computed once by ``python -m tamp.motion.present``
(an inverse-kinematics program over both arms, about 2 minutes; its docstring says how);
``tests/sim/test_render.py`` re-checks the result (joint limits, frustum, no collision, the
cavity at the insertion point, every piece and both arms visible in the label image).
This module is plain data: it imports no pydrake.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

Joints = tuple[float, ...]

Joints7 = tuple[float, float, float, float, float, float, float]
NEUTRAL_PICKER: Joints7 = (0.0, -0.6, 0.0, 2.4, 0.0, 0.8, 0.0)
"""Picker neutral pose: upper arm leaning back, forearm folded forward, the gripper above the
front of its own base plate (TCP at about (0.34, 0.14, 1.37)): outside the camera's view.
The start pose of ``tamp.sim.station`` (which imports it from here: this module is plain
data, it imports no pydrake)."""
NEUTRAL_CATCHER: Joints7 = (0.0, -0.6, 0.0, 2.4, 0.0, 0.8, 0.0)
"""Catcher neutral pose: the mirror image of the picker's across the table."""

PRESENT_CAVITY = "trapezoid"
"""The cavity the catcher turns towards the picker in the ``present`` pose."""
PRESENT_PICKER: Joints = (0.412872, 1.237359, -1.105205, 0.4296, -0.186195, 1.106636, -0.750341)
"""Picker, ``present``: computed by ``python -m tamp.motion.present``."""
PRESENT_CATCHER: Joints = (-0.858442, 1.019301, 1.161077, 1.832441, 1.19405, 0.574008, -1.033949)
"""Catcher, ``present``: cavity ``PRESENT_CAVITY`` at the insertion point facing the picker."""

ARM_POSES: Mapping[str, tuple[Joints, Joints]] = MappingProxyType(
    {
        "neutral": (NEUTRAL_PICKER, NEUTRAL_CATCHER),
        "present": (PRESENT_PICKER, PRESENT_CATCHER),
    }
)
"""Pose name -> (picker joints, catcher joints); the gripper stays open in every pose."""
