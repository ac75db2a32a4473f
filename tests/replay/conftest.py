"""Replay tests run offline with Meshcat on localhost allowed (the Drake episode's recording),
whatever environment another folder's session fixtures left in this worker."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from tamp.sim.models import offline_environment


@pytest.fixture(scope="module", autouse=True)
def offline(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    with pytest.MonkeyPatch.context() as mp:
        cache = tmp_path_factory.mktemp("drake-cache")
        for k, v in offline_environment(cache, allow="meshcat").items():
            mp.setenv(k, v)
        yield
