"""Tests of tamp.belief.levels: eps levels, k_min/m_min and the action costs."""

from __future__ import annotations

import dataclasses
import math

import pytest

from tamp.belief.gaussian import eps_1d_update, eps_3d_update
from tamp.belief.levels import (
    COST_ASSUME_POSE,
    cost_insert,
    cost_observe_table,
    cost_pick,
    cost_receive_feedback,
    cost_show_blob,
    decision_threshold,
    eps_rot,
    eps_xyz,
    k_max,
    k_min,
    m_max,
    m_min,
)
from tamp.domain.params import Params

DEFAULTS = Params()


def test_default_levels() -> None:
    assert k_min(DEFAULTS) == 8
    assert m_min(DEFAULTS) == 4
    assert k_max(DEFAULTS) == 8  # rho = 1: no observation beyond k_min pays for itself
    assert m_max(DEFAULTS) == 4  # nothing depends on m beyond insert's eps_rot <= eps_max
    assert eps_xyz(7, DEFAULTS) > DEFAULTS.eps_max >= eps_xyz(8, DEFAULTS)
    assert eps_rot(3, DEFAULTS) > DEFAULTS.eps_max >= eps_rot(4, DEFAULTS)


def test_level_zero_is_infinite_prior() -> None:
    assert eps_xyz(0, DEFAULTS) == 1.0
    assert eps_rot(0, DEFAULTS) == 1.0
    assert cost_observe_table(0, DEFAULTS) == 1.0
    assert cost_show_blob(0, DEFAULTS) == 1.0
    assert cost_pick(0, DEFAULTS) == math.inf


def test_eps_levels_agree_with_incremental_updates() -> None:
    eps3 = eps1 = 1.0
    for level in range(1, 12):
        eps3 = eps_3d_update(eps3, DEFAULTS.delta, DEFAULTS.sigma_obs)
        eps1 = eps_1d_update(eps1, DEFAULTS.alpha_deg, DEFAULTS.nu_obs_deg)
        assert eps_xyz(level, DEFAULTS) == pytest.approx(eps3, rel=1e-10)
        assert eps_rot(level, DEFAULTS) == pytest.approx(eps1, rel=1e-10)


def test_eps_rot_one_observation() -> None:
    # nu_1 = alpha: P(|error| > 1 sigma) = 0.3173...
    assert eps_rot(1, DEFAULTS) == pytest.approx(0.31731050786291415, rel=1e-12)


def test_finite_prior_lowers_k_min() -> None:
    tight = dataclasses.replace(DEFAULTS, sigma0=0.001)
    assert eps_xyz(0, tight) < 1.0
    assert k_min(tight) == 0
    loose = dataclasses.replace(DEFAULTS, sigma0=0.01)
    assert 0 < k_min(loose) <= k_min(DEFAULTS)
    assert eps_xyz(3, loose) < eps_xyz(3, DEFAULTS)


def test_stricter_tolerance_needs_more_levels() -> None:
    strict = dataclasses.replace(DEFAULTS, eps_max=0.001, extra_levels=0)
    assert k_min(strict) > k_min(DEFAULTS)
    assert m_min(strict) > m_min(DEFAULTS)
    assert k_max(strict) == k_min(strict)


def test_k_max_grows_with_rho_and_picks() -> None:
    by_rho = [k_max(dataclasses.replace(DEFAULTS, rho=r), 2) for r in (1, 100, 1000, 3000)]
    assert by_rho == sorted(by_rho) and by_rho[0] == 8 and by_rho[-1] > by_rho[0]
    risky = dataclasses.replace(DEFAULTS, rho=1000.0)
    assert k_max(risky, 1) <= k_max(risky, 2) <= k_max(risky, 10)


@pytest.mark.parametrize("rho", [0.0, 1.0, 100.0, 1000.0, 3000.0, 1e6])
@pytest.mark.parametrize("picks", [0, 1, 3, 10])
def test_k_max_is_the_first_level_where_observing_cannot_pay(rho: float, picks: int) -> None:
    p = dataclasses.replace(DEFAULTS, rho=rho)
    k = k_max(p, picks)

    def pays(j: int) -> bool:  # an observation at j costs less than what it could save
        return cost_observe_table(j, p) < picks * (cost_pick(j, p) - 1) * (1 - 1e-12)

    assert k >= k_min(p)
    assert not pays(k)
    assert k == k_min(p) or pays(k - 1)


def test_extra_levels_is_an_explicit_cap() -> None:
    capped = dataclasses.replace(DEFAULTS, rho=3000.0, extra_levels=1)
    assert k_max(capped, 10) == k_min(capped) + 1
    assert m_max(capped) == m_min(capped) + 1


def test_unreachable_level_raises() -> None:
    hopeless = dataclasses.replace(DEFAULTS, eps_max=1e-300, delta=1e-9)
    with pytest.raises(ValueError, match="k_min"):
        k_min(hopeless)


def test_costs() -> None:
    eps = eps_xyz(3, DEFAULTS)
    assert cost_observe_table(3, DEFAULTS) == pytest.approx(1 - math.log(eps))
    assert cost_pick(8, DEFAULTS) == pytest.approx(1 - math.log(1 - eps_xyz(8, DEFAULTS)))
    risky = dataclasses.replace(DEFAULTS, rho=3.0)
    assert cost_pick(8, risky) - 1 == pytest.approx(3 * (cost_pick(8, DEFAULTS) - 1))
    assert cost_pick(0, dataclasses.replace(DEFAULTS, rho=0.0)) == 1.0
    assert cost_show_blob(2, DEFAULTS) == pytest.approx(1 - math.log(eps_rot(2, DEFAULTS)))
    assert cost_receive_feedback(0.25, DEFAULTS) == pytest.approx(1.25)
    assert cost_insert(0.25) == 1.25
    assert COST_ASSUME_POSE == 1.0
    assert decision_threshold(DEFAULTS) == 0.75


def test_costs_increase_with_level_and_pick_gets_cheaper() -> None:
    observe = [cost_observe_table(k, DEFAULTS) for k in range(11)]
    pick = [cost_pick(k, DEFAULTS) for k in range(1, 11)]
    assert observe == sorted(observe) and len(set(observe)) == len(observe)
    assert pick == sorted(pick, reverse=True)


def test_decision_threshold_is_cost_break_even() -> None:
    # 4.22: insert directly costs 1 + eta; feedback then insert costs (1 + zeta - eta) + 1
    t = decision_threshold(DEFAULTS)
    assert cost_insert(t) == pytest.approx(cost_receive_feedback(t, DEFAULTS) + cost_insert(0.0))
    assert cost_insert(t - 0.1) < cost_receive_feedback(t - 0.1, DEFAULTS) + cost_insert(0.0)


def test_reference_cost_one_blob_feedback_forced() -> None:
    """docs/domain.md section 4: one green blob, S = [[0.45]]: 33.6754."""
    p = DEFAULTS
    total = (
        sum(cost_observe_table(k, p) for k in range(k_min(p)))
        + cost_pick(k_min(p), p)
        + COST_ASSUME_POSE  # picker to show
        + sum(cost_show_blob(m, p) for m in range(m_min(p)))
        + cost_receive_feedback(0.0, p)  # one candidate shape: eta = 0
        + COST_ASSUME_POSE  # picker to neutral
        + COST_ASSUME_POSE  # catcher to the cavity
        + cost_insert(0.0)
    )
    assert total == pytest.approx(33.6754, abs=1e-3)
    assert total == pytest.approx(33.675403742505765, rel=1e-12)
