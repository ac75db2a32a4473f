"""Collision-free paths between two configurations of one arm.

In order, until one passes the fine check (``tamp.motion.collision``):

1. the straight joint-space line (what KinematicTrajectoryOptimization returns without
   collision constraints: the shortest path);
2. KinematicTrajectoryOptimization (cubic B-splines, SNOPT) under the position, velocity
   and acceleration limits with ``MinimumDistanceLowerBoundConstraint`` at
   COLLISION_SAMPLES points, warm-started from the line, then from the line bent through
   its worst configuration pushed out of collision along the distance gradient; where the
   fine check still finds a sample too close, a constraint is added there and the program
   solved again from its last solution (REFINE_ROUNDS times);
3. an RRT-Connect path over the checker, shortcut and fitted by a B-spline, as the warm
   start (or, when the optimiser fails from it, the fit itself if it passes), repeated
   with fresh trees until the deadline.

Each solve is capped in iterations and the whole search by a deadline, so it never hangs.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydrake.math import BsplineBasis
from pydrake.planning import KinematicTrajectoryOptimization
from pydrake.solvers import SnoptSolver, SolverOptions
from pydrake.trajectories import BsplineTrajectory, PiecewisePolynomial, Trajectory

from tamp.arrays import Array, vec
from tamp.motion.collision import PathCheck, check_path
from tamp.motion.model import ENV_MARGIN, INFLUENCE, ArmModel
from tamp.motion.types import Method

CONTROL_POINTS = 8
SPLINE_ORDER = 4
COLLISION_SAMPLES = 10
REFINE_ROUNDS = 3
MAJOR_ITERATIONS = 40
"""A warm start that has not converged in this many major iterations is unlikely to; the
search moves on to a sampled seed."""
SECONDS_PER_ITERATION = 0.05
"""What one major iteration costs here (about 10 collision constraints): the cap on the
iterations when the deadline is near."""
DURATION_SLACK = 1.2
POSITION_MARGIN = 0.005
"""Radians: the optimised path stays this far inside the position limits."""
PUSH_STEPS = 40
PUSH_STEP = 0.05
"""Radians per step along the distance gradient when pushing a detour's via point out."""
PUSH_CLEARANCE = 0.03
RRT_STEP = 0.25
RRT_GOAL_BIAS = 0.2
SHORTCUTS = 40


@dataclass
class Found:
    """A checked path over s in [0, 1]."""

    path: Trajectory
    method: Method
    check: PathCheck
    tries: int
    path_duration: float | None = None
    notes: list[str] = field(default_factory=list)


@dataclass
class Attempts:
    """What the search tried (for the error message when everything fails)."""

    tries: int = 0
    notes: list[str] = field(default_factory=list)


make_spline: Any = BsplineTrajectory
"""BsplineTrajectory, typed loosely (its stubs want lists where numpy columns work)."""


def as_function(path: Trajectory) -> Callable[[Array], Array]:
    def f(s: Array) -> Array:
        return np.column_stack([np.asarray(path.value(float(v))).ravel() for v in s])

    return f


def line(q0: Array, q1: Array) -> PiecewisePolynomial:
    return PiecewisePolynomial.FirstOrderHold(vec([0.0, 1.0]), np.column_stack([q0, q1]))


def line_function(q0: Array, q1: Array) -> Callable[[Array], Array]:
    return lambda s: q0[:, None] + (q1 - q0)[:, None] * s[None, :]


def greville(basis: BsplineBasis) -> Array:
    knots = np.asarray(basis.knots())
    k = basis.order()
    return np.array(
        [knots[i + 1 : i + k].mean() for i in range(basis.num_basis_functions())], float
    )


