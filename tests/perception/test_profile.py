"""The harder sensor profile degrades a scene as it says, and the default leaves it alone."""

from __future__ import annotations

import numpy as np

from tamp.perception.camera import HARD, PROFILES, Frame, SensorProfile


def _scene() -> Frame:
    rgb = np.zeros((60, 80, 3), dtype=np.uint8)
    rgb[20:40, 30:50] = (200, 40, 40)
    depth = np.full((60, 80), 1.0, dtype=np.float32)
    depth[20:40, 30:50] = 0.95  # a piece 5 cm above the table: a depth edge all round
    return Frame(rgb, depth)


def test_default_profile_is_the_clean_render() -> None:
    clean = _scene()
    assert PROFILES["default"].scene(clean, np.random.default_rng(0)) is clean


def test_hard_profile_blurs_coarsens_lights_and_loses_depth_at_edges() -> None:
    clean, rng = _scene(), np.random.default_rng(1)
    seen = HARD.scene(clean, rng)
    assert seen.rgb.shape == clean.rgb.shape and seen.depth.shape == clean.depth.shape
    assert not np.array_equal(seen.rgb, clean.rgb)
    # Half a block's worth of the square's edge is smeared by the blur and the coarse grid.
    assert 0 < int(seen.rgb[30, 28, 0]) < 200
    frames = HARD.frames(seen, rng, 3)
    lost = [~np.isfinite(f.depth) for f in frames]
    assert all(m[20:40, 30:50].sum() > 0 for m in lost)  # holes on the piece's edge
    assert all(m[:10, :10].mean() < 0.1 for m in lost)  # few in the flat table
    again = HARD.scene(clean, np.random.default_rng(1))
    assert np.array_equal(again.rgb, seen.rgb)  # seeded


def test_lighting_is_one_draw_per_scene() -> None:
    prof = SensorProfile(lighting=(0.5, 0.5))
    seen = prof.scene(_scene(), np.random.default_rng(0))
    assert int(seen.rgb[30, 40, 0]) == 100
