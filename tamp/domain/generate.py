"""Seeded generation of problem instances.

A generated instance picks N of the ten shapes, hides them behind anonymous blobs
``d1 .. dN`` in a shuffled order, places them on the table without overlap and
draws each blob's similarity row from the outline confusion model of
``tamp.domain.similarity`` (the XOR overlap of the best-rotated outlines) plus Gaussian
perception noise, so similar shapes of one colour are genuinely confusable.
The same arguments always give the same instance, byte for byte.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tamp.domain.instance import COLOURS, Blob, BlobTruth, Instance, ShapeRef, Truth
from tamp.domain.params import DEFAULT_NOISE, Params
from tamp.domain.scene import MIN_SEPARATION, TABLE_REGION, TABLE_TOP_Z
from tamp.domain.shapes import SHAPES, Shape, shapes_of_colour
from tamp.domain.similarity import noisy_similarity_row
from tamp.errors import TampError

_DECIMALS = 6


def generate(
    pieces: int,
    seed: int,
    colours: Sequence[str] | None = None,
    noise: float = DEFAULT_NOISE,
    params: Params | None = None,
    name: str | None = None,
) -> Instance:
    """A random instance with ``pieces`` pieces drawn from the shapes of ``colours``."""
    pool = _pool(colours)
    if not 1 <= pieces <= len(pool):
        raise TampError(
            f"--pieces must lie in 1..{len(pool)} for colours {sorted({s.colour for s in pool})}, "
            f"got {pieces}"
        )
    if noise < 0:
        raise TampError(f"--noise must be non-negative, got {noise}")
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
        S[i, cols] = noisy_similarity_row(true, [chosen[j] for j in cols], rng, noise)
    positions = _positions(pieces, rng)
    truth = Truth(
        tuple(
            BlobTruth(
                blob=b.id,
                shape=s.id,
                position=(
                    round(float(x), _DECIMALS),
                    round(float(y), _DECIMALS),
                    TABLE_TOP_Z,
                ),
                rotation_deg=round(float(rng.uniform(0.0, s.period_deg)), _DECIMALS),
            )
            for b, s, (x, y) in zip(blobs, blob_shapes, positions, strict=True)
        )
    )
    return Instance(
        name=name or f"gen-n{pieces}-s{seed}",
        blobs=blobs,
        shapes=shapes,
        similarity=tuple(tuple(round(float(v), _DECIMALS) for v in row) for row in S),
        params=params or Params(),
        truth=truth,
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
