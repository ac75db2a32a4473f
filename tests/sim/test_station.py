"""Scenarios (YAML loading and its errors) and the station: instances, neutral poses free of
collisions, the camera mount, and IK reach of the common insertion region."""

from __future__ import annotations

import itertools
import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import Solve

from tamp.domain.generate import generate
from tamp.domain.instance import dump
from tamp.domain.scene import TABLE_TOP_Z
from tamp.domain.shapes import PIECE_HEIGHT, SHAPE_IDS
from tamp.motion.poses import GRASP_RISE, INSERT_STANDOFF
from tamp.sim import station as st
from tamp.sim.scenario import (
    CameraParams,
    PiecePose,
    Scenario,
    ScenarioError,
    default_scenario,
    load_scenario,
    scenario_from_instance,
    scenario_from_path,
)


@pytest.fixture(scope="module")
def station() -> st.Station:
    return st.build_station(replace(default_scenario(), camera=CameraParams(enabled=False)))


# --- scenarios --------------------------------------------------------------------------------


def test_default_scenario_has_all_ten_pieces() -> None:
    s = default_scenario()
    assert sorted(p.shape for p in s.pieces) == sorted(SHAPE_IDS)
    assert s.camera == CameraParams() and s.meshcat.host == "localhost"


def test_load_scenario_from_text_and_file(tmp_path: Path) -> None:
    text = "time_step: 0.002\npieces:\n  - {shape: star5, x: 0.8, y: 0.1, yaw_deg: 30}\n"
    s = load_scenario(text)
    assert s.time_step == 0.002 and s.pieces == (PiecePose("star5", 0.8, 0.1, 30.0),)
    path = tmp_path / "s.yaml"
    path.write_text(text)
    assert load_scenario(path) == s == load_scenario(str(path))


@pytest.mark.parametrize(
    ("text", "key", "fragment"),
    [
        ("bogus: 1", "bogus", "unknown key"),
        ("camera: {width: 640, colour: true}", "camera.colour", "unknown key"),
        ("time_step: fast", "time_step", "expected a number, got 'fast'"),
        ("time_step: -1", "time_step", "must be positive"),
        ("visualise: 1", "visualise", "expected true or false"),
        ("camera: {width: 64.5}", "camera.width", "expected an integer, got 64.5"),
        ("meshcat: {port: 70000}", "meshcat.port", "70000"),
        ("pieces: {shape: cross}", "pieces", "expected a list"),
        ("pieces: [{shape: cube, x: 1, y: 0}]", "pieces[0].shape", "unknown shape 'cube'"),
        ("pieces: [{shape: cross, y: 0}]", "pieces[0].x", "is required"),
        ("pieces: [{shape: cross, x: 1.62, y: 0}]", "pieces[0].x", "1.62 puts the cross off"),
        ("pieces: [{shape: cross, x: 1.0, y: -0.6}]", "pieces[0].y", "-0.6 puts the cross off"),
        (
            "pieces: [{shape: cross, x: 1, y: 0}, {shape: star5, x: 1.03, y: 0}]",
            "pieces[1]",
            "overlaps pieces[0]",
        ),
        (
            "pieces: [{shape: cross, x: 1, y: 0}, {shape: cross, x: 0.8, y: 0}]",
            "pieces[1].shape",
            "one piece per shape",
        ),
        ("pieces: [{shape: cross, x: 1, y: 0, name: 'a b'}]", "pieces[0].name", "identifier"),
        ("pieces: []\ninstance: x.json", "instance", "not both"),
        ("- 1", "(top level)", "expected a mapping"),
    ],
)
def test_load_scenario_rejects_with_one_clear_error(text: str, key: str, fragment: str) -> None:
    with pytest.raises(ScenarioError) as e:
        load_scenario(text)
    assert e.value.key == key
    assert f"'{key}'" in str(e.value) and fragment in str(e.value)


