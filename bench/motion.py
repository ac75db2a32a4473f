"""Benchmark of the motion layer: seeded random grasp-and-insert cycles.

    python bench/motion.py [--cycles 100] [-o bench/results/motion.md]

Cycle i places the pieces of ``generate(4, seed=i)`` (the instance generator's table region,
random rotations) and moves the first of them into its cavity: picker PRE_GRASP, GRASP,
(close the fingers) LIFT, SHOW, NEUTRAL; catcher CAVITY; picker PRE_INSERT, INSERT, (open
them) RETREAT, NEUTRAL; catcher NEUTRAL. One MotionPlanner serves all cycles (its poses
cached). Per motion: whether IK and the trajectory succeeded, their times (wall clock,
this machine), the method, the returned duration and Toppra's time-optimal duration of the
same path on a fine grid (FINE_GRID_POINTS), whose ratio is the executed-vs-optimal figure.

The cycles rarely need more than the straight joint-space line, so a second, seeded suite
measures the optimiser: DETOURS cases where the catcher reaches across the table between
two picker postures over it (drawn at random, kept when the straight line between them
collides and both ends are clear), each planned as a JOINTS motion.

Writes the summary and per-cycle and per-detour tables (the deterministic part a test
reruns) to bench/results/motion.md and a plot of the times to bench/results/motion.png.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from collections import Counter
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from tamp.bench.machine import machine_line
from tamp.domain.generate import generate
from tamp.motion import poses
from tamp.motion.collision import check_path
from tamp.motion.cycle import after, cycle_steps
from tamp.motion.ik import FrameGoal
from tamp.motion.planner import MotionPlanner
from tamp.motion.retime import FINE_GRID_POINTS, GRID_POINTS, RetimeError, retime
from tamp.motion.trajectory import line_function
from tamp.motion.types import Arm, Method, MotionError, MotionState, PoseKind, TablePiece, Target
from tamp.sim import station as st
from tamp.sim.models import offline_environment

PIECES = 4
DETOURS = 30
IK_KINDS = frozenset(
    {
        PoseKind.PRE_GRASP,
        PoseKind.GRASP,
        PoseKind.LIFT,
        PoseKind.RETREAT,
        PoseKind.PRE_INSERT,
        PoseKind.INSERT,
        PoseKind.SHOW,
        PoseKind.CAVITY,
    }
)
"""Targets resolved by IK on the current state (the others are fixed configurations)."""


@dataclass(frozen=True)
class Row:
    cycle: int
    step: int
    arm: str
    target: str
    kind: PoseKind
    ok: bool
    failure: str | None
    ik_s: float
    plan_s: float
    method: str | None
    tries: int
    duration: float
    optimal: float
    """Toppra on the fine grid: the time-optimal duration of the returned path."""
    clearance: float


def fine_optimum(model: Any, path: Any) -> float:
    """Toppra's time-optimal duration on the fine grid (NaN if it fails on every grid)."""
    try:
        return retime(model, path, fine=True).optimal_duration
    except RetimeError:
        return float("nan")


def cycle_state(i: int) -> tuple[MotionState, TablePiece]:
    truth = generate(PIECES, seed=i).truth
    assert truth is not None
    pieces = tuple(
        TablePiece(b.blob, b.position[0], b.position[1], b.rotation_deg, b.shape)
        for b in truth.blobs
    )
    state = MotionState(st.NEUTRAL_PICKER, st.NEUTRAL_CATCHER, pieces)
    return state, pieces[0]


def run_cycle(planner: MotionPlanner, i: int) -> list[Row]:
    state, piece = cycle_state(i)
    shape = piece.shape
    assert shape is not None
    rows: list[Row] = []
    steps = cycle_steps(piece.label, shape)
    for k, (arm, target) in enumerate(steps):
        start = time.perf_counter()
        try:
            motion = planner.plan_motion(state, arm, target)
        except MotionError as e:
            elapsed = time.perf_counter() - start
            rows.append(Row(i, k, arm.value, str(target), target.kind, False, e.failure.value,
                            elapsed, 0.0, None, 0, 0.0, 0.0, 0.0))  # fmt: skip
            break  # the rest of the cycle starts from a state that was never reached
        model = planner.models[arm]
        fine = (
            fine_optimum(model, motion.path)
            if motion.method is not Method.STATIONARY
            else motion.duration
        )
        rows.append(
            Row(i, k, arm.value, str(target), target.kind, True, None, motion.ik_time,
                motion.plan_time, motion.method.value, motion.tries, motion.duration, fine,
                motion.checks.min_clearance)
        )  # fmt: skip
        state = after(planner, state, motion)
    return rows


