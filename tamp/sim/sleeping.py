"""Resting pieces sleep: locked, with every collision filtered, until something comes near.

Ten free pieces lying on the table cost the discrete solver more than both arms together
(each rests on a pressure patch that is solved every step), yet while nothing touches them
they do not move. A piece that has been still for ``SLEEP_AFTER`` seconds (every point
slower than ``STILL_SPEED``), with no robot body and no moving piece within ``WAKE_MARGIN``,
is put to sleep: its floating joint is locked (the solver drops its six velocities) and a
transient collision filter takes it out of every geometry query. It wakes (filter removed,
joint unlocked, at the same pose with zero velocity) as soon as any robot collision
geometry (the exact box, cylinder or sphere) or the bounding sphere of a moving piece comes
within ``WAKE_MARGIN`` of its own bounding sphere.
``PieceSleeper.update`` runs between simulator steps every ``CHECK_PERIOD`` of simulated
time; at the arms' speeds (TCP under 1 m/s) nothing crosses the margin between two checks.

This is the "sleeping" of game physics engines: a sleeping piece is exactly where a resting
piece would be, and the contact it would feel is zero; it only saves the work. A removed
piece (inserted into the sphere) is parked the same way, and never wakes.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from pydrake.geometry import (
    Box,
    CollisionFilterDeclaration,
    Cylinder,
    FilterId,
    GeometrySet,
    Mesh,
    SceneGraph,
    Sphere,
)
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import Joint, ModelInstanceIndex, RigidBody
from pydrake.systems.framework import Context

from tamp.arrays import Array
from tamp.domain.shapes import PIECE_DIAMETER, PIECE_HEIGHT
from tamp.errors import TampError

SLEEP_AFTER = 0.2
"""s of stillness before a piece sleeps."""
STILL_SPEED = 2e-3
"""m/s (and STILL_SPEED / 0.1 rad/s): a piece slower than this is still."""
WAKE_MARGIN = 0.05
"""m between bounding spheres that wakes a sleeping piece."""
CHECK_PERIOD = 0.02
"""s of simulated time between two checks."""
PIECE_RADIUS = math.hypot(PIECE_DIAMETER / 2, PIECE_HEIGHT / 2)
"""A piece's bounding sphere about its centroid."""


@dataclass(frozen=True)
class _Primitives:
    """The robot's collision geometry as arrays: body index, pose in the body, and the
    half-extents of each shape (box: x, y, z; cylinder: r, r, half length; sphere: r, 0, 0)."""

    body: npt.NDArray[np.int64]
    rotation: Array
    offset: Array
    size: Array
    kind: npt.NDArray[np.int64]


_BOX, _CYLINDER, _SPHERE = 0, 1, 2


def _primitive(shape: Any) -> tuple[int, tuple[float, float, float], Array]:
    """(kind, half-extents, centre in the geometry frame)."""
    centre = np.zeros(3)
    if isinstance(shape, Mesh):
        # A mesh (the hollow ball) counts as its bounding sphere: conservative, and it only
        # decides when pieces wake.
        hull = shape.GetConvexHull()
        v = np.array([hull.vertex(i) for i in range(hull.num_vertices())])
        centre = (v.min(axis=0) + v.max(axis=0)) / 2
        return _SPHERE, (float(np.linalg.norm(v - centre, axis=1).max()), 0.0, 0.0), centre
    if isinstance(shape, Box):
        return _BOX, (shape.width() / 2, shape.depth() / 2, shape.height() / 2), centre
    if isinstance(shape, Cylinder):
        return _CYLINDER, (shape.radius(), shape.radius(), shape.length() / 2), centre
    if isinstance(shape, Sphere):
        return _SPHERE, (shape.radius(), 0.0, 0.0), centre
    raise TampError(f"no distance rule for robot collision shape {type(shape).__name__}")


def distances(prims: _Primitives, X_WB: Array, points: Array) -> Array:
    """(G, P): distance from each point (P, 3) to each primitive (0 inside), with X_WB
    (N, 4, 4) the poses of the bodies the primitives belong to."""
    X = X_WB[prims.body]
    R = np.einsum("gij,gjk->gik", X[:, :3, :3], prims.rotation)
    p = np.einsum("gij,gj->gi", X[:, :3, :3], prims.offset) + X[:, :3, 3]
    local = np.einsum("gji,gpj->gpi", R, points[None, :, :] - p[:, None, :])
    h = prims.size[:, None, :]
    box = np.linalg.norm(np.maximum(np.abs(local) - h, 0.0), axis=2)
    radial = np.maximum(np.hypot(local[..., 0], local[..., 1]) - h[..., 0], 0.0)
    cylinder = np.hypot(radial, np.maximum(np.abs(local[..., 2]) - h[..., 2], 0.0))
    sphere = np.maximum(np.linalg.norm(local, axis=2) - h[..., 0], 0.0)
    kind = prims.kind[:, None]
    return np.where(kind == _BOX, box, np.where(kind == _CYLINDER, cylinder, sphere))


