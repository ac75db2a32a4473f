"""Every registered planner on the five shipped examples, side by side in one run.

    python bench/planners.py [--timeout S] [--jobs N] [--resume] [-o bench/results/planners.md]

A suite run by the harness of ``tamp compare`` (``tamp.bench.experiment``): each run is
isolated and its plan validated, and every finished run is appended to
build/bench-planners/runs.jsonl at once, so ``--resume`` goes on with an interrupted
benchmark (by default it measures afresh). The table gives the status, the validated
cost and the wall time of the whole path (encoding, solving and validation).
"""

from __future__ import annotations

import argparse
import platform
from pathlib import Path

from tamp.bench.benchmarks import planners_suite
from tamp.bench.report import markdown_table, write_markdown
from tamp.bench.suite import GridPoint
from tamp.cli.bench_options import run_suite_script, suite_options
from tamp.domain.examples import EXAMPLES

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "build" / "bench-planners"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    suite_options(parser, 20.0, ROOT / "bench/results/planners.md")
    args = parser.parse_args()
    outcome = run_suite_script(planners_suite(args.timeout), RUNS, args)
    if outcome is None:
        return 1
    name_of = {GridPoint.generated(*ps).problem: name for name, ps in EXAMPLES.items()}
    rows: dict[tuple[str, str], dict[str, str]] = {}
    for r in outcome.records:
        cost = "-" if r["cost"] is None else f"{r['cost']:.3f}"
        rows.setdefault((r["planner"], r["encoding"]), {})[name_of[r["problem"]]] = (
            f"{r['status']} {cost} ({r['wall_time_s']:.1f} s)"
        )
    total = outcome.manifest.get("wall_time_s", outcome.wall_time_s)
    names = list(EXAMPLES)
    lines = [
        "# Every planner on the five examples",
        "",
        f"One run on {platform.node()} ({platform.processor() or platform.machine()}), "
        f"timeout {args.timeout:.0f} s per run, total {total / 60:.1f} min. "
        "Cells: status, validated cost, wall time of the whole path. "
        "Pieces: " + ", ".join(f"{n} = {EXAMPLES[n][0]}" for n in names) + ".",
        "Regenerate: `python bench/planners.py`.",
        "",
        *markdown_table(
            ("planner", "encoding", *names),
            [(p, e, *(cells.get(n, "") for n in names)) for (p, e), cells in rows.items()],
        ),
    ]
    print(write_markdown(args.output, lines), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
