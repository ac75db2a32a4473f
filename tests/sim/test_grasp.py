"""A real grasp: the fingers squeeze a piece, friction alone lifts and carries it, opening
drops it. Plus what the Drake world relies on around it: sleeping and waking pieces, the
held piece by contact, a dropped piece (fault injection), removal, the camera."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from tamp.arrays import vec
from tamp.domain.scene import TABLE_TOP_Z
from tamp.domain.shapes import PIECE_HEIGHT, SHAPE_IDS
from tamp.errors import TampError
from tamp.sim import station as st
from tamp.sim.physics_benchmark import (
    GRASP_Z,
    HELD_TOLERANCE,
    PickerIK,
    grasp_yaw,
    joint_move,
    pick_and_carry,
    top_down,
)
from tamp.sim.scenario import CameraParams, PiecePose, Scenario, default_scenario
from tamp.sim.simulation import PARK_DEPTH, SimStation

REST_Z = TABLE_TOP_Z + PIECE_HEIGHT / 2
"""Height of a resting piece's centroid."""


@pytest.fixture(scope="module")
def ik() -> PickerIK:
    return PickerIK()


@pytest.fixture(scope="module")
def sim() -> SimStation:
    """The ten-piece scene with the Kinect."""
    return SimStation(default_scenario())


def test_a_piece_is_picked_carried_by_friction_and_dropped(
    sim: SimStation, ik: PickerIK, repo: Path
) -> None:
    label = "triangle"  # the hardest: a vertex against one pad
    assert label in sim.truth.asleep()
    start = sim.truth.piece_pose(label).translation()
    trial = pick_and_carry(sim, ik, label)
    assert trial.held_after_close == label
    assert trial.lifted and trial.dropped
    assert trial.slip < HELD_TOLERANCE and trial.turn_deg < 3.0
    assert trial.success
    # bench/results/sim.md's first trial is this one (its station had moved its arms first).
    committed = json.loads((repo / "bench" / "results" / "sim.json").read_text())["trials"][0]
    assert (committed["seed"], committed["shape"]) == (None, label)
    assert committed["success"] is True and committed["held_after_close"] == label
    assert trial.slip == pytest.approx(committed["slip"], abs=3e-4)
    assert trial.sim_time == pytest.approx(committed["sim_time"], abs=0.05)
    # Put back within a few mm of where it was, and asleep again once the hand left.
    assert np.linalg.norm(sim.truth.piece_pose(label).translation()[:2] - start[:2]) < 0.01
    assert label in sim.truth.asleep()
    # The neighbours never woke up, let alone moved.
    for p in default_scenario().pieces:
        if p.label != label:
            assert (
                np.linalg.norm(sim.truth.piece_pose(p.label).translation()[:2] - (p.x, p.y)) < 1e-9
            )


def test_closing_on_nothing_holds_nothing(sim: SimStation) -> None:
    grip = sim.close_gripper()
    assert sim.truth.held_piece() is None and grip.opening < 0.001
    grip = sim.open_gripper()
    assert sim.truth.held_piece() is None
    assert grip.opening == pytest.approx(st.GRIPPER_OPEN[0], abs=2e-3)


def _grasp(sim: SimStation, ik: PickerIK, label: str) -> np.ndarray:
    """Close on ``label`` where it lies and lift it 0.15; returns the lift posture."""
    X = sim.truth.piece_pose(label)
    yaw = grasp_yaw(sim.truth.shape_of(label), float(RollPitchYaw(X.rotation()).vector()[2]))
    x, y = X.translation()[:2]
    q0 = sim.arm_positions(st.PICKER)
    q_pre = ik.solve(top_down(x, y, GRASP_Z + 0.1, yaw), q0)
    q_grasp = ik.solve(top_down(x, y, GRASP_Z, yaw), q_pre)
    q_lift = ik.solve(top_down(x, y, GRASP_Z + 0.15, yaw), q_grasp)
    sim.follow(st.PICKER, joint_move(q0, q_pre))
    sim.follow(st.PICKER, joint_move(sim.arm_positions(st.PICKER), q_grasp, 1.0))
    sim.close_gripper()
    assert sim.truth.held_piece() == label
    sim.follow(st.PICKER, joint_move(sim.arm_positions(st.PICKER), q_lift, 1.0))
    return q_lift


