"""The motion layer's benchmark: seeded random grasp-and-insert cycles, and detours.

Cycle i places the pieces of ``generate(4, seed=i)`` (the instance generator's table region,
random rotations) and moves the first of them into its cavity: picker PRE_GRASP, GRASP,
(close the fingers) LIFT, SHOW, NEUTRAL; catcher CAVITY; picker PRE_INSERT, INSERT, (open
them) RETREAT, NEUTRAL; catcher NEUTRAL. One MotionPlanner serves all cycles (its poses
cached). Per motion: whether IK and the trajectory succeeded, their times (wall clock,
this machine), the method, the returned duration and Toppra's time-optimal duration of the
same path on a fine grid (FINE_GRID_POINTS), whose ratio is the executed-vs-optimal figure.

The cycles rarely need more than the straight joint-space line, so a second, seeded suite
measures the optimiser: DETOURS cases where the catcher reaches across the table between
two picker postures over it (drawn at random, kept when the straight line between them
collides and both ends are clear), each planned as a JOINTS motion.

``bench/motion.py`` runs it (``run_benchmark``) and writes the report; a test reruns the
first cycle (``run_cycle``) against the committed one.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from tamp.domain.generate import generate
from tamp.motion import poses
from tamp.motion.collision import check_path
from tamp.motion.cycle import after, cycle_steps
from tamp.motion.ik import FrameGoal
from tamp.motion.planner import MotionPlanner
from tamp.motion.retime import RetimeError, retime
from tamp.motion.trajectory import line_function
from tamp.motion.types import Arm, Method, MotionError, MotionState, PoseKind, TablePiece, Target
from tamp.sim import station as st
from tamp.sim.models import offline

PIECES = 4
DETOURS = 30
IK_KINDS = frozenset(PoseKind) - {PoseKind.NEUTRAL, PoseKind.JOINTS}
"""Targets resolved by IK on the current state (the others are fixed configurations)."""
METHOD_CODES = {"straight": "s", "kto": "k", "sampled": "r", "stationary": "0", None: "x"}
"""One letter per motion's method in the per-cycle table (x: not planned)."""


@dataclass(frozen=True)
class Row:
    cycle: int
    step: int
    arm: str
    target: str
    kind: PoseKind
    ok: bool
    failure: str | None
    ik_s: float
    plan_s: float
    method: str | None
    tries: int
    duration: float
    optimal: float
    """Toppra on the fine grid: the time-optimal duration of the returned path."""
    clearance: float


def fine_optimum(model: Any, path: Any) -> float:
    """Toppra's time-optimal duration on the fine grid (NaN if it fails on every grid)."""
    try:
        return retime(model, path, fine=True).optimal_duration
    except RetimeError:
        return float("nan")


def cycle_state(i: int) -> tuple[MotionState, TablePiece]:
    truth = generate(PIECES, seed=i).truth
    assert truth is not None
    pieces = tuple(
        TablePiece(b.blob, b.position[0], b.position[1], b.rotation_deg, b.shape)
        for b in truth.blobs
    )
    state = MotionState(st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER, pieces)
    return state, pieces[0]


def run_cycle(planner: MotionPlanner, i: int) -> list[Row]:
    state, piece = cycle_state(i)
    shape = piece.shape
    assert shape is not None
    rows: list[Row] = []
    steps = cycle_steps(piece.label, shape)
    for k, (arm, target) in enumerate(steps):
        start = time.perf_counter()
        try:
            motion = planner.plan_motion(state, arm, target)
        except MotionError as e:
            elapsed = time.perf_counter() - start
            rows.append(Row(i, k, arm.value, str(target), target.kind, False, e.failure.value,
                            elapsed, 0.0, None, 0, 0.0, 0.0, 0.0))  # fmt: skip
            break  # the rest of the cycle starts from a state that was never reached
        model = planner.models[arm]
        fine = (
            fine_optimum(model, motion.path)
            if motion.method is not Method.STATIONARY
            else motion.duration
        )
        rows.append(
            Row(i, k, arm.value, str(target), target.kind, True, None, motion.ik_time,
                motion.plan_time, motion.method.value, motion.tries, motion.duration, fine,
                motion.checks.min_clearance)
        )  # fmt: skip
        state = after(planner, state, motion)
    return rows


