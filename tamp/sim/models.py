"""Our model package (``package://tamp_models``) and the model files generated from code.

``configure_parser`` registers ``drake_models/`` by its package.xml, so nothing is ever
downloaded. The pieces, the cavity decals, the sphere and the table are generated from
``tamp.domain.shapes``, ``tamp.domain.scene`` and the constants below;
``python -m tamp.sim.models`` rewrites them and a test fails when the committed files drift
from what this module writes.
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib.resources
import json
import math
import os
import sys
import tempfile
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pydrake
from pydrake.math import RigidTransform
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import ModelInstanceIndex

from tamp.arrays import Array
from tamp.domain.scene import TABLE_TOP_Z, TABLE_X, TABLE_Y
from tamp.domain.shapes import CAVITY_SCALE, PIECE_HEIGHT, PIECE_MASS, SHAPES, Shape

PACKAGE = "tamp_models"


def _models_dir() -> Path:
    """``drake_models/``: package data of an installed tamp (the wheel carries it as
    ``tamp/drake_models``), else the folder at the top of this checkout."""
    packaged = importlib.resources.files("tamp") / "drake_models"
    if packaged.is_dir():
        return Path(str(packaged))
    return Path(__file__).resolve().parents[2] / "drake_models"


MODELS_DIR = _models_dir()

TABLE_THICKNESS = 0.04
TABLE_RGBA = (0.82, 0.82, 0.82, 1.0)

SPHERE_RADIUS = 0.08
STUB_LENGTH = 0.10
STUB_RADIUS = 0.02
SPHERE_MASS = 0.25
SPHERE_RGBA = (0.93, 0.92, 0.86, 1.0)
CAVITY_RGBA = (0.05, 0.05, 0.06, 1.0)
CAVITY_POLAR_MAX_DEG = 110.0
"""Cavity centres lie on the cap within this angle of the far pole (the stub is at 180)."""
COLLAR_RADIUS = 0.030
"""m: each cavity's hole is cut through a flat collar of this radius (the ball cut by a plane
``COLLAR_DEPTH`` inside its tangent point): a flat rim of few, large triangles, where a piece
meets the ball as it does a plate. The cavities lie at least 47 degrees apart on the cap, so
collars (22 degrees across) never meet; every hole fits in one (circumradius 28 mm)."""
COLLAR_DEPTH = SPHERE_RADIUS - math.sqrt(SPHERE_RADIUS**2 - COLLAR_RADIUS**2)
SHELL_INNER_RADIUS = 0.068
"""m: the ball is a hollow shell: 6.2 mm thick at a hole's centre, 12 mm at its rim."""
SHELL_SEGMENTS = 48
"""Segments of the shell's geodesic spheres along a diameter (coarse: contact costs by the
triangle, measured)."""
DECAL_BELOW = 0.006
DECAL_ABOVE = 0.001
"""A decal spans the tangent plane from DECAL_BELOW inside to DECAL_ABOVE outside, so its
outer face shows a little above the curved surface from centre to rim."""
FRICTION = 1.0
PIECE_HYDROELASTIC_MODULUS = 1.0e8
"""Pa: the pieces are compliant hydroelastic bodies (a stiff plastic, softened so that a
4 ms step resolves the contact); the table top, the ball and the finger pads are rigid
hydroelastic, so every contact a grasp depends on is a pressure patch with torsional
friction, not a single point. 1e8 rather than 1e7: a softer piece squeezes up to 1 mm
through a cavity it does not fit (compliance acting as a chamfer); at 1e8 physical passage
agrees with the outlines to about 0.1 mm (bench/results/insertion.md)."""
PIECE_MARGIN = 1e-4
"""m: hydroelastic margin of the pieces: contact starts this far out, so a resting piece's
patch does not switch on and off from one step to the next (chatter)."""
PIECE_DISSIPATION = 50.0
"""s/m: Hunt-Crossley dissipation of the pieces; 10 left a resting piece rocking in a limit
cycle at a 4 ms step, 50 brings it to rest within a few steps."""


