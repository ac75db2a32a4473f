"""Every registered planner on the 1- and 2-piece examples: a validated plan, or a refusal."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from tamp.domain.actions import Action
from tamp.domain.examples import example, reference_feedback_forced
from tamp.domain.instance import Instance
from tamp.encodings import classical, contexts
from tamp.encodings.contexts import BeliefGraph
from tamp.encodings.ground import GroundAction
from tamp.errors import PlannerError, UnsupportedError
from tamp.planners import runner
from tamp.planners.registry import ENCODINGS, PLANNERS, get_planner
from tamp.planners.results import PlanResult, Status
from tamp.planners.runner import solve, validate

CASES = [(planner, encoding) for planner in PLANNERS for encoding in ENCODINGS]


@pytest.mark.parametrize("name", ["p01", "p02"])
@pytest.mark.parametrize(("planner", "encoding"), CASES)
def test_every_planner_plans_or_is_refused(name: str, planner: str, encoding: str) -> None:
    inst = example(name)
    spec = get_planner(planner)
    if encoding not in spec.encodings:
        with pytest.raises(UnsupportedError, match=f"{planner} cannot solve the {encoding}"):
            solve(inst, planner, encoding)
        return
    r = solve(inst, planner, encoding, timeout=120)
    assert r.status in (Status.OPTIMAL, Status.SOLVED), (r.status, r.message)
    assert r.cost is not None and r.plan
    assert r.cost_blind == spec.cost_blind
    if spec.optimal:
        reference = solve(inst, "fast-downward-opt")
        assert r.status is Status.OPTIMAL
        assert r.cost == pytest.approx(reference.cost, abs=1e-3)


def test_unknown_planner_is_refused() -> None:
    with pytest.raises(PlannerError, match="unknown planner 'nope'"):
        solve(reference_feedback_forced(), "nope")


def test_reported_cost_is_the_validated_cost() -> None:
    inst = reference_feedback_forced()
    r = solve(inst, "pyperplan")  # cost-blind: gets no metric, cost still validated
    assert r.cost_blind and r.status is Status.SOLVED
    ok, cost, _ = validate(inst, r.encoded_plan)
    assert ok and cost == pytest.approx(r.cost)
    assert all(isinstance(a, GroundAction) for a in r.encoded_plan)


def test_a_plan_is_typed_and_its_json_reads_back_the_same() -> None:
    r = solve(reference_feedback_forced(), "fast-downward")
    assert r.status.has_plan and all(isinstance(a, Action) for a in r.plan)
    data = json.loads(json.dumps(r.to_json()))
    assert all(isinstance(a, str) for a in data["plan"])
    assert PlanResult.from_json(data) == r


def test_a_hanging_planner_is_killed_at_the_hard_limit() -> None:
    # tamer ignores UP's timeout; the runner kills its process group instead.
    inst = example("p10")
    r = solve(inst, "tamer", timeout=1.0)
    assert r.status in (Status.TIMEOUT, Status.SOLVED)
    assert r.wall_time_s < 1.0 + 10.0


@pytest.mark.parametrize(
    ("planner", "encoding"), [("fast-downward", "classical"), ("tamp-htn", "htn")]
)
def test_the_belief_graph_is_computed_once_per_solve(
    planner: str, encoding: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # A spy on the real function, in the parent and the forked child alike: each call
    # appends a line to a file both processes see.
    calls = tmp_path / "calls"
    real = contexts.belief_graph

    def counted(inst: Instance) -> BeliefGraph:
        with calls.open("a") as f:
            f.write(f"{os.getpid()}\n")
        return real(inst)

    monkeypatch.setattr(runner, "belief_graph", counted)
    monkeypatch.setattr(classical, "belief_graph", counted)
    r = solve(reference_feedback_forced(), planner, encoding)
    assert r.status.has_plan and r.cost is not None
    assert calls.read_text().splitlines() == [str(os.getpid())]  # once, here
