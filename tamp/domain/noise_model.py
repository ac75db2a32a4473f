"""The noise-model file: what ``tamp calibrate`` measured, in a versioned JSON schema.

docs/noise-model.md documents every field. The loader is strict: a missing, unknown,
negative or non-finite field, or another schema version, is one ``InputError`` naming the
file, the field and the value. ``apply`` turns a model into the belief's parameters for the
shapes of an instance; ``MeasuredSimilarity`` draws similarity rows from its rows.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from tamp.domain.params import Params
from tamp.domain.shapes import SHAPE_IDS, Shape, get_shape
from tamp.errors import InputError
from tamp.io import check_nesting, read_text, write_atomic


def _error(field: str | None, message: str, source: str) -> InputError:
    return InputError(field, message, source)


SCHEMA = "tamp-noise-model"
VERSION = 1
VIEWS = ("table", "show")
LEAST_NU_DEG = 1e-3
"""The least random rotation std the belief takes (tamp.domain.bounds); a rendered world
whose close-up looks repeat exactly measures 0, which the level formulas cannot divide by."""
LEAST_SIGMA_M = 1e-6
"""The same for the random part of a table look."""


@dataclass(frozen=True)
class Provenance:
    """What made the file: the command line, the seeds, the project's version, the world."""

    command: str
    seeds: tuple[int, ...]
    tamp_version: str
    world: str
    profile: str


@dataclass(frozen=True)
class ErrorModel:
    """One kind of look's error: a random part (std per axis, new at every look) and a
    systematic floor (the RMS per axis of what stays the same over looks of one scene)."""

    random: float
    floor: float
    samples: int


@dataclass(frozen=True)
class Tolerance:
    """What a shape's cavity forgives: a centring error (m) and a turn either way (deg)."""

    position_m: float
    rotation_deg: float


@dataclass(frozen=True)
class PairStats:
    """The similarity a blob of one true shape scores against one template."""

    mean: float
    std: float
    count: int


@dataclass(frozen=True)
class SimilarityFit:
    """The likelihood of a similarity row: a blob of shape t scores its own template
    ``true_mean`` on average, another template c ``true_mean - gap - slope * (1 -
    outline_similarity(t, c))``, each with std ``sigma``."""

    true_mean: float
    slope: float
    sigma: float
    gap: float


@dataclass(frozen=True)
class InsertionCounts:
    """Insertions tried at drawn pose errors, and how many went in."""

    trials: int
    fits: int


@dataclass(frozen=True)
class NoiseModel:
    """A calibrated noise model (docs/noise-model.md)."""

    made_by: Provenance
    table: ErrorModel
    """Table looks: the fused centroid's error, metres per axis."""
    show: ErrorModel
    """Close-up looks: the rotation error of the held piece, degrees."""
    in_hand: ErrorModel
    """The held piece's place in the hand after a grasp, metres per axis."""
    grasp_tolerance_m: float
    tolerances: Mapping[str, Tolerance]
    fit: SimilarityFit
    rows: Mapping[str, Mapping[str, Mapping[str, PairStats]]]
    """view -> true shape -> template -> statistics."""
    insertion: Mapping[str, InsertionCounts]

    def tolerance(self, shapes: Sequence[str]) -> Tolerance:
        """The tightest tolerance over ``shapes`` (the belief has one level per instance)."""
        known = [self.tolerances[s] for s in shapes if s in self.tolerances]
        if not known:
            raise _error(
                "tolerances", f"no tolerance for any of {', '.join(shapes)}", "noise model"
            )
        return Tolerance(min(t.position_m for t in known), min(t.rotation_deg for t in known))

    def similarity(self, view: str = "table") -> MeasuredSimilarity:
        return MeasuredSimilarity(view, self.rows[view])

    def to_dict(self) -> dict[str, Any]:
        def err(e: ErrorModel, unit: str) -> dict[str, Any]:
            return {f"random_{unit}": e.random, f"floor_{unit}": e.floor, "samples": e.samples}

        m = self.made_by
        return {
            "schema": SCHEMA,
            "version": VERSION,
            "made_by": {
                "command": m.command,
                "seeds": list(m.seeds),
                "tamp_version": m.tamp_version,
                "world": m.world,
                "profile": m.profile,
            },
            "table": err(self.table, "m"),
            "show": err(self.show, "deg"),
            "in_hand": err(self.in_hand, "m"),
            "grasp_tolerance_m": self.grasp_tolerance_m,
            "tolerances": {
                s: {"position_m": t.position_m, "rotation_deg": t.rotation_deg}
                for s, t in self.tolerances.items()
            },
            "similarity": {
                "fit": {
                    "true_mean": self.fit.true_mean,
                    "slope": self.fit.slope,
                    "sigma": self.fit.sigma,
                    "gap": self.fit.gap,
                },
                "rows": {
                    view: {
                        t: {
                            c: {"mean": p.mean, "std": p.std, "count": p.count}
                            for c, p in row.items()
                        }
                        for t, row in by_true.items()
                    }
                    for view, by_true in self.rows.items()
                },
            },
            "insertion": {
                s: {"trials": c.trials, "fits": c.fits} for s, c in self.insertion.items()
            },
        }


