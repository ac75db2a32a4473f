"""Reliability figures and the noise fits they rest on."""

from __future__ import annotations

import numpy as np
import pytest

from tamp.bench.reliability import Cases, reliability
from tamp.domain.noise_fit import fit_similarity, split_errors


def test_ece_of_a_calibrated_and_an_unsure_predictor() -> None:
    rng = np.random.default_rng(0)
    p = rng.uniform(size=20_000)
    calibrated = Cases(tuple(p), tuple(int(x) for x in rng.uniform(size=len(p)) < p))
    assert calibrated.ece() < 0.02
    unsure = Cases((0.5,) * 100, (1,) * 100)
    xs, ys, ece, ns = reliability(unsure)
    assert (xs, ys, ns) == ([0.5], [1.0], [100]) and ece == pytest.approx(0.5)


def test_split_errors_tells_the_floor_from_the_random_part() -> None:
    rng = np.random.default_rng(1)
    bias = 0.002 * rng.normal(size=(300, 1, 3))
    series = list(bias + 0.001 * rng.normal(size=(300, 5, 3)))
    e = split_errors(series)
    assert e.random == pytest.approx(0.001, rel=0.05)
    assert e.floor == pytest.approx(0.002, rel=0.1)
    none = split_errors(list(0.001 * rng.normal(size=(300, 5, 3))))
    assert none.floor == 0.0


def test_similarity_fit_recovers_the_synthetic_model() -> None:
    from tamp.domain.generate import generate

    samples = []
    for seed in range(60):
        inst = generate(10, seed, noise=0.05)
        truth = {t.blob: t.shape for t in inst.truth.blobs}
        for i, b in enumerate(inst.blobs):
            row = {
                s.id: inst.similarity[i][j]
                for j, s in enumerate(inst.shapes)
                if s.colour == b.colour
            }
            samples.append((truth[b.id], row))
    fit = fit_similarity(samples)
    assert fit.gap == pytest.approx(0.0, abs=0.03) and fit.slope == pytest.approx(1.0, abs=0.1)
    assert 0.9 < fit.true_mean <= 1.0 and 0.02 < fit.sigma < 0.1


def test_positions_are_fitted_in_the_table_plane() -> None:
    """A height the table fixes does not make the belief surer of x and y."""
    from tamp.domain.noise_fit import Samples, fit
    from tamp.domain.noise_model import Provenance, Tolerance
    from tamp.domain.shapes import SHAPE_IDS

    rng = np.random.default_rng(2)
    errors = 0.001 * rng.normal(size=(200, 4, 3)) + 0.002 * rng.normal(size=(200, 1, 3))
    errors[:, :, 2] = 0.0
    samples = Samples(table=list(errors), show=list(rng.normal(size=(50, 4))))
    samples.rows["table"].append(("cross", {"cross": 0.9, "circular_sector": 0.7}))
    tol = {s: Tolerance(0.001, 1.0) for s in SHAPE_IDS}
    model = fit(samples, Provenance("test", (0,), "0", "abstract", "default"), tol, 0.005)
    assert model.table.random == pytest.approx(0.001, rel=0.05)
    assert model.table.floor == pytest.approx(0.002, rel=0.1)
