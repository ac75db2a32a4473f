"""Every returned trajectory starts and ends where it should, at rest, respects the joint
position, velocity and acceleration limits (sampled independently of the planner's own
check) and is collision-free at fine resolution; the fine check catches a 1 cm
penetration; an obstacle in the way makes the optimiser go around it; impossible or
malformed requests fail with a MotionError of the right kind within their budget."""

from __future__ import annotations

import math
import time
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from tamp.motion import poses
from tamp.motion.collision import check_path
from tamp.motion.ik import FrameGoal
from tamp.motion.retime import retime
from tamp.motion.trajectory import line, line_function
from tamp.motion.types import (
    Arm,
    HeldPiece,
    Method,
    Motion,
    MotionError,
    MotionFailure,
    MotionState,
    TablePiece,
    Target,
)
from tamp.sim import station as st

# A catcher posture reaching across the table between two picker postures over it, so that
# the straight joint-space line between them passes through the catcher's arm (the elbow at
# 1.2 rad: at 1.382 the hollow ball's collars leave no way around within the budget).
BLOCKING_CATCHER = (0.226, 0.911, -0.73, 1.2, 0.0, 0.0, 0.0)
PICKER_A = (-0.322, 0.891, -0.012, 2.107, 0.034, 0.144, 0.0)
PICKER_B = (0.478, 1.119, 0.058, 1.373, -0.085, 0.649, 0.0)


def assert_valid(planner: Any, motion: Motion, state: MotionState, samples: int = 100) -> None:
    """At rest at both ends, inside every limit, clear of everything (true distances on
    ``samples`` uniform instants, with the endpoints' own contact allowances)."""
    model = planner.models[motion.arm]
    traj, T = motion.trajectory, motion.duration
    np.testing.assert_allclose(motion.sample(0.0), motion.start, atol=1e-6)
    np.testing.assert_allclose(motion.sample(T), motion.goal, atol=1e-6)
    for t in (0.0, T):
        np.testing.assert_allclose(np.ravel(traj.EvalDerivative(t, 1)), 0.0, atol=1e-6)
    model.set_state(state)
    tol = 1 + 2e-3
    for t in np.linspace(0.0, T, samples):
        q = np.ravel(traj.value(t))
        assert np.all(q >= model.lower - 1e-9) and np.all(q <= model.upper + 1e-9)
        assert np.all(np.abs(np.ravel(traj.EvalDerivative(t, 1))) <= model.velocity * tol)
        assert np.all(np.abs(np.ravel(traj.EvalDerivative(t, 2))) <= model.acceleration * tol)
        _, true = model.clearances(q)
        assert true >= -1e-4, (motion.target, t, model.closest_pair(q))
    checks = motion.checks
    assert checks.min_clearance >= 0.0 and checks.samples >= 2
    assert checks.max_velocity_ratio <= tol and checks.max_acceleration_ratio <= tol
    assert motion.duration >= motion.optimal_duration - 1e-9
    assert motion.duration <= 1.1 * motion.optimal_duration


def test_a_grasp_and_insert_cycle(planner: Any) -> None:
    state = planner.initial_state()
    label = "star6"
    shape = state.piece(label).shape

    def move(arm: Arm, target: Target) -> Motion:
        nonlocal state
        motion = planner.plan_motion(state, arm, target)
        assert motion.arm is arm and motion.target == target
        assert_valid(planner, motion, state)
        state = state.with_arm(arm, motion.goal)
        return motion

    move(Arm.PICKER, Target.pre_grasp(label))
    grasp = move(Arm.PICKER, Target.grasp(label))
    state = planner.state_after_grasp(state, grasp)
    assert state.held is not None and state.held.label == label
    assert all(p.label != label for p in state.pieces)
    move(Arm.PICKER, Target.lift())
    move(Arm.PICKER, Target.show())
    move(Arm.PICKER, Target.neutral())
    move(Arm.CATCHER, Target.present_cavity(shape))
    move(Arm.PICKER, Target.pre_insert(shape))
    move(Arm.PICKER, Target.insert(shape))
    state = replace(state, held=None)
    move(Arm.PICKER, Target.retreat())
    move(Arm.PICKER, Target.neutral())
    move(Arm.CATCHER, Target.neutral())


