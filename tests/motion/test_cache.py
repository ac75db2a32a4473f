"""The pose cache: a round trip through disk gives the same poses, a corrupt or foreign
file is ignored, and the key follows the constants the poses depend on."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tamp.motion import poses
from tamp.motion.cache import PoseCache, cache_key
from tamp.motion.library import PoseLibrary, build_entries


def test_round_trip(tmp_path: Path) -> None:
    cache = PoseCache("k1", {"show": [0.1, 0.2], "grid": [[None, [1.0]]]})
    path = cache.save(tmp_path)
    assert path == tmp_path / "k1.json"
    assert PoseCache.load(tmp_path, "k1") == cache
    assert not list(tmp_path.glob(".tmp-*"))  # written atomically


@pytest.mark.parametrize("text", ["{not json", '["a list"]', '{"key": "other", "entries": {}}'])
def test_a_bad_file_is_ignored(tmp_path: Path, text: str) -> None:
    (tmp_path / "k1.json").write_text(text)
    assert PoseCache.load(tmp_path, "k1") == PoseCache("k1")
    assert PoseCache.load(tmp_path / "missing", "k1") == PoseCache("k1")


def test_the_key_follows_the_constants(monkeypatch: pytest.MonkeyPatch) -> None:
    key = cache_key(poses.cache_constants())
    assert key == cache_key(poses.cache_constants())
    monkeypatch.setattr(poses, "SHOW_DISTANCE", poses.SHOW_DISTANCE + 0.01)
    assert cache_key(poses.cache_constants()) != key


def test_the_planner_loads_what_it_saved(planner: Any, tmp_path: Path) -> None:
    lib = planner.library
    entries = json.loads(
        json.dumps(
            {
                "show": lib.show.tolist(),
                **{f"cavity/{s}": q.tolist() for s, q in lib.cavity.items()},
                "insert": [q.tolist() for q in lib.insert],
                "pre_insert": [q.tolist() for q in lib.pre_insert],
                "grid/grasp": lib.grid_grasp,
                "grid/pre_grasp": lib.grid_pre_grasp,
            }
        )
    )
    PoseCache(lib.key, entries).save(tmp_path)
    loaded = PoseLibrary.load_or_build(planner.models, planner.solvers, planner.geometry, tmp_path)
    assert loaded.built_s == 0.0 and loaded.key == lib.key
    np.testing.assert_allclose(loaded.show, lib.show)
    for shape, q in lib.cavity.items():
        np.testing.assert_allclose(loaded.cavity[shape], q)
    assert loaded.grid_grasp == lib.grid_grasp


@pytest.mark.slow
def test_building_the_entries_is_deterministic(planner: Any) -> None:
    a = build_entries(planner.models, planner.solvers, planner.geometry)
    b = build_entries(planner.models, planner.solvers, planner.geometry)
    assert a == b
