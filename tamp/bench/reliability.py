"""Is the belief calibrated? Reliability diagrams, expected calibration error, coverage.

``bench/calibration.py`` runs it on held-out scenes (``tamp.domain.noise_fit.HeldOutScene``)
for two beliefs: the thesis's parameters and a noise model's. Three questions:

(a) match: at each decision point (the first planning belief from the table rows, and the
    held piece's belief after its first close-up look), P(most likely shape), against
    whether that shape is the true one;
(b) insertion: after m close-up looks, the predicted chance that the pose is within the
    cavity's tolerance, (1 - eps_pos)(1 - eps_rot(m)), against whether the piece goes in by
    the world's judge (the rendered world: the geometric judgement of
    ``tamp.sim.insertion``, not physics);
(c) position coverage: the share of the fused table estimates' per-axis errors in the table
    plane (x, y; ``tamp.domain.noise_fit.PLANE``) inside 1 and 2 of the belief's standard
    deviations after k looks (nominal 68.3% and 95.4%).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from tamp.belief import (
    eps_rot,
    eps_xyz,
    k_min,
    match_weights,
    position_variance,
    probabilities_from_weights,
    rotation_std,
)
from tamp.domain.noise_fit import PLANE, HeldOutScene, InsertionJudge
from tamp.domain.noise_model import NoiseModel, apply
from tamp.domain.params import Params
from tamp.domain.shapes import get_shape

BINS = 10
ECE_TARGET = 0.05
"""Issue 22's bar for (a) and (b): an expected calibration error of at most this."""
NOMINAL = {1: 0.6827, 2: 0.9545}
"""The share of a normal's draws within 1 and 2 standard deviations."""
COVERAGE_POINTS = 5.0
"""Issue 22's bar for (c): coverage within this many percentage points of NOMINAL."""


@dataclass(frozen=True)
class Cases:
    """Predicted probabilities and observed outcomes (1 or 0)."""

    predicted: tuple[float, ...]
    observed: tuple[int, ...]

    def ece(self) -> float:
        """Expected calibration error over ``BINS`` equal-width bins."""
        return reliability(self)[2]


def reliability(cases: Cases) -> tuple[list[float], list[float], float, list[int]]:
    """Per non-empty bin: mean predicted, observed frequency; the ECE; the bin counts."""
    p, o = np.asarray(cases.predicted), np.asarray(cases.observed, dtype=float)
    if not len(p):
        return [], [], math.nan, []
    idx = np.minimum((p * BINS).astype(int), BINS - 1)
    xs, ys, ns, ece = [], [], [], 0.0
    for b in range(BINS):
        sel = idx == b
        if sel.any():
            xs.append(float(p[sel].mean()))
            ys.append(float(o[sel].mean()))
            ns.append(int(sel.sum()))
            ece += sel.sum() / len(p) * abs(xs[-1] - ys[-1])
    return xs, ys, float(ece), ns


def scene_params(model: NoiseModel | None, shapes: Sequence[str]) -> Params:
    """The belief's parameters for a scene: the thesis's, or the model's for its shapes."""
    return Params() if model is None else apply(model, Params(), shapes)


def match_cases(scenes: Sequence[HeldOutScene], model: NoiseModel | None) -> Cases:
    """(a): P(most likely shape) and whether it is true, per blob at the first belief and
    for the held piece after its first close-up look."""
    pred: list[float] = []
    obs: list[int] = []
    for sc in scenes:
        keep = [i for i, r in enumerate(sc.table_rows) if r is not None]
        if not keep:
            continue
        shapes = [sc.shapes[i] for i in keep]
        params = scene_params(model, shapes)
        rows = [sc.table_rows[i] or {} for i in keep]
        for right, p in _ml(_matrix(rows, shapes), shapes, params, range(len(keep))):
            pred.append(p)
            obs.append(int(right))
        if sc.shown in keep:
            held = keep.index(sc.shown)
            rows[held] = sc.show_rows[0]
            ((ok, p),) = _ml(_matrix(rows, shapes), shapes, params, [held])
            pred.append(p)
            obs.append(int(ok))
    return Cases(tuple(pred), tuple(obs))