def test_the_fine_check_catches_a_1cm_penetration(planner: Any) -> None:
    """The TCP slides sideways 1 cm lower than the top of a piece: the finger tips pass
    through its bounding cylinder by about 1 cm half-way, while both ends are clear."""
    model = planner.models[Arm.PICKER]
    piece = TablePiece("p", 0.75, 0.10, 0.0, "hexagon")
    state = MotionState(st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER, (piece,))
    model.set_state(state)
    top = poses.GRASP_Z - poses.GRASP_RISE + 0.015  # the piece's top face
    z = top - 0.01 + 0.013  # finger tips 1 cm below it (they reach 0.013 beyond the TCP)
    ik = planner.solvers[Arm.PICKER]
    nominal = np.array(poses.TABLE_POSTURE)
    ends = []
    for y in (-0.05, 0.25):
        goal = FrameGoal(model.tcp, np.array([0.75, y, z]), z_W=np.array([0.0, 0.0, -1.0]))
        ends.append(ik.solve_once(goal, nominal, nominal, collision=False, precise=True))
    q0, q1 = ends
    assert q0 is not None and q1 is not None
    assert min(model.clearances(q0)[1], model.clearances(q1)[1]) > 0.01
    check = check_path(model, line_function(q0, q1))
    assert not check.ok and check.bad_s
    assert check.min_clearance < -0.005
    # Adaptive: sparse where clear, but never a step over MIN_STEP near the piece.
    assert check.samples < 300
    # A motion along it is refused or goes around the piece.
    moved = planner.plan_motion(replace(state, picker=tuple(q0)), Arm.PICKER, Target.joints(q1))
    assert moved.method is not Method.STRAIGHT
    assert_valid(planner, moved, replace(state, picker=tuple(q0)))


def test_the_optimiser_goes_around_the_other_arm(planner: Any) -> None:
    state = MotionState(PICKER_A, BLOCKING_CATCHER)
    model = planner.models[Arm.PICKER]
    model.set_state(state)
    straight = check_path(model, line_function(np.array(PICKER_A), np.array(PICKER_B)))
    assert not straight.ok and straight.min_clearance < -0.02
    motion = planner.plan_motion(state, Arm.PICKER, Target.joints(PICKER_B))
    assert motion.method in (Method.KTO, Method.SAMPLED) and motion.tries >= 1
    assert motion.path_duration is not None
    assert_valid(planner, motion, state)


def test_an_unreachable_piece_fails_within_the_budget(planner: Any) -> None:
    far = TablePiece("far", 1.50, 0.70, 0.0, "cross")  # the table's far corner
    state = MotionState(st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER, (far,))
    start = time.perf_counter()
    with pytest.raises(MotionError) as e:
        planner.plan_motion(state, Arm.PICKER, Target.pre_grasp("far"), budget_s=1.0)
    assert time.perf_counter() - start < 1.0 + 0.5
    assert e.value.failure is MotionFailure.UNREACHABLE
    assert "far" in str(e.value) and "reach" in str(e.value)


def test_a_hard_motion_stops_at_its_budget(planner: Any) -> None:
    state = MotionState(PICKER_A, BLOCKING_CATCHER)
    for budget in (0.05, 0.3):
        start = time.perf_counter()
        try:
            planner.plan_motion(state, Arm.PICKER, Target.joints(PICKER_B), budget_s=budget)
        except MotionError as e:
            assert e.failure in (MotionFailure.TIMEOUT, MotionFailure.OPTIMISATION_FAILED)
            assert f"{budget:.2f} s" in str(e)
        # One solver call may run past the deadline, never the search.
        assert time.perf_counter() - start < budget + 1.0


