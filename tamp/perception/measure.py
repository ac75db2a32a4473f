"""The pipeline against the simulator's truth: detections, identities, errors and timings.

Shared by the benchmark (``bench/perception.py``), the calibration (``calibrate``) and the
tests. A table trial renders a layout once, draws one window of noisy frames and matches
the blobs found to the pieces placed (by an optimal assignment of centroids within
``MATCH_DISTANCE``); a show trial does the same for one piece held before the camera.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from tamp.domain.shapes import get_shape
from tamp.perception.camera import Frame, KinectNoise, SensorProfile, StationCamera, noisy_frames
from tamp.perception.geometry import Array
from tamp.perception.observation import HeldView, PerceivedBlob, Point, TableView
from tamp.perception.pipeline import Pipeline, Result
from tamp.perception.scenes import (
    PresentedCavity,
    ShowPose,
    face_rotation_deg,
    pose_cavity,
    pose_show,
    pose_table,
    table_pose,
)
from tamp.sim.scenario import PiecePose

MATCH_DISTANCE = 0.025
"""A blob farther than this (m) from every piece placed is spurious (pieces are 0.08 apart)."""


def wrapped_error(estimate: float, truth: float, period: float) -> float:
    """estimate - truth in degrees, wrapped to [-period/2, period/2)."""
    return (estimate - truth + period / 2) % period - period / 2


@dataclass(frozen=True)
class PieceTrial:
    """One placed piece in one observation. Errors are estimate - truth (position of the
    piece's centroid, m; rotation for the true shape's template, degrees, modulo its period);
    ``similarities``: the blob's row over the shapes of its colour."""

    view: str
    shape: str
    found: bool
    colour_ok: bool = False
    best: str | None = None
    similarities: tuple[tuple[str, float], ...] = ()
    position_error: Point | None = None
    rotation_error_deg: float | None = None
    estimate: Point | None = None
    distance: float = 0.0

    @property
    def identity_ok(self) -> bool:
        return self.found and self.best == self.shape


@dataclass(frozen=True)
class TableTrial:
    pieces: tuple[PieceTrial, ...]
    spurious: int
    timings: dict[str, float] = field(default_factory=dict)


def _trial(
    view: str, shape: str, blob: PerceivedBlob, truth_W: Array, truth_rot: float, distance: float
) -> PieceTrial:
    s = get_shape(shape)
    score = next((sc for sc in blob.scores if sc.shape == shape), None)
    rot = None if score is None else wrapped_error(score.rotation_deg, truth_rot, s.period_deg)
    err = np.subtract(blob.centroid, truth_W)
    return PieceTrial(
        view=view,
        shape=shape,
        found=True,
        colour_ok=blob.colour == s.colour or view == "cavity",
        best=blob.best.shape,
        similarities=tuple((sc.shape, sc.similarity) for sc in blob.scores),
        position_error=(float(err[0]), float(err[1]), float(err[2])),
        rotation_error_deg=rot,
        estimate=blob.centroid,
        distance=distance,
    )


def score_table(view: TableView, layout: Sequence[PiecePose], X_WC: Array) -> TableTrial:
    """Match the blobs of a table view to the layout's pieces."""
    from scipy.optimize import linear_sum_assignment

    truths = [table_pose(p)[:3, 3] for p in layout]
    blobs = view.blobs
    cost = np.full((len(truths), len(blobs)), 1e6)
    for i, t in enumerate(truths):
        for j, b in enumerate(blobs):
            cost[i, j] = float(np.linalg.norm(np.subtract(b.centroid, t)))
    matched: dict[int, int] = {}
    if truths and blobs:
        for i, j in zip(*linear_sum_assignment(cost), strict=True):
            if cost[i, j] <= MATCH_DISTANCE:
                matched[int(i)] = int(j)
    pieces = []
    for i, p in enumerate(layout):
        if i not in matched:
            pieces.append(PieceTrial("table", p.shape, False))
            continue
        distance = float(np.linalg.norm(truths[i] - X_WC[:3, 3]))
        pieces.append(_trial("table", p.shape, blobs[matched[i]], truths[i], p.yaw_deg, distance))
    return TableTrial(tuple(pieces), len(blobs) - len(matched))


def window(
    clean: Frame, noise: KinectNoise, rng: np.random.Generator, pipeline: Pipeline
) -> list[Frame]:
    """One filter window of noisy frames of a clean render."""
    return noisy_frames(clean, noise, rng, pipeline.config.filter.frames)


def table_trial(
    cam: StationCamera,
    pipeline: Pipeline,
    layout: Sequence[PiecePose],
    noise: KinectNoise,
    rng: np.random.Generator,
    windows: int = 1,
) -> tuple[list[TableTrial], Frame]:
    """``windows`` independent observations of one layout (rendered once); and the render."""
    pose_table(cam, layout)
    clean, _ = cam.render()
    out = []
    for _ in range(windows):
        result = pipeline.table(window(clean, noise, rng, pipeline))
        assert isinstance(result.view, TableView)
        trial = score_table(result.view, layout, cam.camera.X_WC)
        out.append(TableTrial(trial.pieces, trial.spurious, result.timings))
    return out, clean


