"""Seeded episodes in the Drake world, through the evaluation harness: success, what happened
physically, where the time went, and predicted against physical insertion success.

    .venv/bin/python bench/drake_world.py                    # bench/results/drake-world.md
    .venv/bin/python bench/drake_world.py --disturbance 5    # ...-disturbed.md

The episodes run as ``tamp evaluate --world drake`` runs them (``tamp.bench.episodes``: one
resumable run log, ``--jobs`` in parallel), tamp-htn on the htn encoding; each record carries
the world's own figures (``tamp.bench.drake_figures``), which ``tamp.bench.drake_report``
turns into the report and its reliability plot.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from tamp.bench.drake_report import reliability_plot, report_lines
from tamp.bench.episodes import EpisodeSpec, run_episodes
from tamp.bench.machine import machine_line
from tamp.bench.report import reading_lines, script_command, write_markdown

RESULTS = Path(__file__).resolve().parent / "results"


def parse(argv: Sequence[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--episodes", type=int, default=10, help="episodes, one seed each (default 10)")
    p.add_argument("--pieces", type=int, default=10, help="pieces per episode (default 10)")
    p.add_argument("--seed", type=int, default=0, help="first seed (default 0)")
    p.add_argument(
        "--disturbance", type=float, default=0.0,
        help="push table pieces by up to this many mm (tamp run --disturbance; default 0)",
    )  # fmt: skip
    p.add_argument("--jobs", type=int, default=2, help="episodes in parallel (default 2)")
    p.add_argument(
        "-o", "--output", type=Path, default=None,
        help="the run log's folder; the report is FOLDER.md beside it (default "
        "bench/results/drake-world, or drake-world-disturbed with --disturbance)",
    )  # fmt: skip
    p.add_argument("--resume", action="store_true", help="go on with the run log in -o")
    return p.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> int:
    args = parse(argv)
    name = "drake-world-disturbed" if args.disturbance > 0 else "drake-world"
    outdir = args.output or RESULTS / name
    specs = [
        EpisodeSpec(
            args.pieces,
            seed,
            "tamp-htn",
            "htn",
            world="drake",
            disturbance=args.disturbance / 1000,
        )
        for seed in range(args.seed, args.seed + args.episodes)
    ]
    run = run_episodes(specs, outdir, args.jobs, resume=args.resume, force=not args.resume)
    command = script_command("python bench/drake_world.py", sys.argv[1:])
    title = "Drake world: seeded episodes" + (
        f", pushes of up to {args.disturbance:g} mm" if args.disturbance > 0 else ""
    )
    plot = reliability_plot(run.records, outdir.with_name(outdir.name + "-insertions.png"))
    report = outdir.with_suffix(".md")
    lines = report_lines(run.records, title, command, machine_line())
    lines += ["", f"![predicted against observed insertion success]({plot.name})"]
    lines += reading_lines(report)
    write_markdown(report, lines)
    print(f"wrote {report} and {plot}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
