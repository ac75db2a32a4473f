"""The online POMDP policy: its belief, its model, its decisions and its episodes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tamp import belief as bq
from tamp.belief.state import BeliefState
from tamp.domain.actions import ObserveTable, Pick, ReceiveFeedback, ShowBlob
from tamp.domain.generate import generate
from tamp.domain.observations import Outcome
from tamp.errors import TampError, UnsupportedError
from tamp.executive.events import PlanEvent, ReplanEvent
from tamp.executive.loop import ExecutiveConfig, run_episode
from tamp.planners.pomdp.config import DecisionBudget, ModelFaults, PomcpConfig
from tamp.planners.pomdp.model import Context, Macro, block_probabilities, root_state
from tamp.planners.pomdp.particles import identity_belief
from tamp.planners.pomdp.policy import decide, particles
from tamp.planners.registry import get_planner
from tamp.planners.runner import solve
from tamp.worlds.abstract import AbstractWorld, FaultConfig

SMALL = PomcpConfig(budget=DecisionBudget(60))


def _observed(inst_n: int, seed: int) -> tuple[BeliefState, AbstractWorld]:
    """A belief after k_min table looks, and its world."""
    inst = generate(inst_n, seed)
    world = AbstractWorld(inst, seed)
    belief = BeliefState.from_instance(world.reset())
    for _ in range(bq.k_min(inst.params)):
        belief = belief.apply(ObserveTable(), world.execute(ObserveTable()))
    return belief, world


def _held_and_shown(seed: int) -> BeliefState:
    belief, world = _observed(10, seed)
    blob = belief.base.blobs[0].id
    belief = belief.apply(Pick(blob), Outcome(True))
    for _ in range(bq.m_max(belief.base.params)):
        belief = belief.apply(ShowBlob(blob), world.execute(ShowBlob(blob)))
    return belief


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_particles_agree_with_the_gaussian_sinkhorn_belief(seed: int) -> None:
    belief = _held_and_shown(seed)
    blob = belief.holding
    assert blob is not None
    answer = belief.ml_shape(blob)
    belief = belief.apply(ReceiveFeedback(blob, answer), Outcome(True, answer=answer))
    P = np.asarray(belief.P)
    # The mixture's marginals are P(M) exactly, committed pair included ...
    exact = identity_belief(belief).pair_probabilities(len(P))
    assert np.max(np.abs(exact - P)) < 1e-9
    # ... and the particles the policy searches from agree with them pair by pair.
    ctx = Context(belief, SMALL, seed)
    drawn = particles(belief, ctx, 4000, np.random.default_rng(seed))
    counts = np.zeros_like(P)
    for s in drawn:
        counts[np.arange(len(P)), list(s.truth)] += 1
    freq = counts / len(drawn)
    assert np.all(np.abs(freq - P) <= 4 * np.sqrt(P * (1 - P) / len(drawn)) + 1e-12)
    held = belief.planning_instance.blob_index(blob)
    assert all(s.truth[held] == belief.planning_instance.shape_index(answer) for s in drawn)
    # The known part of every particle is the belief's.
    assert {(s.k, s.m, s.holding) for s in drawn} == {(belief.k, belief.m, held)}


def test_the_models_block_probabilities_are_the_beliefs() -> None:
    rng = np.random.default_rng(7)
    for n in (1, 2, 3):
        for committed in ((), ((0, n - 1),)):
            S = rng.uniform(0.05, 1.0, size=(n, n))
            S[rng.random((n, n)) < 0.2] = 0.0
            for i in range(n):  # keep a perfect matching: the diagonal
                S[i, i] = max(S[i, i], 0.3)
            if committed:
                S[0, n - 1] = max(S[0, n - 1], 0.3)
                S[n - 1, 0] = max(S[n - 1, 0], 0.3)
            want = bq.match_probabilities(bq.sharpen(S, 4.0), committed)
            got = block_probabilities(tuple(map(tuple, S)), committed, 4.0)
            assert np.allclose(got, want, atol=1e-8), (S, committed)


def test_a_decision_is_reproducible_and_its_actions_are_legal() -> None:
    belief, _ = _observed(4, 5)
    first = decide(belief, SMALL, 3)
    again = decide(belief, SMALL, 3)
    assert (first.macro, first.actions, first.value) == (again.macro, again.actions, again.value)
    assert first.simulations == 60 and math.isfinite(first.value)
    assert first.expected_cost == pytest.approx(SMALL.finish_bonus - first.value)
    assert {name for name, _, _ in first.alternatives} >= {first.macro}
    assert first.macro.startswith("pick ")  # k = k_min: every blob can be picked
    assert belief.check(first.actions[-1]) is None


def test_a_held_uncertain_piece_is_asked_about_or_inserted_by_its_most_likely_shape() -> None:
    belief = _held_and_shown(2)
    d = decide(belief, SMALL)
    blob = belief.holding
    assert d.macro.split()[:2] in (["ask", blob], ["insert", blob])
    assert d.macro.endswith(f"as {belief.ml_shape(str(blob))}")


def test_a_bad_budget_is_refused() -> None:
    for bad in (0, -1, 10**7, 2.5, True):
        with pytest.raises(TampError, match="simulations per decision"):
            DecisionBudget(simulations=bad)  # type: ignore[arg-type]
    for secs in (0.0, -1.0, math.nan, math.inf, 1e9):
        with pytest.raises(TampError, match="seconds per decision"):
            DecisionBudget(simulations=None, seconds=secs)
    with pytest.raises(TampError, match="exactly one"):
        DecisionBudget(simulations=10, seconds=1.0)
    with pytest.raises(TampError, match="wrong answer rate"):
        ModelFaults(wrong_answer_rate=2.0)


def test_the_registry_lists_an_online_policy_the_runner_refuses() -> None:
    spec = get_planner("pomcp")
    assert spec.kind == "policy" and "simulations" in spec.budget
    assert ExecutiveConfig(planner="pomcp").planning == PomcpConfig()
    with pytest.raises(UnsupportedError, match="online policy"):
        solve(generate(1, 1), "pomcp", "pomdp")
    with pytest.raises(UnsupportedError, match="cannot solve the classical"):
        solve(generate(1, 1), "pomcp", "classical")


def test_an_episode_with_faults_finishes_and_logs_every_decision() -> None:
    inst = generate(4, 11)
    faults = FaultConfig(wrong_answer_rate=0.2, grasp_failure_rate=0.2, poor_grasp_rate=0.3)
    config = ExecutiveConfig(planner="pomcp", budget=DecisionBudget(80), seed=11)
    episode = run_episode(AbstractWorld(inst, 11, faults), config)
    s = episode.summary
    assert s.success, s.failure
    assert (s.planner, s.encoding) == ("pomcp", "pomdp")
    decisions = [e for e in episode.events if isinstance(e, PlanEvent)]
    assert len(decisions) == s.plans and all(e.planner == "pomcp" for e in decisions)
    assert all(e.actions for e in decisions) and "simulations" in decisions[1].message
    assert s.replans == sum(isinstance(e, ReplanEvent) for e in episode.events)
    assert s.actions <= sum(len(e.actions) for e in decisions)  # surprises cut macros
    again = run_episode(AbstractWorld(inst, 11, faults), config).summary
    assert again.executed_cost == s.executed_cost and again.actions == s.actions


def test_an_answer_naming_a_shape_committed_to_another_blob_is_ignored() -> None:
    # A commitment can outlive its failed insertion (the Drake world's pose misses and drops
    # leave one); a simulated wrong answer naming its shape for another blob of the colour is
    # ignored, as the executive ignores it, instead of committing two blobs to one shape.
    belief = _held_and_shown(1)
    ctx = Context(belief, PomcpConfig(faults=ModelFaults(wrong_answer_rate=1.0)), 1)
    truth = identity_belief(belief).sample(ctx.np_rng, belief.planning_instance.n)
    s = root_state(belief, ctx, truth, False)
    d = s.holding
    block = ctx.blocks[ctx.block_of[d]]
    other = next(b for b in block.blobs if b != d)
    j = truth[other]  # committed rightly, its insertion missed on pose
    s = s.evolve(committed=frozenset({(other, j)}), confirmed=frozenset({(other, j)}))
    answers = set()
    for _ in range(50):
        after, obs, _ = ctx.step(s, Macro("ask", d))
        answers.add(obs.value[1])
        if obs.value[1] == j:
            assert after.committed == s.committed
        ctx.view(after, d)  # P(M) of the block is defined
    assert j in answers
    with pytest.raises(ValueError, match="not a matching"):
        block_probabilities(((1.0, 0.5), (0.5, 1.0)), ((0, 0), (1, 0)), 4.0)
