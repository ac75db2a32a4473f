"""Inverse kinematics on a planning model: one frame to a pose (or to a position with its z
axis along a direction), inside the joint limits, collision-free.

The cheap program comes first: position and orientation only, from the given seeds (SNOPT,
about a millisecond from a good seed). A solution is kept when the checker finds it clear
(every padded distance >= 0). Otherwise the program is solved again with Drake's
``MinimumDistanceLowerBoundConstraint`` over the checker, then from random restarts, until
``max_tries`` solves or the deadline.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from pydrake.math import RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.tree import Frame
from pydrake.solvers import SnoptSolver, SolverOptions

from tamp.arrays import Array, vec
from tamp.motion.model import ENV_MARGIN, JOINT_MARGIN, ArmModel

POSITION_TOL = 1e-4
"""Metres: the frame's origin within this box of the goal point."""
ANGLE_TOL = 1e-3
"""Radians: the frame's orientation (or z axis) within this of the goal."""
POSTURE_WEIGHT = 0.01
"""Weight of the squared distance from the nominal posture (per rad^2)."""
SNOPT_OPTIONS = {
    "Major iterations limit": 300,
    "Major feasibility tolerance": 1e-5,
    "Major optimality tolerance": 1e-3,
}
"""The posture cost only picks among solutions, so it need not be optimal to 1e-6; this
halves the solve time (about 1 ms from a near seed). The feasibility tolerance applies to
the cosine of an angle: axes come out within about 5e-3 rad."""


@dataclass(frozen=True)
class FrameGoal:
    """Put ``frame``'s origin at ``p_W``; rotate it to ``R_W``, or only its z axis to ``z_W``."""

    frame: Frame
    p_W: Array  # noqa: N815 (Drake monogram notation, as in the project's N802/N806 rule)
    R_W: RotationMatrix | None = None
    z_W: Array | None = None  # noqa: N815


@dataclass(frozen=True)
class IkOutcome:
    q: Array | None
    solves: int
    seconds: float


class IkSolver:
    """IK programs for one planning model (it keeps one plant context and one solver)."""

    def __init__(self, model: ArmModel) -> None:
        self.model = model
        self.context = model.plant.CreateDefaultContext()
        self.solver = SnoptSolver()
        self.options = SolverOptions()
        for name, value in SNOPT_OPTIONS.items():
            self.options.SetOption(SnoptSolver.id(), name, value)
        self.precise_options = SolverOptions()
        self.precise_options.SetOption(
            SnoptSolver.id(), "Major iterations limit", SNOPT_OPTIONS["Major iterations limit"]
        )
        self.lower = model.lower + JOINT_MARGIN
        self.upper = model.upper - JOINT_MARGIN
        self.bound = ENV_MARGIN
        """The distance bound of the collision-constrained programs (the checker's margins
        decide afterwards); lowered while a pose brings pairs closer on purpose."""

    def _program(
        self,
        goal: FrameGoal,
        nominal: Array,
        collision: bool,
        box: Array | None = None,
        bound: float | None = None,
    ) -> InverseKinematics:
        plant = self.model.plant
        ik = InverseKinematics(plant, self.context, with_joint_limits=False)
        world = plant.world_frame()
        origin = vec([0.0, 0.0, 0.0])
        ik.AddPositionConstraint(
            goal.frame, origin, world, vec(goal.p_W - POSITION_TOL), vec(goal.p_W + POSITION_TOL)
        )
        if goal.R_W is not None:
            ik.AddOrientationConstraint(goal.frame, RotationMatrix(), world, goal.R_W, ANGLE_TOL)
        elif goal.z_W is not None:
            ik.AddAngleBetweenVectorsConstraint(
                goal.frame, vec([0.0, 0.0, 1.0]), world, vec(goal.z_W), 0.0, ANGLE_TOL
            )
        prog = ik.get_mutable_prog()
        lower, upper = self.lower, self.upper
        if box is not None:
            lower = np.maximum(lower, nominal - box)
            upper = np.minimum(upper, nominal + box)
        prog.AddBoundingBoxConstraint(vec(lower), vec(upper), ik.q())
        prog.AddQuadraticErrorCost(vec(POSTURE_WEIGHT * np.eye(7)), vec(nominal), ik.q())
        if collision:
            b = self.bound if bound is None else bound
            prog.AddConstraint(self.model.distance_constraint(b), ik.q())
        return ik

    def solve_once(
        self,
        goal: FrameGoal,
        seed: Array,
        nominal: Array,
        collision: bool,
        precise: bool = False,
        box: Array | None = None,
        bound: float | None = None,
    ) -> Array | None:
        """One SNOPT solve; the solution, or None when it failed. ``precise`` solves the
        posture cost to SNOPT's default tolerance (for cached poses: the nearest solution
        to the nominal, not just one near the seed); ``box`` (per joint, rad) keeps the
        solution that close to ``nominal`` (to stay on its branch)."""
        ik = self._program(goal, nominal, collision, box, bound)
        prog = ik.prog()
        guess = np.clip(seed, self.lower, self.upper)
        options = self.precise_options if precise else self.options
        result = self.solver.Solve(prog, vec(guess), options)
        if not result.is_success():
            return None
        return np.asarray(result.GetSolution(ik.q()), float)

    def solve(
        self,
        goal: FrameGoal,
        seeds: Sequence[Array],
        nominal: Array,
        rng: np.random.Generator,
        max_tries: int = 20,
        deadline: float | None = None,
        check_collision: bool = True,
        bound: float | None = None,
    ) -> IkOutcome:
        """A collision-free solution near ``nominal`` (see the module docstring)."""
        start = time.perf_counter()
        solves = 0
        candidates = [np.asarray(s, float) for s in seeds]
        # Cheap pass: no collision constraint, each seed once.
        for seed in candidates:
            q = self.solve_once(goal, seed, nominal, collision=False)
            solves += 1
            if q is not None and (not check_collision or self.model.clearance(q) >= 0.0):
                return IkOutcome(q, solves, time.perf_counter() - start)
        if not check_collision:
            return IkOutcome(None, solves, time.perf_counter() - start)
        # Collision-constrained pass: the seeds again, then random restarts.
        k = 0
        while solves < max_tries + len(candidates):
            if deadline is not None and time.perf_counter() > deadline:
                break
            seed = candidates[k] if k < len(candidates) else rng.uniform(self.lower, self.upper)
            k += 1
            q = self.solve_once(goal, seed, nominal, collision=True, bound=bound)
            solves += 1
            if q is not None and self.model.clearance(q) >= 0.0:
                return IkOutcome(q, solves, time.perf_counter() - start)
        return IkOutcome(None, solves, time.perf_counter() - start)
