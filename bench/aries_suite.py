"""aries-opt on the HTN encoding against fast-downward-opt on a seeded suite (issue 3).

    python bench/aries_suite.py [--instances 30] [--timeout 60]

Instances of 1 to 3 pieces (seeded); aries-opt gets 60 s each. Reports how many it
solves and whether every solved cost equals fast-downward-opt's optimum (1e-3).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from tqdm import tqdm

from tamp.domain.generate import generate
from tamp.planners.runner import solve


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instances", type=int, default=30, help="suite size")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per aries-opt run")
    parser.add_argument("-o", "--output", type=Path, default=Path("bench/results/aries-opt.md"))
    args = parser.parse_args()
    rows = []
    start = time.perf_counter()
    for i in tqdm(range(args.instances), desc="aries-opt suite"):
        inst = generate(1 + i % 3, 1000 + i)
        ref = solve(inst, "fast-downward-opt", timeout=args.timeout)
        ar = solve(inst, "aries-opt", "htn", timeout=args.timeout)
        rows.append((inst.name, inst.n, ref, ar))
    total = time.perf_counter() - start
    solved = [r for r in rows if r[3].status.value == "optimal"]
    equal = [r for r in solved if abs(r[3].cost - r[2].cost) <= 1e-3]  # type: ignore[operator]
    lines = [
        "# aries-opt (HTN) versus fast-downward-opt (classical)",
        "",
        f"{args.instances} seeded instances of 1-3 pieces, timeout {args.timeout:.0f} s, "
        f"one run, {total / 60:.1f} min. aries-opt proved {len(solved)}/{len(rows)} optimal; "
        f"{len(equal)}/{len(solved)} of those equal fast-downward-opt's cost to 1e-3.",
        "Regenerate: `python bench/aries_suite.py`.",
        "",
        "| instance | pieces | fd-opt cost | fd-opt s | aries-opt status | cost | s |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, n, ref, ar in rows:
        cost = "-" if ar.cost is None else f"{ar.cost:.4f}"
        lines.append(
            f"| {name} | {n} | {ref.cost:.4f} | {ref.wall_time_s:.1f} | {ar.status.value} | "
            f"{cost} | {ar.wall_time_s:.1f} |"
        )
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
