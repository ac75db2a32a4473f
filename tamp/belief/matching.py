"""Identity belief: similarity sharpening, Sinkhorn matrix scaling and entropies.

Thesis equation 5.2 (sharpening), Algorithm 1 (matrix scaling, 4.13-4.17), Algorithm 4
(update after a match, with the thesis's column typo fixed) and 4.19-4.21 (entropies);
P(M) as docs/domain.md section 3 defines it. Beside it, with a calibrated noise model
(``params.match_sigma``), the exact posterior over the assignments within a colour from the
similarity likelihoods (docs/domain-rules.md).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import maximum_bipartite_matching

from tamp.domain.instance import Instance
from tamp.domain.params import Params
from tamp.domain.similarity import expected_similarity

FloatArray = NDArray[np.float64]


def _square_nonnegative(B: ArrayLike, name: str = "B") -> FloatArray:
    """B as a float array, checked to be square, finite and non-negative."""
    A = np.array(B, dtype=float)
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise ValueError(f"{name} must be a square matrix, got shape {A.shape}")
    if not np.all(np.isfinite(A)) or np.any(A < 0.0):
        raise ValueError(f"{name} must have finite non-negative entries")
    return A


def sharpen(S: ArrayLike, p: float) -> FloatArray:
    """Sharpened similarities B = S ** p elementwise, equation 5.2."""
    A = np.array(S, dtype=float)
    if np.any(A < 0.0):
        raise ValueError("similarities must be non-negative")
    return np.asarray(A**p, dtype=float)


def row_normalise(B: ArrayLike) -> FloatArray:
    """Each row divided by its sum (the naive alternative, thesis 4.18)."""
    A = np.array(B, dtype=float)
    sums = A.sum(axis=1, keepdims=True)
    if np.any(sums == 0.0):
        raise ValueError("cannot normalise an all-zero row")
    return np.asarray(A / sums, dtype=float)


def sinkhorn(B: ArrayLike, tol: float = 1e-12, max_rounds: int = 100_000) -> FloatArray:
    """Doubly stochastic scaling of B, Algorithm 1 (4.15).

    Alternately normalises rows then columns until the largest deviation of a row or
    column sum from 1 is below ``tol`` or ``max_rounds`` rounds have run. Zero entries
    stay zero, so block-diagonal matrices (colour blocks) scale block by block. An
    all-zero row or column has no scaling and raises ValueError.
    """
    N = _square_nonnegative(B)
    if N.size == 0:
        return N
    if np.any(N.sum(axis=1) == 0.0) or np.any(N.sum(axis=0) == 0.0):
        raise ValueError("cannot scale a matrix with an all-zero row or column")
    # Entries on no perfect matching tend to 0 only as O(1/rounds), so without this the
    # loop would run all max_rounds (seconds) whenever such an entry exists (e.g. after
    # a failed insertion zeroes a similarity). Zeroing them first gives the same limit.
    N[~_on_some_perfect_matching(N > 0)] = 0.0
    for _ in range(max_rounds):
        N /= N.sum(axis=1, keepdims=True)
        N /= N.sum(axis=0, keepdims=True)
        error = max(
            float(np.max(np.abs(N.sum(axis=1) - 1.0))),
            float(np.max(np.abs(N.sum(axis=0) - 1.0))),
        )
        if error < tol:
            break
    return N


def _on_some_perfect_matching(support: np.ndarray) -> np.ndarray:
    """Mask of the entries of a 0/1 support matrix that some perfect matching uses.

    An entry (i, j) is usable iff the support without row i and column j still has a
    perfect matching (Sinkhorn's limit is zero exactly on the unusable entries).
    """
    n = support.shape[0]
    usable = np.zeros_like(support, dtype=bool)
    if _matching_size(support) < n:
        return support.copy()  # no total support anywhere: leave it to the caller
    for i, j in zip(*np.nonzero(support), strict=True):
        if usable[i, j]:
            continue
        rest = np.delete(np.delete(support, i, axis=0), j, axis=1)
        match = _perfect_matching(rest)
        if match is not None:
            usable[i, j] = True
            # The matching found certifies its other entries too.
            rows = [r for r in range(n) if r != i]
            cols = [c for c in range(n) if c != j]
            for r, c in enumerate(match):
                usable[rows[r], cols[c]] = True
    return usable


def _perfect_matching(support: np.ndarray) -> list[int] | None:
    """Column matched to each row, or None when there is no perfect matching."""
    if support.size == 0:
        return []
    match = maximum_bipartite_matching(csr_matrix(support.astype(np.int8)), perm_type="column")
    return None if (match < 0).any() else [int(c) for c in match]


def _matching_size(support: np.ndarray) -> int:
    if support.size == 0:
        return 0
    match = maximum_bipartite_matching(csr_matrix(support.astype(np.int8)), perm_type="column")
    return int((match >= 0).sum())


def _check_pairs(pairs: Iterable[tuple[int, int]], n: int) -> list[tuple[int, int]]:
    """The committed pairs as a list, checked for range and for conflicts."""
    result: list[tuple[int, int]] = []
    rows: set[int] = set()
    cols: set[int] = set()
    for i, j in pairs:
        if not (0 <= i < n and 0 <= j < n):
            raise ValueError(f"pair ({i}, {j}) is out of range for {n} blobs")
        if i in rows or j in cols:
            raise ValueError(f"pair ({i}, {j}) conflicts with another committed pair")
        rows.add(i)
        cols.add(j)
        result.append((i, j))
    return result


def match_probabilities(B: ArrayLike, committed: Iterable[tuple[int, int]] = ()) -> FloatArray:
    """P(M) for the committed pairs M (docs/domain.md section 3).

    Committed rows are unit vectors at their shape, committed columns are zero
    elsewhere, and the uncommitted block is the Sinkhorn scaling of (sharpened) B
    restricted to it. Raises ValueError on conflicting pairs or an all-zero row or
    column in the remaining block.
    """
    A = _square_nonnegative(B)
    n = A.shape[0]
    pairs = _check_pairs(committed, n)
    P = np.zeros_like(A)
    for i, j in pairs:
        P[i, j] = 1.0
    taken_rows = {i for i, _ in pairs}
    taken_cols = {j for _, j in pairs}
    rows = [i for i in range(n) if i not in taken_rows]
    cols = [j for j in range(n) if j not in taken_cols]
    if rows:
        block = np.ix_(rows, cols)
        P[block] = sinkhorn(A[block])
    return P


def update_probabilities(P: ArrayLike, i: int, j: int) -> FloatArray:
    """P after matching blob i with shape j, Algorithm 4 (zeroing row i and column j)."""
    Q = _square_nonnegative(P, "P")
    n = Q.shape[0]
    if not (0 <= i < n and 0 <= j < n):
        raise ValueError(f"pair ({i}, {j}) is out of range for {n} blobs")
    Q[i, :] = 0.0
    Q[:, j] = 0.0
    Q[i, j] = 1.0
    return sinkhorn(Q)


def entropy_bits(row: ArrayLike) -> float:
    """Entropy in bits of a probability row, equations 4.19/4.20 (0 log 0 = 0)."""
    r = np.clip(np.asarray(row, dtype=float), 0.0, None)
    nz = r[r > 0.0]
    return max(0.0, float(-np.sum(nz * np.log2(nz))))


def normalised_entropy(row: ArrayLike) -> float:
    """Normalised entropy eta = H / log2(n_a), equation 4.21; 0 when n_a <= 1."""
    r = np.clip(np.asarray(row, dtype=float), 0.0, None)
    n_a = int(np.count_nonzero(r > 0.0))
    if n_a <= 1:
        return 0.0
    return min(1.0, max(0.0, entropy_bits(r) / math.log2(n_a)))


def is_most_likely(P: ArrayLike, i: int, j: int, tol: float = 1e-9) -> bool:
    """ML(i, j): P[i, j] > 0 and within tol of row i's maximum (ties allowed)."""
    A = np.asarray(P, dtype=float)
    value = float(A[i, j])
    return value > 0.0 and value >= float(np.max(A[i])) - tol


# ----------------------------------------------------------------------------- exact posterior

_MAX_EXACT_BLOCK = 8
"""The largest block whose assignments are enumerated (8! = 40320; a colour has at most 3)."""


def likelihood_weights(S: ArrayLike, shapes: Sequence[str], params: Params) -> FloatArray:
    """W[i, j] = p(row i of S | blob i is shape j), each row scaled to a maximum of 1.

    The row's similarities to the templates c it was compared with (its non-zero
    entries) are independent normals of std match_sigma and mean match_true for c = j,
    match_true - match_gap - match_slope * (1 - sim(j, c)) otherwise (sim: the outline
    similarity). A zero S[i, j] (never compared, or
    ruled out by a failed insertion) gives W[i, j] = 0.
    """
    A = np.array(S, dtype=float)
    sigma = params.match_sigma
    if sigma is None:
        raise ValueError("likelihood_weights needs params.match_sigma")
    W = np.zeros_like(A)
    for i in range(A.shape[0]):
        seen = [c for c in range(A.shape[1]) if A[i, c] > 0.0]
        loglik = np.full(A.shape[1], -np.inf)
        for j in seen:
            mu = [
                expected_similarity(
                    shapes[j], shapes[c], params.match_true, params.match_gap, params.match_slope
                )
                for c in seen
            ]
            z = (A[i, seen] - np.asarray(mu)) / sigma
            loglik[j] = -0.5 * float(np.dot(z, z))
        if seen:
            W[i] = np.exp(loglik - np.max(loglik[seen]))
    return W


def exact_posterior(W: ArrayLike, committed: Iterable[tuple[int, int]] = ()) -> FloatArray:
    """P(M) as the exact posterior over perfect matchings: P(sigma) proportional to
    prod_i W[i, sigma(i)], uniform prior, given the committed pairs; each connected block of
    the support is enumerated apart (a colour block has at most three blobs)."""
    A = _square_nonnegative(W, "W")
    n = A.shape[0]
    pairs = _check_pairs(committed, n)
    P = np.zeros_like(A)
    for i, j in pairs:
        P[i, j] = 1.0
    rows = [i for i in range(n) if i not in {i for i, _ in pairs}]
    cols = [j for j in range(n) if j not in {j for _, j in pairs}]
    if not rows:
        return P
    block = A[np.ix_(rows, cols)]
    for r_idx, c_idx in _components(block > 0.0):
        sub = block[np.ix_(r_idx, c_idx)]
        if len(r_idx) != len(c_idx) or len(r_idx) > _MAX_EXACT_BLOCK:
            raise ValueError(f"cannot enumerate a block of {len(r_idx)} x {len(c_idx)}")
        marg = np.zeros_like(sub)
        for perm in itertools.permutations(range(len(c_idx))):
            weight = float(np.prod([sub[a, perm[a]] for a in range(len(r_idx))]))
            for a in range(len(r_idx)):
                marg[a, perm[a]] += weight
        total = marg.sum(axis=1, keepdims=True)
        if np.any(total == 0.0):
            raise ValueError("no perfect matching has a non-zero likelihood")
        for a, r in enumerate(r_idx):
            for b, c in enumerate(c_idx):
                P[rows[r], cols[c]] = marg[a, b] / total[a, 0]
    return P


def _components(support: np.ndarray) -> list[tuple[list[int], list[int]]]:
    """The connected components (rows, columns) of a bipartite support matrix."""
    n_r = support.shape[0]
    seen_r: set[int] = set()
    out = []
    for start in range(n_r):
        if start in seen_r:
            continue
        rows, cols, todo = {start}, set(), [("r", start)]
        while todo:
            kind, k = todo.pop()
            if kind == "r":
                for c in np.nonzero(support[k])[0]:
                    if int(c) not in cols:
                        cols.add(int(c))
                        todo.append(("c", int(c)))
            else:
                for r in np.nonzero(support[:, k])[0]:
                    if int(r) not in rows:
                        rows.add(int(r))
                        todo.append(("r", int(r)))
        seen_r |= rows
        out.append((sorted(rows), sorted(cols)))
    return out


def match_weights(S: ArrayLike, shapes: Sequence[str], params: Params) -> FloatArray:
    """The matrix P(M) is computed from: S sharpened by p (the thesis, Sinkhorn), or the
    likelihood weights of the exact posterior when params.match_sigma is set."""
    if params.match_sigma is None:
        return sharpen(S, params.p)
    return likelihood_weights(S, shapes, params)


def probabilities_from_weights(
    W: ArrayLike, committed: Iterable[tuple[int, int]], params: Params
) -> FloatArray:
    """P(M) from ``match_weights``: Sinkhorn scaling, or the exact posterior."""
    if params.match_sigma is None:
        return match_probabilities(W, committed)
    return exact_posterior(W, committed)


def instance_probabilities(inst: Instance, committed: Iterable[tuple[int, int]]) -> FloatArray:
    """P(M) of an instance by its parameters' match model."""
    ids = [s.id for s in inst.shapes]
    return probabilities_from_weights(
        match_weights(inst.S, ids, inst.params), committed, inst.params
    )
