"""Interleaved planning and execution in the abstract world, with fast-downward (lama)."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from tamp.belief.state import BeliefState
from tamp.domain.actions import SHOW, Action, Insert, Pick, ReceiveFeedback, ShowBlob
from tamp.domain.generate import generate
from tamp.domain.instance import Instance, from_dict
from tamp.domain.observations import Outcome
from tamp.domain.params import Params
from tamp.executive.events import ActionEvent, OutcomeEvent, PlanEvent, ReplanEvent, ReplanReason
from tamp.executive.loop import (
    ExecutiveConfig,
    Replanning,
    _entropy_rose,
    _inconsistent,
    run_episode,
    solve_with,
)
from tamp.executive.timeline import format_summary, format_timeline
from tamp.planners.results import PlanResult, Status
from tamp.worlds.abstract import AbstractWorld, FaultConfig

NO_NOISE = FaultConfig(perception_noise=0.0)


class ScriptedWorld(AbstractWorld):
    """An abstract world that also misses the first ``misses`` picks and lies once."""

    def __init__(
        self, instance: Instance, seed: int = 0, config: FaultConfig | None = None,
        misses: int = 0, lie: bool = False,
    ) -> None:  # fmt: skip
        super().__init__(instance, seed, config)
        self.misses, self.lie = misses, lie

    def execute(self, action: Action) -> Outcome:
        if isinstance(action, Pick) and self.misses > 0:
            self.misses -= 1
            return Outcome(False, message="scripted miss")
        if isinstance(action, ReceiveFeedback) and self.lie:
            self.lie = False
            assert self.instance.truth is not None
            true = self.instance.truth.shape_of(action.blob)
            colour = self.instance.blobs[self.instance.blob_index(action.blob)].colour
            wrong = [
                s.id
                for s in self.instance.shapes
                if s.colour == colour and s.id not in (true, action.shape)
            ]
            return Outcome(True, answer=wrong[0], wrong_answer=True)  # it knows the truth
        return super().execute(action)


def _replans(episode_events: tuple[object, ...]) -> list[ReplanEvent]:
    return [e for e in episode_events if isinstance(e, ReplanEvent)]


def test_no_noise_and_a_perfect_user_execute_exactly_the_first_plan() -> None:
    inst = generate(4, 3, noise=0.0)
    episode = run_episode(AbstractWorld(inst, 3, NO_NOISE))
    s = episode.summary
    assert s.success and s.replans == 0 and s.plans == 1
    (plan,) = [e for e in episode.events if isinstance(e, PlanEvent)]
    executed = tuple(e.action for e in episode.events if isinstance(e, ActionEvent))
    assert executed == plan.actions
    assert plan.cost is not None and s.executed_cost == pytest.approx(plan.cost, abs=1e-4)
    assert s.table_observations >= 8 and s.shows >= 4 * 4
    assert "success" in format_summary(s) and "plan 1" in format_timeline(episode)
    log = json.loads(json.dumps(episode.to_json()))
    assert {e["kind"] for e in log["events"]} >= {"plan", "action", "observation", "outcome"}


def test_a_wrong_answer_triggers_a_replan_that_still_finishes() -> None:
    # b_min = 1: every insertion needs the user's confirmation.
    inst = generate(3, 2, colours=["blue"], params=Params(b_min=1.0))
    episode = run_episode(ScriptedWorld(inst, 2, lie=True))
    s = episode.summary
    assert s.success, s.failure
    reasons = [r.reason for r in _replans(episode.events)]
    assert ReplanReason.WRONG_GUESS in reasons and ReplanReason.INSERT_FAILED in reasons
    assert s.wrong_answers == 1 and s.insert_failures == 1 and s.questions >= 4


def test_a_grasp_failure_is_retried() -> None:
    inst = generate(2, 5)
    episode = run_episode(ScriptedWorld(inst, 5, misses=1))
    s = episode.summary
    assert s.success and s.grasp_failures == 1 and s.replans == 1
    (replan,) = _replans(episode.events)
    assert replan.reason is ReplanReason.GRASP_FAILED
    picks = [
        e for e in episode.events if isinstance(e, OutcomeEvent) and isinstance(e.action, Pick)
    ]
    assert [p.success for p in picks][:2] == [False, True]


def test_a_show_similarity_below_b_min_leads_to_a_question() -> None:
    inst = generate(1, 4, noise=0.0)
    faults = FaultConfig(perception_noise=0.0, poor_grasp_rate=1.0, poor_grasp_factor=(0.4, 0.4))
    episode = run_episode(AbstractWorld(inst, 4, faults))
    s = episode.summary
    assert s.success and s.questions == 1
    (replan,) = _replans(episode.events)
    assert replan.reason is ReplanReason.PRECONDITION and "b_min" in replan.detail


def test_the_replanning_budget_ends_the_episode() -> None:
    inst = generate(1, 1)
    config = ExecutiveConfig(max_replans=2)
    episode = run_episode(ScriptedWorld(inst, 1, misses=100), config)
    s = episode.summary
    assert not s.success and "budget" in s.failure and s.plans == 3 and s.replans == 2


def test_a_planning_failure_fails_the_episode_cleanly() -> None:
    def unsolvable(inst: Instance, c: Replanning) -> PlanResult:
        return PlanResult(
            Status.UNSOLVABLE, c.planner, c.encoding, (), (), None, 0.1, None, "", False, "no"
        )

    inst = generate(1, 1)
    episode = run_episode(AbstractWorld(inst, 1), solve_fn=unsolvable)
    assert not episode.summary.success and "unsolvable" in episode.summary.failure
    (plan,) = [e for e in episode.events if isinstance(e, PlanEvent)]
    # The logged instance reproduces the call, and carries no truth.
    assert plan.instance == inst.replace(truth=None)
    logged = episode.to_json()["events"][0]["instance"]
    assert "truth" not in logged and from_dict(logged) == plan.instance


def test_direct_insertion_is_refused_when_entropy_rose_past_the_threshold() -> None:
    inst = from_dict(
        {
            "name": "yellow-pair",
            "blobs": [{"id": "d1", "colour": "yellow"}, {"id": "d2", "colour": "yellow"}],
            "shapes": [
                {"id": "cross", "colour": "yellow"},
                {"id": "circular_sector", "colour": "yellow"},
            ],
            "similarity": [[0.95, 0.3], [0.9, 0.9]],
        }
    )
    planned = replace(BeliefState.from_instance(inst), holding="d1", picker=SHOW)
    now = planned.apply(
        ShowBlob("d1"),
        Outcome(True, similarity=(("cross", 0.9), ("circular_sector", 0.9))),
    )
    insert = Insert("d1", "cross")
    assert planned.eta("d1") < 0.75 <= now.eta("d1")
    assert "rose" in (_entropy_rose(insert, now, planned) or "")
    assert _entropy_rose(insert, now, now) is None  # the replanner saw it: obeyed


def test_a_timed_out_planner_hands_over_its_best_plan() -> None:
    def timed_out(inst: Instance, c: Replanning) -> PlanResult:
        return replace(solve_with(inst, c), status=Status.TIMEOUT)

    inst = generate(1, 2)
    episode = run_episode(AbstractWorld(inst, 2), solve_fn=timed_out)
    assert episode.summary.success
    (plan,) = [e for e in episode.events if isinstance(e, PlanEvent)]
    assert plan.status == "timeout" and plan.message == "(best plan so far)"


def test_no_planning_instance_carries_the_truth() -> None:
    seen: list[Instance] = []

    def recording(inst: Instance, c: Replanning) -> PlanResult:
        seen.append(inst)
        return solve_with(inst, c)

    inst = generate(2, 5)
    assert inst.truth is not None
    episode = run_episode(ScriptedWorld(inst, 5, misses=1), solve_fn=recording)
    assert episode.summary.success and len(seen) == episode.summary.plans == 2
    assert all(planned.truth is None for planned in seen)


class RotationMissWorld(AbstractWorld):
    """Says every insertion that fitted went in with its rotation estimate off."""

    def execute(self, action: Action) -> Outcome:
        out = super().execute(action)
        return replace(out, rotation_miss=out.success) if isinstance(action, Insert) else out


def test_the_summary_counts_the_worlds_diagnostics() -> None:
    inst = generate(3, 2, noise=0.0)
    s = run_episode(RotationMissWorld(inst, 2, NO_NOISE)).summary
    assert s.success and s.rotation_misses == inst.n and s.wrong_answers == 0
    assert run_episode(AbstractWorld(inst, 2, NO_NOISE)).summary.rotation_misses < inst.n


def test_the_executive_hands_its_planner_a_typed_configuration() -> None:
    seen: list[Replanning] = []

    def recording(inst: Instance, c: Replanning) -> PlanResult:
        seen.append(c)
        return solve_with(inst, c)

    config = ExecutiveConfig(planner="fast-downward", timeout_s=30.0, memory_mb=2048)
    assert config.planning == Replanning("fast-downward", "classical", 30.0, 2048)
    assert run_episode(AbstractWorld(generate(1, 3), 3), config, recording).summary.success
    assert seen == [config.planning]


def test_an_answer_naming_a_cavity_the_blob_failed_to_enter_is_ignored() -> None:
    inst = generate(3, 2, colours=["blue"])
    a, b = inst.shapes[0].id, inst.shapes[1].id
    held = replace(BeliefState.from_instance(inst), holding="d1", picker=SHOW)
    jammed = held.apply(Insert("d1", a), Outcome(False))  # a is ruled out for d1
    told = jammed.apply(ReceiveFeedback("d1", b), Outcome(True, answer=a))
    assert "already failed to go into the" in str(_inconsistent(jammed, told, "d1", a))
    fine = jammed.apply(ReceiveFeedback("d1", b), Outcome(True, answer=b))
    assert _inconsistent(jammed, fine, "d1", b) is None
