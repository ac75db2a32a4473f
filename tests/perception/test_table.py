"""The table view on rendered scenes: 20 seeded layouts of 1 to 10 pieces (the generator's),
each rendered once and observed with the default Kinect noise and at zero noise."""

from __future__ import annotations

import numpy as np
import pytest

from tamp.domain.shapes import get_shape
from tamp.perception.camera import Frame, KinectNoise, StationCamera, noisy_frames
from tamp.perception.measure import TableTrial, score_table
from tamp.perception.observation import TableView
from tamp.perception.pipeline import Pipeline
from tamp.perception.scenes import generated_layout, pose_table
from tamp.sim.scenario import PiecePose

LAYOUTS = [(1 + k % 10, 100 + k) for k in range(20)]


@pytest.fixture(scope="module")
def renders(cam: StationCamera) -> list[tuple[tuple[PiecePose, ...], Frame]]:
    out = []
    for pieces, seed in LAYOUTS:
        layout = generated_layout(pieces, seed)
        pose_table(cam, layout)
        out.append((layout, cam.render()[0]))
    return out


def _observe(
    pipeline: Pipeline, renders: list[tuple[tuple[PiecePose, ...], Frame]], noise: KinectNoise
) -> list[TableTrial]:
    rng = np.random.default_rng(7)
    trials = []
    for layout, clean in renders:
        frames = noisy_frames(clean, noise, rng, pipeline.config.filter.frames)
        view = pipeline.table(frames).view
        assert isinstance(view, TableView)
        trials.append(score_table(view, layout, pipeline.camera.X_WC))
    return trials


@pytest.fixture(scope="module")
def noisy(
    pipeline: Pipeline, renders: list[tuple[tuple[PiecePose, ...], Frame]]
) -> list[TableTrial]:
    return _observe(pipeline, renders, KinectNoise())


def test_every_piece_is_found_with_its_colour_and_nothing_else(noisy: list[TableTrial]) -> None:
    for (pieces, seed), trial in zip(LAYOUTS, noisy, strict=True):
        missing = [p.shape for p in trial.pieces if not p.found]
        wrong = [p.shape for p in trial.pieces if p.found and not p.colour_ok]
        assert (missing, wrong, trial.spurious) == ([], [], 0), (
            f"layout {pieces} pieces seed {seed}"
        )
    assert sum(len(t.pieces) for t in noisy) == sum(n for n, _ in LAYOUTS)


def test_the_most_similar_template_is_the_true_shape_nine_times_in_ten(
    noisy: list[TableTrial],
) -> None:
    pieces = [p for t in noisy for p in t.pieces]
    assert sum(p.identity_ok for p in pieces) >= 0.9 * len(pieces)
    for p in pieces:  # compared only with the shapes of its colour
        assert {s for s, _ in p.similarities} == {s.id for s in _colour_shapes(p.shape)}


def _colour_shapes(shape: str) -> tuple:  # type: ignore[type-arg]
    from tamp.domain.shapes import shapes_of_colour

    return shapes_of_colour(get_shape(shape).colour)


def test_centroids_are_within_5_mm_without_noise(
    pipeline: Pipeline, renders: list[tuple[tuple[PiecePose, ...], Frame]]
) -> None:
    trials = _observe(pipeline, renders, KinectNoise.none())
    errors = [np.linalg.norm(p.position_error) for t in trials for p in t.pieces if p.found]
    assert len(errors) == sum(n for n, _ in LAYOUTS)
    assert max(errors) < 0.005
    assert float(np.median(errors)) < 0.0015


def test_table_rotations_are_right_modulo_symmetry(noisy: list[TableTrial]) -> None:
    errors = [abs(p.rotation_error_deg) for t in noisy for p in t.pieces if p.found]
    assert float(np.percentile(errors, 95)) < 5.0
