"""Each committed result under bench/results/ still matches a rerun of one small part of it.

Times are never compared (they depend on the machine); everything the code decides is:
statuses, costs, counts. A failure here means the result is stale: rerun its script.
"""

from __future__ import annotations

import json
import re
import statistics
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

from tamp.bench import benchmarks
from tamp.bench.episode_report import stats_table, summarise
from tamp.bench.episodes import evaluate, run_spec
from tamp.bench.experiment import Settings, plan_runs, run_job
from tamp.bench.suite import Suite, load_suite
from tamp.domain.examples import example
from tamp.domain.generate import generate
from tamp.planners.registry import Encoding
from tamp.planners.results import Status

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "bench" / "results"
TIMES = ("planning s", "wall s")


def _cells(table_line: str) -> list[str]:
    return [c.strip() for c in table_line.strip().strip("|").split("|")]


def _row(text: str, *keys: str) -> dict[str, str]:
    """The row of the first Markdown table in ``text`` whose first cells are ``keys``."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.startswith("|") and i + 1 < len(lines) and lines[i + 1].startswith("|---"):
            head = _cells(line)
            for row in lines[i + 2 :]:
                if not row.startswith("|"):
                    break
                cells = _cells(row)
                if tuple(cells[: len(keys)]) == keys:
                    return dict(zip(head, cells, strict=True))
    raise AssertionError(f"no row {keys} in the committed table")


def _untimed(row: dict[str, str]) -> dict[str, str]:
    return {k: v for k, v in row.items() if k not in TIMES}


def test_chapter6_row_reruns() -> None:
    text = (RESULTS / "chapter6.md").read_text()
    episodes = int(re.search(r"--episodes (\d+)", text).group(1))  # type: ignore[union-attr]
    (setting,) = [
        s for s in benchmarks.chapter6_settings("fast-downward", "tamp-htn")
        if s.experiment == "1. one piece, b_min = 1"
    ]  # fmt: skip
    specs = [
        s for s in benchmarks.chapter6_specs(setting, episodes, 60.0) if s.planner == "tamp-htn"
    ]
    table = stats_table(summarise(evaluate(specs, progress=False)), with_experiment=True)
    fresh = _row(table, setting.experiment, "tamp-htn (htn)")
    committed = _row(text, setting.experiment, "tamp-htn (htn)")
    assert _untimed(fresh) == _untimed(committed)


def test_ten_piece_evaluation_reruns_its_first_episode_per_planner() -> None:
    rows = [json.loads(x) for x in (RESULTS / "evaluate-10pieces.jsonl").read_text().splitlines()]
    # The Markdown table is the aggregate of the committed episodes.
    committed = (RESULTS / "evaluate-10pieces.md").read_text()
    for planner in benchmarks.TEN_PIECE_PLANNERS:
        mine = [r["summary"] for r in rows if r["spec"]["planner"] == planner]
        row = _row(committed, next(r["spec"]["planner"] for r in rows if r["spec"]["planner"]
                                   == planner) + f" ({mine[0]['encoding']})")  # fmt: skip
        assert row["episodes"] == str(len(mine))
        costs = [s["executed_cost"] for s in mine if s["success"]]
        assert row["mean cost (sd)"].startswith(f"{statistics.fmean(costs):.2f} (")
        assert row["questions"] == f"{statistics.fmean(s['questions'] for s in mine):.2f}"
    # One episode of each planner, rerun.
    for planner in benchmarks.TEN_PIECE_PLANNERS:
        spec = next(s for s in benchmarks.ten_piece_specs(1, 60.0) if s.planner == planner)
        committed_summary = next(
            r["summary"] for r in rows if r["spec"]["planner"] == planner and r["spec"]["seed"] == 0
        )
        fresh = run_spec(spec).summary
        for key in ("success", "questions", "table_observations", "shows", "replans",
                    "insert_failures", "pose_failures", "forced_failures", "decisions",
                    "decisions_as_predicted"):  # fmt: skip
            assert getattr(fresh, key) == committed_summary[key], key
        assert fresh.executed_cost == pytest.approx(committed_summary["executed_cost"], abs=1e-6)


def _rerun(suite: Suite, planner: str, encoding: Encoding) -> list[dict[str, Any]]:
    """The records of ``planner`` on every point of a bench script's suite, through the
    harness the script runs them with (``tamp.bench.experiment``)."""
    settings = Settings(suite=suite, planners=(planner,), encodings=(encoding,),
                        timeout=suite.timeout, memory_mb=None, outdir=ROOT / "unused")  # fmt: skip
    return [run_job(job) for job in plan_runs(settings).jobs]


def test_planners_table_cell_reruns() -> None:
    row = _row((RESULTS / "planners.md").read_text(), "fast-downward-opt", "classical")
    suite = benchmarks.planners_suite(60.0)
    first = suite.points[0]  # p01: the script's suite holds the shipped examples
    assert first.instance().replace(name="p01") == example("p01").replace(name="p01")
    (r,) = _rerun(replace(suite, points=(first,)), "fast-downward-opt", "classical")
    assert row["p01"].startswith(f"{r['status']} {r['cost']:.3f} (")


def test_htn_engine_row_reruns() -> None:
    text = (RESULTS / "htn-engine.md").read_text()
    row = _row(text, "1", "tamp-htn")
    seeds = int(re.search(r"(\d+) seeds per size", text).group(1))  # type: ignore[union-attr]
    suite = benchmarks.htn_engine_suite([1], seeds, 20.0)
    assert [p.instance().S.tolist() for p in suite.points] == [
        generate(1, 100 + s).S.tolist() for s in range(seeds)
    ]  # size n, seed s -> generate(n, 100 + s)
    results = _rerun(suite, "tamp-htn", "htn")
    solved = [r for r in results if Status(r["status"]).has_plan]
    assert row["solved"] == f"{len(solved)}/{len(results)}"
    assert row["cost"] == f"{statistics.median(r['cost'] for r in solved):.2f}"


def test_aries_suite_row_reruns() -> None:
    row = _row((RESULTS / "aries-opt.md").read_text(), "gen-n1-s1000")
    suite = benchmarks.aries_suite(1, 60.0)
    assert suite.points[0].instance().S.tolist() == generate(1, 1000).S.tolist()
    (r,) = _rerun(suite, "fast-downward-opt", "classical")
    assert row["fd-opt cost"] == f"{r['cost']:.4f}"


def test_standard_comparison_reruns_its_two_piece_instance_of_seed_1() -> None:
    committed = {}
    for line in (RESULTS / "standard" / "runs.jsonl").read_text().splitlines():
        r = json.loads(line)
        committed[r["algorithm"], r["problem"]] = r
    suite = load_suite(ROOT / "bench" / "suites" / "standard.yaml")
    point = next(p for p in suite.points if (p.pieces, p.seed) == (2, 1))
    suite = replace(suite, points=(point,))
    settings = Settings(suite=suite, planners=suite.planners, encodings=suite.encodings,
                        timeout=suite.timeout, memory_mb=None, outdir=ROOT / "unused")  # fmt: skip
    fresh = [run_job(job) for job in plan_runs(settings).jobs]
    assert len(fresh) == len(suite.planners)  # each planner on the one encoding it takes
    for r in fresh:
        old = committed[r["algorithm"], r["problem"]]
        assert (r["status"], r["plan_length"]) == (old["status"], old["plan_length"]), r[
            "algorithm"
        ]
        assert r["cost"] == pytest.approx(old["cost"], abs=1e-6), r["algorithm"]
