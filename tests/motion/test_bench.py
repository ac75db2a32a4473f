"""bench/results/motion.md cannot go stale: the first cycles of the benchmark, rerun, give
the committed per-cycle rows (piece, methods, total duration), and the summary's
structure and headline figures match the rows below it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tamp.motion import benchmark as bench

RERUN = 1


def committed_rows(text: str) -> dict[int, list[str]]:
    rows = {}
    for line in text.split("## Per cycle", 1)[1].splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 8 and cells[0].isdigit():
            rows[int(cells[0])] = cells
    return rows


def test_the_committed_summary_is_consistent(repo: Path) -> None:
    text = (repo / "bench" / "results" / "motion.md").read_text()
    for heading in ("## Success rates and times", "## Durations", "## Per cycle"):
        assert heading in text
    rows = committed_rows(text)
    cycles = int(re.search(r"cycles: (\d+)", text).group(1))  # type: ignore[union-attr]
    assert sorted(rows) == list(range(cycles)) and cycles >= 100
    completed = int(re.search(r"completed: (\d+)", text).group(1))  # type: ignore[union-attr]
    assert completed == sum(1 for r in rows.values() if r[5] == "11")
    planned = sum(int(r[5]) for r in rows.values())
    assert f"motions planned: {planned} of" in text


def test_rerunning_the_first_cycles_gives_the_committed_rows(
    drake_offline: Path, repo: Path
) -> None:
    rows = committed_rows((repo / "bench" / "results" / "motion.md").read_text())
    # A fresh planner, as the benchmark starts with: its random restarts start over.
    from tamp.motion.planner import MotionPlanner

    fresh = MotionPlanner()
    code = {"straight": "s", "kto": "k", "sampled": "r", "stationary": "0", None: "x"}
    for cycle in range(RERUN):
        result = bench.run_cycle(fresh, cycle)
        _, piece = bench.cycle_state(cycle)
        committed = rows[cycle]
        assert committed[1] == piece.shape
        assert float(committed[2]) == pytest.approx(piece.x, abs=5e-4)
        assert committed[5] == str(sum(r.ok for r in result))
        assert committed[6] == "".join(code[r.method] for r in result)
        total = sum(r.duration for r in result)
        assert float(committed[7]) == pytest.approx(total, rel=1e-3)
