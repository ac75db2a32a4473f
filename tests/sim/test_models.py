"""The model files: offline package map, warning-free parsing, WAM kinematics against the DH
table, AC-02 gravity torques, watertight piece meshes and no drift of generated files."""

from __future__ import annotations

import logging
import math
import warnings
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from pydrake.geometry import Mesh
from pydrake.multibody.parsing import LoadModelDirectives, Parser, ProcessModelDirectives
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import CalcSpatialInertia

from tamp.domain.shapes import CAVITY_SCALE, PIECE_HEIGHT, PIECE_MASS, SHAPES, Shape
from tamp.sim import models
from tamp.sim.models import MODELS_DIR, make_parser

DH = [  # alpha, a, d (theta offsets are all zero): docs/scene.md section 1
    (-math.pi / 2, 0.0, 0.0),
    (math.pi / 2, 0.0, 0.0),
    (-math.pi / 2, 0.045, 0.55),
    (math.pi / 2, -0.045, 0.0),
    (-math.pi / 2, 0.0, 0.30),
    (math.pi / 2, 0.0, 0.0),
    (0.0, 0.0, 0.060),
]
SHOULDER_HEIGHT = 0.346
LOWER = np.array([-2.6, -2.0, -2.8, -0.9, -4.8, -1.6, -3.0])
UPPER = np.array([2.6, 2.0, 2.8, 3.1, 1.3, 1.6, 3.0])
MODEL_FILES = [
    "wam7.urdf",
    "gripper.urdf",
    "sphere.sdf",
    "table.sdf",
    *(f"pieces/{s.id}.sdf" for s in SHAPES),
]
DIRECTIVES = ["scene.dmd.yaml", "picker.dmd.yaml", "catcher.dmd.yaml"]


def dh_product(q: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    for (alpha, a, d), theta in zip(DH, q, strict=True):
        ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
        T = T @ np.array(
            [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st],
             [0.0, sa, ca, d], [0.0, 0.0, 0.0, 1.0]]
        )  # fmt: skip
    return T


def arm_alone() -> tuple[MultibodyPlant, object]:
    plant = MultibodyPlant(0.0)
    (arm,) = make_parser(plant).AddModels(str(MODELS_DIR / "wam7.urdf"))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("wam_base", arm))
    plant.Finalize()
    return plant, arm


def test_package_resolves_by_path_and_nothing_names_drake_models() -> None:
    plant = MultibodyPlant(0.0)  # a parser does not keep its plant alive
    parser = make_parser(plant)
    assert Path(parser.package_map().GetPath(models.PACKAGE)).resolve() == MODELS_DIR
    for path in MODELS_DIR.rglob("*"):
        if path.is_file() and path.suffix in (".urdf", ".sdf", ".yaml", ".xml"):
            assert "package://" + "drake_models" not in path.read_text(), path


def test_log_capture_sees_a_parser_warning(caplog: pytest.LogCaptureFixture) -> None:
    """The capture used below works: a tag Drake ignores is reported as a warning."""
    urdf = (
        '<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute">'
        '<parent link="a"/><child link="b"/><axis xyz="0 0 1"/><safety_controller/></joint>'
        "</robot>"
    )
    plant = MultibodyPlant(0.0)
    with caplog.at_level(logging.WARNING, logger="drake"):
        Parser(plant).AddModelsFromString(urdf, "urdf")
    assert any("safety_controller" in r.getMessage() for r in caplog.records)
    strict_plant = MultibodyPlant(0.0)
    with pytest.raises(RuntimeError, match="safety_controller"):
        make_parser(strict_plant).AddModelsFromString(urdf, "urdf")


@pytest.mark.parametrize("name", MODEL_FILES + DIRECTIVES)
def test_model_parses_without_warning(name: str, caplog: pytest.LogCaptureFixture) -> None:
    """Strict parsing (a Drake warning raises), Drake's log captured at WARNING, and Python
    warnings turned into errors."""
    plant = MultibodyPlant(0.001)
    parser = make_parser(plant)
    with caplog.at_level(logging.WARNING, logger="drake"), warnings.catch_warnings():
        warnings.simplefilter("error")
        if name.endswith(".dmd.yaml"):
            ProcessModelDirectives(LoadModelDirectives(str(MODELS_DIR / name)), plant, parser)
        else:
            parser.AddModels(str(MODELS_DIR / name))
        plant.Finalize()
    assert [r.getMessage() for r in caplog.records if r.levelno >= logging.WARNING] == []