def test_error_names_the_file(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("pieces: [{shape: cube, x: 1, y: 0}]\n")
    with pytest.raises(ScenarioError, match=r"bad\.yaml: scenario key 'pieces\[0\]\.shape'"):
        load_scenario(path)


def test_scenario_from_instance_and_instance_key(tmp_path: Path) -> None:
    inst = generate(6, seed=3)
    s = scenario_from_instance(inst)
    assert [p.name for p in s.pieces] == [b.id for b in inst.blobs]
    assert inst.truth is not None
    t = inst.truth.blobs[0]
    assert (s.pieces[0].shape, s.pieces[0].x, s.pieces[0].yaw_deg) == (
        t.shape,
        t.position[0],
        t.rotation_deg,
    )
    dump(inst, tmp_path / "inst.json")
    (tmp_path / "s.yaml").write_text("instance: inst.json\ntime_step: 0.002\n")
    assert load_scenario(tmp_path / "s.yaml").pieces == s.pieces
    assert scenario_from_path(tmp_path / "inst.json") == s
    bare = json.loads((tmp_path / "inst.json").read_text())
    bare.pop("truth")
    (tmp_path / "bare.json").write_text(json.dumps(bare))
    with pytest.raises(ScenarioError, match="no 'truth'"):
        scenario_from_path(tmp_path / "bare.json")


def test_scenario_dataclass_validates_too() -> None:
    with pytest.raises(ScenarioError, match="time_step"):
        Scenario(time_step=0.0)


# --- the station ------------------------------------------------------------------------------


def test_station_instances_and_free_pieces(station: st.Station) -> None:
    plant = station.plant
    names = {plant.GetModelInstanceName(i) for i in (station.picker, station.catcher)}
    assert names == {"picker", "catcher"}
    assert set(station.pieces) == set(SHAPE_IDS)
    context = plant.CreateDefaultContext()
    for p in default_scenario().pieces:
        body = plant.GetBodyByName(p.shape, station.pieces[p.label])
        assert body.is_floating_base_body()
        X = body.EvalPoseInWorld(context)
        np.testing.assert_allclose(
            X.translation(), [p.x, p.y, TABLE_TOP_Z + PIECE_HEIGHT / 2 + st.PIECE_CLEARANCE]
        )
    np.testing.assert_allclose(plant.GetPositions(context, station.picker), st.NEUTRAL_PICKER)
    np.testing.assert_allclose(plant.GetPositions(context, station.catcher), st.NEUTRAL_CATCHER)
    for arm, q in ((station.picker, st.NEUTRAL_PICKER), (station.catcher, st.NEUTRAL_CATCHER)):
        assert np.all(plant.GetPositionsFromArray(arm, plant.GetPositionLowerLimits()) < q)
        assert np.all(plant.GetPositionsFromArray(arm, plant.GetPositionUpperLimits()) > q)
    shoulder = plant.GetFrameByName("wam_shoulder", station.picker)
    np.testing.assert_allclose(
        shoulder.CalcPoseInWorld(context).translation(), [0.22, 0.14, 1.066], atol=1e-12
    )


def test_station_from_instance_names_pieces_by_blob() -> None:
    inst = generate(3, seed=1)
    s = st.build_station(replace(scenario_from_instance(inst), camera=CameraParams(enabled=False)))
    assert sorted(s.pieces) == ["d1", "d2", "d3"]
    assert s.plant.GetModelInstanceName(s.pieces["d1"]) == "piece_d1"


def test_neutral_scene_has_no_collision(station: st.Station) -> None:
    context = station.diagram.CreateDefaultContext()
    query = station.diagram.GetOutputPort("query_object").Eval(context)
    assert query.ComputePointPairPenetration() == []
    distances = query.ComputeSignedDistancePairwiseClosestPoints(0.02)
    assert distances and min(d.distance for d in distances) > 0.0  # pieces: 1 mm above
    # Between the picker (+ gripper), the catcher (+ sphere) and the rest (table, pieces)
    # every gap is at least 0.10 m; only parts of one arm come closer to each other.
    inspector = query.inspector()
    plant = station.plant
    group = {int(station.picker): 1, int(station.picker_gripper): 1}
    group |= {int(station.catcher): 2, int(station.catcher_sphere): 2}

    def group_of(geometry_id: object) -> int:
        body = plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id))
        return group.get(int(body.model_instance()), 0)

    close = [
        d
        for d in query.ComputeSignedDistancePairwiseClosestPoints(0.10)
        if group_of(d.id_A) != group_of(d.id_B)
    ]
    assert [d.distance for d in close] == []


