"""Joint control of both arms in the simulator: holding under gravity, tracking any Drake
trajectory with either controller, refusing a trajectory that starts elsewhere."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from pydrake.math import BsplineBasis
from pydrake.trajectories import BsplineTrajectory

from tamp.errors import TampError
from tamp.sim import station as st
from tamp.sim.controllers import (
    BANDWIDTH,
    MIN_STIFFNESS,
    ArmDynamics,
    Control,
    Reference,
    arm_gains,
)
from tamp.sim.physics_benchmark import joint_move
from tamp.sim.scenario import CameraParams, default_scenario
from tamp.sim.simulation import SimConfig, SimStation

MOVE = np.array([0.4, 0.3, -0.3, -0.4, 0.5, 0.5, 0.8])


def _station(control: Control) -> SimStation:
    scenario = replace(default_scenario(), camera=CameraParams(enabled=False))
    return SimStation(scenario, SimConfig(control=control))


@pytest.fixture(scope="module")
def sim() -> SimStation:
    return _station(Control.PD)


def test_both_arms_hold_their_neutral_pose_under_gravity(sim: SimStation) -> None:
    sim.advance(0.5)
    for arm, q in ((st.PICKER, st.NEUTRAL_PICKER), (st.CATCHER, st.NEUTRAL_CATCHER)):
        assert np.max(np.abs(sim.arm_positions(arm) - np.array(q))) < 1e-4
    assert sim.truth.asleep() == frozenset(sim.pieces)  # nothing came near the pieces


@pytest.mark.parametrize("arm", [st.PICKER, st.CATCHER])
def test_each_arm_tracks_a_joint_move_and_settles(sim: SimStation, arm: str) -> None:
    q0 = sim.arm_positions(arm)
    out = sim.follow(arm, joint_move(q0, q0 + MOVE, 1.5))
    assert out.arm == arm and out.duration == pytest.approx(1.5)
    assert out.sim_time == pytest.approx(1.5 + sim.config.settle, abs=1e-6)
    # The errors include the step's own lag (speed x half a 4 ms step, about 2 mrad).
    assert out.max_error < 0.006 and out.final_error < 5e-4
    back = sim.follow(arm, joint_move(sim.arm_positions(arm), q0, 1.5))
    assert back.final_error < 5e-4
    assert np.max(np.abs(sim.arm_positions(arm) - q0)) < 5e-4


def test_a_bspline_trajectory_plugs_in(sim: SimStation) -> None:
    """The motion layer's optimiser returns B-splines: any 7-row Trajectory is accepted."""
    q0 = sim.arm_positions(st.PICKER)
    control = np.column_stack([q0, q0, q0 + MOVE / 2, q0 + MOVE, q0 + MOVE])
    basis = BsplineBasis(4, control.shape[1], initial_parameter_value=0.0,
                         final_parameter_value=2.0)  # fmt: skip
    spline = BsplineTrajectory(basis, [control[:, [k]] for k in range(control.shape[1])])
    out = sim.follow(st.PICKER, spline)
    assert out.max_error < 0.006
    np.testing.assert_allclose(sim.arm_positions(st.PICKER), q0 + MOVE, atol=5e-4)
    sim.follow(st.PICKER, joint_move(sim.arm_positions(st.PICKER), q0, 1.5))


def test_a_trajectory_must_start_where_the_arm_is(sim: SimStation) -> None:
    q0 = sim.arm_positions(st.CATCHER)
    with pytest.raises(TampError, match=r"starts 0\.300 rad from where the arm is"):
        sim.follow(st.CATCHER, joint_move(q0 + np.array([0.3, 0, 0, 0, 0, 0, 0]), q0))
    with pytest.raises(TampError, match="unknown arm 'left'"):
        sim.follow("left", joint_move(q0, q0))


def test_reference_feed_forward_is_the_standstill_torque_beyond_the_end() -> None:
    model = ArmDynamics("sphere")
    q0 = np.array(st.NEUTRAL_CATCHER)
    ref = Reference.sample(joint_move(q0, q0 + MOVE, 1.0), model, start_time=5.0)
    assert ref.start_time == 5.0 and ref.end_time == pytest.approx(6.0)
    still = model.inverse_dynamics(q0 + MOVE, np.zeros(7), np.zeros(7))
    np.testing.assert_allclose(ref.torque.value(7.0)[:, 0], still, atol=1e-9)
    np.testing.assert_allclose(ref.desired(9.0), q0 + MOVE, atol=1e-12)


def test_gains_give_every_joint_the_same_bandwidth_and_some_stiffness() -> None:
    model = ArmDynamics("gripper")
    q = np.array(st.NEUTRAL_PICKER)
    gains = arm_gains(model, q, Control.PD)
    m = model.mass_diagonal(q)
    kp, kd = np.array(gains.kp), np.array(gains.kd)
    np.testing.assert_allclose(kp, np.maximum(m * BANDWIDTH**2, MIN_STIFFNESS))
    np.testing.assert_allclose(kd, 2 * np.sqrt(kp * m))  # critically damped
    assert np.sum(kp > MIN_STIFFNESS) >= 3  # the shoulder and elbow keep the bandwidth
    assert arm_gains(model, q, Control.INVERSE_DYNAMICS).kp == (BANDWIDTH**2,) * 7


def test_the_feed_forward_knows_the_payload() -> None:
    model = ArmDynamics("gripper")
    q = np.array([0.4, 1.2, -1.1, 0.4, -0.2, 1.1, -0.7])  # reaching out
    zero = np.zeros(7)
    empty = model.inverse_dynamics(q, zero, zero)
    model.set_payload(0.05)
    loaded = model.inverse_dynamics(q, zero, zero)
    model.set_payload(0.0)
    assert 0.01 < np.max(np.abs(loaded - empty)) < 0.5  # 50 g about 0.2-0.9 m from the axes
    np.testing.assert_allclose(model.inverse_dynamics(q, zero, zero), empty)


def test_inverse_dynamics_controller_tracks_too() -> None:
    sim = _station(Control.INVERSE_DYNAMICS)
    q0 = sim.arm_positions(st.PICKER)
    out = sim.follow(st.PICKER, joint_move(q0, q0 + MOVE, 1.5))
    assert out.max_error < 0.006 and out.final_error < 5e-4