def test_a_goal_inside_the_other_arm_is_refused(planner: Any) -> None:
    """The catcher presents the cavity; a held piece 3 cm further out along the approach
    axis than the insertion pose expects would be inside the sphere."""
    shape = "pentagon"
    q_c = planner.library.cavity[shape]
    held = HeldPiece("d", shape, 0.0)
    state = MotionState(st.NEUTRAL_PICKER, tuple(q_c), held=held)  # type: ignore[arg-type]
    insert = planner.plan_motion(state, Arm.PICKER, Target.insert(shape)).goal
    deeper = replace(state, held=replace(held, offset=(0.0, 0.0, 0.03)))
    with pytest.raises(MotionError) as e:
        planner.plan_motion(deeper, Arm.PICKER, Target.joints(insert))
    assert e.value.failure is MotionFailure.GOAL_IN_COLLISION
    assert "held_piece" in str(e.value) and "sphere" in str(e.value)


def test_a_start_in_collision_is_refused(planner: Any) -> None:
    # The catcher's sphere sits where the picker's gripper is (both at the insertion point).
    shape = "cross"
    q_c = planner.library.cavity[shape]
    state = MotionState(st.NEUTRAL_PICKER, tuple(q_c))  # type: ignore[arg-type]
    model = planner.models[Arm.PICKER]
    model.set_state(state)
    goal = FrameGoal(model.tcp, np.array(st.INSERTION_POINT_W), z_W=np.array([1.0, 0, 0]))
    q = planner.solvers[Arm.PICKER].solve_once(goal, planner.library.insert[0],
                                               planner.library.insert[0], False)  # fmt: skip
    assert q is not None
    with pytest.raises(MotionError) as e:
        planner.plan_motion(replace(state, picker=tuple(q)), Arm.PICKER, Target.neutral())
    assert e.value.failure is MotionFailure.START_IN_COLLISION
    assert "inside" in str(e.value)


@pytest.mark.parametrize(
    ("arm", "target", "fragment"),
    [
        (Arm.CATCHER, Target.show(), "has no pose 'show'"),
        (Arm.PICKER, Target.present_cavity("cross"), "has no pose 'cavity'"),
        (Arm.PICKER, Target.pre_grasp("nope"), "no piece 'nope'"),
        (Arm.PICKER, Target.insert("cross"), "holds nothing"),
        (Arm.CATCHER, Target.present_cavity("cube"), "unknown cavity 'cube'"),
        (Arm.PICKER, Target.joints((0, 0, 0, 4.0, 0, 0, 0)), "outside the limits"),
    ],
)
def test_malformed_requests_fail_clearly(
    planner: Any, arm: Arm, target: Target, fragment: str
) -> None:
    with pytest.raises(MotionError) as e:
        planner.plan_motion(planner.initial_state(), arm, target)
    assert e.value.failure is MotionFailure.INVALID
    assert fragment in str(e.value)


def test_a_motion_to_where_the_arm_is_is_stationary(planner: Any) -> None:
    state = planner.initial_state()
    motion = planner.plan_motion(state, Arm.CATCHER, Target.neutral())
    assert motion.method is Method.STATIONARY and motion.duration < 0.01
    np.testing.assert_allclose(motion.sample(0.5), st.NEUTRAL_CATCHER)


def test_toppra_on_a_straight_line_is_time_optimal(planner: Any) -> None:
    """On a line q0 + s dq every joint shares s: the optimum is a trapezoid (or triangle)
    in s with sdot <= min v_i/|dq_i| and sddot <= min a_i/|dq_i|."""
    model = planner.models[Arm.PICKER]
    q0, q1 = np.array(st.NEUTRAL_PICKER), np.array(poses.TABLE_POSTURE)
    dq = np.abs(q1 - q0)
    moving = dq > 0
    sd = float(np.min(model.velocity[moving] / dq[moving]))
    sdd = float(np.min(model.acceleration[moving] / dq[moving]))
    exact = 1 / sd + sd / sdd if sd**2 / sdd < 1 else 2 * math.sqrt(1 / sdd)
    timed = retime(model, line(q0, q1))
    assert timed.optimal_duration == pytest.approx(exact, rel=2e-3)
    assert timed.duration == pytest.approx(exact, rel=5e-3)
    assert timed.velocity_ratio <= 1 + 2e-3 and timed.acceleration_ratio <= 1 + 2e-3