@dataclass(frozen=True)
class MeasuredSimilarity:
    """The similarity rows of one view: (true, candidate) -> (mean, std)."""

    view: str
    pairs: Mapping[str, Mapping[str, PairStats]]

    def row(self, true: Shape, candidates: Sequence[Shape], rng: np.random.Generator) -> np.ndarray:
        """clip(mean + std * N(0, 1), 1e-3, 1) per candidate, one draw each, in order."""
        out = np.empty(len(candidates))
        for i, c in enumerate(candidates):
            stats = self.pairs.get(true.id, {}).get(c.id)
            if stats is None:
                raise InputError(
                    "noise model",
                    f"the {self.view} view has no similarity of a {true.id} to the {c.id} template",
                )
            out[i] = stats.mean + stats.std * rng.normal()
        return np.clip(out, 1e-3, 1.0)


def apply(model: NoiseModel, params: Params, shapes: Sequence[str]) -> Params:
    """``params`` with the model's noise, tolerances and similarity likelihood for an
    instance of ``shapes``: sigma_obs and sigma_floor from the table looks, nu_obs_deg and
    nu_floor_deg from the close-up looks, alpha_deg the tightest rotation tolerance of the
    shapes, delta the grasp's tolerance, and the exact match posterior (docs/noise-model.md).
    """
    tol = model.tolerance(shapes)
    return replace(
        params,
        delta=model.grasp_tolerance_m,
        alpha_deg=tol.rotation_deg,
        sigma_obs=max(LEAST_SIGMA_M, model.table.random),
        sigma_floor=model.table.floor,
        nu_obs_deg=max(LEAST_NU_DEG, model.show.random),
        nu_floor_deg=model.show.floor,
        match_sigma=model.fit.sigma,
        match_true=model.fit.true_mean,
        match_slope=model.fit.slope,
        match_gap=model.fit.gap,
    )


def thesis_model(command: str = "tamp.domain.noise_model.thesis_model()") -> NoiseModel:
    """The thesis's parameters written as a noise model: 5 mm and 5 degrees per look with no
    floor, 5 mm and 5 degrees of tolerance for every shape, and the synthetic similarity
    model (outline similarity plus noise of std DEFAULT_NOISE). Applied, it changes nothing
    but the match model (the exact posterior instead of Sinkhorn)."""
    from tamp.domain.params import DEFAULT_NOISE
    from tamp.domain.similarity import similarity_table

    d = Params()
    table = similarity_table()
    rows = {
        t: {c: PairStats(table[(t, c)], DEFAULT_NOISE, 0) for c in SHAPE_IDS if (t, c) in table}
        for t in SHAPE_IDS
    }
    return NoiseModel(
        made_by=Provenance(command, (), _version(), "thesis", "default"),
        table=ErrorModel(d.sigma_obs, 0.0, 0),
        show=ErrorModel(d.nu_obs_deg, 0.0, 0),
        in_hand=ErrorModel(0.0, 0.0, 0),
        grasp_tolerance_m=d.delta,
        tolerances={s: Tolerance(d.delta, d.alpha_deg) for s in SHAPE_IDS},
        fit=SimilarityFit(1.0, 1.0, DEFAULT_NOISE, 0.0),
        rows={view: rows for view in VIEWS},
        insertion={},
    )


