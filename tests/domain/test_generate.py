"""Seeded instance generation: deterministic, always valid, and genuinely confusable."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tamp.domain.generate import generate
from tamp.domain.instance import SHAPE_COLOURS, Instance, dumps, loads
from tamp.domain.params import Params
from tamp.domain.scene import TABLE_REGION, TABLE_TOP_Z
from tamp.domain.shapes import SHAPE_IDS, shapes_of_colour
from tamp.errors import TampError

SEEDS = range(200)
# Positions are rounded to 6 decimals after the separation check, which can shorten a
# centre distance by at most sqrt(2) * 0.5e-6.
_ROUNDING = 1e-6


def _pieces(seed: int) -> int:
    return 1 + seed % 10


def test_same_seed_same_bytes() -> None:
    for pieces, seed in [(1, 0), (4, 17), (10, 3)]:
        assert dumps(generate(pieces, seed)) == dumps(generate(pieces, seed))


def test_different_seeds_differ() -> None:
    # The name embeds the seed, so fix it to compare the content only.
    a = dumps(generate(6, 1, name="x"))
    b = dumps(generate(6, 2, name="x"))
    assert a != b


def test_name_and_params() -> None:
    inst = generate(4, 17)
    assert inst.name == "gen-n4-s17"
    assert inst.params == Params()
    assert generate(4, 17, name="mine").name == "mine"
    params = Params(p=2.0, zeta=0.3)
    assert generate(4, 17, params=params).params == params


def test_round_trip() -> None:
    for seed in range(20):
        inst = generate(_pieces(seed), seed)
        text = dumps(inst)
        assert loads(text) == inst
        assert dumps(loads(text)) == text


def _check_valid(inst: Instance, pieces: int) -> None:
    assert inst.n == pieces
    assert [b.id for b in inst.blobs] == [f"d{k + 1}" for k in range(pieces)]
    shape_ids = [s.id for s in inst.shapes]
    assert len(set(shape_ids)) == pieces
    assert all(s.colour == SHAPE_COLOURS[s.id] for s in inst.shapes)
    # Construction validated it; an independent rebuild from JSON must too.
    assert loads(dumps(inst)) == inst

    truth = inst.truth
    assert truth is not None
    assert sorted(t.blob for t in truth.blobs) == sorted(b.id for b in inst.blobs)
    assert sorted(t.shape for t in truth.blobs) == sorted(shape_ids)  # each shape once
    for t in truth.blobs:
        blob = inst.blobs[inst.blob_index(t.blob)]
        assert blob.colour == SHAPE_COLOURS[t.shape]

    S = inst.S
    assert np.all((S >= 0.0) & (S <= 1.0))
    for i, b in enumerate(inst.blobs):
        for j, s in enumerate(inst.shapes):
            if b.colour != s.colour:
                assert S[i, j] == 0.0
            else:
                assert S[i, j] > 0.0

    (x0, x1), (y0, y1) = TABLE_REGION
    pos = [t.position for t in truth.blobs]
    for x, y, z in pos:
        assert x0 <= x <= x1 and y0 <= y <= y1 and z == TABLE_TOP_Z
    for a in range(len(pos)):
        for b in range(a + 1, len(pos)):
            d = math.hypot(pos[a][0] - pos[b][0], pos[a][1] - pos[b][1])
            assert d >= 0.08 - 2 * _ROUNDING, (inst.name, a, b, d)


def test_every_generated_instance_is_valid() -> None:
    for seed in SEEDS:
        _check_valid(generate(_pieces(seed), seed), _pieces(seed))


def test_all_ten_pieces_uses_every_shape() -> None:
    inst = generate(10, 5)
    assert sorted(s.id for s in inst.shapes) == sorted(SHAPE_IDS)


@pytest.mark.parametrize(
    ("colours", "pieces"), [(["blue"], 3), (["yellow"], 2), (["red", "green"], 5), (["green"], 1)]
)
def test_colour_restriction(colours: list[str], pieces: int) -> None:
    allowed = {s.id for c in colours for s in shapes_of_colour(c)}
    for seed in range(10):
        inst = generate(pieces, seed, colours=colours)
        _check_valid(inst, pieces)
        assert {s.id for s in inst.shapes} <= allowed
        assert {b.colour for b in inst.blobs} <= set(colours)
    if pieces == len(allowed):
        assert {s.id for s in generate(pieces, 0, colours=colours).shapes} == allowed


@pytest.mark.parametrize(
    "kwargs",
    [
        {"pieces": 0, "seed": 0},
        {"pieces": -1, "seed": 0},
        {"pieces": 11, "seed": 0},
        {"pieces": 3, "seed": 0, "colours": ["yellow"]},  # only two yellow shapes
        {"pieces": 2, "seed": 0, "colours": ["purple"]},
        {"pieces": 2, "seed": 0, "colours": ["blue", "purple"]},
        {"pieces": 2, "seed": 0, "noise": -0.1},
    ],
)
def test_bad_arguments(kwargs: dict[str, object]) -> None:
    with pytest.raises(TampError):
        generate(**kwargs)  # type: ignore[arg-type]


def _argmax_misses(noise: float) -> int:
    """How many blue blobs, over the seeds, are most similar to a shape not their own."""
    misses = 0
    for seed in SEEDS:
        inst = generate(3, seed, colours=["blue"], noise=noise)
        assert inst.truth is not None
        for i, blob in enumerate(inst.blobs):
            true = inst.truth.shape_of(blob.id)
            best = inst.shapes[int(np.argmax(inst.S[i]))].id
            misses += best != true
    return misses


def test_similar_shapes_are_confusable() -> None:
    assert _argmax_misses(0.1) >= 1


def test_noise_free_argmax_is_the_true_shape() -> None:
    assert _argmax_misses(0.0) == 0
