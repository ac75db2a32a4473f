"""The identity belief as a finite graph of per-colour-block contexts.

The costs and preconditions of receive_feedback and insert depend on the committed
set M only through its restriction to the blob's colour block, so each block gets
its own small set of *contexts* (partial matchings reachable from the initial one)
and *steps* (context -> context by committing one pair). Only reachable contexts
and allowed steps are enumerated, which keeps the grounding small: a block of three
has at most 34 partial matchings and in practice far fewer are reachable.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from itertools import permutations

import numpy as np

from tamp.belief import (
    is_most_likely,
    match_weights,
    normalised_entropy,
    probabilities_from_weights,
)
from tamp.domain.instance import Instance, Pair

# Entries of P below this are Sinkhorn's numerical ghosts of zero: never commit them.
_MIN_PROBABILITY = 1e-9


@dataclass(frozen=True)
class Context:
    """M restricted to one colour block, as (blob, shape) pairs."""

    name: str
    block: str
    pairs: frozenset[Pair]


@dataclass(frozen=True)
class Step:
    """Committing (blob, shape) in context ``src`` leads to context ``dst``.

    ``eta`` is the normalised entropy of the blob's row of P(src), which prices both
    insert (1 + eta) and receive_feedback (1 + zeta - eta). ``insertable``: the shape
    is most likely for the blob; ``askable``: the determinised user may answer it.
    """

    name: str
    block: str
    src: str
    dst: str
    blob: str
    shape: str
    eta: float
    insertable: bool
    askable: bool


@dataclass(frozen=True)
class BeliefGraph:
    contexts: tuple[Context, ...]
    steps: tuple[Step, ...]
    initial: tuple[str, ...]  # the initial context of each block


def belief_graph(inst: Instance) -> BeliefGraph:
    """Enumerate the reachable contexts and steps of every colour block."""
    B = match_weights(inst.S, [s.id for s in inst.shapes], inst.params)
    committed = set(inst.init.committed)
    contexts: list[Context] = []
    steps: list[Step] = []
    initial: list[str] = []
    for colour, rows, cols in inst.blocks():
        blob_ids = [inst.blobs[i].id for i in rows]
        shape_ids = [inst.shapes[j].id for j in cols]
        local_B = B[np.ix_(rows, cols)]
        start = frozenset(p for p in committed if p[0] in blob_ids)
        names: dict[frozenset[Pair], str] = {}
        queue: deque[frozenset[Pair]] = deque([start])
        names[start] = f"c_{colour}_0"
        contexts.append(Context(names[start], colour, start))
        initial.append(names[start])
        while queue:
            ctx = queue.popleft()
            local = [(blob_ids.index(b), shape_ids.index(s)) for b, s in ctx]
            P = probabilities_from_weights(local_B, local, inst.params)
            done_blobs = {b for b, _ in ctx}
            for a, blob in enumerate(blob_ids):
                if blob in done_blobs:
                    continue
                eta = normalised_entropy(P[a])
                for c, shape in enumerate(shape_ids):
                    if P[a, c] <= _MIN_PROBABILITY:
                        continue
                    insertable = is_most_likely(P, a, c)
                    askable = insertable or inst.params.feedback_guess == "any"
                    if not askable:
                        continue
                    dst = ctx | {(blob, shape)}
                    if not _completable(local_B, blob_ids, shape_ids, dst):
                        continue
                    if dst not in names:
                        names[dst] = f"c_{colour}_{len(names)}"
                        contexts.append(Context(names[dst], colour, dst))
                        queue.append(dst)
                    steps.append(
                        Step(
                            name=f"t_{colour}_{sum(s.block == colour for s in steps)}",
                            block=colour,
                            src=names[ctx],
                            dst=names[dst],
                            blob=blob,
                            shape=shape,
                            eta=eta,
                            insertable=insertable,
                            askable=askable,
                        )
                    )
    return BeliefGraph(tuple(contexts), tuple(steps), tuple(initial))


def _completable(
    B: np.ndarray, blob_ids: list[str], shape_ids: list[str], pairs: frozenset[Pair]
) -> bool:
    """Whether some perfect matching on the support of B extends ``pairs``.

    Colour blocks hold at most three shapes, so trying every permutation is cheapest.
    """
    fixed = {blob_ids.index(b): shape_ids.index(s) for b, s in pairs}
    for perm in permutations(range(len(shape_ids))):
        if all(perm[a] == c for a, c in fixed.items()) and all(
            B[a, perm[a]] > 0 for a in range(len(blob_ids))
        ):
            return True
    return False
