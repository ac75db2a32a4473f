"""Named arm configurations of the station, for pictures: ``neutral`` and ``present``.

``neutral`` is the start pose of ``tamp.sim.station`` (both arms out of the camera's view).
``present`` is an insertion as the Kinect sees it: the catcher holds the sphere with its
``PRESENT_CAVITY`` cavity at the insertion point, facing up, and the picker holds its open
gripper at the pre-insertion pose 8 cm above it. The two joint vectors come from the motion
layer's pose library and are printed by ``python -m tamp.motion.present``;
``tests/sim/test_render.py`` re-checks them (joint limits, no collision, the cavity at the
insertion point, both arms and the sphere in the camera's view).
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
"""The cavity the catcher presents in the ``present`` pose."""
PRESENT_PICKER: Joints = (-0.02759, 0.806369, -0.08108, 0.863409, 0.058797, 1.472626, -0.645675)
"""Picker, ``present``: computed by ``python -m tamp.motion.present``."""
PRESENT_CATCHER: Joints = (-0.556272, 1.589248, 1.309784, 1.014795, -2.320542, -0.987751, 0.774692)
"""Catcher, ``present``: cavity ``PRESENT_CAVITY`` at the insertion point, facing up."""

ARM_POSES: Mapping[str, tuple[Joints, Joints]] = MappingProxyType(
    {
        "neutral": (NEUTRAL_PICKER, NEUTRAL_CATCHER),
        "present": (PRESENT_PICKER, PRESENT_CATCHER),
    }
)
"""Pose name -> (picker joints, catcher joints); the gripper stays open in every pose."""
