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
import numpy.typing as npt
from pydrake.multibody.optimization import CalcGridPointsOptions, Toppra
from pydrake.trajectories import PathParameterizedTrajectory, Trajectory

from tamp.motion.model import ArmModel
from tamp.motion.station_geometry import vec

Array = npt.NDArray[np.float64]

CHECK_DT = 0.002
"""Seconds between the samples of the dense limit check."""
GRID_POINTS = 20
"""Toppra's time grows with its grid (1 to 2 ms a point on this machine). With 20 points a
straight move's duration is within 0.1 % of a 400-point grid's and a curved one's within a
few per cent (bench/motion.py measures it on every move)."""
FINE_GRID_POINTS = 400
LIMIT_TOLERANCE = 1e-3
"""Relative excess over a limit the dense check accepts (numerical noise)."""


@dataclass(frozen=True)
class Retimed:
    trajectory: Any
    """q(t), a pydrake Trajectory from 0 to ``duration``."""
    duration: float
    optimal_duration: float
    velocity_ratio: float
    acceleration_ratio: float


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


def toppra_grid(path: Trajectory, fine: bool = False) -> Array:
    """Toppra's grid over the path: GRID_POINTS (or FINE_GRID_POINTS) points at least, more
    where the path bends."""
    options = CalcGridPointsOptions()
    options.max_err = 1e-3
    options.min_points = FINE_GRID_POINTS if fine else GRID_POINTS
    options.max_seg_length = (path.end_time() - path.start_time()) / options.min_points
    return np.asarray(Toppra.CalcGridPoints(path, options), float)


def retime(model: ArmModel, path: Trajectory, fine: bool = False) -> Retimed:
    """The time-optimal q(t) along ``path`` (any parameterisation) within the limits."""
    grid = toppra_grid(path, fine)
    toppra = Toppra(path, model.plant, vec(grid))
    toppra.AddJointVelocityLimit(vec(-model.velocity), vec(model.velocity))
    toppra.AddJointAccelerationLimit(vec(-model.acceleration), vec(model.acceleration))
    s_of_t: Any = toppra.SolvePathParameterization()
    if s_of_t is None:
        raise RetimeError("Toppra found no time parameterisation of the path")
    optimal = float(s_of_t.end_time() - s_of_t.start_time())
    vr, ar = limit_ratios(path, s_of_t, model.velocity, model.acceleration)
    k = max(1.0, vr, math.sqrt(ar))
    if k > 1.0 + LIMIT_TOLERANCE:
        s_of_t = s_of_t.Clone()
        s_of_t.ScaleTime(k * (1.0 + LIMIT_TOLERANCE))
        vr, ar = limit_ratios(path, s_of_t, model.velocity, model.acceleration)
    duration = float(s_of_t.end_time() - s_of_t.start_time())
    return Retimed(PathParameterizedTrajectory(path, s_of_t), duration, optimal, vr, ar)
