"""The determinised domain's consequences (docs/domain.md section 4), with optimal planners."""

from __future__ import annotations

from itertools import permutations

import numpy as np
import pytest

from tamp.belief import k_min, m_min, match_probabilities, normalised_entropy, sharpen
from tamp.domain.actions import SHOW, AssumePose, Insert, Robot, cavity
from tamp.domain.examples import reference_feedback_forced, reference_thesis_pair
from tamp.domain.instance import Instance, from_dict
from tamp.domain.params import Params
from tamp.encodings.classical import encode_classical
from tamp.encodings.contexts import belief_graph
from tamp.encodings.ground import GroundAction, to_domain
from tamp.encodings.htn import encode_htn
from tamp.errors import TampError
from tamp.planners.results import Status
from tamp.planners.runner import solve, validate


def _block(S: list[list[float]], **params: object) -> Instance:
    """Blue blobs d1.. with the first len(S) blue shapes."""
    shapes = ["pentagon", "trapezium", "trapezoid"][: len(S)]
    return from_dict(
        {
            "name": "block",
            "blobs": [{"id": f"d{i + 1}", "colour": "blue"} for i in range(len(S))],
            "shapes": [{"id": s, "colour": "blue"} for s in shapes],
            "similarity": S,
            "params": params,
        }
    )


def _plan(inst: Instance, planner: str = "fast-downward-opt") -> list[str]:
    r = solve(inst, planner, "htn" if planner in ("aries-opt", "tamp-htn") else "classical")
    assert r.status is Status.OPTIMAL, r.message
    return [str(a) for a in r.plan]


@pytest.mark.parametrize("planner", ["fast-downward-opt", "symk-opt"])
@pytest.mark.parametrize(
    ("make", "expected"),
    [(reference_feedback_forced, 33.6754), (reference_thesis_pair, 49.2096)],
)
def test_reference_optimal_costs(planner: str, make: object, expected: float) -> None:
    r = solve(make(), planner)  # type: ignore[operator]
    assert r.status is Status.OPTIMAL
    assert r.cost == pytest.approx(expected, abs=1e-3)


def test_aries_opt_on_the_htn_matches_the_reference() -> None:
    r = solve(reference_feedback_forced(), "aries-opt", "htn", timeout=60)
    assert r.status is Status.OPTIMAL
    assert r.cost == pytest.approx(33.6754, abs=1e-3)


def test_feedback_decision_flips_at_the_threshold() -> None:
    # A symmetric pair: both blobs have eta = H(0.75, 0.25) = 0.811 at the start, and
    # once the first is inserted the second is certain, so only the first decides.
    S = [[0.9, 0.3], [0.3, 0.9]]
    P = match_probabilities(sharpen(np.array(S), 1.0))
    eta = normalised_entropy(P[0])
    zeta_star = 2 * eta - 1  # where eta = (1 + zeta) / 2
    for zeta in (0.0, 0.3, zeta_star - 0.05, zeta_star + 0.05, 0.9, 1.0):
        plan = _plan(_block(S, p=1, zeta=zeta))
        asks = sum(a.startswith("receive_feedback") for a in plan)
        assert asks == (1 if eta > (1 + zeta) / 2 else 0), (zeta, eta)


def test_b_min_forces_feedback() -> None:
    forced = _plan(reference_feedback_forced())
    assert any(a.startswith("receive_feedback(d1, triangle)") for a in forced)
    relaxed = _plan(reference_feedback_forced().replace(params=Params(b_min=0.4)))
    assert not any(a.startswith("receive_feedback") for a in relaxed)


def test_k_min_table_and_m_min_show_observations() -> None:
    inst = reference_thesis_pair()
    plan = _plan(inst)
    first_pick = next(i for i, a in enumerate(plan) if a.startswith("pick"))
    assert plan[:first_pick].count("observe_table") >= k_min(inst.params)
    shows = 0
    for a in plan:
        if a.startswith("show_blob"):
            shows += 1
        if a.startswith("insert("):
            assert shows >= m_min(inst.params)
            shows = 0


def test_large_rho_buys_an_extra_table_observation() -> None:
    base = reference_feedback_forced()
    observations = _plan(base).count("observe_table")
    assert observations == k_min(base.params)
    costly = _plan(base.replace(params=Params(rho=1000.0))).count("observe_table")
    assert costly > observations


