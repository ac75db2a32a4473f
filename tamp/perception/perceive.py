"""``run_perceive``: render a scenario's camera, run the pipeline and write every stage.

For a person to look at what perception does: the noisy camera frame, the filtered image,
the colour selections (or the seeded region), the watershed markers, the blobs' contours
with their labels, each blob's rectified mask beside its best template, the depth, and the
observation as JSON. The three views are those of ``tamp.perception.pipeline``: the table
(the scenario as it lies, the arms neutral), a piece shown at the SHOW pose (moved from the
table to ``show_distance`` before the camera) and a cavity presented by the catcher (IK).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from tamp.domain.colours import COLOUR_RGB
from tamp.domain.shapes import SHAPE_IDS, get_shape
from tamp.errors import TampError
from tamp.io import write_atomic
from tamp.perception.camera import Frame, KinectNoise, StationCamera, noisy_frames
from tamp.perception.observation import HeldView, TableView, ViewKind
from tamp.perception.pipeline import Pipeline, PipelineConfig, Result
from tamp.perception.segmentation import BACKGROUND
from tamp.sim.scenario import Scenario

VIEWS: tuple[ViewKind, ...] = ("table", "show", "cavity")
_UNKNOWN_RGB = (0, 0, 0)
_BACKGROUND_RGB = (70, 70, 70)


@dataclass(frozen=True)
class PerceiveReport:
    """What ``run_perceive`` wrote and saw."""

    view: TableView | HeldView
    files: tuple[Path, ...]
    timings: dict[str, float]


def run_perceive(
    scenario: Scenario,
    out_dir: Path,
    view: ViewKind = "table",
    frames: int = 5,
    noise: KinectNoise | None = None,
    seed: int = 0,
    show_shape: str | None = None,
    show_distance: float = 0.6,
    show_yaw_deg: float = 0.0,
    cavity: str = "trapezoid",
) -> PerceiveReport:
    """Render ``scenario``'s Kinect, observe ``frames`` noisy frames (``noise``, default the
    Kinect model; seeded by ``seed``) through the default pipeline and write its stages as
    PNGs and the observation as ``observation.json`` under ``out_dir``.

    ``view``: ``table``; ``show`` (the scenario's piece of shape ``show_shape``, default its
    first, held face on ``show_distance`` m before the camera, turned ``show_yaw_deg``); or
    ``cavity`` (the catcher presents the cavity of shape ``cavity``).
    """
    from tamp.perception.scenes import ShowPose, solve_cavity_presentation
    from tamp.sim.poses import NEUTRAL_CATCHER, NEUTRAL_PICKER
    from tamp.sim.render import build_render_station

    if view not in VIEWS:
        raise TampError(f"unknown view {view!r} (known: {', '.join(VIEWS)})")
    if frames < 1:
        raise TampError(f"frames must be >= 1, got {frames}")
    if cavity not in SHAPE_IDS:
        raise TampError(f"unknown cavity {cavity!r} (known: {', '.join(SHAPE_IDS)})")
    if not 0.1 <= show_distance <= 2.0:
        raise TampError(f"show distance must lie in [0.1, 2.0] m, got {show_distance}")
    piece = None
    if view == "show":
        candidates = [p for p in scenario.pieces if show_shape in (None, p.shape)]
        if not candidates:
            raise TampError(f"the scenario has no {show_shape or 'piece'} to show")
        piece = candidates[0]
    cam = StationCamera(build_render_station(scenario, "kinect"))
    cam.set_arms(NEUTRAL_PICKER, NEUTRAL_CATCHER)
    expected = None
    if piece is not None:
        pose = ShowPose(piece.shape, show_distance, show_yaw_deg)
        X_WP = cam.camera.X_WC @ pose.X_CP()
        cam.set_piece_poses({piece.label: X_WP})
        expected = X_WP[:3, 3]
    elif view == "cavity":
        expected = solve_cavity_presentation(cam, cavity).X_WK[:3, 3]
    clean, _ = cam.render()
    rng = np.random.default_rng(seed)
    shots = noisy_frames(clean, KinectNoise() if noise is None else noise, rng, frames)
    base = PipelineConfig()
    pipe = Pipeline(cam.camera, replace(base, filter=replace(base.filter, frames=frames)))
    if view == "table":
        result = pipe.table(shots)
    elif view == "show":
        assert expected is not None
        result = pipe.show(shots, expected)
    else:
        assert expected is not None
        result = pipe.cavity(shots, expected)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = write_stages(result, shots[-1], pipe, out_dir)
    doc = {
        **result.view.to_json(),
        "frames": frames,
        "seed": seed,
        "timings_ms": {k: round(1000 * v, 3) for k, v in result.timings.items()},
        "camera": {
            "width": cam.camera.width, "height": cam.camera.height,
            "fx": cam.camera.fx, "fy": cam.camera.fy, "cx": cam.camera.cx, "cy": cam.camera.cy,
            "X_WC": np.round(cam.camera.X_WC, 6).tolist(),
        },
    }  # fmt: skip
    if expected is not None:
        doc["expected"] = [round(float(v), 6) for v in expected]
    path = out_dir / "observation.json"
    write_atomic(path, json.dumps(doc, indent=1) + "\n")
    return PerceiveReport(result.view, (*files, path), result.timings)


def write_stages(result: Result, raw: Frame, pipe: Pipeline, out_dir: Path) -> list[Path]:
    """The stage images of one pipeline run, as PNGs in ``out_dir`` (returns their paths)."""
    st = result.stages
    images: dict[str, npt.NDArray[np.uint8]] = {
        "1-camera": raw.rgb,
        "2-filtered": st.filtered,
        "3-depth": _depth_image(st.depth),
    }
    if st.segmentation is not None:
        seg = st.segmentation
        images["4-masks"] = _place(_selections(seg.selections), st.filtered.shape, seg.origin)
        colours = [r.colour for r in pipe.ranges]
        images["5-markers"] = _place(_markers(seg.markers, colours), st.filtered.shape, seg.origin)
    elif st.seeded is not None and st.seeded[0].size:
        markers, labels, origin = st.seeded
        images["4-region"] = _place(_region(labels), st.filtered.shape, origin)
        images["5-markers"] = _place(_markers(markers, ["seed"]), st.filtered.shape, origin)
    images["6-contours"] = _contours(st.filtered, result)
    if st.rectified:
        images["7-templates"] = _templates(result, pipe)
    paths = []
    for name, rgb in images.items():
        path = out_dir / f"{name}.png"
        if not cv2.imwrite(str(path), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
            raise TampError(f"cannot write {path}")
        paths.append(path)
    return paths


def _rgb255(colour: str) -> tuple[int, int, int]:
    if colour not in COLOUR_RGB:
        return (255, 255, 255)
    r, g, b = COLOUR_RGB[colour]
    return (round(255 * r), round(255 * g), round(255 * b))


def _place(
    part: npt.NDArray[np.uint8], shape: tuple[int, ...], origin: tuple[int, int]
) -> npt.NDArray[np.uint8]:
    """A window's image on a full-size black canvas at ``origin``."""
    out = np.zeros((shape[0], shape[1], 3), dtype=np.uint8)
    x0, y0 = origin
    h, w = part.shape[:2]
    out[y0 : y0 + h, x0 : x0 + w] = part
    return out


