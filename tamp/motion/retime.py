"""Time-optimal retiming of a path with Drake's Toppra under the joint velocity and
acceleration limits, then a dense check of the retimed trajectory.

Toppra enforces the limits at its grid points only; between them the trajectory can exceed
a limit by a little. ``retime`` samples the result every CHECK_DT and, when a limit is
exceeded, slows the whole trajectory down uniformly by just enough (velocity scales with
1/k, acceleration with 1/k^2), so what is returned always respects the limits; the ratio of
its duration to Toppra's is reported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydrake.multibody.optimization import CalcGridPointsOptions, Toppra
from pydrake.trajectories import PathParameterizedTrajectory, PiecewisePolynomial, Trajectory

from tamp.arrays import Array, vec
from tamp.motion.model import ArmModel

CHECK_DT = 0.002
"""Seconds between the samples of the dense limit check."""
GRID_POINTS = 20
"""Toppra's time grows with its grid (1 to 2 ms a point on this machine). With 20 points a
straight move's duration is within 0.1 % of a 200-point grid's and a curved one's within a
few per cent (bench/motion.py measures it on every move)."""
FINE_GRID_POINTS = 200
RETRY_GRIDS = ((1, 0), (2, 3), (1, 7), (3, 1))
"""(factor, extra): the grids tried, factor * points + extra points each."""
REGRID_ABOVE = 1.02
REGRID_FACTOR = 4
"""When the dense check asks for a slow-down over REGRID_ABOVE, Toppra runs again on a grid
REGRID_FACTOR times finer."""
LIMIT_TOLERANCE = 1e-3
SCALE_ROUNDS = 4
"""Relative excess over a limit the dense check accepts (numerical noise)."""


@dataclass(frozen=True)
class Retimed:
    trajectory: Any
    """q(t), a pydrake Trajectory from 0 to ``duration``."""
    duration: float
    optimal_duration: float
    velocity_ratio: float
    acceleration_ratio: float
    toppra: bool = True
    """False when Toppra failed on every grid and the conservative timing was used."""


class RetimeError(Exception):
    """Toppra found no parameterisation (internal; the planner turns it into MotionError)."""


def limit_ratios(
    path: Any, s_of_t: Any, velocity: Array, acceleration: Array
) -> tuple[float, float]:
    """max |qdot_i| / v_i and max |qddot_i| / a_i of q(s(t)) over samples every CHECK_DT
    (chain rule: qdot = q'(s) sdot, qddot = q''(s) sdot^2 + q'(s) sddot)."""
    t0, t1 = s_of_t.start_time(), s_of_t.end_time()
    n = max(2, math.ceil((t1 - t0) / CHECK_DT) + 1)
    t = np.linspace(t0, t1, n)
    s = np.clip(np.asarray(s_of_t.vector_values(t)).ravel(), path.start_time(), path.end_time())
    sd = np.asarray(s_of_t.derivative(1).vector_values(t)).ravel()
    sdd = np.asarray(s_of_t.derivative(2).vector_values(t)).ravel()
    dq = np.asarray(path.MakeDerivative(1).vector_values(s))
    ddq = np.asarray(path.MakeDerivative(2).vector_values(s))
    qd = dq * sd
    qdd = ddq * sd**2 + dq * sdd
    vr = float(np.max(np.abs(qd) / velocity[:, None]))
    ar = float(np.max(np.abs(qdd) / acceleration[:, None]))
    return vr, ar


def toppra_grid(path: Trajectory, points: int) -> Array:
    """Toppra's grid over the path: ``points`` points at least, more where it bends."""
    options = CalcGridPointsOptions()
    options.max_err = 1e-3
    options.min_points = points
    options.max_seg_length = (path.end_time() - path.start_time()) / points
    return np.asarray(Toppra.CalcGridPoints(path, options), float)


def solve_toppra(model: ArmModel, path: Trajectory, points: int) -> Any:
    """Toppra's s(t) on a grid of at least ``points`` points; None when it fails."""
    toppra = Toppra(path, model.plant, vec(toppra_grid(path, points)))
    toppra.AddJointVelocityLimit(vec(-model.velocity), vec(model.velocity))
    toppra.AddJointAccelerationLimit(vec(-model.acceleration), vec(model.acceleration))
    return toppra.SolvePathParameterization()


