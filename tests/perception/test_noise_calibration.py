"""The committed noise models (tamp/data/noise-models/) against what they set and a fresh
measurement of a small part of the rendered world's calibration."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tamp.belief import k_min, m_min
from tamp.domain import noise_model as nm
from tamp.domain.params import Params
from tamp.domain.shapes import SHAPE_IDS

MODELS = Path(__file__).resolve().parents[2] / "tamp" / "data" / "noise-models"


@pytest.mark.parametrize("name", ["abstract", "drake-default", "drake-hard"])
def test_committed_models_load_and_say_where_they_came_from(name: str) -> None:
    model = nm.load(MODELS / f"{name}.json")
    world, _, profile = name.partition("-")
    assert model.made_by.world == world and model.made_by.profile == (profile or "default")
    assert model.made_by.command.startswith("tamp calibrate --world")
    assert set(model.tolerances) == set(SHAPE_IDS)


def test_the_rendered_world_needs_one_look_of_each_kind() -> None:
    model = nm.load(MODELS / "drake-default.json")
    assert model.table.floor > 2 * model.table.random  # the bias dominates: more looks do little
    for shape in SHAPE_IDS:
        p = nm.apply(model, Params(), [shape])
        assert (k_min(p), m_min(p)) == (1, 1), shape
    thesis = nm.load(MODELS / "abstract.json")
    p = nm.apply(thesis, Params(), list(SHAPE_IDS))
    assert (k_min(p), m_min(p)) == (8, 4)  # the abstract world is the thesis's


@pytest.mark.slow
def test_a_fresh_measurement_agrees_with_the_committed_model() -> None:
    from tamp.perception.calibrate import measure_rendered

    model = nm.load(MODELS / "drake-default.json")
    samples = measure_rendered(3, 3, nm.load(MODELS / "drake-default.json").made_by.seeds[0])
    errors = np.concatenate(samples.table)
    rms = float(np.sqrt(np.mean(errors**2)))
    scale = float(np.hypot(model.table.floor, model.table.random))
    assert 0.3 * scale < rms < 3 * scale
    rows = samples.rows["show"]
    assert rows and all(max(row, key=row.__getitem__) == true for true, row in rows)
