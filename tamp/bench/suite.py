"""Benchmark suites: a declarative grid of generated instances, read from a small YAML file.

A suite file looks like::

    name: smoke
    description: two sizes, two seeds
    grid:
      pieces: 1..2          # a list, a scalar or an inclusive range "a..b"
      colours: [all]        # each value: all, a colour, or a list / "a,b" of colours
      noise: [0.05]
      zeta: [0.5]
      b_min: [0.5]
      rho: [1.0]
      feedback_guess: [ml]
      seeds: [1, 2]
    planners: [fast-downward, pyperplan]   # defaults for --planners, --encodings,
    encodings: [classical, htn]            # --timeout and --memory
    timeout: 10
    memory_mb: 2048

Every instance of the Cartesian product of the grid is generated with
``tamp.domain.generate.generate``. Anything wrong with the file (an unknown key, a bad value,
an unknown planner) is one ``SuiteError`` naming the file, the key and the value,
raised before anything runs.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from tamp.domain.bounds import RANGES
from tamp.domain.generate import generate
from tamp.domain.instance import COLOURS, Instance
from tamp.domain.params import DEFAULT_NOISE, FeedbackGuess, Params
from tamp.domain.shapes import SHAPES, shapes_of_colour
from tamp.errors import InputError, SuiteError
from tamp.io import load_yaml
from tamp.planners.registry import ENCODINGS, PLANNERS, Encoding

DOMAIN = "shape-sorter"
_DEFAULTS = Params()
_TOP_KEYS = ("name", "description", "grid", "planners", "encodings", "timeout", "memory_mb")
_GRID_KEYS = ("pieces", "colours", "noise", "zeta", "b_min", "rho", "feedback_guess", "seeds")
MAX_POINTS = 100_000  # grid points of one suite (and values of one range)
MAX_SEED = 2**32 - 1  # numpy's seed range
MIN_TIMEOUT_S, MAX_TIMEOUT_S = 0.1, 7 * 24 * 3600.0
MIN_MEMORY_MB, MAX_MEMORY_MB = 64, 16 * 1024 * 1024
MAX_SUITE_BYTES = 1024 * 1024
_RANGE = re.compile(r"^\s*(-?\d+)\s*\.\.\s*(-?\d+)\s*$")


@dataclass(frozen=True)
class GridPoint:
    """One instance of the grid: the arguments of ``generate`` and the knobs of ``Params``."""

    pieces: int
    colours: tuple[str, ...]  # empty: all colours
    noise: float
    zeta: float
    b_min: float
    rho: float
    feedback_guess: FeedbackGuess
    seed: int

    @classmethod
    def generated(cls, pieces: int, seed: int) -> GridPoint:
        """The point of ``generate(pieces, seed)``: all colours, every knob at its default."""
        d = _DEFAULTS
        return cls(pieces, (), DEFAULT_NOISE, d.zeta, d.b_min, d.rho, d.feedback_guess, seed)

    @property
    def problem(self) -> str:
        """A stable name: the size, colours and seed, plus any knob off its default."""
        parts = [f"n{self.pieces:02d}", "-".join(self.colours) or "all"]
        for key, value, default in (
            ("noise", self.noise, DEFAULT_NOISE),
            ("zeta", self.zeta, _DEFAULTS.zeta),
            ("bmin", self.b_min, _DEFAULTS.b_min),
            ("rho", self.rho, _DEFAULTS.rho),
        ):
            if value != default:
                parts.append(f"{key}{value:g}")
        if self.feedback_guess != _DEFAULTS.feedback_guess:
            parts.append(f"fb-{self.feedback_guess}")
        parts.append(f"s{self.seed}")
        return "-".join(parts)

    def params(self) -> Params:
        return replace(
            _DEFAULTS,
            zeta=self.zeta,
            b_min=self.b_min,
            rho=self.rho,
            feedback_guess=self.feedback_guess,
        )

    def instance(self) -> Instance:
        return generate(
            self.pieces,
            self.seed,
            list(self.colours) or None,
            self.noise,
            self.params(),
            name=self.problem,
        )

    def to_json(self) -> dict[str, Any]:
        return {
            "pieces": self.pieces,
            "colours": ",".join(self.colours) or "all",
            "noise": self.noise,
            "zeta": self.zeta,
            "b_min": self.b_min,
            "rho": self.rho,
            "feedback_guess": self.feedback_guess,
            "seed": self.seed,
        }


@dataclass(frozen=True)
class Suite:
    """A parsed suite: its grid points and its default run options."""

    source: str
    name: str
    description: str
    points: tuple[GridPoint, ...]
    planners: tuple[str, ...]
    encodings: tuple[Encoding, ...]
    timeout: float
    memory_mb: int | None


# ----------------------------------------------------------------------------- loading


def load_suite(path: str | Path) -> Suite:
    """Read and check a suite file; any problem is a ``SuiteError`` naming file and key."""
    source = str(path)
    try:  # a regular file, bounded in size, nesting and aliases, strict UTF-8 and YAML
        data = load_yaml(path, MAX_SUITE_BYTES)
    except InputError as e:
        raise SuiteError("<file>", e.detail, source) from None
    return parse_suite(data, source)


def parse_suite(data: Any, source: str = "<suite>") -> Suite:
    """Check suite data (parsed YAML) in phases: the keys, the grid's axes (counted before
    any is expanded), that every size fits its colours; then the points and the options."""
    grid = _grid(data, source)
    pieces, colours, *knobs, seeds = _axes(grid, source)
    _check_fit(pieces, colours, source)
    points = tuple(GridPoint(*combo) for combo in itertools.product(pieces, colours, *knobs, seeds))
    return Suite(
        source=source,
        name=_text(data.get("name", Path(source).stem), "name", source),
        description=_text(data.get("description", ""), "description", source),
        points=points,
        planners=check_planners(data.get("planners", []), source, "planners"),
        encodings=check_encodings(data.get("encodings", ["classical", "htn"]), source, "encodings"),
        timeout=_timeout(data.get("timeout", 60.0), source),
        memory_mb=_memory(data.get("memory_mb"), source),
    )


def _grid(data: Any, source: str) -> Mapping[str, Any]:
    """The top level and the grid's keys: known, and the required axes present."""
    if not isinstance(data, Mapping):
        raise SuiteError("<file>", f"must be a mapping of keys, got {_show(data)}", source)
    _no_unknown(data, _TOP_KEYS, "", source)
    grid = data.get("grid")
    if not isinstance(grid, Mapping):
        raise SuiteError("grid", f"must be a mapping of axes, got {_show(grid)}", source)
    _no_unknown(grid, _GRID_KEYS, "grid.", source)
    for required in ("pieces", "seeds"):
        if required not in grid:
            raise SuiteError(f"grid.{required}", "is required", source)
    sizes = [len(_expand(grid.get(key, [None]), f"grid.{key}", source)) for key in _GRID_KEYS]
    if math.prod(sizes) > MAX_POINTS:  # counted before a single point is made
        raise SuiteError("grid", f"has {math.prod(sizes)} points, more than {MAX_POINTS}", source)
    return grid


