"""The physics benchmark's scripted picks (bench/results/sim.md) and the simulator's own
tests: top-down grasp postures by Drake's InverseKinematics and straight joint-space moves.
This is the experimenter's code, not the robot's: it grasps where the simulator's truth
(``SimStation.truth``) puts the piece, to measure the grasp physics (slip, hold, timings)
apart from perception and planning, and nothing in the Drake world imports it. No
collision avoidance and no retiming: an episode's motions come from ``tamp.motion``.

A top-down grasp puts the TCP (0.115 beyond the tool plate) at the piece's centroid, its z
axis (the approach) along -z of the world and its y axis (the fingers' travel) across the
outline's narrowest width, as ``tamp.motion`` does: the fingers then close on two parallel
supporting lines of the convex hull, one of them flush with a hull edge.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve
from pydrake.trajectories import PiecewisePolynomial

from tamp.arrays import vec
from tamp.domain.scene import TABLE_TOP_Z
from tamp.domain.shapes import PIECE_HEIGHT, squeeze_angle
from tamp.errors import TampError
from tamp.sim import station as st
from tamp.sim.scenario import CameraParams, Scenario

GRASP_Z = TABLE_TOP_Z + PIECE_HEIGHT / 2 + st.PIECE_CLEARANCE
"""TCP height of a grasp: the centroid of a piece resting on the table."""
JOINT_SPEED = 0.6
"""rad/s: the mean speed of the largest joint change in ``joint_move``."""


def grasp_yaw(shape: str, piece_yaw: float) -> float:
    """Yaw (rad) of a top-down TCP frame whose y axis is the squeeze direction."""
    return piece_yaw + squeeze_angle(shape) - math.pi / 2


def top_down(x: float, y: float, z: float, yaw: float) -> RigidTransform:
    """X_WT: TCP at (x, y, z) pointing straight down, turned by ``yaw`` about the world z."""
    R = RotationMatrix.MakeZRotation(yaw).multiply(RotationMatrix.MakeXRotation(math.pi))
    return RigidTransform(R, vec([x, y, z]))


class PickerIK:
    """Postures for frame poses, solved on an arms-only copy of the station: the picker's
    TCP (``solve``) or a catcher's cavity (``present``)."""

    def __init__(self) -> None:
        scenario = Scenario(camera=CameraParams(enabled=False), visualise=False)
        self.station = st.build_station(replace(scenario, pieces=()))
        plant = self.station.plant
        self.plant = plant
        self.context = plant.CreateDefaultContext()
        self._tcp = plant.GetFrameByName("gripper_tcp", self.station.picker_gripper)
        self._start = plant.GetJointByName("wam_j1", self.station.picker).position_start()
        self._catcher = plant.GetJointByName("wam_j1", self.station.catcher).position_start()

    def present(self, cavity: str, seed: Any, tries: int = 8) -> np.ndarray:
        """Catcher joints with cavity ``cavity`` at INSERTION_POINT_W, its normal along
        INSERTION_NORMAL_W (towards the picker), nearest ``seed``."""
        plant = self.plant
        frame = plant.GetFrameByName(f"cavity_{cavity}", self.station.catcher_sphere)
        point, normal = vec(st.INSERTION_POINT_W), vec(st.INSERTION_NORMAL_W)

        def constrain(ik: InverseKinematics) -> None:
            ik.AddPositionConstraint(frame, vec([0, 0, 0]), plant.world_frame(), point, point)
            ik.AddAngleBetweenVectorsConstraint(
                frame, vec([0, 0, 1]), plant.world_frame(), normal, 0.0, 1e-3
            )

        q = self._solve(self._catcher, seed, constrain, tries, spread=0.8, rng_seed=1)
        if q is None:
            raise TampError(f"no catcher posture presenting cavity {cavity!r}")
        return q

    def solve(self, X_WT: RigidTransform, seed: Any, tries: int = 8) -> np.ndarray:
        """Picker joints placing the TCP at X_WT (1e-4 m, 1e-3 rad), nearest ``seed``."""
        plant = self.plant
        p = np.asarray(X_WT.translation(), dtype=float)

        def constrain(ik: InverseKinematics) -> None:
            lo, hi = vec(p - 1e-4), vec(p + 1e-4)
            ik.AddPositionConstraint(self._tcp, vec([0, 0, 0]), plant.world_frame(), lo, hi)
            ik.AddOrientationConstraint(
                self._tcp, RotationMatrix(), plant.world_frame(), X_WT.rotation(), 1e-3
            )

        q = self._solve(self._start, seed, constrain, tries, spread=0.6, rng_seed=0)
        if q is None:
            raise TampError(f"no picker posture for the TCP at {np.round(X_WT.translation(), 3)}")
        return q

    def _solve(
        self,
        i: int,
        seed: Any,
        constrain: Callable[[InverseKinematics], None],
        tries: int,
        spread: float,
        rng_seed: int,
    ) -> np.ndarray | None:
        """One arm's seven joints (from position ``i``) under ``constrain``, the other arm
        held where it is, nearest ``seed``; retried from random perturbations of the seed."""
        plant = self.plant
        q0 = plant.GetPositions(self.context).copy()
        q0[i : i + 7] = seed
        rng = np.random.default_rng(rng_seed)
        others = [k for k in range(len(q0)) if not i <= k < i + 7]
        for attempt in range(tries):
            ik = InverseKinematics(plant, self.context, with_joint_limits=True)
            q = ik.q()
            constrain(ik)
            prog = ik.get_mutable_prog()
            prog.AddBoundingBoxConstraint(vec(q0[others]), vec(q0[others]), q[others])
            prog.AddQuadraticErrorCost(vec(np.eye(len(q0))), q0, q)
            guess = q0.copy()
            if attempt:
                guess[i : i + 7] += rng.uniform(-spread, spread, 7)
            prog.SetInitialGuess(q, guess)
            result = Solve(prog)
            if result.is_success():
                return np.asarray(result.GetSolution(q))[i : i + 7]
        return None