def test_camera_mount_looks_down_at_the_table(station: st.Station) -> None:
    plant = station.plant
    context = plant.CreateDefaultContext()
    X_WB = plant.GetFrameByName(st.CAMERA_FRAME, station.picker).CalcPoseInWorld(context)
    np.testing.assert_allclose(X_WB.translation(), [1.121, 0.081, 1.791], atol=1e-12)
    z_W = X_WB.rotation().matrix()[:, 2]
    assert z_W[2] < -0.98  # almost straight down
    # The optical axis meets the table top inside the table.
    hit = X_WB.translation() + z_W * (TABLE_TOP_Z - X_WB.translation()[2]) / z_W[2]
    assert 0.44 < hit[0] < 1.63 and -0.49 < hit[1] < 0.80


def _insertion_ik(
    station: st.Station, shape: str, point: np.ndarray, rng: np.random.Generator, tries: int = 40
) -> np.ndarray | None:
    """Both arms at once: the catcher puts cavity ``shape`` at ``point`` facing the picker,
    the picker's TCP where it holds a piece 1 cm outside it (gripped ``GRASP_RISE`` above its
    centre), aligned with the cavity, without collision."""
    plant = station.plant
    context = station.diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    q0 = plant.GetPositions(plant_context).copy()
    cavity = plant.GetFrameByName(f"cavity_{shape}", station.catcher_sphere)
    tcp = plant.GetFrameByName("gripper_tcp", station.picker_gripper)
    fingers = plant.GetJointByName("gripper_left", station.picker_gripper).position_start()
    standoff = PIECE_HEIGHT / 2 + INSERT_STANDOFF + GRASP_RISE  # the motion layer's insert pose
    for attempt in range(tries):
        ik = InverseKinematics(plant, plant_context, with_joint_limits=True)
        q = ik.q()
        ik.AddPositionConstraint(cavity, [0, 0, 0], plant.world_frame(), point, point)
        ik.AddAngleBetweenVectorsConstraint(
            cavity, [0, 0, 1], plant.world_frame(), st.INSERTION_NORMAL_W, 0.0, 0.0
        )
        ik.AddPositionConstraint(tcp, [0, 0, 0], cavity, [0, 0, standoff], [0, 0, standoff])
        ik.AddOrientationConstraint(
            tcp, RotationMatrix.MakeXRotation(np.pi), cavity, RotationMatrix(), 0.0
        )
        ik.AddMinimumDistanceLowerBoundConstraint(0.005, 0.05)
        prog = ik.get_mutable_prog()
        prog.AddBoundingBoxConstraint(q0[fingers : fingers + 2], q0[fingers : fingers + 2],
                                      q[fingers : fingers + 2])  # fmt: skip
        prog.AddQuadraticErrorCost(0.01 * np.eye(len(q0)), q0, q)
        guess = q0 if attempt == 0 else q0 + rng.uniform(-1.0, 1.0, len(q0))
        guess[fingers : fingers + 2] = q0[fingers : fingers + 2]
        prog.SetInitialGuess(q, guess)
        result = Solve(prog)
        if result.is_success():
            return np.asarray(result.GetSolution(q))
    return None


@pytest.fixture(scope="module")
def bare_station() -> st.Station:
    """The arms and the table without pieces (IK needs no floating bodies)."""
    return st.build_station(Scenario(camera=CameraParams(enabled=False)))


@pytest.mark.parametrize("shape", SHAPE_IDS)
def test_both_arms_reach_every_cavity_at_the_insertion_point(
    bare_station: st.Station, shape: str
) -> None:
    rng = np.random.default_rng(11)
    assert _insertion_ik(bare_station, shape, np.array(st.INSERTION_POINT_W), rng) is not None


@pytest.mark.slow
def test_both_arms_reach_every_cavity_in_the_insertion_region(bare_station: st.Station) -> None:
    """The corners of the 0.06 m cube around the insertion point (drake_models/README.md)."""
    station = bare_station
    rng = np.random.default_rng(12)
    centre = np.array(st.INSERTION_POINT_W)
    failed = [
        (shape, corner)
        for corner in itertools.product((-0.03, 0.03), repeat=3)
        for shape in SHAPE_IDS
        if _insertion_ik(station, shape, centre + np.array(corner), rng) is None
    ]
    assert failed == []
