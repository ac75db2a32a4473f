"""The POMDP's belief over identities, drawn from the project's own belief.

The hidden identity state is an assignment of shapes to blobs, a perfect matching in each
colour block. The project's belief gives per-pair probabilities P(M) (Sinkhorn scaling of
S^p, committed pairs forced), a doubly stochastic matrix; by Birkhoff and von Neumann it is
a mixture of permutation matrices. ``block_weights`` finds the mixture of a block (at most
six permutations: a colour has at most three shapes) by iterative proportional fitting from
the product prod_i P[i, sigma(i)], so its marginals equal P(M) to 1e-10: particles drawn
from it agree with the Gaussian/Sinkhorn belief pair by pair.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from tamp.belief.state import BeliefState
from tamp.domain.instance import Instance

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Block:
    """One colour block of the planning instance: its blob and shape indices."""

    colour: str
    blobs: tuple[int, ...]
    shapes: tuple[int, ...]


def colour_blocks(inst: Instance) -> tuple[Block, ...]:
    """The colour blocks of an instance, in the order of their first blob."""
    out: list[Block] = []
    for b in inst.blobs:
        if any(block.colour == b.colour for block in out):
            continue
        blobs = tuple(i for i, x in enumerate(inst.blobs) if x.colour == b.colour)
        shapes = tuple(j for j, s in enumerate(inst.shapes) if s.colour == b.colour)
        out.append(Block(b.colour, blobs, shapes))
    return tuple(out)


def block_weights(
    Q: FloatArray, tol: float = 1e-12, max_rounds: int = 100_000
) -> tuple[tuple[tuple[int, ...], ...], FloatArray]:
    """A mixture of permutations whose marginals are the doubly stochastic ``Q``.

    Returns the permutations (sigma[i] = the column of row i) on Q's support and their
    weights. Iterative proportional fitting, row by row, from prod_i Q[i, sigma(i)].
    """
    n = Q.shape[0]
    perms = [p for p in itertools.permutations(range(n)) if all(Q[i, p[i]] > 0.0 for i in range(n))]
    if not perms:
        raise ValueError("no permutation lies on the support of the match probabilities")
    M = np.array(perms, dtype=np.intp)  # (perms, n)
    w = np.prod(Q[np.arange(n), M], axis=1)
    w = w / w.sum()
    for _ in range(max_rounds):
        for i in range(n):
            marginal = np.bincount(M[:, i], weights=w, minlength=n)
            w = w * Q[i, M[:, i]] / marginal[M[:, i]]
        w = w / w.sum()
        if np.max(np.abs(marginals(perms, w, n) - Q)) < tol:
            break
    return tuple(tuple(int(x) for x in p) for p in perms), w


def marginals(perms: Sequence[Sequence[int]], w: FloatArray, n: int) -> FloatArray:
    """The pair probabilities of a mixture of permutations."""
    out = np.zeros((n, n))
    for p, x in zip(perms, w, strict=True):
        out[np.arange(n), list(p)] += x
    return out


@dataclass(frozen=True)
class IdentityBelief:
    """The belief over assignments, block by block: permutations and their weights."""

    blocks: tuple[Block, ...]
    perms: tuple[tuple[tuple[int, ...], ...], ...]
    weights: tuple[FloatArray, ...]

    def sample(self, rng: np.random.Generator, n_blobs: int) -> tuple[int, ...]:
        """One assignment: the true shape index of each blob of the planning instance."""
        truth = [0] * n_blobs
        for block, perms, w in zip(self.blocks, self.perms, self.weights, strict=True):
            p = perms[int(rng.choice(len(perms), p=w))]
            for i, b in enumerate(block.blobs):
                truth[b] = block.shapes[p[i]]
        return tuple(truth)

    def sample_many(
        self, rng: np.random.Generator, n_blobs: int, count: int
    ) -> list[tuple[int, ...]]:
        """``count`` assignments at once (as ``sample``, block by block)."""
        truth = np.zeros((count, n_blobs), dtype=np.intp)
        for block, perms, w in zip(self.blocks, self.perms, self.weights, strict=True):
            chosen = rng.choice(len(perms), size=count, p=w)
            table = np.array([[block.shapes[x] for x in p] for p in perms], dtype=np.intp)
            truth[:, list(block.blobs)] = table[chosen]
        return [tuple(int(x) for x in row) for row in truth]

    def pair_probabilities(self, n: int) -> FloatArray:
        """The exact marginals of the mixture over the planning instance (n x n)."""
        out = np.zeros((n, n))
        for block, perms, w in zip(self.blocks, self.perms, self.weights, strict=True):
            sub = marginals(perms, w, len(block.blobs))
            out[np.ix_(block.blobs, block.shapes)] = sub
        return out


def identity_belief(belief: BeliefState) -> IdentityBelief:
    """The belief over assignments that agrees with ``belief.P`` pair by pair."""
    inst = belief.planning_instance
    blocks = colour_blocks(inst)
    P = np.asarray(belief.P, dtype=float)
    perms, weights = [], []
    for block in blocks:
        Q = P[np.ix_(block.blobs, block.shapes)]
        p, w = block_weights(Q)
        perms.append(p)
        weights.append(w)
    return IdentityBelief(blocks, tuple(perms), tuple(weights))
