"""Scenarios: what the Drake station is built from, as a frozen dataclass loaded from YAML.

A scenario file names the simulation step, the pieces on the table (or an instance JSON
whose ``truth`` places them), the camera and the Meshcat viewer::

    time_step: 0.004
    pieces:
      - {shape: star5, x: 0.80, y: -0.20, yaw_deg: 12.0}
      - {shape: cross, x: 0.95, y: 0.10, name: d2}
    camera: {width: 640, height: 480, fov: 1.0472}
    visualise: true
    meshcat: {host: localhost, port: 7000}

``load_scenario`` validates everything before anything is built: the file is read
through ``tamp.io`` (a regular file, at most ``MAX_SCENARIO_BYTES``, strict UTF-8, YAML with
no key twice and aliases bounded), and an unknown key, a wrong type, a value outside its
range (``RANGES``, docs/inputs.md), an unknown shape, a piece off the table or overlapping
another raises one ``ScenarioError`` (the one ``tamp.errors.InputError`` type) naming the
file, the key and the value, before Drake sees any of it.
"""

from __future__ import annotations

import math
import re
from dataclasses import MISSING, asdict, dataclass, field, fields
from pathlib import Path
from typing import Any, get_type_hints

from shapely.geometry import Polygon

from tamp.domain.instance import Instance
from tamp.domain.scene import TABLE_TOP_Z, TABLE_X, TABLE_Y
from tamp.domain.shapes import SHAPE_IDS, get_shape
from tamp.errors import InputError, ScenarioError, TampError
from tamp.sim.models import MODELS_DIR

DEFAULT_SCENARIO = MODELS_DIR / "scenarios" / "default.yaml"
_NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


MAX_SCENARIO_BYTES = 1024 * 1024
"""A scenario is a few hundred bytes; an instance it names is read with its own bound."""
MAX_NAME = 32
MAX_HOST = 253

RANGES: dict[str, tuple[float, float, str]] = {
    "time_step": (1e-4, 0.02, "s"),
    "camera.width": (16, 2048, "px"),
    "camera.height": (16, 2048, "px"),
    "camera.fov": (0.1, 3.0, "rad"),
    "camera.depth_min": (0.01, 1.0, "m"),
    "camera.depth_max": (0.1, 20.0, "m"),
    "meshcat.port": (1024, 65535, ""),
    "yaw_deg": (-360.0, 360.0, "deg"),
}
"""Closed ranges of every number Drake is given (docs/inputs.md): a far plane at 1e308, a
30000-pixel-wide camera or a 1 s time step are refused here, not inside Drake."""


@dataclass(frozen=True)
class PiecePose:
    """One piece resting on the table: its shape, centroid (x, y) in the world and yaw."""

    shape: str
    x: float
    y: float
    yaw_deg: float = 0.0
    name: str | None = None
    """Model name suffix (a blob id such as d3); defaults to the shape id."""

    @property
    def label(self) -> str:
        return self.name or self.shape

    def outline(self) -> Polygon:
        """The piece's footprint on the table (world x, y), as a shapely polygon."""
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        pts = get_shape(self.shape).polygon()
        return Polygon([(self.x + c * u - s * v, self.y + s * u + c * v) for u, v in pts])


@dataclass(frozen=True)
class CameraParams:
    """The Kinect's colour/depth camera (docs/scene.md section 5); fov is horizontal."""

    enabled: bool = True
    width: int = 640
    height: int = 480
    fov: float = 1.0472
    depth_min: float = 0.05
    depth_max: float = 3.0


@dataclass(frozen=True)
class MeshcatConfig:
    host: str = "localhost"
    """Meshcat listens only here; '*' listens on every interface."""
    port: int | None = None
    """None: the first free port from 7000."""


@dataclass(frozen=True)
class Scenario:
    time_step: float = 0.004
    """s: the simulation step (tamp.sim.simulation; 4 ms keeps a grasp stable and the
    simulation faster than real time, bench/results/sim.md)."""
    pieces: tuple[PiecePose, ...] = ()
    camera: CameraParams = field(default_factory=CameraParams)
    visualise: bool = True
    meshcat: MeshcatConfig = field(default_factory=MeshcatConfig)

    def __post_init__(self) -> None:
        _validate(self, None)