def retime(model: ArmModel, path: Trajectory, fine: bool = False) -> Retimed:
    """The time-optimal q(t) along ``path`` (any parameterisation) within the limits.

    Toppra's backward pass can fail numerically at one grid point of an optimised path
    ("failed to find the maximum path acceleration at knot k"); another grid moves the
    points, so it is retried on RETRY_GRIDS, and when every grid fails the path gets the
    conservative timing below (``Retimed.toppra`` False; its ``optimal_duration`` is then
    that timing's)."""
    base = FINE_GRID_POINTS if fine else GRID_POINTS
    s_of_t: Any = None
    for factor, extra in RETRY_GRIDS:
        points = factor * base + extra
        s_of_t = solve_toppra(model, path, points)
        if s_of_t is not None:
            break
    toppra = s_of_t is not None
    if s_of_t is None:
        s_of_t = conservative_timing(path, model.velocity, model.acceleration)
    vr, ar = limit_ratios(path, s_of_t, model.velocity, model.acceleration)
    k = max(1.0, vr, math.sqrt(ar))
    if toppra and k > REGRID_ABOVE and not fine:
        # A bendy path outruns the coarse grid between its points: a finer one.
        finer = solve_toppra(model, path, REGRID_FACTOR * points)
        if finer is not None:
            s_of_t = finer
            vr, ar = limit_ratios(path, s_of_t, model.velocity, model.acceleration)
            k = max(1.0, vr, math.sqrt(ar))
    optimal = float(s_of_t.end_time() - s_of_t.start_time())
    for _ in range(SCALE_ROUNDS):
        # (Samples fall elsewhere once scaled, so a peak missed before can show: repeat.)
        if vr <= 1.0 + LIMIT_TOLERANCE and ar <= 1.0 + LIMIT_TOLERANCE:
            break
        s_of_t = s_of_t.Clone()
        s_of_t.ScaleTime(max(k, 1.0 + LIMIT_TOLERANCE) * (1.0 + LIMIT_TOLERANCE))
        vr, ar = limit_ratios(path, s_of_t, model.velocity, model.acceleration)
        k = max(1.0, vr, math.sqrt(ar))
    duration = float(s_of_t.end_time() - s_of_t.start_time())
    if vr > 1 + LIMIT_TOLERANCE or ar > 1 + LIMIT_TOLERANCE:
        raise RetimeError(f"the retimed path exceeds a limit ({vr:.3f}, {ar:.3f})")
    return Retimed(PathParameterizedTrajectory(path, s_of_t), duration, optimal, vr, ar, toppra)


def conservative_timing(path: Any, velocity: Array, acceleration: Array) -> Any:
    """A feasible, not optimal, s(t) for when Toppra fails: a trapezoid in s whose speed V
    and acceleration A satisfy, at every s, |q_i'| V <= v_i and |q_i''| V^2 + |q_i'| A <= a_i
    (the bounds of qdot = q' sdot and qddot = q'' sdot^2 + q' sddot)."""
    s = np.linspace(path.start_time(), path.end_time(), 2001)
    d1 = np.abs(np.asarray(path.MakeDerivative(1).vector_values(s))).max(axis=1) + 1e-12
    d2 = np.abs(np.asarray(path.MakeDerivative(2).vector_values(s))).max(axis=1)
    V = float(min(np.min(velocity / d1), np.min(np.sqrt(acceleration / (2 * d2 + 1e-12)))))
    A = float(np.min((acceleration - d2 * V**2) / d1))
    length = path.end_time() - path.start_time()
    if length < V**2 / A:  # no cruise: a triangle
        V = math.sqrt(A * length)
    ta = V / A
    tc = (length - V**2 / A) / V
    breaks = [0.0, ta, ta + tc, 2 * ta + tc]
    s0 = path.start_time()
    values = [s0, s0 + V**2 / (2 * A), s0 + length - V**2 / (2 * A), s0 + length]
    rates = [0.0, V, V, 0.0]
    if tc <= 1e-9:
        breaks, values, rates = [0.0, ta, 2 * ta], [s0, s0 + length / 2, s0 + length], [0, V, 0]
    # Cubic Hermite pieces through quadratic pieces' ends and slopes reproduce them exactly.
    return PiecewisePolynomial.CubicHermite(
        breaks, np.array([values]), np.array([rates], dtype=float)
    )
