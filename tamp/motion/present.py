"""The one-off IK program behind the ``present`` pose of ``tamp.sim.poses``.

The two joint vectors were computed once by ``python -m tamp.motion.present``
(``solve_present`` below; about 2 minutes) with Drake's InverseKinematics: both arms in one
program, every joint at least 0.05 rad inside its limits, joints 1 and 2 of each arm bounded
so that it faces the table and leans towards it (``FACING``), and a 0.01 m minimum-distance
constraint over every collision pair of the station with the pieces of the default scenario
welded in place *plus* one cylinder per piece (radius 0.03) along the camera's line of sight to it
(``sight_lines``), so that no part of an arm comes between the camera and a piece.
Constraints: the cavity frame at ``INSERTION_POINT_W`` with its z along
``INSERTION_NORMAL_W``; the gripper's TCP inside a box of the camera frame (depth 0.45 to
0.80 m, inside the image), 0.10 to 0.25 m from the cavity, its z axis within 0.3 rad of the
line to the sphere's centre; the fingers open. Cost: squared distance from the neutral pose
(0.01 per rad^2). Of the solutions from 30 random initial guesses (seed 7), rendered, the one
kept leaves every piece as visible as in the neutral pose (>= 99 % of its label pixels),
shows at least 1,500 gripper and 1,000 catcher-arm pixels and, of those, the most picker
pixels (counted up to 20,000): the picker reaches in from the image's top right (from +y),
the catcher from the bottom right, both elbows up.
``tests/sim/test_render.py`` re-checks the result (joint limits, frustum, no collision, the
cavity at the insertion point, every piece and both arms visible in the label image).
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from tamp.arrays import Array, vec
from tamp.sim.poses import PRESENT_CAVITY, Joints

if TYPE_CHECKING:
    from pydrake.multibody.plant import MultibodyPlant

    from tamp.sim.scenario import Scenario

SIGHT_RADIUS = 0.03
"""Radius of a line-of-sight cylinder: a piece fits a circle of 0.05, plus a margin."""
SIGHT_STOP = 0.25
"""The cylinders end this far short of the camera (where all lines of sight converge)."""
MIN_DISTANCE = 0.01
GAZE_HALF_ANGLE = 0.3
TCP_BOX_C = ((-0.22, -0.16, 0.45), (0.22, 0.16, 0.80))
"""Where the TCP may be, in the camera frame (x right, y down, z depth), metres."""
TCP_TO_CAVITY = (0.10, 0.25)
JOINT_MARGIN = 0.05
"""Every joint stays this far (rad) inside its limits."""
FACING = ((-1.2, 1.2), (0.0, 2.0))
"""Bounds on joints 1 and 2 of each arm: the arm faces the table and leans towards it (no
flipped shoulder reaching over its own base)."""


def hidden_by_ball(scenario: Scenario, camera: Sequence[float] | Array) -> frozenset[str]:
    """Pieces of ``scenario`` that the ball, presenting a cavity at the insertion point,
    hides from the camera at ``camera``: their line of sight passes within the ball's radius
    plus a piece's of its centre. Their sight lines are left out of the program; the
    catcher presents cavities only between table looks, so no episode loses a look."""
    from tamp.domain.scene import TABLE_TOP_Z
    from tamp.domain.shapes import PIECE_DIAMETER, PIECE_HEIGHT
    from tamp.sim.models import COLLAR_DEPTH, SPHERE_RADIUS
    from tamp.sim.station import INSERTION_NORMAL_W, INSERTION_POINT_W

    eye = np.asarray(camera, dtype=float)
    n = np.asarray(INSERTION_NORMAL_W, dtype=float)
    centre = np.asarray(INSERTION_POINT_W, dtype=float) - (SPHERE_RADIUS - COLLAR_DEPTH) * n
    hidden = set()
    for p in scenario.pieces:
        start = np.array([p.x, p.y, TABLE_TOP_Z + PIECE_HEIGHT])
        axis = (eye - start) / np.linalg.norm(eye - start)
        along = float((centre - start) @ axis)
        miss = float(np.linalg.norm(centre - start - along * axis))
        if miss < SPHERE_RADIUS + PIECE_DIAMETER / 2:
            hidden.add(p.label)
    return frozenset(hidden)


def sight_lines(
    scenario: Scenario, camera: Sequence[float] | Array
) -> Callable[[MultibodyPlant], None]:
    """A ``before_finalize`` hook that adds, as collision geometry of the world, a cylinder
    from the top of each piece towards the camera position ``camera`` (stopping SIGHT_STOP
    short of it): an arm clear of these cylinders hides no piece from the camera (but those
    the ball hides anyway, ``hidden_by_ball``)."""
    from pydrake.geometry import Cylinder
    from pydrake.math import RigidTransform, RotationMatrix
    from pydrake.multibody.plant import CoulombFriction

    from tamp.domain.scene import TABLE_TOP_Z
    from tamp.domain.shapes import PIECE_HEIGHT

    eye = np.asarray(camera, dtype=float)
    hidden = hidden_by_ball(scenario, camera)

    def add(plant: MultibodyPlant) -> None:
        for p in scenario.pieces:
            if p.label in hidden:
                continue
            start = np.array([p.x, p.y, TABLE_TOP_Z + PIECE_HEIGHT + 0.002])
            offset = eye - start
            distance = float(np.linalg.norm(offset))
            axis = offset / distance
            length = distance - SIGHT_STOP
            centre: Any = start + axis * length / 2
            plant.RegisterCollisionGeometry(
                plant.world_body(),
                RigidTransform(RotationMatrix.MakeFromOneVector(axis, 2), centre),
                Cylinder(SIGHT_RADIUS, length),
                f"sight_{p.label}",
                CoulombFriction(1.0, 1.0),
            )

    return add


@dataclass(frozen=True)
class Candidate:
    picker: Joints
    catcher: Joints
    piece_visibility: float
    """The least, over the pieces, of its label pixels over those in the neutral pose."""
    picker_pixels: int
    gripper_pixels: int
    catcher_pixels: int
    sphere_pixels: int

    def acceptable(self) -> bool:
        return (
            self.piece_visibility >= 0.99
            and self.gripper_pixels >= 1500
            and self.catcher_pixels >= 1000
        )

    def score(self) -> int:
        return min(self.picker_pixels + self.gripper_pixels, 20000)


def camera_position() -> Array:
    """The Kinect's position in the world (the station's ``camera_optical`` frame)."""
    from tamp.sim.scenario import CameraParams, Scenario
    from tamp.sim.station import CAMERA_FRAME, build_station

    station = build_station(Scenario(camera=CameraParams(enabled=False)))
    plant = station.plant
    frame = plant.GetFrameByName(CAMERA_FRAME, station.picker)
    return np.asarray(frame.CalcPoseInWorld(plant.CreateDefaultContext()).translation())


def solve_present(
    cavity: str = PRESENT_CAVITY, seed: int = 7, tries: int = 30, verbose: bool = False
) -> list[Candidate]:
    """The IK of the module docstring from ``tries`` random initial guesses; every solution
    found, rendered and scored (best first)."""
    from pydrake.multibody.inverse_kinematics import InverseKinematics
    from pydrake.solvers import Solve

    from tamp.sim.scenario import CameraParams, default_scenario
    from tamp.sim.station import (
        CAMERA_FRAME,
        GRIPPER_OPEN,
        INSERTION_NORMAL_W,
        INSERTION_POINT_W,
        build_station,
    )

    scenario = default_scenario()
    hook = sight_lines(scenario, camera_position())
    ik_station = build_station(
        replace(scenario, camera=CameraParams(enabled=False)),
        weld_pieces=True,
        before_finalize=hook,
    )
    plant = ik_station.plant
    context = ik_station.diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    q0 = plant.GetPositions(plant_context).copy()
    world = plant.world_frame()
    cavity_frame = plant.GetFrameByName(f"cavity_{cavity}", ik_station.catcher_sphere)
    centre = plant.GetFrameByName("sphere_centre", ik_station.catcher_sphere)
    tcp = plant.GetFrameByName("gripper_tcp", ik_station.picker_gripper)
    camera = plant.GetFrameByName(CAMERA_FRAME, ik_station.picker)
    fingers = plant.GetJointByName("gripper_left", ik_station.picker_gripper).position_start()
    open_, point, origin, z = (
        vec(GRIPPER_OPEN),
        vec(INSERTION_POINT_W),
        vec([0, 0, 0]),
        vec([0, 0, 1]),
    )
    box_lower, box_upper = vec(TCP_BOX_C[0]), vec(TCP_BOX_C[1])
    rng = np.random.default_rng(seed)
    solutions = []
    for attempt in range(tries):
        ik = InverseKinematics(plant, plant_context, with_joint_limits=True)
        q = ik.q()
        ik.AddPositionConstraint(cavity_frame, origin, world, point, point)
        ik.AddAngleBetweenVectorsConstraint(
            cavity_frame, z, world, vec(INSERTION_NORMAL_W), 0.0, 0.0
        )
        ik.AddPositionConstraint(tcp, origin, camera, box_lower, box_upper)
        ik.AddPointToPointDistanceConstraint(tcp, origin, cavity_frame, origin, *TCP_TO_CAVITY)
        ik.AddGazeTargetConstraint(tcp, origin, z, centre, origin, GAZE_HALF_ANGLE)
        ik.AddMinimumDistanceLowerBoundConstraint(MIN_DISTANCE, 0.05)
        prog = ik.get_mutable_prog()
        prog.AddBoundingBoxConstraint(open_, open_, q[fingers : fingers + 2])
        for arm in (ik_station.picker, ik_station.catcher):
            start = plant.GetJointByName("wam_j1", arm).position_start()
            lower = plant.GetPositionLowerLimits()[start : start + 7] + JOINT_MARGIN
            upper = plant.GetPositionUpperLimits()[start : start + 7] - JOINT_MARGIN
            for j, (lo, hi) in enumerate(FACING):
                lower[j], upper[j] = max(lower[j], lo), min(upper[j], hi)
            prog.AddBoundingBoxConstraint(vec(lower), vec(upper), q[start : start + 7])
        prog.AddQuadraticErrorCost(vec(0.01 * np.eye(len(q0))), q0, q)
        guess = q0 + rng.uniform(-1.5, 1.5, len(q0))
        guess[fingers : fingers + 2] = open_
        prog.SetInitialGuess(q, guess)
        result = Solve(prog)
        if verbose:
            print(f"try {attempt}: {'ok' if result.is_success() else 'failed'}", flush=True)
        if result.is_success():
            plant.SetPositions(plant_context, result.GetSolution(q))
            solutions.append(
                (
                    _rounded(plant.GetPositions(plant_context, ik_station.picker)),
                    _rounded(plant.GetPositions(plant_context, ik_station.catcher)),
                )
            )
    candidates = _score(scenario, solutions)
    return sorted(candidates, key=lambda c: (not c.acceptable(), -c.score()))


def _rounded(q: Any) -> Joints:
    return tuple(round(float(v), 6) for v in q)


def _score(scenario: Scenario, solutions: list[tuple[Joints, Joints]]) -> list[Candidate]:
    from tamp.sim.render import render_station
    from tamp.sim.station import build_station

    station = build_station(scenario)
    plant = station.plant

    def pixels(label: npt.NDArray[np.int16], instance: Any) -> int:
        bodies = [int(b) for b in plant.GetBodyIndices(instance)]
        return int(np.isin(label, bodies).sum())

    neutral = render_station(station).label
    hidden = hidden_by_ball(scenario, camera_position())
    base = {k: pixels(neutral, v) for k, v in station.pieces.items() if k not in hidden}
    out = []
    for picker, catcher in solutions:
        label = render_station(station, (picker, catcher)).label
        out.append(
            Candidate(
                picker=picker,
                catcher=catcher,
                piece_visibility=min(pixels(label, station.pieces[k]) / n for k, n in base.items()),
                picker_pixels=pixels(label, station.picker),
                gripper_pixels=pixels(label, station.picker_gripper),
                catcher_pixels=pixels(label, station.catcher),
                sphere_pixels=pixels(label, station.catcher_sphere),
            )
        )
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m tamp.motion.present [TRIES]``: solve and print the best ``present`` pose."""
    import os
    import tempfile
    from pathlib import Path

    from tamp.sim.models import offline_environment

    args = list(sys.argv[1:] if argv is None else argv)
    tries = int(args[0]) if args else 30
    with tempfile.TemporaryDirectory() as cache:
        os.environ.update(offline_environment(Path(cache)))
        candidates = solve_present(tries=tries, verbose=True)
    for c in candidates:
        print(c)
    if not candidates or not candidates[0].acceptable():
        print("no acceptable presentation pose found", file=sys.stderr)
        return 1
    best = candidates[0]
    print(f"PRESENT_PICKER: Joints = {best.picker}")
    print(f"PRESENT_CATCHER: Joints = {best.catcher}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
