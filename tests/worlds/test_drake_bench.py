"""bench/results/drake-world.md cannot go stale: its first committed episode, rerun through the
evaluation harness from its logged spec, decides the same (success, replans, questions,
actions, failures, pushes) and simulates the same time. Wall times are never compared."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tamp.bench.episodes import EPISODES_FILE, EpisodeRecord, run_spec

ROOT = Path(__file__).resolve().parents[2]
DECIDED = ("success", "replans", "questions", "actions", "grasp_failures", "insert_failures")
STATS = ("insertions", "jams", "search_steps", "drops", "slips", "motion_failures")


@pytest.mark.slow
def test_the_first_committed_episode_reruns() -> None:
    log = ROOT / "bench" / "results" / "drake-world" / EPISODES_FILE
    first = EpisodeRecord.from_json(json.loads(log.read_text().splitlines()[0]))
    fresh = run_spec(first.spec)
    assert {k: getattr(fresh.summary, k) for k in DECIDED} == {
        k: getattr(first.summary, k) for k in DECIDED
    }
    assert first.world is not None and fresh.world is not None
    assert {k: fresh.world["stats"][k] for k in STATS} == {
        k: first.world["stats"][k] for k in STATS
    }
    assert fresh.world["sim_time_s"] == pytest.approx(first.world["sim_time_s"], rel=1e-3)
