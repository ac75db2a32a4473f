"""Every registered planner on the five shipped examples, side by side in one run.

    python bench/planners.py [--timeout S] [-o bench/results/planners.md]

Each run is isolated (tamp.planners.runner.solve) and its plan validated; the
table gives the status, the validated cost and the wall time of the whole path
(encoding, solving and validation).
"""

from __future__ import annotations

import argparse
import platform
import time
from pathlib import Path

from tqdm import tqdm

from tamp.domain.examples import EXAMPLES, example
from tamp.planners.registry import ENCODINGS, PLANNERS
from tamp.planners.runner import solve


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per run")
    parser.add_argument("-o", "--output", type=Path, default=Path("bench/results/planners.md"))
    args = parser.parse_args()
    jobs = [
        (name, planner, encoding)
        for name in EXAMPLES
        for planner, spec in PLANNERS.items()
        for encoding in ENCODINGS
        if encoding in spec.encodings
    ]
    rows: dict[tuple[str, str], dict[str, str]] = {}
    start = time.perf_counter()
    for name, planner, encoding in tqdm(jobs, desc="planners x examples"):
        r = solve(example(name), planner, encoding, timeout=args.timeout)
        cost = "-" if r.cost is None else f"{r.cost:.3f}"
        rows.setdefault((planner, encoding), {})[name] = (
            f"{r.status.value} {cost} ({r.wall_time_s:.1f} s)"
        )
    total = time.perf_counter() - start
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
        "| planner | encoding | " + " | ".join(names) + " |",
        "|---|---|" + "---|" * len(names),
    ]
    for (planner, encoding), cells in rows.items():
        lines.append(
            f"| {planner} | {encoding} | " + " | ".join(cells.get(n, "") for n in names) + " |"
        )
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
