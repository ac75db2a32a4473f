"""The options the benchmark scripts of bench/ share, so that each script names only its own.

Suite scripts (bench/planners.py, htn_engine.py, aries_suite.py) run a suite through the
harness of ``tamp compare``; episode scripts (bench/chapter6.py, evaluate_10pieces.py) run
episodes. Nothing heavy is imported here: the suite runs import the harness when they run.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from tamp.bench.experiment import ExperimentResult
    from tamp.bench.suite import Suite


def suite_options(parser: argparse.ArgumentParser, timeout: float, output: Path) -> None:
    """--timeout (default ``timeout``), --jobs, --resume and -o/--output (default ``output``)."""
    parser.add_argument(
        "--timeout", type=float, default=timeout, help=f"seconds per run (default {timeout:.0f})"
    )
    parser.add_argument("--jobs", type=int, default=1, help="runs at once (default 1)")
    parser.add_argument("--resume", action="store_true", help="go on with an interrupted run")
    shown = "/".join(output.parts[-3:])  # bench/results/NAME.md
    parser.add_argument(
        "-o", "--output", type=Path, default=output, help=f"report to write (default {shown})"
    )


def run_suite_script(suite: Suite, runs: Path, args: argparse.Namespace) -> ExperimentResult | None:
    """Run ``suite`` into the run log ``runs`` with the script's --jobs and --resume; None
    (and a line saying so) when some runs could not execute."""
    from tamp.bench.experiment import run_suite

    outcome = run_suite(suite, runs, args.jobs, args.resume)
    if outcome.lost:
        print(f"{len(outcome.lost)} runs could not execute; run again to retry them")
        return None
    return outcome


def episode_options(parser: argparse.ArgumentParser, per: str, results: Path) -> None:
    """--episodes (per ``per``), --jobs, --timeout and --out (default ``results``)."""
    parser.add_argument("--episodes", type=int, default=30, help=f"episodes per {per} (default 30)")
    parser.add_argument("--jobs", type=int, default=2, help="parallel local workers (default 2)")
    parser.add_argument("--timeout", type=float, default=60.0, help="seconds per planning call")
    parser.add_argument("--out", type=Path, default=results, help="results dir")


def write_episode_report(path: Path, text: str, episodes: int, wall_s: float) -> int:
    """Write an episode script's report, say so with its size and time; exit code 0."""
    path.write_text(text)
    print(f"wrote {path} ({episodes} episodes, {wall_s:.0f} s)")
    return 0