def _selections(selections: Any) -> npt.NDArray[np.uint8]:
    first = next(iter(selections.values()))
    out = np.zeros((*first.shape, 3), dtype=np.uint8)
    for colour, sel in selections.items():
        out[sel > 0] = _rgb255(colour)
    return out


def _markers(markers: npt.NDArray[np.int32], colours: list[str]) -> npt.NDArray[np.uint8]:
    out = np.zeros((*markers.shape, 3), dtype=np.uint8)
    out[markers == 0] = _UNKNOWN_RGB
    out[markers == BACKGROUND] = _BACKGROUND_RGB
    for k, colour in enumerate(colours):
        out[markers == k + 2] = _rgb255(colour)
    return out


def _region(labels: npt.NDArray[np.int32]) -> npt.NDArray[np.uint8]:
    out = np.full((*labels.shape, 3), _BACKGROUND_RGB, dtype=np.uint8)
    out[labels == 2] = (255, 255, 255)
    out[labels == -1] = (255, 0, 0)
    return out


def _depth_image(depth: npt.NDArray[np.float32]) -> npt.NDArray[np.uint8]:
    finite = np.isfinite(depth)
    out = np.zeros((*depth.shape, 3), dtype=np.uint8)
    if finite.any():
        lo, hi = float(depth[finite].min()), float(depth[finite].max())
        scaled = np.zeros(depth.shape, dtype=np.uint8)
        scaled[finite] = np.clip(255 * (hi - depth[finite]) / max(hi - lo, 1e-6), 0, 255)
        out = cv2.cvtColor(cv2.applyColorMap(scaled, cv2.COLORMAP_VIRIDIS), cv2.COLOR_BGR2RGB)
        out[~finite] = 0
    return np.asarray(out, dtype=np.uint8)


