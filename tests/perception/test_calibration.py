"""The committed perception model (tamp/data/similarity_model.json) and benchmark figures
(bench/results/perception.json) against a fresh run of a small part of each, and
``tamp generate --noise-model measured``, which draws from that model."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tamp.cli.main import main as tamp_main
from tamp.domain.generate import generate, measured_similarity
from tamp.domain.shapes import SHAPES, shapes_of_colour
from tamp.perception.calibrate import MODEL_PATH, TABLE_SEEDS
from tamp.perception.camera import KinectNoise, StationCamera
from tamp.perception.measure import table_trial
from tamp.perception.pipeline import Pipeline
from tamp.perception.scenes import generated_layout

BENCH = Path(__file__).resolve().parents[2] / "bench" / "results" / "perception.json"


@pytest.fixture(scope="module")
def model() -> dict:  # type: ignore[type-arg]
    return json.loads(MODEL_PATH.read_text())


def test_the_model_covers_every_pair_of_every_colour_and_ranks_the_truth_first(
    model: dict,  # type: ignore[type-arg]
) -> None:
    for view in ("table", "show"):
        sims = model["views"][view]["similarity"]
        for s in SHAPES:
            row = sims[s.id]
            assert set(row) == {c.id for c in shapes_of_colour(s.colour)}
            assert all(
                0 < v["mean"] <= 1 and v["std"] >= 0 and v["count"] >= 5 for v in row.values()
            )
            assert max(row, key=lambda c: row[c]["mean"]) == s.id, (view, s.id)
        assert model["views"][view]["identity_accuracy"] >= 0.9


def test_a_fresh_observation_agrees_with_the_committed_table(
    model: dict,  # type: ignore[type-arg]
    cam: StationCamera,
    pipeline: Pipeline,
) -> None:
    """One calibration layout again (ten pieces, the calibration's seed): each similarity
    lies within four standard deviations (at least 0.02) of the committed mean."""
    layout = generated_layout(10, TABLE_SEEDS + 9)
    (trial,), _ = table_trial(cam, pipeline, layout, KinectNoise(), np.random.default_rng(9))
    sims = model["views"]["table"]["similarity"]
    for p in trial.pieces:
        assert p.found
        for cand, value in p.similarities:
            ref = sims[p.shape][cand]
            assert abs(value - ref["mean"]) <= max(4 * ref["std"], 0.02), (p.shape, cand)


def test_the_committed_benchmark_layouts_repeat(cam: StationCamera, pipeline: Pipeline) -> None:
    """The benchmark's first layouts again: the same pieces found, none spurious, the same
    identities (the noise draws differ; the counts must not)."""
    layouts = json.loads(BENCH.read_text())["layouts"]
    for entry in layouts[:3]:
        layout = generated_layout(entry["pieces"], entry["seed"])
        (trial,), _ = table_trial(cam, pipeline, layout, KinectNoise(), np.random.default_rng(0))
        found = sum(p.found for p in trial.pieces)
        identity = sum(p.identity_ok for p in trial.pieces)
        assert (found, trial.spurious, identity) == (
            entry["found"], entry["spurious"], entry["identity"],
        )  # fmt: skip


def test_measured_rows_draw_around_the_measured_means() -> None:
    table = measured_similarity("table")
    draws: dict[tuple[str, str], list[float]] = {}
    for seed in range(40):
        inst = generate(10, seed, noise_model="measured")
        assert inst.name == f"gen-n10-s{seed}-measured"
        assert inst.truth is not None
        shape_ids = [s.id for s in inst.shapes]
        for blob, row in zip(inst.truth.blobs, inst.similarity, strict=True):
            for j, v in enumerate(row):
                if v > 0:
                    draws.setdefault((blob.shape, shape_ids[j]), []).append(v)
    for pair, values in draws.items():
        mean, std = table.pairs[pair]
        assert abs(np.mean(values) - mean) <= 4 * std / np.sqrt(len(values)) + 1e-3, pair


def test_the_layout_of_a_seed_does_not_depend_on_the_model() -> None:
    a, b = generate(7, 3), generate(7, 3, noise_model="measured")
    assert a.truth == b.truth and a.blobs == b.blobs and a.similarity != b.similarity


def test_the_cli_writes_a_measured_instance(tmp_path: Path) -> None:
    out = tmp_path / "m.json"
    assert tamp_main(["generate", "--pieces", "4", "--seed", "2", "--noise-model", "measured",
                      "-o", str(out)]) == 0  # fmt: skip
    assert json.loads(out.read_text())["name"] == "gen-n4-s2-measured"