def bspline_through(points: Array, n_control: int = CONTROL_POINTS) -> BsplineTrajectory:
    """A cubic B-spline over [0, 1] fitted (least squares at arc-length parameters) to a
    polyline of configurations ``points`` (7, M), its ends exactly at the polyline's ends."""
    basis = BsplineBasis(SPLINE_ORDER, n_control, initial_parameter_value=0.0,
                         final_parameter_value=1.0)  # fmt: skip
    seg = np.linalg.norm(np.diff(points, axis=1), axis=0)
    t = np.concatenate([[0.0], np.cumsum(seg)])
    t = t / t[-1] if t[-1] > 0 else np.linspace(0.0, 1.0, points.shape[1])
    # Sample the polyline densely so the fit follows it.
    u = np.linspace(0.0, 1.0, max(50, 5 * n_control))
    target = np.vstack([np.interp(u, t, row) for row in points])
    A = np.zeros((len(u), n_control))
    for i in range(n_control):
        A[:, i] = [basis.EvaluateBasisFunctionI(i, float(v)) for v in u]
    inner = slice(1, n_control - 1)
    rhs = target.T - np.outer(A[:, 0], points[:, 0]) - np.outer(A[:, -1], points[:, -1])
    sol, *_ = np.linalg.lstsq(A[:, inner], rhs, rcond=None)
    control = np.column_stack([points[:, 0], sol.T, points[:, -1]])
    return make_spline(basis, [control[:, [i]] for i in range(n_control)])