def score_held(view: HeldView, shape: str, X_WB: Array, R_WF: Array, distance: float) -> PieceTrial:
    """A show or cavity view against the truth: the body (or cavity) frame X_WB, the plane
    frame's axes R_WF the rotation is measured in."""
    if (
        view.blob is None
        or np.linalg.norm(np.subtract(view.blob.centroid, X_WB[:3, 3])) > MATCH_DISTANCE
    ):
        return PieceTrial(view.kind, shape, False, distance=distance)
    truth_rot = face_rotation_deg(R_WF, X_WB)
    return _trial(view.kind, shape, view.blob, X_WB[:3, 3], truth_rot, distance)


def show_trial(
    cam: StationCamera,
    pipeline: Pipeline,
    show: ShowPose,
    noise: KinectNoise,
    rng: np.random.Generator,
    windows: int = 1,
    table: Sequence[PiecePose] = (),
) -> tuple[list[tuple[PieceTrial, Result]], Frame]:
    """``windows`` observations of a piece shown at ``show`` (expected where it is)."""
    X_WP = pose_show(cam, show, table)
    clean, _ = cam.render()
    out = []
    for _ in range(windows):
        result = pipeline.show(window(clean, noise, rng, pipeline), X_WP[:3, 3])
        assert isinstance(result.view, HeldView)
        trial = score_held(result.view, show.shape, X_WP, cam.camera.X_WC[:3, :3], show.distance)
        out.append((trial, result))
    return out, clean


def cavity_trial(
    cam: StationCamera,
    pipeline: Pipeline,
    presented: PresentedCavity,
    noise: KinectNoise,
    rng: np.random.Generator,
) -> tuple[PieceTrial, Result]:
    """One observation of a presented cavity (expected where the catcher put it)."""
    pose_cavity(cam, presented)
    clean, _ = cam.render()
    result = pipeline.cavity(window(clean, noise, rng, pipeline), presented.X_WK[:3, 3])
    assert isinstance(result.view, HeldView)
    R_WF = cam.camera.X_WC[:3, :3] @ np.diag([1.0, -1.0, -1.0])
    distance = float(np.linalg.norm(presented.X_WK[:3, 3] - cam.camera.X_WC[:3, 3]))
    return score_held(result.view, presented.shape, presented.X_WK, R_WF, distance), result


@dataclass(frozen=True)
class PairStats:
    """The similarity a blob of one true shape scores against one candidate shape."""

    mean: float
    std: float
    count: int


def similarity_stats(trials: Sequence[PieceTrial]) -> dict[str, dict[str, PairStats]]:
    """true shape -> candidate -> statistics, over the trials that found their piece with the
    right colour (so the row covers the shapes of the true colour)."""
    values: dict[str, dict[str, list[float]]] = {}
    for t in trials:
        if not (t.found and t.colour_ok):
            continue
        row = values.setdefault(t.shape, {})
        for shape, sim in t.similarities:
            row.setdefault(shape, []).append(sim)
    return {
        true: {
            c: PairStats(float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else 0.0, len(v))
            for c, v in row.items()
        }
        for true, row in values.items()
    }


def repeatability(series: Sequence[Sequence[float]]) -> float:
    """The pooled within-series standard deviation of repeated observations (each series:
    one quantity of one still scene observed again and again)."""
    dev = [np.asarray(s, dtype=np.float64) - np.mean(s) for s in series if len(s) > 1]
    dof = sum(len(d) - 1 for d in dev)
    if dof == 0:
        return 0.0
    return float(np.sqrt(sum(float(np.sum(d * d)) for d in dev) / dof))


def profile_table(
    cam: StationCamera,
    pipeline: Pipeline,
    layout: Sequence[PiecePose],
    profile: SensorProfile,
    rng: np.random.Generator,
    looks: int,
) -> list[TableTrial]:
    """``looks`` observations of one layout through a sensor profile (one light per scene)."""
    pose_table(cam, layout)
    clean, _ = cam.render()
    scene = profile.scene(clean, rng)
    out = []
    for _ in range(looks):
        result = pipeline.table(profile.frames(scene, rng, pipeline.config.filter.frames))
        assert isinstance(result.view, TableView)
        out.append(score_table(result.view, layout, cam.camera.X_WC))
    return out


def profile_show(
    cam: StationCamera,
    pipeline: Pipeline,
    show: ShowPose,
    profile: SensorProfile,
    rng: np.random.Generator,
    looks: int,
    table: Sequence[PiecePose] = (),
) -> list[PieceTrial]:
    """``looks`` close-up observations of a held piece through a sensor profile."""
    X_WP = pose_show(cam, show, table)
    clean, _ = cam.render()
    scene = profile.scene(clean, rng)
    out = []
    for _ in range(looks):
        frames = profile.frames(scene, rng, pipeline.config.filter.frames)
        result = pipeline.show(frames, X_WP[:3, 3])
        assert isinstance(result.view, HeldView)
        out.append(
            score_held(result.view, show.shape, X_WP, cam.camera.X_WC[:3, :3], show.distance)
        )
    return out
