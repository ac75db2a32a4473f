"""The station: one MultibodyPlant + SceneGraph holding both arms, the table, the pieces and
(optionally) the Kinect as an RgbdSensor rendered by VTK through EGL.

``add_station`` puts the systems into a caller's DiagramBuilder (so controllers can be wired
in before building); ``build_station`` builds a diagram of just the station. Pieces are free
bodies resting 1 mm above the table at their scenario poses; the arms start in the neutral
poses below, which keep the camera's view of the table clear.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    DepthRange,
    DepthRenderCamera,
    FrameId,
    MakeRenderEngineVtk,
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    RenderCameraCore,
    RenderEngineVtkParams,
    Role,
    SceneGraph,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import LoadModelDirectives, ProcessModelDirectives
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    AddMultibodyPlantSceneGraph,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.multibody.tree import ModelInstanceIndex
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.sensors import CameraInfo, RgbdSensor
from pydrake.visualization import AddFrameTriadIllustration

from tamp.domain.scene import TABLE_TOP_Z
from tamp.domain.shapes import PIECE_HEIGHT
from tamp.sim.models import MODELS_DIR, make_parser
from tamp.sim.poses import NEUTRAL_CATCHER, NEUTRAL_PICKER
from tamp.sim.scenario import CameraParams, PiecePose, Scenario

SCENE_DIRECTIVES = MODELS_DIR / "scene.dmd.yaml"
RENDERER = "tamp_vtk"
PIECE_CLEARANCE = 0.001
"""Pieces start this far above the table top, so the neutral scene has no contact at all."""

GRIPPER_OPEN = (0.035, 0.035)
"""Finger positions (distance of each pad from the centre line) in the neutral pose."""

INSERTION_POINT_W = (0.95, 0.10, 1.15)
"""Where the catcher presents a cavity (ours): between the arms, above the table, within the
picker's top-down reach. Both arms reach it for every cavity (checked by IK when the motion
layer builds its pose library)."""
INSERTION_NORMAL_W = (0.0, 0.0, 1.0)
"""The presented cavity faces up: the picker inserts top-down, as it grasps, and gravity
pulls a released piece through the hole. Facing the picker (horizontal), a released piece
pivots on the rim and falls back out: only the 12 mm below the finger tips can enter."""

PICKER, PICKER_GRIPPER = "picker", "picker_gripper"
CATCHER, CATCHER_SPHERE = "catcher", "catcher_sphere"
TABLE = "table"
CAMERA_FRAME = "camera_optical"
"""Drake camera frame (z forward, x right, y down), a frame of the picker's base."""


@dataclass(frozen=True)
class StationParts:
    """What ``add_station`` put into a builder."""

    plant: MultibodyPlant
    scene_graph: SceneGraph
    picker: ModelInstanceIndex
    picker_gripper: ModelInstanceIndex
    catcher: ModelInstanceIndex
    catcher_sphere: ModelInstanceIndex
    table: ModelInstanceIndex
    pieces: Mapping[str, ModelInstanceIndex]
    """Piece label (blob id or shape id) -> model instance (named ``piece_<label>``)."""
    camera: RgbdSensor | None


@dataclass(frozen=True)
class Station(StationParts):
    """A built station diagram and its parts."""

    diagram: Diagram


def piece_pose(p: PiecePose) -> RigidTransform:
    """X_WP: the pose of a piece's body frame (its centroid) resting on the table."""
    z = TABLE_TOP_Z + PIECE_HEIGHT / 2 + PIECE_CLEARANCE
    R_WP = RotationMatrix.MakeZRotation(math.radians(p.yaw_deg))
    p_WP: Any = np.array([p.x, p.y, z])  # (pydrake's stubs mistype numpy vectors)
    return RigidTransform(R_WP, p_WP)


def add_station(
    builder: DiagramBuilder,
    scenario: Scenario,
    meshcat: Meshcat | None = None,
    weld_pieces: bool = False,
    before_finalize: Callable[[MultibodyPlant], None] | None = None,
    plant_config: MultibodyPlantConfig | None = None,
) -> StationParts:
    """Add the plant, scene graph, camera and (with ``meshcat``) visualisation to ``builder``.

    ``weld_pieces`` welds the pieces at their poses instead of letting them float (the
    viewer does this, so that its sliders move only the arms and fingers).
    ``before_finalize`` is called with the plant just before it is finalised, e.g. to add
    geometry of the caller's own (``tamp.sim.poses`` adds the camera's lines of sight) or to
    give actuators PD gains (``tamp.sim.controllers``).
    ``plant_config`` sets the plant's step, contact model and solver (``tamp.sim.simulation``
    passes its own); None: ``scenario.time_step`` with Drake's defaults.
    """
    if plant_config is None:
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, scenario.time_step)
    else:
        plant, scene_graph = AddMultibodyPlant(plant_config, builder)
    plant.set_name("plant")
    parser = make_parser(plant)
    ProcessModelDirectives(LoadModelDirectives(SCENE_DIRECTIVES), plant, parser)
    pieces: dict[str, ModelInstanceIndex] = {}
    for p in scenario.pieces:
        (instance,) = parser.AddModels(MODELS_DIR / "pieces" / f"{p.shape}.sdf")
        plant.RenameModelInstance(instance, f"piece_{p.label}")
        body = plant.GetBodyByName(p.shape, instance)
        if weld_pieces:
            plant.WeldFrames(plant.world_frame(), body.body_frame(), piece_pose(p))
        else:
            plant.SetDefaultFloatingBaseBodyPose(body, piece_pose(p))
        pieces[p.label] = instance
    if before_finalize is not None:
        before_finalize(plant)
    plant.Finalize()

    get = plant.GetModelInstanceByName
    picker, catcher = get(PICKER), get(CATCHER)
    plant.SetDefaultPositions(picker, np.array(NEUTRAL_PICKER))
    plant.SetDefaultPositions(catcher, np.array(NEUTRAL_CATCHER))
    plant.SetDefaultPositions(get(PICKER_GRIPPER), np.array(GRIPPER_OPEN))

    camera = None
    if scenario.camera.enabled:
        camera = _add_camera(builder, plant, scene_graph, scenario.camera)
    if meshcat is not None and scenario.visualise:
        camera_frame = plant.GetFrameByName(CAMERA_FRAME, picker)
        AddFrameTriadIllustration(
            scene_graph=scene_graph, frame=camera_frame, name="camera", length=0.12, radius=0.004
        )
        _add_meshcat(builder, scene_graph, meshcat)
    return StationParts(
        plant=plant,
        scene_graph=scene_graph,
        picker=picker,
        picker_gripper=get(PICKER_GRIPPER),
        catcher=catcher,
        catcher_sphere=get(CATCHER_SPHERE),
        table=get(TABLE),
        pieces=MappingProxyType(pieces),
        camera=camera,
    )


