"""Insertion judgement: exact containment of the piece's shadow in the cavity outline, its
symmetry, its derived tolerances (and the table of them in drake_models/README.md); in the
simulator (slow), a held piece released at the presented cavity goes in, a turned one falls."""

from __future__ import annotations

import math
import re
from dataclasses import replace

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from tamp.arrays import vec
from tamp.domain.shapes import SHAPE_IDS, get_shape
from tamp.sim import station as st
from tamp.sim.insertion import (
    MAX_STANDOFF,
    InsertionStatus,
    judge,
    tolerances,
)
from tamp.sim.models import MODELS_DIR
from tamp.sim.physics_benchmark import PickerIK, joint_move
from tamp.sim.scenario import CameraParams, default_scenario
from tamp.sim.simulation import PARK_DEPTH, SimStation

H = 0.015  # half a piece's height
CAVITY = RigidTransform(RollPitchYaw(0.3, -0.5, 1.1), vec([1.0, 0.1, 1.2]))
"""Any cavity frame: the judgement works in it."""


def _at(dx: float = 0.0, dy: float = 0.0, yaw_deg: float = 0.0, lift: float = 0.005,
        tilt_deg: float = 0.0) -> RigidTransform:  # fmt: skip
    """A piece pose relative to CAVITY: shifted, turned about the normal, tilted about x,
    its bottom face ``lift`` outside the tangent plane."""
    R = RotationMatrix.MakeZRotation(math.radians(yaw_deg)).multiply(
        RotationMatrix.MakeXRotation(math.radians(tilt_deg))
    )
    return CAVITY.multiply(RigidTransform(R, vec([dx, dy, lift + H])))


@pytest.mark.parametrize("shape", SHAPE_IDS)
def test_aligned_and_symmetric_equivalents_fit(shape: str) -> None:
    period = 360.0 / get_shape(shape).symmetry
    for k in range(get_shape(shape).symmetry):
        verdict = judge(shape, _at(yaw_deg=k * period), shape, CAVITY)
        assert verdict.status is InsertionStatus.FITS, k
        assert abs(verdict.angle_deg) < 1e-6 and verdict.offset < 1e-12
    assert verdict.standoff == pytest.approx(0.005)


@pytest.mark.parametrize("shape", SHAPE_IDS)
def test_the_tolerances_are_the_edge_of_fitting(shape: str) -> None:
    tol = tolerances(shape)
    assert 0.0004 < tol.offset < 0.003 and 1.0 < tol.angle_deg < 17.0
    for a in np.linspace(0, 2 * math.pi, 24, endpoint=False):
        d = 0.98 * tol.offset
        assert judge(shape, _at(d * math.cos(a), d * math.sin(a)), shape, CAVITY).fits
    beyond = [
        judge(shape, _at(1.2 * tol.offset * math.cos(a), 1.2 * tol.offset * math.sin(a)),
              shape, CAVITY).fits
        for a in np.linspace(0, 2 * math.pi, 72, endpoint=False)
    ]  # fmt: skip
    assert not all(beyond)
    for sign in (1, -1):
        assert judge(shape, _at(yaw_deg=sign * 0.98 * tol.angle_deg), shape, CAVITY).fits
    turned = [judge(shape, _at(yaw_deg=s * (tol.angle_deg + 0.5)), shape, CAVITY) for s in (1, -1)]
    assert any(v.status is InsertionStatus.MISALIGNED for v in turned)


def test_depth_face_and_tilt() -> None:
    assert judge("hexagon", _at(lift=MAX_STANDOFF + 0.001), "hexagon", CAVITY).status is (
        InsertionStatus.TOO_FAR
    )
    assert judge("hexagon", _at(lift=-0.01), "hexagon", CAVITY).status is InsertionStatus.TOO_FAR
    upside_down = _at(tilt_deg=180.0, lift=0.005)
    assert judge("hexagon", upside_down, "hexagon", CAVITY).status is InsertionStatus.WRONG_FACE
    tilted = judge("hexagon", _at(tilt_deg=15.0), "hexagon", CAVITY)
    assert tilted.status is InsertionStatus.MISALIGNED and tilted.tilt_deg == pytest.approx(15.0)
    assert judge("hexagon", _at(tilt_deg=1.0), "hexagon", CAVITY).fits


def test_other_shapes() -> None:
    """The star's tips are the pentagon's corners: geometry lets it through, the domain
    does not; the pentagon never passes the star's cavity."""
    assert judge("star5", _at(), "pentagon", CAVITY).status is InsertionStatus.WRONG_SHAPE
    assert judge("star5", _at(), "pentagon", CAVITY, accept_other_shapes=True).fits
    assert judge("pentagon", _at(), "star5", CAVITY).status is InsertionStatus.MISALIGNED
    assert judge("triangle", _at(), "hexagon", CAVITY).status is InsertionStatus.WRONG_SHAPE
    assert judge("cross", _at(), "star8", CAVITY).status is InsertionStatus.MISALIGNED


