"""bench/results/grip-trace.md cannot go stale: its episode, rerun, puts the held piece where
the committed table says, action by action."""

from __future__ import annotations

from pathlib import Path

import pytest

from tamp.bench.grip_trace import trace_episode

REPORT = Path(__file__).resolve().parents[2] / "bench" / "results" / "grip-trace.md"


def _committed_rows() -> list[list[str]]:
    rows = []
    for line in REPORT.read_text().splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if line.startswith("|") and cells[0].isdigit():
            rows.append(cells)
    return rows


@pytest.mark.slow
def test_the_committed_grip_trace_reruns() -> None:
    committed = _committed_rows()
    assert committed, "no rows in the committed trace"
    samples, _ = trace_episode(10, 8)
    assert [s.cells() for s in samples[: len(committed)]] == committed
    # What the reading says: the piece tilts in the fingers before the first insertion.
    before_insert = [s for s in samples if s.action.startswith("assume_pose(catcher, cavity")]
    assert before_insert and before_insert[0].tilt_deg > 5.0
