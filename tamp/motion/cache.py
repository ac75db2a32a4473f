"""A disk cache for what the motion layer computes once per set of models: named joint
vectors (the SHOW pose, the catcher's cavity poses, insertion postures) and tables of IK
seeds.

The key is a SHA-256 over the model files the planning models are built from and a
description of the code constants that shape the poses (``poses.cache_constants()``), so a
change to either makes a fresh entry; entries are JSON files ``<key>.json`` under the
cache folder (``build/motion-cache/`` by default). A corrupt or foreign file is ignored.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tamp.sim.models import MODELS_DIR

DEFAULT_CACHE_DIR = MODELS_DIR.parent / "build" / "motion-cache"
FORMAT = 1

MODEL_FILES = (
    "wam7.urdf",
    "gripper.urdf",
    "sphere.sdf",
    "table.sdf",
    "picker.dmd.yaml",
    "catcher.dmd.yaml",
    "scene.dmd.yaml",
)
"""The files the planning models copy their geometry and kinematics from."""


def cache_key(constants: Mapping[str, Any]) -> str:
    """Hash of the model files' bytes and of ``constants`` (JSON, sorted keys)."""
    h = hashlib.sha256()
    for name in MODEL_FILES:
        h.update(name.encode())
        h.update((MODELS_DIR / name).read_bytes())
    h.update(json.dumps(constants, sort_keys=True).encode())
    h.update(f"format {FORMAT}".encode())
    return h.hexdigest()[:24]


@dataclass
class PoseCache:
    """Named entries (JSON-compatible values) stored under one key."""

    key: str
    entries: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def load(cls, directory: Path, key: str) -> PoseCache:
        """The stored entries for ``key``, or an empty cache when there are none."""
        path = directory / f"{key}.json"
        try:
            data = json.loads(path.read_text())
        except (OSError, ValueError):
            return cls(key)
        if not isinstance(data, dict) or data.get("key") != key:
            return cls(key)
        entries = data.get("entries")
        return cls(key, dict(entries) if isinstance(entries, dict) else {})

    def save(self, directory: Path) -> Path:
        """Write atomically (a temporary file renamed), so readers never see half a file."""
        directory.mkdir(parents=True, exist_ok=True)
        path = directory / f"{self.key}.json"
        text = json.dumps({"key": self.key, "entries": self.entries}, sort_keys=True)
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=".json")
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
        return path
