"""The committed POMDP benchmarks rerun in part: the same decisions from the same seeds."""

from __future__ import annotations

import json
from pathlib import Path

from tamp.bench.pomdp import decision_timings, quantile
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
