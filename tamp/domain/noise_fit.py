"""From measured samples to the fields of a noise model (``tamp.domain.noise_model``).

Both worlds' calibrations (``tamp calibrate``) measure the same things and fit them here:

* ``split_errors``: repeated looks at still scenes. The random part is the pooled
  within-scene standard deviation per axis; the floor is what stays: the RMS per axis of
  the scene means, less the random part's share of it (var(mean) = floor^2 + random^2 / n),
  and none where that is within three standard errors of none.
* ``pair_stats`` and ``fit_similarity``: the similarity rows per true shape, and the
  likelihood the exact match posterior uses (a least-squares line through the outline
  similarities, the residual's RMS as its std).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from tamp.domain.noise_model import (
    ErrorModel,
    InsertionCounts,
    NoiseModel,
    PairStats,
    Provenance,
    SimilarityFit,
    Tolerance,
)
from tamp.domain.shapes import SHAPE_IDS
from tamp.domain.similarity import similarity_table

Row = Mapping[str, float]
"""One similarity row: template -> similarity."""
InsertionJudge = Callable[[str, float, float, float], bool]
"""(shape, x error m, y error m, rotation error deg) -> the piece goes in."""
Progress = Callable[[int, int], None]
"""Called with (done, total) as the scenes are measured."""


@dataclass
class Samples:
    """What a calibration measured, before it is fitted."""

    table: list[np.ndarray] = field(default_factory=list)
    """One (looks, 3) array of position errors (m) per piece and scene."""
    show: list[np.ndarray] = field(default_factory=list)
    """One (looks,) array of rotation errors (deg) per shown piece."""
    in_hand: list[np.ndarray] = field(default_factory=list)
    """One (looks, 3) array of in-hand position errors (m) per shown piece."""
    rows: dict[str, list[tuple[str, Row]]] = field(
        default_factory=lambda: {"table": [], "show": []}
    )
    insertion: dict[str, list[bool]] = field(default_factory=dict)


def fit(
    samples: Samples,
    made_by: Provenance,
    tolerances: dict[str, Tolerance],
    grasp_tolerance_m: float,
) -> NoiseModel:
    """The noise model of the samples."""
    in_hand = split_errors(samples.in_hand) if samples.in_hand else ErrorModel(0.0, 0.0, 0)
    return NoiseModel(
        made_by=made_by,
        table=split_errors(samples.table),
        show=split_errors(samples.show),
        in_hand=in_hand,
        grasp_tolerance_m=grasp_tolerance_m,
        tolerances=tolerances,
        fit=fit_similarity(samples.rows["show"] + samples.rows["table"]),
        rows={view: pair_stats(rows) for view, rows in samples.rows.items()},
        insertion={
            s: InsertionCounts(len(v), sum(v)) for s, v in sorted(samples.insertion.items())
        },
    )


def insertion_trials(
    judge: InsertionJudge,
    tolerances: dict[str, Tolerance],
    trials: int,
    rng: np.random.Generator,
    samples: Samples,
) -> None:
    """``trials`` insertions per shape at pose errors drawn uniformly up to twice the
    shape's tolerance (a direction uniform in the plane), judged by ``judge``."""
    for shape in SHAPE_IDS:
        tol = tolerances[shape]
        out = samples.insertion.setdefault(shape, [])
        for _ in range(trials):
            r = 2.0 * tol.position_m * math.sqrt(rng.random())
            phi = rng.uniform(0.0, 2.0 * math.pi)
            angle = rng.uniform(-2.0, 2.0) * tol.rotation_deg
            out.append(judge(shape, r * math.cos(phi), r * math.sin(phi), angle))


def split_errors(series: Sequence[npt.ArrayLike]) -> ErrorModel:
    """Random part and floor of repeated looks: each series one scene's errors, (n, axes)
    or (n,), observed n >= 2 times. Both are per axis, averaged over the axes in variance."""
    arrays = [np.atleast_2d(np.asarray(s, dtype=np.float64).T).T for s in series]
    arrays = [a for a in arrays if len(a) >= 2]
    if not arrays:
        raise ValueError("split_errors needs a scene observed at least twice")
    dev = [a - a.mean(axis=0) for a in arrays]
    dof = sum(len(a) - 1 for a in arrays)
    random_var = sum(float(np.sum(d * d)) for d in dev) / (dof * arrays[0].shape[1])
    squares = np.array([a.mean(axis=0) for a in arrays]).ravel() ** 2
    n_mean = float(np.mean([len(a) for a in arrays]))
    floor_var = float(np.mean(squares)) - random_var / n_mean
    # A floor within three standard errors of none is sampling noise of the scene means.
    if floor_var < 3.0 * float(np.std(squares)) / math.sqrt(len(squares)):
        floor_var = 0.0
    samples = sum(len(a) for a in arrays)
    return ErrorModel(math.sqrt(random_var), math.sqrt(floor_var), samples)


def pair_stats(samples: Sequence[tuple[str, Row]]) -> dict[str, dict[str, PairStats]]:
    """true shape -> template -> mean, std (ddof 1; 0 for one sample) and count."""
    values: dict[str, dict[str, list[float]]] = {}
    for true, row in samples:
        for c, v in row.items():
            values.setdefault(true, {}).setdefault(c, []).append(float(v))
    return {
        t: {
            c: PairStats(float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else 0.0, len(v))
            for c, v in row.items()
        }
        for t, row in values.items()
    }


def fit_similarity(samples: Sequence[tuple[str, Row]]) -> SimilarityFit:
    """The line mean = true_mean - slope * (1 - sim(true, template)) through every sampled
    similarity, and the RMS residual as the std (at least 1e-3)."""
    table = similarity_table()
    xs, ys = [], []
    for true, row in samples:
        for c, v in row.items():
            xs.append(1.0 - table[(true, c)])
            ys.append(float(v))
    if not xs:
        raise ValueError("fit_similarity needs at least one similarity")
    x, y = np.asarray(xs), np.asarray(ys)
    if np.ptp(x) > 0:
        slope, intercept = np.polyfit(x, y, 1)
        slope = -float(slope)
    else:
        slope, intercept = 0.0, float(np.mean(y))
    true_mean = min(1.0, max(1e-3, float(intercept)))
    slope = max(0.0, slope)
    residual = y - (true_mean - slope * x)
    sigma = max(1e-3, float(np.sqrt(np.mean(residual**2))))
    return SimilarityFit(round(true_mean, 6), round(slope, 6), round(sigma, 6))
