"""The perception benchmark's measurements (``bench/perception.py`` writes the report).

Every scene is rendered by the station's RgbdSensor (VTK) and observed through the default
Kinect noise (``tamp.perception.camera.KinectNoise``) with the default pipeline (a 5-frame
temporal average and a Gaussian of sigma 1, Algorithm 5, rectified Algorithm 6):

1. table: the generator's layouts ``tamp generate --pieces 1+k%10 --seed k``, k < layouts,
   one observation each (precision, recall, colour, identity, position and rotation errors);
2. repeatability: repeat_scenes ten-piece layouts observed 2 x repeats times each (the
   per-observation standard deviations; the fused estimate's error against n);
3. SHOW: ``shows`` pieces held face on at 0.4 to 0.8 m (seeded shape, distance, yaw, a few
   cm off the axis and up to 2 degrees of tilt) over another layout on the table; and
   repeat_scenes of them observed 2 x repeats times (rotation repeatability);
4. the ten cavities presented by the catcher (IK), once each;
5. time per frame of each stage in a stream (one new frame into a full window), on this
   machine (the load average is recorded).
"""

from __future__ import annotations

import math
import os
import platform
import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from tamp.domain.shapes import SHAPE_IDS
from tamp.perception.camera import KinectNoise, noisy_frames
from tamp.perception.filters import FilterConfig
from tamp.perception.measure import (
    PieceTrial,
    cavity_trial,
    repeatability,
    score_held,
    score_table,
    show_trial,
    similarity_stats,
    table_trial,
)
from tamp.perception.observation import HeldView, TableView
from tamp.perception.pipeline import STAGES, Pipeline, PipelineConfig
from tamp.perception.scenes import (
    ShowPose,
    generated_layout,
    perception_station_camera,
    pose_show,
    pose_table,
    solve_cavity_presentation,
)

THESIS_PENTAGON_ROW = {"pentagon": 0.9159, "trapezium": 0.8202, "trapezoid": 0.6816}
"""The thesis's similarity row of a shown pentagon (chapter 5)."""
THESIS_GOOD_GRIP = 0.78
"""The thesis's true-shape similarity of a good grip (Fig. 6.1)."""
P_SHARPEN = 4.0


