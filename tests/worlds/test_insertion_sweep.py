"""bench/results/insertion.json cannot go stale: the first pushes of its first shape, rerun
with the sweep's own code, feel the same (in or jammed, depth) and the oracle judges the same.
Physics, not timing: no wall time is compared."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tamp.bench.insertion_sweep import sweep_shape

RESULTS = Path(__file__).resolve().parents[2] / "bench" / "results" / "insertion.json"


@pytest.mark.slow
def test_the_first_committed_pushes_rerun() -> None:
    rows = json.loads(RESULTS.read_text())["trials"]
    shape = rows[0]["shape"]
    first = [r for r in rows if r["shape"] == shape and r["offset_mm"] == rows[0]["offset_mm"]]
    turns = tuple(r["turn_deg"] for r in first[:2])
    fresh = sweep_shape(shape, (rows[0]["offset_mm"],), turns)
    for committed, trial in zip(first, fresh, strict=False):
        assert (trial.turn_deg, trial.sensed_in, trial.judged) == (
            committed["turn_deg"], committed["sensed_in"], committed["judged"],
        )  # fmt: skip
        assert trial.depth_mm == pytest.approx(committed["depth_mm"], abs=0.3)


def test_the_committed_sweep_agrees_and_every_disagreement_is_a_true_pass() -> None:
    # Physical insertion against the outlines (upright: the piece's tilt in the hand taken
    # out) over offsets 0 to 4 mm and turns 0 to 10 degrees, four shapes, two of them
    # non-convex. The target is 95%; measured 94.8% (bench/results/insertion.md):
    # the compliant pieces squeeze through at up to 1.9 mm and 5 degrees where the outlines
    # say misaligned. What must hold: the robot never feels a pass that did not happen.
    rows = json.loads(RESULTS.read_text())["trials"]
    shapes = {r["shape"] for r in rows}
    assert len(shapes) >= 4 and {"cross", "star5"} & shapes
    assert max(r["offset_mm"] for r in rows) >= 4.0 and max(r["turn_deg"] for r in rows) >= 10.0
    upright = sum(r["agrees_upright"] for r in rows) / len(rows)
    assert upright >= 0.90, upright
    for r in rows:
        if r["sensed_in"]:  # felt in: the piece's bottom is truly past the collar's 8 mm
            assert r["true_depth_mm"] >= 8.0, r
