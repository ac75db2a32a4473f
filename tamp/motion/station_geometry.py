"""The station's collision geometry and forward kinematics, for the planning models to copy
and follow: one bare station (``tamp.sim.station``, no pieces, no camera) built once.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from pydrake.geometry import Shape
from pydrake.math import RigidTransform
from pydrake.multibody.tree import ModelInstanceIndex, RigidBody

from tamp.arrays import vec
from tamp.motion.types import MotionState
from tamp.sim import station as st
from tamp.sim.scenario import CameraParams, Scenario


@dataclass(frozen=True)
class SourceBody:
    """A rigid body of the station to copy: its collision shapes in its own frame."""

    key: str
    """``<model instance>::<body>`` in the station."""
    shapes: tuple[tuple[Shape, RigidTransform], ...]


class StationGeometry:
    """The station's collision geometry and forward kinematics, built once (about 0.3 s).

    ``body_poses(state)`` gives the world pose of every station body for a motion state,
    which is how the obstacle frames of the planning models follow the other arm.
    """

    def __init__(self) -> None:
        scenario = Scenario(camera=CameraParams(enabled=False), visualise=False)
        self.station = st.build_station(scenario)
        plant = self.station.plant
        self.plant = plant
        self.context = plant.CreateDefaultContext()
        diagram_context = self.station.diagram.CreateDefaultContext()
        sg = self.station.scene_graph
        query: Any = sg.get_query_output_port().Eval(sg.GetMyContextFromRoot(diagram_context))
        inspector = query.inspector()
        self.instances: Mapping[str, ModelInstanceIndex] = MappingProxyType(
            {
                st.PICKER: self.station.picker,
                st.PICKER_GRIPPER: self.station.picker_gripper,
                st.CATCHER: self.station.catcher,
                st.CATCHER_SPHERE: self.station.catcher_sphere,
                st.TABLE: self.station.table,
            }
        )
        bodies: dict[str, SourceBody] = {}
        for name, instance in self.instances.items():
            for index in plant.GetBodyIndices(instance):
                body = plant.get_body(index)
                shapes = tuple(
                    (inspector.GetShape(g), inspector.GetPoseInFrame(g))
                    for g in plant.GetCollisionGeometriesForBody(body)
                )
                bodies[f"{name}::{body.name()}"] = SourceBody(f"{name}::{body.name()}", shapes)
        self.bodies: Mapping[str, SourceBody] = MappingProxyType(bodies)
        self._fingers = [
            plant.GetJointByName(n, self.station.picker_gripper).position_start()
            for n in ("gripper_left", "gripper_right")
        ]

    def body(self, key: str) -> RigidBody:
        instance, name = key.split("::")
        return self.plant.GetBodyByName(name, self.instances[instance])

    def set_state(self, state: MotionState) -> None:
        plant, ctx = self.plant, self.context
        plant.SetPositions(ctx, self.station.picker, vec(state.picker))
        plant.SetPositions(ctx, self.station.catcher, vec(state.catcher))
        q = plant.GetPositions(ctx).copy()
        for i in self._fingers:
            q[i] = state.gripper_opening
        plant.SetPositions(ctx, q)

    def pose(self, key: str) -> RigidTransform:
        """World pose of station body ``key`` at the last ``set_state``."""
        return self.body(key).EvalPoseInWorld(self.context)

    def relative(self, key: str, base: str) -> RigidTransform:
        """Pose of body ``key`` in body ``base`` at the last ``set_state``."""
        return self.pose(base).InvertAndCompose(self.pose(key))