def test_fk_of_both_arms_equals_the_dh_table() -> None:
    plant = MultibodyPlant(0.0)
    parser = make_parser(plant)
    ProcessModelDirectives(LoadModelDirectives(str(MODELS_DIR / "scene.dmd.yaml")), plant, parser)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(6)
    Tz = np.eye(4)
    Tz[2, 3] = SHOULDER_HEIGHT
    worst = 0.0
    for name in ("picker", "catcher"):
        arm = plant.GetModelInstanceByName(name)
        base = plant.GetFrameByName("wam_base", arm)
        tool = plant.GetFrameByName("wam_tool_plate", arm)
        for _ in range(1000):
            q = rng.uniform(LOWER, UPPER)
            plant.SetPositions(context, arm, q)
            X = plant.CalcRelativeTransform(context, base, tool).GetAsMatrix4()
            worst = max(worst, float(np.abs(X - Tz @ dh_product(q)).max()))
    assert worst < 1e-9
    plant.SetPositions(context, arm, np.zeros(7))  # straight up: tool plate 0.91 above
    X = plant.CalcRelativeTransform(context, plant.GetFrameByName("wam_shoulder", arm), tool)
    np.testing.assert_allclose(X.translation(), [0.0, 0.0, 0.91], atol=1e-12)


@pytest.mark.parametrize(
    ("q", "tau2", "tau4", "ours"),
    [
        ((0, math.pi / 2, 0, 0, 0, 0, 0), 27.94, 5.05, (27.9395, 5.0545)),
        ((0, -2, 0, 3.13, 0, 0, 0), 17.32, 4.05, (17.3201, 4.0543)),
    ],
)
def test_gravity_torques_match_ac02(
    q: tuple[float, ...], tau2: float, tau4: float, ours: tuple[float, float]
) -> None:
    """The spec's figures have two decimals, so they match to half a unit of the last digit
    (5e-3); our model's own values are pinned to 1e-4."""
    plant, _ = arm_alone()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, np.array(q, dtype=float))
    tau = np.abs(plant.CalcGravityGeneralizedForces(context))
    assert tau[1] == pytest.approx(tau2, abs=5e-3)
    assert tau[3] == pytest.approx(tau4, abs=5e-3)
    assert (tau[1], tau[3]) == pytest.approx(ours, abs=1e-4)


def test_arm_mass_limits_and_rotor_inertias() -> None:
    plant, arm = arm_alone()
    context = plant.CreateDefaultContext()
    links = [plant.GetBodyByName(f"wam_link{i}", arm) for i in range(1, 8)]
    assert sum(b.get_mass(context) for b in links) == pytest.approx(19.455, abs=1e-3)
    np.testing.assert_allclose(plant.GetPositionLowerLimits(), LOWER)
    np.testing.assert_allclose(plant.GetPositionUpperLimits(), UPPER)
    np.testing.assert_allclose(
        plant.GetVelocityUpperLimits(), [1.571, 1.047, 2.094, 2.094, 4.189, 4.189, 1.047]
    )
    np.testing.assert_allclose(
        plant.GetEffortUpperLimits(), [77.3, 160.6, 95.6, 29.4, 11.6, 11.6, 2.7]
    )
    reflected = [
        plant.get_joint_actuator(i).default_reflected_inertia()
        for i in plant.GetJointActuatorIndices(arm)
    ]
    np.testing.assert_allclose(
        reflected, [0.20519, 0.18886, 0.18886, 0.03463, 0.003225, 0.003225, 0.000318]
    )


def read_obj(path: Path) -> tuple[np.ndarray, np.ndarray]:
    v, f = [], []
    for line in path.read_text().splitlines():
        if line.startswith("v "):
            v.append([float(x) for x in line.split()[1:]])
        elif line.startswith("f "):
            f.append([int(t.split("/")[0]) - 1 for t in line.split()[1:]])
    return np.array(v), np.array(f)