def configure_parser(parser: Parser) -> Parser:
    """Register ``package://tamp_models`` (this repository's drake_models/) by path."""
    package_map = parser.package_map()
    if package_map.Contains(PACKAGE):
        package_map.Remove(PACKAGE)
    package_map.AddPackageXml(MODELS_DIR / "package.xml")
    return parser


def make_parser(plant: MultibodyPlant, model_name_prefix: str = "") -> Parser:
    """A strict parser on ``plant`` (warnings are errors) that resolves our package."""
    parser = Parser(plant, model_name_prefix) if model_name_prefix else Parser(plant)
    parser.SetStrictParsing()
    return configure_parser(parser)


WAM_URDF = "wam7.urdf"


def add_wam(
    plant: MultibodyPlant, name: str | None = None, X_WB: RigidTransform | None = None
) -> ModelInstanceIndex:
    """One WAM (``WAM_URDF``) in ``plant``, renamed ``name``, its base welded at ``X_WB`` (the
    world origin by default): the arm of every hand-built plant, the controllers' and the
    planning models' (the station's comes from the same file through its directives)."""
    (arm,) = make_parser(plant).AddModels(MODELS_DIR / WAM_URDF)
    if name is not None:
        plant.RenameModelInstance(arm, name)
    base = plant.GetFrameByName("wam_base", arm)
    plant.WeldFrames(plant.world_frame(), base, X_WB or RigidTransform())
    return arm


def offline_environment(cache_root: Path, allow: str = "none") -> dict[str, str]:
    """Environment variables under which Drake touches no network: DRAKE_ALLOW_NETWORK
    (``allow``: "none", or e.g. "meshcat" to serve the viewer) and XDG_CACHE_HOME.

    Drake 1.51 refuses to build any Parser while networking is off unless its remote
    ``drake_models`` package is in the download cache, so this puts an empty stand-in entry
    into a cache under ``cache_root``: Parser() works, and anything that asked for
    a URI into the remote drake_models package would fail (file not found) instead of downloading.
    """
    spec = json.loads(
        Path(pydrake.__file__)
        .with_name("share")
        .joinpath("drake", "multibody", "parsing", "drake_models.json")
        .read_text()
    )
    key = spec["sha256"]
    if spec.get("strip_prefix"):
        key += "-" + hashlib.sha256(spec["strip_prefix"].encode()).hexdigest()
    (cache_root / "drake" / "package_map" / key).mkdir(parents=True, exist_ok=True)
    return {"DRAKE_ALLOW_NETWORK": allow, "XDG_CACHE_HOME": str(cache_root)}


@contextlib.contextmanager
def offline(allow: str = "none") -> Iterator[Path]:
    """Run the body under ``offline_environment`` in a fresh temporary cache (yielded), and
    put the process's environment back afterwards: a library call must not leave Meshcat
    disabled, or XDG_CACHE_HOME pointing at a deleted folder, for whatever runs next."""
    with tempfile.TemporaryDirectory() as cache:
        env = offline_environment(Path(cache), allow)
        saved = {k: os.environ.get(k) for k in env}
        os.environ.update(env)
        try:
            yield Path(cache)
        finally:
            for k, v in saved.items():
                if v is None:
                    os.environ.pop(k, None)
                else:
                    os.environ[k] = v


# ---------------------------------------------------------------------------------------------
# Meshes


@dataclass(frozen=True)
class TriMesh:
    """A triangle mesh: vertices (N, 3) and counter-clockwise (outward) faces (M, 3)."""

    vertices: Array
    faces: npt.NDArray[np.int64]


def _is_ear(poly: Array, idx: list[int], k: int) -> bool:
    a, b, c = (poly[idx[(k + j) % len(idx)]] for j in (-1, 0, 1))
    if (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) <= 1e-15:
        return False  # reflex or degenerate corner
    for i in idx:
        p = poly[i]
        if any(np.array_equal(p, v) for v in (a, b, c)):
            continue
        d1 = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
        d2 = (c[0] - b[0]) * (p[1] - b[1]) - (c[1] - b[1]) * (p[0] - b[0])
        d3 = (a[0] - c[0]) * (p[1] - c[1]) - (a[1] - c[1]) * (p[0] - c[0])
        if d1 >= 0 and d2 >= 0 and d3 >= 0:
            return False
    return True


