"""From measured samples to the fields of a noise model (``tamp.domain.noise_model``).

Both worlds' calibrations (``tamp calibrate``) measure the same things and fit them here:

* ``split_errors``: repeated looks at still scenes. The random part is the pooled
  within-scene standard deviation per axis; the floor is what stays: the RMS per axis of
  the scene means, less the random part's share of it (var(mean) = floor^2 + random^2 / n),
  and none where that is within three standard errors of none. Positions are fitted in the
  table plane (``PLANE``, x and y): the grasp's and the cavity's tolerances apply there,
  and a piece rests on the table, whose height the depth image fixes far better (the
  rendered Kinect: 0.05 mm against 0.6 mm in the plane), so pooling the height in would
  make the belief too sure of the plane.
* ``pair_stats`` and ``fit_similarity``: the similarity rows per true shape, and the
  likelihood the exact match posterior uses (means by least squares on the outline
  similarities, the std that gives the true shapes the most posterior probability).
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
from tamp.domain.similarity import expected_similarity, similarity_table

Row = Mapping[str, float]
"""One similarity row: template -> similarity."""
InsertionJudge = Callable[[str, float, float, float], bool]
"""(shape, x error m, y error m, rotation error deg) -> the piece goes in."""
Progress = Callable[[int, int], None]
"""Called with (done, total) as the scenes are measured."""
PLANE = slice(0, 2)
"""The position axes a noise model's table and in-hand errors are fitted on: x and y."""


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
    """The noise model of the samples (positions in the table plane, ``PLANE``)."""
    in_hand = (
        split_errors([np.asarray(e)[:, PLANE] for e in samples.in_hand])
        if samples.in_hand
        else ErrorModel(0.0, 0.0, 0)
    )
    return NoiseModel(
        made_by=made_by,
        table=split_errors([np.asarray(e)[:, PLANE] for e in samples.table]),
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
    # Without a floor each squared scene mean is random_var / n times a chi-square of one
    # degree (variance 2): within three of that mean's standard errors it is noise.
    if floor_var < 3.0 * math.sqrt(2.0 / len(squares)) * random_var / n_mean:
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
    """The likelihood's means by least squares: the own template's mean similarity
    (true_mean), and a line through the other templates' similarities against 1 - their
    outline similarity (intercept true_mean - gap, slope -slope); the RMS residual over all
    of them is the std (at least 1e-3)."""
    table = similarity_table()
    own, xs, ys = [], [], []
    for true, row in samples:
        for c, v in row.items():
            if c == true:
                own.append(float(v))
            else:
                xs.append(1.0 - table[(true, c)])
                ys.append(float(v))
    if not own:
        raise ValueError("fit_similarity needs a similarity of a blob to its own template")
    true_mean = min(1.0, max(1e-3, float(np.mean(own))))
    x, y = np.asarray(xs), np.asarray(ys)
    if len(x) > 1 and np.ptp(x) > 0:
        slope, intercept = (float(v) for v in np.polyfit(x, y, 1))
        slope = -slope
    else:
        slope, intercept = 0.0, float(np.mean(y)) if len(y) else true_mean
    slope = max(0.0, slope)
    gap = max(0.0, true_mean - intercept)
    sigma = _posterior_sigma(samples, true_mean, gap, slope)
    return SimilarityFit(round(true_mean, 6), round(slope, 6), round(sigma, 6), round(gap, 6))


SIGMAS = tuple(float(s) for s in np.geomspace(0.005, 0.5, 61))
"""The stds the likelihood's is chosen from."""


def _posterior_sigma(
    samples: Sequence[tuple[str, Row]], true_mean: float, gap: float, slope: float
) -> float:
    """The std whose posterior over a row's shapes (uniform prior) gives the true shapes the
    most probability: the least mean -log P(true shape | row) over the samples, so that the
    posterior is calibrated where the means misfit (the residual's RMS would make it
    unsure of rows it always gets right)."""
    cases = []
    for true, row in samples:
        shapes = sorted(row)
        if len(shapes) < 2:
            continue
        obs = np.array([row[c] for c in shapes])
        mu = np.array(
            [[expected_similarity(t, c, true_mean, gap, slope) for c in shapes] for t in shapes]
        )
        cases.append((shapes.index(true), ((obs[None, :] - mu) ** 2).sum(axis=1)))
    if not cases:
        return SIGMAS[-1]

    def loss(sigma: float) -> float:
        total = 0.0
        for k, sq in cases:
            ll = -0.5 * sq / sigma**2
            total += float(np.logaddexp.reduce(ll) - ll[k])
        return total

    return min(SIGMAS, key=loss)


@dataclass(frozen=True)
class HeldOutScene:
    """One held-out scene for the calibration report: a layout looked at ``looks`` times and
    one of its pieces (``shown``) held and shown ``looks`` times. Errors are estimate -
    truth per look (None for a piece the looks did not all find)."""

    shapes: tuple[str, ...]
    table_rows: tuple[Row | None, ...]
    table_errors: tuple[np.ndarray | None, ...]
    shown: int
    show_rows: tuple[Row, ...]
    rotation_errors: np.ndarray
    """(looks,) degrees."""
    hand_errors: np.ndarray
    """(looks, 3) metres: the held piece's place in the hand."""