@dataclass(frozen=True)
class Detour:
    case: int
    ok: bool
    failure: str | None
    plan_s: float
    method: str | None
    tries: int
    duration: float
    optimal: float
    straight_clearance: float
    """How deep (m, negative) the straight line goes into the catcher."""


def detour_cases(planner: MotionPlanner, n: int) -> list[tuple[MotionState, tuple[float, ...]]]:
    """n (start state, goal joints) pairs whose straight line collides (seeded search)."""
    model = planner.models[Arm.PICKER]
    solver = planner.solvers[Arm.PICKER]
    rng = np.random.default_rng(12)
    nominal = np.array(poses.TABLE_POSTURE)
    down = np.array([0.0, 0.0, -1.0])
    out: list[tuple[MotionState, tuple[float, ...]]] = []
    while len(out) < n:
        catcher = np.round([rng.uniform(-0.6, 0.6), rng.uniform(0.6, 1.4), rng.uniform(-1, 1),
                            rng.uniform(0.3, 1.8), 0.0, 0.0, 0.0], 3)  # fmt: skip
        state = MotionState(st.NEUTRAL_PICKER, tuple(catcher))  # type: ignore[arg-type]
        model.set_state(state)
        ends = []
        for _ in range(2):
            p = np.array([rng.uniform(0.55, 0.9), rng.uniform(-0.3, 0.55),
                          0.74 + rng.uniform(0.05, 0.3)])  # fmt: skip
            assert model.tcp is not None
            q = solver.solve_once(FrameGoal(model.tcp, p, z_W=down), nominal, nominal, False)
            if q is None or model.clearance(np.round(q, 3)) < 0.005:
                break
            ends.append(np.round(q, 3))
        if len(ends) < 2 or check_path(model, line_function(ends[0], ends[1])).ok:
            continue
        out.append((replace(state, picker=tuple(ends[0])), tuple(ends[1])))  # type: ignore[arg-type]
    return out


def run_detours(planner: MotionPlanner, n: int) -> list[Detour]:
    rows = []
    model = planner.models[Arm.PICKER]
    for k, (state, goal) in enumerate(detour_cases(planner, n)):
        model.set_state(state)
        depth = check_path(
            model, line_function(np.array(state.picker), np.array(goal))
        ).min_clearance
        start = time.perf_counter()
        try:
            motion = planner.plan_motion(state, Arm.PICKER, Target.joints(goal))
        except MotionError as e:
            rows.append(Detour(k, False, e.failure.value, time.perf_counter() - start, None, 0,
                               0.0, 0.0, depth))  # fmt: skip
            continue
        fine = fine_optimum(model, motion.path)
        rows.append(Detour(k, True, None, motion.plan_time, motion.method.value, motion.tries,
                           motion.duration, fine, depth))  # fmt: skip
    return rows


def percentile(xs: list[float], p: float) -> float:
    return float(np.percentile(xs, p)) if xs else float("nan")


def stats(xs: list[float], scale: float = 1.0, digits: int = 1) -> str:
    if not xs:
        return "- | - | -"
    ys = [x * scale for x in xs]
    return f"{statistics.median(ys):.{digits}f} | {percentile(ys, 90):.{digits}f} | {max(ys):.{digits}f}"