def triangulate(polygon: Array) -> list[tuple[int, int, int]]:
    """Ear-clipping triangulation of a simple counter-clockwise polygon (vertex indices)."""
    idx = list(range(len(polygon)))
    out: list[tuple[int, int, int]] = []
    while len(idx) > 3:
        k = next((k for k in range(len(idx)) if _is_ear(polygon, idx, k)), None)
        if k is None:
            raise ValueError("polygon is not simple or not counter-clockwise")
        out.append((idx[k - 1], idx[k], idx[(k + 1) % len(idx)]))
        del idx[k]
    out.append((idx[0], idx[1], idx[2]))
    return out


def prism_mesh(polygon: Array, z0: float, z1: float) -> TriMesh:
    """The right prism of a counter-clockwise outline between heights z0 < z1."""
    n = len(polygon)
    bottom = np.column_stack([polygon, np.full(n, z0)])
    top = np.column_stack([polygon, np.full(n, z1)])
    caps = triangulate(polygon)
    faces = [(c, b, a) for a, b, c in caps] + [(a + n, b + n, c + n) for a, b, c in caps]
    for i in range(n):
        j = (i + 1) % n
        faces += [(i, j, j + n), (i, j + n, i + n)]
    return TriMesh(np.vstack([bottom, top]), np.array(faces, dtype=np.int64))


def face_normals(mesh: TriMesh) -> Array:
    v, f = mesh.vertices, mesh.faces
    nrm = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    return nrm / np.linalg.norm(nrm, axis=1, keepdims=True)


def obj_text(mesh: TriMesh, title: str) -> str:
    """Wavefront OBJ with one flat normal per face (so viewers do not smooth the edges)."""
    lines = [f"# {title}", "# generated by `python -m tamp.sim.models`; do not edit"]
    lines += [f"v {x:.9f} {y:.9f} {z:.9f}" for x, y, z in np.round(mesh.vertices, 9) + 0.0]
    lines += [f"vn {x:.9f} {y:.9f} {z:.9f}" for x, y, z in np.round(face_normals(mesh), 9) + 0.0]
    lines += [f"f {a + 1}//{k + 1} {b + 1}//{k + 1} {c + 1}//{k + 1}"
              for k, (a, b, c) in enumerate(mesh.faces)]  # fmt: skip
    return "\n".join(lines) + "\n"


def polygon_moments(polygon: Array) -> tuple[float, Array, Array]:
    """(A, c, J) of a counter-clockwise outline: its area, area centroid and the second
    moments about the centroid J = [[∫x² dA, ∫xy dA], [∫xy dA, ∫y² dA]]."""
    x, y = polygon[:, 0], polygon[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cr = x * yn - xn * y
    A = 0.5 * float(cr.sum())
    c = np.array([((x + xn) * cr).sum(), ((y + yn) * cr).sum()]) / (6.0 * A)
    Jxx = float((cr * (x * x + x * xn + xn * xn)).sum()) / 12.0
    Jyy = float((cr * (y * y + y * yn + yn * yn)).sum()) / 12.0
    Jxy = float((cr * (x * yn + 2 * x * y + 2 * xn * yn + xn * y)).sum()) / 24.0
    J = np.array([[Jxx, Jxy], [Jxy, Jyy]]) - A * np.outer(c, c)
    return A, c, J


def prism_inertia(polygon: Array, height: float, mass: float) -> Array:
    """Rotational inertia (3x3) of a uniform right prism about its centroid."""
    A, _, J = polygon_moments(polygon)
    s = mass / A  # mass per unit area of the outline
    z2 = mass * height**2 / 12.0
    Jxx, Jxy, Jyy = J[0, 0], J[0, 1], J[1, 1]
    return np.array(
        [[s * Jyy + z2, -s * Jxy, 0.0], [-s * Jxy, s * Jxx + z2, 0.0], [0.0, 0.0, s * (Jxx + Jyy)]]
    )


# ---------------------------------------------------------------------------------------------
# Pieces, sphere and table


def _num(v: float, decimals: int = 9) -> str:
    """A stable decimal: rounded (so float noise such as 1e-17 prints as 0), 9 digits."""
    return f"{round(float(v), decimals) + 0.0:.9g}"


def _f(values: Iterable[float]) -> str:
    return " ".join(_num(v) for v in values)


def _rpy(R: Array) -> tuple[float, float, float]:
    """Roll, pitch, yaw (R = Rz(y) Ry(p) Rx(r)) of a rotation matrix away from gimbal lock."""
    pitch = math.asin(-max(-1.0, min(1.0, float(R[2, 0]))))
    return math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])