def build_station(
    scenario: Scenario,
    meshcat: Meshcat | None = None,
    weld_pieces: bool = False,
    before_finalize: Callable[[MultibodyPlant], None] | None = None,
    plant_config: MultibodyPlantConfig | None = None,
) -> Station:
    """A diagram of the station alone; the camera's images are exported as ``rgb_image``,
    ``depth_image`` and ``label_image``."""
    builder = DiagramBuilder()
    parts = add_station(builder, scenario, meshcat, weld_pieces, before_finalize, plant_config)
    if parts.camera is not None:
        builder.ExportOutput(parts.camera.color_image_output_port(), "rgb_image")
        builder.ExportOutput(parts.camera.depth_image_32F_output_port(), "depth_image")
        builder.ExportOutput(parts.camera.label_image_output_port(), "label_image")
    builder.ExportOutput(parts.scene_graph.get_query_output_port(), "query_object")
    diagram = builder.Build()
    diagram.set_name("station")
    return Station(**parts.__dict__, diagram=diagram)


def camera_info(params: CameraParams) -> CameraInfo:
    """Pinhole intrinsics from the horizontal field of view (square pixels)."""
    focal = (params.width / 2) / math.tan(params.fov / 2)
    cx, cy = (params.width - 1) / 2, (params.height - 1) / 2
    return CameraInfo(params.width, params.height, focal, focal, cx, cy)


def _add_camera(
    builder: DiagramBuilder, plant: MultibodyPlant, scene_graph: SceneGraph, params: CameraParams
) -> RgbdSensor:
    frame = plant.GetFrameByName(CAMERA_FRAME, plant.GetModelInstanceByName(PICKER))
    return add_camera_sensor(
        builder,
        scene_graph,
        params,
        plant.GetBodyFrameIdOrThrow(frame.body().index()),
        frame.GetFixedPoseInBodyFrame(),
        "camera",
    )


def add_camera_sensor(
    builder: DiagramBuilder,
    scene_graph: SceneGraph,
    params: CameraParams,
    parent_id: FrameId,
    X_PB: RigidTransform,
    name: str,
) -> RgbdSensor:
    """An RgbdSensor (colour, depth, label) rendered by our VTK renderer (added to
    ``scene_graph`` if it has none yet), its frame B (z forward, x right, y down) at ``X_PB``
    in the geometry frame ``parent_id`` (``scene_graph.world_frame_id()`` for a fixed camera).
    """
    if not scene_graph.HasRenderer(RENDERER):
        scene_graph.AddRenderer(RENDERER, MakeRenderEngineVtk(RenderEngineVtkParams(backend="EGL")))
    core = RenderCameraCore(
        RENDERER,
        camera_info(params),
        ClippingRange(params.depth_min * 0.5, params.depth_max * 1.5),
        RigidTransform(),
    )
    sensor = RgbdSensor(
        parent_id=parent_id,
        X_PB=X_PB,
        color_camera=ColorRenderCamera(core, show_window=False),
        depth_camera=DepthRenderCamera(core, DepthRange(params.depth_min, params.depth_max)),
    )
    builder.AddSystem(sensor)
    sensor.set_name(name)
    builder.Connect(scene_graph.get_query_output_port(), sensor.query_object_input_port())
    return sensor


def _add_meshcat(builder: DiagramBuilder, scene_graph: SceneGraph, meshcat: Meshcat) -> None:
    """Visual geometry, plus the collision geometry as a hidden layer ("collision")."""
    MeshcatVisualizer.AddToBuilder(
        builder, scene_graph, meshcat, MeshcatVisualizerParams(role=Role.kIllustration)
    )
    proximity = MeshcatVisualizerParams(
        role=Role.kProximity, prefix="collision", visible_by_default=False
    )
    MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat, proximity)
