"""Problem instances: the JSON contract of docs/domain.md section 2.

An ``Instance`` is frozen and fully validated on construction from JSON: every bad
input raises one ``InstanceError`` naming the field and the value, and nothing is
half-loaded. ``dump`` writes the canonical form (stable key order, so the same
instance is always the same bytes).
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import maximum_bipartite_matching

from tamp.domain.actions import NEUTRAL, PICKER_POSES, Pose
from tamp.domain.bounds import MAX_LEVEL, MIN_SIMILARITY, RANGES, levels_error, range_error
from tamp.domain.params import Params
from tamp.domain.shapes import COLOURS, SHAPES
from tamp.errors import InputError, InstanceError, TampError
from tamp.io import load_json, parse_json, write_atomic

# The contract fixes the shapes and their colours (docs/domain.md section 1).
SHAPE_COLOURS: Mapping[str, str] = MappingProxyType({s.id: s.colour for s in SHAPES})
# Ids become PDDL object names, so they must be plain identifiers that cannot clash.
_ID_RE = re.compile(r"^[a-z][a-z0-9_]*$")
_RESERVED = frozenset(
    {"picker", "catcher", "neutral", "show", "overtable", "oversphere", *SHAPE_COLOURS}
)

Pair = tuple[str, str]


@dataclass(frozen=True)
class Blob:
    """A detected piece: an id and the colour perception saw."""

    id: str
    colour: str


@dataclass(frozen=True)
class ShapeRef:
    """A shape still to be inserted (its cavity is on the sphere)."""

    id: str
    colour: str


@dataclass(frozen=True)
class Init:
    """The belief and robot state a planning call starts from (mid-episode allowed)."""

    table_observations: int = 0
    rotation_observations: int = 0
    picker: Pose = NEUTRAL
    catcher: Pose = NEUTRAL
    holding: str | None = None
    committed: tuple[Pair, ...] = ()
    confirmed: tuple[Pair, ...] = ()
    # What forced failures taught the executive (docs/domain-rules.md): blobs that must be
    # asked about before insertion, and blobs that asking about is pointless for.
    must_ask: tuple[str, ...] = ()
    never_ask: tuple[str, ...] = ()


@dataclass(frozen=True)
class BlobTruth:
    """What the simulator knows and planners never read: a blob's real shape and pose."""

    blob: str
    shape: str
    position: tuple[float, float, float]
    rotation_deg: float


@dataclass(frozen=True)
class Truth:
    blobs: tuple[BlobTruth, ...]

    def shape_of(self, blob: str) -> str:
        return next(t.shape for t in self.blobs if t.blob == blob)


@dataclass(frozen=True)
class Instance:
    name: str
    blobs: tuple[Blob, ...]
    shapes: tuple[ShapeRef, ...]
    similarity: tuple[tuple[float, ...], ...]
    params: Params = field(default_factory=Params)
    init: Init = field(default_factory=Init)
    truth: Truth | None = None

    def __post_init__(self) -> None:
        _validate(self)

    @property
    def n(self) -> int:
        return len(self.blobs)

    @property
    def S(self) -> np.ndarray:
        """The raw similarity matrix as an array (rows: blobs, columns: shapes)."""
        return np.array(self.similarity, dtype=float).reshape(self.n, self.n)

    def blob_index(self, blob: str) -> int:
        return next(i for i, b in enumerate(self.blobs) if b.id == blob)

    def shape_index(self, shape: str) -> int:
        return next(j for j, s in enumerate(self.shapes) if s.id == shape)

    def blocks(self) -> list[tuple[str, list[int], list[int]]]:
        """Colour blocks: (colour, blob indices, shape indices), in a fixed colour order."""
        out = []
        for colour in COLOURS:
            rows = [i for i, b in enumerate(self.blobs) if b.colour == colour]
            cols = [j for j, s in enumerate(self.shapes) if s.colour == colour]
            if rows:
                out.append((colour, rows, cols))
        return out

    def replace(self, **changes: Any) -> Instance:
        """A validated copy with some fields changed (dataclasses.replace re-validates)."""
        import dataclasses

        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict[str, Any]:
        d: dict[str, Any] = {
            "name": self.name,
            "blobs": [asdict(b) for b in self.blobs],
            "shapes": [asdict(s) for s in self.shapes],
            "similarity": [list(row) for row in self.similarity],
            "params": self.params.to_dict(),
            "init": {
                **{k: v for k, v in asdict(self.init).items() if v != () or k in _ALWAYS},
                "picker": str(self.init.picker),
                "catcher": str(self.init.catcher),
                "committed": [list(p) for p in self.init.committed],
                "confirmed": [list(p) for p in self.init.confirmed],
            },
        }
        if self.truth is not None:
            d["truth"] = {
                "blobs": [
                    {
                        "id": t.blob,
                        "shape": t.shape,
                        "position": list(t.position),
                        "rotation_deg": t.rotation_deg,
                    }
                    for t in self.truth.blobs
                ]
            }
        return d


