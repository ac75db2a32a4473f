"""Segmentation (thesis 5.3.2): colour blobs on the table, and seeded regions.

``segment_table`` is Algorithm 5: threshold each piece colour in HSV, erode the selection
with a disc for the *sure foreground*, dilate it for the complement, the *sure background*,
let the watershed settle the band in between, and keep the connected components of each
colour above a minimum area, inside a region of interest. One watershed serves all colours
(each colour is one marker label), which gives the same regions as one watershed per colour
when pieces of different colours do not touch, at a quarter of the cost.

``segment_seeded`` is the thesis's variant for a cavity shown by the catcher and for a piece
shown by the picker: a seed where the object should be, background beyond a radius (and,
given a depth image, wherever the depth is far from the object's), and the watershed between.

The HSV range of each colour comes from its RGB in ``tamp.shapes``: hue within a tolerance,
saturation above a floor, and value above a fraction of the colour's own value, so that the
shaded sides of a prism (which the slightly oblique camera sees) fall outside and the blob is
the top face alone.
"""

from __future__ import annotations

import colorsys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from tamp.domain.colours import COLOUR_RGB
from tamp.errors import TampError

Mask = npt.NDArray[np.bool_]
Image = npt.NDArray[np.uint8]

BACKGROUND = 1
"""Watershed marker of the background; colour k of ``ColourRange``s is marker k + 2."""


@dataclass(frozen=True)
class ColourRange:
    """A colour's HSV selection in OpenCV units (hue 0..180 wrapping, saturation and value
    0..255)."""

    colour: str
    hue: float
    hue_tolerance: float
    s_min: int
    v_min: int

    def mask(self, hsv: Image) -> npt.NDArray[np.uint8]:
        """255 where an HSV image (OpenCV units) lies in this range, else 0."""
        lo, hi = round(self.hue - self.hue_tolerance), round(self.hue + self.hue_tolerance)
        spans = [(max(lo, 0), min(hi, 179))]
        if lo < 0:
            spans.append((lo + 180, 179))
        if hi > 179:
            spans.append((0, hi - 180))
        out = np.zeros(hsv.shape[:2], dtype=np.uint8)
        for a, b in spans:
            out |= np.asarray(cv2.inRange(hsv, (a, self.s_min, self.v_min), (b, 255, 255)))
        return out


def colour_ranges(
    colours: Mapping[str, tuple[float, float, float]] = COLOUR_RGB,
    hue_tolerance: float = 10.0,
    s_min: int = 100,
    v_fraction: float = 0.7,
) -> tuple[ColourRange, ...]:
    """The HSV range of each named RGB colour (0..1): hue +- ``hue_tolerance`` (OpenCV
    units), saturation >= ``s_min``, value >= ``v_fraction`` of the colour's value."""
    out = []
    for name, rgb in colours.items():
        h, _, v = colorsys.rgb_to_hsv(*rgb)
        out.append(ColourRange(name, 180.0 * h, hue_tolerance, s_min, round(255 * v * v_fraction)))
    return tuple(out)


@dataclass(frozen=True)
class SegmentationConfig:
    """Algorithm 5's parameters: erosion and dilation radii (pixels), the least blob area
    (pixels), the region of interest (x0, y0, x1, y1 in pixels; None: the whole image) and
    the colour ranges (None: ``colour_ranges()``)."""

    erode_radius: int = 1
    dilate_radius: int = 3
    min_area: int = 40
    roi: tuple[int, int, int, int] | None = None
    ranges: tuple[ColourRange, ...] | None = None

    def __post_init__(self) -> None:
        if self.erode_radius < 0 or self.dilate_radius < 1 or self.min_area < 1:
            raise TampError(
                "segmentation needs erode_radius >= 0, dilate_radius >= 1 and min_area >= 1, "
                f"got {self.erode_radius}, {self.dilate_radius}, {self.min_area}"
            )

    def colour_ranges(self) -> tuple[ColourRange, ...]:
        return self.ranges if self.ranges is not None else colour_ranges()


@dataclass(frozen=True, eq=False)
class Segment:
    """One blob: its colour, its mask cropped to its bounding box at (x0, y0) in the image,
    and its area in pixels."""

    colour: str
    mask: Mask
    x0: int
    y0: int

    @property
    def area(self) -> int:
        return int(self.mask.sum())

    @property
    def bbox(self) -> tuple[int, int, int, int]:
        """(x0, y0, x1, y1), exclusive upper corner."""
        h, w = self.mask.shape
        return self.x0, self.y0, self.x0 + w, self.y0 + h

    def full(self, shape: tuple[int, int]) -> Mask:
        out = np.zeros(shape, dtype=bool)
        x0, y0, x1, y1 = self.bbox
        out[y0:y1, x0:x1] = self.mask
        return out

    def centroid(self) -> tuple[float, float]:
        """Pixel centroid (u, v) of the blob."""
        v, u = np.nonzero(self.mask)
        return float(u.mean()) + self.x0, float(v.mean()) + self.y0