@pytest.mark.parametrize("shape", SHAPES, ids=[s.id for s in SHAPES])
@pytest.mark.parametrize("kind", ["piece", "decal"])
def test_meshes_are_watertight_prisms_of_the_outline(shape: Shape, kind: str) -> None:
    if kind == "piece":
        path, scale, z0, z1 = MODELS_DIR / f"pieces/{shape.id}.obj", 1.0, -0.015, 0.015
    else:
        path = MODELS_DIR / f"sphere/cavity_{shape.id}.obj"
        scale, z0, z1 = CAVITY_SCALE, -models.DECAL_BELOW, models.DECAL_ABOVE
    v, f = read_obj(path)
    directed = Counter(
        (int(a), int(b)) for tri in f for a, b in zip(tri, np.roll(tri, -1), strict=True)
    )
    assert max(directed.values()) == 1  # consistent orientation
    assert all(directed[(b, a)] == 1 for a, b in directed)  # every edge in exactly two faces
    # Outward: the divergence theorem gives the prism's volume, area x height.
    volume = float(np.einsum("ij,ij->i", v[f[:, 0]], np.cross(v[f[:, 1]], v[f[:, 2]])).sum()) / 6
    polygon = shape.polygon(scale)
    area = models.polygon_moments(polygon)[0]
    assert volume == pytest.approx(area * (z1 - z0), rel=1e-9)
    for z in (z0, z1):
        ring = v[np.isclose(v[:, 2], z)][:, :2]
        np.testing.assert_allclose(ring, polygon, atol=1e-9)


@pytest.mark.parametrize("shape", SHAPES, ids=[s.id for s in SHAPES])
def test_piece_sdf_mass_and_inertia_match_the_mesh(shape: Shape) -> None:
    plant = MultibodyPlant(0.0)
    (piece,) = make_parser(plant).AddModels(str(MODELS_DIR / f"pieces/{shape.id}.sdf"))
    plant.Finalize()
    body = plant.GetBodyByName(shape.id, piece)
    M = body.default_spatial_inertia()
    assert M.get_mass() == pytest.approx(PIECE_MASS)
    np.testing.assert_allclose(M.get_com(), 0.0, atol=1e-12)
    obj = MODELS_DIR / f"pieces/{shape.id}.obj"
    area = models.polygon_moments(shape.polygon())[0]
    drake = CalcSpatialInertia(Mesh(str(obj)), PIECE_MASS / (area * PIECE_HEIGHT))
    np.testing.assert_allclose(
        M.CalcRotationalInertia().CopyToFullMatrix3(),
        drake.CalcRotationalInertia().CopyToFullMatrix3(),
        rtol=1e-6,
        atol=1e-12,
    )
    assert body.default_rotational_inertia().CouldBePhysicallyValid()
    rgb = " ".join(f"{c:.9g}" for c in shape.rgb)
    assert f"<diffuse>{rgb} 1</diffuse>" in obj.with_suffix(".sdf").read_text()


def test_cavities_spread_over_the_far_side_without_overlap() -> None:
    normals = models.cavity_normals()
    assert normals.shape == (10, 3)
    np.testing.assert_allclose(np.linalg.norm(normals, axis=1), 1.0)
    polar = np.degrees(np.arccos(normals[:, 2]))
    assert polar.max() <= models.CAVITY_POLAR_MAX_DEG  # far hemisphere and the equator band
    decal = math.degrees(math.asin(0.5 * 0.05 * CAVITY_SCALE / models.SPHERE_RADIUS))
    stub = math.degrees(math.asin(models.STUB_RADIUS / models.SPHERE_RADIUS))
    assert 180.0 - polar.max() > decal + stub + 20.0  # well clear of the stub
    gaps = np.degrees(np.arccos(np.clip(normals @ normals.T, -1, 1)))
    np.fill_diagonal(gaps, 360.0)
    assert gaps.min() > 2 * decal  # no two decals touch
    for sid, (R, p) in models.cavity_poses().items():
        np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
        assert np.linalg.det(R) == pytest.approx(1.0)
        collar = models.SPHERE_RADIUS - models.COLLAR_DEPTH  # on the flat collar
        assert np.linalg.norm(p - models.sphere_centre()) == pytest.approx(collar)
        assert sid in {s.id for s in SHAPES}
    # No two collars meet, and every hole lies inside its collar with 2 mm to spare.
    collar = math.degrees(math.asin(models.COLLAR_RADIUS / models.SPHERE_RADIUS))
    assert gaps.min() > 2 * collar
    hole = max(float(np.linalg.norm(s.polygon(CAVITY_SCALE), axis=1).max()) for s in SHAPES)
    assert hole + 0.002 <= models.COLLAR_RADIUS + 1e-12


