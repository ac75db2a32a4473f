"""Denoising (thesis 5.3.1): a temporal average of the last N frames, then a spatial filter.

The thesis found the best combination to be a short temporal average (5 or 10 frames) and an
isotropic Gaussian of low deviation (sigma 0.5 to 1.5): the average reduces the variance of
uncorrelated pixel noise without blurring edges (the scene is still), the Gaussian takes the
rest. Box, median and bilateral filters are selectable for comparison. The averager keeps a
queue of frames and their running sum, as the thesis's does.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np
import numpy.typing as npt

from tamp.errors import TampError
from tamp.perception.camera import Frame

Float32 = npt.NDArray[np.float32]
SpatialFilter = Literal["none", "gaussian", "box", "median", "bilateral"]
SPATIAL_FILTERS: tuple[SpatialFilter, ...] = ("none", "gaussian", "box", "median", "bilateral")


@dataclass(frozen=True)
class FilterConfig:
    """``frames``: length N of the temporal average; ``spatial``: the filter applied after it,
    with ``sigma`` (gaussian, pixels), ``size`` (box and median: kernel side; bilateral:
    neighbourhood diameter), ``sigma_colour`` and ``sigma_space`` (bilateral)."""

    frames: int = 5
    spatial: SpatialFilter = "gaussian"
    sigma: float = 1.0
    size: int = 5
    sigma_colour: float = 70.0
    sigma_space: float = 5.0

    def __post_init__(self) -> None:
        if self.frames < 1:
            raise TampError(f"filter frames must be >= 1, got {self.frames}")
        if self.spatial not in SPATIAL_FILTERS:
            raise TampError(
                f"unknown spatial filter {self.spatial!r} (known: {', '.join(SPATIAL_FILTERS)})"
            )
        if self.sigma <= 0 or self.size < 1:
            raise TampError(
                f"filter sigma must be > 0 and size >= 1, got {self.sigma}, {self.size}"
            )


class TemporalAverager:
    """Average of the last ``frames`` frames, colour and depth (depth over the finite readings
    of each pixel; non-finite where a pixel had none). Colour sums are kept in integers, so
    the average is exact before its final rounding to uint8."""

    def __init__(self, frames: int) -> None:
        if not 1 <= frames <= 256:
            raise TampError(f"the averager needs 1 <= frames <= 256, got {frames}")
        self.frames = frames
        # Each frame's colour, depth with 0 for no reading, and where it has a reading.
        self._queue: deque[tuple[npt.NDArray[np.uint8], Float32, npt.NDArray[np.bool_]]] = deque()
        self._rgb_sum: npt.NDArray[np.uint16] | None = None
        self._depth_sum: Float32 | None = None
        self._depth_count: npt.NDArray[np.uint16] | None = None

    def __len__(self) -> int:
        return len(self._queue)

    def reset(self) -> None:
        """Forget every frame (a new scene: no afterimage of the old one)."""
        self._queue.clear()
        self._rgb_sum = self._depth_sum = self._depth_count = None

    def push(self, frame: Frame) -> None:
        if self._rgb_sum is None or self._rgb_sum.shape != frame.rgb.shape:
            self.reset()
            self._rgb_sum = np.zeros(frame.rgb.shape, dtype=np.uint16)
            self._depth_sum = np.zeros(frame.depth.shape, dtype=np.float32)
            self._depth_count = np.zeros(frame.depth.shape, dtype=np.uint16)
        assert self._depth_sum is not None and self._depth_count is not None
        if len(self._queue) == self.frames:
            old_rgb, old_reading, old_finite = self._queue.popleft()
            np.subtract(self._rgb_sum, old_rgb, out=self._rgb_sum, casting="unsafe")
            self._depth_sum -= old_reading
            self._depth_count -= old_finite
        finite = np.isfinite(frame.depth)
        reading = np.where(finite, frame.depth, np.float32(0.0))
        self._queue.append((frame.rgb, reading, finite))
        np.add(self._rgb_sum, frame.rgb, out=self._rgb_sum, casting="unsafe")
        self._depth_sum += reading
        self._depth_count += finite

    def average(self) -> tuple[npt.NDArray[np.uint8], Float32]:
        """(mean colour rounded to uint8 (H, W, 3), mean depth (H, W))."""
        if self._rgb_sum is None or not self._queue:
            raise TampError("the averager has no frames yet")
        assert self._depth_sum is not None and self._depth_count is not None
        rgb = cv2.convertScaleAbs(self._rgb_sum, alpha=1.0 / len(self._queue))
        with np.errstate(divide="ignore", invalid="ignore"):
            depth = self._depth_sum / self._depth_count
        depth[self._depth_count == 0] = np.inf
        return np.asarray(rgb, dtype=np.uint8), depth.astype(np.float32, copy=False)


def spatial_filter(
    image: npt.NDArray[np.uint8] | npt.NDArray[np.floating], config: FilterConfig
) -> npt.NDArray[np.uint8]:
    """The configured spatial filter of an image (uint8, or float in 0..255), as uint8."""
    img = np.clip(np.rint(image), 0, 255).astype(np.uint8) if image.dtype != np.uint8 else image
    img = np.asarray(img, dtype=np.uint8)
    kind = config.spatial
    if kind == "gaussian":
        return np.asarray(cv2.GaussianBlur(img, (0, 0), config.sigma), dtype=np.uint8)
    if kind == "box":
        return np.asarray(cv2.blur(img, (config.size, config.size)), dtype=np.uint8)
    if kind == "median":
        return np.asarray(cv2.medianBlur(img, config.size | 1), dtype=np.uint8)
    if kind == "bilateral":
        out = cv2.bilateralFilter(img, config.size, config.sigma_colour, config.sigma_space)
        return np.asarray(out, dtype=np.uint8)
    return img


def filter_frames(
    frames: Iterable[Frame], config: FilterConfig
) -> tuple[npt.NDArray[np.uint8], npt.NDArray[np.float32]]:
    """The filtered colour image (uint8) and averaged depth of the last ``config.frames`` of
    ``frames``."""
    averager = TemporalAverager(config.frames)
    for f in frames:
        averager.push(f)
    rgb, depth = averager.average()
    return spatial_filter(rgb, config), depth
