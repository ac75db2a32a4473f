"""The committed POMDP benchmarks rerun in part: the same decisions from the same seeds."""

from __future__ import annotations

import json
import statistics
from pathlib import Path
from typing import Any

import pytest

from tamp.bench.episodes import run_spec
from tamp.bench.pomdp import POLICY, REPLANNERS, comparison_specs, decision_timings, quantile
from tamp.planners.pomdp.config import DecisionBudget

RESULTS = Path(__file__).resolve().parents[2] / "bench" / "results"


def test_the_decision_benchmark_reruns_its_first_episode() -> None:
    data = json.loads((RESULTS / "pomdp-decisions.json").read_text())
    args = data["args"]
    committed = [d for d in data["decisions"] if d["seed"] == 0]
    timings, episodes = decision_timings(args["pieces"], [0], DecisionBudget(args["simulations"]))
    assert [(t.macro, t.simulations) for t in timings] == [
        (d["macro"], d["simulations"]) for d in committed
    ]
    seed, success, cost = episodes[0]
    assert [seed, success] == data["episodes"][0][:2] and abs(cost - data["episodes"][0][2]) < 1e-9
    # The report's table is the committed decisions' aggregate.
    report = (RESULTS / "pomdp-decisions.md").read_text()
    every = [d["wall_time_s"] for d in data["decisions"]]
    assert f"| every decision | {len(every)} | {quantile(every, 0.5):.3f} |" in report


# ----------------------------------------------------------------------------- the comparison

DECIDED = ("success", "questions", "table_observations", "shows", "replans", "plans", "actions",
           "grasp_failures", "insert_failures", "wrong_answers", "forced_failures")  # fmt: skip


def _comparison() -> list[dict[str, Any]]:
    lines = (RESULTS / "pomdp.jsonl").read_text().splitlines()
    return [r for r in map(json.loads, lines) if r["experiment"] == "comparison"]


def _table_row(text: str, planner: str) -> list[str]:
    """The cells of ``planner``'s row in the report's first table."""
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and cells[0] == planner:
            return cells
    raise AssertionError(f"no row {planner}")


def test_the_comparison_table_is_the_committed_episodes_aggregate() -> None:
    rows = _comparison()
    report = (RESULTS / "pomdp.md").read_text()
    for planner in (POLICY, *REPLANNERS):
        mine = [r["summary"] for r in rows if r["planner"] == planner]
        ok = [s for s in mine if s["success"]]
        cells = _table_row(report, planner)
        assert cells[1] == f"{len(ok)}/{len(mine)}"
        assert cells[2].startswith(f"{statistics.fmean(s['executed_cost'] for s in ok):.2f} ± ")
        assert cells[3] == f"{statistics.fmean(s['questions'] for s in mine):.2f}"


def test_the_comparison_reruns_its_first_seed_per_planner() -> None:
    rows = _comparison()
    (sims,) = {r["simulations"] for r in rows if r["planner"] == POLICY}
    for spec in comparison_specs(1, simulations=sims):
        committed = next(
            r["summary"] for r in rows if r["planner"] == spec.planner and r["seed"] == 0
        )
        fresh = run_spec(spec).summary
        assert {k: getattr(fresh, k) for k in DECIDED} == {k: committed[k] for k in DECIDED}
        assert fresh.executed_cost == pytest.approx(committed["executed_cost"], abs=1e-6)


# ----------------------------------------------------------------------------- the Drake world


def test_the_drake_table_is_the_committed_episodes_aggregate() -> None:
    """pomdp-drake.md's success column counts its run logs' episodes (tamp-htn's from
    bench/drake_world.py's log), so the report cannot drift from them."""
    from tamp.bench.episodes import EPISODES_FILE
    from tamp.bench.runlog import read_runs

    report = (RESULTS / "pomdp-drake.md").read_text()
    logs = (RESULTS / "pomdp-drake" / EPISODES_FILE, RESULTS / "drake-world" / EPISODES_FILE)
    runs = [r for log in logs for r in read_runs(log)]
    for planner in (POLICY, "fast-downward", "tamp-htn"):
        mine = [r["summary"] for r in runs if r["spec"]["planner"] == planner]
        assert len(mine) == 10
        cells = _table_row(report, planner)
        assert cells[1] == f"{sum(s['success'] for s in mine)}/{len(mine)}"
        assert cells[3] == f"{statistics.fmean(s['questions'] for s in mine):.2f}"
