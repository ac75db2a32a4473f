"""A cavity presented by the catcher (IK turns it to the camera) is found by the seeded
watershed where it should be: its shape, its centre (the neighbourhood average) and its
rotation about its normal."""

from __future__ import annotations

import numpy as np
import pytest

from tamp.perception.camera import KinectNoise, StationCamera
from tamp.perception.measure import cavity_trial
from tamp.perception.pipeline import Pipeline
from tamp.perception.scenes import solve_cavity_presentation


@pytest.mark.parametrize("shape", ["trapezoid", "star6"])
def test_the_presented_cavity_is_found(cam: StationCamera, pipeline: Pipeline, shape: str) -> None:
    presented = solve_cavity_presentation(cam, shape)
    normal = presented.X_WK[:3, 2]
    to_camera = cam.camera.X_WC[:3, 3] - presented.X_WK[:3, 3]
    assert normal @ to_camera / np.linalg.norm(to_camera) > 0.99  # it faces the camera
    trial, result = cavity_trial(cam, pipeline, presented, KinectNoise(), np.random.default_rng(2))
    assert trial.found and trial.best == shape
    assert np.linalg.norm(trial.position_error) < 0.005
    assert abs(trial.rotation_error_deg or 99) < 5.0
    assert len(result.view.blob.scores) == 10  # type: ignore[union-attr]  # every shape


def test_no_cavity_where_none_is_presented(cam: StationCamera, pipeline: Pipeline) -> None:
    from tamp.perception.scenes import pose_table

    pose_table(cam, ())  # the catcher neutral: the expected place is empty air over the table
    clean, _ = cam.render()
    result = pipeline.cavity([clean], (1.05, 0.10, 1.25))
    assert result.view.status == "not_found"  # type: ignore[union-attr]
