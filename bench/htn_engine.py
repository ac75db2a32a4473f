"""Benchmark of the native HTN engine against the other optimal planners.

    python bench/htn_engine.py [--timeout S] [--sizes 1,2,4,6,8,10] [--seeds 5] [--jobs N]

For each size and seed one generated instance (``generate(n, 100 + seed)``); a suite run
by the harness of ``tamp compare`` (``tamp.bench.experiment``: each run isolated, appended
to build/bench-htn-engine/runs.jsonl as it finishes, so ``--resume`` goes on with an
interrupted benchmark; by default it measures afresh). We record the engine's own solve
time (engine_internal_time) and the whole path from Instance to validated plan (encoding,
solving, validation), with the validated cost. Medians over the seeds that solved; ratios
to tamp-htn side by side.
"""

from __future__ import annotations

import argparse
import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tamp.bench.benchmarks import HTN_ENGINE_PLANNERS, htn_engine_suite
from tamp.bench.report import markdown_table, write_markdown
from tamp.cli.bench_options import run_suite_script, suite_options
from tamp.planners.results import Status

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "build" / "bench-htn-engine"


def _median(xs: list[float]) -> float | None:
    return statistics.median(xs) if xs else None


def _fmt(x: float | None, digits: int = 3) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1,2,4,6,8,10", help="comma-separated piece counts")
    parser.add_argument("--seeds", type=int, default=5, help="instances per size")
    suite_options(parser, 20.0, ROOT / "bench/results/htn-engine.md")
    args = parser.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    outcome = run_suite_script(htn_engine_suite(sizes, args.seeds, args.timeout), RUNS, args)
    if outcome is None:
        return 1
    total = outcome.manifest.get("wall_time_s", outcome.wall_time_s)
    lines = report(outcome.records, sizes, args.seeds, args.timeout, total)
    print(write_markdown(args.output, lines), end="")
    return 0


def report(
    records: Sequence[dict[str, Any]], sizes: list[int], seeds: int, timeout: float, total: float
) -> list[str]:
    results: dict[tuple[int, str], list[tuple[float, float, float]]] = {}
    costs: dict[tuple[int, int], dict[str, float]] = {}
    for r in records:
        n, planner = r["pieces"], r["planner"]
        results.setdefault((n, planner), [])
        if Status(r["status"]).has_plan and r["cost"] is not None:
            engine = r["engine_time_s"] if r["engine_time_s"] is not None else r["wall_time_s"]
            results[(n, planner)].append((engine, r["wall_time_s"], r["cost"]))
            costs.setdefault((n, r["seed"] - 100), {})[planner] = r["cost"]
    table = []
    for n in sizes:
        base = _median([t for _, t, _ in results.get((n, "tamp-htn"), [])])
        for planner, _ in HTN_ENGINE_PLANNERS:
            rs = results.get((n, planner), [])
            tot = _median([t for _, t, _ in rs])
            ratio = "-" if base is None or tot is None else f"{tot / base:.1f}x"
            table.append(
                (str(n), planner, f"{len(rs)}/{seeds}", _fmt(_median([e for e, _, _ in rs])),
                 _fmt(tot), _fmt(_median([c for _, _, c in rs]), 2), ratio)
            )  # fmt: skip
    disagreements = [
        (key, c)
        for key, c in costs.items()
        if "tamp-htn" in c
        and any(
            abs(c[p] - c["tamp-htn"]) > 1e-3 for p in ("aries-opt", "fast-downward-opt") if p in c
        )
    ]
    return [
        "# Native HTN engine benchmark",
        "",
        f"One run, {seeds} seeds per size, timeout {timeout:.0f} s, "
        f"total {total / 60:.1f} min. Medians over solved runs; engine = the engine's own "
        "solve time, total = Instance to validated plan. Ratio = other / tamp-htn (total).",
        "Regenerate: `python bench/htn_engine.py`.",
        "",
        *markdown_table(
            ("pieces", "planner", "solved", "engine s", "total s", "cost", "ratio"), table
        ),
        "",
        f"Optimal-cost disagreements with tamp-htn: {len(disagreements)}",
        *(f"- {key}: {c}" for key, c in disagreements),
    ]


if __name__ == "__main__":
    raise SystemExit(main())