@dataclass(frozen=True, eq=False)
class Segmentation:
    """What ``segment_table`` found, with its intermediate images (for ``run_perceive``):
    the colour selections, the watershed markers and the watershed labels (-1 on the lines),
    all cropped to the region of interest at ``origin``."""

    segments: tuple[Segment, ...]
    selections: Mapping[str, npt.NDArray[np.uint8]]
    markers: npt.NDArray[np.int32]
    labels: npt.NDArray[np.int32]
    origin: tuple[int, int] = (0, 0)


def disc(radius: int) -> npt.NDArray[np.uint8]:
    """A disc structuring element of the given radius (side 2 r + 1)."""
    return np.asarray(
        cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * radius + 1, 2 * radius + 1)),
        dtype=np.uint8,
    )


def _crop(
    image: npt.NDArray[np.generic], roi: tuple[int, int, int, int] | None
) -> tuple[npt.NDArray[np.generic], tuple[int, int]]:
    if roi is None:
        return image, (0, 0)
    h, w = image.shape[:2]
    x0, y0, x1, y1 = max(0, roi[0]), max(0, roi[1]), min(w, roi[2]), min(h, roi[3])
    if x1 <= x0 or y1 <= y0:
        raise TampError(f"region of interest {roi} lies outside the {w}x{h} image")
    return image[y0:y1, x0:x1], (x0, y0)