def _inertia_xml(inertia: Array) -> str:
    keys = (
        ("ixx", 0, 0),
        ("ixy", 0, 1),
        ("ixz", 0, 2),
        ("iyy", 1, 1),
        ("iyz", 1, 2),
        ("izz", 2, 2),
    )
    return "".join(f"<{k}>{_num(inertia[i, j], 15)}</{k}>" for k, i, j in keys)


_MU_XML = (
    f"<drake:mu_dynamic>{FRICTION}</drake:mu_dynamic><drake:mu_static>{FRICTION}</drake:mu_static>"
)
_RIGID_XML = (
    f"<drake:proximity_properties><drake:rigid_hydroelastic/>{_MU_XML}</drake:proximity_properties>"
)
_COMPLIANT_XML = (
    "<drake:proximity_properties><drake:compliant_hydroelastic/>"
    f"<drake:hydroelastic_margin>{PIECE_MARGIN:g}</drake:hydroelastic_margin>"
    f"<drake:hydroelastic_modulus>{PIECE_HYDROELASTIC_MODULUS:g}</drake:hydroelastic_modulus>"
    f"<drake:hunt_crossley_dissipation>{PIECE_DISSIPATION:g}</drake:hunt_crossley_dissipation>"
    f"{_MU_XML}</drake:proximity_properties>"
)
_SDF_HEAD = '<?xml version="1.0"?>\n<sdf version="1.9" xmlns:drake="http://drake.mit.edu">\n'


def piece_sdf(shape: Shape) -> str:
    """A free piece: body frame at the prism's centroid, z up, outline in its x-y plane."""
    inertia = prism_inertia(shape.polygon(), PIECE_HEIGHT, PIECE_MASS)
    mesh = f"<mesh><uri>{shape.id}.obj</uri></mesh>"
    return (
        _SDF_HEAD
        + f"  <!-- generated by `python -m tamp.sim.models` from tamp/domain/shapes.py; do not edit -->\n"
        f'  <model name="piece_{shape.id}">\n    <link name="{shape.id}">\n'
        f"      <inertial><mass>{PIECE_MASS}</mass><inertia>{_inertia_xml(inertia)}</inertia>"
        f"</inertial>\n"
        f'      <visual name="visual"><geometry>{mesh}</geometry>'
        f"<material><diffuse>{_f((*shape.rgb, 1.0))}</diffuse></material></visual>\n"
        f"      <!-- contact: the true outline as a tetrahedral mesh (outline_tet_mesh) -->\n"
        f'      <collision name="collision"><geometry><mesh><uri>{shape.id}.vtk</uri>'
        f"</mesh></geometry>{_COMPLIANT_XML}</collision>\n"
        "    </link>\n  </model>\n</sdf>\n"
    )


@dataclass(frozen=True)
class TetMesh:
    vertices: Array
    tets: npt.NDArray[np.int64]
    """(M, 4), each with positive volume."""


