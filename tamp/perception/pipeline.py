"""The whole pipeline of thesis 5.3: filter, segment, 3-D centroids, shape comparison.

``Pipeline`` holds a camera model, a configuration and the drawn templates; each of its three
views takes the last N frames of a still scene and returns one observation, its intermediate
images (for ``tamp.perception.perceive``) and the time each stage took:

* ``table``: every colour blob on the table (Algorithm 5), each compared with the shapes of
  its colour in the table's plane;
* ``show``: the piece the picker holds face on where the kinematics say it is (seeded
  watershed, colour from the mean of its pixels), compared in the plane square to the axis;
* ``cavity``: the cavity the catcher presents where it should be (seeded watershed),
  compared with every shape, its centre the neighbourhood average.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from tamp.domain.scene import TABLE_TOP_Z
from tamp.domain.shapes import PIECE_HEIGHT, SHAPE_IDS, shapes_of_colour
from tamp.errors import TampError
from tamp.perception import centroids as ct
from tamp.perception.camera import Frame
from tamp.perception.filters import FilterConfig, TemporalAverager, spatial_filter
from tamp.perception.geometry import Array, PinholeCamera, inverse, transform
from tamp.perception.matching import MatchConfig, Rectified, TemplateBank, rectify
from tamp.perception.observation import HeldView, PerceivedBlob, ShapeScore, TableView
from tamp.perception.segmentation import (
    Segment,
    Segmentation,
    SegmentationConfig,
    nearest_colour,
    segment_seeded,
    segment_table,
)

STAGES = ("filter", "segment", "centroid", "match")


@dataclass(frozen=True)
class SeedConfig:
    """A seeded watershed's sizes in metres at the object's distance: the seed disc's radius,
    the radius beyond which all is background, and (pieces only) the depth window about the
    expected depth outside which all is background."""

    seed_radius: float
    background_radius: float
    depth_window: float | None


@dataclass(frozen=True)
class PipelineConfig:
    """Every stage's parameters. ``table_top_z``: the table's height (the fallback plane when
    a blob has no depth reading); ``cavity_far_margin``: how far behind the nearest points
    of a cavity's neighbourhood a point may lie and still be averaged (5.3.3)."""

    filter: FilterConfig = field(default_factory=FilterConfig)
    segmentation: SegmentationConfig = field(default_factory=SegmentationConfig)
    match: MatchConfig = field(default_factory=MatchConfig)
    table_top_z: float = TABLE_TOP_Z
    piece_height: float = PIECE_HEIGHT
    show_seed: SeedConfig = field(default_factory=lambda: SeedConfig(0.004, 0.04, 0.04))
    cavity_seed: SeedConfig = field(default_factory=lambda: SeedConfig(0.003, 0.045, None))
    cavity_far_margin: float = 0.01


@dataclass(frozen=True, eq=False)
class Stages:
    """Intermediate results of one run, for pictures: the filtered image and depth, the
    segmentation (table) or the seeded markers and labels with their window origin (show,
    cavity), the segments and their rectified canvases."""

    filtered: npt.NDArray[np.uint8]
    depth: npt.NDArray[np.float32]
    segmentation: Segmentation | None
    seeded: tuple[npt.NDArray[np.int32], npt.NDArray[np.int32], tuple[int, int]] | None
    segments: tuple[Segment, ...]
    rectified: tuple[Rectified, ...]


@dataclass(frozen=True, eq=False)
class Result:
    """One observation with its stages, the wall-clock seconds each stage took and the CPU
    seconds this process spent in it (all threads; on a shared machine the fairer cost)."""

    view: TableView | HeldView
    stages: Stages
    timings: dict[str, float]
    cpu_timings: dict[str, float] = field(default_factory=dict)

    @property
    def total_s(self) -> float:
        return sum(self.timings.values())


class _Clock:
    def __init__(self) -> None:
        self.times = dict.fromkeys(STAGES, 0.0)
        self.cpu = dict.fromkeys(STAGES, 0.0)

    @contextmanager
    def stage(self, name: str) -> Iterator[None]:
        start, cpu = time.perf_counter(), time.process_time()
        try:
            yield
        finally:
            self.times[name] += time.perf_counter() - start
            self.cpu[name] += time.process_time() - cpu


