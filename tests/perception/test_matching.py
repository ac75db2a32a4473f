"""Algorithm 6 on the rectified canvas: the angle is recovered modulo the symmetry, a shape
matches itself best, and rectification undoes a perspective view of a plane."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from tamp.domain.shapes import SHAPES, get_shape, shapes_of_colour
from tamp.errors import TampError
from tamp.perception.geometry import PinholeCamera, inverse, rot_z, transform
from tamp.perception.matching import MatchConfig, Rectified, TemplateBank, rectify, template_mask
from tamp.perception.segmentation import Segment


@pytest.fixture(scope="module")
def bank() -> TemplateBank:
    return TemplateBank()


def _as_blob(mask: np.ndarray) -> Rectified:
    c = (mask.shape[0] - 1) / 2
    v, u = np.nonzero(mask)
    return Rectified(mask, (0.0, 0.0), 1.0, float(np.sqrt(((u - c) ** 2 + (v - c) ** 2).max())))


@pytest.mark.parametrize("shape", [s.id for s in SHAPES])
def test_a_rotated_template_gives_back_its_angle_and_itself_best(
    bank: TemplateBank, shape: str
) -> None:
    s = get_shape(shape)
    for angle in (0.0, 0.37 * s.period_deg, 0.81 * s.period_deg):
        blob = _as_blob(template_mask(s, angle + 2 * s.period_deg, bank.config))
        matches = bank.compare_all(blob, [c.id for c in shapes_of_colour(s.colour)])
        best = max(matches, key=lambda m: m.similarity)
        own = next(m for m in matches if m.shape == shape)
        assert best.shape == shape and own.similarity > 0.98
        err = (own.rotation_deg - angle + s.period_deg / 2) % s.period_deg - s.period_deg / 2
        assert abs(err) <= 1.0
        assert 0.0 <= own.rotation_deg < s.period_deg


def test_similarity_is_one_minus_the_xor_over_the_enclosing_disc(bank: TemplateBank) -> None:
    pent, trap = get_shape("pentagon"), get_shape("trapezium")
    blob = _as_blob(template_mask(pent, 0.0, bank.config))
    m = bank.compare(blob, "trapezium")
    tmpl = template_mask(trap, m.rotation_deg, bank.config)
    radius = max(blob.radius_px, math.sqrt(bank.config.area_px / _area(trap))) + 0.5
    assert m.errors == pytest.approx(int((tmpl ^ blob.canvas).sum()), rel=0.05)
    assert m.similarity == pytest.approx(1 - m.errors / (math.pi * radius**2))
    assert 0.6 < m.similarity < 0.97


def _area(shape) -> float:  # type: ignore[no-untyped-def]
    x, y = np.array(shape.outline).T
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def test_rectification_undoes_an_oblique_view_of_the_plane(bank: TemplateBank) -> None:
    """Draw a trapezoid lying in a plane seen 35 degrees off its normal; rectified, it matches
    the template at its true yaw in that plane, and its centroid lands where it is."""
    X_WC = transform(_rot_x(180 + 35), (0.0, -0.55, 0.8))
    cam = PinholeCamera(640, 480, 554.3, 554.3, 319.5, 239.5, X_WC)
    shape, yaw, centre = get_shape("trapezoid"), 57.0, np.array([0.03, -0.02])
    pts = np.array(shape.polygon()) @ rot_z(yaw)[:2, :2].T + centre
    uv = cam.project(np.column_stack([pts, np.zeros(len(pts))]))
    # Drawn 8 times finer and averaged down: pixels hold their true coverage.
    fine = np.zeros((480 * 8, 640 * 8), dtype=np.uint8)
    cv2.fillPoly(fine, [np.rint((uv * 8 + 3.5) * 16).astype(np.int32)], 255, shift=4)
    image = cv2.resize(fine, (640, 480), interpolation=cv2.INTER_AREA) >= 128
    v, u = np.nonzero(image)
    seg = Segment("blue", image[v.min() : v.max() + 1, u.min() : u.max() + 1] > 0, u.min(), v.min())
    rect = rectify(seg, cam, inverse(X_WC), bank.config)
    assert np.allclose(rect.centre, centre, atol=0.0005)
    assert rect.area_m2 == pytest.approx(_area(shape) * 0.025**2, rel=0.05)
    m = bank.compare(rect, "trapezoid")
    assert abs(m.rotation_deg - yaw) < 2.0 and m.similarity > 0.93


def _rot_x(deg: float) -> np.ndarray:
    t = math.radians(deg)
    return np.array([[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]])


def test_bad_match_settings_are_refused() -> None:
    with pytest.raises(TampError):
        MatchConfig(canvas=8)
    with pytest.raises(TampError, match="too large"):
        MatchConfig(canvas=32, area_px=1000)
