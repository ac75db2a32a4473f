"""The qualitative poses, by IK on the planning models.

Picker: NEUTRAL (``tamp.sim.station.NEUTRAL_PICKER``, out of the camera's view); SHOW (the
TCP ``SHOW_DISTANCE`` in front of the Kinect on its optical axis, the approach axis pointing
back at the camera, so the camera sees the held piece's bottom face); PRE_GRASP, GRASP and
LIFT (top-down: the TCP at the piece's centroid, PRE_GRASP_HEIGHT above it, or LIFT_HEIGHT
above where it is); PRE_INSERT and INSERT (the held piece aligned with the presented cavity,
its bottom face INSERT_STANDOFF, or that plus PRE_INSERT_DISTANCE, outside it). Catcher:
NEUTRAL and one pose per cavity, the cavity frame at ``INSERTION_POINT_W`` with its normal
along ``INSERTION_NORMAL_W``.

The TCP lies on joint 7's axis, so every top-down or insertion pose is solved once for the
position and the approach axis; the roll about that axis is joint 7's alone. A grasp's roll
is the piece's estimated yaw plus the squeeze angle (the fingers close across the outline's
narrowest width), modulo the piece's symmetry and the gripper's own half turn; an
insertion's is the cavity's, modulo the piece's symmetry. Of these equivalents the planner
keeps the one nearest the current joint 7 that is inside the limits and collision-free.

What does not depend on the instance (the SHOW pose, the catcher's cavity poses, the
insertion postures and a grid of top-down postures over the table that seeds the grasp IK)
is computed once and cached (``tamp.motion.cache``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from tamp.arrays import Array, vec
from tamp.domain import shapes
from tamp.domain.shapes import PIECE_HEIGHT, get_shape
from tamp.motion.ik import FrameGoal, IkSolver
from tamp.motion.model import JOINT_MARGIN, ArmModel, held_pose_in_tcp
from tamp.motion.station_geometry import StationGeometry
from tamp.motion.types import Arm, HeldPiece, MotionState, TablePiece
from tamp.sim import station as st
from tamp.sim.models import TABLE_TOP_Z, cavity_poses

SHOW_DISTANCE = 0.45
"""The SHOW pose's TCP (the held piece's centre) lies this far (m) from the Kinect along
its optical axis. The camera hangs 0.9 m in front of the picker's shoulder, so the arm is
nearly stretched anywhere on the axis; nearer the camera it is less so: over 30 random
restarts the best solution keeps every joint at least 12 % of its range from its limits
at 0.40 m, 10 % at 0.45 m, 7 % at 0.60 m and under 2 % from 0.70 m. 0.45 m is the
nearest that stays clear of a Kinect's near limit of depth; the piece spans about 60
pixels there."""
PRE_GRASP_HEIGHT = 0.10
LIFT_HEIGHT = 0.10
GRASP_RISE = 0.010
"""m: the TCP grasps this far above the piece's centroid, so 12 mm of the piece reach past the
finger tips (which end 13 mm beyond the TCP) and can be pushed through a cavity's 6 to 12 mm
wall before the fingers meet the ball; the pads still hold the piece's top 8 mm, the
piece's centre of mass right under the middle of their grip."""
GRASP_Z = TABLE_TOP_Z + PIECE_HEIGHT / 2 + st.PIECE_CLEARANCE + GRASP_RISE
"""Height of the TCP at a grasp: GRASP_RISE above the piece's centroid."""
INSERT_STANDOFF = 0.01
"""At INSERT the held piece's bottom face is this far outside the cavity's tangent point."""
PRE_INSERT_DISTANCE = 0.08
"""PRE_INSERT backs the piece out along the cavity normal by this much more."""
RETREAT_DISTANCE = PRE_INSERT_DISTANCE
"""RETREAT backs the empty gripper out along its approach axis by this much."""
TABLE_POSTURE = (0.0, 1.0, 0.0, 2.0, 0.0, 0.1, 0.0)
"""The nominal posture of top-down IK over the table (elbow up, leaning forward)."""
FACING = ((-1.2, 1.2), (0.0, 2.0))
"""Bounds (rad) on joints 1 and 2 of the cached poses: the arm faces the table and leans
towards it (as the ``present`` pose of ``tamp.sim.poses`` does)."""
GRID_X = (0.45, 1.05)
GRID_Y = (-0.40, 0.60)
GRID_STEP = 0.10
"""The top-down seed grid covers the camera's table region with a margin."""
FALLBACK_ROLL_STEP_DEG = 15.0
"""When no grasp across the narrowest width is clear, other rolls are tried in these steps."""
STEADY_GRASP_YAW_DEG: Mapping[str, float] = MappingProxyType({"trapezoid": 0.0})
"""Shapes whose two grasps across the narrowest width (the gripper's half turn apart) do not
hold alike, and the held yaw (``HeldPiece.yaw_deg``, modulo the shape's period) of the one
that holds steady: it is preferred, the other half turn comes first among the fallbacks.
Measured by the experimenter (the true piece in the TCP frame after each step, seeds 1 and 4
and the trapezoid's one-piece seed): the trapezoid held at 180 degrees tilts about the
squeeze axis while the arms wait at neutral and the catcher turns the ball, to 4.2 and 5.2
degrees by the cavity, and jams there; held at 0 it stays within 1.6 and goes in at the first
push. The other shapes without a half-turn symmetry held alike both ways on seed 1 (the
circular sector 7.5 degrees by the cavity either way; pentagon, trapezium, star5 and
triangle under 3)."""


