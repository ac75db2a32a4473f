"""Temporal averaging and spatial filters (thesis 5.3.1) on synthetic frames."""

from __future__ import annotations

import numpy as np
import pytest

from tamp.errors import TampError
from tamp.perception.camera import Frame, KinectNoise, add_noise
from tamp.perception.filters import SPATIAL_FILTERS, FilterConfig, TemporalAverager, spatial_filter


def _flat(value: int = 128, depth: float = 1.0) -> Frame:
    return Frame(
        np.full((60, 80, 3), value, dtype=np.uint8), np.full((60, 80), depth, dtype=np.float32)
    )


def test_the_average_of_n_frames_cuts_the_noise_by_sqrt_n() -> None:
    rng = np.random.default_rng(0)
    noise = KinectNoise(colour_std=8.0, depth_base=0.002, depth_quadratic=0.0, disparity_step=0)
    one = TemporalAverager(1)
    many = TemporalAverager(9)
    for _ in range(9):
        f = add_noise(_flat(), noise, rng)
        one.push(f)
        many.push(f)
    rgb1, d1 = one.average()
    rgb9, d9 = many.average()
    assert rgb1.astype(float).std() == pytest.approx(8.0, rel=0.1)
    assert rgb9.astype(float).std() == pytest.approx(8.0 / 3, rel=0.15)
    assert float(np.std(d9)) == pytest.approx(float(np.std(d1)) / 3, rel=0.15)


def test_the_window_forgets_the_oldest_frame_and_depth_skips_missing_readings() -> None:
    avg = TemporalAverager(2)
    avg.push(_flat(10, 1.0))
    avg.push(_flat(20, 2.0))
    missing = _flat(40, 3.0)
    missing.depth[0, 0] = np.inf
    avg.push(missing)  # the frame of 10 leaves the window
    rgb, depth = avg.average()
    assert rgb[1, 1, 0] == 30 and depth[1, 1] == pytest.approx(2.5)
    assert depth[0, 0] == pytest.approx(2.0)  # the one finite reading left
    avg.reset()
    with pytest.raises(TampError, match="no frames"):
        avg.average()


def test_every_spatial_filter_keeps_a_flat_image_and_the_gaussian_smooths_noise() -> None:
    rng = np.random.default_rng(1)
    noisy = add_noise(_flat(), KinectNoise(colour_std=10.0), rng).rgb
    for kind in SPATIAL_FILTERS:
        out = spatial_filter(_flat().rgb, FilterConfig(spatial=kind))
        assert out.dtype == np.uint8 and np.all(out == 128), kind
    smooth = spatial_filter(noisy, FilterConfig(spatial="gaussian", sigma=1.5))
    assert smooth[5:-5, 5:-5].astype(float).std() < 0.4 * noisy.astype(float).std()


@pytest.mark.parametrize(
    "kwargs", [{"frames": 0}, {"spatial": "wiener"}, {"sigma": 0.0}, {"size": 0}]
)
def test_bad_filter_settings_are_refused(kwargs: dict[str, object]) -> None:
    with pytest.raises(TampError):
        FilterConfig(**kwargs)  # type: ignore[arg-type]