def joint_move(q0: Any, q1: Any, duration: float | None = None) -> PiecewisePolynomial:
    """A cubic from rest to rest in joint space (largest change at JOINT_SPEED on average)."""
    q0, q1 = np.asarray(q0, float), np.asarray(q1, float)
    if duration is None:
        duration = max(0.5, float(np.max(np.abs(q1 - q0))) / JOINT_SPEED)
    zero = vec(np.zeros(len(q0)))
    knots: Any = np.column_stack([q0, q1])
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        [0.0, duration], knots, zero, zero
    )


PRE_GRASP_HEIGHT = 0.10
LIFT_HEIGHT = 0.15
RELEASE_HEIGHT = 0.005
"""m above its grasp height where a carried piece is let go."""
CARRY_TURN = 0.4
"""rad of picker joint 1 during the carry (the TCP sweeps about 0.2 m sideways)."""
HELD_TOLERANCE = 0.005
"""m: a carried piece must stay this close to where it sat in the hand."""


@dataclass(frozen=True)
class PickTrial:
    """One scripted pick of a piece: grasp, lift, carry, release."""

    label: str
    held_after_close: str | None
    lifted: bool
    """The piece rose with the gripper (its centroid LIFT_HEIGHT / 2 above the table)."""
    slip: float
    """m: how far the piece moved in the TCP frame between the grasp and the carry's end."""
    turn_deg: float
    """How far it turned in the TCP frame over the same span."""
    dropped: bool
    """After opening, the piece fell out of the hand back onto the table."""
    max_tracking_error: float
    sim_time: float

    @property
    def success(self) -> bool:
        return (
            self.held_after_close == self.label
            and self.lifted
            and self.slip < HELD_TOLERANCE
            and self.dropped
        )


def pick_and_carry(sim: Any, ik: PickerIK, label: str) -> PickTrial:
    """Grasp ``label`` top-down where it lies, lift it, swing it away and back, put it down
    and open the gripper (``sim`` is a ``tamp.sim.simulation.SimStation``)."""
    t0 = sim.time
    X = sim.truth.piece_pose(label)
    yaw = grasp_yaw(sim.truth.shape_of(label), float(RollPitchYaw(X.rotation()).vector()[2]))
    x, y = X.translation()[:2]
    q_start = sim.arm_positions(st.PICKER)
    q_pre = ik.solve(top_down(x, y, GRASP_Z + PRE_GRASP_HEIGHT, yaw), q_start)
    q_grasp = ik.solve(top_down(x, y, GRASP_Z, yaw), q_pre)
    q_lift = ik.solve(top_down(x, y, GRASP_Z + LIFT_HEIGHT, yaw), q_grasp)
    q_carry = q_lift + vec([CARRY_TURN, 0, 0, 0, 0, 0, 0])
    q_release = ik.solve(top_down(x, y, GRASP_Z + RELEASE_HEIGHT, yaw), q_grasp)
    errors: list[float] = []

    def go(q: Any, duration: float | None = None, settle: float | None = None) -> None:
        # From where the arm is: contact may have held it a little off its last target.
        move = joint_move(sim.arm_positions(st.PICKER), q, duration)
        errors.append(sim.follow(st.PICKER, move, settle).max_error)

    go(q_pre)
    go(q_grasp, 1.0)
    sim.close_gripper()
    held = sim.truth.held_piece()
    X_TP0 = sim.tcp_pose().inverse().multiply(sim.truth.piece_pose(label))
    go(q_lift, 1.2)
    go(q_carry, 1.2)
    X_TP1 = sim.tcp_pose().inverse().multiply(sim.truth.piece_pose(label))
    lifted = sim.truth.piece_pose(label).translation()[2] > GRASP_Z + LIFT_HEIGHT / 2
    # Back over its place and down to just above the table, so the scene stays tidy for
    # the next trial; then let go: the piece must fall out of the open hand.
    go(q_lift, 1.2)
    go(q_release, 1.0)
    sim.open_gripper(duration=1.0)
    go(q_pre, 1.0)
    dropped = (
        sim.truth.held_piece() is None
        and sim.truth.piece_pose(label).translation()[2] < GRASP_Z + 0.005
    )
    turn = X_TP0.rotation().inverse().multiply(X_TP1.rotation()).ToAngleAxis().angle()
    go(q_start, settle=0.1)
    return PickTrial(
        label=label,
        held_after_close=held,
        lifted=bool(lifted),
        slip=float(np.linalg.norm(X_TP1.translation() - X_TP0.translation())),
        turn_deg=math.degrees(turn),
        dropped=bool(dropped),
        max_tracking_error=max(errors),
        sim_time=sim.time - t0,
    )
