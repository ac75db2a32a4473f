"""How long one decision of the online POMDP policy takes, on ten pieces.

    .venv/bin/python bench/pomdp_decisions.py [--episodes 10] [--simulations 300]

Runs the abstract episodes ``tamp run --planner pomcp --world abstract --pieces 10 --seed S``
runs (S = 0..episodes-1, no faults, the default budget) and times every decision; writes
bench/results/pomdp-decisions.md and pomdp-decisions.json (every decision's macro and
simulations, which tests/pomdp/test_bench.py reruns in part).
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict
from pathlib import Path

from tamp.bench.machine import machine_line
from tamp.bench.pomdp import decision_timings, quantile
from tamp.bench.report import markdown_table, write_markdown
from tamp.planners.pomdp.config import DEFAULT_SIMULATIONS, DecisionBudget

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "bench" / "results" / "pomdp-decisions.md"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=10, help="episodes, seeds 0.. (default 10)")
    parser.add_argument("--pieces", type=int, default=10, help="pieces per episode (default 10)")
    parser.add_argument(
        "--simulations", type=int, default=DEFAULT_SIMULATIONS,
        help=f"simulations per decision (default {DEFAULT_SIMULATIONS}, the policy's)",
    )  # fmt: skip
    parser.add_argument("-o", "--output", type=Path, default=OUT, help="the Markdown report")
    args = parser.parse_args()
    start = time.perf_counter()
    seeds = range(args.episodes)
    timings, episodes = decision_timings(args.pieces, seeds, DecisionBudget(args.simulations))
    wall = time.perf_counter() - start
    every = [t.wall_time_s for t in timings]
    searched = [t.wall_time_s for t in timings if t.searched]
    table = markdown_table(
        ("decisions", "count", "median (s)", "90th percentile (s)", "max (s)"),
        [
            (name, str(len(xs)), f"{quantile(xs, 0.5):.3f}", f"{quantile(xs, 0.9):.3f}",
             f"{max(xs):.3f}")
            for name, xs in (("every decision", every), ("searched (two or more macros legal)", searched))
        ],
    )  # fmt: skip
    ok = sum(s for _, s, _ in episodes)
    lines = [
        f"# The online POMDP policy: decision time on {args.pieces} pieces",
        "",
        f"`bench/pomdp_decisions.py --episodes {args.episodes} --simulations {args.simulations}`: "
        f"the episodes `tamp run --planner pomcp --world abstract --pieces {args.pieces} "
        f"--seed S` runs for S = 0..{args.episodes - 1} (no faults), {args.simulations} POMCP "
        f"simulations per decision; {ok} of {len(episodes)} episodes succeed; {wall:.0f} s in "
        f"all. Machine: {machine_line()}.",
        "",
        *table,
        "",
        "A decision where only one macro is legal (the first looks, the shows) is taken "
        "without a search; the searched ones are the picks, asks and inserts. Wall times on a "
        "shared machine: other jobs inflate them (the load line above).",
    ]
    where = args.output.resolve()
    shown = where.relative_to(ROOT) if where.is_relative_to(ROOT) else where
    data = {
        "args": vars(args) | {"output": str(shown)},
        "decisions": [asdict(t) for t in timings],
        "episodes": episodes,
    }
    args.output.with_suffix(".json").write_text(json.dumps(data, indent=1) + "\n")
    print(write_markdown(args.output, lines), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
