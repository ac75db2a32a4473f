"""``tamp render --pose present``: both arms in the Kinect's view; the stored ``present``
joint vectors of ``tamp.sim.poses`` re-checked (the motion layer's pose library: limits, no
collision, the TCP and the sphere inside the camera's frustum, the cavity at the insertion
point, facing up); and the ``overview`` camera that sees the whole scene."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt
import pytest

from tamp.cli import main
from tamp.cli.common import EXIT_BAD_INPUT
from tamp.motion import present as present_ik
from tamp.motion.model import JOINT_MARGIN
from tamp.sim import poses
from tamp.sim import render as rd
from tamp.sim import station as st
from tamp.sim.scenario import CameraParams, default_scenario

Label = npt.NDArray[np.int16]


@pytest.fixture(scope="module")
def kinect() -> st.Station:
    return rd.build_render_station(default_scenario(), "kinect")


@pytest.fixture(scope="module")
def overview() -> st.Station:
    return rd.build_render_station(default_scenario(), "overview")


def _present_context(station: st.Station) -> Any:
    context = station.diagram.CreateDefaultContext()
    plant = station.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, station.picker, np.array(poses.PRESENT_PICKER))
    plant.SetPositions(plant_context, station.catcher, np.array(poses.PRESENT_CATCHER))
    return context


def _pixels(station: st.Station, label: Label, instance: Any) -> int:
    bodies = [int(b) for b in station.plant.GetBodyIndices(instance)]
    return int(np.isin(label, bodies).sum())


def test_pose_names_and_neutral_poses_agree_with_the_station() -> None:
    assert tuple(poses.ARM_POSES) == rd.POSES
    assert poses.ARM_POSES["neutral"] == (st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER)
    assert poses.ARM_POSES["present"] == (poses.PRESENT_PICKER, poses.PRESENT_CATCHER)


def test_present_pose_is_inside_the_limits_and_free_of_collision(kinect: st.Station) -> None:
    plant = kinect.plant
    lower, upper = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    for arm, q in ((kinect.picker, poses.PRESENT_PICKER), (kinect.catcher, poses.PRESENT_CATCHER)):
        lo, hi = plant.GetPositionsFromArray(arm, lower), plant.GetPositionsFromArray(arm, upper)
        assert np.all(lo + JOINT_MARGIN - 1e-6 <= q) and np.all(q <= hi - JOINT_MARGIN + 1e-6)
    context = _present_context(kinect)
    query = kinect.diagram.GetOutputPort("query_object").Eval(context)
    assert query.ComputePointPairPenetration() == []
    inspector = query.inspector()
    arms = {int(i) for i in (kinect.picker, kinect.picker_gripper, kinect.catcher)}
    arms.add(int(kinect.catcher_sphere))

    def on_arm(geometry_id: Any) -> bool:
        body = plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id))
        return int(body.model_instance()) in arms

    close = [
        d.distance
        for d in query.ComputeSignedDistancePairwiseClosestPoints(0.05)
        if on_arm(d.id_A) or on_arm(d.id_B)
    ]
    # The pose library keeps the arms clear of everything (only parts of one arm come close).
    assert close and min(close) > 0.0


def test_present_pose_puts_tcp_and_sphere_in_view_and_the_cavity_at_the_insertion_point(
    kinect: st.Station,
) -> None:
    plant = kinect.plant
    context = plant.GetMyContextFromRoot(_present_context(kinect))
    X_WC = plant.GetFrameByName(st.CAMERA_FRAME, kinect.picker).CalcPoseInWorld(context)
    info = st.camera_info(CameraParams())
    W, H = info.width(), info.height()

    def pixel(frame: str, instance: Any) -> tuple[float, float, float]:
        p_W = plant.GetFrameByName(frame, instance).CalcPoseInWorld(context).translation()
        x, y, z = X_WC.inverse().multiply(p_W)
        return info.focal_x() * x / z + info.center_x(), info.focal_y() * y / z + info.center_y(), z

    for frame, instance in (
        ("gripper_tcp", kinect.picker_gripper),
        ("sphere_centre", kinect.catcher_sphere),
    ):
        u, v, depth = pixel(frame, instance)
        assert 0.3 < depth < 1.0 and 0 <= u < W and 0 <= v < H, (frame, u, v, depth)
    cavity = plant.GetFrameByName(f"cavity_{poses.PRESENT_CAVITY}", kinect.catcher_sphere)
    X_WK = cavity.CalcPoseInWorld(context)
    np.testing.assert_allclose(X_WK.translation(), st.INSERTION_POINT_W, atol=3e-4)  # the IK's
    assert X_WK.rotation().matrix()[:, 2] @ np.array(st.INSERTION_NORMAL_W) > 0.9999
    tcp = plant.GetFrameByName("gripper_tcp", kinect.picker_gripper).CalcPoseInWorld(context)
    lo, hi = present_ik.TCP_TO_CAVITY
    assert lo - 1e-4 < np.linalg.norm(tcp.translation() - X_WK.translation()) < hi + 1e-4


def test_kinect_sees_both_arms_and_the_sphere_in_the_present_pose(kinect: st.Station) -> None:
    neutral = rd.render_station(kinect)
    present = rd.render_station(kinect, poses.ARM_POSES["present"])
    for instance in (kinect.picker, kinect.picker_gripper, kinect.catcher, kinect.catcher_sphere):
        assert _pixels(kinect, neutral.label, instance) == 0
        assert _pixels(kinect, present.label, instance) > 1000, kinect.plant.GetModelInstanceName(
            instance
        )
    assert len(kinect.pieces) == 10
    seen = [_pixels(kinect, present.label, i) for i in kinect.pieces.values()]
    assert sum(n > 0 for n in seen) >= 7  # the arms hide only the pieces beneath them


def test_overview_sees_both_arms_the_table_and_the_pieces(overview: st.Station) -> None:
    images = rd.render_station(overview, poses.ARM_POSES["present"])
    assert images.rgb.shape == (rd.OVERVIEW_SIZE[1], rd.OVERVIEW_SIZE[0], 3)
    for instance in (overview.picker, overview.catcher, overview.table):
        assert _pixels(overview, images.label, instance) > 5000
    for instance in (overview.picker_gripper, overview.catcher_sphere):
        assert _pixels(overview, images.label, instance) > 500
    for label, instance in overview.pieces.items():
        assert _pixels(overview, images.label, instance) > 20, label
    # The overview camera looks at the table's centre from in front of and above it.
    X_WB = rd.look_at(rd.OVERVIEW_EYE_W, rd.OVERVIEW_TARGET_W)
    target = X_WB.inverse().multiply(np.array(rd.OVERVIEW_TARGET_W))
    np.testing.assert_allclose(target[:2], [0, 0], atol=1e-12)
    assert X_WB.rotation().matrix()[2, 1] < 0  # image down is world down


def test_render_command_writes_both_cameras(tmp_path: Path) -> None:
    for camera, size in (("kinect", (480, 640, 3)), ("overview", (720, 960, 3))):
        out = tmp_path / f"{camera}.png"
        assert main(["render", "--pose", "present", "--camera", camera, "-o", str(out)]) == 0
        bgr = cv2.imread(str(out))
        assert bgr is not None and bgr.shape == size


def test_render_rejects_unknown_names() -> None:
    assert main(["render", "--pose", "bogus", "-o", "x.png"]) == EXIT_BAD_INPUT
    assert main(["render", "--camera", "bogus", "-o", "x.png"]) == EXIT_BAD_INPUT
    scenario = replace(default_scenario(), pieces=())
    with pytest.raises(rd.TampError, match="unknown camera"):
        rd.build_render_station(scenario, "bogus")
    with pytest.raises(rd.TampError, match="unknown pose"):
        rd.render_scenario(scenario, pose="bogus")