class PathSearch:
    """The search of the module docstring for one planning model (its state already set)."""

    def __init__(
        self, model: ArmModel, rng: np.random.Generator, bound: float = ENV_MARGIN
    ) -> None:
        self.model = model
        self.rng = rng
        self.bound = bound
        """The optimiser's distance bound for every pair (the fine check then applies each
        pair's own margin)."""
        self.solver = SnoptSolver()

    # --- 2. optimisation -------------------------------------------------------------------

    def optimise(
        self,
        q0: Array,
        q1: Array,
        guess: BsplineTrajectory,
        samples: list[float],
        deadline: float,
    ) -> tuple[BsplineTrajectory, float] | None:
        """One KinematicTrajectoryOptimization solve; (path over [0, 1], duration) or None.

        The duration is fixed (DURATION_SLACK times the bang-bang time of the guess's
        control polygon, stopping at each control point: a generous bound), which makes
        every limit a linear constraint on the control points; the cost is the path's
        energy (convex). Only the collision constraints are nonlinear. Toppra then makes the
        path time-optimal, so the fixed duration costs nothing in the end.
        """
        m = self.model
        n = guess.num_control_points()
        polygon = np.column_stack([np.asarray(c).ravel() for c in guess.control_points()])
        duration = DURATION_SLACK * sum(
            bang_bang_time(polygon[:, k + 1] - polygon[:, k], m.velocity, m.acceleration)
            for k in range(n - 1)
        )
        duration = max(duration, 2.0 * bang_bang_time(q1 - q0, m.velocity, m.acceleration))
        kto = KinematicTrajectoryOptimization(7, n, SPLINE_ORDER, duration)
        kto.AddPathEnergyCost(1.0)
        kto.AddPositionBounds(vec(m.lower + POSITION_MARGIN), vec(m.upper - POSITION_MARGIN))
        kto.AddVelocityBounds(vec(-m.velocity), vec(m.velocity))
        kto.AddAccelerationBounds(vec(-m.acceleration), vec(m.acceleration))
        kto.AddDurationConstraint(duration, duration)
        kto.AddPathPositionConstraint(vec(q0), vec(q0), 0.0)
        kto.AddPathPositionConstraint(vec(q1), vec(q1), 1.0)
        zeros = vec(np.zeros(7))
        kto.AddPathVelocityConstraint(zeros, zeros, 0.0)
        kto.AddPathVelocityConstraint(zeros, zeros, 1.0)
        constraint = m.distance_constraint(self.bound)
        for s in samples:
            kto.AddPathPositionConstraint(constraint, s)
        timed = BsplineTrajectory(
            BsplineBasis(guess.basis().order(), [k * duration for k in guess.basis().knots()]),
            guess.control_points(),
        )
        kto.SetInitialGuess(timed)
        options = SolverOptions()
        # This SNOPT ignores a time limit: cap the iterations by the time left instead.
        left = deadline - time.perf_counter()
        iterations = int(np.clip(left / SECONDS_PER_ITERATION, 3, MAJOR_ITERATIONS))
        options.SetOption(SnoptSolver.id(), "Major iterations limit", iterations)
        result = self.solver.Solve(kto.prog(), None, options)
        if not result.is_success():
            return None
        control = result.GetSolution(kto.control_points())
        path = make_spline(kto.basis(), [control[:, [i]] for i in range(n)])
        return path, duration

    def optimise_checked(
        self,
        q0: Array,
        q1: Array,
        guess: BsplineTrajectory,
        attempts: Attempts,
        deadline: float,
        floor: float,
        method: Method,
    ) -> Found | None:
        samples = list(np.linspace(0.0, 1.0, COLLISION_SAMPLES + 2)[1:-1])
        for _ in range(REFINE_ROUNDS + 1):
            if time.perf_counter() > deadline:
                attempts.notes.append("deadline reached during optimisation")
                return None
            attempts.tries += 1
            out = self.optimise(q0, q1, guess, samples, deadline)
            if out is None:
                attempts.notes.append(f"{method.value}: SNOPT found no feasible path")
                return None
            path, duration = out
            check = check_path(self.model, as_function(path), floor)
            if check.ok:
                return Found(path, method, check, attempts.tries, duration)
            new = [
                s for s in check.bad_s if 0.0 < s < 1.0 and min(abs(s - t) for t in samples) > 1e-3
            ]
            if not new:
                attempts.notes.append(f"{method.value}: fine check failed at the ends")
                return None
            samples = sorted(samples + new[:8])
            guess = path
        attempts.notes.append(f"{method.value}: still too close after {REFINE_ROUNDS} refinements")
        return None

    # --- the search -----------------------------------------------------------------------

    def search(
        self, q0: Array, q1: Array, deadline: float, floor: float = 0.0
    ) -> tuple[Found | None, Attempts]:
        attempts = Attempts()
        check = check_path(self.model, line_function(q0, q1), floor, first_failure=True)
        if check.ok:
            return Found(line(q0, q1), Method.STRAIGHT, check, 0), attempts
        attempts.notes.append(f"straight line too close at s = {check.bad_s[0]:.3f}")
        straight = bspline_through(np.column_stack([q0, q1]))
        found = self.optimise_checked(q0, q1, straight, attempts, deadline, floor, Method.KTO)
        if found is not None:
            return found, attempts
        # A detour seed: the line bent through its most colliding configuration pushed out
        # of collision along the signed distance's gradient.
        via = self.push_out(self._worst_on_line(q0, q1), deadline)
        if via is not None:
            guess = bspline_through(np.column_stack([q0, via, q1]))
            found = self.optimise_checked(q0, q1, guess, attempts, deadline, floor, Method.KTO)
            if found is not None:
                return found, attempts
        # Sampling-based seeds: RRT-Connect (a fresh tree each round) until the deadline.
        while time.perf_counter() < deadline:
            waypoints = self.rrt_connect(q0, q1, deadline)
            if waypoints is None:
                attempts.notes.append("RRT-Connect found no path before the deadline")
                break
            found = self._smooth(q0, q1, waypoints, attempts, deadline, floor)
            if found is not None:
                return found, attempts
        return None, attempts

    def _smooth(
        self,
        q0: Array,
        q1: Array,
        waypoints: Array,
        attempts: Attempts,
        deadline: float,
        floor: float,
    ) -> Found | None:
        """The best checked path from an RRT polyline: KinematicTrajectoryOptimization warm
        started from a B-spline fit of it, else the fit itself."""
        for n in (CONTROL_POINTS, 2 * CONTROL_POINTS):
            fit = bspline_through(waypoints, n)
            fitted = check_path(self.model, as_function(fit), floor, first_failure=True)
            found = self.optimise_checked(q0, q1, fit, attempts, deadline, floor, Method.SAMPLED)
            if found is not None:
                return found
            if fitted.ok:
                return Found(fit, Method.SAMPLED, fitted, attempts.tries)
        attempts.notes.append("the smoothed RRT path was too close")
        return None

    def _worst_on_line(self, q0: Array, q1: Array) -> Array:
        """The configuration of the straight line with the smallest padded clearance."""
        qs = line_function(q0, q1)(np.linspace(0.0, 1.0, 41)[1:-1])
        return np.asarray(qs[:, int(np.argmin([self.model.clearance(q) for q in qs.T]))])

    def push_out(self, q: Array, deadline: float) -> Array | None:
        """Follow the gradient of the smallest padded distance until every pair clears its
        margin by PUSH_CLEARANCE (None if that takes more than PUSH_STEPS steps)."""
        m = self.model
        q = q.copy()
        for _ in range(PUSH_STEPS):
            if time.perf_counter() > deadline:
                return None
            rc = m.checker.CalcRobotClearance(vec(q), INFLUENCE)
            d = np.asarray(rc.distances(), float)
            if d.size == 0 or d.min() >= PUSH_CLEARANCE:
                return q
            grad = np.asarray(rc.jacobians(), float)[int(np.argmin(d))]
            norm = float(np.linalg.norm(grad))
            if norm < 1e-9:
                return None
            q = np.clip(q + PUSH_STEP * grad / norm, m.lower + 0.05, m.upper - 0.05)
        return None

    # --- 4. sampling ------------------------------------------------------------------------

    def _edge_free(self, a: Array, b: Array) -> bool:
        return bool(self.model.checker.CheckEdgeCollisionFree(vec(a), vec(b)))

    def rrt_connect(self, q0: Array, q1: Array, deadline: float) -> Array | None:
        """Waypoints (7, M) of a collision-free polyline, shortcut; None at the deadline."""
        lo, hi = self.model.lower + 0.02, self.model.upper - 0.02
        trees: list[list[tuple[Array, int]]] = [[(q0, -1)], [(q1, -1)]]

        def nearest(tree: list[tuple[Array, int]], q: Array) -> int:
            d = [float(np.linalg.norm(n[0] - q)) for n in tree]
            return int(np.argmin(d))

        def extend(tree: list[tuple[Array, int]], q: Array) -> tuple[int, bool]:
            """Grow ``tree`` towards q by steps; (index of the last node, reached q)."""
            i = nearest(tree, q)
            while True:
                a = tree[i][0]
                gap = q - a
                dist = float(np.linalg.norm(gap))
                b = q if dist <= RRT_STEP else a + gap * (RRT_STEP / dist)
                if not self._edge_free(a, b):
                    return i, False
                tree.append((b, i))
                i = len(tree) - 1
                if dist <= RRT_STEP:
                    return i, True

        def branch(tree: list[tuple[Array, int]], i: int) -> list[Array]:
            out = []
            while i >= 0:
                out.append(tree[i][0])
                i = tree[i][1]
            return out

        side = 0
        while time.perf_counter() < deadline:
            target = (
                trees[1 - side][0][0]
                if self.rng.random() < RRT_GOAL_BIAS
                else (self.rng.uniform(lo, hi))
            )
            i, _ = extend(trees[side], target)
            j, met = extend(trees[1 - side], trees[side][i][0])
            if met:
                a = branch(trees[side], i)[::-1]
                b = branch(trees[1 - side], j)
                points = a + b[1:]
                if side == 1:
                    points = points[::-1]
                return self.shortcut(np.column_stack(points), deadline)
            side = 1 - side
        return None

    def shortcut(self, points: Array, deadline: float) -> Array:
        pts = [points[:, k] for k in range(points.shape[1])]
        for _ in range(SHORTCUTS):
            if len(pts) < 3 or time.perf_counter() > deadline:
                break
            i, j = sorted(self.rng.choice(len(pts), 2, replace=False))
            if j - i < 2:
                continue
            if self._edge_free(pts[i], pts[j]):
                pts = pts[: i + 1] + pts[j:]
        return np.column_stack(pts)


def bang_bang_time(dq: Array, velocity: Array, acceleration: Array) -> float:
    """Time-optimal duration of a straight move dq under per-joint velocity and acceleration
    limits (each joint's trapezoid or triangle; the slowest joint sets the pace)."""
    d = np.abs(dq)
    triangle = 2.0 * np.sqrt(d / acceleration)
    trapezoid = d / velocity + velocity / acceleration
    reach_top = d >= velocity**2 / acceleration
    return float(np.max(np.where(reach_top, trapezoid, triangle)))


def stationary(q: Array) -> PiecewisePolynomial:
    return PiecewisePolynomial.ZeroOrderHold(vec([0.0, 1.0]), np.column_stack([q, q]))