def outline_tet_mesh(polygon: Array, height: float) -> TetMesh:
    """The contact mesh of a piece: the prism over its true outline, cut into tetrahedra
    that all share the centroid, each bottom and top face fanned from its centre.

    Every outline of the kit is star-shaped about its area centroid (the stars and the cross
    included), so the fan is valid; a test checks every tetrahedron's volume. The true
    outline matters: the convex hull, as a contact mesh, jams the cross and the stars in
    their own cavities. Drake's compliant-hydroelastic pressure is zero on the surface and
    greatest at the one interior vertex (the centroid). Fanning the faces from their centres
    makes a piece resting on a face touch in one pressure polygon per edge, so it sits still
    at a 4 ms step; Drake's own mesh of a convex shape fans the faces from a vertex, which
    leaves the triangle and both trapezia standing on one or two contact points, rocking.
    """
    outline = _without_collinear(polygon)
    n, h = len(outline), height / 2
    for i in range(n):
        a, b = outline[i], outline[(i + 1) % n]
        if a[0] * b[1] - a[1] * b[0] <= 0.0:
            raise ValueError("the outline is not star-shaped about its centroid")
    vertices = np.vstack(
        [np.column_stack([outline, np.full(n, -h)]), np.column_stack([outline, np.full(n, h)]),
         [[0.0, 0.0, -h], [0.0, 0.0, h], [0.0, 0.0, 0.0]]]
    )  # fmt: skip
    bottom, top, centre = 2 * n, 2 * n + 1, 2 * n + 2
    tets = []
    for i in range(n):
        j = (i + 1) % n
        tets += [(bottom, j, i, centre), (top, n + i, n + j, centre)]
        tets += [(i, j, n + j, centre), (i, n + j, n + i, centre)]
    out = []
    for t in tets:
        a, b, c, d = vertices[list(t)]
        volume = float(np.dot(np.cross(b - a, c - a), d - a))
        out.append(t if volume > 0 else (t[1], t[0], t[2], t[3]))
    return TetMesh(vertices, np.array(out, dtype=np.int64))


def _without_collinear(polygon: Array) -> Array:
    """The outline without vertices on a straight edge (they add only slivers)."""
    keep = []
    n = len(polygon)
    for i in range(n):
        a, b, c = polygon[i - 1], polygon[i], polygon[(i + 1) % n]
        if abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) > 1e-12:
            keep.append(b)
    return np.asarray(keep)


def shell_mesh() -> TriMesh:
    """The ball's contact (and visual) mesh in the sphere body frame: a hollow shell
    (``SHELL_INNER_RADIUS`` inside ``SPHERE_RADIUS``), cut flat at each cavity's collar,
    with each cavity's outline x CAVITY_SCALE cut through it along the cavity's normal.
    One watertight, non-convex mesh, which Drake's rigid hydroelastic contact uses as given.
    Built with manifold3d (robust booleans) rather than by hand: cutting ten polygons through
    a curved shell is exactly what a hand-written mesher gets wrong at the seams."""
    import manifold3d as mf

    centre = sphere_centre()
    ball = mf.Manifold.sphere(SPHERE_RADIUS, SHELL_SEGMENTS)
    for _, (R, _p) in cavity_poses().items():
        normal = R[:, 2]
        ball = ball.trim_by_plane(tuple(-normal), -(SPHERE_RADIUS - COLLAR_DEPTH))
    shell = ball - mf.Manifold.sphere(SHELL_INNER_RADIUS, SHELL_SEGMENTS)
    for shape in SHAPES:
        R, p = cavity_poses()[shape.id]
        hole = mf.Manifold.extrude(mf.CrossSection([shape.polygon(CAVITY_SCALE)]), 0.1)
        X = np.column_stack([R, p - centre - 0.08 * R[:, 2]])
        shell = shell - hole.transform(X)
    mesh = shell.to_mesh()
    vertices = np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3] + centre
    return TriMesh(vertices, np.asarray(mesh.tri_verts, dtype=np.int64))