@dataclass(frozen=True)
class Detour:
    case: int
    ok: bool
    failure: str | None
    plan_s: float
    method: str | None
    tries: int
    duration: float
    optimal: float
    straight_clearance: float
    """How deep (m, negative) the straight line goes into the catcher."""


def detour_cases(planner: MotionPlanner, n: int) -> list[tuple[MotionState, tuple[float, ...]]]:
    """n (start state, goal joints) pairs whose straight line collides (seeded search)."""
    model = planner.models[Arm.PICKER]
    solver = planner.solvers[Arm.PICKER]
    rng = np.random.default_rng(12)
    nominal = np.array(poses.TABLE_POSTURE)
    down = np.array([0.0, 0.0, -1.0])
    out: list[tuple[MotionState, tuple[float, ...]]] = []
    while len(out) < n:
        catcher = np.round([rng.uniform(-0.6, 0.6), rng.uniform(0.6, 1.4), rng.uniform(-1, 1),
                            rng.uniform(0.3, 1.8), 0.0, 0.0, 0.0], 3)  # fmt: skip
        state = MotionState(st.NEUTRAL_PICKER, tuple(catcher))  # type: ignore[arg-type]
        model.set_state(state)
        ends = []
        for _ in range(2):
            p = np.array([rng.uniform(0.55, 0.9), rng.uniform(-0.3, 0.55),
                          0.74 + rng.uniform(0.05, 0.3)])  # fmt: skip
            assert model.tcp is not None
            q = solver.solve_once(FrameGoal(model.tcp, p, z_W=down), nominal, nominal, False)
            if q is None or model.clearance(np.round(q, 3)) < 0.005:
                break
            ends.append(np.round(q, 3))
        if len(ends) < 2 or check_path(model, line_function(ends[0], ends[1])).ok:
            continue
        out.append((replace(state, picker=tuple(ends[0])), tuple(ends[1])))  # type: ignore[arg-type]
    return out


def run_detours(planner: MotionPlanner, n: int) -> list[Detour]:
    rows = []
    model = planner.models[Arm.PICKER]
    for k, (state, goal) in enumerate(detour_cases(planner, n)):
        model.set_state(state)
        depth = check_path(
            model, line_function(np.array(state.picker), np.array(goal))
        ).min_clearance
        start = time.perf_counter()
        try:
            motion = planner.plan_motion(state, Arm.PICKER, Target.joints(goal))
        except MotionError as e:
            rows.append(Detour(k, False, e.failure.value, time.perf_counter() - start, None, 0,
                               0.0, 0.0, depth))  # fmt: skip
            continue
        fine = fine_optimum(model, motion.path)
        rows.append(Detour(k, True, None, motion.plan_time, motion.method.value, motion.tries,
                           motion.duration, fine, depth))  # fmt: skip
    return rows


@dataclass(frozen=True)
class MotionBenchmark:
    """One run of the benchmark: its motions, its detours and where the time went."""

    rows: list[Row]
    detours: list[Detour]
    cycles: int
    wall_s: float
    build_s: float
    """Building the cached poses (0 when they came from the cache)."""
    loaded_s: float
    """The planner's start-up, the poses included."""


def run_benchmark(
    cycles: int, detours: int = DETOURS, progress: Callable[[str], None] | None = None
) -> MotionBenchmark:
    """``cycles`` cycles and ``detours`` detours on one fresh planner, offline, with its
    poses built afresh in a temporary cache."""
    say = progress or (lambda line: None)
    with offline():
        start = time.perf_counter()
        planner = MotionPlanner()
        loaded = time.perf_counter() - start
        rows: list[Row] = []
        for i in range(cycles):
            rows += run_cycle(planner, i)
            say(f"cycle {i + 1}/{cycles}: {sum(r.ok for r in rows)} motions planned")
        found = run_detours(planner, detours)
        say(f"detours: {sum(d.ok for d in found)}/{len(found)} planned")
        wall = time.perf_counter() - start
    return MotionBenchmark(rows, found, cycles, wall, planner.library.built_s, loaded)
