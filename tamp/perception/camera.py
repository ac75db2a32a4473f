"""The one adapter to the station's camera: clean RGB-D renders plus Kinect-like noise.

``StationCamera`` renders the station's ``RgbdSensor`` (VTK through EGL) in a context whose
arm joints and piece poses the caller sets, and knows the camera's intrinsics and pose.
``add_noise`` makes a clean render into one noisy Kinect frame; seeded draws make repeated
frames of a still scene differ as a real sensor's do. The depth model follows the Kinect v1
literature: an axial standard deviation growing with the square of the distance
(Nguyen, Izadi and Lovell 2012: 1.2 mm + 1.9 mm (z - 0.4 m)^2), then quantisation in
disparity space (1/8 pixel of an 11-bit disparity at focal length 580 px and baseline
0.075 m, a step of about 2.9 mm at 1 m), and optional dropouts; the colour model adds
Gaussian noise per pixel and channel. Rendering is deterministic, so a scene is rendered
once and its N frames are N noise draws.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from tamp.errors import TampError
from tamp.perception.geometry import Array, PinholeCamera

if TYPE_CHECKING:
    from tamp.sim.station import Station

PARKED_W = (-3.0, 0.0, -1.0)
"""Where a piece that takes no part in a view waits: under the floor, outside every view."""


@dataclass(frozen=True)
class KinectNoise:
    """Sensor noise. Depth std at distance z: depth_base + depth_quadratic (z - depth_ref)^2
    (metres); depth quantised to disparity steps of ``disparity_step`` pixels with
    focal length x baseline ``focal_baseline`` (px m; 0 turns quantisation off); a fraction
    ``dropout`` of depth pixels lost (non-finite); colour std ``colour_std`` in 0..255 units."""

    colour_std: float = 5.0
    depth_base: float = 0.0012
    depth_quadratic: float = 0.0019
    depth_ref: float = 0.4
    disparity_step: float = 0.125
    focal_baseline: float = 580.0 * 0.075
    dropout: float = 0.0

    def __post_init__(self) -> None:
        for name in ("colour_std", "depth_base", "depth_quadratic", "disparity_step"):
            if getattr(self, name) < 0:
                raise TampError(f"KinectNoise.{name} must be >= 0, got {getattr(self, name)}")
        if not 0.0 <= self.dropout < 1.0:
            raise TampError(f"KinectNoise.dropout must lie in [0, 1), got {self.dropout}")
        if self.focal_baseline < 0:
            raise TampError(f"KinectNoise.focal_baseline must be >= 0, got {self.focal_baseline}")

    @classmethod
    def none(cls) -> KinectNoise:
        """A perfect sensor: the clean render itself."""
        return cls(0.0, 0.0, 0.0, 0.4, 0.0, 0.0, 0.0)

    def depth_std(self, z: npt.ArrayLike) -> Array:
        """Axial depth standard deviation (m) at distance z (m)."""
        zz = np.asarray(z, dtype=np.float64)
        out: Array = self.depth_base + self.depth_quadratic * (zz - self.depth_ref) ** 2
        return out


@dataclass(frozen=True, eq=False)
class Frame:
    """One RGB-D frame: rgb (H, W, 3) uint8 and depth (H, W) float32 metres along the optical
    axis, non-finite where the sensor has no reading."""

    rgb: npt.NDArray[np.uint8]
    depth: npt.NDArray[np.float32]


def add_noise(clean: Frame, noise: KinectNoise, rng: np.random.Generator) -> Frame:
    """One noisy frame of the clean render (draws colour, then depth, then dropouts)."""
    rgb = clean.rgb.astype(np.float32)
    if noise.colour_std > 0:
        rgb += np.float32(noise.colour_std) * rng.standard_normal(rgb.shape, dtype=np.float32)
    out_rgb = np.clip(np.rint(rgb), 0, 255).astype(np.uint8)
    finite = np.isfinite(clean.depth)
    z = np.where(finite, clean.depth, np.float32(1.0)).astype(np.float32)
    if noise.depth_base > 0 or noise.depth_quadratic > 0:
        std = noise.depth_std(z).astype(np.float32)
        z += std * rng.standard_normal(z.shape, dtype=np.float32)
    if noise.disparity_step > 0 and noise.focal_baseline > 0:
        fb, step = np.float32(noise.focal_baseline), np.float32(noise.disparity_step)
        with np.errstate(divide="ignore", invalid="ignore"):
            z = fb / (np.rint(fb / z / step) * step)
    if noise.dropout > 0:
        finite &= rng.random(z.shape, dtype=np.float32) >= noise.dropout
    return Frame(out_rgb, np.where(finite, z, np.float32(np.inf)).astype(np.float32))


def noisy_frames(
    clean: Frame, noise: KinectNoise, rng: np.random.Generator, count: int
) -> list[Frame]:
    """``count`` independent noisy frames of one still scene."""
    return [add_noise(clean, noise, rng) for _ in range(count)]


@dataclass(frozen=True)
class SensorProfile:
    """A sensor: the Kinect noise of every frame, and what degrades a whole scene.

    ``lighting``: the range of a gain on the colour image drawn once per scene (an episode's
    light), with each channel's gain up to ``tint`` apart (its colour); ``blur_px``: the std
    of a Gaussian blur of the colour image (defocus); ``downsample``: the colour and depth
    images seen at 1/n of the resolution (block means, repeated back to full size, so the
    intrinsics stay); ``edge_holes``: the chance, per frame, that a depth pixel on a depth
    edge (a step of more than 1 cm to a neighbour) reads nothing, as a Kinect's do;
    ``shadows``: the amplitude of dappled light, a smooth random gain field of correlation
    length ``shadow_px`` drawn per scene (shade and glare that cut into a piece's face)."""

    name: str = "default"
    noise: KinectNoise = KinectNoise()
    lighting: tuple[float, float] = (1.0, 1.0)
    tint: float = 0.0
    blur_px: float = 0.0
    downsample: int = 1
    edge_holes: float = 0.0
    shadows: float = 0.0
    shadow_px: float = 12.0

    def scene(self, clean: Frame, rng: np.random.Generator) -> Frame:
        """The scene as this sensor sees it before per-frame noise (one draw of the light)."""
        if self == SensorProfile(self.name, self.noise):
            return clean
        gain = rng.uniform(*self.lighting) * (1.0 + self.tint * rng.uniform(-1.0, 1.0, 3))
        rgb: Any = clean.rgb.astype(np.float64) * gain
        depth: Any = clean.depth.astype(np.float64)
        import cv2

        if self.shadows > 0:  # dappled light: a smooth random gain field of the scene
            field = cv2.GaussianBlur(rng.standard_normal(depth.shape), (0, 0), self.shadow_px)
            field *= self.shadows / max(1e-12, float(np.abs(field).max()))
            rgb *= np.clip(1.0 + field, 0.0, None)[:, :, None]
        if self.blur_px > 0:
            rgb = cv2.GaussianBlur(rgb, (0, 0), self.blur_px)
        if self.downsample > 1:
            rgb, depth = _coarse(rgb, self.downsample), _coarse(depth, self.downsample)
        return Frame(np.clip(np.rint(rgb), 0, 255).astype(np.uint8), depth.astype(np.float32))

    def frames(self, scene: Frame, rng: np.random.Generator, count: int) -> list[Frame]:
        """``count`` noisy frames of a scene this sensor sees (``scene``'s output)."""
        frames = noisy_frames(scene, self.noise, rng, count)
        if self.edge_holes <= 0:
            return frames
        edges = _depth_edges(scene.depth)
        out = []
        for f in frames:
            lost = edges & (rng.random(edges.shape) < self.edge_holes)
            out.append(Frame(f.rgb, np.where(lost, np.float32(np.inf), f.depth)))
        return out


def _coarse(image: Array, n: int) -> Array:
    """``image`` at 1/n resolution (means of n x n blocks), repeated back to its size."""
    h, w = image.shape[:2]
    hh, ww = h - h % n, w - w % n
    blocks = image[:hh, :ww].reshape(hh // n, n, ww // n, n, *image.shape[2:])
    with np.errstate(invalid="ignore"):
        small = blocks.mean(axis=(1, 3))
    out = np.array(image, copy=True)
    out[:hh, :ww] = np.repeat(np.repeat(small, n, axis=0), n, axis=1)
    return out


def _depth_edges(depth: npt.NDArray[np.float32], step: float = 0.01) -> npt.NDArray[np.bool_]:
    """Pixels with a neighbour more than ``step`` nearer or farther (or unread)."""
    z = np.where(np.isfinite(depth), depth, np.float32(100.0))
    edge = np.zeros(z.shape, dtype=bool)
    dy, dx = np.abs(np.diff(z, axis=0)) > step, np.abs(np.diff(z, axis=1)) > step
    edge[1:] |= dy
    edge[:-1] |= dy
    edge[:, 1:] |= dx
    edge[:, :-1] |= dx
    return edge


HARD = SensorProfile(
    name="hard",
    noise=KinectNoise(colour_std=15.0, depth_base=0.003, depth_quadratic=0.006, dropout=0.02),
    lighting=(0.6, 1.2),
    tint=0.08,
    blur_px=4.0,
    downsample=6,
    edge_holes=1.0,
    shadows=0.5,
)
"""A harder sensor: light and shade drawn per scene, blur, a sixth of the resolution, more
depth noise and dropouts, and no depth at depth edges."""
PROFILES = {"default": SensorProfile(), "hard": HARD}


class StationCamera:
    """The station's Kinect: a diagram context to pose the scene in, and its renders.

    The station must have its camera enabled; ``tamp.perception.scenes`` builds one with all
    ten pieces as free bodies, so one diagram serves every layout (building costs seconds,
    a render tens of milliseconds).
    """

    def __init__(self, station: Station) -> None:
        if station.camera is None:
            raise TampError("the station has no camera (camera.enabled: false)")
        self.station = station
        self.context = station.diagram.CreateDefaultContext()
        self.plant_context = station.plant.GetMyMutableContextFromRoot(self.context)
        self.camera = self._pinhole()

    def _pinhole(self) -> PinholeCamera:
        from tamp.sim.station import CAMERA_FRAME

        assert self.station.camera is not None
        info = self.station.camera.default_color_render_camera().core().intrinsics()
        plant = self.station.plant
        frame = plant.GetFrameByName(CAMERA_FRAME, self.station.picker)
        X_WC = np.asarray(frame.CalcPoseInWorld(self.plant_context).GetAsMatrix4())
        # Drake puts the centre of the top-left pixel at (0.5, 0.5); OpenCV (and this
        # package) at (0, 0). The renders agree with Drake's convention to 0.05 px.
        return PinholeCamera(
            info.width(), info.height(), info.focal_x(), info.focal_y(),
            info.center_x() - 0.5, info.center_y() - 0.5, X_WC,
        )  # fmt: skip

    def set_arms(self, picker: Sequence[float], catcher: Sequence[float]) -> None:
        plant, st = self.station.plant, self.station
        plant.SetPositions(self.plant_context, st.picker, _vec(picker))
        plant.SetPositions(self.plant_context, st.catcher, _vec(catcher))

    def piece_body(self, label: str) -> Any:
        instance = self.station.pieces[label]
        (index,) = self.station.plant.GetBodyIndices(instance)
        return self.station.plant.get_body(index)

    def set_piece_poses(self, poses: Mapping[str, Array | None]) -> None:
        """Put each named piece (by label) at its pose X_WP (4x4), or parked when None."""
        from pydrake.math import RigidTransform

        for label, X in poses.items():
            if X is None:
                X = np.eye(4)
                X[:3, 3] = PARKED_W
            self.station.plant.SetFreeBodyPose(
                self.plant_context, self.piece_body(label), RigidTransform(_mat(X))
            )

    def render(self) -> tuple[Frame, npt.NDArray[np.int16]]:
        """The clean frame and the label image (body index per pixel) of the current scene."""
        diagram = self.station.diagram

        def image(name: str) -> npt.NDArray[Any]:
            value: Any = diagram.GetOutputPort(name).Eval(self.context)
            return np.array(value.data, copy=True)

        rgba, depth, label = image("rgb_image"), image("depth_image"), image("label_image")
        return Frame(rgba[:, :, :3], depth[:, :, 0]), label[:, :, 0]

    def body_indices(self, label: str) -> list[int]:
        """Label-image values of a piece's body."""
        return [int(b) for b in self.station.plant.GetBodyIndices(self.station.pieces[label])]


def _vec(values: Sequence[float]) -> Any:
    return np.asarray(values, dtype=np.float64)


def _mat(X: Array) -> Any:
    return np.asarray(X, dtype=np.float64)