def test_readme_lists_the_tolerances() -> None:
    text = (MODELS_DIR / "README.md").read_text()
    rows = dict(
        (m.group(1), (float(m.group(2)), float(m.group(3))))
        for m in re.finditer(r"^\| `(\w+)` \| ([\d.]+) \| ([\d.]+) \|", text, re.M)
    )
    assert set(rows) == set(SHAPE_IDS)
    for shape, (mm, deg) in rows.items():
        tol = tolerances(shape)
        assert mm == pytest.approx(tol.offset * 1000, abs=0.006)
        assert deg == pytest.approx(tol.angle_deg, abs=0.006)


# --- in the simulator ---------------------------------------------------------------------


def _carry_to_cavity(sim: SimStation, ik: PickerIK, label: str, turn_deg: float) -> None:
    """Pick ``label``, present its cavity and bring the piece to it (bottom face 5 mm out),
    turned by ``turn_deg`` about the cavity normal."""
    from tamp.sim.physics_benchmark import GRASP_Z, grasp_yaw, top_down

    shape = sim.truth.shape_of(label)
    X = sim.truth.piece_pose(label)
    yaw = grasp_yaw(shape, float(RollPitchYaw(X.rotation()).vector()[2]))
    x, y = X.translation()[:2]
    q0 = sim.arm_positions(st.PICKER)
    q_pre = ik.solve(top_down(x, y, GRASP_Z + 0.1, yaw), q0)
    q_grasp = ik.solve(top_down(x, y, GRASP_Z, yaw), q_pre)
    sim.follow(st.PICKER, joint_move(q0, q_pre))
    sim.follow(st.PICKER, joint_move(sim.arm_positions(st.PICKER), q_grasp, 1.0))
    sim.close_gripper()
    assert sim.truth.held_piece() == label
    sim.follow(st.PICKER, joint_move(sim.arm_positions(st.PICKER), q_pre, 1.0))
    sim.follow(st.PICKER, joint_move(sim.arm_positions(st.PICKER), st.NEUTRAL_PICKER))
    q_cat = ik.present(shape, st.NEUTRAL_CATCHER)
    sim.follow(st.CATCHER, joint_move(sim.arm_positions(st.CATCHER), q_cat))
    X_TP = sim.tcp_pose().inverse().multiply(sim.truth.piece_pose(label))  # measured in hand
    turn = RotationMatrix.MakeZRotation(math.radians(turn_deg))
    X_CP = RigidTransform(turn, vec([0, 0, 0.005 + H]))
    X_WC = sim.cavity_pose(shape)
    out = X_WC.multiply(RigidTransform(vec([0, 0, 0.08]))).multiply(X_CP)
    q_out = ik.solve(out.multiply(X_TP.inverse()), st.NEUTRAL_PICKER, tries=20)
    q_in = ik.solve(X_WC.multiply(X_CP).multiply(X_TP.inverse()), q_out)
    sim.follow(st.PICKER, joint_move(sim.arm_positions(st.PICKER), q_out, 2.5))
    sim.follow(st.PICKER, joint_move(sim.arm_positions(st.PICKER), q_in, 1.0), settle=0.5)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("label", "turn", "fits"), [("hexagon", 0.0, True), ("star5", 10.0, False)]
)
def test_a_released_piece_drops_through_its_cavity_or_stays_on_the_rim(
    label: str, turn: float, fits: bool
) -> None:
    # Contact alone decides: the cavity faces up, the piece is let go 5 mm above it.
    sim = SimStation(replace(default_scenario(), camera=CameraParams(enabled=False)))
    _carry_to_cavity(sim, PickerIK(), label, turn)
    X_WC = sim.cavity_pose(sim.truth.shape_of(label))
    verdict = judge(sim.truth.shape_of(label), sim.truth.piece_pose(label), label, X_WC)
    assert verdict.fits is fits, verdict
    sim.open_gripper()
    sim.advance(1.0)
    assert sim.truth.held_piece() is None
    if fits:
        assert label in sim.truth.in_ball()
        assert sim.truth.piece_pose(label).translation()[2] == pytest.approx(-PARK_DEPTH)
    else:
        assert label not in sim.truth.in_ball()
        above = X_WC.inverse().multiply(sim.truth.piece_pose(label)).translation()[2]
        assert above > 0.0  # it rests on the collar, outside the ball
