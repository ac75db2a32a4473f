"""The motion layer's API: ``MotionPlanner(...).plan_motion(state, arm, target) -> Motion``.

One planner per episode: it builds the two planning models (about half a second), loads
or builds the cached poses, and then answers each request within its time budget:

1. the start is checked (inside the limits; not in collision);
2. the target is resolved to a goal configuration by IK (``tamp.motion.goals``);
3. a path is searched (``tamp.motion.trajectory``) with the margins of every pair the
   endpoints do not already bring closer (a grasp touches the table's margin on purpose);
4. the path, fine-checked, is retimed by Toppra (``tamp.motion.retime``).

Failures raise ``MotionError`` with a ``MotionFailure`` and a message saying what blocked
what; nothing runs past the deadline by more than one solver call.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path
from types import TracebackType

import numpy as np
from pydrake.multibody.tree import BodyIndex
from pydrake.trajectories import Trajectory

from tamp.arrays import Array, vec
from tamp.motion.cache import DEFAULT_CACHE_DIR
from tamp.motion.collision import PathCheck
from tamp.motion.goals import GoalResolver, Relax, bound_for
from tamp.motion.ik import IkSolver
from tamp.motion.library import PoseLibrary
from tamp.motion.model import INFLUENCE, PIECE_SLOTS, ArmModel
from tamp.motion.retime import Retimed, RetimeError, retime
from tamp.motion.station_geometry import StationGeometry
from tamp.motion.trajectory import PathSearch, stationary
from tamp.motion.types import (
    Arm,
    HeldPiece,
    Method,
    Motion,
    MotionChecks,
    MotionError,
    MotionFailure,
    MotionState,
    TablePiece,
    Target,
    joints,
)
from tamp.sim import station as st
from tamp.sim.scenario import Scenario

DEFAULT_BUDGET_S = 5.0
START_TOLERANCE = 0.002
"""A start may penetrate by up to this much (a simulated piece settles into the table a
little); the path then may not go deeper than the start is."""
STATIONARY_TOL = 1e-6
STATIONARY_DURATION = 1e-3


@dataclass(frozen=True)
class MotionConfig:
    budget_s: float = DEFAULT_BUDGET_S
    """Default time budget of one ``plan_motion`` call, seconds."""
    cache_dir: Path | None = DEFAULT_CACHE_DIR
    """Where the cached poses live (None: compute them, keep them in memory only)."""
    seed: int = 0
    """Seeds the random restarts and sampling, so a planner answers reproducibly."""


class MotionPlanner:
    """Plans one arm's motions on a station state (see the module docstring).

    ``scenario`` only provides ``initial_state()`` (its pieces, both arms neutral).
    """

    def __init__(self, scenario: Scenario | None = None, config: MotionConfig | None = None):
        self.config = config or MotionConfig()
        self.scenario = scenario
        self.geometry = StationGeometry()
        self.models = {arm: ArmModel(arm, self.geometry) for arm in Arm}
        self.solvers = {arm: IkSolver(model) for arm, model in self.models.items()}
        self.rng = np.random.default_rng(self.config.seed)
        self.library = PoseLibrary.load_or_build(
            self.models, self.solvers, self.geometry, self.config.cache_dir
        )
        self.goals = GoalResolver(self.models, self.solvers, self.geometry, self.library, self.rng)

    def __enter__(self) -> MotionPlanner:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        return None

    def initial_state(self) -> MotionState:
        """Both arms neutral, the fingers open, the scenario's pieces on the table."""
        pieces = () if self.scenario is None else tuple(
            TablePiece(p.label, p.x, p.y, p.yaw_deg, p.shape) for p in self.scenario.pieces
        )  # fmt: skip
        return MotionState(
            picker=st.NEUTRAL_PICKER,
            catcher=st.NEUTRAL_CATCHER,
            pieces=pieces,
            gripper_opening=st.GRIPPER_OPEN[0],
        )

    # --- planning ---------------------------------------------------------------------------

    def plan_motion(
        self, state: MotionState, arm: Arm, target: Target, budget_s: float | None = None
    ) -> Motion:
        """A checked, retimed motion of ``arm`` from where ``state`` has it to ``target``."""
        begin = time.perf_counter()
        budget = self.config.budget_s if budget_s is None else budget_s
        deadline = begin + budget
        model = self.models[arm]
        q0, start_true = self._checked_start(state, arm, model)
        t_ik = time.perf_counter()
        resolved = self.goals.resolve(state, arm, target, deadline)
        ik_time = time.perf_counter() - t_ik
        q1 = resolved.q
        if time.perf_counter() > deadline:
            raise MotionError(
                MotionFailure.TIMEOUT, f"IK for {target} used up the {budget:.2f} s budget"
            )
        t_plan = time.perf_counter()
        floor = min(0.0, start_true) - 1e-6 if start_true < 0 else 0.0
        with model.relaxed(resolved.relax):
            relax = self._endpoint_relax(model, [q0, q1])
            with model.relaxed(relax):
                if float(np.max(np.abs(q1 - q0))) < STATIONARY_TOL:
                    return self._stationary(arm, target, q0, ik_time, resolved.grasp, model)
                search = PathSearch(model, self.rng, bound_for([*resolved.relax, *relax]))
                found, attempts = search.search(q0, q1, deadline, floor)
        if found is None:
            failure = (
                MotionFailure.TIMEOUT
                if time.perf_counter() > deadline
                else MotionFailure.OPTIMISATION_FAILED
            )
            raise MotionError(
                failure,
                f"no collision-free path of the {arm.value} to {target} after "
                f"{attempts.tries} optimisations ({'; '.join(attempts.notes)}; budget "
                f"{budget:.2f} s)",
            )
        timed = self._retimed(model, found.path, attempts.notes)
        return Motion(
            arm=arm,
            target=target,
            start=joints(q0),
            goal=joints(q1),
            trajectory=timed.trajectory,
            path=found.path,
            duration=timed.duration,
            optimal_duration=timed.optimal_duration,
            method=found.method,
            tries=found.tries,
            ik_time=ik_time,
            plan_time=time.perf_counter() - t_plan,
            checks=_checks(found.check, timed),
            path_duration=found.path_duration,
            grasp=resolved.grasp,
            notes=tuple(attempts.notes),
        )

    def _checked_start(self, state: MotionState, arm: Arm, model: ArmModel) -> tuple[Array, float]:
        """The arm's start, set on its model and clipped to its limits, with its true
        clearance; a start outside the limits or in collision is refused."""
        if len(state.pieces) > PIECE_SLOTS:
            raise MotionError(
                MotionFailure.INVALID,
                f"{len(state.pieces)} pieces on the table; the planner models {PIECE_SLOTS}",
            )
        model.set_state(state)
        q0 = np.array(state.arm(arm), float)
        if not model.within_limits(q0, -1e-6):
            raise MotionError(
                MotionFailure.INVALID, f"the {arm.value}'s start {joints(q0)} is outside its limits"
            )
        q0 = np.clip(q0, model.lower, model.upper)
        _, start_true = model.clearances(q0)
        if start_true < -START_TOLERANCE:
            raise MotionError(
                MotionFailure.START_IN_COLLISION,
                f"the {arm.value} starts in collision: "
                f"{model.describe_closest(q0, true_distance=True)}",
            )
        return q0, start_true

    @staticmethod
    def _retimed(model: ArmModel, path: Trajectory, notes: list[str]) -> Retimed:
        """The path timed by Toppra (a note when only the conservative timing worked)."""
        try:
            timed = retime(model, path)
        except RetimeError as e:
            raise MotionError(MotionFailure.OPTIMISATION_FAILED, str(e)) from None
        if not timed.toppra:
            notes.append("Toppra failed on every grid: conservative timing")
        return timed

    def _stationary(
        self,
        arm: Arm,
        target: Target,
        q: Array,
        ik_time: float,
        grasp: HeldPiece | None,
        model: ArmModel,
    ) -> Motion:
        from pydrake.trajectories import PiecewisePolynomial

        padded, true = model.clearances(q)
        del padded
        traj = PiecewisePolynomial.ZeroOrderHold(
            vec([0.0, STATIONARY_DURATION]), np.column_stack([q, q])
        )
        margin = float(np.min(np.minimum(q - model.lower, model.upper - q)))
        checks = MotionChecks(true, 1, 0.0, 0.0, 0.0, margin)
        return Motion(arm, target, joints(q), joints(q), traj, stationary(q),
                      STATIONARY_DURATION, STATIONARY_DURATION, Method.STATIONARY, 0, ik_time,
                      0.0, checks, grasp=grasp)  # fmt: skip

    @staticmethod
    def _endpoint_relax(model: ArmModel, configs: list[Array]) -> Relax:
        """Pairs an endpoint already brings inside their margin keep what it leaves them
        (less a millimetre), so the path does not have to be clearer than its own ends."""
        lowest: dict[tuple[int, int], float] = {}
        for q in configs:
            rc = model.checker.CalcRobotClearance(vec(q), INFLUENCE)
            for r, o, d in zip(rc.robot_indices(), rc.other_indices(), rc.distances(),
                               strict=True):  # fmt: skip
                if d < 0.0:
                    key = (int(r), int(o))
                    true = d + float(model.padding[key])
                    lowest[key] = min(lowest.get(key, np.inf), true)
        return [
            (model.plant.get_body(BodyIndex(r)), model.plant.get_body(BodyIndex(o)),
             max(0.0, true - 1e-3))
            for (r, o), true in lowest.items()
        ]  # fmt: skip

    # --- after a grasp ----------------------------------------------------------------------

    def state_after_grasp(self, state: MotionState, motion: Motion) -> MotionState:
        """The state once the fingers hold the piece a GRASP motion reached: it leaves the
        table and rides at the TCP with the planned yaw."""
        if motion.grasp is None:
            raise MotionError(MotionFailure.INVALID, f"{motion.target} is not a grasp")
        label = motion.grasp.label
        pieces = tuple(p for p in state.pieces if p.label != label)
        return replace(state.with_arm(motion.arm, motion.goal), pieces=pieces, held=motion.grasp)


def _checks(check: PathCheck, timed: Retimed) -> MotionChecks:
    """What the fine check and the retiming found, as the motion reports it."""
    return MotionChecks(
        min_clearance=check.min_clearance,
        samples=check.samples,
        max_step=check.max_step,
        max_velocity_ratio=timed.velocity_ratio,
        max_acceleration_ratio=timed.acceleration_ratio,
        position_margin=check.position_margin,
    )
