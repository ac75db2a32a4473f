"""Tests of tamp.belief.gaussian: fusion (4.6), PNM (4.7/4.8, 4.10/4.11), cyclic 4.12."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.special import erf

from tamp.belief.gaussian import (
    angular_difference,
    cyclic_fuse,
    eps_1d,
    eps_1d_update,
    eps_3d,
    eps_3d_update,
    fuse,
    g,
    g_inv,
    posterior_variance,
    wrap,
)

FAST = settings(derandomize=True, max_examples=200, deadline=None)


def test_fuse_matches_4_6_weights() -> None:
    mean, var = fuse(1.0, 4.0, 3.0, 1.0)
    assert mean == pytest.approx((1.0 * 1.0 + 4.0 * 3.0) / 5.0)
    assert var == pytest.approx(4.0 / 5.0)


def test_fuse_infinite_prior_returns_observation() -> None:
    assert fuse(123.0, math.inf, 2.5, 0.3) == (2.5, 0.3)


def test_fuse_arrays_and_sequence_equals_sample_mean() -> None:
    rng = np.random.default_rng(7)
    obs = rng.normal(size=(9, 3))
    mean: np.ndarray = np.zeros(3)
    var = math.inf
    for k, x in enumerate(obs, start=1):
        mean, var = fuse(mean, var, x, 0.25)
        assert var == pytest.approx(posterior_variance(k, 0.5, None))
    assert isinstance(mean, np.ndarray)
    np.testing.assert_allclose(mean, obs.mean(axis=0), rtol=1e-12, atol=1e-14)


def test_fuse_rejects_bad_variances() -> None:
    with pytest.raises(ValueError):
        fuse(0.0, -1.0, 0.0, 1.0)
    with pytest.raises(ValueError):
        fuse(0.0, 1.0, 0.0, 0.0)


def test_posterior_variance() -> None:
    assert posterior_variance(0, 0.005, None) == math.inf
    assert posterior_variance(4, 0.005, None) == pytest.approx(0.005**2 / 4)
    assert posterior_variance(0, 0.005, 0.01) == pytest.approx(1e-4)
    assert posterior_variance(3, 0.5, 1.0) == pytest.approx(1.0 / (1.0 + 3 / 0.25))
    with pytest.raises(ValueError):
        posterior_variance(-1, 0.005, None)


def test_eps_1d_values() -> None:
    assert eps_1d(math.inf, 0.005) == 1.0
    assert eps_1d(0.005, 0.005) == pytest.approx(1 - erf(1 / math.sqrt(2)), rel=1e-14)
    assert eps_1d(0.005, 0.005) == pytest.approx(0.3173105078629141, rel=1e-12)
    assert eps_1d(1.0, 2.0) == pytest.approx(0.04550026389635842, rel=1e-12)


@FAST
@given(
    n=st.integers(1, 60),
    delta=st.floats(0.5, 10.0),
    sigma_obs=st.floats(0.5, 10.0),
)
def test_eps_1d_update_iterated_equals_closed_form(n: int, delta: float, sigma_obs: float) -> None:
    eps = 1.0
    for _ in range(n):
        eps = eps_1d_update(eps, delta, sigma_obs)
    expected = eps_1d(sigma_obs / math.sqrt(n), delta)
    assert eps == pytest.approx(expected, rel=1e-9, abs=1e-300)


def test_eps_1d_update_from_infinite_prior_is_one_observation() -> None:
    assert eps_1d_update(1.0, 0.005, 0.005) == pytest.approx(eps_1d(0.005, 0.005), rel=1e-14)
    assert eps_1d_update(0.0, 0.005, 0.005) == 0.0


def test_g_matches_erf_formula_and_limits() -> None:
    for x in [0.05, 0.3, 0.70710678, 1.0, 2.0, 3.5]:
        literal = erf(x) - 2 / math.sqrt(math.pi) * x * math.exp(-x * x)
        assert g(x) == pytest.approx(literal, rel=1e-11)
    assert g(0.0) == 0.0
    assert g(1e-3) == pytest.approx(4 / (3 * math.sqrt(math.pi)) * 1e-9, rel=1e-5)
    assert g(40.0) == 1.0
    assert g_inv(0.0) == 0.0
    with pytest.raises(ValueError):
        g_inv(1.0)
    with pytest.raises(ValueError):
        g(-1.0)


@FAST
@given(x=st.floats(1e-8, 3.0))
def test_g_inv_inverts_g(x: float) -> None:
    assert g_inv(g(x)) == pytest.approx(x, rel=1e-12)


@FAST
@given(y=st.floats(0.0, 1.0 - 1e-9))
def test_g_of_g_inv(y: float) -> None:
    assert g(g_inv(y)) == pytest.approx(y, rel=1e-12, abs=1e-15)


def test_g_is_increasing() -> None:
    xs = np.linspace(0.0, 5.0, 501)
    values = [g(float(x)) for x in xs]
    assert all(b > a for a, b in itertools.pairwise(values) if b < 1.0)


def test_eps_3d_values() -> None:
    assert eps_3d(math.inf, 0.005) == 1.0
    x = 0.005 / (math.sqrt(2) * 0.005)
    assert eps_3d(0.005, 0.005) == pytest.approx(1 - g(x), rel=1e-13)
    # chi distribution with 3 dof: P(|Z| > 1) = 0.8012519569012...
    assert eps_3d(1.0, 1.0) == pytest.approx(0.8012519569012008, rel=1e-12)
    assert eps_3d(1.0, 2.0) > eps_1d(1.0, 2.0)


@FAST
@given(
    n=st.integers(1, 60),
    delta=st.floats(0.5, 10.0),
    sigma_obs=st.floats(0.5, 10.0),
)
def test_eps_3d_update_iterated_equals_closed_form(n: int, delta: float, sigma_obs: float) -> None:
    eps = 1.0
    for _ in range(n):
        eps = eps_3d_update(eps, delta, sigma_obs)
    expected = eps_3d(sigma_obs / math.sqrt(n), delta)
    assert eps == pytest.approx(expected, rel=1e-9, abs=1e-300)


def test_eps_3d_update_keeps_small_eps_accurate() -> None:
    eps = eps_3d(0.001, 0.01)  # about 1e-20, where 1 - eps rounds to 1
    assert 0.0 < eps < 1e-15
    assert eps_3d_update(eps, 0.01, 0.001) == pytest.approx(
        eps_3d(0.001 / math.sqrt(2), 0.01), rel=1e-9
    )


def _outside_fraction(errors: np.ndarray, delta: float) -> float:
    return float(np.mean(errors > delta))


def test_monte_carlo_pnm_1d() -> None:
    rng = np.random.default_rng(20240611)
    trials, n, sigma_obs, delta = 200_000, 4, 0.005, 0.005
    estimates = rng.normal(0.0, sigma_obs, size=(trials, n)).mean(axis=1)
    p = eps_1d(math.sqrt(posterior_variance(n, sigma_obs, None)), delta)
    freq = _outside_fraction(np.abs(estimates), delta)
    se = math.sqrt(p * (1 - p) / trials)
    assert abs(freq - p) < 4 * se


def test_monte_carlo_pnm_3d_isotropic() -> None:
    rng = np.random.default_rng(31415)
    trials, n, sigma_obs, delta = 200_000, 3, 0.005, 0.005
    estimates = rng.normal(0.0, sigma_obs, size=(trials, n, 3)).mean(axis=1)
    p = eps_3d(math.sqrt(posterior_variance(n, sigma_obs, None)), delta)
    freq = _outside_fraction(np.linalg.norm(estimates, axis=1), delta)
    se = math.sqrt(p * (1 - p) / trials)
    assert abs(freq - p) < 4 * se
    # the 1-D formula would be clearly wrong for the 3-D ball
    p1 = eps_1d(math.sqrt(posterior_variance(n, sigma_obs, None)), delta)
    assert abs(freq - p1) > 20 * se


def test_cyclic_fuse_thesis_example() -> None:
    mean, var = cyclic_fuse(5.0, 1.0, 358.0, 1.0)
    assert mean == pytest.approx(1.5)
    assert var == pytest.approx(0.5)
    assert cyclic_fuse(358.0, 1.0, 5.0, 1.0)[0] == pytest.approx(1.5)


def test_cyclic_fuse_wraps_result_below_zero() -> None:
    mean, _ = cyclic_fuse(2.0, 1.0, 350.0, 1.0)
    assert mean == pytest.approx(356.0)


def test_cyclic_fuse_pentagon_period() -> None:
    # 358 deg is 70 deg modulo 72: the two readings are 7 deg apart across the wrap
    assert cyclic_fuse(5.0, 1.0, 358.0, 1.0, period=72.0)[0] == pytest.approx(1.5)
    assert cyclic_fuse(5.0, 1.0, 70.0, 1.0, period=72.0)[0] == pytest.approx(1.5)
    assert cyclic_fuse(10.0, 1.0, 20.0, 1.0, period=72.0)[0] == pytest.approx(15.0)
    assert cyclic_fuse(10.0, 3.0, 20.0, 1.0, period=72.0)[0] == pytest.approx(17.5)


def test_cyclic_fuse_infinite_prior() -> None:
    assert cyclic_fuse(0.0, math.inf, 400.0, 2.0) == (pytest.approx(40.0), 2.0)
    assert cyclic_fuse(0.0, math.inf, -10.0, 2.0, period=72.0)[0] == pytest.approx(62.0)


@FAST
@given(
    theta=st.floats(-1000, 1000),
    obs=st.floats(-1000, 1000),
    var=st.floats(0.1, 10),
    obs_var=st.floats(0.1, 10),
    order=st.sampled_from([1, 3, 4, 5, 6, 8]),
)
def test_cyclic_fuse_moves_along_short_arc(
    theta: float, obs: float, var: float, obs_var: float, order: int
) -> None:
    period = 360.0 / order
    mean, _ = cyclic_fuse(theta, var, obs, obs_var, period)
    assert 0.0 <= mean < period
    d = angular_difference(obs, theta, period)
    if abs(d) < period / 2 - 1e-6:
        expected = wrap(theta + var / (var + obs_var) * d, period)
        assert abs(angular_difference(mean, expected, period)) < 1e-7


def test_wrap_and_angular_difference() -> None:
    assert wrap(-1e-20, 360.0) == 0.0
    assert wrap(725.0, 360.0) == pytest.approx(5.0)
    assert wrap(-5.0, 72.0) == pytest.approx(67.0)
    assert angular_difference(5.0, 358.0) == pytest.approx(7.0)
    assert angular_difference(358.0, 5.0) == pytest.approx(-7.0)
    assert angular_difference(180.0, 0.0) == pytest.approx(-180.0)
    assert angular_difference(0.0, 180.0) == pytest.approx(-180.0)
    assert angular_difference(71.0, 1.0, 72.0) == pytest.approx(-2.0)


@FAST
@given(a=st.floats(-1e4, 1e4), b=st.floats(-1e4, 1e4), period=st.sampled_from([45.0, 72, 360]))
def test_angular_difference_range(a: float, b: float, period: float) -> None:
    d = angular_difference(a, b, period)
    assert -period / 2 <= d < period / 2
    assert abs(angular_difference(b + d, a, period)) < 1e-8
