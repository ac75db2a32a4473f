"""Shared by the motion tests: one offline Drake environment and one planner for the whole
session (building it takes about a second once its poses are cached under
build/motion-cache/; the first run on a machine computes them, some seconds)."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from tamp.sim.models import offline_environment


# Session-scoped, so it outlives the motion tests in their worker: Meshcat on localhost stays
# allowed (nothing is downloaded either way) for the replay and --record tests that follow.
@pytest.fixture(scope="session")
def drake_offline(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    cache = tmp_path_factory.mktemp("drake-cache")
    mp = pytest.MonkeyPatch()
    for k, v in offline_environment(cache, allow="meshcat").items():
        mp.setenv(k, v)
    yield cache
    mp.undo()


@pytest.fixture(scope="session")
def planner(drake_offline: Path):  # type: ignore[no-untyped-def]
    from tamp.motion.planner import MotionPlanner
    from tamp.sim.scenario import default_scenario

    return MotionPlanner(default_scenario())


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(2024)
