"""Posed scenes of the station for perception tests, benchmarks and ``run_perceive``.

One station holds all ten pieces as free bodies (the default scenario's), so every layout,
every piece shown to the camera and every presented cavity is a change of context, not a new
diagram. Three kinds of view:

* the table: the generator's seeded layouts (``tamp.generate``), the arms neutral;
* SHOW: one piece held face on in front of the camera, its bottom face towards the lens (the
  picker grasps top-down and turns its approach axis to the camera), at 0.4 to 0.8 m;
* a presented cavity: the catcher turns one cavity towards the camera at a fixed point
  (thesis 5.3.2: the sphere is always brought to about the same place), by IK.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from tamp.domain.scene import TABLE_TOP_Z
from tamp.domain.shapes import PIECE_HEIGHT, SHAPE_IDS
from tamp.errors import TampError
from tamp.perception.camera import StationCamera
from tamp.perception.geometry import Array, rot_z, transform
from tamp.sim.scenario import PiecePose
from tamp.sim.station import PIECE_CLEARANCE

CAVITY_SHOW_POINT_W = (1.05, 0.10, 1.25)
"""Where the catcher brings a presented cavity (ours): in the insertion region, about 0.55 m
below the camera."""
TABLE_PIECE_Z = TABLE_TOP_Z + PIECE_HEIGHT / 2 + PIECE_CLEARANCE
"""Height of a table piece's body frame (its centroid), as ``tamp.sim.station.piece_pose``."""


@dataclass(frozen=True)
class ShowPose:
    """A piece held in front of the camera: its centroid ``distance`` m along the optical axis
    (offset ``lateral`` m in the camera's x and y), its z axis along the optical axis so the
    bottom face looks at the lens, turned ``yaw_deg`` about that axis, then tilted by ``tilt_deg``
    (about the camera's x and y axes)."""

    shape: str
    distance: float
    yaw_deg: float
    lateral: tuple[float, float] = (0.0, 0.0)
    tilt_deg: tuple[float, float] = (0.0, 0.0)

    def X_CP(self) -> Array:
        """The piece's pose in the camera frame."""
        tx, ty = (math.radians(t) for t in self.tilt_deg)
        Rx = np.array(
            [[1, 0, 0], [0, math.cos(tx), -math.sin(tx)], [0, math.sin(tx), math.cos(tx)]]
        )
        Ry = np.array(
            [[math.cos(ty), 0, math.sin(ty)], [0, 1, 0], [-math.sin(ty), 0, math.cos(ty)]]
        )
        return transform(Rx @ Ry @ rot_z(self.yaw_deg), (*self.lateral, self.distance))


def perception_station_camera() -> StationCamera:
    """A StationCamera over the default scenario's station (all ten pieces, the Kinect on)."""
    from tamp.sim.render import build_render_station
    from tamp.sim.scenario import default_scenario

    return StationCamera(build_render_station(default_scenario(), "kinect"))


def generated_layout(pieces: int, seed: int) -> tuple[PiecePose, ...]:
    """The table layout of ``tamp generate --pieces N --seed S`` (its truth), named by shape."""
    from tamp.domain.generate import generate

    truth = generate(pieces, seed).truth
    assert truth is not None
    return tuple(
        PiecePose(t.shape, t.position[0], t.position[1], t.rotation_deg) for t in truth.blobs
    )


def table_pose(p: PiecePose) -> Array:
    """X_WP of a piece resting on the table (as the station places it)."""
    return transform(rot_z(p.yaw_deg), (p.x, p.y, TABLE_PIECE_Z))


def pose_table(cam: StationCamera, layout: Sequence[PiecePose]) -> None:
    """The arms neutral, the layout's pieces on the table, every other piece parked."""
    from tamp.sim.poses import NEUTRAL_CATCHER, NEUTRAL_PICKER

    cam.set_arms(NEUTRAL_PICKER, NEUTRAL_CATCHER)
    placed = {p.shape: table_pose(p) for p in layout}
    cam.set_piece_poses({s: placed.get(s) for s in SHAPE_IDS})


def pose_show(cam: StationCamera, show: ShowPose, table: Sequence[PiecePose] = ()) -> Array:
    """The shown piece at its pose before the camera (``table`` pieces stay on the table);
    returns its X_WP."""
    from tamp.sim.poses import NEUTRAL_CATCHER, NEUTRAL_PICKER

    if any(p.shape == show.shape for p in table):
        raise TampError(f"the {show.shape} cannot be both shown and on the table")
    cam.set_arms(NEUTRAL_PICKER, NEUTRAL_CATCHER)
    X_WP = cam.camera.X_WC @ show.X_CP()
    placed = {p.shape: table_pose(p) for p in table}
    placed[show.shape] = X_WP
    cam.set_piece_poses({s: placed.get(s) for s in SHAPE_IDS})
    return X_WP