def cache_constants() -> dict[str, Any]:
    """The constants the cached poses depend on (part of the cache key)."""
    return {
        "show_distance": SHOW_DISTANCE,
        "pre_grasp": PRE_GRASP_HEIGHT,
        "grasp_z": GRASP_Z,
        "insert": [INSERT_STANDOFF, PRE_INSERT_DISTANCE, RETREAT_DISTANCE],
        "table_posture": TABLE_POSTURE,
        "facing": FACING,
        "grid": [GRID_X, GRID_Y, GRID_STEP],
        "insertion": [st.INSERTION_POINT_W, st.INSERTION_NORMAL_W],
        "neutral": [st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER, st.GRIPPER_OPEN],
        "joint_margin": JOINT_MARGIN,
        "cavities": {k: [list(R.ravel()), list(p)] for k, (R, p) in cavity_poses().items()},
        "version": 2,
    }


# --- geometry of the poses ------------------------------------------------------------------


def squeeze_angle(shape_id: str) -> float:
    """Direction (rad in [0, pi), piece frame) across which the outline is narrowest: the
    fingers close along it (``tamp.domain.shapes.squeeze_angle``, folded to half a turn)."""
    return shapes.squeeze_angle(shape_id) % math.pi


def squeezed_offset(shape_id: str, yaw_deg: float) -> float:
    """Where the fingers leave the piece's centroid along the TCP's y axis (m), the axis the
    fingers close along, for a piece held at ``yaw_deg`` (``HeldPiece``). The fingers are
    coupled about the TCP, so they push the piece until its outline spans them symmetrically:
    its extent along y ends centred on the TCP, whatever the table estimate said. For a shape
    symmetric across the squeeze axis that leaves the centroid on the TCP; for a triangle it
    is a third of the height off it."""
    psi = math.radians(yaw_deg)
    pts = np.asarray(get_shape(shape_id).polygon(), float)
    # X_TP = Rz(psi) Rx(pi): the piece's (u, v) is (u, -v) before the turn about z.
    y = math.sin(psi) * pts[:, 0] - math.cos(psi) * pts[:, 1]
    return -float(y.max() + y.min()) / 2


def symmetry_period(shape_id: str | None) -> float:
    """Rotation (rad) that maps the outline onto itself (2 pi for no symmetry)."""
    return 2 * math.pi if shape_id is None else 2 * math.pi / get_shape(shape_id).symmetry


def wrap(a: float) -> float:
    """An angle in (-pi, pi]."""
    return math.pi - (math.pi - a) % (2 * math.pi)


def _unique_angles(angles: Sequence[float]) -> list[float]:
    """The angles (mod 2 pi) without repeats (to 1e-6 rad), first occurrences in order."""
    out: list[float] = []
    seen: set[int] = set()
    for a in angles:
        a = a % (2 * math.pi)
        key = round(a * 1e5) % round(2 * math.pi * 1e5)
        if not {key - 1, key, key + 1} & seen:
            seen.add(key)
            out.append(a)
    return out


def grasp_yaws(piece: TablePiece, squeeze: float | None = None) -> tuple[list[float], list[float]]:
    """Held-piece yaws (rad; ``HeldPiece.yaw_deg`` in radians) for a grasp of ``piece``:
    the preferred ones, then the fallbacks (``grasp_tiers``' first tier, then the others)."""
    first, *rest = grasp_tiers(piece, squeeze)
    return first, [a for tier in rest for a in tier]


