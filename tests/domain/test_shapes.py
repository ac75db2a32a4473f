"""The ten outlines match docs/scene.md section 6 and docs/domain.md section 1."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import shapely
from shapely.geometry import LinearRing, Polygon

from tamp.domain.shapes import (
    CAVITY_SCALE,
    COLOUR_RGB,
    COLOURS,
    PIECE_DIAMETER,
    PIECE_HEIGHT,
    PIECE_MASS,
    SHAPE_IDS,
    SHAPES,
    Shape,
    get_shape,
    shapes_of_colour,
)

EXPECTED = {
    "triangle": ("green", 3),
    "hexagon": ("green", 6),
    "pentagon": ("blue", 5),
    "trapezium": ("blue", 1),
    "trapezoid": ("blue", 1),
    "star5": ("red", 5),
    "star6": ("red", 6),
    "star8": ("red", 8),
    "cross": ("yellow", 4),
    "circular_sector": ("yellow", 1),
}

ids = pytest.mark.parametrize("shape", SHAPES, ids=SHAPE_IDS)


def _pts(shape: Shape) -> np.ndarray:
    return np.array(shape.outline, dtype=np.float64)


def _rotation_xor(shape: Shape, angle_deg: float) -> float:
    t = math.radians(angle_deg)
    rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
    a = Polygon(shape.outline)
    b = Polygon(_pts(shape) @ rot.T)
    return float(a.symmetric_difference(b).area)


def test_ids_colours_and_orders_match_spec() -> None:
    assert len(SHAPES) == 10
    assert set(SHAPE_IDS) == set(EXPECTED)
    assert len(set(SHAPE_IDS)) == len(SHAPE_IDS)
    assert tuple(s.id for s in SHAPES) == SHAPE_IDS
    for s in SHAPES:
        assert (s.colour, s.symmetry) == EXPECTED[s.id]
        assert s.period_deg == pytest.approx(360.0 / s.symmetry)


def test_colour_values_and_groups() -> None:
    assert dict(COLOUR_RGB) == {
        "yellow": (0.95, 0.80, 0.10),
        "blue": (0.10, 0.25, 0.85),
        "red": (0.85, 0.10, 0.10),
        "green": (0.10, 0.65, 0.20),
    }
    groups = {c: {s.id for s in shapes_of_colour(c)} for c in COLOURS}
    assert groups == {
        "yellow": {"cross", "circular_sector"},
        "blue": {"pentagon", "trapezium", "trapezoid"},
        "red": {"star5", "star6", "star8"},
        "green": {"triangle", "hexagon"},
    }
    assert all(len(g) <= 3 for g in groups.values())
    assert get_shape("star6").rgb == COLOUR_RGB["red"]


def test_colours_immutable_and_shape_frozen() -> None:
    with pytest.raises(TypeError):
        COLOUR_RGB["pink"] = (1.0, 0.5, 0.5)  # type: ignore[index]
    with pytest.raises(dataclasses.FrozenInstanceError):
        SHAPES[0].symmetry = 2  # type: ignore[misc]


def test_lookup_errors_name_valid_choices() -> None:
    assert get_shape("cross") is SHAPES[SHAPE_IDS.index("cross")]
    with pytest.raises(KeyError, match="trapezoid"):
        get_shape("square")
    with pytest.raises(KeyError, match="yellow"):
        shapes_of_colour("purple")


def test_constants() -> None:
    assert (PIECE_HEIGHT, PIECE_DIAMETER, PIECE_MASS, CAVITY_SCALE) == (0.03, 0.05, 0.05, 1.12)


@ids
def test_outline_normalised(shape: Shape) -> None:
    pts = _pts(shape)
    assert np.max(np.hypot(pts[:, 0], pts[:, 1])) == pytest.approx(1.0, abs=1e-9)
    poly = Polygon(shape.outline)
    assert poly.is_valid
    assert LinearRing(shape.outline).is_ccw
    c = poly.centroid
    assert abs(c.x) < 1e-9 and abs(c.y) < 1e-9
    # No repeated closing vertex and no duplicate consecutive vertices.
    assert np.all(np.hypot(*(pts - np.roll(pts, -1, axis=0)).T) > 1e-6)


@ids
def test_polygon_in_metres(shape: Shape) -> None:
    for scale in (1.0, CAVITY_SCALE):
        pts = shape.polygon(scale)
        assert pts.shape == (len(shape.outline), 2)
        r = np.max(np.hypot(pts[:, 0], pts[:, 1]))
        assert r == pytest.approx(0.5 * PIECE_DIAMETER * scale, rel=1e-12)


@ids
def test_symmetry_order(shape: Shape) -> None:
    order = shape.symmetry
    assert _rotation_xor(shape, 360.0 / order) < 1e-6
    higher = [k for k in range(order + 1, 13) if k % order == 0]
    for k in higher:
        assert _rotation_xor(shape, 360.0 / k) > 1e-3, f"{shape.id} is {k}-fold symmetric"
    if order == 1:
        assert _rotation_xor(shape, 180.0) > 1e-3


def test_specific_outlines() -> None:
    cross = _pts(get_shape("cross"))
    assert len(cross) == 12
    top = cross[np.isclose(cross[:, 1], cross[:, 1].max())]
    assert np.ptp(top[:, 0]) == pytest.approx(0.4)  # arm width

    sector = _pts(get_shape("circular_sector"))
    assert len(sector) >= 17  # apex + at least 16 arc segments
    apex, arc = sector[0], sector[1:]
    radii = np.hypot(*(arc - apex).T)
    assert np.allclose(radii, radii[0])
    v0, v1 = arc[0] - apex, arc[-1] - apex
    assert math.degrees(math.acos(np.dot(v0, v1) / (radii[0] ** 2))) == pytest.approx(90.0)

    trap = _pts(get_shape("trapezium"))
    sides = np.hypot(*(np.roll(trap, -1, axis=0) - trap).T)
    ys = sorted(set(np.round(trap[:, 1], 12)))
    assert len(ys) == 2
    height = ys[1] - ys[0]
    par = sorted(sides[[0, 2]])
    assert par[1] / par[0] == pytest.approx(2.0)
    assert par[1] / height == pytest.approx(1.6)
    assert sides[1] == pytest.approx(sides[3])  # isosceles

    zoid = _pts(get_shape("trapezoid"))
    zsides = np.hypot(*(np.roll(zoid, -1, axis=0) - zoid).T)
    assert len(set(np.round(zsides, 9))) == 4  # irregular: four distinct sides
    # No mirror symmetry either: reflecting never matches any rotation.
    mirrored = Polygon(zoid * np.array([-1.0, 1.0]))
    for deg in range(0, 360, 1):
        t = math.radians(deg)
        rot = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
        assert shapely.symmetric_difference(mirrored, Polygon(zoid @ rot.T)).area > 1e-3