def load_scenario(path_or_text: str | Path) -> Scenario:
    """A scenario from a YAML file (a Path, or a str naming an existing file) or YAML text."""
    from tamp.io import load_yaml, parse_yaml

    source: str | None = None
    text = str(path_or_text)
    base = Path.cwd()
    looks_like_path = "\n" not in text and (
        Path(text).is_file() or text.endswith((".yaml", ".yml"))
    )
    try:
        if isinstance(path_or_text, Path) or looks_like_path:
            path = Path(path_or_text)
            source, base = str(path), path.parent
            data = load_yaml(path, MAX_SCENARIO_BYTES)
        else:
            data = parse_yaml(text, "<text>")
    except InputError as e:
        raise ScenarioError("(file)", e.detail, source) from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ScenarioError("(top level)", f"expected a mapping, got {_show(data)}", source)
    data = dict(data)
    if "instance" in data:
        if "pieces" in data:
            raise ScenarioError("instance", "give either 'pieces' or 'instance', not both", source)
        data["pieces"] = _pieces_from_instance_file(data.pop("instance"), base, source)
    try:
        scenario: Scenario = _build(Scenario, data, "", source)
    except ScenarioError as e:
        raise e.at(source) if source is not None else e from None
    return scenario


def default_scenario() -> Scenario:
    """All ten pieces in two rows in front of the camera (drake_models/scenarios/default.yaml)."""
    return load_scenario(DEFAULT_SCENARIO)


def scenario_from_path(path: Path | None) -> Scenario:
    """The scenario of a YAML file, of an instance JSON (``*.json``: its truth), or the
    default scenario when ``path`` is None."""
    if path is None:
        return default_scenario()
    if path.suffix == ".json":
        from tamp.domain.instance import load

        try:
            return scenario_from_instance(load(path))
        except ScenarioError as e:
            raise e.at(str(path)) from None
    return load_scenario(path)


def scenario_from_instance(instance: Instance, **overrides: Any) -> Scenario:
    """The pieces of an instance's ``truth`` (named by blob id) with default settings."""
    if instance.truth is None:
        raise ScenarioError("instance", f"instance {instance.name!r} has no 'truth' to place")
    return Scenario(pieces=_pieces_from_instance(instance, None), **overrides)


# ---------------------------------------------------------------------------------------------


def _pieces_from_instance(instance: Instance, source: str | None) -> tuple[PiecePose, ...]:
    assert instance.truth is not None
    out = []
    for k, t in enumerate(instance.truth.blobs):
        if abs(t.position[2] - TABLE_TOP_Z) > 0.01:
            raise ScenarioError(
                f"instance.truth.blobs[{k}].position",
                f"z = {t.position[2]} is not on the table top (z = {TABLE_TOP_Z})",
                source,
            )
        out.append(PiecePose(t.shape, t.position[0], t.position[1], t.rotation_deg, t.blob))
    return tuple(out)


def _pieces_from_instance_file(value: Any, base: Path, source: str | None) -> Any:
    from tamp.domain.instance import load

    if not isinstance(value, str):
        raise ScenarioError(
            "instance", f"expected a path to an instance JSON, got {_show(value)}", source
        )
    path = Path(value) if Path(value).is_absolute() else base / value
    try:
        instance = load(path)
    except TampError as e:
        raise ScenarioError("instance", str(e), source) from None
    if instance.truth is None:
        raise ScenarioError("instance", f"{_show(value)} has no 'truth' to place", source)
    return [asdict(p) for p in _pieces_from_instance(instance, source)]


def _build(cls: type, data: Any, key: str, source: str | None) -> Any:
    """Construct dataclass ``cls`` from plain YAML data, checking keys and types."""
    if not isinstance(data, dict):
        raise ScenarioError(key or "(top level)", f"expected a mapping, got {_show(data)}", source)
    hints = get_type_hints(cls)
    names = [f.name for f in fields(cls)]
    unknown = [k for k in data if k not in names]
    if unknown:
        where = f"{key}.{unknown[0]}" if key else str(unknown[0])
        known = [*names, "instance"] if cls is Scenario else names
        raise ScenarioError(where, f"unknown key (known: {', '.join(known)})", source)
    required = [
        f.name for f in fields(cls) if f.default is MISSING and f.default_factory is MISSING
    ]
    missing = [n for n in required if n not in data]
    if missing:
        raise ScenarioError(f"{key}.{missing[0]}" if key else missing[0], "is required", source)
    kwargs = {k: _value(hints[k], v, f"{key}.{k}" if key else k, source) for k, v in data.items()}
    return cls(**kwargs)


def _value(hint: Any, v: Any, key: str, source: str | None) -> Any:
    if hint == tuple[PiecePose, ...]:
        if not isinstance(v, list):
            raise ScenarioError(key, f"expected a list of pieces, got {_show(v)}", source)
        return tuple(_build(PiecePose, p, f"{key}[{i}]", source) for i, p in enumerate(v))
    if hint in (CameraParams, MeshcatConfig):
        return _build(hint, v, key, source)
    if v is None and hint in (str | None, int | None):
        return None
    want = {str | None: str, int | None: int}.get(hint, hint)
    if want is bool:
        ok = isinstance(v, bool)
    elif want in (int, str):
        ok = isinstance(v, want) and not isinstance(v, bool)
    else:  # float: any finite number, but not a bool (an integer past a float's range)
        ok = isinstance(v, int | float) and not isinstance(v, bool) and _finite(v)
    if not ok:
        kind = {bool: "true or false", int: "an integer", str: "a string"}.get(want, "a number")
        raise ScenarioError(key, f"expected {kind}, got {_show(v)}", source)
    return float(v) if want is float else v


