"""The instance-independent poses, computed once per set of models and cached on disk.

Entries: ``show`` (the picker's SHOW pose, holding a piece, the catcher neutral);
``cavity/<shape>`` (the catcher presenting that cavity, the picker neutral and holding a
piece); ``insert`` and ``pre_insert`` (picker postures reaching the insertion point with the
approach axis along the cavity normal, in both wrist branches: seeds for every cavity and
roll); ``grid/grasp`` and ``grid/pre_grasp`` (top-down postures over the table region, seeds
for the grasp IK). Building them all takes a few seconds; loading them, milliseconds.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tamp.arrays import Array, vec
from tamp.domain.shapes import PIECE_HEIGHT
from tamp.motion import poses
from tamp.motion.cache import PoseCache, cache_key
from tamp.motion.ik import FrameGoal, IkSolver
from tamp.motion.model import ArmModel
from tamp.motion.station_geometry import StationGeometry
from tamp.motion.types import Arm, MotionState
from tamp.sim import station as st

RESTARTS = 16
"""Random initial guesses per cached pose (the most comfortable solution is kept)."""


def flip_wrist(q: Array) -> Array:
    """The other wrist branch with (nearly) the same link-7 pose: q5 + pi, -q6, q7 + pi
    (wrapped into the limits where possible); a seed for IK, not an exact identity."""
    out = q.copy()
    out[4] = q[4] + math.pi if q[4] + math.pi <= 1.3 else q[4] - math.pi
    out[5] = -q[5]
    out[6] = q[6] + math.pi if q[6] + math.pi <= 3.0 else q[6] - math.pi
    return out


@dataclass(frozen=True)
class PoseLibrary:
    """The cached entries, typed."""

    show: Array
    cavity: dict[str, Array]
    insert: list[Array]
    pre_insert: list[Array]
    grid_grasp: list[list[list[float] | None]]
    grid_pre_grasp: list[list[list[float] | None]]
    key: str
    built_s: float
    """Seconds it took to build (0 when loaded from disk)."""

    @staticmethod
    def key_for() -> str:
        return cache_key(poses.cache_constants())

    @classmethod
    def load_or_build(
        cls,
        models: dict[Arm, ArmModel],
        solvers: dict[Arm, IkSolver],
        geometry: StationGeometry,
        directory: Path | None,
    ) -> PoseLibrary:
        key = cls.key_for()
        if directory is not None:
            cache = PoseCache.load(directory, key)
            lib = cls._from_entries(cache.entries, key)
            if lib is not None:
                return lib
        start = time.perf_counter()
        entries = build_entries(models, solvers, geometry)
        lib = cls._from_entries(entries, key, time.perf_counter() - start)
        assert lib is not None
        if directory is not None:
            PoseCache(key, entries).save(directory)
        return lib

    @classmethod
    def _from_entries(
        cls, entries: dict[str, Any], key: str, built_s: float = 0.0
    ) -> PoseLibrary | None:
        try:
            return cls(
                show=np.array(entries["show"], float),
                cavity={s: np.array(entries[f"cavity/{s}"], float) for s in poses.cavity_ids()},
                insert=[np.array(q, float) for q in entries["insert"]],
                pre_insert=[np.array(q, float) for q in entries["pre_insert"]],
                grid_grasp=entries["grid/grasp"],
                grid_pre_grasp=entries["grid/pre_grasp"],
                key=key,
                built_s=built_s,
            )
        except (KeyError, TypeError, ValueError):
            return None


def _rounded(q: Array) -> list[float]:
    return [round(float(v), 9) for v in q]


def comfort(model: ArmModel, q: Array) -> float:
    """The smallest distance of a joint from its limits, as a fraction of its range."""
    return float(np.min(np.minimum(q - model.lower, model.upper - q) / (model.upper - model.lower)))


def facing(q: Array) -> bool:
    """Joints 1 and 2 inside ``poses.FACING``: the arm faces the table and leans towards it
    (no shoulder turned away, reaching back over its own base)."""
    return all(lo <= q[j] <= hi for j, (lo, hi) in enumerate(poses.FACING))


def most_comfortable(
    solver: IkSolver,
    goal: FrameGoal,
    seeds: list[Array],
    rng: np.random.Generator,
    restarts: int = RESTARTS,
) -> Array | None:
    """Of the collision-free solutions from ``seeds`` and ``restarts`` random guesses (each
    its own nominal posture) that face the table, the one farthest from every joint limit."""
    model = solver.model
    guesses = [*seeds, *(rng.uniform(model.lower, model.upper) for _ in range(restarts))]
    best: tuple[float, Array] | None = None
    for guess in guesses:
        q = solver.solve_once(goal, guess, guess, collision=False, precise=True)
        if q is None or not facing(q) or model.clearance(q) < 0.0:
            continue
        c = comfort(model, q)
        if best is None or c > best[0]:
            best = (c, q)
    return None if best is None else best[1]


def build_entries(
    models: dict[Arm, ArmModel], solvers: dict[Arm, IkSolver], geometry: StationGeometry
) -> dict[str, Any]:
    """Solve every cached pose (a failure here is a model error: RuntimeError)."""
    rng = np.random.default_rng(7)
    picker, catcher = models[Arm.PICKER], models[Arm.CATCHER]
    neutral = MotionState(picker=st.NEUTRAL_PICKER, catcher=st.NEUTRAL_CATCHER)
    holding = poses.state_with_generic_held(neutral)
    entries: dict[str, Any] = {}
    pick, catch = solvers[Arm.PICKER], solvers[Arm.CATCHER]

    picker.set_state(holding)
    q_show = most_comfortable(pick, poses.show_goal(picker, geometry), [], rng)
    if q_show is None:
        raise RuntimeError("no SHOW pose: the picker cannot hold a piece in front of the camera")
    entries["show"] = _rounded(q_show)

    catcher.set_state(holding)
    for shape in poses.cavity_ids():
        q = most_comfortable(catch, poses.cavity_goal(catcher, shape), [], rng)
        if q is None:
            raise RuntimeError(f"no catcher pose presenting cavity {shape!r}")
        entries[f"cavity/{shape}"] = _rounded(q)

    picker.set_state(neutral)
    assert picker.tcp is not None
    n = vec(st.INSERTION_NORMAL_W)

    def goal(extra: float) -> FrameGoal:
        p = vec(st.INSERTION_POINT_W) + n * (poses.INSERT_STANDOFF + extra + PIECE_HEIGHT / 2)
        assert picker.tcp is not None
        return FrameGoal(picker.tcp, p, z_W=-n)

    q_insert = most_comfortable(pick, goal(0.0), [], rng)
    if q_insert is None:
        raise RuntimeError("the picker cannot reach the insertion point")
    inserts: list[Array] = []
    pre_inserts: list[Array] = []
    for seed in (q_insert, flip_wrist(q_insert)):
        q = pick.solve_once(goal(0.0), seed, seed, collision=False, precise=True)
        if q is None or any(abs(q[6] - other[6]) < 1.0 for other in inserts):
            continue
        pre = pick.solve_once(goal(poses.PRE_INSERT_DISTANCE), q, q, collision=False, precise=True)
        if pre is None:
            continue
        inserts.append(q)
        pre_inserts.append(pre)
    if not inserts:
        raise RuntimeError("the picker cannot reach the pre-insertion point")
    entries["insert"] = [_rounded(q) for q in inserts]
    entries["pre_insert"] = [_rounded(q) for q in pre_inserts]

    entries["grid/grasp"] = poses.solve_grid(picker, pick, 0.0)
    entries["grid/pre_grasp"] = poses.solve_grid(picker, pick, poses.PRE_GRASP_HEIGHT)
    return entries
