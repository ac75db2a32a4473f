"""Benchmark of the motion layer: seeded random grasp-and-insert cycles.

    python bench/motion.py [--cycles 100] [-o bench/results/motion.md]

What it measures, and how, is ``tamp.motion.benchmark``'s docstring: cycle i places the
pieces of ``generate(4, seed=i)`` and moves the first of them into its cavity (11
motions); a second, seeded suite plans detours around the catcher.

Writes the summary and per-cycle and per-detour tables (the deterministic part a test
reruns) to bench/results/motion.md and a plot of the times to bench/results/motion.png.
"""

from __future__ import annotations

import argparse
import statistics
from collections import Counter
from pathlib import Path

from tamp.bench.machine import machine_line
from tamp.bench.report import markdown_table, spread
from tamp.motion.benchmark import (
    DETOURS,
    IK_KINDS,
    METHOD_CODES,
    PIECES,
    Detour,
    MotionBenchmark,
    Row,
    cycle_state,
    run_benchmark,
)
from tamp.motion.retime import FINE_GRID_POINTS, GRID_POINTS
from tamp.motion.types import Method, PoseKind


def report(run: MotionBenchmark) -> str:
    rows, detours = run.rows, run.detours
    lines = _summary(run) + _times(rows) + _durations(rows) + _detours(detours)
    failures = [r for r in rows if not r.ok]
    if failures:
        lines += ["Failures:", ""]
        lines += [
            f"- cycle {r.cycle} step {r.step} {r.arm} {r.target}: {r.failure}" for r in failures
        ]
        lines.append("")
    lines += _per_cycle(rows, run.cycles) + _per_detour(detours)
    return "\n".join(lines) + "\n"


def _summary(run: MotionBenchmark) -> list[str]:
    rows, cycles = run.rows, run.cycles
    ok = [r for r in rows if r.ok]
    cycles_ok = sum(1 for c in range(cycles) if sum(r.ok for r in rows if r.cycle == c) == 11)
    built = (
        f" (of which {run.build_s:.1f} s building the cached poses)"
        if run.build_s
        else " (poses from the cache)"
    )
    return [
        "# Motion benchmark: grasp-and-insert cycles",
        "",
        "Regenerate with `python bench/motion.py` (seeded: cycle i places the pieces of",
        f"`generate({PIECES}, seed=i)` and moves the first one into its cavity, 11 motions).",
        f"Machine: {machine_line()}.",
        "",
        f"- cycles: {cycles}, completed: {cycles_ok} ({100 * cycles_ok / cycles:.0f} %);"
        f" motions planned: {len(ok)} of {len(rows)} attempted",
        f"- planner start-up: {run.loaded_s:.2f} s{built}; whole run {run.wall_s:.0f} s",
        "",
    ]


def _times(rows: list[Row]) -> list[str]:
    ok = [r for r in rows if r.ok]
    ik_rows = [r for r in rows if r.kind in IK_KINDS]
    ik_ok = [r for r in ik_rows if r.ok]
    ik_failed = [
        r for r in ik_rows if not r.ok and r.failure in ("unreachable", "goal_in_collision")
    ]
    traj_rows = [r for r in rows if r.ok or r.failure in ("optimisation_failed", "timeout")]
    traj_ok = [r for r in traj_rows if r.ok]
    stages = [
        ("IK (goal pose on the current state), ms", f"{len(ik_ok)}/{len(ik_ok) + len(ik_failed)}",
         [r.ik_s for r in ik_ok]),
        ("trajectory (path search + fine check + Toppra), ms", f"{len(traj_ok)}/{len(traj_rows)}",
         [r.plan_s for r in traj_ok]),
    ]  # fmt: skip
    for method in (Method.STRAIGHT, Method.KTO, Method.SAMPLED):
        sel = [r.plan_s for r in ok if r.method == method.value]
        if sel:
            stages.append((f"trajectory, {method.value} only, ms", str(len(sel)), sel))
    by_kind = []
    for kind in sorted(IK_KINDS, key=lambda k: list(PoseKind).index(k)):
        sel = [r.ik_s for r in ik_ok if r.kind is kind]
        if sel:
            by_kind.append((kind.value, str(len(sel)), *spread(sel, 1000)))
    return [
        "## Success rates and times",
        "",
        *markdown_table(
            ("stage", "success", "median", "p90", "max"),
            [(name, n, *spread(xs, 1000)) for name, n, xs in stages],
        ),
        "",
        "IK time by target (ms):",
        "",
        *markdown_table(("target", "n", "median", "p90", "max"), by_kind),
    ]


