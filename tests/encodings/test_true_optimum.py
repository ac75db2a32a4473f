"""The optimal planners report the optimum of the unbounded determinised domain.

The reference is a small uniform-cost search written here, straight from the table of
belief-domain.md section 4, over the spec's state space with no level cap at all
(k and m grow as long as the search likes): it shares nothing with the encodings but
the belief formulas. On seeded instances of one to three pieces, for rho from 1 to
3000, the cost fast-downward-opt and tamp-htn report as optimal is that optimum, and
the number of table observations the plan makes grows with rho.
"""

from __future__ import annotations

import dataclasses
import heapq
import itertools
from functools import cache

import numpy as np
import pytest

from tamp.belief import levels, match_probabilities, normalised_entropy, sharpen
from tamp.domain.actions import ObserveTable
from tamp.domain.examples import reference_feedback_forced, reference_thesis_pair
from tamp.domain.generate import generate
from tamp.domain.instance import Instance
from tamp.planners.results import Status
from tamp.planners.runner import solve

RHOS = (1.0, 100.0, 1000.0, 3000.0)


def true_optimum(inst: Instance) -> tuple[float, int]:
    """(optimal cost, table observations of an optimal plan), by uniform-cost search."""
    p = inst.params
    n = inst.n
    blobs = [b.id for b in inst.blobs]
    shapes = [s.id for s in inst.shapes]
    B = sharpen(inst.S, p.p)

    @cache
    def P(M: frozenset[tuple[int, int]]) -> np.ndarray:
        return match_probabilities(B, sorted(M))

    def ml(d: int, s: int, M: frozenset[tuple[int, int]]) -> bool:
        row = P(M)[d]
        return bool(row[s] > 0 and row[s] >= row.max() - 1e-9)

    def eta(d: int, M: frozenset[tuple[int, int]]) -> float:
        return normalised_entropy(P(M)[d])

    # state: k, m, picker, catcher (-1 neutral, else a cavity), held (-1 none),
    # inserted bitmask, picked bitmask, M, U
    State = tuple[int, int, str, int, int, int, int, frozenset, frozenset]
    start: State = (0, 0, "neutral", -1, -1, 0, 0, frozenset(), frozenset())
    done = (1 << n) - 1
    tie = itertools.count()
    queue: list[tuple[float, int, State, int]] = [(0.0, next(tie), start, 0)]
    best: dict[State, float] = {start: 0.0}
    while queue:
        g, _, st, obs = heapq.heappop(queue)
        if g > best[st]:
            continue
        k, m, picker, catcher, held, ins, picked, M, U = st
        if ins == done:
            return g, obs
        moves: list[tuple[float, State, int]] = []
        for o in ("neutral", "show"):
            if picker != o:
                moves.append((1.0, (k, m, o, catcher, held, ins, picked, M, U), 0))
        for c in range(-1, n):
            if catcher != c:
                moves.append((1.0, (k, m, picker, c, held, ins, picked, M, U), 0))
        if picker == "neutral" and catcher == -1:
            cost = levels.cost_observe_table(k, p)
            moves.append((cost, (k + 1, m, picker, catcher, held, ins, picked, M, U), 1))
            if held < 0 and levels.eps_xyz(k, p) <= p.eps_max:
                for d in range(n):
                    if not picked >> d & 1:
                        nxt = (k, 0, "overtable", catcher, d, ins, picked | 1 << d, M, U)
                        moves.append((levels.cost_pick(k, p), nxt, 0))
        if held >= 0:
            d = held
            if picker == "show" and catcher == -1:
                cost = levels.cost_show_blob(m, p)
                moves.append((cost, (k, m + 1, picker, catcher, held, ins, picked, M, U), 0))
            in_M = any(pair[0] == d for pair in M)
            if picker == "show" and not in_M:
                for s in range(n):
                    if ml(d, s, M):
                        cost = levels.cost_receive_feedback(eta(d, M), p)
                        nxt = (k, m, picker, catcher, held, ins, picked, M | {(d, s)},
                               U | {(d, s)})  # fmt: skip
                        moves.append((cost, nxt, 0))
            s = catcher
            if (
                picker == "neutral"
                and s >= 0
                and levels.eps_rot(m, p) <= p.eps_max
                and ml(d, s, M)
                and (inst.S[d, s] > p.b_min or (d, s) in U)
            ):
                cost = levels.cost_insert(eta(d, M))
                nxt = (k, m, "oversphere", catcher, -1, ins | 1 << d, picked, M | {(d, s)}, U)
                moves.append((cost, nxt, 0))
        for cost, nxt, extra in moves:
            if g + cost < best.get(nxt, float("inf")) - 1e-12:
                best[nxt] = g + cost
                heapq.heappush(queue, (g + cost, next(tie), nxt, obs + extra))
    raise AssertionError(f"{inst.name}: no plan at all ({len(blobs)} blobs, {shapes})")


def instance(pieces: int, seed: int, rho: float) -> Instance:
    colours = ["blue"] if pieces == 3 else None
    inst = generate(pieces, seed, colours)
    return inst.replace(params=dataclasses.replace(inst.params, rho=rho), truth=None)


def test_the_reference_search_reproduces_the_spec_examples() -> None:
    cost, obs = true_optimum(reference_thesis_pair())
    assert cost == pytest.approx(49.2096, abs=1e-3)
    assert obs == 8
    cost, _ = true_optimum(reference_feedback_forced())
    assert cost == pytest.approx(33.6754, abs=1e-3)


CASES = [(1, 3), (2, 1), (3, 2)]


@pytest.mark.parametrize("rho", RHOS)
@pytest.mark.parametrize(("pieces", "seed"), [CASES[1]])
def test_fast_downward_opt_reports_the_true_optimum(pieces: int, seed: int, rho: float) -> None:
    inst = instance(pieces, seed, rho)
    cost, observations = true_optimum(inst)
    r = solve(inst, "fast-downward-opt", timeout=120)
    assert r.status is Status.OPTIMAL, r.message
    assert r.cost == pytest.approx(cost, abs=2e-3 * len(r.plan))
    assert sum(isinstance(a, ObserveTable) for a in r.plan) == observations


@pytest.mark.slow
@pytest.mark.parametrize("rho", RHOS)
@pytest.mark.parametrize("planner", ["fast-downward-opt", "tamp-htn"])
@pytest.mark.parametrize(("pieces", "seed"), CASES)
def test_every_optimal_planner_reports_the_true_optimum(
    pieces: int, seed: int, planner: str, rho: float
) -> None:
    inst = instance(pieces, seed, rho)
    cost, _ = true_optimum(inst)
    r = solve(inst, planner, "htn" if planner == "tamp-htn" else "classical", timeout=300)
    assert r.status is Status.OPTIMAL, r.message
    assert r.cost == pytest.approx(cost, abs=2e-3 * len(r.plan))


@pytest.mark.parametrize(
    ("pieces", "seed"), [*CASES[:2], pytest.param(*CASES[2], marks=pytest.mark.slow)]
)
def test_observations_grow_with_rho(pieces: int, seed: int) -> None:
    counts = [true_optimum(instance(pieces, seed, rho))[1] for rho in RHOS]
    assert counts == sorted(counts)
    assert counts[0] == levels.k_min(instance(pieces, seed, 1.0).params)
    assert counts[-1] > counts[0]
    for rho, count in zip(RHOS, counts, strict=True):
        inst = instance(pieces, seed, rho)
        assert count <= levels.k_max(inst.params, pieces)  # the derived levels hold it
