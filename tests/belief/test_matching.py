"""Tests of tamp.belief.matching: sharpening (5.2), Sinkhorn (Alg. 1, 4), entropies (4.21)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tamp.belief.matching import (
    entropy_bits,
    is_most_likely,
    match_probabilities,
    normalised_entropy,
    row_normalise,
    sharpen,
    sinkhorn,
    update_probabilities,
)

FAST = settings(derandomize=True, max_examples=100, deadline=None)
THESIS_S = [[0.95, 0.65], [0.87, 0.80]]


def _assert_doubly_stochastic(P: np.ndarray, tol: float = 1e-9) -> None:
    assert np.all(P >= 0.0)
    np.testing.assert_allclose(P.sum(axis=1), 1.0, atol=tol, rtol=0)
    np.testing.assert_allclose(P.sum(axis=0), 1.0, atol=tol, rtol=0)


def _positive(seed: int, n: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(0.01, 1.0, size=(n, n))


def _block_diagonal(seed: int, sizes: list[int]) -> tuple[np.ndarray, list[int], list[int]]:
    """A random positive block-diagonal matrix with permuted rows and columns, and the
    block (colour) label of each row and of each column."""
    rng = np.random.default_rng(seed)
    n = sum(sizes)
    B = np.zeros((n, n))
    labels: list[int] = []
    start = 0
    for b, size in enumerate(sizes):
        B[start : start + size, start : start + size] = rng.uniform(0.01, 1.0, (size, size))
        labels += [b] * size
        start += size
    rp, cp = rng.permutation(n), rng.permutation(n)
    return B[np.ix_(rp, cp)], [labels[r] for r in rp], [labels[c] for c in cp]


def test_sharpen_thesis_numbers() -> None:
    B = sharpen([0.9159, 0.8202, 0.6816], 4)
    np.testing.assert_allclose(B, [0.7037, 0.4526, 0.2158], atol=5e-5)
    np.testing.assert_allclose(B / B.sum(), [0.5129, 0.3298, 0.1573], atol=5e-5)
    np.testing.assert_array_equal(sharpen(THESIS_S, 1), THESIS_S)
    with pytest.raises(ValueError):
        sharpen([[-0.1]], 2)


def test_sinkhorn_thesis_example() -> None:
    P = sinkhorn(THESIS_S)
    np.testing.assert_allclose(P, [[0.537, 0.463], [0.463, 0.537]], atol=5e-4)
    _assert_doubly_stochastic(P, 1e-12)
    # the ML match is the diagonal, unlike row normalisation (4.18)
    assert is_most_likely(P, 0, 0) and is_most_likely(P, 1, 1)
    assert not is_most_likely(P, 1, 0)


def test_row_normalise_thesis_example() -> None:
    R = row_normalise(THESIS_S)
    np.testing.assert_allclose(R, [[0.59, 0.41], [0.52, 0.48]], atol=5e-3)
    assert R[0, 0] > R[0, 1] and R[1, 0] > R[1, 1]
    with pytest.raises(ValueError):
        row_normalise([[0.0, 0.0], [1.0, 1.0]])


def test_sinkhorn_does_not_modify_input() -> None:
    B = np.array(THESIS_S)
    sinkhorn(B)
    np.testing.assert_array_equal(B, THESIS_S)


def test_sinkhorn_preserves_cross_ratios() -> None:
    B = _positive(3, 4)
    P = sinkhorn(B)
    # P = diag(gamma) B diag(lambda) (4.15): P / B is a rank-one matrix
    ratio = P / B
    np.testing.assert_allclose(ratio, np.outer(ratio[:, 0], ratio[0, :] / ratio[0, 0]), rtol=1e-9)


@FAST
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 6))
def test_sinkhorn_doubly_stochastic_positive(seed: int, n: int) -> None:
    _assert_doubly_stochastic(sinkhorn(_positive(seed, n)))


@FAST
@given(seed=st.integers(0, 2**32 - 1), sizes=st.lists(st.integers(1, 3), min_size=1, max_size=4))
def test_sinkhorn_doubly_stochastic_block_diagonal(seed: int, sizes: list[int]) -> None:
    B, _, _ = _block_diagonal(seed, sizes)
    P = sinkhorn(B)
    _assert_doubly_stochastic(P)
    np.testing.assert_array_equal(P == 0.0, B == 0.0)


def test_sinkhorn_rejects_zero_rows_columns_and_bad_shapes() -> None:
    with pytest.raises(ValueError):
        sinkhorn([[0.0, 0.0], [0.5, 0.5]])
    with pytest.raises(ValueError):
        sinkhorn([[0.0, 0.5], [0.0, 0.5]])
    with pytest.raises(ValueError):
        sinkhorn([[0.5, 0.5]])
    with pytest.raises(ValueError):
        sinkhorn([[-0.5, 0.5], [0.5, 0.5]])


def test_match_probabilities_without_commitments_is_sinkhorn() -> None:
    B = _positive(11, 3)
    np.testing.assert_allclose(match_probabilities(B), sinkhorn(B), atol=1e-12)


def test_match_probabilities_structure() -> None:
    B = _positive(5, 4)
    P = match_probabilities(B, [(2, 1)])
    np.testing.assert_array_equal(P[2], [0.0, 1.0, 0.0, 0.0])
    np.testing.assert_array_equal(P[:, 1], [0.0, 0.0, 1.0, 0.0])
    rest = np.ix_([0, 1, 3], [0, 2, 3])
    np.testing.assert_allclose(P[rest], sinkhorn(B[rest]), atol=1e-12)
    _assert_doubly_stochastic(P)


def test_match_probabilities_two_by_two_commitment_resolves_other() -> None:
    P = match_probabilities(THESIS_S, [(0, 1)])
    np.testing.assert_allclose(P, [[0.0, 1.0], [1.0, 0.0]])


def test_match_probabilities_rejects_conflicts_and_dead_blocks() -> None:
    B = _positive(1, 3)
    with pytest.raises(ValueError):
        match_probabilities(B, [(0, 1), (0, 2)])
    with pytest.raises(ValueError):
        match_probabilities(B, [(0, 1), (2, 1)])
    with pytest.raises(ValueError):
        match_probabilities(B, [(3, 0)])
    block = np.array([[0.9, 0.0], [0.0, 0.8]])
    with pytest.raises(ValueError):
        match_probabilities(block, [(0, 1)])


@FAST
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 6), data=st.data())
def test_update_in_any_order_equals_match_probabilities_positive(
    seed: int, n: int, data: st.DataObject
) -> None:
    B = _positive(seed, n)
    rng = np.random.default_rng(seed)
    k = data.draw(st.integers(0, n))
    rows = rng.choice(n, size=k, replace=False)
    cols = rng.choice(n, size=k, replace=False)
    pairs = [(int(i), int(j)) for i, j in zip(rows, cols, strict=True)]
    expected = match_probabilities(B, pairs)
    order = data.draw(st.permutations(pairs))
    P = sinkhorn(B)
    for i, j in order:
        P = update_probabilities(P, i, j)
    np.testing.assert_allclose(P, expected, atol=1e-9)


def test_update_all_orders_block_diagonal() -> None:
    B, row_labels, col_labels = _block_diagonal(42, [3, 2, 3])
    n = len(row_labels)
    rng = np.random.default_rng(0)
    # one compatible pair per block: a row and a column of the same block
    pairs = []
    for b in sorted(set(row_labels)):
        i = int(rng.choice([r for r in range(n) if row_labels[r] == b]))
        j = int(rng.choice([c for c in range(n) if col_labels[c] == b]))
        pairs.append((i, j))
    expected = match_probabilities(B, pairs)
    _assert_doubly_stochastic(expected)
    for order in itertools.permutations(pairs):
        P = sinkhorn(B)
        for i, j in order:
            P = update_probabilities(P, i, j)
        np.testing.assert_allclose(P, expected, atol=1e-9)


def test_update_probabilities_zeroes_row_i_and_column_j() -> None:
    # the thesis zeroes column i; with i != j that would keep mass in column j
    P = sinkhorn(_positive(9, 3))
    Q = update_probabilities(P, 0, 2)
    np.testing.assert_array_equal(Q[0], [0.0, 0.0, 1.0])
    np.testing.assert_array_equal(Q[:, 2], [1.0, 0.0, 0.0])
    assert Q[1, 0] > 0.0 and Q[2, 0] > 0.0
    _assert_doubly_stochastic(Q)


def test_update_probabilities_conflict_raises() -> None:
    P = update_probabilities(sinkhorn(_positive(2, 3)), 0, 0)
    with pytest.raises(ValueError):
        update_probabilities(P, 1, 0)


def test_entropy_values() -> None:
    assert entropy_bits([1.0, 0.0, 0.0]) == 0.0
    assert entropy_bits([0.5, 0.5]) == pytest.approx(1.0)
    assert entropy_bits([0.25] * 4) == pytest.approx(2.0)
    assert entropy_bits([0.5, 0.5, -1e-18]) == pytest.approx(1.0)
    assert normalised_entropy([1.0, 0.0, 0.0]) == 0.0
    assert normalised_entropy([0.0, 0.0]) == 0.0
    assert normalised_entropy([0.5, 0.5, 0.0]) == pytest.approx(1.0)
    assert normalised_entropy([1 / 3] * 3) == pytest.approx(1.0)
    p = 0.537
    expected = -(p * math.log2(p) + (1 - p) * math.log2(1 - p))
    assert normalised_entropy([p, 1 - p]) == pytest.approx(expected)
    assert 0.99 < normalised_entropy(sinkhorn(THESIS_S)[0]) < 1.0


@FAST
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 6), zeros=st.integers(0, 5))
def test_entropies_in_unit_interval(seed: int, n: int, zeros: int) -> None:
    rng = np.random.default_rng(seed)
    row = rng.dirichlet(np.full(n, 0.3))
    row[: min(zeros, n - 1)] = 0.0
    row /= row.sum()
    eta = normalised_entropy(row)
    assert 0.0 <= eta <= 1.0
    assert 0.0 <= entropy_bits(row) <= math.log2(n) + 1e-12


def test_is_most_likely_ties_and_zeros() -> None:
    P = np.array([[0.5, 0.5, 0.0], [0.2, 0.3, 0.5], [0.3, 0.2, 0.5]])
    assert is_most_likely(P, 0, 0) and is_most_likely(P, 0, 1)
    assert not is_most_likely(P, 0, 2)
    assert is_most_likely(P, 1, 2) and not is_most_likely(P, 1, 1)
    assert is_most_likely(np.array([[0.5 - 1e-12, 0.5 + 1e-12]]), 0, 0)
    assert not is_most_likely(np.zeros((1, 1)), 0, 0)