def report(
    rows: list[Row],
    detours: list[Detour],
    cycles: int,
    wall: float,
    build_s: float,
    loaded_s: float,
) -> str:
    ok = [r for r in rows if r.ok]
    cycles_ok = sum(1 for c in range(cycles) if sum(r.ok for r in rows if r.cycle == c) == 11)
    ik_rows = [r for r in rows if r.kind in IK_KINDS]
    ik_ok = [r for r in ik_rows if r.ok]
    ik_failed = [
        r for r in ik_rows if not r.ok and r.failure in ("unreachable", "goal_in_collision")
    ]
    traj_rows = [r for r in rows if r.ok or r.failure in ("optimisation_failed", "timeout")]
    traj_ok = [r for r in traj_rows if r.ok]
    moving = [r for r in ok if r.method != Method.STATIONARY.value and r.optimal == r.optimal]
    ratios = [r.duration / r.optimal for r in moving]
    methods = Counter(r.method for r in ok)
    lines = [
        "# Motion benchmark: grasp-and-insert cycles",
        "",
        "Regenerate with `python bench/motion.py` (seeded: cycle i places the pieces of",
        f"`generate({PIECES}, seed=i)` and moves the first one into its cavity, 11 motions).",
        f"Machine: {machine_line()}.",
        "",
        f"- cycles: {cycles}, completed: {cycles_ok} ({100 * cycles_ok / cycles:.0f} %);"
        f" motions planned: {len(ok)} of {len(rows)} attempted",
        f"- planner start-up: {loaded_s:.2f} s"
        + (
            f" (of which {build_s:.1f} s building the cached poses)"
            if build_s
            else " (poses from the cache)"
        )
        + f"; whole run {wall:.0f} s",
        "",
        "## Success rates and times",
        "",
        "| stage | success | median | p90 | max |",
        "|---|---|---|---|---|",
        f"| IK (goal pose on the current state), ms | {len(ik_ok)}/{len(ik_ok) + len(ik_failed)}"
        f" | {stats([r.ik_s for r in ik_ok], 1000)} |",
        f"| trajectory (path search + fine check + Toppra), ms | {len(traj_ok)}/{len(traj_rows)}"
        f" | {stats([r.plan_s for r in traj_ok], 1000)} |",
    ]
    for method in (Method.STRAIGHT, Method.KTO, Method.SAMPLED):
        sel = [r.plan_s for r in ok if r.method == method.value]
        if sel:
            lines.append(
                f"| trajectory, {method.value} only, ms | {len(sel)} | {stats(sel, 1000)} |"
            )
    lines += [
        "",
        "IK time by target (ms):",
        "",
        "| target | n | median | p90 | max |",
        "|---|---|---|---|---|",
    ]
    for kind in sorted(IK_KINDS, key=lambda k: list(PoseKind).index(k)):
        sel = [r.ik_s for r in ik_ok if r.kind is kind]
        if sel:
            lines.append(f"| {kind.value} | {len(sel)} | {stats(sel, 1000)} |")
    lines += [
        "",
        "## Durations",
        "",
        f"Returned duration over Toppra's time-optimal duration of the same path on a"
        f" {FINE_GRID_POINTS}-point grid (the planner retimes on {GRID_POINTS} points and"
        " slows down uniformly where a dense check finds a limit exceeded):",
        "",
        "| motions | median | p90 | max | within 1.1 |",
        "|---|---|---|---|---|",
        f"| {len(ratios)} | {stats(ratios, 1, 4)} | {sum(x <= 1.1 for x in ratios)} |",
        "",
        "Methods: "
        + ", ".join(f"{m} {n}" for m, n in sorted(methods.items(), key=lambda kv: -kv[1]))
        + f"; smallest clearance of any motion {1000 * min((r.clearance for r in ok), default=0):.1f} mm"
        " (grasps and insertions come close on purpose).",
        "",
    ]
    dok = [d for d in detours if d.ok]
    dmethods = Counter(d.method for d in dok)
    dratios = [d.duration / d.optimal for d in dok if d.optimal == d.optimal]
    lines += [
        "## Detours: the optimiser",
        "",
        f"{len(detours)} seeded cases where the straight line runs into the catcher (by"
        f" {1000 * statistics.median([-d.straight_clearance for d in detours]):.0f} mm at the"
        " median); each a JOINTS motion of the picker:",
        "",
        "| success | median ms | p90 ms | max ms | tries (median) | duration / optimal (max) |",
        "|---|---|---|---|---|---|",
        f"| {len(dok)}/{len(detours)} | {stats([d.plan_s for d in dok], 1000)} |"
        f" {statistics.median([d.tries for d in dok]) if dok else '-'} |"
        f" {max(dratios) if dratios else float('nan'):.4f} |",
        "",
        "Methods: "
        + ", ".join(f"{m} {n}" for m, n in sorted(dmethods.items(), key=lambda kv: -kv[1])),
        "",
    ]
    failures = [r for r in rows if not r.ok]
    if failures:
        lines += ["Failures:", ""]
        lines += [
            f"- cycle {r.cycle} step {r.step} {r.arm} {r.target}: {r.failure}" for r in failures
        ]
        lines.append("")
    lines += [
        "## Per cycle",
        "",
        "Deterministic columns (a test reruns the first cycles and compares them): the piece,",
        "the methods of the 11 motions (s straight, k kto, r sampled, 0 stationary) and their",
        "total duration.",
        "",
        "| cycle | piece | x | y | yaw | motions | methods | total duration (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    code = {"straight": "s", "kto": "k", "sampled": "r", "stationary": "0", None: "x"}
    for c in range(cycles):
        sel = [r for r in rows if r.cycle == c]
        _, piece = cycle_state(c)
        lines.append(
            f"| {c} | {piece.shape} | {piece.x:.3f} | {piece.y:.3f} | {piece.yaw_deg:.1f} | "
            f"{sum(r.ok for r in sel)} | {''.join(code[r.method] for r in sel)} | "
            f"{sum(r.duration for r in sel):.4f} |"
        )
    lines += [
        "",
        "## Per detour",
        "",
        "| case | ok | method | tries | duration (s) |",
        "|---|---|---|---|---|",
    ]
    for d in detours:
        lines.append(
            f"| {d.case} | {int(d.ok)} | {d.method or d.failure} | {d.tries} | {d.duration:.4f} |"
        )
    return "\n".join(lines) + "\n"


def plot(rows: list[Row], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r.ok]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6))
    ik = [r.ik_s * 1000 for r in ok if r.kind in IK_KINDS]
    axes[0].hist(ik, bins=40, color="#4472c4")
    axes[0].axvline(10, color="k", ls="--", lw=1)
    axes[0].set(title="IK time", xlabel="ms", ylabel="motions")
    for method, colour in (("straight", "#70ad47"), ("kto", "#ed7d31"), ("sampled", "#c00000")):
        sel = [r.plan_s * 1000 for r in ok if r.method == method]
        if sel:
            axes[1].hist(sel, bins=40, alpha=0.7, color=colour, label=f"{method} ({len(sel)})")
    axes[1].axvline(500, color="k", ls="--", lw=1)
    axes[1].set(title="trajectory time", xlabel="ms")
    axes[1].legend()
    ratios = [
        r.duration / r.optimal for r in ok if r.method != "stationary" and r.optimal == r.optimal
    ]
    axes[2].hist(ratios, bins=40, color="#7f7f7f")
    axes[2].set(title="duration / time-optimal", xlabel="ratio")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--cycles", type=int, default=100, help="seeded grasp-and-insert cycles (default 100)"
    )
    parser.add_argument(
        "--detours",
        type=int,
        default=DETOURS,
        help=f"picker motions around the catcher reaching across the table (default {DETOURS})",
    )
    parser.add_argument(
        "-o",
        "--output",
        type=Path,
        default=Path("bench/results/motion.md"),
        help="report to write; the plot goes beside it as .png (default bench/results/motion.md)",
    )
    parser.add_argument("--no-plot", action="store_true", help="skip the plot")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as cache:
        os.environ.update(offline_environment(Path(cache)))
        start = time.perf_counter()
        planner = MotionPlanner()
        loaded = time.perf_counter() - start
        build = planner.library.built_s
        rows: list[Row] = []
        for i in range(args.cycles):
            rows += run_cycle(planner, i)
            done = sum(r.ok for r in rows)
            print(f"cycle {i + 1}/{args.cycles}: {done} motions planned", flush=True)
        detours = run_detours(planner, args.detours)
        print(f"detours: {sum(d.ok for d in detours)}/{len(detours)} planned", flush=True)
        wall = time.perf_counter() - start
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(report(rows, detours, args.cycles, wall, build, loaded))
    if not args.no_plot:
        plot(rows, args.output.with_suffix(".png"))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
