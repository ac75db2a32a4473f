"""Shared rendered fixtures: one station (all ten pieces, the Kinect) and one pipeline for the
whole perception suite; building the diagram costs seconds, each render tens of ms, so each
test module renders its scenes once."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from tamp.perception.camera import StationCamera
from tamp.perception.pipeline import Pipeline
from tamp.perception.scenes import perception_station_camera
from tamp.sim.models import offline_environment


# Session-scoped, so it outlives this folder's tests in the worker that ran them: Meshcat on
# localhost stays allowed (nothing is downloaded either way) for the replay and --record tests.
@pytest.fixture(scope="session", autouse=True)
def offline(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    with pytest.MonkeyPatch.context() as mp:
        for k, v in offline_environment(
            tmp_path_factory.mktemp("drake-cache"), allow="meshcat"
        ).items():
            mp.setenv(k, v)
        yield


@pytest.fixture(scope="session")
def cam(offline: None) -> StationCamera:
    return perception_station_camera()


@pytest.fixture(scope="session")
def pipeline(cam: StationCamera) -> Pipeline:
    return Pipeline(cam.camera)
