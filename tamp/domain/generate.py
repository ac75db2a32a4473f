"""Seeded generation of problem instances.

A generated instance picks N of the ten shapes, hides them behind anonymous blobs
``d1 .. dN`` in a shuffled order, places them on the table without overlap and
draws each blob's similarity row from the outline confusion model of
``tamp.domain.similarity`` (the XOR overlap of the best-rotated outlines) plus Gaussian
perception noise, so similar shapes of one colour are genuinely confusable.
With ``noise_model="measured"`` the rows come instead from what the perception
pipeline measured on rendered scenes (``tamp/data/similarity_model.json``, written by
``bench/calibrate_perception.py``): per true shape and candidate, the measured mean plus
the measured standard deviation times one normal draw. Both models draw once per
candidate, so the layout of a seed is the same under either.
The same arguments always give the same instance, byte for byte.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from typing import Literal

import numpy as np

from tamp.domain.instance import COLOURS, Blob, BlobTruth, Instance, ShapeRef, Truth
from tamp.domain.noise_model import NoiseModel as CalibratedModel
from tamp.domain.noise_model import apply
from tamp.domain.params import DEFAULT_NOISE, Params
from tamp.domain.precision import DECIMALS
from tamp.domain.scene import MIN_SEPARATION, TABLE_REGION, TABLE_TOP_Z
from tamp.domain.shapes import SHAPES, Shape, get_shape, shapes_of_colour
from tamp.domain.similarity import noisy_similarity_row
from tamp.errors import TampError

NoiseModel = Literal["synthetic", "measured"]
NOISE_MODELS: tuple[NoiseModel, ...] = ("synthetic", "measured")
MEASURED_MODEL = "similarity_model.json"
"""The calibrated model, a resource of the package's ``data`` folder."""


@dataclass(frozen=True)
class MeasuredSimilarity:
    """The pipeline's similarity in one view: (true, candidate) -> (mean, std)."""

    view: str
    pairs: Mapping[tuple[str, str], tuple[float, float]]

    def row(self, true: Shape, candidates: Sequence[Shape], rng: np.random.Generator) -> np.ndarray:
        """clip(mean + std * N(0, 1), 1e-3, 1) per candidate, one draw each, in order."""
        out = np.empty(len(candidates))
        for i, c in enumerate(candidates):
            if (true.id, c.id) not in self.pairs:
                raise TampError(
                    f"{MEASURED_MODEL} ({self.view} view) has no similarity of a {true.id} "
                    f"to the {c.id} template"
                )
            mean, std = self.pairs[(true.id, c.id)]
            out[i] = mean + std * rng.normal()
        return np.clip(out, 1e-3, 1.0)


def measured_similarity(view: str = "table") -> MeasuredSimilarity:
    """The calibrated similarity model of a view (``table``: the initial rows; ``show``: the
    rows a show observation returns)."""
    try:
        text = resources.files("tamp").joinpath("data", MEASURED_MODEL).read_text()
        views = json.loads(text)["views"]
        sims = views[view]["similarity"]
    except (OSError, KeyError, ValueError) as e:
        raise TampError(
            f"cannot read the {view!r} view of tamp/data/{MEASURED_MODEL}: {e}"
        ) from None
    pairs = {
        (t, c): (float(v["mean"]), float(v["std"]))
        for t, row in sims.items()
        for c, v in row.items()
    }
    return MeasuredSimilarity(view, pairs)


