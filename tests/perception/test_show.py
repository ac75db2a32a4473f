"""The SHOW view: a piece held face on before the camera, its bottom face towards the lens,
at 0.4 to 0.8 m, over other pieces on the table; and the executive's show_blob outcome."""

from __future__ import annotations

import numpy as np
import pytest

from tamp.domain.shapes import SHAPE_IDS, get_shape
from tamp.perception.camera import KinectNoise, StationCamera
from tamp.perception.measure import PieceTrial, show_trial
from tamp.perception.observation import HeldView, show_outcome
from tamp.perception.pipeline import Pipeline
from tamp.perception.scenes import ShowPose, generated_layout


def _poses() -> list[ShowPose]:
    rng = np.random.default_rng(11)
    return [
        ShowPose(
            shape,
            distance=0.4 + 0.4 * k / (len(SHAPE_IDS) - 1),
            yaw_deg=float(rng.uniform(0, 360)),
            lateral=(float(rng.uniform(-0.02, 0.02)), float(rng.uniform(-0.02, 0.02))),
        )
        for k, shape in enumerate(SHAPE_IDS)
    ]


Shown = list[tuple[ShowPose, PieceTrial, HeldView]]


@pytest.fixture(scope="module")
def shown(cam: StationCamera, pipeline: Pipeline) -> Shown:
    rng = np.random.default_rng(5)
    out = []
    for k, pose in enumerate(_poses()):
        table = [p for p in generated_layout(6, 40 + k) if p.shape != pose.shape]
        ((trial, result),), _ = show_trial(cam, pipeline, pose, KinectNoise(), rng, 1, table)
        assert isinstance(result.view, HeldView)
        out.append((pose, trial, result.view))
    return out


def test_every_shown_piece_is_found_with_its_colour_and_shape(shown: Shown) -> None:
    for pose, trial, _ in shown:
        assert trial.found and trial.colour_ok and trial.identity_ok, pose


def test_rotations_are_right_modulo_symmetry_within_5_degrees(shown: Shown) -> None:
    for pose, trial, _ in shown:
        assert trial.rotation_error_deg is not None
        assert abs(trial.rotation_error_deg) < 5.0, pose
        assert np.linalg.norm(trial.position_error) < 0.005, pose


def test_the_trapezoid_is_seen_mirrored_and_its_rotation_still_fits(shown: Shown) -> None:
    """The bottom face of the irregular trapezoid is its top outline mirrored; matching in the
    plane whose z is the piece's own axis needs no mirrored template."""
    _, trial, view = next(x for x in shown if x[0].shape == "trapezoid")
    assert view.blob is not None and view.blob.best.shape == "trapezoid"
    assert abs(trial.rotation_error_deg or 99) < 5.0


def test_the_outcome_carries_the_rotation_and_the_remaining_candidates(shown: Shown) -> None:
    _, _, view = next(x for x in shown if x[0].shape == "pentagon")
    outcome = show_outcome(view, ["pentagon", "trapezoid"])
    assert outcome.success and dict(outcome.similarity).keys() == {"pentagon", "trapezoid"}
    assert outcome.rotation_deg is not None
    assert 0 <= outcome.rotation_deg < get_shape("pentagon").period_deg
    assert not show_outcome(HeldView("show", "not_found", None)).success