# ----------------------------------------------------------------------------- loading


def load(path: str | Path) -> Instance:
    """Read and validate an instance file; errors name the file, field and value."""
    path = Path(path)
    try:  # a regular file, bounded in size and nesting, strict UTF-8 and strict JSON
        data = load_json(path)
    except InputError as e:
        raise InstanceError("<file>", e.detail, str(path)) from None
    try:
        return from_dict(data)
    except InstanceError as e:
        raise e.at(str(path)) from None


def loads(text: str) -> Instance:
    try:
        data = parse_json(text, "<text>")
    except InputError as e:
        raise InstanceError("<text>", e.detail) from None
    return from_dict(data)


def dumps(instance: Instance) -> str:
    return json.dumps(instance.to_dict(), indent=2) + "\n"


def dump(instance: Instance, path: str | Path) -> None:
    """Write atomically: a crash never leaves a half-written instance file."""
    write_atomic(path, dumps(instance))


def from_dict(data: Any) -> Instance:
    """Build an Instance from parsed JSON, checking every field."""
    obj = _mapping(data, "<root>")
    _no_unknown(obj, {"name", "blobs", "shapes", "similarity", "params", "init", "truth"}, "")
    for key in ("name", "blobs", "shapes", "similarity"):
        if key not in obj:
            raise InstanceError(key, "is required")
    name = obj["name"]
    if not isinstance(name, str) or not name:
        raise InstanceError("name", f"must be a non-empty string, got {name!r}")
    blobs = tuple(_blob(b, f"blobs[{i}]") for i, b in enumerate(_list(obj["blobs"], "blobs")))
    shapes = tuple(_shape(s, f"shapes[{i}]") for i, s in enumerate(_list(obj["shapes"], "shapes")))
    sim = _similarity(obj["similarity"])
    params = _params(obj.get("params", {}))
    init = _init(obj.get("init", {}))
    truth = _truth(obj["truth"]) if obj.get("truth") is not None else None
    return Instance(name, blobs, shapes, sim, params, init, truth)


