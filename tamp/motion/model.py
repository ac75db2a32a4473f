"""Planning models: one small MultibodyPlant per arm whose only degrees of freedom are that
arm's seven joints, and a SceneGraphCollisionChecker over it.

Everything else is rigid collision geometry copied from the station (``tamp.sim.station``):
the arm's own end effector (the gripper's palm and fingers, or the sphere) welded to its
link 7; the table; the other arm, its end effector and what it holds, each body welded to
the world through a ``FixedOffsetFrame``; a held-piece slot on link 7 (picker) and
``PIECE_SLOTS`` table-piece slots. A frame's pose is a context parameter, so a new station
state (the other arm elsewhere, pieces moved, the fingers closed) costs a few parameter
writes, not a rebuild; unused slots are taken out by the checker's collision filter.
Pieces are modelled by their bounding cylinder (diameter PIECE_DIAMETER, height
PIECE_HEIGHT), conservative for any shape and any estimated rotation.

Collision margins are paddings of the checker: every signed distance it reports is the
true distance less the pair's padding (TABLE_MARGIN to the table, ENV_MARGIN to the other
arm and the pieces, SELF_MARGIN within the arm).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from pydrake.common import Parallelism
from pydrake.geometry import (
    Box,
    CollisionFilterDeclaration,
    Convex,
    Cylinder,
    Mesh,
    Shape,
    Sphere,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.inverse_kinematics import MinimumDistanceLowerBoundConstraint
from pydrake.multibody.plant import CoulombFriction, MultibodyPlant
from pydrake.multibody.tree import (
    BodyIndex,
    FixedOffsetFrame,
    Frame,
    JacobianWrtVariable,
    ModelInstanceIndex,
    RigidBody,
    SpatialInertia,
)
from pydrake.planning import (
    CollisionCheckerContext,
    RobotDiagram,
    RobotDiagramBuilder,
    SceneGraphCollisionChecker,
)

from tamp.arrays import Array, vec
from tamp.domain.shapes import PIECE_DIAMETER, PIECE_HEIGHT
from tamp.motion.station_geometry import StationGeometry
from tamp.motion.types import Arm, HeldPiece, MotionState
from tamp.sim import station as st
from tamp.sim.models import TABLE_TOP_Z, add_wam

PIECE_SLOTS = 10
"""Table pieces a planning model can hold (the toy has ten)."""
TABLE_MARGIN = 0.005
ENV_MARGIN = 0.01
SELF_MARGIN = 0.005
JOINT_MARGIN = 0.02
"""IK goals stay this far (rad) inside every joint limit."""
INFLUENCE = 0.10
"""Signed distances are computed up to this far (m); beyond it a pair counts as clear."""
CONSTRAINT_INFLUENCE = 0.05
"""A distance constraint sees a pair from this far beyond its bound (m)."""
TCP_IN_LINK7 = RigidTransform(p=np.array([0.0, 0.0, 0.06 + 0.115]))  # type: ignore[arg-type]
"""The picker's TCP (gripper_tcp) in its link 7 frame: tool plate plus 0.115."""
_PARK = RigidTransform(p=np.array([0.0, 0.0, -10.0]))  # type: ignore[arg-type]
"""Where an unused slot's frame rests (under the floor; it is also filtered)."""


def held_pose_in_tcp(held: HeldPiece) -> RigidTransform:
    """X_TP of a held piece: its z opposite the TCP's, rotated ``yaw_deg`` about the TCP z."""
    R = RotationMatrix.MakeZRotation(math.radians(held.yaw_deg)).multiply(
        RotationMatrix.MakeXRotation(math.pi)
    )
    return RigidTransform(R, vec(held.offset))


def piece_cylinder() -> Cylinder:
    return Cylinder(PIECE_DIAMETER / 2, PIECE_HEIGHT)


def table_piece_pose(x: float, y: float) -> RigidTransform:
    """The bounding cylinder of a piece resting on the table (rotation does not matter)."""
    return RigidTransform(vec([x, y, TABLE_TOP_Z + PIECE_HEIGHT / 2 + st.PIECE_CLEARANCE]))