def _matrix(rows: Sequence[dict[str, float] | object], shapes: Sequence[str]) -> np.ndarray:
    S = np.zeros((len(rows), len(shapes)))
    for a, row in enumerate(rows):
        assert isinstance(row, dict)
        for b, s in enumerate(shapes):
            S[a, b] = max(0.0, float(row.get(s, 0.0)))
    return S


def _ml(
    S: np.ndarray, shapes: Sequence[str], params: Params, blobs: Sequence[int]
) -> list[tuple[bool, float]]:
    """(is the most likely shape the true one, its probability) for each blob in ``blobs``;
    blob a's true shape is column a."""
    P = probabilities_from_weights(match_weights(S, shapes, params), (), params)
    return [(int(np.argmax(P[a])) == a, float(np.max(P[a]))) for a in blobs]


def insertion_cases(
    scenes: Sequence[HeldOutScene], model: NoiseModel | None, judge: InsertionJudge, world: str
) -> Cases:
    """(b): after m = 1..looks close-up looks, the predicted chance of a pose within
    tolerance against the judge's verdict at the fused errors."""
    pred: list[float] = []
    obs: list[int] = []
    for sc in scenes:
        shape = sc.shapes[sc.shown]
        params = scene_params(model, [shape])
        for m in range(1, len(sc.rotation_errors) + 1):
            rot = float(np.mean(sc.rotation_errors[:m]))
            hand = np.mean(sc.hand_errors[:m], axis=0)
            if world == "abstract":
                ok = judge(shape, float(np.linalg.norm(hand)), 0.0, rot)
                eps_pos = eps_xyz(len(sc.rotation_errors), params)
            else:
                ok = judge(shape, float(hand[0]), float(hand[1]), rot)
                eps_pos = _hand_eps(model, shape, m, params)
            pred.append((1.0 - eps_pos) * (1.0 - eps_rot(m, params)))
            obs.append(int(ok))
    return Cases(tuple(pred), tuple(obs))


def _hand_eps(model: NoiseModel | None, shape: str, m: int, params: Params) -> float:
    """The chance the piece sits off its cavity's axis by more than it forgives: the thesis
    has only the table belief at the pick (eps_xyz at k_min), a model the in-hand error
    (floor and random part over m looks, per axis in the plane) and the shape's tolerance."""
    if model is None:
        return eps_xyz(k_min(params), params)
    tol = model.tolerances[shape].position_m
    var = model.in_hand.floor**2 + model.in_hand.random**2 / m
    return 1.0 if var <= 0 and tol <= 0 else math.exp(-(tol**2) / (2.0 * max(var, 1e-18)))


def coverage(scenes: Sequence[HeldOutScene], model: NoiseModel | None) -> dict[int, float]:
    """(c): {1: share within 1 sigma, 2: within 2 sigma} of the per-axis errors in the
    table plane of the fused table estimates after k = 1..looks looks."""
    inside = {1: 0, 2: 0}
    total = 0
    for sc in scenes:
        params = scene_params(model, sc.shapes)
        for e in sc.table_errors:
            if e is None:
                continue
            for k in range(1, len(e) + 1):
                sigma = math.sqrt(position_variance(k, params))
                fused = np.abs(e[:k].mean(axis=0)[PLANE])
                for n in (1, 2):
                    inside[n] += int((fused <= n * sigma).sum())
                total += len(fused)
    return {n: inside[n] / total if total else math.nan for n in (1, 2)}


def rotation_coverage(scenes: Sequence[HeldOutScene], model: NoiseModel | None) -> dict[int, float]:
    """As ``coverage``, for the held piece's fused rotation after m close-up looks."""
    inside = {1: 0, 2: 0}
    total = 0
    for sc in scenes:
        params = scene_params(model, [sc.shapes[sc.shown]])
        for m in range(1, len(sc.rotation_errors) + 1):
            nu = rotation_std(m, params)
            err = abs(float(np.mean(sc.rotation_errors[:m])))
            for n in (1, 2):
                inside[n] += int(err <= n * nu)
            total += 1
    return {n: inside[n] / total if total else math.nan for n in (1, 2)}