def _version() -> str:
    from tamp import __version__

    return __version__


def write(model: NoiseModel, path: Path) -> Path:
    """Write the model atomically (sorted keys: the same model gives the same bytes)."""
    write_atomic(path, json.dumps(model.to_dict(), indent=1) + "\n")
    return path


# ----------------------------------------------------------------------------- loading


class _Reader:
    """Strict field access with one error format: FILE: field 'a.b': why, got VALUE."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, where: str, why: str, value: Any = None) -> InputError:
        got = "" if value is None else f", got {_show(value)}"
        return _error(where, f"{why}{got}", self.source)

    def obj(self, x: Any, where: str, keys: Sequence[str] | None) -> Mapping[str, Any]:
        if not isinstance(x, dict):
            raise self.fail(where or "(top level)", "must be an object", x)
        if keys is not None:
            for k in x:
                if k not in keys:
                    raise self.fail(_join(where, k), "unknown field", x[k])
            for k in keys:
                if k not in x:
                    raise self.fail(_join(where, k), "missing")
        return x

    def number(self, x: Any, where: str, positive: bool = False) -> float:
        if isinstance(x, bool) or not isinstance(x, int | float):
            raise self.fail(where, "must be a number", x)
        v = float(x)
        if not math.isfinite(v):
            raise self.fail(where, "must be finite", x)
        if v < 0 or (positive and v == 0):
            raise self.fail(where, "must be positive" if positive else "must be >= 0", x)
        return v

    def count(self, x: Any, where: str) -> int:
        if isinstance(x, bool) or not isinstance(x, int) or x < 0:
            raise self.fail(where, "must be a non-negative integer", x)
        return x

    def text(self, x: Any, where: str) -> str:
        if not isinstance(x, str):
            raise self.fail(where, "must be a string", x)
        return x

    def shape(self, x: str, where: str) -> str:
        if x not in SHAPE_IDS:
            raise self.fail(where, f"unknown shape (one of {', '.join(SHAPE_IDS)})", x)
        return x


def _show(value: Any) -> str:
    """A value as the file wrote it (NaN as NaN), cut to 80 characters."""
    return json.dumps(value)[:80]


def _join(where: str, key: str) -> str:
    return f"{where}.{key}" if where else key


_TOP = (
    "schema", "version", "made_by", "table", "show", "in_hand", "grasp_tolerance_m",
    "tolerances", "similarity", "insertion",
)  # fmt: skip


def load(path: str | Path) -> NoiseModel:
    """Read and check a noise-model file (docs/noise-model.md)."""
    return loads(read_text(path), str(path))


def loads(text: str, source: str = "noise model") -> NoiseModel:
    """Parse and check a model's text. NaN and Infinity parse as numbers here, so that the
    check below names the field that holds one."""
    check_nesting(text, source)

    def unique(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for key, value in pairs:
            if key in out:
                raise _error(key[:40], "appears twice in one object", source)
            out[key] = value
        return out

    try:
        data = json.loads(text, parse_constant=float, object_pairs_hook=unique)
    except json.JSONDecodeError as e:
        raise _error(None, f"invalid JSON at line {e.lineno}: {e.msg}", source) from None
    except (ValueError, RecursionError) as e:
        raise _error(None, f"invalid JSON: {e}", source) from None
    return from_dict(data, source)


def from_dict(x: Any, source: str) -> NoiseModel:
    r = _Reader(source)
    top = r.obj(x, "", None)
    if top.get("schema") != SCHEMA:
        raise r.fail("schema", f"must be {SCHEMA!r}", top.get("schema"))
    if top.get("version") != VERSION:
        raise r.fail("version", f"this tamp reads version {VERSION} only", top.get("version"))
    r.obj(top, "", _TOP)
    mb = r.obj(top["made_by"], "made_by", ("command", "seeds", "tamp_version", "world", "profile"))
    seeds = mb["seeds"]
    if not isinstance(seeds, list):
        raise r.fail("made_by.seeds", "must be a list of integers", seeds)
    made_by = Provenance(
        r.text(mb["command"], "made_by.command"),
        tuple(r.count(s, f"made_by.seeds[{i}]") for i, s in enumerate(seeds)),
        r.text(mb["tamp_version"], "made_by.tamp_version"),
        r.text(mb["world"], "made_by.world"),
        r.text(mb["profile"], "made_by.profile"),
    )

    def err(key: str, unit: str) -> ErrorModel:
        o = r.obj(top[key], key, (f"random_{unit}", f"floor_{unit}", "samples"))
        return ErrorModel(
            r.number(o[f"random_{unit}"], f"{key}.random_{unit}"),
            r.number(o[f"floor_{unit}"], f"{key}.floor_{unit}"),
            r.count(o["samples"], f"{key}.samples"),
        )

    tolerances = {}
    for s, t in r.obj(top["tolerances"], "tolerances", None).items():
        where = f"tolerances.{s}"
        r.shape(s, where)
        o = r.obj(t, where, ("position_m", "rotation_deg"))
        tolerances[s] = Tolerance(
            r.number(o["position_m"], f"{where}.position_m", positive=True),
            r.number(o["rotation_deg"], f"{where}.rotation_deg", positive=True),
        )
    if not tolerances:
        raise r.fail("tolerances", "must name at least one shape", {})
    sim = r.obj(top["similarity"], "similarity", ("fit", "rows"))
    f = r.obj(sim["fit"], "similarity.fit", ("true_mean", "slope", "sigma", "gap"))
    fit = SimilarityFit(
        r.number(f["true_mean"], "similarity.fit.true_mean", positive=True),
        r.number(f["slope"], "similarity.fit.slope"),
        r.number(f["sigma"], "similarity.fit.sigma", positive=True),
        r.number(f["gap"], "similarity.fit.gap"),
    )
    insertion = {}
    for s, c in r.obj(top["insertion"], "insertion", None).items():
        where = f"insertion.{s}"
        r.shape(s, where)
        o = r.obj(c, where, ("trials", "fits"))
        insertion[s] = InsertionCounts(
            r.count(o["trials"], f"{where}.trials"), r.count(o["fits"], f"{where}.fits")
        )
    return NoiseModel(
        made_by=made_by,
        table=err("table", "m"),
        show=err("show", "deg"),
        in_hand=err("in_hand", "m"),
        grasp_tolerance_m=r.number(top["grasp_tolerance_m"], "grasp_tolerance_m", positive=True),
        tolerances=tolerances,
        fit=fit,
        rows=_rows(r, sim["rows"]),
        insertion=insertion,
    )


def _rows(r: _Reader, x: Any) -> dict[str, dict[str, dict[str, PairStats]]]:
    views = r.obj(x, "similarity.rows", VIEWS)
    out: dict[str, dict[str, dict[str, PairStats]]] = {}
    for view in VIEWS:
        base = f"similarity.rows.{view}"
        out[view] = {}
        for t, row in r.obj(views[view], base, None).items():
            where = f"{base}.{r.shape(t, f'{base}.{t}')}"
            colour = get_shape(t).colour
            out[view][t] = {}
            for c, v in r.obj(row, where, None).items():
                w = f"{where}.{r.shape(c, f'{where}.{c}')}"
                if get_shape(c).colour != colour:
                    raise r.fail(w, f"a {c} template is not {colour} like a {t}", c)
                o = r.obj(v, w, ("mean", "std", "count"))
                mean = r.number(o["mean"], f"{w}.mean")
                if mean > 1.0:
                    raise r.fail(f"{w}.mean", "a similarity lies in [0, 1]", o["mean"])
                out[view][t][c] = PairStats(
                    mean, r.number(o["std"], f"{w}.std"), r.count(o["count"], f"{w}.count")
                )
    return out
