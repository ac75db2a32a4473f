"""bench/results/drake-world.md cannot go stale: its first episode, rerun with the
benchmark's own function, decides the same (success, replans, questions, actions,
failures, search steps) and simulates the same time. Times on the wall are never compared."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DECIDED = ("success", "replans", "questions", "actions", "grasp_failures", "insert_failures",
           "motion_failures", "search_steps")  # fmt: skip


def committed_rows(text: str) -> list[dict[str, object]]:
    """The raw JSON rows the report ends with."""
    return [json.loads(line) for line in text.splitlines() if line.startswith('{"seed"')]


@pytest.mark.slow
def test_the_first_committed_episode_reruns() -> None:
    spec = importlib.util.spec_from_file_location(
        "bench_drake_world", ROOT / "bench/drake_world.py"
    )
    assert spec is not None and spec.loader is not None
    script = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = script
    spec.loader.exec_module(script)
    text = (ROOT / "bench/results/drake-world.md").read_text()
    first = committed_rows(text)[0]
    pieces = int(text.split("--pieces ")[1].split()[0])
    fresh = script.one(pieces, int(first["seed"]), 60.0)  # type: ignore[call-overload]
    assert {k: fresh[k] for k in DECIDED} == {k: first[k] for k in DECIDED}
    assert fresh["sim_time_s"] == pytest.approx(first["sim_time_s"], rel=1e-3)
