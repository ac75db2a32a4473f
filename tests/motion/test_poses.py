"""Every qualitative pose is reachable, inside the limits and collision-free, and is the
pose it claims to be: SHOW on the camera's axis facing it, each cavity at the insertion
point facing the picker, insertions aligned with the cavity, top-down grasps at 50 random
table poses (positions and rotations over the region the camera sees) aligned with the
piece modulo its symmetry. Collision-free is checked twice: by the planning model (with its
margins) and by the station itself (both arms, the gripper, the sphere and the pieces'
real meshes: no penetrating pair)."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np
import pytest
from shapely.geometry import Polygon

from tamp.domain.generate import generate
from tamp.domain.scene import TABLE_REGION
from tamp.domain.shapes import PIECE_HEIGHT, SHAPE_IDS, get_shape
from tamp.motion import poses
from tamp.motion.types import Arm, HeldPiece, MotionState, TablePiece, Target
from tamp.sim import station as st
from tamp.sim.scenario import CameraParams, PiecePose, Scenario

DEADLINE = 10.0


def resolve(planner: Any, state: MotionState, arm: Arm, target: Target) -> Any:
    return planner.goals.resolve(state, arm, target, time.perf_counter() + DEADLINE)


class Truth:
    """The station itself with all ten pieces free: each check puts the state's pieces where
    the state has them (the others far below the floor) and lists penetrating pairs."""

    def __init__(self) -> None:
        from tamp.sim.scenario import default_scenario

        scenario = default_scenario()
        self.station = st.build_station(
            Scenario(pieces=scenario.pieces, camera=CameraParams(enabled=False), visualise=False)
        )
        self.context = self.station.diagram.CreateDefaultContext()
        self.plant = self.station.plant
        self.plant_context = self.plant.GetMyMutableContextFromRoot(self.context)

    def penetrations(self, state: MotionState, picker: Any, catcher: Any) -> list[tuple[str, str]]:
        from pydrake.math import RigidTransform

        plant, ctx = self.plant, self.plant_context
        plant.SetPositions(ctx, self.station.picker, np.asarray(picker, float))
        plant.SetPositions(ctx, self.station.catcher, np.asarray(catcher, float))
        placed = {p.shape: p for p in state.pieces if p.shape}
        for k, shape in enumerate(SHAPE_IDS):
            body = plant.GetBodyByName(shape, self.station.pieces[shape])
            p = placed.get(shape)
            X = (
                st.piece_pose(PiecePose(shape, p.x, p.y, p.yaw_deg))
                if p is not None
                else RigidTransform(np.array([float(k), 0.0, -5.0]))  # type: ignore[arg-type]
            )
            plant.SetFreeBodyPose(ctx, body, X)
        query: Any = self.station.diagram.GetOutputPort("query_object").Eval(self.context)
        inspector = query.inspector()

        def name(g: Any) -> str:
            return str(plant.GetBodyFromFrameId(inspector.GetFrameId(g)).name())

        return [
            (name(d.id_A), name(d.id_B))
            for d in query.ComputeSignedDistancePairwiseClosestPoints(0.0)
            if d.distance < 0.0
        ]


@pytest.fixture(scope="module")
def truth(drake_offline: Any) -> Truth:
    return Truth()


def assert_clear(planner: Any, arm: Arm, state: MotionState, q: Any, relax: Any = ()) -> None:
    model = planner.models[arm]
    model.set_state(state)
    assert model.within_limits(np.asarray(q), margin=0.0)
    with model.relaxed(list(relax)):
        padded, true = model.clearances(np.asarray(q))
    assert padded >= 0.0 and true >= 0.0, (padded, true, model.closest_pair(np.asarray(q)))


def angle(a: Any, b: Any) -> float:
    a, b = np.asarray(a, float), np.asarray(b, float)
    return float(np.arccos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1)))


def test_neutral_poses_are_clear(planner: Any, truth: Truth) -> None:
    state = planner.initial_state()
    for arm in Arm:
        q = resolve(planner, state, arm, Target.neutral()).q
        np.testing.assert_allclose(q, poses.neutral(arm))
        assert_clear(planner, arm, state, q)
    assert truth.penetrations(state, st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER) == []


def test_show_pose_holds_the_piece_face_on_before_the_camera(planner: Any, truth: Truth) -> None:
    state = MotionState(st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER, held=HeldPiece("d1", "star5", 30))
    q = resolve(planner, state, Arm.PICKER, Target.show()).q
    assert_clear(planner, Arm.PICKER, state, q)
    model = planner.models[Arm.PICKER]
    X_WT = model.tcp_pose(q)
    X_WC = poses.camera_pose(planner.geometry)
    z_cam = X_WC.rotation().matrix()[:, 2]
    # On the optical axis, SHOW_DISTANCE in front; the approach axis points at the camera,
    # so the held piece's bottom face (its -z, along the TCP's z) faces it.
    expected = X_WC.translation() + poses.SHOW_DISTANCE * z_cam
    np.testing.assert_allclose(X_WT.translation(), expected, atol=1e-3)
    assert angle(X_WT.rotation().matrix()[:, 2], -z_cam) < 0.01
    assert 0.4 <= poses.SHOW_DISTANCE <= 0.8
    assert truth.penetrations(state, q, st.NEUTRAL_CATCHER) == []


@pytest.mark.parametrize("shape", SHAPE_IDS)
def test_catcher_presents_each_cavity_and_the_picker_inserts_into_it(
    planner: Any, truth: Truth, shape: str
) -> None:
    base = MotionState(st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER, held=HeldPiece("d1", shape, 0))
    q_c = resolve(planner, base, Arm.CATCHER, Target.present_cavity(shape)).q
    assert_clear(planner, Arm.CATCHER, base, q_c)
    state = base.with_arm(Arm.CATCHER, q_c)
    X_WC = planner.goals.cavity_pose(state, shape)
    np.testing.assert_allclose(X_WC.translation(), st.INSERTION_POINT_W, atol=1e-3)
    assert angle(X_WC.rotation().matrix()[:, 2], st.INSERTION_NORMAL_W) < 0.01
    assert truth.penetrations(state, st.NEUTRAL_PICKER, q_c) == []

    # The picker holds the piece as a grasp leaves it (each preferred roll's yaw).
    yaw = poses.grasp_yaws(TablePiece("d1", 0, 0, 0, shape))[0][0]
    held = HeldPiece("d1", shape, math.degrees(yaw))
    state = MotionState(st.NEUTRAL_PICKER, tuple(q_c), held=held)  # type: ignore[arg-type]
    period = poses.symmetry_period(shape)
    model = planner.models[Arm.PICKER]
    for target, standoff in (
        (Target.pre_insert(shape), poses.INSERT_STANDOFF + poses.PRE_INSERT_DISTANCE),
        (Target.insert(shape), poses.INSERT_STANDOFF),
    ):
        r = resolve(planner, state, Arm.PICKER, target)
        assert_clear(planner, Arm.PICKER, state, r.q, r.relax)
        X_WP = model.tcp_pose(r.q).multiply(poses.held_pose(held))
        # The piece's frame is the cavity's, pushed out along the normal, turned about it
        # by a multiple of the symmetry period.
        X_CP = X_WC.InvertAndCompose(X_WP)
        np.testing.assert_allclose(
            X_CP.translation(), [0, 0, standoff + PIECE_HEIGHT / 2], atol=2e-3
        )
        R = X_CP.rotation().matrix()
        assert R[2, 2] > math.cos(0.01)
        turn = math.atan2(R[1, 0], R[0, 0])
        assert abs(poses.wrap(turn - period * round(turn / period))) < 0.01
        assert truth.penetrations(state, r.q, q_c) == []


def grasp_cases(n: int = 50) -> list[tuple[MotionState, TablePiece]]:
    """n generated instances (4 pieces each, placed by the instance generator over
    TABLE_REGION, random rotations): the first piece is the one to grasp."""
    out = []
    for seed in range(n):
        truth = generate(4, seed=seed).truth
        assert truth is not None
        pieces = tuple(
            TablePiece(b.blob, b.position[0], b.position[1], b.rotation_deg, b.shape)
            for b in truth.blobs
        )
        out.append((MotionState(st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER, pieces), pieces[0]))
    return out


def test_grasps_at_50_random_table_poses(planner: Any, truth: Truth) -> None:
    model = planner.models[Arm.PICKER]
    (x0, x1), (y0, y1) = TABLE_REGION
    cases = grasp_cases()
    assert all(x0 <= p.x <= x1 and y0 <= p.y <= y1 for _, p in cases)
    assert len({p.shape for _, p in cases}) == len(SHAPE_IDS)
    for state, piece in cases:
        pre = resolve(planner, state, Arm.PICKER, Target.pre_grasp(piece.label))
        assert_clear(planner, Arm.PICKER, state, pre.q)
        at_pre = state.with_arm(Arm.PICKER, pre.q)
        grasp = resolve(planner, at_pre, Arm.PICKER, Target.grasp(piece.label))
        assert_clear(planner, Arm.PICKER, at_pre, grasp.q, grasp.relax)
        assert grasp.grasp is not None and pre.grasp is not None
        assert grasp.grasp.yaw_deg == pytest.approx(pre.grasp.yaw_deg)
        for q, height in ((pre.q, poses.PRE_GRASP_HEIGHT), (grasp.q, 0.0)):
            X = model.tcp_pose(q)
            np.testing.assert_allclose(
                X.translation(), [piece.x, piece.y, poses.GRASP_Z + height], atol=1e-3
            )
            assert X.rotation().matrix()[2, 2] < -math.cos(0.01)  # pointing down
            yaw = math.atan2(X.rotation().matrix()[1, 0], X.rotation().matrix()[0, 0])
            held_yaw = math.radians(grasp.grasp.yaw_deg)
            assert abs(poses.wrap(yaw - math.radians(piece.yaw_deg) - held_yaw)) < 0.01
        # The held yaw is the squeeze angle's, modulo the symmetry and the half turn (or a
        # fallback roll when a neighbour blocks those).
        preferred, fallback = poses.grasp_yaws(piece)
        assert any(abs(poses.wrap(held_yaw - a)) < 1e-6 for a in preferred + fallback)
        assert truth.penetrations(at_pre, grasp.q, st.NEUTRAL_CATCHER) == []


def test_the_squeeze_angle_is_across_the_narrowest_width() -> None:
    for shape in SHAPE_IDS:
        pts = get_shape(shape).polygon()

        def width(a: float, pts: Any = pts) -> float:
            return float(np.ptp(pts @ np.array([math.cos(a), math.sin(a)])))

        best = min(width(a) for a in np.linspace(0, math.pi, 721))
        assert best - 1e-4 < width(poses.squeeze_angle(shape)) <= best + 1e-12
        # Open fingers (GRIPPER_OPEN) clear the piece across its narrowest width.
        assert width(poses.squeeze_angle(shape)) / 2 < st.GRIPPER_OPEN[0]
        assert Polygon(pts).is_valid


@pytest.mark.parametrize(("shape", "count"), [("cross", 4), ("star8", 8), ("trapezoid", 2)])
def test_grasp_rolls_are_the_symmetric_equivalents(shape: str, count: int) -> None:
    tiers = poses.grasp_tiers(TablePiece("d", 0, 0, 0, shape))
    preferred = [a for tier in tiers[:-1] for a in tier]
    fallback = tiers[-1]
    assert len(preferred) == count
    steps = {round(math.degrees(poses.wrap(a - preferred[0])) % 360, 6) for a in preferred}
    period = 360 / get_shape(shape).symmetry
    assert all(round(s % min(period, 180), 6) in (0.0, round(min(period, 180), 6)) for s in steps)
    assert not {round(a, 6) for a in preferred} & {round(a, 6) for a in fallback}


def test_the_trapezoid_prefers_its_steady_half_turn() -> None:
    # Held at 0 degrees it stays upright in the fingers; at 180 it tilts (STEADY_GRASP_YAW_DEG).
    steady, other, rest = poses.grasp_tiers(TablePiece("d", 0, 0, 0, "trapezoid"))
    assert [round(math.degrees(a)) % 360 for a in steady + other] == [0, 180]
    preferred, fallback = poses.grasp_yaws(TablePiece("d", 0, 0, 0, "trapezoid"))
    assert preferred == steady and fallback == other + rest


def test_roll_to_turns_joint_7_only(planner: Any) -> None:
    model = planner.models[Arm.PICKER]
    q = np.array(poses.TABLE_POSTURE)
    X = model.tcp_pose(q)
    from pydrake.math import RigidTransform, RotationMatrix

    target = RigidTransform(
        X.rotation().multiply(RotationMatrix.MakeZRotation(0.7)), X.translation()
    )
    (rolled,) = [c for c in poses.roll_to(model, q, target) if abs(c[6] - q[6]) < math.pi]
    np.testing.assert_allclose(rolled[:6], q[:6])
    assert rolled[6] == pytest.approx(q[6] + 0.7)
    assert model.tcp_pose(rolled).IsNearlyEqualTo(target, 1e-9)


@pytest.mark.parametrize("shape", SHAPE_IDS)
def test_the_fingers_centre_the_outline_not_the_centroid(shape: str) -> None:
    from tamp.motion.model import held_pose_in_tcp

    for yaw in (0.0, 37.0, 90.0, 180.0, -121.5):
        X_TP = held_pose_in_tcp(HeldPiece("p", shape, yaw))
        outline = np.array([X_TP.multiply([*p, 0.0]) for p in get_shape(shape).polygon()])
        offset = poses.squeezed_offset(shape, yaw)
        # Moved by the offset along the fingers' axis (the TCP's y), the outline spans them evenly.
        y = outline[:, 1] + offset
        assert y.max() == pytest.approx(-y.min(), abs=1e-12)
    if get_shape(shape).symmetry % 2 == 0:  # symmetric about its centre: centroid on the TCP
        assert poses.squeezed_offset(shape, 37.0) == pytest.approx(0.0, abs=1e-12)


def test_a_nudge_shifts_the_tcp_in_its_own_frame_and_keeps_its_orientation(planner: Any) -> None:
    model = planner.models[Arm.PICKER]
    q = np.array(st.NEUTRAL_PICKER, float)
    X0 = model.tcp_pose(q)
    X1 = model.tcp_pose(model.nudged(q, (0.002, -0.001, 0.0005)))
    moved = X0.inverse().multiply(X1)
    assert moved.translation() == pytest.approx([0.002, -0.001, 0.0005], abs=1e-8)
    assert moved.rotation().ToAngleAxis().angle() == pytest.approx(0.0, abs=1e-8)
