"""Algorithm 5 and the seeded watershed on synthetic images drawn with OpenCV."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from tamp.domain.colours import COLOUR_RGB
from tamp.domain.shapes import get_shape
from tamp.errors import TampError
from tamp.perception.segmentation import (
    SegmentationConfig,
    colour_ranges,
    nearest_colour,
    segment_seeded,
    segment_table,
)

GREY = (209, 209, 209)


def _rgb(colour: str, shade: float = 1.0) -> tuple[int, int, int]:
    r, g, b = COLOUR_RGB[colour]
    return (round(255 * r * shade), round(255 * g * shade), round(255 * b * shade))


def _draw(
    image: np.ndarray, shape: str, centre: tuple[int, int], radius: float, rgb: tuple
) -> None:
    pts = np.array(get_shape(shape).outline) * radius + centre
    cv2.fillPoly(image, [np.rint(pts * 16).astype(np.int32)], rgb, shift=4)


def _scene() -> np.ndarray:
    img = np.full((200, 300, 3), GREY, dtype=np.uint8)
    _draw(img, "cross", (50, 50), 16, _rgb("yellow"))  # thin arms: about 6 px wide
    _draw(img, "star5", (150, 50), 16, _rgb("red"))
    _draw(img, "pentagon", (250, 50), 16, _rgb("blue"))
    _draw(img, "hexagon", (50, 150), 16, _rgb("green"))
    # A shaded side face (same hue, dark) next to the pentagon's outline must stay outside.
    _draw(img, "triangle", (150, 150), 16, _rgb("green", 0.35))
    img[180:183, 280:283] = _rgb("red")  # a 9-pixel speck
    return img


def test_each_piece_is_one_blob_of_its_colour_and_specks_and_shade_are_not() -> None:
    seg = segment_table(_scene(), SegmentationConfig())
    found = sorted((s.colour, round(s.centroid()[0] / 50)) for s in seg.segments)
    assert found == [("blue", 5), ("green", 1), ("red", 3), ("yellow", 1)]
    cross = next(s for s in seg.segments if s.colour == "yellow")
    assert cross.area > 0.85 * 1.41 * 16**2  # the arms survive erosion (the cross's area: 1.41)


def test_the_region_of_interest_crops_and_the_minimum_area_filters() -> None:
    seg = segment_table(_scene(), SegmentationConfig(roi=(100, 0, 300, 100)))
    assert sorted(s.colour for s in seg.segments) == ["blue", "red"]
    assert all(s.x0 >= 100 for s in seg.segments)  # image coordinates, not the crop's
    seg = segment_table(_scene(), SegmentationConfig(min_area=1000))
    assert seg.segments == ()
    with pytest.raises(TampError, match="outside"):
        segment_table(_scene(), SegmentationConfig(roi=(400, 0, 500, 100)))


def test_hsv_ranges_come_from_the_shape_colours_and_red_wraps() -> None:
    ranges = {r.colour: r for r in colour_ranges()}
    assert set(ranges) == set(COLOUR_RGB)
    assert ranges["red"].hue == pytest.approx(0.0)
    hsv = cv2.cvtColor(
        np.array([[[250, 10, 30], [250, 30, 10]]], dtype=np.uint8), cv2.COLOR_RGB2HSV
    )
    assert np.all(ranges["red"].mask(hsv) == 255)  # hues just below 180 and just above 0


def test_the_seeded_watershed_grows_a_dark_shape_on_a_light_ball() -> None:
    img = np.full((200, 200, 3), GREY, dtype=np.uint8)
    cv2.circle(img, (100, 100), 80, (236, 234, 219), -1)
    _draw(img, "trapezoid", (100, 100), 30, (13, 13, 15))
    _draw(img, "star6", (150, 150), 20, (13, 13, 15))  # another cavity nearby
    segment, _, _ = segment_seeded(img, (101.0, 98.0), 3, 45)
    assert segment is not None
    mask = np.zeros((200, 200), dtype=np.uint8)
    _draw(mask, "trapezoid", (100, 100), 30, (1,))
    true = mask > 0
    got = segment.full(true.shape)
    assert (got & true).sum() / (got | true).sum() > 0.95
    assert segment_seeded(img, (500.0, 5.0), 3, 45)[0] is None


def test_depth_gating_keeps_a_shown_piece_off_a_same_coloured_one_behind() -> None:
    img = np.full((200, 200, 3), GREY, dtype=np.uint8)
    depth = np.full((200, 200), 1.0, dtype=np.float32)
    _draw(img, "pentagon", (90, 100), 40, _rgb("blue"))  # on the table, behind
    _draw(img, "trapezium", (110, 100), 30, _rgb("blue"))  # held before the camera
    near = np.zeros((200, 200), dtype=np.uint8)
    _draw(near, "trapezium", (110, 100), 30, (1,))
    depth[near > 0] = 0.55
    segment, _, _ = segment_seeded(img, (110.0, 100.0), 3, 60, depth, (0.5, 0.6))
    assert segment is not None
    got = segment.full((200, 200))
    assert (got & (near > 0)).sum() / (got | (near > 0)).sum() > 0.95
    assert nearest_colour(img, segment, colour_ranges()) == "blue"