def vtk_text(mesh: TetMesh, title: str) -> str:
    """Legacy-VTK unstructured grid of tetrahedra (the format Drake reads for compliant
    hydroelastic meshes)."""
    lines = ["# vtk DataFile Version 2.0", f"{title}; generated by `python -m tamp.sim.models`"]
    lines += ["ASCII", "DATASET UNSTRUCTURED_GRID", f"POINTS {len(mesh.vertices)} double"]
    lines += [f"{_num(x)} {_num(y)} {_num(z)}" for x, y, z in mesh.vertices]
    lines += [f"CELLS {len(mesh.tets)} {5 * len(mesh.tets)}"]
    lines += [f"4 {a} {b} {c} {d}" for a, b, c, d in mesh.tets]
    lines += [f"CELL_TYPES {len(mesh.tets)}", *(["10"] * len(mesh.tets))]
    return "\n".join(lines) + "\n"


def cavity_normals(n: int = len(SHAPES)) -> Array:
    """n unit directions spread evenly over the cap within CAVITY_POLAR_MAX_DEG of +z (a
    Fibonacci spiral); the stub leaves the sphere at -z."""
    z_min = math.cos(math.radians(CAVITY_POLAR_MAX_DEG))
    k = np.arange(n, dtype=np.float64)
    z = 1.0 - (k + 0.5) / n * (1.0 - z_min)
    phi = k * math.pi * (3.0 - math.sqrt(5.0))
    r = np.sqrt(1.0 - z * z)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def cavity_rotation(normal: Array) -> Array:
    """R_SC of a cavity frame: z the outward normal, y along the meridian towards the far
    pole, x = y × z (so the outline reads upright with the pole up)."""
    z = normal / np.linalg.norm(normal)
    y = np.array([0.0, 0.0, 1.0]) - z[2] * z
    y /= np.linalg.norm(y)
    return np.column_stack([np.cross(y, z), y, z])


def sphere_centre() -> Array:
    """The ball's centre in the sphere body frame (origin on the tool plate, z outward)."""
    return np.array([0.0, 0.0, STUB_LENGTH + SPHERE_RADIUS])


def cavity_poses() -> dict[str, tuple[Array, Array]]:
    """Shape id -> (R_SC, p_SC): each cavity frame on the ball's surface in the body frame."""
    return {
        s.id: (cavity_rotation(nrm), sphere_centre() + (SPHERE_RADIUS - COLLAR_DEPTH) * nrm)
        for s, nrm in zip(SHAPES, cavity_normals(), strict=True)
    }


def sphere_sdf() -> str:
    inertia = np.eye(3) * (2.0 / 3.0) * SPHERE_MASS * SPHERE_RADIUS**2  # a thin shell
    c = sphere_centre()
    lines = [
        _SDF_HEAD + "  <!-- generated by `python -m tamp.sim.models`; do not edit -->",
        '  <model name="sphere">',
        '    <link name="sphere">',
        f"      <inertial><pose>{_f(c)} 0 0 0</pose><mass>{SPHERE_MASS}</mass>"
        f"<inertia>{_inertia_xml(inertia)}</inertia></inertial>",
        f'      <visual name="stub"><pose>0 0 {STUB_LENGTH / 2} 0 0 0</pose><geometry><cylinder>'
        f"<radius>{STUB_RADIUS}</radius><length>{STUB_LENGTH}</length></cylinder></geometry>"
        "<material><diffuse>0.3 0.3 0.32 1</diffuse></material></visual>",
        '      <visual name="ball"><geometry><mesh><uri>sphere/shell.obj</uri></mesh></geometry>'
        f"<material><diffuse>{_f(SPHERE_RGBA)}</diffuse></material></visual>",
    ]
    for sid, (R, p) in cavity_poses().items():
        pose = f"{_f(p)} {_f(_rpy(R))}"
        lines.append(
            f'      <visual name="cavity_{sid}"><pose>{pose}</pose><geometry><mesh>'
            f"<uri>sphere/cavity_{sid}.obj</uri></mesh></geometry>"
            f"<material><diffuse>{_f(CAVITY_RGBA)}</diffuse></material></visual>"
        )
    lines += [
        "      <!-- contact: the hollow shell with its ten holes (shell_mesh), rigid hydroelastic;",
        "           a piece passes a cavity or jams by contact alone -->",
        f'      <collision name="stub"><pose>0 0 {STUB_LENGTH / 2} 0 0 0</pose><geometry>'
        f"<cylinder><radius>{STUB_RADIUS}</radius><length>{STUB_LENGTH}</length></cylinder>"
        "</geometry></collision>",
        '      <collision name="ball"><geometry><mesh><uri>sphere/shell.obj</uri></mesh>'
        f"</geometry>{_RIGID_XML}</collision>",
        "    </link>",
        f'    <frame name="sphere_centre" attached_to="sphere"><pose>{_f(c)} 0 0 0</pose></frame>',
    ]
    for sid, (R, p) in cavity_poses().items():
        lines.append(
            f'    <frame name="cavity_{sid}" attached_to="sphere">'
            f"<pose>{_f(p)} {_f(_rpy(R))}</pose></frame>"
        )
    return "\n".join([*lines, "  </model>", "</sdf>", ""])