def _mapping(x: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(x, Mapping):
        raise InstanceError(where, f"must be an object, got {type(x).__name__} {x!r:.40}")
    return x


def _list(x: Any, where: str) -> Sequence[Any]:
    if not isinstance(x, list):
        raise InstanceError(where, f"must be a list, got {type(x).__name__} {x!r:.40}")
    return x


def _no_unknown(obj: Mapping[str, Any], allowed: set[str], prefix: str) -> None:
    for key in obj:
        if key not in allowed:
            where = f"{prefix}{key}"
            raise InstanceError(where, f"unknown field (allowed: {', '.join(sorted(allowed))})")


def _str(x: Any, where: str) -> str:
    if not isinstance(x, str):
        raise InstanceError(where, f"must be a string, got {x!r}")
    return x


def _number(x: Any, where: str) -> float:
    if isinstance(x, bool) or not isinstance(x, int | float) or not math.isfinite(x):
        raise InstanceError(where, f"must be a finite number, got {x!r}")
    return float(x)


def _int(x: Any, where: str) -> int:
    if isinstance(x, bool) or not isinstance(x, int):
        raise InstanceError(where, f"must be an integer, got {x!r}")
    return x


def _blob(x: Any, where: str) -> Blob:
    obj = _mapping(x, where)
    _no_unknown(obj, {"id", "colour"}, f"{where}.")
    return Blob(_str(obj.get("id"), f"{where}.id"), _str(obj.get("colour"), f"{where}.colour"))


def _shape(x: Any, where: str) -> ShapeRef:
    obj = _mapping(x, where)
    _no_unknown(obj, {"id", "colour"}, f"{where}.")
    return ShapeRef(_str(obj.get("id"), f"{where}.id"), _str(obj.get("colour"), f"{where}.colour"))


def _similarity(x: Any) -> tuple[tuple[float, ...], ...]:
    rows = _list(x, "similarity")
    out = []
    for i, row in enumerate(rows):
        out.append(
            tuple(
                _number(v, f"similarity[{i}][{j}]")
                for j, v in enumerate(_list(row, f"similarity[{i}]"))
            )
        )
    return tuple(out)


def _params(x: Any) -> Params:
    obj = _mapping(x, "params")
    names = {f.name for f in fields(Params)}
    _no_unknown(obj, names, "params.")
    kwargs: dict[str, Any] = {}
    for key, value in obj.items():
        where = f"params.{key}"
        if key == "feedback_guess":
            kwargs[key] = _str(value, where)
        elif key == "extra_levels":
            kwargs[key] = None if value is None else _int(value, where)
        elif key in ("sigma0", "match_sigma") and value is None:
            kwargs[key] = None
        else:
            kwargs[key] = _number(value, where)
    return Params(**kwargs)


def _pairs(x: Any, where: str) -> tuple[Pair, ...]:
    out = []
    for i, p in enumerate(_list(x, where)):
        pl = _list(p, f"{where}[{i}]")
        if len(pl) != 2:
            raise InstanceError(f"{where}[{i}]", f"must be a [blob, shape] pair, got {p!r}")
        out.append((_str(pl[0], f"{where}[{i}][0]"), _str(pl[1], f"{where}[{i}][1]")))
    return tuple(out)


_ALWAYS = frozenset({"committed", "confirmed"})  # written even when empty


def _blobs(x: Any, where: str) -> tuple[str, ...]:
    return tuple(_str(b, f"{where}[{i}]") for i, b in enumerate(_list(x, where)))


def _pose(x: Any, where: str) -> Pose:
    text = _str(x, where)
    try:
        return Pose.parse(text)
    except TampError:
        if where == "init.picker":
            known = ", ".join(map(str, PICKER_POSES))
            raise InstanceError(where, f"must be one of {known}, got {text!r}") from None
        raise InstanceError(where, f"must be 'neutral' or 'cavity:<shape>', got {text!r}") from None


def _init(x: Any) -> Init:
    obj = _mapping(x, "init")
    _no_unknown(obj, {f.name for f in fields(Init)}, "init.")
    d = Init()
    holding = obj.get("holding", d.holding)
    return Init(
        table_observations=_int(
            obj.get("table_observations", d.table_observations), "init.table_observations"
        ),
        rotation_observations=_int(
            obj.get("rotation_observations", d.rotation_observations),
            "init.rotation_observations",
        ),
        picker=_pose(obj.get("picker", str(d.picker)), "init.picker"),
        catcher=_pose(obj.get("catcher", str(d.catcher)), "init.catcher"),
        holding=None if holding is None else _str(holding, "init.holding"),
        committed=_pairs(obj.get("committed", []), "init.committed"),
        confirmed=_pairs(obj.get("confirmed", []), "init.confirmed"),
        must_ask=_blobs(obj.get("must_ask", []), "init.must_ask"),
        never_ask=_blobs(obj.get("never_ask", []), "init.never_ask"),
    )


def _truth(x: Any) -> Truth:
    obj = _mapping(x, "truth")
    _no_unknown(obj, {"blobs"}, "truth.")
    out = []
    for i, t in enumerate(_list(obj.get("blobs", []), "truth.blobs")):
        where = f"truth.blobs[{i}]"
        tb = _mapping(t, where)
        _no_unknown(tb, {"id", "shape", "position", "rotation_deg"}, f"{where}.")
        pos = _list(tb.get("position"), f"{where}.position")
        if len(pos) != 3:
            raise InstanceError(f"{where}.position", f"must have 3 coordinates, got {pos!r}")
        out.append(
            BlobTruth(
                blob=_str(tb.get("id"), f"{where}.id"),
                shape=_str(tb.get("shape"), f"{where}.shape"),
                position=(
                    _number(pos[0], f"{where}.position[0]"),
                    _number(pos[1], f"{where}.position[1]"),
                    _number(pos[2], f"{where}.position[2]"),
                ),
                rotation_deg=_number(tb.get("rotation_deg"), f"{where}.rotation_deg"),
            )
        )
    return Truth(tuple(out))


# -------------------------------------------------------------------------- validation


def _validate(inst: Instance) -> None:
    _validate_ids(inst)
    _validate_params(inst.params)
    _validate_init(inst)  # before the matching check, which reads init.committed
    _validate_similarity(inst)
    if inst.truth is not None:
        _validate_truth(inst, inst.truth)


def _validate_ids(inst: Instance) -> None:
    if len(inst.blobs) == 0:
        raise InstanceError("blobs", "must list at least one blob")
    if len(inst.blobs) != len(inst.shapes):
        raise InstanceError(
            "shapes", f"has {len(inst.shapes)} shapes but blobs has {len(inst.blobs)}"
        )
    seen: set[str] = set()
    for i, b in enumerate(inst.blobs):
        if not _ID_RE.fullmatch(b.id) or b.id in _RESERVED:
            raise InstanceError(
                f"blobs[{i}].id",
                f"must be a lower-case identifier that is not a shape or pose name, got {b.id!r}",
            )
        if b.id in seen:
            raise InstanceError(f"blobs[{i}].id", f"duplicate id {b.id!r}")
        seen.add(b.id)
        if b.colour not in COLOURS:
            raise InstanceError(f"blobs[{i}].colour", f"unknown colour {b.colour!r}")
    seen = set()
    for j, s in enumerate(inst.shapes):
        if s.id not in SHAPE_COLOURS:
            raise InstanceError(f"shapes[{j}].id", f"unknown shape {s.id!r}")
        if s.id in seen:
            raise InstanceError(f"shapes[{j}].id", f"duplicate id {s.id!r}")
        seen.add(s.id)
        if s.colour != SHAPE_COLOURS[s.id]:
            raise InstanceError(
                f"shapes[{j}].colour",
                f"{s.id} is {SHAPE_COLOURS[s.id]}, got {s.colour!r}",
            )


def _validate_params(p: Params) -> None:
    checks: list[tuple[str, bool, str]] = [
        ("delta", p.delta > 0, "must be positive"),
        ("alpha_deg", p.alpha_deg > 0, "must be positive"),
        ("eps_max", 0 < p.eps_max < 1, "must lie in (0, 1)"),
        ("sigma_obs", p.sigma_obs > 0, "must be positive"),
        ("nu_obs_deg", p.nu_obs_deg > 0, "must be positive"),
        ("sigma0", p.sigma0 is None or p.sigma0 > 0, "must be positive or null"),
        ("sigma_floor", 0 <= p.sigma_floor <= 1, "must lie in [0, 1]"),
        ("nu_floor_deg", 0 <= p.nu_floor_deg <= 180, "must lie in [0, 180]"),
        ("match_sigma", p.match_sigma is None or 0 < p.match_sigma <= 1, "must be null or <= 1"),
        ("match_true", 0 < p.match_true <= 1, "must lie in (0, 1]"),
        ("match_slope", 0 <= p.match_slope <= 10, "must lie in [0, 10]"),
        ("match_gap", 0 <= p.match_gap <= 1, "must lie in [0, 1]"),
        ("b_min", 0 <= p.b_min <= 1, "must lie in [0, 1]"),
        ("zeta", 0 <= p.zeta <= 1, "must lie in [0, 1]"),
        ("rho", p.rho >= 0, "must be non-negative"),
        ("p", p.p >= 1, "must be at least 1"),
        (
            "extra_levels",
            p.extra_levels is None or 0 <= p.extra_levels <= 50,
            "must be null or lie in [0, 50]",
        ),
        ("feedback_guess", p.feedback_guess in ("ml", "any"), "must be 'ml' or 'any'"),
    ]
    for name, ok, message in checks:
        if not ok:
            raise InstanceError(f"params.{name}", f"{message}, got {getattr(p, name)!r}")
    # Ranges the maths handles in floating point and the encodings in bounded size
    # (tamp.domain.bounds; stated in docs/limits.md).
    for name in RANGES:
        value = getattr(p, name)
        why = None if value is None else range_error(name, value)
        if why:
            raise InstanceError(f"params.{name}", why)
    levels = levels_error(p)
    if levels:
        raise InstanceError(f"params.{levels[0]}", levels[1])


def _validate_similarity(inst: Instance) -> None:
    n = inst.n
    if len(inst.similarity) != n:
        raise InstanceError(
            "similarity", f"must have {n} rows (one per blob), got {len(inst.similarity)}"
        )
    for i, row in enumerate(inst.similarity):
        if len(row) != n:
            raise InstanceError(f"similarity[{i}]", f"must have {n} entries, got {len(row)}")
        for j, v in enumerate(row):
            where = f"similarity[{i}][{j}]"
            if not 0.0 <= v <= 1.0:
                raise InstanceError(where, f"must lie in [0, 1], got {v!r}")
            if 0.0 < v < MIN_SIMILARITY:
                raise InstanceError(where, f"must be 0 or at least {MIN_SIMILARITY:g}, got {v!r}")
            if inst.blobs[i].colour != inst.shapes[j].colour and v != 0.0:
                raise InstanceError(
                    where,
                    f"must be 0 across colours ({inst.blobs[i].id} is {inst.blobs[i].colour}, "
                    f"{inst.shapes[j].id} is {inst.shapes[j].colour}), got {v!r}",
                )
    # Each colour block needs a perfect matching on the support of S (and of the
    # committed pairs), or P(M) does not exist.
    support = inst.S > 0
    for b, s in inst.init.committed:
        i, j = inst.blob_index(b), inst.shape_index(s)
        support[i, :] = False
        support[:, j] = False
        support[i, j] = True
    for colour, rows, cols in inst.blocks():
        if len(rows) != len(cols):
            raise InstanceError(
                "shapes",
                f"colour {colour} has {len(rows)} blobs but {len(cols)} shapes",
            )
        block = support[np.ix_(rows, cols)]
        match = maximum_bipartite_matching(csr_matrix(block.astype(np.int8)), perm_type="column")
        if (match < 0).any():
            raise InstanceError(
                "similarity",
                f"colour block {colour} has no perfect matching with non-zero similarity "
                f"(blobs {[inst.blobs[i].id for i in rows]})",
            )


def _validate_init(inst: Instance) -> None:
    init = inst.init
    blob_ids = {b.id for b in inst.blobs}
    shape_ids = {s.id for s in inst.shapes}
    if init.table_observations < 0:
        raise InstanceError(
            "init.table_observations", f"must be non-negative, got {init.table_observations}"
        )
    if init.rotation_observations < 0:
        raise InstanceError(
            "init.rotation_observations", f"must be non-negative, got {init.rotation_observations}"
        )
    for key in ("table_observations", "rotation_observations"):
        if getattr(init, key) > MAX_LEVEL:
            raise InstanceError(
                f"init.{key}", f"must be at most {MAX_LEVEL}, got {getattr(init, key)}"
            )
    for arm in ("picker", "catcher"):
        if not isinstance(getattr(init, arm), Pose):
            raise InstanceError(
                f"init.{arm}", f"must be a Pose (Pose.parse reads text), got {getattr(init, arm)!r}"
            )
    if init.picker not in PICKER_POSES:
        raise InstanceError(
            "init.picker",
            f"must be one of {', '.join(map(str, PICKER_POSES))}, got {str(init.picker)!r}",
        )
    if init.catcher != NEUTRAL and init.catcher.cavity not in SHAPE_COLOURS:
        raise InstanceError(
            "init.catcher", f"must be 'neutral' or 'cavity:<shape>', got {str(init.catcher)!r}"
        )
    if init.holding is not None and init.holding not in blob_ids:
        raise InstanceError("init.holding", f"unknown blob {init.holding!r}")
    if init.holding is None and init.rotation_observations != 0:
        raise InstanceError(
            "init.rotation_observations",
            f"must be 0 when nothing is held (the rotation belief resets at each pick), "
            f"got {init.rotation_observations}",
        )
    for key, pairs in (("committed", init.committed), ("confirmed", init.confirmed)):
        used_b: set[str] = set()
        used_s: set[str] = set()
        for k, (b, s) in enumerate(pairs):
            where = f"init.{key}[{k}]"
            if b not in blob_ids:
                raise InstanceError(where, f"unknown blob {b!r}")
            if s not in shape_ids:
                raise InstanceError(where, f"unknown shape {s!r}")
            if inst.blobs[inst.blob_index(b)].colour != SHAPE_COLOURS[s]:
                raise InstanceError(where, f"blob {b} and shape {s} differ in colour")
            if b in used_b or s in used_s:
                raise InstanceError(where, f"blob {b!r} or shape {s!r} appears twice")
            used_b.add(b)
            used_s.add(s)
    for key, blobs in (("must_ask", init.must_ask), ("never_ask", init.never_ask)):
        for k, b in enumerate(blobs):
            if b not in blob_ids:
                raise InstanceError(f"init.{key}[{k}]", f"unknown blob {b!r}")
    both = set(init.must_ask) & set(init.never_ask)
    if both:
        raise InstanceError("init.never_ask", f"blobs also in init.must_ask: {sorted(both)}")
    missing = set(init.confirmed) - set(init.committed)
    if missing:
        raise InstanceError(
            "init.confirmed",
            f"every confirmed pair must also be committed, got {sorted(missing)}",
        )


def _validate_truth(inst: Instance, truth: Truth) -> None:
    blobs = [t.blob for t in truth.blobs]
    if sorted(blobs) != sorted(b.id for b in inst.blobs):
        raise InstanceError("truth.blobs", f"must list each blob once, got {blobs}")
    shapes = [t.shape for t in truth.blobs]
    if sorted(shapes) != sorted(s.id for s in inst.shapes):
        raise InstanceError("truth.blobs", f"must assign each shape once, got {shapes}")
    for k, t in enumerate(truth.blobs):
        colour = inst.blobs[inst.blob_index(t.blob)].colour
        if SHAPE_COLOURS[t.shape] != colour:
            raise InstanceError(
                f"truth.blobs[{k}].shape", f"{t.shape} is not {colour} like blob {t.blob}"
            )