def test_sphere_frames_sit_on_the_ball() -> None:
    plant = MultibodyPlant(0.0)
    (sphere,) = make_parser(plant).AddModels(str(MODELS_DIR / "sphere.sdf"))
    plant.Finalize()
    context = plant.CreateDefaultContext()
    centre = plant.GetFrameByName("sphere_centre", sphere)
    for s in SHAPES:
        X = plant.CalcRelativeTransform(context, centre, plant.GetFrameByName(f"cavity_{s.id}"))
        z = X.rotation().matrix()[:, 2]
        collar = models.SPHERE_RADIUS - models.COLLAR_DEPTH
        np.testing.assert_allclose(X.translation(), collar * z, atol=1e-8)


def test_the_shell_is_hollow_with_a_through_hole_at_every_cavity() -> None:
    mesh = models.shell_mesh()
    v, f = mesh.vertices, mesh.faces
    # Watertight and consistently oriented: every edge is shared by exactly two faces,
    # once in each direction; the volume is the shell's, far less than the full ball's.
    edges = Counter(
        (int(a), int(b)) for t in f for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0]))
    )
    assert all(edges[(b, a)] == 1 for (a, b), n in edges.items() if n == 1)
    assert all(n == 1 for n in edges.values())
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    volume = float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum()) / 6
    ball = 4 / 3 * math.pi * models.SPHERE_RADIUS**3
    assert 0.2 * ball < volume < 0.5 * ball
    # Along each cavity's axis a ray from outside reaches the inside without crossing the
    # shell (a hole), while beside the hole it crosses the wall.
    import manifold3d as mf

    solid = mf.Manifold(mf.Mesh(v.astype(np.float32), f.astype(np.uint32)))
    centre = models.sphere_centre()
    for sid, (R, p) in models.cavity_poses().items():
        n = R[:, 2]
        through = mf.Manifold.cylinder(0.03, 0.0015).transform(np.column_stack([R, p - 0.015 * n]))
        beside = through.translate(tuple(R[:, 0] * (models.COLLAR_RADIUS - 0.0005)))
        assert (solid ^ through).volume() < 1e-12, sid
        assert (solid ^ beside).volume() > 0.0, sid
        assert np.linalg.norm(p - centre) > models.SHELL_INNER_RADIUS + 0.005


@pytest.mark.parametrize("shape", SHAPES, ids=lambda s: s.id)
def test_the_contact_mesh_is_the_true_outline(shape: Shape) -> None:
    mesh = models.outline_tet_mesh(shape.polygon(), PIECE_HEIGHT)
    v, t = mesh.vertices, mesh.tets
    vol = np.einsum("ij,ij->i", v[t[:, 1]] - v[t[:, 0]],
                    np.cross(v[t[:, 2]] - v[t[:, 0]], v[t[:, 3]] - v[t[:, 0]])) / 6  # fmt: skip
    assert (vol > 0).all()
    area = models.polygon_moments(shape.polygon())[0]
    assert float(vol.sum()) == pytest.approx(area * PIECE_HEIGHT, rel=1e-9)  # not the hull's


def test_committed_generated_files_do_not_drift() -> None:
    drift = [
        rel
        for rel, text in models.generated_files().items()
        if not (MODELS_DIR / rel).is_file() or (MODELS_DIR / rel).read_text() != text
    ]
    assert drift == [], "run `python -m tamp.sim.models` and commit drake_models/"


def test_models_main_writes_every_generated_file(tmp_path: Path) -> None:
    assert models.main([str(tmp_path)]) == 0
    for rel, text in models.generated_files().items():
        assert (tmp_path / rel).read_text() == text
