"""The Kinect noise model (seeded, growing with distance squared, quantised in disparity) and
the camera adapter's intrinsics, checked against a render."""

from __future__ import annotations

import numpy as np
import pytest

from tamp.errors import TampError
from tamp.perception.camera import Frame, KinectNoise, StationCamera, add_noise, noisy_frames
from tamp.perception.scenes import ShowPose, pose_show


def _flat(depth: float) -> Frame:
    return Frame(
        np.full((100, 100, 3), 100, dtype=np.uint8), np.full((100, 100), depth, dtype=np.float32)
    )


def test_frames_differ_from_each_other_and_repeat_with_the_seed() -> None:
    clean = _flat(1.0)
    a = noisy_frames(clean, KinectNoise(), np.random.default_rng(3), 2)
    b = noisy_frames(clean, KinectNoise(), np.random.default_rng(3), 2)
    assert not np.array_equal(a[0].rgb, a[1].rgb) and not np.array_equal(a[0].depth, a[1].depth)
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x.rgb, y.rgb) and np.array_equal(x.depth, y.depth)
    perfect = add_noise(clean, KinectNoise.none(), np.random.default_rng(0))
    assert np.array_equal(perfect.rgb, clean.rgb) and np.array_equal(perfect.depth, clean.depth)


def test_depth_noise_grows_with_distance_squared_and_is_quantised() -> None:
    noise = KinectNoise(colour_std=0.0, disparity_step=0.0)
    rng = np.random.default_rng(0)
    for z in (0.6, 1.0, 2.0):
        d = add_noise(_flat(z), noise, rng).depth
        assert float(d.std()) == pytest.approx(0.0012 + 0.0019 * (z - 0.4) ** 2, rel=0.05)
    quantised = add_noise(_flat(1.0), KinectNoise(colour_std=0.0), rng).depth
    levels = np.unique(quantised)
    step = 1.0 / (580 * 0.075 * 8)  # z^2 / (f b) / 8 at 1 m
    assert np.min(np.diff(levels)) == pytest.approx(step, rel=0.05)
    assert len(levels) < 10  # a handful of disparity steps, not a continuum


def test_dropouts_lose_depth_readings() -> None:
    d = add_noise(_flat(1.0), KinectNoise(dropout=0.2), np.random.default_rng(0)).depth
    assert np.mean(~np.isfinite(d)) == pytest.approx(0.2, abs=0.02)
    with pytest.raises(TampError, match="dropout"):
        KinectNoise(dropout=1.0)


def test_the_intrinsics_match_the_render_to_a_tenth_of_a_pixel(cam: StationCamera) -> None:
    """Drake centres the top-left pixel at (0.5, 0.5): the adapter shifts the principal point,
    so a piece held face on the optical axis projects where its pixels are."""
    X_WP = pose_show(cam, ShowPose("hexagon", 0.5, 0.0))
    _, label = cam.render()
    v, u = np.nonzero(np.isin(label, cam.body_indices("hexagon")))
    ((pu, pv),) = cam.camera.project(X_WP[:3, 3])
    assert abs(u.mean() - pu) < 0.1 and abs(v.mean() - pv) < 0.1