_Parse = Callable[[Any, str, str], Any]
"""An axis value's check: (value, key, source) -> the value as the GridPoint holds it."""


def _axes(grid: Mapping[str, Any], source: str) -> list[list[Any]]:
    """Every axis of the grid, checked, in the order of ``GridPoint``'s fields."""
    unit = _bounded(lambda x: 0 <= x <= 1, "must lie in [0, 1]")
    rho_lo, rho_hi, _ = RANGES["rho"]
    rho = _bounded(lambda x: rho_lo <= x <= rho_hi, f"must lie in [{rho_lo:g}, {rho_hi:g}]")
    parsers: dict[str, tuple[_Parse, Any]] = {
        "pieces": (_int_in(1, len(SHAPES)), None),
        "colours": (_colours, "all"),
        "noise": (unit, DEFAULT_NOISE),
        "zeta": (unit, _DEFAULTS.zeta),
        "b_min": (unit, _DEFAULTS.b_min),
        "rho": (rho, _DEFAULTS.rho),
        "feedback_guess": (_guess, _DEFAULTS.feedback_guess),
        "seeds": (_int_in(0, MAX_SEED), None),
    }
    return [_axis(grid, key, *parsers[key], source) for key in _GRID_KEYS]


def _axis(grid: Mapping[str, Any], key: str, parse: _Parse, default: Any, source: str) -> list[Any]:
    where = f"grid.{key}"
    raw = grid.get(key, [default])
    values = _expand(raw, where, source)
    if not values:
        raise SuiteError(where, "must list at least one value", source)
    out = [parse(v, where, source) for v in values]
    if len(set(out)) != len(out):
        raise SuiteError(where, f"lists a value twice: {_show(raw)}", source)
    return out


def _bounded(test: Callable[[float], bool], rule: str) -> _Parse:
    def parse(v: Any, where: str, source: str) -> float:
        x = _number(v, where, source)
        if not test(x):
            raise SuiteError(where, f"{rule}, got {_show(v)}", source)
        return x

    return parse


def _int_in(lo: int, hi: int) -> _Parse:
    def parse(v: Any, where: str, source: str) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            raise SuiteError(where, f"must be an integer, got {_show(v)}", source)
        if not lo <= v <= hi:
            raise SuiteError(where, f"must be in {lo}..{hi}, got {v}", source)
        return v

    return parse


def _guess(v: Any, where: str, source: str) -> FeedbackGuess:
    if v == "ml":
        return "ml"
    if v == "any":
        return "any"
    raise SuiteError(where, f"must be 'ml' or 'any', got {_show(v)}", source)


def _check_fit(pieces: list[int], colours: list[tuple[str, ...]], source: str) -> None:
    """Every size fits every colour set: n pieces need n shapes of those colours."""
    for n, cs in itertools.product(pieces, colours):
        room = _pool_size(cs)
        if n > room:
            raise SuiteError(
                "grid.pieces",
                f"{n} pieces do not fit colours {','.join(cs) or 'all'} "
                f"({room} shapes); lower grid.pieces or widen grid.colours",
                source,
            )


