"""The exact match posterior beside Sinkhorn, and the floor in the level formulas."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
import pytest

from tamp.belief import (
    eps_rot,
    eps_xyz,
    exact_posterior,
    instance_probabilities,
    k_min,
    likelihood_weights,
    m_min,
    match_probabilities,
    sharpen,
)
from tamp.belief.state import BeliefState
from tamp.domain.generate import generate
from tamp.domain.params import Params
from tamp.encodings.contexts import belief_graph

EXACT = Params(match_sigma=0.05)


def test_exact_posterior_enumerates_the_assignments() -> None:
    W = np.array([[0.9, 0.2, 0.1], [0.3, 0.8, 0.5], [0.1, 0.4, 0.7]])
    P = exact_posterior(W)
    want = np.zeros((3, 3))
    for perm in itertools.permutations(range(3)):
        w = math.prod(W[i, perm[i]] for i in range(3))
        for i in range(3):
            want[i, perm[i]] += w
    want /= want.sum(axis=1, keepdims=True)
    np.testing.assert_allclose(P, want, atol=1e-12)
    np.testing.assert_allclose(P.sum(axis=0), 1.0, atol=1e-12)
    # A commitment conditions on it: the other two rows are one 2 x 2 posterior.
    Q = exact_posterior(W, [(0, 0)])
    assert Q[0, 0] == 1.0
    assert Q[1, 1] == pytest.approx(0.8 * 0.7 / (0.8 * 0.7 + 0.5 * 0.4))


def test_exact_posterior_keeps_blocks_apart_and_zeros_zero() -> None:
    W = np.array([[1.0, 0.5, 0.0], [0.5, 1.0, 0.0], [0.0, 0.0, 1.0]])
    P = exact_posterior(W)
    assert P[2, 2] == 1.0 and P[0, 2] == 0.0
    assert P[0, 0] == pytest.approx(1.0 / 1.25)
    with pytest.raises(ValueError):
        exact_posterior(np.array([[1.0, 0.0], [1.0, 0.0]]))


def test_likelihood_prefers_the_shape_whose_expected_row_it_matches() -> None:
    inst = generate(3, 5, colours=["blue"], noise=0.0)
    W = likelihood_weights(inst.S, [s.id for s in inst.shapes], EXACT)
    truth = {t.blob: t.shape for t in inst.truth.blobs}
    for i, b in enumerate(inst.blobs):
        assert inst.shapes[int(np.argmax(W[i]))].id == truth[b.id]
    P = instance_probabilities(inst.replace(params=EXACT), ())
    assert np.all(np.max(P, axis=1) > 0.99)  # noise-free rows: the posterior is sure
    sink = match_probabilities(sharpen(inst.S, 4.0))
    assert np.all(np.max(sink, axis=1) < 0.99)  # Sinkhorn is not


def test_both_feed_the_same_encodings_and_the_belief() -> None:
    inst = generate(6, 2, colours=["blue", "red"])
    exact = inst.replace(params=replace(inst.params, match_sigma=0.05))
    for i in (inst, exact):
        graph = belief_graph(i)
        assert graph.contexts and len(graph.initial) == len({b.colour for b in i.blobs})
        belief = BeliefState.from_instance(i)
        np.testing.assert_allclose(belief.P, instance_probabilities(i, ()), atol=1e-12)
    assert not np.allclose(BeliefState.from_instance(inst).P, BeliefState.from_instance(exact).P)


def test_zero_floor_is_the_thesis_formula_bit_for_bit() -> None:
    p = Params()
    for k in range(1, 12):
        assert eps_xyz(k, p) == eps_xyz(k, replace(p, sigma_floor=0.0))
    for m in range(1, 6):
        assert eps_rot(m, p) == eps_rot(m, replace(p, nu_floor_deg=0.0))


def test_floor_is_variance_floor_plus_random_part_over_k() -> None:
    p = Params(sigma_obs=0.002, sigma_floor=0.001, delta=0.005)
    from tamp.belief.gaussian import eps_3d

    for k in (1, 4, 100):
        assert eps_xyz(k, p) == pytest.approx(eps_3d(math.sqrt(1e-6 + 4e-6 / k), 0.005))
    # A floor caps what looks can do: more looks never beat the floor alone.
    assert eps_xyz(10**6, p) > eps_3d(0.001, 0.005) * 0.999
    q = Params(nu_obs_deg=1.0, nu_floor_deg=0.4, alpha_deg=1.4)
    # nu_m <= 1.4 / 1.96 = 0.714 needs 1/m <= 0.714^2 - 0.4^2: m = 3 (2 without the floor).
    assert (m_min(q), m_min(replace(q, nu_floor_deg=0.0))) == (3, 2)
    assert k_min(Params(sigma_obs=1e-4, sigma_floor=6e-4)) == 1
