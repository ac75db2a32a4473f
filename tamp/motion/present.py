"""The ``present`` picture pose of ``tamp.sim.poses``: an insertion as the Kinect sees it.

The catcher holds the sphere with its ``PRESENT_CAVITY`` cavity at the insertion point,
facing up, and the picker holds its open gripper at the pre-insertion pose above it, 8 cm
over the collar: the two arms exactly as an episode brings them together. Both joint vectors
come from the motion layer's pose library (``tamp.motion.library``: IK over the station,
collision-free, every joint at least ``library.JOINT_MARGIN`` inside its limits), so the
picture cannot drift from what the robot does; ``python -m tamp.motion.present`` prints them
for ``tamp.sim.poses`` and ``tests/sim/test_render.py`` re-checks them (limits, no
collision, the cavity at the insertion point, both arms and the sphere in the camera's view).
The picture hides what the arms hide: seen from the camera, the ball covers the one or two
pieces beneath the insertion point.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Sequence

from tamp.sim.poses import PRESENT_CAVITY, Joints

TCP_TO_CAVITY = (0.10, 0.25)
"""m: the TCP's distance from the cavity in the picture (the pre-insertion pose)."""


def present_pose() -> tuple[Joints, Joints]:
    """(picker, catcher) joints of the picture, from the pose library (module docstring)."""
    from tamp.motion.planner import MotionPlanner

    library = MotionPlanner().library

    def rounded(q: Iterable[float]) -> Joints:
        return tuple(round(float(v), 6) for v in q)

    return rounded(library.pre_insert[0]), rounded(library.cavity[PRESENT_CAVITY])


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m tamp.motion.present``: print the ``present`` pose for tamp.sim.poses."""
    from tamp.sim.models import offline

    del argv
    with offline():
        picker, catcher = present_pose()
    print(f"PRESENT_PICKER: Joints = {picker}")
    print(f"PRESENT_CATCHER: Joints = {catcher}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