@dataclass(frozen=True, eq=False)
class PresentedCavity:
    """Catcher joints presenting a cavity, and that cavity's frame X_WK in the world."""

    shape: str
    catcher: tuple[float, ...]
    X_WK: Array


def solve_cavity_presentation(
    cam: StationCamera,
    shape: str,
    point_W: Sequence[float] = CAVITY_SHOW_POINT_W,
    tolerance_rad: float = 0.03,
    seed: int = 0,
    tries: int = 10,
) -> PresentedCavity:
    """Catcher joints (by Drake's InverseKinematics) putting the cavity of ``shape`` at
    ``point_W`` with its outward normal within ``tolerance_rad`` of the line to the camera,
    the picker neutral; the solution nearest the catcher's neutral pose over ``tries`` seeded
    starts. The context of ``cam`` is left in that pose."""
    from pydrake.multibody.inverse_kinematics import InverseKinematics
    from pydrake.solvers import Solve

    from tamp.sim.poses import NEUTRAL_CATCHER, NEUTRAL_PICKER, PRESENT_CATCHER

    st, plant = cam.station, cam.station.plant
    cam.set_arms(NEUTRAL_PICKER, NEUTRAL_CATCHER)
    cavity = plant.GetFrameByName(f"cavity_{shape}", st.catcher_sphere)
    point: Any = np.asarray(point_W, dtype=np.float64)
    to_camera: Any = cam.camera.X_WC[:3, 3] - point
    origin: Any = np.zeros(3)
    z: Any = np.array([0.0, 0.0, 1.0])
    neutral: Any = np.asarray(NEUTRAL_CATCHER, dtype=np.float64)
    start = plant.GetJointByName("wam_j1", st.catcher).position_start()
    q_all: Any = plant.GetPositions(cam.plant_context).copy()
    rng = np.random.default_rng(seed)
    best: tuple[float, Any] | None = None
    for attempt in range(tries):
        ik = InverseKinematics(plant, cam.plant_context, with_joint_limits=True)
        q = ik.q()
        ik.AddPositionConstraint(cavity, origin, plant.world_frame(), point, point)
        ik.AddAngleBetweenVectorsConstraint(
            cavity, z, plant.world_frame(), to_camera, 0.0, tolerance_rad
        )
        prog = ik.get_mutable_prog()
        others = [i for i in range(len(q_all)) if not start <= i < start + 7]
        prog.AddBoundingBoxConstraint(q_all[others], q_all[others], q[others])
        weights: Any = np.eye(7)
        prog.AddQuadraticErrorCost(weights, neutral, q[start : start + 7])
        guess = q_all.copy()
        spread = 0.0 if attempt == 0 else 1.0
        guess[start : start + 7] = np.asarray(PRESENT_CATCHER) + rng.uniform(-spread, spread, 7)
        prog.SetInitialGuess(q, guess)
        result = Solve(prog)
        if result.is_success():
            sol = result.GetSolution(q)
            cost = float(np.sum((sol[start : start + 7] - neutral) ** 2))
            if best is None or cost < best[0]:
                best = (cost, sol)
    if best is None:
        raise TampError(f"no catcher pose presents the {shape} cavity at {tuple(point)}")
    joints = tuple(float(v) for v in best[1][start : start + 7])
    cam.set_arms(NEUTRAL_PICKER, joints)
    X_WK = np.asarray(cavity.CalcPoseInWorld(cam.plant_context).GetAsMatrix4())
    return PresentedCavity(shape, joints, X_WK)


def pose_cavity(cam: StationCamera, presented: PresentedCavity) -> None:
    """The catcher presenting its cavity, the picker neutral, every piece parked."""
    from tamp.sim.poses import NEUTRAL_PICKER

    cam.set_arms(NEUTRAL_PICKER, presented.catcher)
    cam.set_piece_poses({s: None for s in SHAPE_IDS})


def face_rotation_deg(R_WF: Array, X_WB: Array) -> float:
    """The angle (degrees, in [0, 360)) of body B's x axis about the z axis of a plane frame
    with axes R_WF (3x3, world): the rotation perception should measure."""
    R_FB = R_WF.T @ X_WB[:3, :3]
    return math.degrees(math.atan2(R_FB[1, 0], R_FB[0, 0])) % 360.0