def bounding_radius(shape: Shape, X_BG: RigidTransform) -> float:
    """Radius about the body origin of a sphere holding the shape."""
    offset = float(np.linalg.norm(X_BG.translation()))
    if isinstance(shape, Sphere):
        r = shape.radius()
    elif isinstance(shape, Cylinder):
        r = math.hypot(shape.radius(), shape.length() / 2)
    elif isinstance(shape, Box):
        r = 0.5 * math.sqrt(shape.width() ** 2 + shape.depth() ** 2 + shape.height() ** 2)
    elif isinstance(shape, Convex | Mesh):
        r = PIECE_DIAMETER  # only pieces are meshes; generous
    else:
        raise TypeError(f"no bounding radius for {type(shape).__name__}")
    return offset + r


class ArmModel:
    """The planning model of one arm (see the module docstring)."""

    def __init__(self, arm: Arm, geometry: StationGeometry) -> None:
        self.arm = arm
        self.geometry = geometry
        neutral = MotionState(picker=st.NEUTRAL_PICKER, catcher=st.NEUTRAL_CATCHER)
        geometry.set_state(neutral)

        builder = RobotDiagramBuilder(time_step=0.0)
        plant = builder.plant()
        instance = add_wam(plant, arm.value, geometry.pose(f"{arm.value}::wam_base"))
        link7 = plant.GetBodyByName("wam_link7", instance)
        ee = plant.AddModelInstance("end_effector")
        obstacles = plant.AddModelInstance("obstacles")
        self._add_end_effector(plant, ee, link7)
        self._add_world(plant, obstacles)
        plant.Finalize()
        _exclude_wrist(builder, plant, instance, ee)
        diagram: Any = builder.Build()
        self.diagram: Any = diagram
        """The RobotDiagram (plant + scene graph) the checker and constraints query."""
        self.plant: MultibodyPlant = plant
        self.instance = instance
        self.ee_instance = ee
        self.ee_bodies: list[RigidBody] = [
            plant.get_body(i)
            for i in plant.GetBodyIndices(ee)
            if plant.get_body(i) is not self.held_body
        ]
        """The end effector's bodies (palm and fingers, or the sphere), not the held slot."""
        self.link7 = link7
        self._add_checker()
        self._diagram_context = diagram.CreateDefaultContext()
        self.plant_context = plant.GetMyMutableContextFromRoot(self._diagram_context)
        """A plant context (of a full diagram context, so geometry queries work) kept in
        step with the state: for the optimisers' distance constraints."""
        lower = plant.GetPositionLowerLimits()
        upper = plant.GetPositionUpperLimits()
        self.lower: Array = np.asarray(lower, float)
        self.upper: Array = np.asarray(upper, float)
        self.velocity: Array = np.asarray(plant.GetVelocityUpperLimits(), float)
        self.acceleration: Array = np.asarray(plant.GetAccelerationUpperLimits(), float)
        self.reach = self._joint_reach(instance, ee)
        self._fk_context = plant.CreateDefaultContext()
        self._state_key: tuple[object, ...] | None = None
        self.set_state(neutral)

    def _add_end_effector(
        self, plant: MultibodyPlant, ee: ModelInstanceIndex, link7: RigidBody
    ) -> None:
        """The arm's own end effector, each body on a frame of link 7 (fingers move); the
        picker's TCP and held-piece slot, the catcher's cavity frames."""
        arm, geometry = self.arm, self.geometry
        own_ee = st.PICKER_GRIPPER if arm is Arm.PICKER else st.CATCHER_SPHERE
        link7_key = f"{arm.value}::wam_link7"
        self._ee_frames: dict[str, FixedOffsetFrame] = {}
        for key in geometry.bodies:
            if key.startswith(own_ee + "::"):
                X = geometry.relative(key, link7_key)
                frame = self._mount(plant, key, ee, link7.body_frame(), X)
                self._ee_frames[key] = frame
        self.tcp: Frame | None = None
        self.held_body: RigidBody | None = None
        self._held_frame: FixedOffsetFrame | None = None
        if arm is Arm.PICKER:
            self.tcp = plant.AddFrame(FixedOffsetFrame("tcp", link7.body_frame(), TCP_IN_LINK7))
            self.held_body, self._held_frame = self._slot(
                plant, "held_piece", ee, link7.body_frame(), _PARK
            )
        self.cavity_frames: dict[str, Frame] = {}
        if arm is Arm.CATCHER:
            sphere = geometry.plant.GetBodyByName("sphere", geometry.instances[st.CATCHER_SPHERE])
            X_7S = geometry.relative(f"{st.CATCHER_SPHERE}::sphere", link7_key)
            for index in geometry.plant.GetFrameIndices(geometry.instances[st.CATCHER_SPHERE]):
                f = geometry.plant.get_frame(index)
                if f.name().startswith("cavity_") or f.name() == "sphere_centre":
                    assert f.body().index() == sphere.index()
                    X = X_7S.multiply(f.GetFixedPoseInBodyFrame())
                    self.cavity_frames[f.name()] = plant.AddFrame(
                        FixedOffsetFrame(f.name(), link7.body_frame(), X)
                    )

    def _add_world(self, plant: MultibodyPlant, obstacles: ModelInstanceIndex) -> None:
        """The world: the table, the other arm with its end effector, the slots."""
        geometry, other = self.geometry, self.arm.other
        other_ee = st.PICKER_GRIPPER if other is Arm.PICKER else st.CATCHER_SPHERE
        table_key = f"{st.TABLE}::table"
        self._mount(plant, table_key, obstacles, plant.world_frame(), geometry.pose(table_key))
        self.table_body = plant.GetBodyByName(table_key.replace("::", "__"))
        self._table_body_frame_key = table_key
        self._other_frames: dict[str, FixedOffsetFrame] = {}
        for key in geometry.bodies:
            if key.startswith((other.value + "::", other_ee + "::")):
                self._other_frames[key] = self._mount(
                    plant, key, obstacles, plant.world_frame(), geometry.pose(key)
                )
        self.other_held_body: RigidBody | None = None
        self._other_held_frame: FixedOffsetFrame | None = None
        if other is Arm.PICKER:
            self.other_held_body, self._other_held_frame = self._slot(
                plant, "other_held_piece", obstacles, plant.world_frame(), _PARK
            )
        self.piece_bodies: list[RigidBody] = []
        self._piece_frames: list[FixedOffsetFrame] = []
        for k in range(PIECE_SLOTS):
            body, frame = self._slot(
                plant, f"piece_slot_{k}", obstacles, plant.world_frame(), _PARK
            )
            self.piece_bodies.append(body)
            self._piece_frames.append(frame)

    def _add_checker(self) -> None:
        """The collision checker over the diagram, with the table's own margin."""
        plant, instance, ee = self.plant, self.instance, self.ee_instance
        make_checker: Any = SceneGraphCollisionChecker  # (the stubs lack its keywords)
        self.checker = make_checker(
            model=self.diagram,
            robot_model_instances=[instance, ee],
            edge_step_size=0.02,
            env_collision_padding=ENV_MARGIN,
            self_collision_padding=SELF_MARGIN,
            implicit_context_parallelism=Parallelism(1),
        )
        for body_index in plant.GetBodyIndices(instance) + plant.GetBodyIndices(ee):
            self.checker.SetPaddingBetween(
                plant.get_body(body_index), self.table_body, TABLE_MARGIN
            )
        self._nominal_filter = self.checker.GetFilteredCollisionMatrix().copy()
        self._robot_indices = [
            int(i) for i in plant.GetBodyIndices(instance) + plant.GetBodyIndices(ee)
        ]
        self.padding = self.checker.GetPaddingMatrix().copy()

    # --- construction helpers ----------------------------------------------------------------

    def _mount(
        self,
        plant: MultibodyPlant,
        key: str,
        instance: ModelInstanceIndex,
        parent: Frame,
        X: RigidTransform,
    ) -> FixedOffsetFrame:
        """A body with station body ``key``'s collision shapes, welded to a new frame of
        ``parent`` at ``X``; returns the frame (whose pose can change per context). The
        body is named after the key (``<instance>__<body>``)."""
        name = key.replace("::", "__")
        body = plant.AddRigidBody(name, instance, SpatialInertia.Zero())
        frame: Any = plant.AddFrame(FixedOffsetFrame(f"{name}_mount", parent, X))
        plant.WeldFrames(frame, body.body_frame(), RigidTransform())
        for i, (shape, X_BG) in enumerate(self.geometry.bodies[key].shapes):
            plant.RegisterCollisionGeometry(body, X_BG, shape, f"{name}_{i}", CoulombFriction())
        return frame

    @staticmethod
    def _slot(
        plant: MultibodyPlant,
        name: str,
        instance: ModelInstanceIndex,
        parent: Frame,
        X: RigidTransform,
    ) -> tuple[RigidBody, FixedOffsetFrame]:
        body = plant.AddRigidBody(name, instance, SpatialInertia.Zero())
        frame: Any = plant.AddFrame(FixedOffsetFrame(f"{name}_mount", parent, X))
        plant.WeldFrames(frame, body.body_frame(), RigidTransform())
        plant.RegisterCollisionGeometry(
            body, RigidTransform(), piece_cylinder(), name, CoulombFriction()
        )
        return body, frame

    def _joint_reach(self, instance: ModelInstanceIndex, ee: ModelInstanceIndex) -> Array:
        """R_j: an upper bound on the distance of any point of the moving chain beyond joint
        j from joint j's axis, so a step dq moves no point further than sum_j R_j |dq_j|."""
        plant = self.plant
        links = [plant.GetBodyByName(f"wam_link{j}", instance) for j in range(1, 8)]
        # Offsets between successive link frames (configuration independent).
        offsets = [0.0]
        for j in range(1, 7):
            joint = plant.GetJointByName(f"wam_j{j + 1}", instance)
            offsets.append(
                float(
                    np.linalg.norm(joint.frame_on_parent().GetFixedPoseInBodyFrame().translation())
                )
            )
        inspector = self.diagram.scene_graph().model_inspector()

        def body_radius(body: RigidBody) -> float:
            return max(
                (
                    bounding_radius(inspector.GetShape(g), inspector.GetPoseInFrame(g))
                    for g in plant.GetCollisionGeometriesForBody(body)
                ),
                default=0.0,
            )

        ctx = plant.CreateDefaultContext()
        X_W7 = links[6].EvalPoseInWorld(ctx)
        ee_radius = 0.0
        for index in plant.GetBodyIndices(ee):
            body = plant.get_body(index)
            if body is self.held_body:
                continue
            X = X_W7.InvertAndCompose(body.EvalPoseInWorld(ctx))
            # + 0.02: the fingers may open 1 cm wider than in the default context.
            extent = float(np.linalg.norm(X.translation())) + body_radius(body) + 0.02
            ee_radius = max(ee_radius, extent)
        # Held pieces sit at the TCP (or within a piece's size of it).
        ee_radius = max(
            ee_radius, float(np.linalg.norm(TCP_IN_LINK7.translation())) + PIECE_DIAMETER
        )
        reach = np.zeros(7)
        for j in range(7):
            best = 0.0
            for k in range(j, 7):
                along = sum(offsets[j + 1 : k + 1])
                extent = body_radius(links[k])
                if k == 6:
                    extent = max(extent, ee_radius)
                best = max(best, along + extent)
            reach[j] = best
        return reach

    # --- state ----------------------------------------------------------------------------

    def set_state(self, state: MotionState) -> None:
        """Move the obstacle frames and slots to ``state`` (cheap when nothing changed)."""
        state_key = (state.arm(self.arm.other), state.pieces, state.held, state.gripper_opening)
        if state_key == self._state_key:
            return
        self._state_key = state_key
        geometry = self.geometry
        geometry.set_state(state)
        poses: list[tuple[FixedOffsetFrame, RigidTransform]] = []
        for key, frame in self._other_frames.items():
            poses.append((frame, geometry.pose(key)))
        own_link7 = f"{self.arm.value}::wam_link7"
        for key, frame in self._ee_frames.items():
            poses.append((frame, geometry.relative(key, own_link7)))
        active: list[RigidBody] = []
        if self._held_frame is not None and self.held_body is not None:
            if self.arm is Arm.PICKER and state.held is not None:
                poses.append(
                    (self._held_frame, TCP_IN_LINK7.multiply(held_pose_in_tcp(state.held)))
                )
                active.append(self.held_body)
            else:
                poses.append((self._held_frame, _PARK))
        if self._other_held_frame is not None and self.other_held_body is not None:
            if state.held is not None:
                X_W7 = geometry.pose(f"{st.PICKER}::wam_link7")
                X = X_W7.multiply(TCP_IN_LINK7).multiply(held_pose_in_tcp(state.held))
                poses.append((self._other_held_frame, X))
                active.append(self.other_held_body)
            else:
                poses.append((self._other_held_frame, _PARK))
        if len(state.pieces) > PIECE_SLOTS:
            raise ValueError(f"at most {PIECE_SLOTS} pieces on the table, got {len(state.pieces)}")
        for k, frame in enumerate(self._piece_frames):
            if k < len(state.pieces):
                p = state.pieces[k]
                poses.append((frame, table_piece_pose(p.x, p.y)))
                active.append(self.piece_bodies[k])
            else:
                poses.append((frame, _PARK))

        def move(model: RobotDiagram, ctx: CollisionCheckerContext) -> None:
            plant_context = model.mutable_plant_context(ctx.model_context())
            for frame, X in poses:
                frame.SetPoseInParentFrame(plant_context, X)

        self.checker.PerformOperationAgainstAllModelContexts(move)
        for frame, X in poses:
            frame.SetPoseInParentFrame(self.plant_context, X)
        matrix = self._nominal_filter.copy()
        slots = [self.held_body, self.other_held_body, *self.piece_bodies]
        for body in slots:
            if body is None or any(body is a for a in active):
                continue
            b = int(body.index())
            for r in self._robot_indices:
                if r != b and matrix[r, b] == 0:
                    matrix[r, b] = matrix[b, r] = 1
        self.checker.SetCollisionFilterMatrix(matrix)

    def piece_body(self, state: MotionState, label: str) -> RigidBody:
        """The slot body standing for table piece ``label`` of ``state``."""
        for k, p in enumerate(state.pieces):
            if p.label == label:
                return self.piece_bodies[k]
        raise KeyError(label)

    def obstacle_body(self, station_key: str) -> RigidBody:
        """The copy of station body ``station_key`` (e.g. ``catcher_sphere::sphere``)."""
        return self.plant.GetBodyByName(station_key.replace("::", "__"))

    @contextmanager
    def relaxed(self, pairs: Iterable[tuple[RigidBody, RigidBody, float]]) -> Iterator[None]:
        """Within the block, each pair (a, b, padding) has at most that padding: for the
        moves that bring the gripper close to the table, a piece or the sphere on purpose."""
        saved = []
        for a, b, pad in pairs:
            i, j = int(a.index()), int(b.index())
            old = float(self.padding[i, j])
            if pad < old:
                saved.append((a, b, i, j, old))
                self.checker.SetPaddingBetween(a, b, pad)
                self.padding[i, j] = self.padding[j, i] = pad
        try:
            yield
        finally:
            for a, b, i, j, old in reversed(saved):
                self.checker.SetPaddingBetween(a, b, old)
                self.padding[i, j] = self.padding[j, i] = old

    def distance_constraint(self, bound: float) -> MinimumDistanceLowerBoundConstraint:
        """Every signed distance >= ``bound``, for IK and trajectory optimisation.

        Over the plant's geometry queries, not the checker: with paddings, the checker's
        version drops a pair at the influence distance while its padded distance still
        counts, a jump that stalls SNOPT. One bound for every pair; the paddings are then
        enforced by the checks. Unused slots are parked far away, out of its reach.
        """
        make: Any = MinimumDistanceLowerBoundConstraint  # (the stubs reject None)
        constraint: MinimumDistanceLowerBoundConstraint = make(
            self.plant, bound, self.plant_context, None, CONSTRAINT_INFLUENCE
        )
        return constraint

    # --- queries ----------------------------------------------------------------------------

    def clearance(self, q: Array, pads: Array | None = None) -> float:
        """Smallest signed distance less the pair's margin at ``q`` (INFLUENCE when nothing
        is that close): >= 0 means clear with the margins."""
        return self.clearances(q, pads)[0]

    def clearances(self, q: Array, pads: Array | None = None) -> tuple[float, float]:
        """(padded, true): the smallest signed distance at ``q`` less the pair's margin,
        and without it (each INFLUENCE when nothing is that close). ``pads`` overrides the
        margins (a padding matrix, e.g. one saved outside a ``relaxed`` block)."""
        rc = self.checker.CalcRobotClearance(vec(q), INFLUENCE)
        d = np.asarray(rc.distances(), float)
        if d.size == 0:
            return INFLUENCE, INFLUENCE
        robot = np.fromiter((int(i) for i in rc.robot_indices()), int, d.size)
        other = np.fromiter((int(i) for i in rc.other_indices()), int, d.size)
        true = d + self.padding[robot, other]
        padded = d if pads is None else true - pads[robot, other]
        return float(padded.min()), float(true.min())

    def describe_closest(self, q: Array, true_distance: bool = False) -> str:
        """The pair nearest to violating its margin at ``q`` (or, with ``true_distance``,
        the nearest pair), in words."""
        rc = self.checker.CalcRobotClearance(vec(q), INFLUENCE)
        d = np.asarray(rc.distances(), float)
        if d.size == 0:
            return "nothing within 10 cm"
        robot = [int(i) for i in rc.robot_indices()]
        other = [int(i) for i in rc.other_indices()]
        pads = self.padding[robot, other]
        i = int(np.argmin(d + pads if true_distance else d))
        r, o = robot[i], other[i]
        a, b = self.plant.get_body(BodyIndex(r)).name(), self.plant.get_body(BodyIndex(o)).name()
        pad = float(pads[i])
        true = float(d[i]) + pad
        where = f"{-true * 1000:.1f} mm inside" if true < 0 else f"{true * 1000:.1f} mm from"
        return f"{a} is {where} {b} (margin {pad * 1000:.0f} mm)"

    def closest_pair(self, q: Array) -> tuple[str, str, float]:
        """The bodies of the smallest padded distance at ``q`` (for error messages)."""
        rc = self.checker.CalcRobotClearance(vec(q), INFLUENCE)
        d = np.asarray(rc.distances(), float)
        if d.size == 0:
            return ("-", "-", INFLUENCE)
        i = int(np.argmin(d))
        a = self.plant.get_body(rc.robot_indices()[i]).name()
        b = self.plant.get_body(rc.other_indices()[i]).name()
        return (
            a,
            b,
            float(d[i]) + float(self.padding[rc.robot_indices()[i], rc.other_indices()[i]]),
        )

    def tcp_pose(self, q: Array) -> RigidTransform:
        """X_WT of the picker's TCP (the catcher: its link 7) at ``q``."""
        self.plant.SetPositions(self._fk_context, vec(q))
        frame = self.tcp if self.tcp is not None else self.link7.body_frame()
        return frame.CalcPoseInWorld(self._fk_context)

    def nudged(
        self, q: Array, offset_T: Iterable[float], steps: int = 3, turn: float = 0.0
    ) -> Array:
        """``q`` moved so that the TCP shifts by ``offset_T`` (metres, in its own frame) and
        turns by ``turn`` (rad) about its own z, keeping its orientation otherwise:
        Gauss-Newton steps on the TCP's spatial Jacobian (for shifts of millimetres and turns
        of degrees, where a full IK solve would be a thousand times the work)."""
        frame = self.tcp if self.tcp is not None else self.link7.body_frame()
        X0 = self.tcp_pose(q)
        p_goal = X0.translation() + X0.rotation().multiply(vec(np.asarray(list(offset_T))))
        R_goal = X0.rotation().multiply(RotationMatrix.MakeZRotation(turn))
        out = np.array(q, float)
        for _ in range(steps):
            X = self.tcp_pose(out)
            turn_left = R_goal.multiply(X.rotation().inverse()).ToAngleAxis()
            error = np.concatenate([turn_left.axis() * turn_left.angle(), p_goal - X.translation()])
            J = self.plant.CalcJacobianSpatialVelocity(
                self._fk_context, JacobianWrtVariable.kQDot, frame, vec(np.zeros(3)),
                self.plant.world_frame(), self.plant.world_frame(),
            )  # fmt: skip
            out = out + np.linalg.lstsq(J, error, rcond=None)[0]
        return out

    def within_limits(self, q: Array, margin: float = 0.0) -> bool:
        return bool(np.all(q >= self.lower + margin) and np.all(q <= self.upper - margin))


def _exclude_wrist(
    builder: RobotDiagramBuilder,
    plant: MultibodyPlant,
    instance: ModelInstanceIndex,
    ee: ModelInstanceIndex,
) -> None:
    """The end effector and a held piece are rigid with link 7: like link 7 (the URDF's
    wrist group) they never meet the wrist links 5 and 6, which stay 1.75 cm away.
    (A SceneGraph filter, so the checker and the optimisers' constraints share it.)"""
    wrist = [plant.GetBodyByName(f"wam_link{j}", instance) for j in (5, 6)]
    ee_bodies = [plant.get_body(i) for i in plant.GetBodyIndices(ee)]
    builder.scene_graph().collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeBetween(
            plant.CollectRegisteredGeometries(wrist),
            plant.CollectRegisteredGeometries(ee_bodies),
        )
    )