def grasp_tiers(piece: TablePiece, squeeze: float | None = None) -> list[list[float]]:
    """Held-piece yaws (rad) for a grasp of ``piece`` in tiers, each tried before the next:
    across the narrowest width, with every symmetric equivalent and the gripper's half turn
    (for a shape of ``STEADY_GRASP_YAW_DEG`` the steady half turn, then the other); then
    fallbacks at other rolls. ``squeeze``: the shape's ``squeeze_angle`` when known."""
    period = symmetry_period(piece.shape)
    if squeeze is None or piece.shape is None:
        squeeze = squeeze_angle(piece.shape) if piece.shape is not None else 0.0
    alpha = squeeze + math.pi / 2
    n = round(2 * math.pi / period)
    preferred = _unique_angles([alpha + k * period + m * math.pi for k in range(n) for m in (0, 1)])
    step = math.radians(FALLBACK_ROLL_STEP_DEG)
    fallback = _unique_angles(
        [alpha + i * step + m * math.pi for i in range(1, round(math.pi / step)) for m in (0, 1)]
    )
    rest = _unique_angles(preferred + fallback)[len(preferred) :]
    steady = STEADY_GRASP_YAW_DEG.get(piece.shape or "")
    if steady is None:
        return [preferred, rest]
    holds = [a for a in preferred if _same_class(a, math.radians(steady), period)]
    return [holds, [a for a in preferred if a not in holds], rest]


def _same_class(a: float, b: float, period: float) -> bool:
    """Angles ``a`` and ``b`` (rad) are equal modulo ``period``."""
    d = (a - b) % period
    return min(d, period - d) < 1e-6


def tcp_over_piece(piece: TablePiece, held_yaw: float, height: float) -> RigidTransform:
    """X_WT of a top-down grasp of ``piece`` with held yaw ``held_yaw``, ``height`` above it."""
    R = RotationMatrix.MakeZRotation(math.radians(piece.yaw_deg) + held_yaw).multiply(
        RotationMatrix.MakeXRotation(math.pi)
    )
    return RigidTransform(R, vec([piece.x, piece.y, GRASP_Z + height]))


def held_pose(held: HeldPiece) -> RigidTransform:
    """X_TP of a held piece."""
    return held_pose_in_tcp(held)


def insertion_tcp_poses(
    X_WC: RigidTransform, held: HeldPiece, standoff: float
) -> list[RigidTransform]:
    """X_WT for each symmetric equivalent of the held piece aligned with cavity frame C, its
    bottom face ``standoff`` outside it: X_WP = X_WC Tz(standoff + h/2) Rz(j period)."""
    period = symmetry_period(held.shape)
    X_PT = held_pose(held).inverse()
    out = []
    for j in range(round(2 * math.pi / period)):
        X_CP = RigidTransform(
            RotationMatrix.MakeZRotation(j * period), vec([0.0, 0.0, standoff + PIECE_HEIGHT / 2])
        )
        out.append(X_WC.multiply(X_CP).multiply(X_PT))
    return out


def camera_pose(geometry: StationGeometry) -> RigidTransform:
    """X_WB of the Kinect's optical frame (z forward)."""
    frame = geometry.plant.GetFrameByName(st.CAMERA_FRAME, geometry.station.picker)
    return frame.CalcPoseInWorld(geometry.context)


def show_goal(model: ArmModel, geometry: StationGeometry) -> FrameGoal:
    X = camera_pose(geometry)
    z = X.rotation().matrix()[:, 2]
    assert model.tcp is not None
    return FrameGoal(model.tcp, X.translation() + SHOW_DISTANCE * z, z_W=-z)


def cavity_goal(model: ArmModel, shape_id: str) -> FrameGoal:
    frame = model.cavity_frames[f"cavity_{shape_id}"]
    return FrameGoal(frame, vec(st.INSERTION_POINT_W), z_W=vec(st.INSERTION_NORMAL_W))


# --- rolls about the approach axis --------------------------------------------------------


