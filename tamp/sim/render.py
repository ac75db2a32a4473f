"""A camera's images of a scenario's station (``tamp render`` writes the colour one as PNG).

The pose sets both arms (``tamp.sim.poses``): ``present`` shows the picker reaching towards
the sphere the catcher holds in the insertion region, with every piece on the table still in
view; ``neutral`` is the station's start pose (no arm in the Kinect's view). The camera is
the Kinect or ``overview``, a virtual camera farther away that sees the whole scene. The
cameras render with VTK through EGL (headless, no display needed). pydrake and OpenCV are
imported only when a function runs.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from tamp.errors import TampError
from tamp.sim.cameras import CAMERAS, OVERVIEW_EYE_W, OVERVIEW_FOV, OVERVIEW_SIZE, OVERVIEW_TARGET_W
from tamp.sim.poses import ARM_POSES

if TYPE_CHECKING:
    from pydrake.math import RigidTransform

    from tamp.sim.scenario import CameraParams, Scenario
    from tamp.sim.station import Station

POSES = tuple(ARM_POSES)
"""The named arm configurations of ``tamp.sim.poses``."""


@dataclass(frozen=True)
class CameraImages:
    """One camera frame: RGB (H, W, 3) uint8, depth (H, W) float32 metres (non-finite out of
    range) and label (H, W) int16 (the body index of what each pixel shows)."""

    rgb: npt.NDArray[np.uint8]
    depth: npt.NDArray[np.float32]
    label: npt.NDArray[np.int16]


def render_station(
    station: Station, arms: tuple[Sequence[float], Sequence[float]] | None = None
) -> CameraImages:
    """Render the station's camera with the pieces at their start poses and the arms at
    ``arms`` (picker joints, catcher joints), or in their neutral poses when None."""
    if station.camera is None:
        raise TampError("the scenario's camera is disabled (camera.enabled: false)")
    context = station.diagram.CreateDefaultContext()
    if arms is not None:
        plant = station.plant
        plant_context = plant.GetMyMutableContextFromRoot(context)
        picker: Any = np.asarray(arms[0], dtype=float)
        catcher: Any = np.asarray(arms[1], dtype=float)
        plant.SetPositions(plant_context, station.picker, picker)
        plant.SetPositions(plant_context, station.catcher, catcher)

    def image(name: str) -> npt.NDArray[Any]:
        value: Any = station.diagram.GetOutputPort(name).Eval(context)
        return np.array(value.data, copy=True)

    rgba, depth, label = image("rgb_image"), image("depth_image"), image("label_image")
    return CameraImages(rgba[:, :, :3], depth[:, :, 0], label[:, :, 0])


def look_at(
    eye: Sequence[float], target: Sequence[float], up: Sequence[float] = (0.0, 0.0, 1.0)
) -> RigidTransform:
    """X_WB of a camera frame B (z forward, x right, y down) at ``eye`` looking at
    ``target``, with ``up`` pointing up in the image."""
    from pydrake.math import RigidTransform, RotationMatrix

    z = np.asarray(target, dtype=float) - np.asarray(eye, dtype=float)
    z /= np.linalg.norm(z)
    x = np.cross(z, np.asarray(up, dtype=float))
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R: Any = np.column_stack([x, y, z])
    p: Any = np.asarray(eye, dtype=float)
    return RigidTransform(RotationMatrix(R), p)


def overview_params() -> CameraParams:
    from tamp.sim.scenario import CameraParams

    w, h = OVERVIEW_SIZE
    return CameraParams(width=w, height=h, fov=OVERVIEW_FOV, depth_min=0.1, depth_max=6.0)


def build_render_station(scenario: Scenario, camera: str = "kinect") -> Station:
    """The station of ``scenario`` whose ``camera`` is the named one (``CAMERAS``), with its
    images exported as in ``tamp.sim.station.build_station``."""
    from pydrake.systems.framework import DiagramBuilder

    from tamp.sim.station import Station, add_camera_sensor, add_station, build_station

    if camera not in CAMERAS:
        raise TampError(f"unknown camera {camera!r} (known: {', '.join(CAMERAS)})")
    scenario = replace(scenario, visualise=False)
    if camera == "kinect":
        return build_station(replace(scenario, camera=replace(scenario.camera, enabled=True)))
    builder = DiagramBuilder()
    parts = add_station(builder, replace(scenario, camera=replace(scenario.camera, enabled=False)))
    sensor = add_camera_sensor(
        builder,
        parts.scene_graph,
        overview_params(),
        parts.scene_graph.world_frame_id(),
        look_at(OVERVIEW_EYE_W, OVERVIEW_TARGET_W),
        "overview_camera",
    )
    builder.ExportOutput(sensor.color_image_output_port(), "rgb_image")
    builder.ExportOutput(sensor.depth_image_32F_output_port(), "depth_image")
    builder.ExportOutput(sensor.label_image_output_port(), "label_image")
    builder.ExportOutput(parts.scene_graph.get_query_output_port(), "query_object")
    diagram = builder.Build()
    diagram.set_name("station")
    return Station(**{**parts.__dict__, "camera": sensor}, diagram=diagram)


def render_scenario(
    scenario: Scenario, pose: str = "present", camera: str = "kinect"
) -> CameraImages:
    """The named camera's images of ``scenario`` with both arms in the named pose."""
    if pose not in ARM_POSES:
        raise TampError(f"unknown pose {pose!r} (known: {', '.join(ARM_POSES)})")
    return render_station(build_render_station(scenario, camera), ARM_POSES[pose])


def write_png(rgb: npt.NDArray[np.uint8], path: Path) -> None:
    """Write ``rgb`` as a PNG, atomically (``tamp.io.write_atomic``): ``path`` holds the
    previous image or the new one, never part of one, and is never a device."""
    import cv2

    from tamp.io import write_atomic

    ok, data = cv2.imencode(".png", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR))
    if not ok:
        raise TampError(f"{path}: cannot encode the image as PNG")
    write_atomic(path, data.tobytes())
