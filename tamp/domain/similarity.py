"""Shape confusion model grounded in the real outlines (thesis section 5.3.4, eq. 5.1).

The thesis rotates a template over a detected blob and counts differing pixels; here the
same measure is computed exactly on the normalised outlines of ``tamp.domain.shapes``:

    sim(a, b) = 1 - min_θ area(a XOR R(θ) b) / (π r²),   r = 1,

both outlines centred on their area centroids with circumradius 1. The XOR area as a
function of θ is invariant under rotations by the period of a and by the period of b, hence
under the cyclic group of order lcm(order a, order b); the search therefore covers
[0, 360 / lcm) (a sub-interval of the period of b), on a grid refined by a bounded scalar
minimisation. The measure is symmetric: sim(a, b) == sim(b, a) exactly.

Measured within-colour similarities (n_angles = 360; in brackets the best angle of b onto
a in degrees; printed by ``python -m tamp.domain.similarity``):

    yellow  cross / circular_sector       0.7148   (0.00)
    blue    pentagon / trapezium          0.6893   (36.00)
    blue    pentagon / trapezoid          0.5339   (40.74)
    blue    trapezium / trapezoid         0.8339   (353.39)
    red     star5 / star6                 0.7864   (0.00)
    red     star5 / star8                 0.7810   (0.00)
    red     star6 / star8                 0.7869   (0.00)
    green   triangle / hexagon            0.5865   (0.00)

Every off-diagonal value is far above 0, so no template is ever ruled out by its outline
alone: the blue trio is genuinely confusable (trapezium / trapezoid most of all), and the
pentagon ranks trapezium above trapezoid, as the thesis measured on a real pentagon blob
(0.92 / 0.82 / 0.68; not directly comparable: a real blob against templates scaled to equal
area, where we scale outlines to circumradius 1 per docs/scene.md section 6). This
"benevolence" is why the thesis sharpens similarities with an exponent p (eq. 5.2,
``tamp.domain.params``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from functools import lru_cache
from types import MappingProxyType

import numpy as np
import numpy.typing as npt
import shapely
from scipy.optimize import minimize_scalar

from tamp.domain.shapes import COLOURS, SHAPES, Shape, shapes_of_colour

_UNIT_DISC_AREA = math.pi  # π r² with r = 1


def _rotated(outline: npt.NDArray[np.float64], angle_deg: npt.ArrayLike) -> np.ndarray:
    """Outline rotated counter-clockwise by each angle: (len(angles), N, 2)."""
    t = np.radians(np.atleast_1d(np.asarray(angle_deg, dtype=np.float64)))
    c, s = np.cos(t)[:, None], np.sin(t)[:, None]
    x, y = outline[None, :, 0], outline[None, :, 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


def _xor_areas(a: Shape, b: Shape, angles_deg: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """area(a XOR R(θ) b) for each θ, via area(a) + area(b) - 2 area(a ∩ R(θ) b).

    The intersection form is exact for identical outlines (no sliver artefacts).
    """
    pa = shapely.Polygon(a.outline)
    pbs = shapely.polygons(_rotated(np.array(b.outline, dtype=np.float64), angles_deg))
    inter = shapely.area(shapely.intersection(pa, pbs))
    out: npt.NDArray[np.float64] = pa.area + shapely.area(pbs) - 2.0 * inter
    return np.maximum(out, 0.0)


def _search_period(a: Shape, b: Shape) -> float:
    """Period (degrees) of θ -> area(a XOR R(θ) b): 360 / lcm of the two symmetry orders."""
    return 360.0 / math.lcm(a.symmetry, b.symmetry)


@lru_cache(maxsize=1024)
def _align(a: Shape, b: Shape, n_angles: int) -> tuple[float, float]:
    """(min XOR area, its angle in [0, period)) for b rotated onto a."""
    period = _search_period(a, b)
    m = max(1, math.ceil(n_angles * period / 360.0))
    step = period / m
    grid = np.arange(m, dtype=np.float64) * step
    xors = _xor_areas(a, b, grid)
    i = int(np.argmin(xors))
    best_angle, best_xor = float(grid[i]), float(xors[i])
    if best_xor > 0.0:
        res = minimize_scalar(
            lambda t: float(_xor_areas(a, b, t)[0]),
            bounds=(best_angle - step, best_angle + step),
            method="bounded",
            options={"xatol": 1e-7},
        )
        # Keep the grid angle unless refinement truly improves on it (not by rounding noise),
        # so exact grid alignments such as 0 stay exact.
        if float(res.fun) < best_xor - 1e-12:
            best_angle, best_xor = float(res.x), float(res.fun)
    return best_xor, _wrap(best_angle, period)


def _wrap(angle: float, period: float) -> float:
    """Angle reduced to [0, period), with values within 1e-9 of the period folded to 0."""
    angle %= period
    return 0.0 if period - angle < 1e-9 else angle


def _key(s: Shape) -> tuple[str, str, int, tuple[tuple[float, float], ...]]:
    return (s.id, s.colour, s.symmetry, s.outline)


def outline_similarity(a: Shape, b: Shape, n_angles: int = 360) -> tuple[float, float]:
    """(similarity, best angle in degrees) of outline b rotated onto outline a (eq. 5.1).

    ``n_angles`` is the grid resolution over a full turn (step 360 / n_angles degrees)
    before refinement. The best angle θ minimises area(a XOR R(θ) b) and lies in
    [0, 360 / lcm(order a, order b)) ⊆ [0, period of b). Rotating a copy of a shape by α
    and matching it against the original recovers α modulo the shape's period.
    """
    if n_angles < 1:
        raise ValueError(f"n_angles must be >= 1, got {n_angles}")
    # Compute in a canonical order so that sim(a, b) == sim(b, a) bit for bit; the angle of
    # a onto b is minus that of b onto a.
    if _key(a) <= _key(b):
        xor, angle = _align(a, b, n_angles)
    else:
        xor, back = _align(b, a, n_angles)
        period = _search_period(a, b)
        angle = _wrap(-back, period)
    sim = min(1.0, max(0.0, 1.0 - xor / _UNIT_DISC_AREA))
    return sim, angle


@lru_cache(maxsize=1)
def _table() -> Mapping[tuple[str, str], float]:
    table = {
        (a.id, b.id): outline_similarity(a, b)[0]
        for colour in COLOURS
        for a in shapes_of_colour(colour)
        for b in shapes_of_colour(colour)
    }
    return MappingProxyType(table)


def similarity_table() -> Mapping[tuple[str, str], float]:
    """Read-only map (id a, id b) -> similarity for every ordered same-colour pair, diagonal
    included (computed once; the outlines are immutable)."""
    return _table()


def expected_similarity(
    true: str, template: str, true_mean: float, gap: float, slope: float
) -> float:
    """The mean similarity of a blob of shape ``true`` to ``template`` in the calibrated
    likelihood (docs/domain-rules.md): ``true_mean`` for its own template, else
    ``true_mean - gap - slope * (1 - sim(true, template))``. The thesis's synthetic model
    is true_mean = 1, gap = 0, slope = 1: the outline similarity itself."""
    if true == template:
        return true_mean
    return true_mean - gap - slope * (1.0 - similarity_table()[(true, template)])


def noisy_similarity_row(
    true_shape: Shape,
    candidates: Sequence[Shape],
    rng: np.random.Generator,
    noise: float,
) -> npt.NDArray[np.float64]:
    """A simulated perception observation: the similarity row of a blob of ``true_shape``.

    For each candidate c (in order, one normal draw each):
    clip(sim(true, c) + noise * N(0, 1), 1e-3, 1). Candidates must share the true shape's
    colour, because perception only compares a blob with the templates of its colour.
    """
    if noise < 0.0:
        raise ValueError(f"noise must be >= 0, got {noise}")
    for c in candidates:
        if c.colour != true_shape.colour:
            raise ValueError(
                f"candidate {c.id!r} is {c.colour}, but the true shape "
                f"{true_shape.id!r} is {true_shape.colour}"
            )
    row = np.empty(len(candidates), dtype=np.float64)
    for i, c in enumerate(candidates):
        row[i] = outline_similarity(true_shape, c)[0] + noise * rng.normal()
    return np.clip(row, 1e-3, 1.0)


def _main() -> None:
    """Print the within-colour similarity table (pasted into this module's docstring)."""
    for colour in COLOURS:
        group = [s for s in SHAPES if s.colour == colour]
        for i, a in enumerate(group):
            for b in group[i + 1 :]:
                sim, angle = outline_similarity(a, b)
                print(f"{colour:7s} {a.id + ' / ' + b.id:29s} {sim:.4f}   ({angle:.2f})")


if __name__ == "__main__":
    _main()
