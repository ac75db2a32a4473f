"""No simulator truth in the Drake world's decisions: only the simulated user, the
experimenter's metrics (and disturbances) and the recorder may read ``SimStation.truth``."""

from __future__ import annotations

import ast
import inspect
from collections import Counter
from pathlib import Path

import pytest

import tamp.worlds.drake as drake_world
from tamp.executive.loop import ExecutiveConfig, run_episode
from tamp.sim.truth import GroundTruth

PACKAGE = Path(drake_world.__file__).parent
READERS = {"tamp.worlds.drake.user", "tamp.worlds.drake.metrics"}
"""The modules that may call the truth (the simulated user and the experimenter)."""
TRUTH_NAMES = {"truth", "_truth", "GroundTruth"}


def _truth_uses(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text())
    uses = []
    for node in ast.walk(tree):
        name = (
            node.attr
            if isinstance(node, ast.Attribute)
            else node.id
            if isinstance(node, ast.Name)
            else None
        )
        if name in TRUTH_NAMES:
            uses.append((node.lineno, name))
    return uses


def test_the_world_hands_the_truth_only_to_the_user_and_the_metrics() -> None:
    # Statically: outside the two readers, the one mention of the truth is world.py
    # building them (the simulated user and the experimenter).
    for path in sorted(PACKAGE.glob("*.py")):
        module = f"tamp.worlds.drake.{path.stem}"
        uses = _truth_uses(path)
        if module in READERS:
            continue
        if path.stem == "world":
            lines = path.read_text().splitlines()
            for lineno, _ in uses:
                line = lines[lineno - 1]
                assert "SimulatedUser(" in line or "Metrics(" in line, (path, lineno, line)
        else:
            assert uses == [], (path, uses)


def test_the_station_offers_no_truth_outside_its_seam() -> None:
    from tamp.sim.simulation import SimStation

    names = {n for n, _ in inspect.getmembers(SimStation) if not n.startswith("_")}
    assert not names & {"piece_pose", "piece_poses", "shape_of", "held_piece", "release_into"}
    assert "truth" in names


@pytest.mark.slow
def test_an_episode_reads_the_truth_only_through_the_allowed_modules(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Dynamically: every call into GroundTruth during a one-piece episode (with a
    # disturbance on) comes from an allowed module.
    callers: Counter[str] = Counter()
    for name, member in inspect.getmembers(GroundTruth, inspect.isfunction):
        if name.startswith("_"):
            continue

        def spy(self: GroundTruth, *args: object, __f=member, **kwargs: object) -> object:  # type: ignore[no-untyped-def]
            frame = inspect.currentframe()
            assert frame is not None and frame.f_back is not None
            callers[frame.f_back.f_globals["__name__"]] += 1
            return __f(self, *args, **kwargs)

        monkeypatch.setattr(GroundTruth, name, spy)
    config = drake_world.DrakeConfig(
        pieces=1, seed=7, disturbances=drake_world.Disturbances(push=0.003, rate=0.5)
    )
    with drake_world.DrakeWorld(config) as world:
        episode = run_episode(world, ExecutiveConfig(planner="tamp-htn", encoding="htn"))
    assert episode.summary.success
    outside = {m for m in callers if m not in READERS and m != "tamp.sim.truth"}
    assert outside == set(), callers
    assert callers["tamp.worlds.drake.metrics"] > 0