class PieceSleeper:
    """Puts still pieces to sleep and wakes them (module docstring)."""

    def __init__(
        self,
        plant: MultibodyPlant,
        scene_graph: SceneGraph,
        pieces: Mapping[str, RigidBody],
        robots: Iterable[ModelInstanceIndex],
    ) -> None:
        self._plant = plant
        self._scene_graph = scene_graph
        self._bodies = dict(pieces)
        self._joints: dict[str, Joint] = {}
        for label, body in self._bodies.items():
            joint = _floating_joint(plant, body)
            self._joints[label] = joint
        inspector = scene_graph.model_inspector()
        self._everything = GeometrySet(inspector.GetAllGeometryIds())
        owner: list[int] = []
        R: list[Any] = []
        p: list[Any] = []
        size: list[tuple[float, float, float]] = []
        kind: list[int] = []
        for instance in robots:
            for index in plant.GetBodyIndices(instance):
                for g in plant.GetCollisionGeometriesForBody(plant.get_body(index)):
                    X = inspector.GetPoseInFrame(g)
                    k, h, centre = _primitive(inspector.GetShape(g))
                    owner.append(int(index))
                    R.append(X.rotation().matrix())
                    p.append(X.translation() + X.rotation().matrix() @ centre)
                    size.append(h)
                    kind.append(k)
        self._robot = _Primitives(
            np.array(owner), np.array(R), np.array(p), np.array(size), np.array(kind)
        )
        self._filters: dict[str, FilterId] = {}
        self._removed: set[str] = set()
        self._still = {label: 0.0 for label in self._bodies}

    @property
    def asleep(self) -> frozenset[str]:
        """Labels of the sleeping pieces (removed ones included)."""
        return frozenset(self._filters)

    def sleep(self, root: Context, label: str) -> None:
        if label in self._filters:
            return
        plant_context = self._plant.GetMyMutableContextFromRoot(root)
        self._joints[label].Lock(plant_context)
        manager = self._scene_graph.collision_filter_manager(
            self._scene_graph.GetMyMutableContextFromRoot(root)
        )
        geometries = GeometrySet(self._plant.GetCollisionGeometriesForBody(self._bodies[label]))
        declaration = CollisionFilterDeclaration().ExcludeBetween(geometries, self._everything)
        self._filters[label] = manager.ApplyTransient(declaration)

    def wake(self, root: Context, label: str) -> None:
        if label not in self._filters or label in self._removed:
            return
        manager = self._scene_graph.collision_filter_manager(
            self._scene_graph.GetMyMutableContextFromRoot(root)
        )
        manager.RemoveDeclaration(self._filters.pop(label))
        self._joints[label].Unlock(self._plant.GetMyMutableContextFromRoot(root))
        self._still[label] = 0.0

    def remove(self, root: Context, label: str) -> None:
        """Sleep for good (the piece left the scene)."""
        self.sleep(root, label)
        self._removed.add(label)

    def restore(self, root: Context, label: str) -> None:
        """Undo ``remove`` (the piece is back in play, awake)."""
        self._removed.discard(label)
        self.wake(root, label)

    def update(self, root: Context, elapsed: float) -> None:
        """One check, ``elapsed`` s of simulated time after the last."""
        plant_context = self._plant.GetMyContextFromRoot(root)
        poses: Any = self._plant.get_body_poses_output_port().Eval(plant_context)
        X_WB = np.array([X.GetAsMatrix4() for X in poses])
        labels = list(self._bodies)
        centres = X_WB[[int(self._bodies[k].index()) for k in labels], :3, 3]
        to_robot = distances(self._robot, X_WB, centres).min(axis=0)
        centre = dict(zip(labels, centres, strict=True))
        robot_near = dict(zip(labels, to_robot < PIECE_RADIUS + WAKE_MARGIN, strict=True))
        for label, body in self._bodies.items():
            if label in self._filters:
                continue
            V = body.EvalSpatialVelocityInWorld(plant_context)
            still = (
                np.linalg.norm(V.translational()) < STILL_SPEED
                and np.linalg.norm(V.rotational()) < STILL_SPEED / 0.1
            )
            self._still[label] = self._still[label] + elapsed if still else 0.0
        moving = [
            k for k in self._bodies if k not in self._filters and self._still[k] < SLEEP_AFTER
        ]
        for label, c in centre.items():
            if label in self._removed:
                continue
            near = bool(robot_near[label]) or any(
                np.linalg.norm(centre[m] - c) < 2 * PIECE_RADIUS + WAKE_MARGIN
                for m in moving
                if m != label
            )
            if near:
                self.wake(root, label)
            elif label not in self._filters and self._still[label] >= SLEEP_AFTER:
                self.sleep(root, label)


def _floating_joint(plant: MultibodyPlant, body: RigidBody) -> Joint:
    for index in plant.GetJointIndices(body.model_instance()):
        joint = plant.get_joint(index)
        if joint.child_body().index() == body.index():
            return joint
    raise TampError(f"piece body {body.name()!r} has no floating joint")