def roll_to(model: ArmModel, q: Array, X_WT: RigidTransform, tol: float = 0.01) -> list[Array]:
    """Configurations equal to ``q`` but for joint 7 that put the TCP at ``X_WT`` (whose
    position and z axis ``q`` already reaches, to ``tol`` rad), inside the joint limits
    (with JOINT_MARGIN): joint 7 turns the TCP about its own z axis."""
    R_rel = model.tcp_pose(q).rotation().inverse().multiply(X_WT.rotation()).matrix()
    if R_rel[2, 2] < math.cos(tol):
        return []
    delta = math.atan2(R_rel[1, 0], R_rel[0, 0])
    lo, hi = model.lower[6] + JOINT_MARGIN, model.upper[6] - JOINT_MARGIN
    out = []
    for n in (-1, 0, 1):
        q7 = q[6] + delta + 2 * math.pi * n
        if lo <= q7 <= hi:
            c = q.copy()
            c[6] = q7
            out.append(c)
    return out


@dataclass(frozen=True)
class Candidate:
    q: Array
    held_yaw: float | None = None
    """For a grasp: the held piece's yaw (rad) this configuration will give."""


def ranked(cands: list[Candidate], q_ref: Array) -> list[Candidate]:
    """Nearest to ``q_ref`` first (joint-space distance, joint 7 included)."""
    return sorted(cands, key=lambda c: float(np.linalg.norm(c.q - q_ref)))


# --- the seed grid --------------------------------------------------------------------------


def grid_axes() -> tuple[Array, Array]:
    xs = np.arange(GRID_X[0], GRID_X[1] + 1e-9, GRID_STEP)
    ys = np.arange(GRID_Y[0], GRID_Y[1] + 1e-9, GRID_STEP)
    return xs, ys


def solve_grid(model: ArmModel, ik: IkSolver, height: float) -> list[list[list[float] | None]]:
    """Top-down postures (TCP z down at GRASP_Z + height) on the grid, by continuation from
    TABLE_POSTURE with the arm alone (no pieces): seeds, not answers."""
    assert model.tcp is not None
    xs, ys = grid_axes()
    nominal = np.array(TABLE_POSTURE)
    rows: list[list[list[float] | None]] = []
    previous_row: list[list[float] | None] | None = None
    for x in xs:
        row: list[list[float] | None] = []
        for j, y in enumerate(ys):
            seeds = [nominal]
            if j > 0 and row[j - 1] is not None:
                seeds.insert(0, np.array(row[j - 1]))
            if previous_row is not None and previous_row[j] is not None:
                seeds.insert(0, np.array(previous_row[j]))
            goal = FrameGoal(model.tcp, vec([x, y, GRASP_Z + height]), z_W=vec([0, 0, -1.0]))
            # The lowest posture cost of the seeds' solutions, so the grid stays on one
            # branch (a first success can drift onto another wrist branch).
            found = [ik.solve_once(goal, seed, nominal, collision=False, precise=True)
                     for seed in seeds]  # fmt: skip
            solutions = [q for q in found if q is not None]
            q = min(solutions, key=lambda q: float(np.sum((q - nominal) ** 2)), default=None)
            row.append(None if q is None else [round(float(v), 6) for v in q])
        rows.append(row)
        previous_row = row
    return rows


def grid_seed(grid: list[list[list[float] | None]], x: float, y: float) -> Array | None:
    """Bilinear interpolation of the grid's postures around (x, y) (None outside it)."""
    xs, ys = grid_axes()
    fx = (x - xs[0]) / GRID_STEP
    fy = (y - ys[0]) / GRID_STEP
    i, j = math.floor(fx), math.floor(fy)
    if not (0 <= i < len(xs) - 1 and 0 <= j < len(ys) - 1):
        return None
    corners = [grid[i][j], grid[i + 1][j], grid[i][j + 1], grid[i + 1][j + 1]]
    if any(c is None for c in corners):
        present = [np.array(c) for c in corners if c is not None]
        return present[0] if present else None
    a, b = fx - i, fy - j
    c00, c10, c01, c11 = (np.array(c) for c in corners)  # type: ignore[arg-type]
    return np.asarray(
        (1 - a) * (1 - b) * c00 + a * (1 - b) * c10 + (1 - a) * b * c01 + a * b * c11, float
    )


def neutral(arm: Arm) -> Array:
    return np.array(st.NEUTRAL_PICKER if arm is Arm.PICKER else st.NEUTRAL_CATCHER, float)


def cavity_ids() -> list[str]:
    return list(cavity_poses())


def state_with_generic_held(state: MotionState) -> MotionState:
    """``state`` holding a piece (the bounding cylinder is the same for every shape)."""
    from dataclasses import replace

    return replace(state, held=HeldPiece("held", "cross", 0.0, (0.0, 0.0, GRASP_RISE)))
