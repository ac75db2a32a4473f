"""The fine collision check every returned path passes.

A path q(s), s in [0, 1], is sampled densely and each step gets a bound on how far any point
of the arm (with its end effector and a held piece) can move: sum_j R_j |dq_j|, where R_j
(``ArmModel.reach``) bounds the distance from joint j's axis of anything beyond it. The
checker's signed distances are then evaluated by conservative advancement: from a sample
whose true clearance is d, the next lies where the accumulated bound reaches
max(d, MIN_STEP). A signed distance to a fixed body changes no faster than the arm's points
move; between two parts of the arm only the joints between them move one relative to the
other, by no more than the same bound. So between two clear samples nothing penetrates
deeper than MIN_STEP = 5 mm: a 1 cm penetration cannot slip through. Where the arm is far
from everything the samples are sparse.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tamp.arrays import Array
from tamp.motion.model import ArmModel

Path = Callable[[Array], Array]
"""s values (N,) -> configurations (7, N)."""

MIN_STEP = 0.005
"""Metres: the smallest displacement bound between two samples (see the module docstring)."""
PADDED_TOLERANCE = 0.002
"""A path may come this much closer than a pair's margin between the optimiser's samples."""


@dataclass(frozen=True)
class PathCheck:
    ok: bool
    min_clearance: float
    """Smallest true signed distance at the samples (m)."""
    min_padded: float
    """Smallest signed distance less the pair's margin."""
    samples: int
    max_step: float
    """Largest displacement bound between consecutive samples (m)."""
    position_margin: float
    """Smallest distance of the dense path from a joint limit (rad; negative: outside)."""
    bad_s: tuple[float, ...]
    """Path parameters of the samples that failed (too close, or outside the limits)."""


def dense(path: Path, reach: Array) -> tuple[Array, Array]:
    """Dense s values and configurations for a path: consecutive points at most about
    MIN_STEP / 2 apart in the displacement bound."""
    s = np.linspace(0.0, 1.0, 256)
    q = path(s)
    length = float((np.abs(np.diff(q, axis=1)) * reach[:, None]).sum())
    n = max(256, min(50000, int(np.ceil(length / (0.5 * MIN_STEP))) + 1))
    s = np.linspace(0.0, 1.0, n)
    return s, path(s)


def check_path(
    model: ArmModel,
    path: Path,
    floor: float = 0.0,
    padded_floor: float = 0.0,
    first_failure: bool = False,
) -> PathCheck:
    """Check ``path`` on ``model``'s current state: true clearance >= ``floor`` and padded
    clearance >= ``padded_floor`` - PADDED_TOLERANCE at every sample, joints in limits.
    ``first_failure`` stops at the first sample that fails (when only ok matters)."""
    s, q = dense(path, model.reach)
    step = np.abs(np.diff(q, axis=1)) * model.reach[:, None]
    cumulative = np.concatenate([[0.0], np.cumsum(step.sum(axis=0))])
    lower, upper = model.lower[:, None], model.upper[:, None]
    margins = np.minimum(q - lower, upper - q).min(axis=0)
    bad = [float(s[i]) for i in np.flatnonzero(margins < -1e-9)]
    i, samples, max_step = 0, 0, 0.0
    min_true, min_padded = np.inf, np.inf
    n = len(s)
    while True:
        padded, true = model.clearances(q[:, i])
        samples += 1
        min_true, min_padded = min(min_true, true), min(min_padded, padded)
        if true < floor or padded < padded_floor - PADDED_TOLERANCE:
            bad.append(float(s[i]))
        if i == n - 1 or (first_failure and bad):
            break
        allowed = max(true, MIN_STEP)
        j = int(np.searchsorted(cumulative, cumulative[i] + allowed, side="right")) - 1
        j = min(max(j, i + 1), n - 1)
        max_step = max(max_step, float(cumulative[j] - cumulative[i]))
        i = j
    return PathCheck(
        ok=not bad,
        min_clearance=float(min_true),
        min_padded=float(min_padded),
        samples=samples,
        max_step=max_step,
        position_margin=float(margins.min()),
        bad_s=tuple(sorted(set(bad))),
    )
