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

import yaml

from tamp.domain.bounds import RANGES
from tamp.domain.generate import generate
from tamp.domain.instance import COLOURS, Instance
from tamp.domain.params import DEFAULT_NOISE, FeedbackGuess, Params
from tamp.domain.shapes import SHAPES, shapes_of_colour
from tamp.errors import TampError, one_line
from tamp.io import InputError, check_nesting, read_text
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


class _StrictLoader(yaml.SafeLoader):
    """PyYAML's safe loader, refusing a key given twice in one mapping."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)  # type: ignore[no-untyped-call]
            try:
                twice = key in seen
            except TypeError:  # an unhashable key; the base class says so
                break
            if twice:
                raise yaml.constructor.ConstructorError(
                    None, None, f"key {key!r:.40} appears twice", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep)


class SuiteError(TampError):
    """A benchmark suite or its options are bad; the message names file, key and value."""

    def __init__(self, source: str, key: str, message: str) -> None:
        self.source = source
        self.key = key
        super().__init__(f"{one_line(source)}: key '{one_line(key)}': {one_line(message)}")


@dataclass(frozen=True)
class Point:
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
    def generated(cls, pieces: int, seed: int) -> Point:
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
    points: tuple[Point, ...]
    planners: tuple[str, ...]
    encodings: tuple[Encoding, ...]
    timeout: float
    memory_mb: int | None


# ----------------------------------------------------------------------------- loading


def load_suite(path: str | Path) -> Suite:
    """Read and check a suite file; any problem is a ``SuiteError`` naming file and key."""
    source = str(path)
    try:  # a regular file, bounded in size and flow nesting, strict UTF-8
        text = read_text(path, MAX_SUITE_BYTES)
        check_nesting(text, source)
    except InputError as e:
        raise SuiteError(source, "<file>", str(e).split(": ", 1)[1]) from None
    try:
        data = yaml.load(text, Loader=_StrictLoader)  # a SafeLoader: no tags run code
    except yaml.YAMLError as e:
        raise SuiteError(source, "<file>", f"invalid YAML: {e}".replace("\n", " ")) from None
    except (RecursionError, ValueError) as e:  # block nesting too deep, an absurd literal
        why = "nested too deep" if isinstance(e, RecursionError) else str(e)
        raise SuiteError(source, "<file>", f"invalid YAML: {why}") from None
    return parse_suite(data, source)


def parse_suite(data: Any, source: str = "<suite>") -> Suite:
    if not isinstance(data, Mapping):
        raise SuiteError(source, "<file>", f"must be a mapping of keys, got {_show(data)}")
    _no_unknown(data, _TOP_KEYS, "", source)
    grid = data.get("grid")
    if not isinstance(grid, Mapping):
        raise SuiteError(source, "grid", f"must be a mapping of axes, got {_show(grid)}")
    _no_unknown(grid, _GRID_KEYS, "grid.", source)
    for required in ("pieces", "seeds"):
        if required not in grid:
            raise SuiteError(source, f"grid.{required}", "is required")

    sizes = [len(_expand(grid.get(key, [None]), f"grid.{key}", source)) for key in _GRID_KEYS]
    if math.prod(sizes) > MAX_POINTS:  # counted before a single point is made
        raise SuiteError(source, "grid", f"has {math.prod(sizes)} points, more than {MAX_POINTS}")

    def axis(key: str, parse: Callable[[Any, str], Any], default: Any) -> list[Any]:
        where = f"grid.{key}"
        raw = grid.get(key, [default])
        values = _expand(raw, where, source)
        if not values:
            raise SuiteError(source, where, "must list at least one value")
        out = [parse(v, where) for v in values]
        if len(set(out)) != len(out):
            raise SuiteError(source, where, f"lists a value twice: {_show(raw)}")
        return out

    def check(test: Callable[[float], bool], rule: str) -> Callable[[Any, str], float]:
        def parse(v: Any, where: str) -> float:
            x = _number(v, where, source)
            if not test(x):
                raise SuiteError(source, where, f"{rule}, got {_show(v)}")
            return x

        return parse

    def int_in(lo: int, hi: int | None) -> Callable[[Any, str], int]:
        def parse(v: Any, where: str) -> int:
            if isinstance(v, bool) or not isinstance(v, int):
                raise SuiteError(source, where, f"must be an integer, got {_show(v)}")
            if v < lo or (hi is not None and v > hi):
                bound = f"in {lo}..{hi}" if hi is not None else f">= {lo}"
                raise SuiteError(source, where, f"must be {bound}, got {v}")
            return v

        return parse

    def guess(v: Any, where: str) -> FeedbackGuess:
        if v == "ml":
            return "ml"
        if v == "any":
            return "any"
        raise SuiteError(source, where, f"must be 'ml' or 'any', got {_show(v)}")

    pieces = axis("pieces", int_in(1, len(SHAPES)), None)
    colours = axis("colours", lambda v, w: _colours(v, w, source), "all")
    noise = axis("noise", check(lambda x: 0 <= x <= 1, "must lie in [0, 1]"), DEFAULT_NOISE)
    zeta = axis("zeta", check(lambda x: 0 <= x <= 1, "must lie in [0, 1]"), _DEFAULTS.zeta)
    b_min = axis("b_min", check(lambda x: 0 <= x <= 1, "must lie in [0, 1]"), _DEFAULTS.b_min)
    rho_lo, rho_hi, _ = RANGES["rho"]
    rho = axis(
        "rho", check(lambda x: rho_lo <= x <= rho_hi, f"must lie in [{rho_lo:g}, {rho_hi:g}]"),
        _DEFAULTS.rho,
    )  # fmt: skip
    fb = axis("feedback_guess", guess, _DEFAULTS.feedback_guess)
    seeds = axis("seeds", int_in(0, MAX_SEED), None)

    for n, cs in itertools.product(pieces, colours):
        room = _pool_size(cs)
        if n > room:
            raise SuiteError(
                source,
                "grid.pieces",
                f"{n} pieces do not fit colours {','.join(cs) or 'all'} "
                f"({room} shapes); lower grid.pieces or widen grid.colours",
            )
    points = tuple(
        Point(*combo)
        for combo in itertools.product(pieces, colours, noise, zeta, b_min, rho, fb, seeds)
    )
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


def check_planners(raw: Any, source: str, key: str) -> tuple[str, ...]:
    """A list (or comma-separated string) of registered planner names."""
    names = _names(raw, source, key)
    for name in names:
        if name not in PLANNERS:
            raise SuiteError(
                source, key, f"unknown planner {name!r} (choose from {', '.join(PLANNERS)})"
            )
    return names


def check_encodings(raw: Any, source: str, key: str) -> tuple[Encoding, ...]:
    names = _names(raw, source, key)
    if not names:
        raise SuiteError(source, key, "must list at least one encoding")
    out: list[Encoding] = []
    for name in names:
        match = [e for e in ENCODINGS if e == name]
        if not match:
            raise SuiteError(
                source, key, f"unknown encoding {name!r} (choose from {', '.join(ENCODINGS)})"
            )
        out.append(match[0])
    return tuple(out)


def check_timeout(value: Any, source: str, key: str) -> float:
    x = _number(value, key, source)
    if not MIN_TIMEOUT_S <= x <= MAX_TIMEOUT_S:
        raise SuiteError(
            source,
            key,
            f"must be seconds in [{MIN_TIMEOUT_S:g}, {MAX_TIMEOUT_S:g}], got {_show(value)}",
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
            source,
            key,
            f"must be an integer number of MB in {MIN_MEMORY_MB}..{MAX_MEMORY_MB}, "
            f"got {_show(value)}",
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
        raise SuiteError(source, key, f"must be a list of names, got {_show(raw)}")
    if len(set(raw)) != len(raw):
        raise SuiteError(source, key, f"lists a name twice: {_show(raw)}")
    return tuple(raw)


def _no_unknown(data: Mapping[Any, Any], allowed: Sequence[str], prefix: str, source: str) -> None:
    for key in data:
        if key not in allowed:
            raise SuiteError(
                source, f"{prefix}{key}", f"unknown key (allowed: {', '.join(allowed)})"
            )


def _expand(raw: Any, where: str, source: str) -> list[Any]:
    """A list stays a list, a scalar becomes one value, "a..b" an inclusive integer range."""
    if isinstance(raw, str) and (m := _RANGE.match(raw)):
        if max(len(m.group(1)), len(m.group(2))) > 20:
            raise SuiteError(source, where, f"range bounds too long: {_show(raw)}")
        lo, hi = int(m.group(1)), int(m.group(2))
        if lo > hi:
            raise SuiteError(source, where, f"empty range {raw!r}")
        if hi - lo + 1 > MAX_POINTS:  # checked before the range is expanded
            raise SuiteError(
                source, where, f"range {raw!r} has {hi - lo + 1} values, more than {MAX_POINTS}"
            )
        return list(range(lo, hi + 1))
    if isinstance(raw, list):
        return raw
    if isinstance(raw, Mapping) or raw is None:
        raise SuiteError(source, where, f"must be a value or a list of values, got {_show(raw)}")
    return [raw]


def _number(v: Any, where: str, source: str) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise SuiteError(source, where, f"must be a number, got {_show(v)}")
    try:
        x = float(v)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise SuiteError(source, where, f"must be a finite number, got {_show(v)}")
    return x


def _text(v: Any, where: str, source: str) -> str:
    if not isinstance(v, str):
        raise SuiteError(source, where, f"must be a string, got {_show(v)}")
    return v


def _colours(v: Any, where: str, source: str) -> tuple[str, ...]:
    """'all' -> (); 'red' or 'red,blue' or [red, blue] -> sorted colour names."""
    if v == "all":
        return ()
    items = [s.strip() for s in v.split(",")] if isinstance(v, str) else v
    if not isinstance(items, list) or not items or not all(isinstance(c, str) for c in items):
        raise SuiteError(
            source,
            where,
            f"each value must be 'all', a colour or a list of colours, got {_show(v)}",
        )
    for c in items:
        if c not in COLOURS:
            raise SuiteError(
                source, where, f"unknown colour {c!r} (choose from all, {', '.join(COLOURS)})"
            )
    return tuple(c for c in COLOURS if c in items)


def _pool_size(colours: tuple[str, ...]) -> int:
    if not colours:
        return len(SHAPES)
    return sum(len(shapes_of_colour(c)) for c in colours)


def _show(v: Any) -> str:
    text = repr(v)
    return text if len(text) <= 80 else text[:77] + "..."