def show_poses(count: int, seed: int) -> list[tuple[ShowPose, int]]:
    """Seeded SHOW poses, each with the seed of the layout on the table behind it."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(count):
        shape = SHAPE_IDS[k % len(SHAPE_IDS)]
        pose = ShowPose(
            shape,
            distance=float(rng.uniform(0.4, 0.8)),
            yaw_deg=float(rng.uniform(0.0, 360.0)),
            lateral=(float(rng.uniform(-0.03, 0.03)), float(rng.uniform(-0.03, 0.03))),
            tilt_deg=(float(rng.uniform(-2.0, 2.0)), float(rng.uniform(-2.0, 2.0))),
        )
        out.append((pose, 5000 + seed * 1000 + k))
    return out


def behind(shape: str, layout_seed: int) -> list[Any]:
    """The ten-piece layout of ``layout_seed`` without ``shape`` (the piece in the hand)."""
    return [p for p in generated_layout(10, layout_seed) if p.shape != shape]


def pct(values: Sequence[float], q: float) -> float:
    """The q-th percentile (nan for no values)."""
    return float(np.percentile(np.asarray(values, dtype=np.float64), q)) if values else math.nan


def sharpened_entropy(row: Sequence[float], p: float = P_SHARPEN) -> float:
    """Normalised entropy (bits / log2 n) of a similarity row raised to p and normalised."""
    b = np.asarray(row, dtype=np.float64) ** p
    q = b / b.sum()
    return float(-(q * np.log2(q)).sum() / math.log2(len(q)))


def run_benchmark(
    layouts: int, shows: int, repeats: int, repeat_scenes: int, seed: int
) -> tuple[dict[str, Any], dict[str, list[np.ndarray]], dict[str, list[np.ndarray]]]:
    """Measure everything the benchmark reports (the module docstring's five parts): the
    figures, and the repeated table and SHOW series the fusion plot draws."""
    noise = KinectNoise()
    cam = perception_station_camera()
    pipe = Pipeline(cam.camera)
    rng = np.random.default_rng(seed)
    out: dict[str, Any] = {"noise": noise.__dict__, "filter": pipe.config.filter.__dict__}
    started = time.perf_counter()

    # 1. Table layouts, with stream timings.
    table: list[PieceTrial] = []
    rows, spurious, stream, stream_cpu, windows = [], 0, [], [], []
    for k in range(layouts):
        layout = generated_layout(1 + k % 10, k)
        (trial,), clean = table_trial(cam, pipe, layout, noise, rng)
        table.extend(trial.pieces)
        spurious += trial.spurious
        windows.append(trial.timings)
        found = sum(p.found for p in trial.pieces)
        rows.append(
            {"seed": k, "pieces": len(layout), "found": found, "spurious": trial.spurious,
             "identity": sum(p.identity_ok for p in trial.pieces)}
        )  # fmt: skip
        result = pipe.table(noisy_frames(clean, noise, rng, 1), keep_window=True)
        stream.append(result.timings)
        stream_cpu.append(result.cpu_timings)
    out["layouts"] = rows
    out["table"] = summarise(table, spurious)
    out["timing"] = {
        "stream": timing_stats(stream),
        "stream_cpu": timing_stats(stream_cpu),
        "window": timing_stats(windows),
        "load_average": os.getloadavg(),
        "cpu": platform.processor() or platform.machine(),
        "cores": os.cpu_count(),
    }

    # 2. Repeatability of table observations, default window and single frames.
    single = Pipeline(cam.camera, PipelineConfig(filter=FilterConfig(frames=1)))
    pipes = {"window": pipe, "frame": single}
    table_series = repeated_table(cam, pipes, noise, rng, repeat_scenes, repeats)
    out["repeatability"] = {name: position_stats(v) for name, v in table_series.items()}

    # 3. SHOW poses, then repeated shows.
    shown: list[PieceTrial] = []
    for pose, layout_seed in show_poses(shows, seed):
        (pair,), _ = show_trial(cam, pipe, pose, noise, rng, 1, behind(pose.shape, layout_seed))
        shown.append(pair[0])
    out["show"] = summarise(shown, 0)
    show_series = repeated_show(cam, pipes, noise, rng, repeat_scenes, repeats, seed)
    out["show_repeatability"] = {name: rotation_stats(v) for name, v in show_series.items()}

    # 4. Cavities.
    cavities: list[PieceTrial] = []
    for shape in SHAPE_IDS:
        presented = solve_cavity_presentation(cam, shape)
        seen, _ = cavity_trial(cam, pipe, presented, noise, rng)
        cavities.append(seen)
    out["cavity"] = summarise(cavities, 0)
    out["cavity"]["trials"] = [
        {"shape": t.shape, "found": t.found, "best": t.best,
         "position_error_mm": None if t.position_error is None
         else round(1000 * float(np.linalg.norm(t.position_error)), 2),
         "rotation_error_deg": None if t.rotation_error_deg is None
         else round(t.rotation_error_deg, 2)}
        for t in cavities
    ]  # fmt: skip
    pose_table(cam, ())
    out["similarity"] = {
        "table": stats_json(similarity_stats(table)),
        "show": stats_json(similarity_stats(shown)),
    }
    out["wall_s"] = time.perf_counter() - started
    return out, table_series, show_series


def repeated_table(
    cam: Any,
    pipes: dict[str, Pipeline],
    noise: KinectNoise,
    rng: np.random.Generator,
    scenes: int,
    repeats: int,
) -> dict[str, list[np.ndarray]]:
    """Ten-piece layouts each observed 2 * ``repeats`` times (fresh noise each time) by every
    pipeline (each reads the last frames of the same window): per pipeline, one (2R, 3) array
    of position errors per piece."""
    window = max(p.config.filter.frames for p in pipes.values())
    out: dict[str, list[np.ndarray]] = {name: [] for name in pipes}
    for j in range(scenes):
        layout = generated_layout(10, 1000 + j)
        pose_table(cam, layout)
        clean, _ = cam.render()
        errors: dict[str, list[list[Any]]] = {name: [[] for _ in layout] for name in pipes}
        for _ in range(2 * repeats):
            frames = noisy_frames(clean, noise, rng, window)
            for name, p in pipes.items():
                view = p.table(frames[-p.config.filter.frames :]).view
                assert isinstance(view, TableView)
                for i, piece in enumerate(score_table(view, layout, cam.camera.X_WC).pieces):
                    if piece.found:
                        errors[name][i].append(piece.position_error)
        for name in pipes:
            out[name].extend(np.array(e) for e in errors[name] if len(e) == 2 * repeats)
    return out


def repeated_show(
    cam: Any,
    pipes: dict[str, Pipeline],
    noise: KinectNoise,
    rng: np.random.Generator,
    scenes: int,
    repeats: int,
    seed: int,
) -> dict[str, list[np.ndarray]]:
    """SHOW poses each observed 2 * ``repeats`` times by every pipeline: per pipeline, one
    array of rotation errors (degrees, wrapped to the period) per pose."""
    window = max(p.config.filter.frames for p in pipes.values())
    out: dict[str, list[np.ndarray]] = {name: [] for name in pipes}
    for pose, layout_seed in show_poses(scenes, seed + 1):
        X_WP = pose_show(cam, pose, behind(pose.shape, layout_seed))
        clean, _ = cam.render()
        errors: dict[str, list[float]] = {name: [] for name in pipes}
        for _ in range(2 * repeats):
            frames = noisy_frames(clean, noise, rng, window)
            for name, p in pipes.items():
                view = p.show(frames[-p.config.filter.frames :], X_WP[:3, 3]).view
                assert isinstance(view, HeldView)
                R_WC = cam.camera.X_WC[:3, :3]
                trial = score_held(view, pose.shape, X_WP, R_WC, pose.distance)
                if trial.rotation_error_deg is not None:
                    errors[name].append(trial.rotation_error_deg)
        for name in pipes:
            if len(errors[name]) == 2 * repeats:
                out[name].append(np.array(errors[name]))
    return out


def position_stats(series: Sequence[np.ndarray]) -> dict[str, Any]:
    """Per axis: the per-observation std (pooled over pieces), the bias and the RMS error."""
    allv = np.concatenate(series) if series else np.zeros((0, 3))
    return {
        "std_m": [repeatability([list(s[:, a]) for s in series]) for a in range(3)],
        "bias_m": [float(allv[:, a].mean()) for a in range(3)],
        "rms_m": [float(np.sqrt((allv[:, a] ** 2).mean())) for a in range(3)],
        "series": len(series),
    }


def rotation_stats(series: Sequence[np.ndarray]) -> dict[str, Any]:
    """The per-observation std of the rotation (pooled over poses), its bias and RMS error."""
    allv = np.concatenate(series) if series else np.zeros(0)
    return {
        "std_deg": repeatability([list(s) for s in series]),
        "bias_deg": float(allv.mean()),
        "rms_deg": float(np.sqrt((allv**2).mean())),
        "series": len(series),
    }


def fusion_curves(series: Sequence[np.ndarray], repeats: int) -> tuple[np.ndarray, np.ndarray]:
    """RMS over the series, for n = 1..repeats, of the error of the mean of the first n
    observations: against the truth (total), and against the mean of the last ``repeats``
    observations, an independent estimate of where the estimates centre (the random part)."""
    total, random = [], []
    for n in range(1, repeats + 1):
        t = [np.linalg.norm(np.atleast_1d(s[:n].mean(axis=0))) for s in series]
        r = [
            np.linalg.norm(np.atleast_1d(s[:n].mean(axis=0) - s[-repeats:].mean(axis=0)))
            for s in series
        ]
        total.append(np.sqrt(np.mean(np.square(t))))
        random.append(np.sqrt(np.mean(np.square(r))))
    return np.array(total), np.array(random)


def summarise(trials: Sequence[PieceTrial], spurious: int) -> dict[str, Any]:
    found = [t for t in trials if t.found]
    pos = [1000 * float(np.linalg.norm(t.position_error)) for t in found if t.position_error]
    rot = [abs(t.rotation_error_deg) for t in found if t.rotation_error_deg is not None]
    per_shape = {
        s: {
            "trials": sum(t.shape == s for t in trials),
            "identity": sum(t.identity_ok for t in trials if t.shape == s),
        }
        for s in SHAPE_IDS
    }
    n = len(trials)
    return {
        "pieces": n,
        "found": len(found),
        "spurious": spurious,
        "precision": len(found) / (len(found) + spurious) if found or spurious else math.nan,
        "recall": len(found) / n if n else math.nan,
        "colour_accuracy": sum(t.colour_ok for t in found) / len(found) if found else math.nan,
        "identity_accuracy": sum(t.identity_ok for t in trials) / n if n else math.nan,
        "position_mm": {"median": pct(pos, 50), "p95": pct(pos, 95), "max": max(pos, default=0)},
        "rotation_deg": {"median": pct(rot, 50), "p95": pct(rot, 95), "max": max(rot, default=0)},
        "per_shape": per_shape,
    }


def timing_stats(timings: Sequence[dict[str, float]]) -> dict[str, dict[str, float]]:
    out = {}
    for stage in (*STAGES, "total"):
        ms = [1000 * (sum(t.values()) if stage == "total" else t[stage]) for t in timings]
        out[stage] = {"median": pct(ms, 50), "p95": pct(ms, 95)}
    return out


def stats_json(stats: dict[str, dict[str, Any]]) -> dict[str, dict[str, dict[str, float]]]:
    return {
        t: {c: {"mean": s.mean, "std": s.std, "count": s.count} for c, s in row.items()}
        for t, row in stats.items()
    }
