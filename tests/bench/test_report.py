"""Reports: IPC scores, cross-checks and the files written (on synthetic records, no planner)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import pytest

from tamp.bench import report
from tamp.bench.analysis import (
    best_known,
    disagreements,
    per_size,
    quality_score,
    runs_of,
    summaries,
    time_score,
)
from tamp.bench.experiment import algorithm_name, run_id

MANIFEST = {
    "suite": "synthetic.yaml",
    "name": "synthetic",
    "planners": ["fast-downward", "fast-downward-opt", "pyperplan", "aries"],
    "encodings": ["classical"],
    "timeout": 10.0,
    "memory_mb": None,
}


def rec(planner: str, problem: str, status: str, cost: float | None, t: float) -> dict[str, Any]:
    pieces = int(problem[1:3])
    return {
        "run_id": run_id(planner, "classical", problem),
        "algorithm": algorithm_name(planner, "classical"),
        "planner": planner,
        "encoding": "classical",
        "domain": "shape-sorter",
        "problem": problem,
        "pieces": pieces,
        "colours": "all",
        "seed": 1,
        "timeout": 10.0,
        "memory_mb": None,
        "status": status,
        "cost": cost,
        "plan_length": 3 if status in ("optimal", "solved") else None,
        "wall_time_s": t,
        "engine_time_s": None,
        "engine_status": status.upper(),
        "cost_blind": planner == "pyperplan",
        "message": "" if cost is not None else "engine said: no luck\nlast line",
    }


RECORDS = [
    rec("fast-downward", "n01-all-s1", "solved", 12.0, 0.5),
    rec("fast-downward-opt", "n01-all-s1", "optimal", 10.0, 5.0),
    rec("pyperplan", "n01-all-s1", "solved", 10.0, 20.0),  # past the limit: time score 0
    rec("fast-downward", "n02-all-s1", "solved", 21.0, 2.0),
    rec("fast-downward-opt", "n02-all-s1", "optimal", 20.0, 3.0),
    rec("pyperplan", "n02-all-s1", "timeout", None, 15.0),
]


def test_time_score() -> None:
    assert time_score(0.3, 60) == 1.0
    assert time_score(1.0, 60) == 1.0
    assert time_score(60.0, 60) == pytest.approx(0.0)
    assert time_score(61.0, 60) == 0.0
    assert time_score(0.3, 60, solved=False) == 0.0
    assert time_score(10.0, 100) == pytest.approx(0.5)


def test_quality_and_coverage() -> None:
    runs = runs_of(RECORDS)
    best = best_known(runs)
    assert best == {"n01-all-s1": 10.0, "n02-all-s1": 20.0}
    by_algo = {s.algorithm: s for s in summaries(runs)}
    fd = by_algo["fast-downward:classical"]
    assert fd.solved == 2
    assert fd.quality == pytest.approx(10 / 12 + 20 / 21)
    assert fd.time_score == pytest.approx(1.0 + 1 - math.log(2) / math.log(10))
    pp = by_algo["pyperplan:classical"]
    assert pp.solved == 1 and pp.quality == pytest.approx(1.0) and pp.time_score == 0.0
    assert pp.statuses == {"solved": 1, "timeout": 1}
    assert quality_score(runs[-1], best) == 0.0
    cells = per_size(runs)
    assert cells[2]["pyperplan:classical"].solved == 0
    assert cells[2]["fast-downward-opt:classical"].median_cost == 20.0


def test_no_disagreement_on_consistent_runs() -> None:
    assert disagreements(runs_of(RECORDS)) == []


def test_unsolvable_against_a_valid_plan_is_flagged() -> None:
    runs = runs_of([*RECORDS, rec("symk", "n02-all-s1", "unsolvable", None, 1.0)])
    (d,) = disagreements(runs)
    assert d.kind == "unsolvable-but-solved" and d.algorithm == "symk:classical"
    assert d.problem == "n02-all-s1" and "20" in d.detail


def test_a_dearer_optimal_plan_is_flagged_beyond_the_tolerance() -> None:
    near = rec("symk", "n02-all-s1", "optimal", 20.0 * (1 + 1e-7), 1.0)
    assert disagreements(runs_of([*RECORDS, near])) == []
    dear = rec("symk", "n02-all-s1", "optimal", 20.5, 1.0)
    (d,) = disagreements(runs_of([*RECORDS, dear]))
    assert d.kind == "optimal-not-optimal" and d.other == "fast-downward-opt:classical"


def test_report_files(tmp_path: Path) -> None:
    records = [*RECORDS, rec("symk", "n02-all-s1", "unsolvable", None, 1.0)]
    manifest = {**MANIFEST, "planners": [*MANIFEST["planners"], "symk"]}
    skipped = [("aries", "classical", "takes only htn")]
    rep = report.write_all(records, manifest, tmp_path, skipped, ("pyperplan", "fast-downward"))
    for name in ("report.md", "report.html", "results.csv", "properties", "properties.json"):
        assert (tmp_path / name).stat().st_size > 0, name
    for png in ("cactus", "time_vs_pieces", "cost_ratio", "scatter"):
        assert (tmp_path / f"{png}.png").read_bytes()[:4] == b"\x89PNG"
    md = (tmp_path / "report.md").read_text()
    assert "DISAGREEMENT (unsolvable-but-solved) on n02-all-s1" in md
    assert "| aries | aries | unsupported (not run) | yes (not chosen) |" in md
    assert "![cactus](cactus.png)" in md
    assert "IPC quality" in md and "Median wall time" in md
    html = (tmp_path / "report.html").read_text()
    assert "<table>" in html and 'src="scatter.png"' in html and "DISAGREEMENT" in html
    assert rep.checks and "fast-downward:classical" in report.headline_text(rep)

    rows = list(csv.DictReader((tmp_path / "results.csv").open()))
    assert len(rows) == len(records)
    assert {r["status"] for r in rows} >= {"solved", "optimal", "timeout", "unsolvable"}
    assert float(rows[0]["quality_score"]) == pytest.approx(10 / 12)

    props = json.loads((tmp_path / "properties").read_text())
    assert props == json.loads((tmp_path / "properties.json").read_text())
    key = "fast-downward-opt:classical-shape-sorter-n01-all-s1"
    p = props[key]
    assert p["id"] == ["fast-downward-opt:classical", "shape-sorter", "n01-all-s1"]
    assert key == "-".join(p["id"])  # Lab's run id
    assert (p["algorithm"], p["domain"], p["problem"]) == tuple(p["id"])
    assert p["coverage"] == 1 and p["cost"] == 10.0 and p["total_time"] == 5.0
    assert p["error"] == "success"
    timed_out = props["pyperplan:classical-shape-sorter-n02-all-s1"]
    assert timed_out["coverage"] == 0 and "cost" not in timed_out
    assert timed_out["error"] == "search-out-of-time"
    assert props["symk:classical-shape-sorter-n02-all-s1"]["error"] == "search-unsolvable"


def test_report_of_nothing(tmp_path: Path) -> None:
    rep = report.write_all([], MANIFEST, tmp_path)
    assert "no planner contradicts" in (tmp_path / "report.md").read_text()
    assert report.headline_text(rep).startswith("algorithm")


def test_markdown_tables_spreads_and_written_reports(tmp_path: Path) -> None:
    """The pieces the bench/ scripts build their reports from."""
    assert report.markdown_table(("a", "b"), [("1", "x|y"), ("2", "")]) == [
        "| a | b |",
        "|---|---|",
        "| 1 | x\\|y |",
        "| 2 |  |",
    ]
    assert report.spread([]) == ("-", "-", "-")
    # median, 90th percentile (linear interpolation) and maximum, scaled
    assert report.spread([0.001, 0.002, 0.003, 0.010], scale=1000) == ("2.5", "7.9", "10.0")
    path = tmp_path / "deep" / "report.md"
    text = report.write_markdown(path, ["# Title", "", "body"])
    assert text == "# Title\n\nbody\n" == path.read_text()