def _durations(rows: list[Row]) -> list[str]:
    ok = [r for r in rows if r.ok]
    moving = [r for r in ok if r.method != Method.STATIONARY.value and r.optimal == r.optimal]
    ratios = [r.duration / r.optimal for r in moving]
    methods = Counter(r.method for r in ok)
    closest = 1000 * min((r.clearance for r in ok), default=0)
    return [
        "",
        "## Durations",
        "",
        f"Returned duration over Toppra's time-optimal duration of the same path on a"
        f" {FINE_GRID_POINTS}-point grid (the planner retimes on {GRID_POINTS} points and"
        " slows down uniformly where a dense check finds a limit exceeded):",
        "",
        *markdown_table(
            ("motions", "median", "p90", "max", "within 1.1"),
            [(str(len(ratios)), *spread(ratios, 1, 4), str(sum(x <= 1.1 for x in ratios)))],
        ),
        "",
        f"Methods: {_counts(methods)}; smallest clearance of any motion {closest:.1f} mm"
        " (grasps and insertions come close on purpose).",
        "",
    ]


def _detours(detours: list[Detour]) -> list[str]:
    dok = [d for d in detours if d.ok]
    dratios = [d.duration / d.optimal for d in dok if d.optimal == d.optimal]
    depth = 1000 * statistics.median([-d.straight_clearance for d in detours])
    tries = statistics.median([d.tries for d in dok]) if dok else "-"
    worst = max(dratios) if dratios else float("nan")
    row = (f"{len(dok)}/{len(detours)}", *spread([d.plan_s for d in dok], 1000), str(tries))
    return [
        "## Detours: the optimiser",
        "",
        f"{len(detours)} seeded cases where the straight line runs into the catcher (by"
        f" {depth:.0f} mm at the median); each a JOINTS motion of the picker:",
        "",
        *markdown_table(
            (
                "success",
                "median ms",
                "p90 ms",
                "max ms",
                "tries (median)",
                "duration / optimal (max)",
            ),
            [(*row, f"{worst:.4f}")],
        ),
        "",
        f"Methods: {_counts(Counter(d.method for d in dok))}",
        "",
    ]


def _counts(counts: Counter[str | None]) -> str:
    return ", ".join(f"{m} {n}" for m, n in sorted(counts.items(), key=lambda kv: -kv[1]))


def _per_cycle(rows: list[Row], cycles: int) -> list[str]:
    table = []
    for c in range(cycles):
        sel = [r for r in rows if r.cycle == c]
        _, piece = cycle_state(c)
        table.append(
            (str(c), str(piece.shape), f"{piece.x:.3f}", f"{piece.y:.3f}", f"{piece.yaw_deg:.1f}",
             str(sum(r.ok for r in sel)), "".join(METHOD_CODES[r.method] for r in sel),
             f"{sum(r.duration for r in sel):.4f}")
        )  # fmt: skip
    return [
        "## Per cycle",
        "",
        "Deterministic columns (a test reruns the first cycles and compares them): the piece,",
        "the methods of the 11 motions (s straight, k kto, r sampled, 0 stationary) and their",
        "total duration.",
        "",
        *markdown_table(
            ("cycle", "piece", "x", "y", "yaw", "motions", "methods", "total duration (s)"),
            table,
        ),
    ]


def _per_detour(detours: list[Detour]) -> list[str]:
    return [
        "",
        "## Per detour",
        "",
        *markdown_table(
            ("case", "ok", "method", "tries", "duration (s)"),
            [
                (
                    str(d.case),
                    str(int(d.ok)),
                    str(d.method or d.failure),
                    str(d.tries),
                    f"{d.duration:.4f}",
                )
                for d in detours
            ],
        ),
    ]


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
    run = run_benchmark(args.cycles, args.detours, lambda line: print(line, flush=True))
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(report(run))
    if not args.no_plot:
        plot(run.rows, args.output.with_suffix(".png"))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
