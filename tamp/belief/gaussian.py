"""Gaussian position and rotation beliefs (thesis section 4.2.1, equations 4.4-4.12).

The 3-D tolerance function ``g`` of 4.10 is the regularised lower incomplete gamma
function ``P(3/2, x^2)`` (the chi distribution with three degrees of freedom); it is
evaluated through that identity, which has no cancellation for small ``x``, and its
inverse through ``gammaincinv``. The complements ``1 - erf`` and ``1 - g`` are
evaluated directly (``erfc``, ``gammaincc``) so that small probabilities keep their
relative accuracy.
"""

from __future__ import annotations

import math
from typing import overload

import numpy as np
from numpy.typing import NDArray
from scipy.special import erfc, erfcinv, gammainc, gammaincc, gammainccinv, gammaincinv

FloatArray = NDArray[np.float64]

_SQRT2 = math.sqrt(2.0)


@overload
def fuse(mean: float, var: float, obs: float, obs_var: float) -> tuple[float, float]: ...


@overload
def fuse(
    mean: FloatArray, var: float, obs: FloatArray, obs_var: float
) -> tuple[FloatArray, float]: ...


def fuse(
    mean: float | FloatArray, var: float, obs: float | FloatArray, obs_var: float
) -> tuple[float | FloatArray, float]:
    """Fuse an estimate (mean, var) with an observation (obs, obs_var), equation 4.6.

    ``var = math.inf`` is an infinite prior: the result is the observation itself.
    ``mean`` and ``obs`` may be numpy arrays (e.g. 3-D centroids sharing one variance).
    """
    if not var >= 0.0 or not obs_var > 0.0:
        raise ValueError(f"fuse needs var >= 0 and obs_var > 0, got {var!r}, {obs_var!r}")
    if math.isinf(var):
        return _same_kind(obs, obs), obs_var
    if math.isinf(obs_var):
        return _same_kind(mean, mean), var
    total = var + obs_var
    new_mean = (
        obs_var * np.asarray(mean, dtype=float) + var * np.asarray(obs, dtype=float)
    ) / total
    return _same_kind(new_mean, mean, obs), var * obs_var / total


def _same_kind(value: float | FloatArray, *like: float | FloatArray) -> float | FloatArray:
    """Return ``value`` as a float when every ``like`` is a scalar, else as a float array."""
    if all(np.ndim(x) == 0 for x in like):
        return float(value)
    return np.array(value, dtype=float)


def posterior_variance(k: int, sigma_obs: float, sigma0: float | None) -> float:
    """Variance after k observations: 1/sigma_k^2 = 1/sigma0^2 + k/sigma_obs^2 (4.4, 4.6).

    ``sigma0 = None`` is an infinite prior (the first term is 0); then k = 0 gives inf.
    """
    if k < 0:
        raise ValueError(f"k must be >= 0, got {k}")
    if not sigma_obs > 0.0:
        raise ValueError(f"sigma_obs must be > 0, got {sigma_obs}")
    if sigma0 is not None and sigma0 == 0.0:
        return 0.0
    precision = (0.0 if sigma0 is None else 1.0 / sigma0**2) + k / sigma_obs**2
    return math.inf if precision == 0.0 else 1.0 / precision


def eps_1d(sigma: float, delta: float) -> float:
    """Probability of being at least delta off the mode, 1 - erf(delta/(sqrt2 sigma)), 4.7."""
    if math.isinf(sigma):
        return 1.0
    if sigma == 0.0:
        return 0.0
    return float(erfc(delta / (_SQRT2 * sigma)))


def eps_1d_update(eps: float, delta: float, sigma_obs: float) -> float:
    """eps after one more observation of std sigma_obs, equation 4.8 (eps = 1: infinite prior)."""
    x = float(erfcinv(eps))  # = erfinv(1 - eps)
    return float(erfc(math.sqrt(x * x + delta * delta / (2.0 * sigma_obs * sigma_obs))))


def g(x: float) -> float:
    """g(x) = erf(x) - 2/sqrt(pi) x exp(-x^2), equation 4.10 (computed as P(3/2, x^2))."""
    if x < 0.0:
        raise ValueError(f"g is defined for x >= 0, got {x}")
    return float(gammainc(1.5, x * x))


def g_inv(y: float) -> float:
    """Inverse of g (4.10) on y in [0, 1); g_inv(0) = 0."""
    if not 0.0 <= y < 1.0:
        raise ValueError(f"g_inv needs y in [0, 1), got {y}")
    return math.sqrt(float(gammaincinv(1.5, y)))


def _g_complement_inv(eps: float) -> float:
    """The x with 1 - g(x) = eps, for eps in [0, 1] (inf at eps = 0)."""
    if not 0.0 <= eps <= 1.0:
        raise ValueError(f"eps must lie in [0, 1], got {eps}")
    return math.sqrt(float(gammainccinv(1.5, eps)))


def eps_3d(sigma: float, delta: float) -> float:
    """Probability of an isotropic 3-D estimate lying outside the delta-ball, 1 - g, 4.10."""
    if math.isinf(sigma):
        return 1.0
    if sigma == 0.0:
        return 0.0
    x = delta / (_SQRT2 * sigma)
    return float(gammaincc(1.5, x * x))


def eps_3d_update(eps: float, delta: float, sigma_obs: float) -> float:
    """eps after one more 3-D observation of std sigma_obs per axis, equation 4.11."""
    x = _g_complement_inv(eps)  # = g_inv(1 - eps), without losing small eps
    return float(gammaincc(1.5, x * x + delta * delta / (2.0 * sigma_obs * sigma_obs)))


def wrap(theta: float, period: float = 360.0) -> float:
    """theta wrapped into [0, period)."""
    if not period > 0.0:
        raise ValueError(f"period must be > 0, got {period}")
    r = theta % period
    return 0.0 if r >= period else float(r)


def angular_difference(a: float, b: float, period: float = 360.0) -> float:
    """Signed cyclic difference a - b, in [-period/2, period/2)."""
    half = period / 2.0
    d = wrap(a - b + half, period) - half
    return d - period if d >= half else d


def cyclic_fuse(
    theta: float, var: float, obs: float, obs_var: float, period: float = 360.0
) -> tuple[float, float]:
    """Fuse a cyclic estimate with an observation, equation 4.12 with theta_max = period.

    For a shape of rotational symmetry order n use period = 360/n degrees. The result is
    wrapped into [0, period); an infinite prior returns the wrapped observation.
    """
    if math.isinf(var):
        if not obs_var > 0.0:
            raise ValueError(f"obs_var must be > 0, got {obs_var}")
        return wrap(obs, period), obs_var
    t, o = wrap(theta, period), wrap(obs, period)
    half = period / 2.0
    if o - t > half:
        o -= period
    elif t - o > half:
        t -= period
    mean, new_var = fuse(t, var, o, obs_var)
    return wrap(mean, period), new_var