class Pipeline:
    """The perception pipeline of one camera."""

    def __init__(self, camera: PinholeCamera, config: PipelineConfig | None = None) -> None:
        self.camera = camera
        self.config = config or PipelineConfig()
        self.bank = TemplateBank(self.config.match)
        self.ranges = self.config.segmentation.colour_ranges()
        self.averager = TemporalAverager(self.config.filter.frames)

    def _filter(
        self, frames: Sequence[Frame], keep_window: bool, clock: _Clock
    ) -> tuple[npt.NDArray[np.uint8], npt.NDArray[np.float32]]:
        """Push the frames into the temporal window (emptied first unless ``keep_window``)
        and filter the window's average."""
        with clock.stage("filter"):
            if not keep_window:
                self.averager.reset()
            if not frames and not len(self.averager):
                raise TampError("perception needs at least one frame")
            for f in frames:
                self.averager.push(f)
            rgb, depth = self.averager.average()
            return spatial_filter(rgb, self.config.filter), depth

    # -- table -------------------------------------------------------------------------------

    def table(self, frames: Sequence[Frame], keep_window: bool = False) -> Result:
        """Every piece on the table in the last ``filter.frames`` frames: those of ``frames``,
        after the window's earlier ones with ``keep_window`` (a stream: one new frame per
        call), else of ``frames`` alone (a new scene)."""
        cfg, clock = self.config, _Clock()
        rgb, depth = self._filter(frames, keep_window, clock)
        with clock.stage("segment"):
            seg = segment_table(rgb, cfg.segmentation)
        plane = ct.table_plane(cfg.table_top_z + cfg.piece_height)
        blobs, rects = [], []
        for s in seg.segments:
            blob, rect = self._blob(s, s.colour, depth, plane, None, clock)
            blobs.append(blob)
            rects.append(rect)
        stages = Stages(rgb, depth, seg, None, seg.segments, tuple(rects))
        return Result(TableView(tuple(blobs)), stages, clock.times, clock.cpu)

    # -- a piece held before the camera ----------------------------------------------------

    def show(
        self,
        frames: Sequence[Frame],
        expected_W: Sequence[float] | Array,
        R_WF: Array | None = None,
        colour: str | None = None,
        keep_window: bool = False,
    ) -> Result:
        """The piece the picker shows, expected with its centroid at ``expected_W``. Its face
        is compared in the plane with axes ``R_WF`` (default: the camera's, z along the
        optical axis), whose z must be the piece's own z axis (pointing away from the camera
        for the bottom face); the rotation is about that axis. ``colour``: the held blob's
        known colour (default: the mean colour of the segmented pixels). Frames and
        ``keep_window`` as for ``table``."""
        cfg, clock = self.config, _Clock()
        rgb, depth = self._filter(frames, keep_window, clock)
        expected = np.asarray(expected_W, dtype=np.float64)
        distance = float((inverse(self.camera.X_WC) @ np.append(expected, 1.0))[2])
        if distance <= 0:
            raise TampError(f"the expected piece position {tuple(expected)} is behind the camera")
        face_distance = distance - cfg.piece_height / 2
        with clock.stage("segment"):
            segment, markers, labels, origin = self._seeded(
                rgb, depth, expected, face_distance, cfg.show_seed
            )
        stages_seeded = (markers, labels, origin)
        if segment is None:
            stages = Stages(rgb, depth, None, stages_seeded, (), ())
            return Result(HeldView("show", "not_found", None), stages, clock.times, clock.cpu)
        colour = colour or nearest_colour(rgb, segment, self.ranges)
        R = self.camera.X_WC[:3, :3] if R_WF is None else np.asarray(R_WF, dtype=np.float64)
        plane = ct.FacePlane(transform(R, expected), -cfg.piece_height / 2)
        blob, rect = self._blob(segment, colour, depth, plane, None, clock)
        stages = Stages(rgb, depth, None, stages_seeded, (segment,), (rect,))
        return Result(HeldView("show", "found", blob), stages, clock.times, clock.cpu)

    # -- a cavity presented by the catcher -------------------------------------------------

    def cavity(
        self,
        frames: Sequence[Frame],
        expected_W: Sequence[float] | Array,
        R_WF: Array | None = None,
        shapes: Sequence[str] = SHAPE_IDS,
        keep_window: bool = False,
    ) -> Result:
        """The cavity the catcher presents, expected with its centre at ``expected_W``, facing
        the camera; compared with ``shapes`` in the plane with axes ``R_WF`` (default: the
        camera's x, and y and z flipped, so z points out of the toy towards the camera).
        Frames and ``keep_window`` as for ``table``."""
        cfg, clock = self.config, _Clock()
        rgb, depth = self._filter(frames, keep_window, clock)
        expected = np.asarray(expected_W, dtype=np.float64)
        distance = float((inverse(self.camera.X_WC) @ np.append(expected, 1.0))[2])
        if distance <= 0:
            raise TampError(f"the expected cavity position {tuple(expected)} is behind the camera")
        with clock.stage("segment"):
            segment, markers, labels, origin = self._seeded(
                rgb, depth, expected, distance, cfg.cavity_seed
            )
        stages_seeded = (markers, labels, origin)
        if segment is None:
            stages = Stages(rgb, depth, None, stages_seeded, (), ())
            return Result(HeldView("cavity", "not_found", None), stages, clock.times, clock.cpu)
        R = (
            self.camera.X_WC[:3, :3] @ np.diag([1.0, -1.0, -1.0])
            if R_WF is None
            else np.asarray(R_WF, dtype=np.float64)
        )
        plane = ct.FacePlane(transform(R, expected), 0.0)
        blob, rect = self._blob(segment, "", depth, plane, tuple(shapes), clock, 0.0)
        with clock.stage("centroid"):
            centre, _ = ct.neighbourhood_centre(
                depth,
                self.camera,
                blob.pixel,
                self.camera.fx * cfg.cavity_seed.background_radius * 0.6 / distance,
                cfg.cavity_far_margin,
            )
        if centre is not None:
            blob = PerceivedBlob(
                blob.colour, _point(centre), blob.face, blob.pixel, blob.area_px, blob.scores
            )
        stages = Stages(rgb, depth, None, stages_seeded, (segment,), (rect,))
        return Result(HeldView("cavity", "found", blob), stages, clock.times, clock.cpu)

    # -- shared steps ------------------------------------------------------------------------

    def _seeded(
        self,
        rgb: npt.NDArray[np.uint8],
        depth: npt.NDArray[np.float32],
        expected_W: Array,
        distance: float,
        seed: SeedConfig,
    ) -> tuple[Segment | None, npt.NDArray[np.int32], npt.NDArray[np.int32], tuple[int, int]]:
        ((u, v),) = self.camera.project(expected_W)
        f = self.camera.fx
        window = (
            None
            if seed.depth_window is None
            else (distance - seed.depth_window, distance + seed.depth_window)
        )
        segment, markers, labels = segment_seeded(
            rgb,
            (float(u), float(v)),
            f * seed.seed_radius / distance,
            f * seed.background_radius / distance,
            depth if window is not None else None,
            window,
        )
        half = int(np.ceil(f * seed.background_radius / distance)) + 1
        origin = (max(0, int(u) - half), max(0, int(v) - half))
        if segment is not None and segment.area < self.config.segmentation.min_area:
            segment = None
        return segment, markers, labels, origin

    def _blob(
        self,
        segment: Segment,
        colour: str,
        depth: npt.NDArray[np.float32],
        plane: ct.FacePlane,
        shapes: tuple[str, ...] | None,
        clock: _Clock,
        depth_behind: float | None = None,
    ) -> tuple[PerceivedBlob, Rectified]:
        cfg = self.config
        with clock.stage("centroid"):
            offset, _ = ct.plane_offset(segment, depth, self.camera, plane)
            X_WF = plane.frame(offset)
            X_CF = inverse(self.camera.X_WC) @ X_WF
        with clock.stage("match"):
            rect = rectify(segment, self.camera, X_CF, cfg.match)
            ids = shapes if shapes is not None else tuple(s.id for s in shapes_of_colour(colour))
            matches = self.bank.compare_all(rect, ids)
        with clock.stage("centroid"):
            face = ct.face_point_W(X_WF, rect.centre)
            behind = cfg.piece_height / 2 if depth_behind is None else depth_behind
            centroid = ct.body_centroid_W(face, X_WF, self.camera, behind)
        scores = tuple(ShapeScore(m.shape, m.similarity, m.rotation_deg) for m in matches)
        blob = PerceivedBlob(
            colour, _point(centroid), _point(face), segment.centroid(), segment.area, scores
        )
        return blob, rect


def _point(p: Array) -> tuple[float, float, float]:
    return (float(p[0]), float(p[1]), float(p[2]))