def generate(
    pieces: int,
    seed: int,
    colours: Sequence[str] | None = None,
    noise: float = DEFAULT_NOISE,
    params: Params | None = None,
    name: str | None = None,
    noise_model: NoiseModel | CalibratedModel = "synthetic",
) -> Instance:
    """A random instance with ``pieces`` pieces drawn from the shapes of ``colours``;
    ``noise_model`` picks the similarity model (``noise`` applies to the synthetic one).
    A calibrated model (``tamp.domain.noise_model``) gives the similarity rows of its table
    view and the instance's parameters (``noise_model.apply``)."""
    if isinstance(noise_model, CalibratedModel):
        inst = generate(pieces, seed, colours, noise, params, name, "synthetic")
        return _calibrated(inst, seed, noise_model, name)
    pool = _pool(colours)
    if not 1 <= pieces <= len(pool):
        raise TampError(
            f"--pieces must lie in 1..{len(pool)} for colours {sorted({s.colour for s in pool})}, "
            f"got {pieces}"
        )
    if noise < 0:
        raise TampError(f"--noise must be non-negative, got {noise}")
    if noise_model not in NOISE_MODELS:
        raise TampError(
            f"--noise-model must be one of {', '.join(NOISE_MODELS)}, got {noise_model!r}"
        )
    measured = measured_similarity("table") if noise_model == "measured" else None
    rng = np.random.default_rng(seed)
    chosen = sorted(
        (pool[i] for i in rng.choice(len(pool), size=pieces, replace=False)),
        key=lambda s: SHAPES.index(s),
    )
    order = rng.permutation(pieces)  # blob k shows the shape chosen[order[k]]
    blob_shapes = [chosen[i] for i in order]
    blobs = tuple(Blob(f"d{k + 1}", s.colour) for k, s in enumerate(blob_shapes))
    shapes = tuple(ShapeRef(s.id, s.colour) for s in chosen)

    S = np.zeros((pieces, pieces))
    for i, true in enumerate(blob_shapes):
        cols = [j for j, s in enumerate(chosen) if s.colour == true.colour]
        candidates = [chosen[j] for j in cols]
        S[i, cols] = (
            noisy_similarity_row(true, candidates, rng, noise)
            if measured is None
            else measured.row(true, candidates, rng)
        )
    positions = _positions(pieces, rng)
    truth = Truth(
        tuple(
            BlobTruth(
                blob=b.id,
                shape=s.id,
                position=(
                    round(float(x), DECIMALS),
                    round(float(y), DECIMALS),
                    TABLE_TOP_Z,
                ),
                rotation_deg=round(float(rng.uniform(0.0, s.period_deg)), DECIMALS),
            )
            for b, s, (x, y) in zip(blobs, blob_shapes, positions, strict=True)
        )
    )
    suffix = "" if noise_model == "synthetic" else f"-{noise_model}"
    return Instance(
        name=name or f"gen-n{pieces}-s{seed}{suffix}",
        blobs=blobs,
        shapes=shapes,
        similarity=tuple(tuple(round(float(v), DECIMALS) for v in row) for row in S),
        params=params or Params(),
        truth=truth,
    )


def _calibrated(inst: Instance, seed: int, model: CalibratedModel, name: str | None) -> Instance:
    """``inst`` (its layout and truth) with the rows and parameters of a calibrated model.

    The rows are drawn afresh from the seed's own stream, one draw per candidate in the
    synthetic model's order, so the layout of a seed is the same under every model."""
    assert inst.truth is not None
    rng = np.random.default_rng([seed, 1])
    measured = model.similarity("table")
    truth = {t.blob: t.shape for t in inst.truth.blobs}
    S = np.zeros((inst.n, inst.n))
    for i, b in enumerate(inst.blobs):
        cols = [j for j, s in enumerate(inst.shapes) if s.colour == b.colour]
        candidates = [get_shape(inst.shapes[j].id) for j in cols]
        S[i, cols] = measured.row(get_shape(truth[b.id]), candidates, rng)
    return inst.replace(
        name=name or f"{inst.name}-calibrated",
        similarity=tuple(tuple(round(float(v), DECIMALS) for v in row) for row in S),
        params=apply(model, inst.params, [s.id for s in inst.shapes]),
    )


def _pool(colours: Sequence[str] | None) -> list[Shape]:
    if not colours:
        return list(SHAPES)
    pool: list[Shape] = []
    for c in colours:
        if c not in COLOURS:
            raise TampError(f"--colours: unknown colour {c!r} (choose from {', '.join(COLOURS)})")
        pool.extend(s for s in shapes_of_colour(c) if s not in pool)
    return pool


def _positions(n: int, rng: np.random.Generator) -> list[tuple[float, float]]:
    """Rejection-sample n table positions at least MIN_SEPARATION apart."""
    (x0, x1), (y0, y1) = TABLE_REGION
    out: list[tuple[float, float]] = []
    for _ in range(100_000):
        if len(out) == n:
            return out
        p = (float(rng.uniform(x0, x1)), float(rng.uniform(y0, y1)))
        if all(np.hypot(p[0] - q[0], p[1] - q[1]) >= MIN_SEPARATION for q in out):
            out.append(p)
    raise TampError(f"cannot place {n} pieces {MIN_SEPARATION} m apart on the table")
