"""Forced failures (thesis 4.3.4) on the live belief, and the pose-error model of the world."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from tamp import belief as bq
from tamp.belief.state import BeliefState
from tamp.domain.actions import (
    NEUTRAL,
    SHOW,
    Insert,
    ObserveTable,
    Pick,
    ReceiveFeedback,
    ShowBlob,
    cavity,
)
from tamp.domain.generate import generate
from tamp.domain.instance import dumps, from_dict, loads
from tamp.domain.observations import Outcome
from tamp.encodings.classical import encode_classical
from tamp.executive.events import ReplanEvent, ReplanReason
from tamp.executive.loop import ExecutiveConfig, run_episode
from tamp.planners.runner import solve
from tamp.worlds.abstract import AbstractWorld, FaultConfig

# Seed 1 of a red trio: lama-first never asks on its own, eq. 4.22 asks about two blobs.
RED = generate(3, 1, ["red"])


def _run(mode: str, planner: str = "fast-downward") -> tuple[object, ...]:
    encoding = "htn" if planner == "tamp-htn" else "classical"
    config = ExecutiveConfig(planner=planner, encoding=encoding, forced_failures=mode)  # type: ignore[arg-type]
    episode = run_episode(AbstractWorld(RED, 1), config)
    assert episode.summary.success, episode.summary.failure
    return episode.summary, episode.events  # type: ignore[return-value]


def test_thesis_forced_failures_make_a_cost_blind_planner_follow_eq_4_22() -> None:
    summary, events = _run("thesis")
    assert summary.decisions_as_predicted == summary.decisions >= 3  # type: ignore[attr-defined]
    assert summary.questions > 0 and summary.forced_failures > 0  # type: ignore[attr-defined]
    forced = [e for e in events if isinstance(e, ReplanEvent)]  # type: ignore[attr-defined]
    assert any(e.reason is ReplanReason.FORCED_FAILURE for e in forced)
    # ... and with the rise rule alone it never asks, against eq. 4.22 for some blob.
    rise, _ = _run("rise")
    assert rise.questions == 0  # type: ignore[attr-defined]
    assert rise.decisions_as_predicted < rise.decisions  # type: ignore[attr-defined]


def test_an_optimal_planner_needs_no_forced_failure() -> None:
    summary, _ = _run("thesis", "tamp-htn")
    assert summary.forced_failures == 0  # type: ignore[attr-defined]
    assert summary.decisions_as_predicted == summary.decisions  # type: ignore[attr-defined]


def _held(inst_json: dict[str, object]) -> BeliefState:
    """The belief of a one-blob instance, its piece held at show with m_min shows."""
    inst = from_dict(inst_json)
    p = inst.params
    belief = BeliefState.from_instance(inst)
    return replace(belief, k=8, holding="d1", picker=SHOW, m=bq.m_min(p), rotation_obs=(0.0,))


PAIR = {
    "name": "pair",
    "blobs": [{"id": "d1", "colour": "blue"}, {"id": "d2", "colour": "blue"}],
    "shapes": [{"id": "pentagon", "colour": "blue"}, {"id": "trapezium", "colour": "blue"}],
    "similarity": [[0.95, 0.65], [0.87, 0.80]],
    "params": {"p": 1},
}


def test_lessons_reach_the_planner_and_both_encodings() -> None:
    belief = _held(PAIR)
    assert belief.eta("d1") > bq.decision_threshold(belief.base.params)  # ask by eq. 4.22
    taught = belief.learn(never_ask="d1").learn(must_ask="d1")  # the latest lesson wins
    assert (taught.must_ask, taught.never_ask) == (("d1",), ())
    inst = taught.to_instance()
    assert loads(dumps(inst)).init.must_ask == ("d1",)  # the lesson survives the JSON
    # must_ask: no shape is cleared for d1 without the user's word.
    cleared = {
        str(f)
        for f, v in encode_classical(inst, "none").explicit_initial_values.items()
        if f.fluent().name == "cleared" and v.bool_constant_value()
    }
    assert not any("d1" in c for c in cleared) and any("d2" in c for c in cleared)
    insert = Insert("d1", "pentagon")
    assert "asked about first" in str(
        replace(taught, picker=NEUTRAL, catcher=cavity("pentagon")).check(insert)
    )
    # never_ask: the plan inserts without asking, even at an entropy that would ask.
    skip = belief.learn(never_ask="d1")
    r = solve(skip.to_instance(), "tamp-htn", "htn")
    assert r.status.has_plan and not any(isinstance(a, ReceiveFeedback) for a in r.plan)
    r = solve(taught.to_instance(), "fast-downward", "classical")
    assert r.status.has_plan
    firsts = [a for a in r.plan if isinstance(a, ReceiveFeedback | Insert) and a.blob == "d1"]
    assert isinstance(firsts[0], ReceiveFeedback)


def test_never_ask_is_dropped_when_b_min_forces_the_question() -> None:
    low = dict(PAIR, similarity=[[0.45, 0.30], [0.30, 0.80]])
    belief = _held(low).learn(never_ask="d1")
    assert belief.feedback_forced("d1")
    assert belief.to_instance().init.never_ask == ()


@pytest.mark.parametrize(
    ("shows", "softness"), [(4, 0.02), pytest.param(6, 0.02, marks=pytest.mark.slow)]
)
def test_pose_misses_happen_at_the_rate_the_belief_promises(shows: int, softness: float) -> None:
    """With a sharp pose model the miss rate is 1 - (1 - eps_rot(m))(1 - eps_xyz(k))."""
    inst = generate(1, 0)
    assert inst.truth is not None
    blob, shape = inst.blobs[0].id, inst.truth.blobs[0].shape
    p = inst.params
    k = bq.k_min(p)
    world = AbstractWorld(inst, 0, FaultConfig(pose_failures=True, pose_softness=softness))
    misses, trials = 0, 1500
    for trial in range(trials):
        world.seed = trial
        world.reset()
        for _ in range(k):
            world.execute(ObserveTable())
        assert world.execute(Pick(blob)).success
        for _ in range(shows):
            world.execute(ShowBlob(blob))
        out = world.execute(Insert(blob, shape))
        assert out.success or out.pose_error
        misses += not out.success
    expected = 1 - (1 - bq.eps_rot(shows, p)) * (1 - bq.eps_xyz(k, p))
    sd = math.sqrt(expected * (1 - expected) / trials)
    assert abs(misses / trials - expected) < 4 * sd + 0.01
    assert expected <= 2 * p.eps_max


def test_the_executive_replans_after_a_pose_miss_and_keeps_the_shape() -> None:
    inst = generate(2, 4, noise=0.0)
    faults = FaultConfig(perception_noise=0.0, pose_failures=True, pose_softness=1.0)
    config = ExecutiveConfig(planner="tamp-htn", encoding="htn")
    episode = run_episode(AbstractWorld(inst, 4, faults), config)
    s = episode.summary
    assert s.success, s.failure
    assert s.pose_failures > 0 and s.insert_failures == s.pose_failures
    assert ("pose-miss", s.pose_failures) in s.replan_reasons
    assert s.insert_attempts == s.pieces + s.pose_failures
    assert 0.0 < s.pose_risk / s.insert_attempts <= 2 * inst.params.eps_max


def test_the_pose_model_is_off_by_default() -> None:
    inst = generate(1, 0)
    assert inst.truth is not None
    world = AbstractWorld(inst, 0)
    world.reset()
    world.execute(ObserveTable())
    assert world.execute(Pick(inst.blobs[0].id)).success
    out = world.execute(Insert(inst.blobs[0].id, inst.truth.blobs[0].shape))
    assert out == Outcome(True)
    assert np.isfinite(world._grasp_error)
