"""From a qualitative target to a goal configuration: the IK of ``tamp.motion.poses`` on the
current state (the other arm where it stands, the pieces where the belief puts them).

Every goal is collision-free with the margins, except the pairs a pose brings close on
purpose (``Resolved.relax``): at a grasp the fingers and the table, the fingers and the
piece; at an insertion the held piece and the sphere.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.tree import RigidBody

from tamp.arrays import Array, vec
from tamp.motion import poses
from tamp.motion.ik import FrameGoal, IkSolver
from tamp.motion.library import PoseLibrary
from tamp.motion.model import ENV_MARGIN, ArmModel
from tamp.motion.poses import Candidate
from tamp.motion.station_geometry import StationGeometry
from tamp.motion.types import (
    CATCHER_POSES,
    PICKER_POSES,
    Arm,
    HeldPiece,
    MotionError,
    MotionFailure,
    MotionState,
    PoseKind,
    TablePiece,
    Target,
)
from tamp.sim import station as st

Relax = list[tuple[RigidBody, RigidBody, float]]

INSERT_MARGIN = 0.005
"""At INSERT the held piece is INSERT_STANDOFF (1 cm) from the ball: its margin there."""
FALLBACK_IK_TRIES = 6
"""Collision-constrained IK solves for a grasp or insertion whose analytic rolls all fail."""
BRANCH_BOX = np.array([0.6, 0.6, 0.6, 0.6, 0.6, 0.6, 2 * np.pi])
"""How far (rad) a grasp IK from a nearby posture may move each joint (joint 7 turns the
roll, which the candidates set afterwards)."""
GRASP_SLACK = 0.002
"""A PRE_GRASP is chosen only if its GRASP below clears the margins by this much more, so
the GRASP solved later from it (a slightly different posture) is still clear."""
NEAR = 0.2
"""A grasp IK starting with the TCP this close (m) to its goal, pointing down, is seeded
from where the arm is rather than from the grid."""


def bound_for(relax: Relax) -> float:
    """The one distance bound of an optimiser's constraint under relaxations: the smallest
    margin left to any pair (ENV_MARGIN when nothing is relaxed)."""
    return min([ENV_MARGIN, *(pad for _, _, pad in relax)])


@dataclass(frozen=True)
class Resolved:
    q: Array
    relax: Relax = field(default_factory=list)
    grasp: HeldPiece | None = None
    solves: int = 0


def _down() -> Array:
    return vec([0.0, 0.0, -1.0])


class GoalResolver:
    def __init__(
        self,
        models: dict[Arm, ArmModel],
        solvers: dict[Arm, IkSolver],
        geometry: StationGeometry,
        library: PoseLibrary,
        rng: np.random.Generator,
    ) -> None:
        self.models = models
        self.solvers = solvers
        self.geometry = geometry
        self.library = library
        self.rng = rng
        self.cavities = poses.cavity_ids()
        self.squeeze = {shape: poses.squeeze_angle(shape) for shape in self.cavities}
        self.tiers: dict[str | None, list[list[float]]] = {
            shape: poses.grasp_tiers(
                TablePiece("", 0.0, 0.0, 0.0, shape),
                None if shape is None else self.squeeze[shape],
            )
            for shape in [*self.cavities, None]
        }

    def _tiers(self, piece: TablePiece) -> list[list[float]]:
        """``poses.grasp_tiers`` of the piece's shape (they do not depend on its pose)."""
        return self.tiers[piece.shape]

    # --- helpers ----------------------------------------------------------------------------

    def _clear(self, model: ArmModel, q: Array, relax: Relax, slack: float = 0.0) -> bool:
        with model.relaxed(relax):
            return model.clearance(q) >= slack

    def _blocked(self, model: ArmModel, q: Array, what: str) -> MotionError:
        return MotionError(
            MotionFailure.GOAL_IN_COLLISION,
            f"the {model.arm.value}'s {what} is blocked: {model.describe_closest(q)} (move "
            "the other arm or the piece, or choose another target)",
        )

    def grasp_relax(self, model: ArmModel, state: MotionState, label: str) -> Relax:
        piece = model.piece_body(state, label)
        return [(b, model.table_body, 0.0) for b in model.ee_bodies] + [
            (b, piece, 0.0) for b in model.ee_bodies
        ]

    def insert_relax(self, model: ArmModel) -> Relax:
        sphere = model.obstacle_body(f"{st.CATCHER_SPHERE}::sphere")
        bodies = [*model.ee_bodies, *([model.held_body] if model.held_body is not None else [])]
        return [(b, sphere, INSERT_MARGIN) for b in bodies]

    # --- the targets ------------------------------------------------------------------------

    def resolve(self, state: MotionState, arm: Arm, target: Target, deadline: float) -> Resolved:
        allowed = PICKER_POSES if arm is Arm.PICKER else CATCHER_POSES
        if target.kind not in allowed:
            names = ", ".join(sorted(k.value for k in allowed))
            raise MotionError(
                MotionFailure.INVALID,
                f"the {arm.value} has no pose {target.kind.value!r} (its poses: {names})",
            )
        model = self.models[arm]
        model.set_state(state)
        q0 = np.array(state.arm(arm), float)
        kind = target.kind
        if kind is PoseKind.NEUTRAL:
            q = poses.neutral(arm)
            if not self._clear(model, q, []):
                raise self._blocked(model, q, "neutral pose")
            return Resolved(q)
        if kind is PoseKind.JOINTS:
            assert target.q is not None
            q = np.array(target.q, float)
            if not model.within_limits(q):
                raise MotionError(
                    MotionFailure.INVALID, f"target joints {target} are outside the limits"
                )
            if not self._clear(model, q, []):
                raise self._blocked(model, q, f"configuration {target}")
            return Resolved(q)
        if kind is PoseKind.SHOW:
            return self._cached_or_solved(
                model, self.library.show, poses.show_goal(model, self.geometry), q0, deadline,
                "SHOW pose",
            )  # fmt: skip
        if kind is PoseKind.CAVITY:
            shape = self._cavity(target)
            return self._cached_or_solved(
                model, self.library.cavity[shape], poses.cavity_goal(model, shape), q0,
                deadline, f"pose presenting cavity {shape!r}",
            )  # fmt: skip
        if kind in (PoseKind.PRE_GRASP, PoseKind.GRASP):
            assert target.piece is not None
            piece = state.piece(target.piece)
            if piece.shape is not None and piece.shape not in self.squeeze:
                raise MotionError(
                    MotionFailure.INVALID,
                    f"piece {piece.label!r}: unknown shape {piece.shape!r} "
                    f"(shapes: {', '.join(self.squeeze)})",
                )
            return self._grasp(model, state, piece, q0, kind is PoseKind.PRE_GRASP, deadline)
        if kind is PoseKind.LIFT:
            return self._shift(model, q0, vec([0.0, 0.0, poses.LIFT_HEIGHT]), False, deadline)
        if kind is PoseKind.RETREAT:
            return self._shift(model, q0, vec([0.0, 0.0, -poses.RETREAT_DISTANCE]), True, deadline)
        shape = self._cavity(target)
        if state.held is None:
            raise MotionError(
                MotionFailure.INVALID, f"{target}: the picker holds nothing to insert"
            )
        return self._insert(model, state, shape, q0, kind is PoseKind.INSERT, deadline)

    def _cavity(self, target: Target) -> str:
        if target.cavity is None or target.cavity not in self.cavities:
            raise MotionError(
                MotionFailure.INVALID,
                f"unknown cavity {target.cavity!r} (cavities: {', '.join(self.cavities)})",
            )
        return target.cavity

    def _cached_or_solved(
        self,
        model: ArmModel,
        cached: Array,
        goal: FrameGoal,
        q0: Array,
        deadline: float,
        what: str,
    ) -> Resolved:
        if self._clear(model, cached, []):
            return Resolved(cached.copy())
        out = self.solvers[model.arm].solve(
            goal, [cached, q0], cached, self.rng, max_tries=FALLBACK_IK_TRIES, deadline=deadline
        )
        if out.q is None:
            raise self._blocked(model, cached, what)
        return Resolved(out.q, solves=out.solves)

    # --- grasps -----------------------------------------------------------------------------

    def _top_down_base(
        self, model: ArmModel, piece: TablePiece, height: float, q_ref: Array
    ) -> tuple[Array | None, int]:
        """A posture with the TCP ``height`` above the piece's centroid pointing down."""
        assert model.tcp is not None
        p = vec([piece.x, piece.y, poses.GRASP_Z + height])
        goal = FrameGoal(model.tcp, p, z_W=_down())
        X_ref = model.tcp_pose(q_ref)
        if (
            np.linalg.norm(X_ref.translation() - p) < NEAR
            and X_ref.rotation().matrix()[2, 2] < -0.99
        ):
            # Already over the piece (e.g. at its pre-grasp): stay on the same branch.
            q = self.solvers[model.arm].solve_once(goal, q_ref, q_ref, False, box=BRANCH_BOX)
            if q is not None:
                return q, 1
            seeds, nominal = [q_ref], q_ref
        else:
            grid = self.library.grid_pre_grasp if height > 0.05 else self.library.grid_grasp
            seed = poses.grid_seed(grid, piece.x, piece.y)
            nominal = seed if seed is not None else np.array(poses.TABLE_POSTURE)
            seeds = [s for s in (seed, np.array(poses.TABLE_POSTURE), q_ref) if s is not None]
        solver = self.solvers[model.arm]
        for k, s in enumerate(seeds):
            q = solver.solve_once(goal, s, nominal, collision=False)
            if q is not None:
                return q, k + 1
        return None, len(seeds)

    def _grasp(
        self,
        model: ArmModel,
        state: MotionState,
        piece: TablePiece,
        q0: Array,
        pre: bool,
        deadline: float,
    ) -> Resolved:
        relax = self.grasp_relax(model, state, piece.label)
        if not pre:
            kept = self._keep_roll(model, piece, q0, relax)
            if kept is not None:
                return kept
        base_grasp, solves = self._top_down_base(model, piece, 0.0, q0)
        base_pre = None
        if pre:
            base_pre, n = self._top_down_base(model, piece, poses.PRE_GRASP_HEIGHT, q0)
            solves += n
        if base_grasp is None or (pre and base_pre is None):
            raise MotionError(
                MotionFailure.UNREACHABLE,
                f"the picker cannot reach a top-down grasp of {piece.label!r} at "
                f"({piece.x:.3f}, {piece.y:.3f}) (the reachable table region is about "
                "x 0.55..0.90, y -0.30..0.55)",
            )
        tiers = self._tiers(piece)
        for yaws in tiers:
            options: list[tuple[Candidate, Array | None]] = []
            for yaw in yaws:
                grasps = poses.roll_to(model, base_grasp, poses.tcp_over_piece(piece, yaw, 0.0))
                for g in grasps:
                    if base_pre is None:
                        options.append((Candidate(g, yaw), None))
                        continue
                    X = poses.tcp_over_piece(piece, yaw, poses.PRE_GRASP_HEIGHT)
                    for p in poses.roll_to(model, base_pre, X):
                        if abs(p[6] - g[6]) < math.pi:
                            options.append((Candidate(p, yaw), g))
            options.sort(key=lambda o: float(np.linalg.norm(o[0].q - q0)))
            nominal = model.padding.copy()
            with model.relaxed(relax):
                for cand, grasp_q in options:
                    if grasp_q is None:
                        ok = model.clearance(cand.q) >= 0.0
                    else:  # the pre-grasp with every margin, the grasp below it relaxed
                        ok = (
                            model.clearance(cand.q, nominal) >= 0.0
                            and model.clearance(grasp_q) >= GRASP_SLACK
                        )
                    if ok:
                        return Resolved(cand.q, relax if not pre else [],
                                        self._held(piece, cand.held_yaw), solves)  # fmt: skip
        # No roll of the analytic posture is clear: ask IK to move the arm itself.
        solver = self.solvers[model.arm]
        assert model.tcp is not None
        height = poses.PRE_GRASP_HEIGHT if pre else 0.0
        base = base_pre if pre and base_pre is not None else base_grasp
        with model.relaxed([] if pre else relax):
            across = [a for tier in tiers[:-1] for a in tier]  # the narrowest width's rolls
            for yaw in across[:FALLBACK_IK_TRIES]:
                if time.perf_counter() > deadline:
                    break
                X = poses.tcp_over_piece(piece, yaw, height)
                goal = FrameGoal(model.tcp, np.asarray(X.translation(), float), R_W=X.rotation())
                out = solver.solve(goal, [base], base, self.rng, max_tries=2, deadline=deadline,
                                   bound=bound_for(relax))  # fmt: skip
                solves += out.solves
                if out.q is not None and (
                    not pre or self._grasp_below_clear(model, state, piece, yaw, out.q)
                ):
                    return Resolved(out.q, [] if pre else relax, self._held(piece, yaw), solves)
        raise MotionError(
            MotionFailure.UNREACHABLE,
            f"no collision-free top-down grasp of {piece.label!r} at ({piece.x:.3f}, "
            f"{piece.y:.3f}) for any of {sum(map(len, tiers))} rolls (a neighbour "
            "too close to the fingers, or the other arm in the way)",
        )

    def _keep_roll(
        self, model: ArmModel, piece: TablePiece, q0: Array, relax: Relax
    ) -> Resolved | None:
        """A GRASP from over the piece (its PRE_GRASP) keeps the roll it comes with when
        that is one of the piece's grasp rolls: the wrist does not turn on the way down."""
        assert model.tcp is not None
        X = model.tcp_pose(q0)
        R = X.rotation().matrix()
        above = np.array([piece.x, piece.y, poses.GRASP_Z + poses.PRE_GRASP_HEIGHT])
        if R[2, 2] > -0.99 or np.linalg.norm(X.translation() - above) > NEAR:
            return None
        yaw = math.atan2(R[1, 0], R[0, 0]) - math.radians(piece.yaw_deg)
        rolls = [a for tier in self._tiers(piece) for a in tier if abs(poses.wrap(a - yaw)) < 0.02]
        if not rolls:
            return None
        target = poses.tcp_over_piece(piece, rolls[0], 0.0)
        goal = FrameGoal(model.tcp, np.asarray(target.translation(), float), R_W=target.rotation())
        box = BRANCH_BOX.copy()
        box[6] = 0.6
        q = self.solvers[model.arm].solve_once(goal, q0, q0, False, box=box)
        if q is None or not self._clear(model, q, relax):
            return None
        return Resolved(q, relax, self._held(piece, rolls[0]), 1)

    def _grasp_below_clear(
        self, model: ArmModel, state: MotionState, piece: TablePiece, yaw: float, q_pre: Array
    ) -> bool:
        assert model.tcp is not None
        X = poses.tcp_over_piece(piece, yaw, 0.0)
        goal = FrameGoal(model.tcp, np.asarray(X.translation(), float), R_W=X.rotation())
        q = self.solvers[model.arm].solve_once(goal, q_pre, q_pre, collision=False)
        return q is not None and self._clear(model, q, self.grasp_relax(model, state, piece.label))

    @staticmethod
    def _held(piece: TablePiece, yaw: float | None) -> HeldPiece:
        assert yaw is not None
        return HeldPiece(
            piece.label, piece.shape or "unknown", math.degrees(poses.wrap(yaw)),
            (0.0, 0.0, poses.GRASP_RISE),
        )  # fmt: skip

    def _shift(
        self, model: ArmModel, q0: Array, offset: Array, in_tcp: bool, deadline: float
    ) -> Resolved:
        """The TCP moved by ``offset`` (in the world, or in its own frame), same rotation."""
        assert model.tcp is not None
        X = model.tcp_pose(q0)
        shift = X.rotation().multiply(offset) if in_tcp else offset
        p = X.translation() + np.asarray(shift, float)
        goal = FrameGoal(model.tcp, p, R_W=X.rotation())
        out = self.solvers[model.arm].solve(
            goal, [q0], q0, self.rng, max_tries=FALLBACK_IK_TRIES, deadline=deadline
        )
        if out.q is None:
            raise MotionError(
                MotionFailure.UNREACHABLE,
                f"the picker cannot move its TCP from {np.round(X.translation(), 3).tolist()} "
                f"to {np.round(p, 3).tolist()} without collision",
            )
        return Resolved(out.q, solves=out.solves)

    # --- insertion --------------------------------------------------------------------------

    def cavity_pose(self, state: MotionState, shape: str) -> RigidTransform:
        """X_WC of cavity ``shape`` with the catcher where ``state`` has it."""
        self.geometry.set_state(state)
        plant = self.geometry.plant
        frame = plant.GetFrameByName(f"cavity_{shape}", self.geometry.station.catcher_sphere)
        return frame.CalcPoseInWorld(self.geometry.context)

    def _insert(
        self,
        model: ArmModel,
        state: MotionState,
        shape: str,
        q0: Array,
        final: bool,
        deadline: float,
    ) -> Resolved:
        assert state.held is not None and model.tcp is not None
        X_WC = self.cavity_pose(state, shape)
        extra = 0.0 if final else poses.PRE_INSERT_DISTANCE
        # The piece is inserted as the cavity's shape (what the plan believes it is).
        held = replace(state.held, shape=shape)
        goals = poses.insertion_tcp_poses(X_WC, held, poses.INSERT_STANDOFF + extra)
        relax = self.insert_relax(model) if final else []
        seeds = self.library.insert if final else self.library.pre_insert
        solver = self.solvers[model.arm]
        solves = 0
        # The cached postures, nearest first, each solved for the goal's position and axis
        # (shared by the symmetric equivalents when the piece sits at the TCP); the first
        # posture with a clear roll wins, the roll nearest the current joint 7.
        order = [*sorted(seeds, key=lambda q: float(np.linalg.norm(q - q0))), q0]
        for seed in order:
            options: list[Array] = []
            bases: dict[tuple[float, ...], Array | None] = {}
            for X in goals:
                key = tuple(np.round(X.translation(), 9))
                if key not in bases:
                    goal = FrameGoal(
                        model.tcp,
                        np.asarray(X.translation(), float),
                        z_W=X.rotation().matrix()[:, 2],
                    )
                    bases[key] = solver.solve_once(goal, seed, seed, collision=False)
                    solves += 1
                base = bases[key]
                if base is not None:
                    options.extend(poses.roll_to(model, base, X))
            options.sort(key=lambda q: float(np.linalg.norm(q - q0)))
            for q in options:
                if self._clear(model, q, relax):
                    return Resolved(q, relax, solves=solves)
        with model.relaxed(relax):
            for X in goals[:FALLBACK_IK_TRIES]:
                if time.perf_counter() > deadline:
                    break
                goal = FrameGoal(model.tcp, np.asarray(X.translation(), float), R_W=X.rotation())
                out = solver.solve(goal, [*seeds, q0], seeds[0], self.rng, max_tries=2,
                                   deadline=deadline, bound=bound_for(relax))  # fmt: skip
                solves += out.solves
                if out.q is not None:
                    return Resolved(out.q, relax, solves=solves)
        where = np.round(X_WC.translation(), 3).tolist()
        raise MotionError(
            MotionFailure.UNREACHABLE,
            f"the picker cannot bring {state.held.label!r} to cavity {shape!r} (at {where}; "
            f"the catcher presents it at {list(st.INSERTION_POINT_W)}) without collision",
        )
