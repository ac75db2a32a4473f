"""Belief levels and action costs of the determinised domain (docs/domain.md 3-4).

Position levels k count table observations (4.4, 4.10); rotation levels m count show
observations of the held piece, whose rotation prior is always infinite (4.7).
Natural logarithms throughout.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from tamp.belief.gaussian import eps_1d, eps_3d, posterior_variance
from tamp.domain.params import Params

COST_ASSUME_POSE = 1.0
"""Cost of assume_pose for either arm."""

_LEVEL_CAP = 10**6


def eps_xyz(k: int, params: Params) -> float:
    """Position eps after k table observations: 1 - g(delta/(sqrt2 sigma_k)), 4.10."""
    sigma_k = math.sqrt(posterior_variance(k, params.sigma_obs, params.sigma0))
    return eps_3d(sigma_k, params.delta)


def eps_rot(m: int, params: Params) -> float:
    """Rotation eps after m show observations, nu_m = nu_obs/sqrt(m), 4.4 and 4.7."""
    if m < 0:
        raise ValueError(f"m must be >= 0, got {m}")
    if m == 0:
        return 1.0
    return eps_1d(params.nu_obs_deg / math.sqrt(m), params.alpha_deg)


def _least_level(eps: Callable[[int, Params], float], params: Params, what: str) -> int:
    """Least level whose eps is at most eps_max; ValueError past the cap."""
    for level in range(_LEVEL_CAP + 1):
        if eps(level, params) <= params.eps_max:
            return level
    raise ValueError(f"{what}: eps_max = {params.eps_max} not reached within {_LEVEL_CAP} levels")


def k_min(params: Params) -> int:
    """Least number of table observations with eps_xyz(k) <= eps_max."""
    return _least_level(eps_xyz, params, "k_min")


def m_min(params: Params) -> int:
    """Least number of show observations with eps_rot(m) <= eps_max."""
    return _least_level(eps_rot, params, "m_min")


def k_max(params: Params) -> int:
    """Highest position level the planner may reach: k_min + extra_levels."""
    return k_min(params) + params.extra_levels


def m_max(params: Params) -> int:
    """Highest rotation level the planner may reach: m_min + extra_levels."""
    return m_min(params) + params.extra_levels


def _neg_log(x: float) -> float:
    """-ln x, with -ln 0 = inf."""
    return math.inf if x <= 0.0 else -math.log(x)


def cost_observe_table(k: int, params: Params) -> float:
    """Cost of observe_table at level k: 1 - ln eps_xyz(k)."""
    return 1.0 + _neg_log(eps_xyz(k, params))


def cost_pick(k: int, params: Params) -> float:
    """Cost of pick at level k: 1 - rho ln(1 - eps_xyz(k))."""
    if params.rho == 0.0:
        return 1.0
    eps = eps_xyz(k, params)
    return math.inf if eps >= 1.0 else 1.0 - params.rho * math.log1p(-eps)


def cost_show_blob(m: int, params: Params) -> float:
    """Cost of show_blob at rotation level m: 1 - ln eps_rot(m)."""
    return 1.0 + _neg_log(eps_rot(m, params))


def cost_receive_feedback(eta: float, params: Params) -> float:
    """Cost of receive_feedback for a blob of normalised entropy eta: 1 + zeta - eta."""
    return 1.0 + params.zeta - eta


def cost_insert(eta: float) -> float:
    """Cost of insert for a blob of normalised entropy eta: 1 + eta."""
    return 1.0 + eta


def decision_threshold(params: Params) -> float:
    """Entropy below which direct insertion beats asking for feedback, (1 + zeta)/2, 4.22."""
    return (1.0 + params.zeta) / 2.0
