"""The ranges the contract accepts, chosen so that every accepted instance is one the
belief maths and the encodings handle in floating point, in bounded time.

Each parameter range keeps its squares and reciprocals far from overflow and underflow
(``sigma_obs ** 2``, ``1 / sigma0 ** 2``, ``S ** p`` with non-zero S at least
``MIN_SIMILARITY``), and the levels an instance needs
are bounded: the encodings hold one fluent per belief level, so an instance whose
tolerances need more than ``MAX_LEVEL`` table or show observations (for instance
``sigma_obs`` a thousand times ``delta``), or that starts beyond it, is refused with
the reason instead of making a planner search a million levels. ``levels_needed``
computes k_min and m_min in closed form with ``math`` alone (the domain imports no
numerics): eps_xyz is the regularised ``Q(3/2, x^2) = erfc(x) + 2 x exp(-x^2) / sqrt(pi)``
and eps_rot is ``erfc(x)``, both falling in x, so a bisection finds the x that reaches
``eps_max`` and the level follows from the posterior variance.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from tamp.domain.params import Params

MAX_LEVEL = 100
"""The most table (or show) observations an instance may need or start from."""
MIN_SIMILARITY = 1e-6
"""The least non-zero similarity: sharpened by p <= 20 it stays far above underflow."""

RANGES: dict[str, tuple[float, float, str]] = {
    # name: (least, greatest, unit); bounds included unless the check says otherwise
    "delta": (1e-6, 1.0, "m"),
    "alpha_deg": (1e-3, 180.0, "deg"),
    "eps_max": (1e-12, 0.5, ""),
    "sigma_obs": (1e-6, 10.0, "m"),
    "nu_obs_deg": (1e-3, 360.0, "deg"),
    "sigma0": (1e-6, 100.0, "m"),
    # Past 1e6 even two pieces leave the integer cost scale no precision (encodings.scale).
    "rho": (0.0, 1e6, ""),
    "p": (1.0, 20.0, ""),
}


def range_error(name: str, value: float) -> str | None:
    """Why ``value`` is outside the range of parameter ``name``; None when inside."""
    lo, hi, unit = RANGES[name]
    if lo <= value <= hi:
        return None
    unit = f" {unit}" if unit else ""
    return f"must lie in [{lo:g}, {hi:g}]{unit}, got {value!r}"


def _q32(x: float) -> float:
    """Q(3/2, x^2): the chance a 3-D Gaussian lies beyond x standard deviations (scaled)."""
    return math.erfc(x) + 2.0 * x * math.exp(-x * x) / math.sqrt(math.pi)


def _reach(eps: Callable[[float], float], target: float) -> float:
    """The least x with eps(x) <= target, eps falling from 1 at x = 0."""
    lo, hi = 0.0, 1.0
    while eps(hi) > target:
        hi *= 2.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if eps(mid) > target else (lo, mid)
    return hi


def levels_needed(p: Params) -> tuple[float, float]:
    """(k_min, m_min) as real numbers (the belief code's integers are their ceilings)."""
    # Positions: x^2 = delta^2 / (2 sigma_k^2), 1/sigma_k^2 = 1/sigma0^2 + k/sigma_obs^2.
    # With a floor f, sigma_k^2 = f^2 + 1/(1/sigma0^2 + k/sigma_obs^2) (docs/domain-rules.md).
    x = _reach(_q32, p.eps_max)
    prior = 0.0 if p.sigma0 is None else 1.0 / p.sigma0**2
    if p.sigma_floor == 0.0:
        k = max(0.0, (2.0 * x * x / p.delta**2 - prior) * p.sigma_obs**2)
    else:
        room = p.delta**2 / (2.0 * x * x) - p.sigma_floor**2
        k = math.inf if room <= 0.0 else max(0.0, (1.0 / room - prior) * p.sigma_obs**2)
    # Rotations: x = alpha / (sqrt2 nu_m), nu_m^2 = nu_floor^2 + nu_obs^2 / m, and m >= 1.
    y = _reach(math.erfc, p.eps_max)
    room_deg = p.alpha_deg**2 / (2.0 * y * y) - p.nu_floor_deg**2
    if p.nu_floor_deg == 0.0:
        m = max(1.0, 2.0 * y * y * p.nu_obs_deg**2 / p.alpha_deg**2)
    else:
        m = math.inf if room_deg <= 0.0 else max(1.0, p.nu_obs_deg**2 / room_deg)
    return k, m


def levels_error(p: Params) -> tuple[str, str] | None:
    """(field, why) when the tolerances need more than ``MAX_LEVEL`` observations."""
    k, m = levels_needed(p)
    if math.isinf(k):
        return "sigma_floor", (
            f"a floor of {p.sigma_floor:g} m alone leaves eps_xyz above eps_max = "
            f"{p.eps_max:g} at delta = {p.delta:g}, however many table observations"
        )
    if math.isinf(m):
        return "nu_floor_deg", (
            f"a floor of {p.nu_floor_deg:g} deg alone leaves eps_rot above eps_max = "
            f"{p.eps_max:g} at alpha_deg = {p.alpha_deg:g}, however many show observations"
        )
    if k > MAX_LEVEL - 1:
        return "sigma_obs", (
            f"with delta = {p.delta:g} and eps_max = {p.eps_max:g}, sigma_obs = "
            f"{p.sigma_obs:g} needs about {k:.3g} table observations, more than {MAX_LEVEL}"
        )
    if m > MAX_LEVEL - 1:
        return "nu_obs_deg", (
            f"with alpha_deg = {p.alpha_deg:g} and eps_max = {p.eps_max:g}, nu_obs_deg = "
            f"{p.nu_obs_deg:g} needs about {m:.3g} show observations, more than {MAX_LEVEL}"
        )
    return None
