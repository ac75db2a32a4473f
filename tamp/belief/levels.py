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


def position_variance(k: int, params: Params) -> float:
    """Per-axis variance of the fused position after k table observations: the floor's
    variance plus the random part's, sigma_floor^2 + 1/(1/sigma0^2 + k/sigma_obs^2)
    (docs/domain-rules.md; with no floor, 4.4 and 4.6 exactly)."""
    return posterior_variance(k, params.sigma_obs, params.sigma0) + params.sigma_floor**2


def rotation_std(m: int, params: Params) -> float:
    """Std (deg) of the fused rotation after m >= 1 shows: sqrt(nu_floor^2 + nu_obs^2/m),
    the thesis's nu_obs/sqrt(m) when there is no floor."""
    if params.nu_floor_deg == 0.0:
        return params.nu_obs_deg / math.sqrt(m)
    return math.sqrt(params.nu_floor_deg**2 + params.nu_obs_deg**2 / m)


def eps_xyz(k: int, params: Params) -> float:
    """Position eps after k table observations: 1 - g(delta/(sqrt2 sigma_k)), 4.10."""
    return eps_3d(math.sqrt(position_variance(k, params)), params.delta)


def eps_rot(m: int, params: Params) -> float:
    """Rotation eps after m show observations, nu_m = nu_obs/sqrt(m), 4.4 and 4.7 (with a
    floor, nu_m = sqrt(nu_floor^2 + nu_obs^2/m))."""
    if m < 0:
        raise ValueError(f"m must be >= 0, got {m}")
    if m == 0:
        return 1.0
    return eps_1d(rotation_std(m, params), params.alpha_deg)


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


def k_max(params: Params, picks: int = 1) -> int:
    """Highest table level an optimal plan with ``picks`` picks left can need.

    With ``params.extra_levels`` set, the explicit cap k_min + extra_levels instead
    (a cap: the encoding's optimum may then be above the true one).

    Derived: the least k >= k_min with

        1 - ln eps_xyz(k)  >=  picks * rho * -ln(1 - eps_xyz(k)).          (*)

    Claim: some optimal plan of the unbounded determinisation (levels 0, 1, 2, ...)
    never observes the table at a level >= k*, the least k satisfying (*), so levels
    0..k* lose nothing. Proof. Only two things depend on k: observe_table at level j
    costs o(j) = 1 - ln eps_xyz(j), and pick at level j costs c(j) = 1 - rho ln(1 -
    eps_xyz(j)), applicable when eps_xyz(j) <= eps_max. eps_xyz falls strictly with j,
    so o rises and c falls, and c(j) >= 1 for every j. Take any plan that observes at
    some level j >= k* and delete every observation it makes at levels >= k*. Every
    other action stays applicable: only pick reads k, and after the deletion each pick
    that was made at a level j >= k* is made at k* >= k_min instead, where picking is
    allowed. The deleted observations include the one at level k*, so they cost at
    least o(k*). Each of the at most ``picks`` picks (each blob on the table is picked
    once in the determinised domain) now costs c(k*) instead of c(j), at most
    c(k*) - 1 = rho * -ln(1 - eps_xyz(k*)) more. By (*) the plan got no dearer, so an
    optimal plan stays optimal with its levels in 0..k*. (*) holds for some k, since
    its left side grows without bound and its right side falls to 0; and once it holds
    it holds at every higher level, so a plan starting above k* needs no levels beyond
    its start (callers take max(k_max, current level)).
    """
    if params.extra_levels is not None:
        return k_min(params) + params.extra_levels
    k = k_min(params)
    while cost_observe_table(k, params) < picks * params.rho * -math.log1p(-eps_xyz(k, params)):
        k += 1
    return k


def m_max(params: Params) -> int:
    """Highest rotation level an optimal plan can need: m_min.

    With ``params.extra_levels`` set, the explicit cap m_min + extra_levels instead.

    Derived as for k_max, with the cost that further shows can save in place of the
    picks' bound: no cost of the domain depends on m (insert needs only eps_rot(m) <=
    eps_max, and m resets at every pick), so shows at levels >= m_min save nothing.
    Deleting them from a plan keeps every action applicable (insert's precondition
    holds at m_min) and makes the plan cheaper by their cost 1 - ln eps_rot(m) >= 1,
    so every optimal plan stays within 0..m_min.
    """
    if params.extra_levels is not None:
        return m_min(params) + params.extra_levels
    return m_min(params)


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