def _contours(filtered: npt.NDArray[np.uint8], result: Result) -> npt.NDArray[np.uint8]:
    out = np.ascontiguousarray(filtered.copy())
    blobs = result.view.blobs if isinstance(result.view, TableView) else (
        () if result.view.blob is None else (result.view.blob,)
    )  # fmt: skip
    for i, (segment, blob) in enumerate(zip(result.stages.segments, blobs, strict=True)):
        contours, _ = cv2.findContours(
            segment.mask.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE
        )
        cv2.drawContours(out, contours, -1, (255, 0, 255), 1, offset=(segment.x0, segment.y0))
        best = blob.best
        text = f"{i} {best.shape} {best.similarity:.2f} {best.rotation_deg:.0f}d"
        x, y = segment.x0, max(10, segment.y0 - 3)
        cv2.putText(out, text, (x, y), cv2.FONT_HERSHEY_SIMPLEX, 0.33, (0, 0, 0), 2, cv2.LINE_AA)
        cv2.putText(out, text, (x, y), cv2.FONT_HERSHEY_SIMPLEX, 0.33, (255, 255, 255), 1)
    return out


def _templates(result: Result, pipe: Pipeline) -> npt.NDArray[np.uint8]:
    """One row per blob: its rectified mask, the best template at its best angle, and the
    two overlaid (white: both, red: blob only, blue: template only)."""
    from tamp.perception.matching import template_mask

    blobs = result.view.blobs if isinstance(result.view, TableView) else (
        () if result.view.blob is None else (result.view.blob,)
    )  # fmt: skip
    rows = []
    for rect, blob in zip(result.stages.rectified, blobs, strict=True):
        best = blob.best
        tmpl = template_mask(get_shape(best.shape), best.rotation_deg, pipe.config.match)
        blob_img = np.repeat(rect.canvas[:, :, None], 3, axis=2).astype(np.uint8) * 255
        tmpl_img = np.repeat(tmpl[:, :, None], 3, axis=2).astype(np.uint8) * 255
        both = np.zeros_like(blob_img)
        both[rect.canvas & tmpl] = (255, 255, 255)
        both[rect.canvas & ~tmpl] = (255, 0, 0)
        both[~rect.canvas & tmpl] = (0, 90, 255)
        row = np.hstack([blob_img, tmpl_img, both])
        label = f"{best.shape} sim {best.similarity:.3f} rot {best.rotation_deg:.1f}"
        cv2.putText(row, label, (3, 12), cv2.FONT_HERSHEY_SIMPLEX, 0.38, (0, 255, 0), 1)
        rows.append(row)
    grid = np.vstack(rows)
    scale = max(1, math.floor(480 / max(1, grid.shape[0])))
    return np.asarray(
        cv2.resize(grid, None, fx=min(scale, 2), fy=min(scale, 2), interpolation=cv2.INTER_NEAREST),
        dtype=np.uint8,
    )
