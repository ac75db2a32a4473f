"""Fit the instance generator's perception model to what the pipeline measures, and
measure the rendered world for ``tamp calibrate`` (``measure_rendered``).

Run by ``bench/calibrate_perception.py [--layouts 60] [--shows 150]``. ``calibrate``
observes seeded table layouts and SHOW poses (seeds apart from the benchmark's) through the
default Kinect noise and pipeline; ``write_model`` writes ``tamp/data/similarity_model.json``: per view
(``table``, ``show``), per true shape and per candidate shape of its colour, the mean and
standard deviation of the similarity the pipeline measured; and per view the RMS errors of
the position (per axis) and of the rotation. ``tamp generate --noise-model measured`` draws
each blob's similarity row from the ``table`` figures (one normal draw per candidate, as the
synthetic model does), so generated problems are as ambiguous as the rendered world. The
file is plain JSON: the generator reads it without importing perception or OpenCV.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from tamp.domain.noise_fit import HeldOutScene, Samples
from tamp.domain.noise_model import Tolerance
from tamp.domain.shapes import SHAPE_IDS
from tamp.io import write_atomic
from tamp.perception.camera import PROFILES, KinectNoise
from tamp.perception.measure import (
    PieceTrial,
    profile_show,
    profile_table,
    show_trial,
    similarity_stats,
    table_trial,
)
from tamp.perception.pipeline import Pipeline
from tamp.perception.scenes import (
    ShowPose,
    generated_layout,
    perception_station_camera,
    pose_table,
)

MODEL_PATH = Path(__file__).resolve().parents[1] / "data" / "similarity_model.json"
TABLE_SEEDS = 2000
"""Calibration layouts are ``tamp generate --pieces 1+k%10 --seed TABLE_SEEDS+k``."""
SHOW_SEED = 3000


def calibration_shows(count: int, seed: int = SHOW_SEED) -> list[ShowPose]:
    """Seeded SHOW poses over the range the motion layer may choose (0.4 to 0.8 m, any yaw,
    up to 3 cm off the axis and 2 degrees of tilt), cycling through the ten shapes."""
    rng = np.random.default_rng(seed)
    return [
        ShowPose(
            SHAPE_IDS[k % len(SHAPE_IDS)],
            float(rng.uniform(0.4, 0.8)),
            float(rng.uniform(0.0, 360.0)),
            (float(rng.uniform(-0.03, 0.03)), float(rng.uniform(-0.03, 0.03))),
            (float(rng.uniform(-2.0, 2.0)), float(rng.uniform(-2.0, 2.0))),
        )
        for k in range(count)
    ]


def view_model(trials: Sequence[PieceTrial]) -> dict[str, Any]:
    """The JSON of one view: similarity statistics and error RMS over ``trials``."""
    found = [t for t in trials if t.found and t.position_error is not None]
    pos = np.array([t.position_error for t in found]) if found else np.zeros((0, 3))
    rot = np.array([t.rotation_error_deg for t in found if t.rotation_error_deg is not None])
    stats = similarity_stats(trials)
    return {
        "observations": len(trials),
        "found": len(found),
        "identity_accuracy": round(sum(t.identity_ok for t in trials) / max(1, len(trials)), 4),
        "position_rms_m": [round(float(np.sqrt(np.mean(pos[:, a] ** 2))), 6) for a in range(3)],
        "rotation_rms_deg": round(float(np.sqrt(np.mean(rot**2))), 4) if len(rot) else None,
        "similarity": {
            true: {
                c: {"mean": round(s.mean, 6), "std": round(s.std, 6), "count": s.count}
                for c, s in row.items()
            }
            for true, row in sorted(stats.items(), key=lambda kv: SHAPE_IDS.index(kv[0]))
        },
    }


def calibrate(layouts: int = 60, shows: int = 150, seed: int = 0) -> dict[str, Any]:
    """Measure and return the model (the content of ``similarity_model.json``)."""
    noise = KinectNoise()
    cam = perception_station_camera()
    pipe = Pipeline(cam.camera)
    rng = np.random.default_rng(seed)
    table: list[PieceTrial] = []
    for k in range(layouts):
        (trial,), _ = table_trial(
            cam, pipe, generated_layout(1 + k % 10, TABLE_SEEDS + k), noise, rng
        )
        table.extend(trial.pieces)
    show: list[PieceTrial] = []
    for k, pose in enumerate(calibration_shows(shows)):
        behind = [p for p in generated_layout(10, SHOW_SEED + k) if p.shape != pose.shape]
        ((shown, _),), _ = show_trial(cam, pipe, pose, noise, rng, 1, behind)
        show.append(shown)
    return {
        "about": "Similarity and noise model measured by tamp.perception on rendered scenes; "
        "written by bench/calibrate_perception.py, do not edit.",
        "command": f"bench/calibrate_perception.py --layouts {layouts} --shows {shows} "
        f"--seed {seed}",
        "noise": noise.__dict__,
        "filter_frames": pipe.config.filter.frames,
        "views": {"table": view_model(table), "show": view_model(show)},
    }


def write_model(model: dict[str, Any], path: Path = MODEL_PATH) -> Path:
    write_atomic(path, json.dumps(model, indent=1) + "\n")
    return path


# ----------------------------------------------------------------------------- tamp calibrate


def measure_rendered(
    scenes: int,
    looks: int,
    seed: int,
    profile: str = "default",
    progress: Callable[[int, int], None] | None = None,
) -> Samples:
    """The rendered world's looks: per scene, a table layout (``tamp generate --pieces
    1+k%10 --seed seed+k``) looked at ``looks`` times, and a held piece (seeded SHOW pose,
    a ten-piece layout behind it) shown ``looks`` times, through the sensor ``profile``."""
    sensor = PROFILES[profile]
    cam = perception_station_camera()
    pipe = Pipeline(cam.camera)
    rng = np.random.default_rng(seed)
    samples = Samples()
    for k, pose in enumerate(calibration_shows(scenes, seed)):
        layout = generated_layout(1 + k % 10, seed + k)
        table = profile_table(cam, pipe, layout, sensor, rng, looks)
        for i in range(len(layout)):
            seen = [t.pieces[i] for t in table if t.pieces[i].position_error is not None]
            if len(seen) == looks:
                samples.table.append(np.array([p.position_error for p in seen]))
            _add_row(samples, "table", table[0].pieces[i])
        behind = [p for p in generated_layout(10, seed + scenes + k) if p.shape != pose.shape]
        shown = profile_show(cam, pipe, pose, sensor, rng, looks, behind)
        found = [t for t in shown if t.rotation_error_deg is not None and t.position_error]
        if len(found) == looks:
            samples.show.append(np.array([t.rotation_error_deg for t in found]))
            samples.in_hand.append(np.array([t.position_error for t in found]))
        for t in shown:
            _add_row(samples, "show", t)
        if progress:
            progress(k + 1, scenes)
    pose_table(cam, ())
    return samples


def _add_row(samples: Samples, view: str, trial: PieceTrial) -> None:
    if trial.found and trial.colour_ok and trial.similarities:
        samples.rows[view].append((trial.shape, dict(trial.similarities)))


def shape_tolerances() -> dict[str, Tolerance]:
    """What each cavity forgives, from the outlines (``tamp.sim.insertion.tolerances``)."""
    from tamp.sim.insertion import tolerances

    return {
        s: Tolerance(round(tolerances(s).offset, 7), round(tolerances(s).angle_deg, 4))
        for s in SHAPE_IDS
    }


def geometric_judge(shape: str, dx: float, dy: float, angle_deg: float) -> bool:
    """The geometric judgement (``tamp.sim.insertion.judge``, not physics): does the piece,
    off its cavity's axis by (dx, dy) and turned by ``angle_deg``, pass into the cavity
    when pushed in along the normal from 5 mm out?"""
    from pydrake.math import RigidTransform, RollPitchYaw

    from tamp.domain.shapes import PIECE_HEIGHT
    from tamp.sim.insertion import judge

    p: Any = np.array([dx, dy, PIECE_HEIGHT / 2 + 0.005])
    X_WP = RigidTransform(RollPitchYaw(0.0, 0.0, np.radians(angle_deg)), p)
    return judge(shape, X_WP, shape, RigidTransform()).fits


def heldout_rendered(
    scenes: int, looks: int, seed: int, profile: str = "default"
) -> list[HeldOutScene]:
    """Held-out scenes of the rendered world: layout k (``generated_layout(2 + k % 9,
    seed + k)``) looked at ``looks`` times, then one of its pieces shown ``looks`` times at
    a seeded SHOW pose with the others behind it."""
    sensor = PROFILES[profile]
    cam = perception_station_camera()
    pipe = Pipeline(cam.camera)
    rng = np.random.default_rng(seed)
    out = []
    for k, pose in enumerate(calibration_shows(scenes, seed)):
        layout = generated_layout(2 + k % 9, seed + k)
        table = profile_table(cam, pipe, layout, sensor, rng, looks)
        rows, errors = [], []
        for i in range(len(layout)):
            seen = [t.pieces[i] for t in table]
            first = seen[0]
            ok = first.found and first.colour_ok and bool(first.similarities)
            rows.append(dict(first.similarities) if ok else None)
            found = all(p.position_error is not None for p in seen)
            errors.append(np.array([p.position_error for p in seen]) if found else None)
        j = k % len(layout)
        held = replace(pose, shape=layout[j].shape)
        shown = profile_show(cam, pipe, held, sensor, rng, looks, [*layout[:j], *layout[j + 1 :]])
        if not all(t.rotation_error_deg is not None and t.position_error for t in shown):
            continue  # the shown piece was not found in every look
        out.append(
            HeldOutScene(
                tuple(p.shape for p in layout),
                tuple(rows),
                tuple(errors),
                j,
                tuple(dict(t.similarities) for t in shown),
                np.array([t.rotation_error_deg for t in shown]),
                np.array([t.position_error for t in shown]),
            )
        )
    pose_table(cam, ())
    return out