def check_planners(raw: Any, source: str, key: str) -> tuple[str, ...]:
    """A list (or comma-separated string) of registered planner names."""
    names = _names(raw, source, key)
    for name in names:
        if name not in PLANNERS:
            raise SuiteError(
                key, f"unknown planner {name!r} (choose from {', '.join(PLANNERS)})", source
            )
    return names


def check_encodings(raw: Any, source: str, key: str) -> tuple[Encoding, ...]:
    names = _names(raw, source, key)
    if not names:
        raise SuiteError(key, "must list at least one encoding", source)
    out: list[Encoding] = []
    for name in names:
        match = [e for e in ENCODINGS if e == name]
        if not match:
            raise SuiteError(
                key, f"unknown encoding {name!r} (choose from {', '.join(ENCODINGS)})", source
            )
        out.append(match[0])
    return tuple(out)


def check_timeout(value: Any, source: str, key: str) -> float:
    x = _number(value, key, source)
    if not MIN_TIMEOUT_S <= x <= MAX_TIMEOUT_S:
        raise SuiteError(
            key,
            f"must be seconds in [{MIN_TIMEOUT_S:g}, {MAX_TIMEOUT_S:g}], got {_show(value)}",
            source,
        )
    return x


def check_memory(value: Any, source: str, key: str) -> int | None:
    if value is None:
        return None
    if (
        isinstance(value, bool)
        or not isinstance(value, int)
        or not MIN_MEMORY_MB <= value <= MAX_MEMORY_MB
    ):
        raise SuiteError(
            key,
            f"must be an integer number of MB in {MIN_MEMORY_MB}..{MAX_MEMORY_MB}, "
            f"got {_show(value)}",
            source,
        )
    return value


# ----------------------------------------------------------------------------- helpers


def _timeout(value: Any, source: str) -> float:
    return check_timeout(value, source, "timeout")


def _memory(value: Any, source: str) -> int | None:
    return check_memory(value, source, "memory_mb")


def _names(raw: Any, source: str, key: str) -> tuple[str, ...]:
    if isinstance(raw, str):
        raw = [s.strip() for s in raw.split(",") if s.strip()]
    if not isinstance(raw, list) or not all(isinstance(s, str) for s in raw):
        raise SuiteError(key, f"must be a list of names, got {_show(raw)}", source)
    if len(set(raw)) != len(raw):
        raise SuiteError(key, f"lists a name twice: {_show(raw)}", source)
    return tuple(raw)


def _no_unknown(data: Mapping[Any, Any], allowed: Sequence[str], prefix: str, source: str) -> None:
    for key in data:
        if key not in allowed:
            raise SuiteError(
                f"{prefix}{key}", f"unknown key (allowed: {', '.join(allowed)})", source
            )


def _expand(raw: Any, where: str, source: str) -> list[Any]:
    """A list stays a list, a scalar becomes one value, "a..b" an inclusive integer range."""
    if isinstance(raw, str) and (m := _RANGE.match(raw)):
        if max(len(m.group(1)), len(m.group(2))) > 20:
            raise SuiteError(where, f"range bounds too long: {_show(raw)}", source)
        lo, hi = int(m.group(1)), int(m.group(2))
        if lo > hi:
            raise SuiteError(where, f"empty range {raw!r}", source)
        if hi - lo + 1 > MAX_POINTS:  # checked before the range is expanded
            raise SuiteError(
                where, f"range {raw!r} has {hi - lo + 1} values, more than {MAX_POINTS}", source
            )
        return list(range(lo, hi + 1))
    if isinstance(raw, list):
        return raw
    if isinstance(raw, Mapping) or raw is None:
        raise SuiteError(where, f"must be a value or a list of values, got {_show(raw)}", source)
    return [raw]


def _number(v: Any, where: str, source: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise SuiteError(where, f"must be a number, got {_show(v)}", source)
    try:
        x = float(v)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise SuiteError(where, f"must be a finite number, got {_show(v)}", source)
    return x


def _text(v: Any, where: str, source: str) -> str:
    if not isinstance(v, str):
        raise SuiteError(where, f"must be a string, got {_show(v)}", source)
    return v


def _colours(v: Any, where: str, source: str) -> tuple[str, ...]:
    """'all' -> (); 'red' or 'red,blue' or [red, blue] -> sorted colour names."""
    if v == "all":
        return ()
    items = [s.strip() for s in v.split(",")] if isinstance(v, str) else v
    if not isinstance(items, list) or not items or not all(isinstance(c, str) for c in items):
        raise SuiteError(
            where,
            f"each value must be 'all', a colour or a list of colours, got {_show(v)}",
            source,
        )
    for c in items:
        if c not in COLOURS:
            raise SuiteError(
                where, f"unknown colour {c!r} (choose from all, {', '.join(COLOURS)})", source
            )
    return tuple(c for c in COLOURS if c in items)


def _pool_size(colours: tuple[str, ...]) -> int:
    if not colours:
        return len(SHAPES)
    return sum(len(shapes_of_colour(c)) for c in colours)


def _show(v: Any) -> str:
    text = repr(v)
    return text if len(text) <= 80 else text[:77] + "..."
