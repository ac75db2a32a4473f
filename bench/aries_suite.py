"""aries-opt on the HTN encoding against fast-downward-opt on a seeded suite.

    python bench/aries_suite.py [--instances 30] [--timeout 60] [--jobs N] [--resume]

Instances of 1 to 3 pieces (seeded: ``generate(1 + i % 3, 1000 + i)``); each planner gets
60 s a run. A suite run by the harness of ``tamp compare`` (``tamp.bench.experiment``: each
run isolated, appended to build/bench-aries/runs.jsonl as it finishes, so ``--resume``
goes on with an interrupted benchmark; by default it measures afresh). Reports how many
aries-opt solves and whether every solved cost equals fast-downward-opt's optimum (1e-3).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from tamp.bench.benchmarks import aries_suite
from tamp.bench.report import markdown_table, write_markdown
from tamp.cli.bench_options import run_suite_script, suite_options

ROOT = Path(__file__).resolve().parents[1]
RUNS = ROOT / "build" / "bench-aries"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instances", type=int, default=30, help="suite size")
    suite_options(parser, 60.0, ROOT / "bench/results/aries-opt.md")
    args = parser.parse_args()
    outcome = run_suite_script(aries_suite(args.instances, args.timeout), RUNS, args)
    if outcome is None:
        return 1
    by_problem: dict[str, dict[str, dict[str, Any]]] = {}
    for r in outcome.records:
        by_problem.setdefault(r["problem"], {})[r["planner"]] = r
    rows = [(p["fast-downward-opt"], p["aries-opt"]) for p in by_problem.values()]
    total = outcome.manifest.get("wall_time_s", outcome.wall_time_s)
    solved = [(ref, ar) for ref, ar in rows if ar["status"] == "optimal"]
    equal = [(ref, ar) for ref, ar in solved if abs(ar["cost"] - ref["cost"]) <= 1e-3]
    lines = [
        "# aries-opt (HTN) versus fast-downward-opt (classical)",
        "",
        f"{args.instances} seeded instances of 1-3 pieces, timeout {args.timeout:.0f} s, "
        f"one run, {total / 60:.1f} min. aries-opt proved {len(solved)}/{len(rows)} optimal; "
        f"{len(equal)}/{len(solved)} of those equal fast-downward-opt's cost to 1e-3.",
        "Regenerate: `python bench/aries_suite.py`.",
        "",
        *markdown_table(
            ("instance", "pieces", "fd-opt cost", "fd-opt s", "aries-opt status", "cost", "s"),
            [_row(ref, ar) for ref, ar in rows],
        ),
    ]
    print(write_markdown(args.output, lines), end="")
    return 0


def _row(ref: dict[str, Any], ar: dict[str, Any]) -> tuple[str, ...]:
    name = f"gen-n{ref['pieces']}-s{ref['seed']}"  # generate's own name of the instance
    cost = "-" if ar["cost"] is None else f"{ar['cost']:.4f}"
    return (name, str(ref["pieces"]), f"{ref['cost']:.4f}", f"{ref['wall_time_s']:.1f}",
            ar["status"], cost, f"{ar['wall_time_s']:.1f}")  # fmt: skip


if __name__ == "__main__":
    raise SystemExit(main())