def _finite(v: float) -> bool:
    try:
        return math.isfinite(float(v))
    except OverflowError:
        return False


def _show(v: Any) -> str:
    text = repr(v)
    return text if len(text) <= 60 else text[:57] + "..."


def _in_range(key: str, value: float, source: str | None, name: str | None = None) -> None:
    lo, hi, unit = RANGES[key]
    if not lo <= value <= hi:
        raise ScenarioError(
            name or key,
            f"must lie in [{lo:g}, {hi:g}] {unit}, got {_show(value)}".replace(" ,", ","),
            source,
        )


def _validate(s: Scenario, source: str | None) -> None:
    if not s.time_step > 0:
        raise ScenarioError("time_step", f"must be positive, got {s.time_step!r}", source)
    _in_range("time_step", s.time_step, source)
    cam = s.camera
    for k in ("width", "height", "fov", "depth_min", "depth_max"):
        _in_range(f"camera.{k}", getattr(cam, k), source)
    if not cam.depth_min < cam.depth_max:
        raise ScenarioError(
            "camera.depth_min", f"need depth_min < depth_max, got {cam.depth_min}", source
        )
    _validate_meshcat(s.meshcat, source)
    seen: dict[str, int] = {}
    labels: dict[str, int] = {}
    for i, p in enumerate(s.pieces):
        _validate_piece(p, f"pieces[{i}]", source)
        if p.shape in seen:
            raise ScenarioError(
                f"pieces[{i}].shape",
                f"{p.shape!r} already placed as pieces[{seen[p.shape]}] (one piece per shape)",
                source,
            )
        if p.label in labels:
            raise ScenarioError(f"pieces[{i}].name", f"duplicate name {p.label!r}", source)
        seen[p.shape] = labels[p.label] = i
    outlines = [p.outline() for p in s.pieces]
    for i in range(len(outlines)):
        for j in range(i):
            if outlines[i].intersects(outlines[j]):
                raise ScenarioError(
                    f"pieces[{i}]", f"{s.pieces[i].label!r} overlaps pieces[{j}]", source
                )


def _validate_meshcat(m: MeshcatConfig, source: str | None) -> None:
    if m.port is not None:
        if not 1 <= m.port <= 65535:
            raise ScenarioError("meshcat.port", f"must lie in 1..65535, got {m.port}", source)
        _in_range("meshcat.port", m.port, source)  # Drake's Meshcat takes no privileged port
    host = m.host
    if not host or len(host) > MAX_HOST or not host.isprintable() or " " in host:
        raise ScenarioError("meshcat.host", f"not a host name: {_show(host)}", source)


def _validate_piece(p: PiecePose, key: str, source: str | None) -> None:
    if p.shape not in SHAPE_IDS:
        raise ScenarioError(
            f"{key}.shape",
            f"unknown shape {_show(p.shape)} (known: {', '.join(SHAPE_IDS)})",
            source,
        )
    if p.name is not None:
        if len(p.name) > MAX_NAME or not _NAME_RE.match(p.name):
            why = f"is not a plain identifier of at most {MAX_NAME} characters"
            raise ScenarioError(f"{key}.name", f"{_show(p.name)} {why}", source)
        if p.name in SHAPE_IDS and p.name != p.shape:
            raise ScenarioError(
                f"{key}.name", f"{p.name!r} names another shape (the {p.shape} is not one)", source
            )
    _in_range("yaw_deg", p.yaw_deg, source, f"{key}.yaw_deg")
    for axis in ("x", "y"):
        if not _finite(getattr(p, axis)):
            raise ScenarioError(f"{key}.{axis}", f"must be finite, got {getattr(p, axis)}", source)
    minx, miny, maxx, maxy = p.outline().bounds
    for axis, lo, hi, (a, b) in (("x", minx, maxx, TABLE_X), ("y", miny, maxy, TABLE_Y)):
        if lo < a or hi > b:
            value = getattr(p, axis)
            raise ScenarioError(
                f"{key}.{axis}",
                f"{value} puts the {p.shape} off the table (its outline spans "
                f"{lo:.3f}..{hi:.3f}; the table spans {a}..{b})",
                source,
            )