def segment_table(rgb: Image, config: SegmentationConfig) -> Segmentation:
    """Algorithm 5 on a filtered RGB image: the colour blobs inside the region of interest.

    Everything outside the dilated selections is sure background, so the watershed only has
    work inside each connected part of the dilated selection: it runs on each part's window
    alone (the same regions as one watershed over the image, at a fraction of the cost)."""
    cropped, origin = _crop(rgb, config.roi)
    image: Image = np.ascontiguousarray(cropped, dtype=np.uint8)
    hsv: Image = np.asarray(cv2.cvtColor(image, cv2.COLOR_RGB2HSV), dtype=np.uint8)
    ranges = config.colour_ranges()
    selections = {r.colour: r.mask(hsv) for r in ranges}
    any_colour = np.zeros(image.shape[:2], dtype=np.uint8)
    for sel in selections.values():
        any_colour |= sel
    dilated = np.asarray(cv2.dilate(any_colour, disc(config.dilate_radius)), dtype=np.uint8)
    contours, _ = cv2.findContours(dilated, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
    markers = np.full(image.shape[:2], BACKGROUND, dtype=np.int32)
    labels = np.full(image.shape[:2], BACKGROUND, dtype=np.int32)
    erode = disc(config.erode_radius) if config.erode_radius > 0 else None
    h, w = image.shape[:2]
    segments = []
    for contour in contours:
        x, y, bw, bh = cv2.boundingRect(contour)
        # A 2-pixel margin of sure background: OpenCV marks a window's outer frame as lines.
        x0, y0, x1, y1 = max(0, x - 2), max(0, y - 2), min(w, x + bw + 2), min(h, y + bh + 2)
        mine = np.zeros((y1 - y0, x1 - x0), dtype=np.uint8)
        cv2.drawContours(mine, [contour], -1, 1, thickness=-1, offset=(-x0, -y0))
        inside = mine > 0
        window = np.zeros((y1 - y0, x1 - x0), dtype=np.int32)
        present = []
        for k, r in enumerate(ranges):
            sel = selections[r.colour][y0:y1, x0:x1]
            if not sel[inside].any():
                continue
            sure = cv2.erode(sel, erode) if erode is not None else sel
            window[(sure > 0) & inside] = k + 2
            present.append((k, r, sel))
        window[dilated[y0:y1, x0:x1] == 0] = BACKGROUND
        markers[y0:y1, x0:x1][inside] = window[inside]
        cv2.watershed(np.ascontiguousarray(image[y0:y1, x0:x1]), window)
        labels[y0:y1, x0:x1][inside] = window[inside]
        for k, r, sel in present:
            # Watershed lines (-1) between a blob and the background go to the blob where
            # the pixel has the blob's colour, so blobs are not eroded by the line.
            region = inside & ((window == k + 2) | ((window == -1) & (sel > 0)))
            n, comp, stats, _ = cv2.connectedComponentsWithStats(
                region.astype(np.uint8), connectivity=8
            )
            for j in range(1, n):
                cx, cy, cw, ch, area = (int(v) for v in stats[j])
                if area >= config.min_area:
                    mask = comp[cy : cy + ch, cx : cx + cw] == j
                    segments.append(
                        Segment(r.colour, mask, x0 + cx + origin[0], y0 + cy + origin[1])
                    )
    return Segmentation(tuple(segments), selections, markers, labels, origin)


def segment_seeded(
    rgb: Image,
    seed: tuple[float, float],
    seed_radius: float,
    background_radius: float,
    depth: npt.NDArray[np.floating] | None = None,
    depth_range: tuple[float, float] | None = None,
    min_contrast: float = 40.0,
) -> tuple[Segment | None, npt.NDArray[np.int32], npt.NDArray[np.int32]]:
    """The region grown by the watershed from a disc of ``seed_radius`` around ``seed`` (u, v)
    against background beyond ``background_radius`` (pixels) and, with ``depth`` and
    ``depth_range``, at every finite depth outside that range (those pixels are also
    blackened for the watershed, so a depth edge is an edge). Returns (the segment or None
    when the seed is empty or off the image, the markers, the watershed labels), all in the
    window of side 2 * background_radius + 3 around the seed; the segment's colour is ''. A
    region that reaches the background ring, or whose mean colour differs from that of the
    background just around it by less than ``min_contrast`` (RGB distance), bounds no
    object: None."""
    h, w = rgb.shape[:2]
    u, v = seed
    if not (0 <= u < w and 0 <= v < h):
        empty = np.zeros((0, 0), dtype=np.int32)
        return None, empty, empty
    half = int(np.ceil(background_radius)) + 1
    x0, y0 = max(0, int(u) - half), max(0, int(v) - half)
    x1, y1 = min(w, int(u) + half + 1), min(h, int(v) + half + 1)
    image = np.ascontiguousarray(rgb[y0:y1, x0:x1])
    yy, xx = np.mgrid[y0:y1, x0:x1]
    r2 = (xx - u) ** 2 + (yy - v) ** 2
    markers = np.zeros(image.shape[:2], dtype=np.int32)
    markers[r2 >= background_radius**2] = BACKGROUND
    if depth is not None and depth_range is not None:
        d = depth[y0:y1, x0:x1]
        far = np.isfinite(d) & ((d < depth_range[0]) | (d > depth_range[1]))
        markers[far] = BACKGROUND
        # Blacken what lies outside the depth window, so the watershed sees an edge where
        # the object passes in front of something of its own colour.
        image = image.copy()
        image[far] = 0
    markers[r2 <= seed_radius**2] = 2
    labels = markers.copy()
    cv2.watershed(image, labels)
    region = labels == 2
    line = labels == -1
    if region.any() and line.any():
        # A watershed line pixel joins the region when its colour is nearer the region's mean
        # than the background's.
        inside = image[region].mean(axis=0)
        outside = image[labels == BACKGROUND].mean(axis=0) if (labels == BACKGROUND).any() else None
        if outside is not None:
            px = image[line].astype(np.float64)
            near = np.sum((px - inside) ** 2, axis=1) < np.sum((px - outside) ** 2, axis=1)
            region[np.nonzero(line)[0][near], np.nonzero(line)[1][near]] = True
    count, comp = cv2.connectedComponents(region.astype(np.uint8), connectivity=8)
    iu, iv = round(u) - x0, round(v) - y0
    label = comp[min(iv, comp.shape[0] - 1), min(iu, comp.shape[1] - 1)]
    if count <= 1 or label == 0:
        return None, markers, labels
    found = comp == label
    ys, xs = np.nonzero(found)
    if np.max((xs + x0 - u) ** 2 + (ys + y0 - v) ** 2) >= (background_radius - 1.5) ** 2:
        return None, markers, labels  # it leaked to the background ring: nothing bounded
    around = (cv2.dilate(found.astype(np.uint8), disc(2)) > 0) & ~found & (labels == BACKGROUND)
    if not around.any():
        return None, markers, labels
    contrast = np.linalg.norm(image[found].mean(axis=0) - image[around].mean(axis=0))
    if contrast < min_contrast:
        return None, markers, labels  # no edge: the seed fell on plain background
    bx0, bx1, by0, by1 = xs.min(), xs.max() + 1, ys.min(), ys.max() + 1
    mask = comp[by0:by1, bx0:bx1] == label
    return Segment("", mask, int(bx0) + x0, int(by0) + y0), markers, labels


def nearest_colour(rgb: Image, segment: Segment, ranges: Sequence[ColourRange]) -> str:
    """The colour whose hue is nearest the mean hue of the segment's pixels (thesis: the colour
    of a shown piece is the mean of its pixels)."""
    x0, y0, x1, y1 = segment.bbox
    pixels = rgb[y0:y1, x0:x1][segment.mask].astype(np.float64).mean(axis=0)
    h, _, _ = colorsys.rgb_to_hsv(*(pixels / 255.0))
    hue = 180.0 * h

    def distance(r: ColourRange) -> float:
        d = abs(hue - r.hue) % 180.0
        return min(d, 180.0 - d)

    return min(ranges, key=distance).colour