def test_a_piece_knocked_out_of_the_hand_falls(sim: SimStation, ik: PickerIK) -> None:
    """Fault injection: truth.set_piece_pose moves the held piece; it falls to the table."""
    label = "cross"
    q_lift = _grasp(sim, ik, label)
    assert sim.truth.held_piece() == label
    X = sim.truth.piece_pose(label)
    shifted = vec(np.asarray(X.translation()) + np.array([0.0, 0.08, 0.0]))
    sim.truth.set_piece_pose(label, RigidTransform(X.rotation(), shifted))
    sim.advance(1.0)
    assert sim.truth.held_piece() is None
    assert sim.truth.piece_pose(label).translation()[2] == pytest.approx(REST_Z, abs=2e-4)
    sim.open_gripper()
    sim.follow(st.PICKER, joint_move(q_lift, st.NEUTRAL_PICKER))


def test_removed_pieces_leave_the_scene_and_the_camera(sim: SimStation) -> None:
    images = sim.render()
    assert images.rgb.shape == (480, 640, 3) and images.label.shape == (480, 640)
    body = {k: int(sim.plant.GetBodyByName(sim.truth.shape_of(k), sim.station.pieces[k]).index())
            for k in sim.pieces}  # fmt: skip
    seen = set(np.unique(images.label).tolist())
    assert all(b in seen for b in body.values())
    label = "star6"
    sim.remove_piece(label)  # as after an insertion
    assert label in sim.truth.asleep()
    sim.advance(0.2)
    assert sim.truth.piece_pose(label).translation()[2] == pytest.approx(-PARK_DEPTH)
    assert body[label] not in set(np.unique(sim.render().label).tolist())
    # A removed piece can be put back (e.g. to replay a scene): it falls and rests again.
    sim.truth.set_piece_pose(label, RigidTransform(vec([0.78, 0.33, REST_Z + 0.01])))
    assert label not in sim.truth.asleep()
    sim.advance(0.6)
    assert sim.truth.piece_pose(label).translation()[2] == pytest.approx(REST_Z, abs=2e-4)
    assert label in sim.truth.asleep()
    with pytest.raises(TampError, match="no piece 'nonesuch'"):
        sim.truth.piece_pose("nonesuch")


YAWS = (0.0, 37.0, 101.0)


@pytest.mark.slow
@pytest.mark.parametrize("yaw", YAWS)
def test_every_shape_is_picked_at_several_yaws(ik: PickerIK, yaw: float) -> None:
    """All ten shapes, at their places in the default scene, turned by ``yaw``."""
    pieces = tuple(
        replace(p, yaw_deg=(p.yaw_deg + yaw) % 360.0) for p in default_scenario().pieces
    )  # fmt: skip
    sim = SimStation(Scenario(pieces=pieces, camera=CameraParams(enabled=False)))
    failures = []
    for label in SHAPE_IDS:
        trial = pick_and_carry(sim, ik, label)
        if not trial.success:
            failures.append(trial)
    assert failures == []


@pytest.mark.slow
def test_a_lone_piece_anywhere_in_the_region(ik: PickerIK) -> None:
    """One piece at the corners of the table region the picker reaches top-down."""
    rng = np.random.default_rng(5)
    for x, y in ((0.58, -0.27), (0.88, -0.27), (0.58, 0.52), (0.88, 0.52)):
        shape = SHAPE_IDS[int(rng.integers(len(SHAPE_IDS)))]
        piece = PiecePose(shape, x, y, float(rng.uniform(0, 360)))
        sim = SimStation(Scenario(pieces=(piece,), camera=CameraParams(enabled=False)))
        trial = pick_and_carry(sim, ik, piece.label)
        assert trial.success, (piece, trial)
        assert math.isfinite(trial.max_tracking_error)
