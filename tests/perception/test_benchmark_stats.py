"""The perception benchmark's statistics (tamp.perception.benchmark), on made-up series."""

from __future__ import annotations

import numpy as np
import pytest

from tamp.perception.benchmark import (
    THESIS_PENTAGON_ROW,
    fusion_curves,
    position_stats,
    rotation_stats,
    sharpened_entropy,
    summarise,
)
from tamp.perception.measure import PieceTrial


def test_position_stats_split_the_spread_from_the_bias() -> None:
    rng = np.random.default_rng(0)
    series = [np.array([0.001, 0.0, 0.0]) + 0.0002 * rng.normal(size=(40, 3)) for _ in range(20)]
    s = position_stats(series)
    assert s["std_m"][0] == pytest.approx(0.0002, rel=0.1)
    assert s["bias_m"][0] == pytest.approx(0.001, rel=0.05)
    assert s["series"] == 20
    r = rotation_stats([np.full(5, 0.5), np.full(5, -0.5)])
    assert (r["std_deg"], r["bias_deg"], r["rms_deg"]) == (0.0, 0.0, 0.5)


def test_fusion_curves_level_off_at_the_bias() -> None:
    rng = np.random.default_rng(1)
    series = [0.3 + rng.normal(size=24) for _ in range(200)]
    total, random = fusion_curves(series, 12)
    assert total[-1] == pytest.approx(np.sqrt(0.3**2 + 1 / 12), abs=0.04)  # the bias stays
    assert random[-1] < random[0] / 2  # the random part averages away


def test_summarise_counts_and_the_thesis_entropy() -> None:
    trials = [
        PieceTrial("table", "cross", True, True, "cross", (), (0.001, 0.0, 0.0), 1.0),
        PieceTrial("table", "star5", False),
    ]
    s = summarise(trials, spurious=1)
    assert (s["pieces"], s["found"], s["precision"], s["recall"]) == (2, 1, 0.5, 0.5)
    assert s["per_shape"]["cross"] == {"trials": 1, "identity": 1}
    assert sharpened_entropy(list(THESIS_PENTAGON_ROW.values())) == pytest.approx(0.91, abs=0.01)