def _order_cost(B: np.ndarray, order: tuple[int, ...]) -> float:
    """Sum of insert costs 1 + eta when blobs go in ``order``, each to its ML shape."""
    committed: list[tuple[int, int]] = []
    total = 0.0
    for i in order:
        P = match_probabilities(B, committed)
        total += 1 + normalised_entropy(P[i])
        committed.append((i, int(np.argmax(P[i]))))
    return total


def test_insertion_order_within_a_block_follows_the_entropy() -> None:
    # With zeta = 1 asking never pays, so the cost of an order is the sum of 1 + eta
    # over the insertions, each eta taken after the earlier commitments.
    S = [[0.9, 0.85, 0.6], [0.8, 0.9, 0.6], [0.6, 0.6, 0.99]]
    inst = _block(S, zeta=1.0)
    B = sharpen(inst.S, inst.params.p)
    costs = {order: _order_cost(B, order) for order in permutations(range(3))}
    assert max(costs.values()) - min(costs.values()) > 0.05  # the order is a real decision
    inserts = [a for a in _plan(inst) if a.startswith("insert(")]
    order = tuple(int(a[len("insert(d")]) - 1 for a in inserts)
    assert costs[order] == pytest.approx(min(costs.values()), abs=1e-6)


def test_ml_guess_only_answers_the_most_likely_shape() -> None:
    inst = reference_thesis_pair()
    graph = belief_graph(inst)
    assert all(t.insertable for t in graph.steps if t.askable)
    graph_any = belief_graph(inst.replace(params=Params(p=1, feedback_guess="any")))
    assert any(t.askable and not t.insertable for t in graph_any.steps)


def test_feedback_guess_any_is_never_dearer() -> None:
    inst = reference_thesis_pair()
    ml = solve(inst, "fast-downward-opt")
    anyg = solve(inst.replace(params=Params(p=1, feedback_guess="any")), "fast-downward-opt")
    assert ml.cost is not None and anyg.cost is not None
    assert anyg.cost <= ml.cost + 1e-9


def test_mid_episode_start_holding_a_committed_blob() -> None:
    inst = reference_thesis_pair().replace(
        init=reference_thesis_pair().init.__class__(
            table_observations=8,
            rotation_observations=4,
            picker=SHOW,
            holding="d1",
            committed=(("d1", "pentagon"),),
            confirmed=(("d1", "pentagon"),),
        )
    )
    plan = _plan(inst)
    assert "observe_table" not in plan
    assert plan[0] == "assume_pose(picker, neutral)" or plan[0].startswith("assume_pose(catcher")
    assert "insert(d1, pentagon)" in plan


def test_htn_plans_are_classical_plans() -> None:
    inst = reference_thesis_pair()
    r = solve(inst, "aries", "htn", timeout=60)
    assert r.status.has_plan
    ok, cost, _ = validate(inst, r.encoded_plan)
    assert ok and cost == pytest.approx(r.cost)


def test_invalid_plans_are_rejected() -> None:
    inst = reference_feedback_forced()
    ok, cost, reason = validate(inst, (GroundAction("pick", ("d1", "k0")),))
    assert not ok and cost is None and "pick" in reason


def test_no_facts_for_impossible_contexts() -> None:
    # One blob per colour: each block has exactly one context before and one after.
    inst = from_dict(
        {
            "name": "per-colour",
            "blobs": [{"id": "a", "colour": "red"}, {"id": "b", "colour": "green"}],
            "shapes": [{"id": "star5", "colour": "red"}, {"id": "hexagon", "colour": "green"}],
            "similarity": [[0.9, 0.0], [0.0, 0.9]],
        }
    )
    graph = belief_graph(inst)
    assert len(graph.contexts) == 4 and len(graph.steps) == 2
    problem = encode_classical(inst)
    explicit = problem.explicit_initial_values
    assert all(v.bool_constant_value() for k, v in explicit.items() if v.is_bool_constant())


def test_both_encodings_share_the_primitives() -> None:
    inst = reference_thesis_pair()
    classical = {a.name for a in encode_classical(inst).actions}
    htn = {a.name for a in encode_htn(inst).actions}
    assert classical == htn
    turn = to_domain(GroundAction("assume_pose", ("catcher", "neutral", "cavity_star5")))
    assert turn == AssumePose(Robot.CATCHER, cavity("star5"))
    assert turn.args == ("catcher", "cavity:star5")
    assert to_domain(GroundAction("insert_committed", ("d1", "star5", "c0", "c1"))) == Insert(
        "d1", "star5"
    )
    with pytest.raises(TampError, match="not an action"):
        to_domain(GroundAction("fly", ("d1",)))
