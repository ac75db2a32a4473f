"""The outline confusion model (thesis eq. 5.1) on the real outlines."""

from __future__ import annotations

import itertools
import math
import re

import numpy as np
import pytest

import tamp.domain.similarity as similarity_module
from tamp.domain.shapes import COLOURS, SHAPE_IDS, SHAPES, Shape, get_shape, shapes_of_colour
from tamp.domain.similarity import noisy_similarity_row, outline_similarity, similarity_table

N = 90  # coarse grid keeps the tests fast; refinement still finds the exact optimum
SAME_COLOUR = [
    (a, b) for a, b in itertools.product(SHAPES, SHAPES) if a.colour == b.colour and a != b
]
pair_ids = [f"{a.id}-{b.id}" for a, b in SAME_COLOUR]


def _rotated_copy(shape: Shape, angle_deg: float) -> Shape:
    t = math.radians(angle_deg)
    c, s = math.cos(t), math.sin(t)
    outline = tuple((c * x - s * y, s * x + c * y) for x, y in shape.outline)
    return Shape(f"{shape.id}_rot", shape.colour, shape.symmetry, outline)


def _angle_gap(a: float, b: float, period: float) -> float:
    d = (a - b) % period
    return min(d, period - d)


@pytest.mark.parametrize("shape", SHAPES, ids=SHAPE_IDS)
def test_self_similarity_is_one(shape: Shape) -> None:
    sim, angle = outline_similarity(shape, shape, n_angles=N)
    assert sim == pytest.approx(1.0, abs=1e-9)
    assert angle == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize(("a", "b"), SAME_COLOUR, ids=pair_ids)
def test_similarity_symmetric_and_in_range(a: Shape, b: Shape) -> None:
    sab, tab = outline_similarity(a, b, n_angles=N)
    sba, tba = outline_similarity(b, a, n_angles=N)
    assert sab == sba
    assert 0.0 < sab < 1.0
    assert 0.0 <= tab < b.period_deg
    assert 0.0 <= tba < a.period_deg
    # The angle of a onto b undoes the angle of b onto a.
    period = 360.0 / math.lcm(a.symmetry, b.symmetry)
    assert _angle_gap(tab, -tba, period) < 1e-6


@pytest.mark.parametrize("shape", SHAPES, ids=SHAPE_IDS)
@pytest.mark.parametrize("alpha", [0.3, 23.7, 137.0, 359.6])
def test_rotation_recovered_modulo_period(shape: Shape, alpha: float) -> None:
    rot = _rotated_copy(shape, alpha)
    sim, angle = outline_similarity(rot, shape, n_angles=N)
    assert sim == pytest.approx(1.0, abs=1e-5)
    assert _angle_gap(angle, alpha, shape.period_deg) < 0.5
    assert 0.0 <= angle < shape.period_deg
    # Matching the other way round gives the inverse rotation.
    _, back = outline_similarity(shape, rot, n_angles=N)
    assert _angle_gap(back, -alpha, shape.period_deg) < 0.5


def test_blue_group_is_confusable() -> None:
    blue = shapes_of_colour("blue")
    for a in blue:
        best = max(outline_similarity(a, b, n_angles=N)[0] for b in blue if b != a)
        assert 0.0 < best < 1.0


def test_n_angles_validated() -> None:
    with pytest.raises(ValueError, match="n_angles"):
        outline_similarity(SHAPES[0], SHAPES[1], n_angles=0)


def test_table_covers_same_colour_pairs_and_is_read_only() -> None:
    table = similarity_table()
    expected = {
        (a.id, b.id) for c in COLOURS for a in shapes_of_colour(c) for b in shapes_of_colour(c)
    }
    assert set(table) == expected
    assert len(table) == 4 + 9 + 9 + 4
    for (a, b), v in table.items():
        assert table[(b, a)] == v
        assert 0.0 < v <= 1.0
        if a == b:
            assert v == pytest.approx(1.0, abs=1e-9)
    with pytest.raises(TypeError):
        table[("cross", "cross")] = 0.5  # type: ignore[index]
    assert similarity_table() is table


def test_docstring_table_matches_measurement() -> None:
    doc = similarity_module.__doc__ or ""
    rows = re.findall(r"^\s+(\w+)\s+(\w+) / (\w+)\s+([0-9.]+)\s+\(([0-9.]+)\)$", doc, re.M)
    assert len(rows) == 8
    table = similarity_table()
    for colour, a, b, sim, angle in rows:
        assert get_shape(a).colour == colour == get_shape(b).colour
        assert float(sim) == pytest.approx(table[(a, b)], abs=6e-5)
        measured = outline_similarity(get_shape(a), get_shape(b))[1]
        assert float(angle) == pytest.approx(measured, abs=6e-3)


def test_noisy_row_without_noise_is_exact() -> None:
    blue = shapes_of_colour("blue")
    true = get_shape("pentagon")
    row = noisy_similarity_row(true, blue, np.random.default_rng(0), 0.0)
    table = similarity_table()
    assert row.shape == (3,)
    assert row == pytest.approx([table[(true.id, c.id)] for c in blue])


def test_noisy_row_is_reproducible_and_clipped() -> None:
    red = shapes_of_colour("red")
    true = get_shape("star6")
    r1 = noisy_similarity_row(true, red, np.random.default_rng(7), 0.05)
    r2 = noisy_similarity_row(true, red, np.random.default_rng(7), 0.05)
    assert np.array_equal(r1, r2)
    big = noisy_similarity_row(true, red * 50, np.random.default_rng(1), 10.0)
    assert big.min() == 1e-3 and big.max() == 1.0
    assert np.all((big >= 1e-3) & (big <= 1.0))


def test_noisy_row_rejects_other_colours_and_negative_noise() -> None:
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match="is red"):
        noisy_similarity_row(get_shape("pentagon"), [get_shape("star5")], rng, 0.1)
    with pytest.raises(ValueError, match="noise"):
        noisy_similarity_row(get_shape("pentagon"), shapes_of_colour("blue"), rng, -0.1)