def table_sdf() -> str:
    """The table: body frame at the centre of the top surface (welded by the directives)."""
    sx, sy = TABLE_X[1] - TABLE_X[0], TABLE_Y[1] - TABLE_Y[0]
    t, leg, inset = TABLE_THICKNESS, 0.05, 0.06
    geoms = [("top", (0.0, 0.0, -t / 2), (sx, sy, t))]
    leg_h = TABLE_TOP_Z - t
    for i, (ex, ey) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
        centre = (ex * (sx / 2 - inset), ey * (sy / 2 - inset), -t - leg_h / 2)
        geoms.append((f"leg{i}", centre, (leg, leg, leg_h)))
    mass = 30.0
    inertia = np.diag([sy**2 + t**2, sx**2 + t**2, sx**2 + sy**2]) * mass / 12.0
    lines = [
        _SDF_HEAD + "  <!-- generated by `python -m tamp.sim.models`; do not edit -->",
        '  <model name="table">',
        '    <link name="table">',
        f"      <inertial><pose>0 0 {-t / 2} 0 0 0</pose><mass>{mass}</mass>"
        f"<inertia>{_inertia_xml(inertia)}</inertia></inertial>",
    ]
    for name, p, size in geoms:
        box = f"<pose>{_f(p)} 0 0 0</pose><geometry><box><size>{_f(size)}</size></box></geometry>"
        lines.append(
            f'      <visual name="{name}">{box}'
            f"<material><diffuse>{_f(TABLE_RGBA)}</diffuse></material></visual>"
        )
        extra = _RIGID_XML if name == "top" else ""
        lines.append(f'      <collision name="{name}">{box}{extra}</collision>')
    return "\n".join([*lines, "    </link>", "  </model>", "</sdf>", ""])


def table_top_centre() -> tuple[float, float, float]:
    return (sum(TABLE_X) / 2, sum(TABLE_Y) / 2, TABLE_TOP_Z)


def generated_files() -> dict[str, str]:
    """Every generated model file: path relative to drake_models/ -> exact text."""
    out: dict[str, str] = {}
    for s in SHAPES:
        h = PIECE_HEIGHT / 2
        out[f"pieces/{s.id}.obj"] = obj_text(prism_mesh(s.polygon(), -h, h), f"piece {s.id}")
        out[f"pieces/{s.id}.sdf"] = piece_sdf(s)
        out[f"pieces/{s.id}.vtk"] = vtk_text(outline_tet_mesh(s.polygon(), PIECE_HEIGHT), s.id)
        decal = prism_mesh(s.polygon(CAVITY_SCALE), -DECAL_BELOW, DECAL_ABOVE)
        out[f"sphere/cavity_{s.id}.obj"] = obj_text(decal, f"cavity decal {s.id}")
    out["sphere/shell.obj"] = obj_text(shell_mesh(), "the ball: a hollow shell with ten holes")
    out["sphere.sdf"] = sphere_sdf()
    out["table.sdf"] = table_sdf()
    return out


def write_generated(root: Path = MODELS_DIR) -> list[Path]:
    written = []
    for rel, text in generated_files().items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        written.append(path)
    return written


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    root = Path(args[0]) if args else MODELS_DIR
    paths = write_generated(root)
    print(f"wrote {len(paths)} model files under {root}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
