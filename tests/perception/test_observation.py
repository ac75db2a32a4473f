"""Observations: JSON, blob ids across looks, and the executive's TableObservation."""

from __future__ import annotations

import json

import pytest

from tamp.domain.shapes import PIECE_HEIGHT
from tamp.errors import TampError
from tamp.perception.observation import (
    HeldView,
    PerceivedBlob,
    ShapeScore,
    TableView,
    assign_ids,
    resting_point,
    table_observation,
)


def _blob(colour: str, x: float, y: float, scores: tuple[tuple[str, float], ...]) -> PerceivedBlob:
    z = 0.72 + PIECE_HEIGHT / 2
    return PerceivedBlob(
        colour, (x, y, z), (x, y, z + PIECE_HEIGHT / 2), (100.0, 100.0), 300,
        tuple(ShapeScore(s, v, 10.0) for s, v in scores),
    )  # fmt: skip


VIEW = TableView(
    (
        _blob("blue", 0.60, 0.00, (("pentagon", 0.9), ("trapezium", 0.95))),
        _blob("blue", 0.70, 0.10, (("pentagon", 0.97), ("trapezium", 0.9))),
        _blob("red", 0.80, 0.20, (("star5", 0.9),)),
    )
)


def test_the_best_shape_and_the_json_of_a_view() -> None:
    assert VIEW.blobs[0].best.shape == "trapezium" and VIEW.blobs[1].best.shape == "pentagon"
    doc = json.loads(json.dumps(VIEW.to_json()))
    assert doc["view"] == "table" and len(doc["blobs"]) == 3
    assert doc["blobs"][0]["similarity"] == {"pentagon": 0.9, "trapezium": 0.95}
    assert doc["blobs"][0]["best"] == "trapezium"
    with pytest.raises(TampError, match="found"):
        HeldView("show", "found", None)


def test_ids_follow_the_blobs_from_look_to_look_and_new_blobs_get_fresh_ones() -> None:
    first = assign_ids(VIEW)
    assert first == {0: "d1", 1: "d2", 2: "d3"}
    known = {first[i]: (b.colour, resting_point(b)) for i, b in enumerate(VIEW.blobs)}
    # The next look finds the blobs in another order, slightly moved, plus a green one.
    moved = TableView(
        (
            _blob("green", 0.9, 0.3, (("triangle", 0.9),)),
            _blob("blue", 0.701, 0.099, (("pentagon", 0.97),)),
            _blob("red", 0.802, 0.2, (("star5", 0.9),)),
            _blob("blue", 0.6, 0.001, (("pentagon", 0.9),)),
        )
    )
    ids = assign_ids(moved, known)
    assert ids == {1: "d2", 2: "d3", 3: "d1", 0: "d4"}
    obs = table_observation(moved, ids)
    assert dict(obs.centroids)["d2"] == pytest.approx((0.701, 0.099, 0.72))  # on the table