def period_check(scenes: Sequence[HeldOutScene]) -> bool:
    """Every rotation error lies within half its shape's period (the errors are wrapped)."""
    return all(
        np.all(np.abs(sc.rotation_errors) <= get_shape(sc.shapes[sc.shown]).period_deg / 2)
        for sc in scenes
    )


@dataclass(frozen=True)
class Verdict:
    """One belief's figures on one world's held-out scenes."""

    match: Cases
    insertion: Cases
    position: dict[int, float]
    rotation: dict[int, float]

    def to_json(self) -> dict[str, object]:
        return {
            "match": {"predicted": self.match.predicted, "observed": self.match.observed},
            "insertion": {
                "predicted": self.insertion.predicted,
                "observed": self.insertion.observed,
            },
            "position_coverage": {str(k): v for k, v in self.position.items()},
            "rotation_coverage": {str(k): v for k, v in self.rotation.items()},
        }

    @classmethod
    def from_json(cls, d: dict[str, object]) -> Verdict:
        def cases(x: object) -> Cases:
            assert isinstance(x, dict)
            return Cases(tuple(x["predicted"]), tuple(x["observed"]))

        def cover(x: object) -> dict[int, float]:
            assert isinstance(x, dict)
            return {int(k): float(v) for k, v in x.items()}

        return cls(
            cases(d["match"]),
            cases(d["insertion"]),
            cover(d["position_coverage"]),
            cover(d["rotation_coverage"]),
        )


def targets(v: Verdict) -> dict[str, bool]:
    """Which of issue 22's bars a belief's figures meet: (a) and (b) ECE at most
    ``ECE_TARGET``, (c) position coverage at 1 and 2 sigma within ``COVERAGE_POINTS``."""
    near = {n: abs(100 * (v.position[n] - NOMINAL[n])) <= COVERAGE_POINTS for n in (1, 2)}
    return {
        "a": v.match.ece() <= ECE_TARGET,
        "b": v.insertion.ece() <= ECE_TARGET,
        "c1": near[1],
        "c2": near[2],
    }


def verdict(
    scenes: Sequence[HeldOutScene], model: NoiseModel | None, judge: InsertionJudge, world: str
) -> Verdict:
    """Every figure of one belief (``model`` None: the thesis's parameters)."""
    return Verdict(
        match_cases(scenes, model),
        insertion_cases(scenes, model, judge, world),
        coverage(scenes, model),
        rotation_coverage(scenes, model),
    )


def plot(verdicts: dict[str, Verdict], title: str, path: str) -> None:
    """Reliability diagrams of (a) and (b) and the coverage of (c), one figure."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for ax, what, label in (
        (axes[0], "match", "(a) P(most likely shape is true)"),
        (axes[1], "insertion", "(b) predicted insertion success"),
    ):
        ax.plot([0, 1], [0, 1], ":", color="grey")
        for name, v in verdicts.items():
            xs, ys, ece, _ = reliability(getattr(v, what))
            ax.plot(xs, ys, "o-", label=f"{name} (ECE {ece:.3f})")
        ax.set_xlim(0, 1.02)
        ax.set_ylim(0, 1.02)
        ax.set_xlabel("predicted")
        ax.set_ylabel("observed frequency")
        ax.set_title(label, fontsize=9)
        ax.legend(fontsize=7)
    ax = axes[2]
    width = 0.8 / max(1, len(verdicts))
    for i, (name, v) in enumerate(verdicts.items()):
        ax.bar(
            np.arange(2) + i * width, [100 * v.position[1], 100 * v.position[2]], width, label=name
        )
    for y in (68.3, 95.4):
        ax.axhline(y, ls=":", color="grey")
    ax.set_xticks(np.arange(2) + 0.4 - width / 2, ["1 sigma", "2 sigma"])
    ax.set_ylabel("% of per-axis errors inside")
    ax.set_ylim(0, 105)
    ax.set_title("(c) coverage of the position belief", fontsize=9)
    ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
