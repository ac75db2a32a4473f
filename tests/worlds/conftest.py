"""Drake-world tests run offline: Drake's caches in a fresh folder per module, no download."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from tamp.sim.models import offline_environment


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("cache")


@pytest.fixture(scope="module", autouse=True)
def offline(cache: Path) -> Iterator[None]:
    with pytest.MonkeyPatch.context() as mp:
        for k, v in offline_environment(cache, allow="meshcat").items():
            mp.setenv(k, v)
        yield
