"""``tamp compare``: run a benchmark suite over several planners and write its report."""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from tamp.cli.common import EXIT_FAILED, EXIT_OK, SubParsers, output_path

if TYPE_CHECKING:
    from tamp.bench.experiment import Settings

_SCHEDULER = re.compile(r"^(tcp|tls)://[^\s/:]+:\d+$")


def add_parsers(sub: SubParsers) -> None:
    """Add the ``compare`` command."""
    p = sub.add_parser(
        "compare",
        help="run a benchmark suite over several planners and write a report",
        description="Generate every instance of a suite's grid, solve each with every chosen "
        "planner on every encoding it takes (each run isolated, with time and memory limits, "
        "its plan validated), append each finished run to OUTDIR/runs.jsonl at once, and "
        "write OUTDIR/report.md, report.html, results.csv, Lab properties and PNG plots. "
        "Exit code 0: done; 1: some runs could not execute (rerun with --resume) or, with "
        "--strict, planners disagree or a plan is invalid; 2: bad suite or options.",
    )
    configure_parser(p)
    p.set_defaults(run=run_compare)


def configure_parser(p: argparse.ArgumentParser) -> None:
    """The suite and what to run of it, then how and where the runs execute."""
    _add_selection(p)
    _add_execution(p)


def _add_selection(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "suite", type=Path, metavar="SUITE", help="suite file (YAML), e.g. bench/suites/smoke.yaml"
    )
    p.add_argument(
        "--planners",
        default=None,
        metavar="A,B,...",
        help="comma-separated planner names (default: the suite's 'planners'); see 'tamp planners'",
    )
    p.add_argument(
        "--encodings",
        default=None,
        metavar="E,...",
        help="comma-separated encodings, of classical,htn (default: the suite's, else both); "
        "a planner is run only on the encodings it takes",
    )
    p.add_argument(
        "--timeout",
        type=float,  # checked against the suite (check_timeout): finite, bounded
        default=None,
        metavar="S",
        help="wall-time limit per run in seconds (default: the suite's, else 60)",
    )
    p.add_argument(
        "--memory",
        type=int,
        default=None,
        metavar="MB",
        help="address-space limit per run in MB (default: the suite's, else none)",
    )


def _add_execution(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--jobs",
        type=int,
        default=None,
        metavar="N",
        help="runs at once: the local pool size (default 1); with --scheduler the most runs "
        "in flight (default 0: no cap, the cluster's threads decide)",
    )
    p.add_argument(
        "-o",
        "--output",
        type=output_path,
        required=True,
        metavar="OUTDIR",
        help="output directory (created; must be empty unless --resume or --force)",
    )
    p.add_argument(
        "--resume", action="store_true", help="keep OUTDIR/runs.jsonl and run only what it lacks"
    )
    p.add_argument(
        "--force", action="store_true",
        help="start over in a non-empty OUTDIR (its runs.jsonl is discarded)",
    )  # fmt: skip
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="tcp://HOST:PORT",
        help="run on this Dask distributed scheduler instead of a local process pool "
        "(its workers need tamp installed)",
    )
    p.add_argument(
        "--scatter",
        default=None,
        metavar="A,B",
        help="the two planners (or planner:encoding) of the pairwise time scatter plot "
        "(default: the first two)",
    )
    p.add_argument(
        "--isolation",
        choices=("auto", "fork", "subprocess"),
        default="auto",
        help="how each run is isolated: fork a child (runner.solve), a fresh Python "
        "subprocess, or auto (subprocess inside daemonic workers such as Dask's, fork "
        "elsewhere; default)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="exit 1 when planners disagree or a plan fails validation",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def settings_from_args(args: argparse.Namespace) -> tuple[Settings, tuple[str, str] | None]:
    """Check every option against the suite; a ``SuiteError`` before anything runs."""
    from tamp.bench.experiment import Settings, algorithm_name
    from tamp.bench.suite import (
        SuiteError,
        check_encodings,
        check_memory,
        check_planners,
        check_timeout,
        load_suite,
    )

    suite = load_suite(args.suite)
    src = suite.source
    planners = suite.planners
    if args.planners is not None:
        planners = check_planners(args.planners, src, "--planners")
    if not planners:
        raise SuiteError("--planners", "no planners: give --planners or the suite's key", src)
    encodings = suite.encodings
    if args.encodings is not None:
        encodings = check_encodings(args.encodings, src, "--encodings")
    timeout = (
        suite.timeout if args.timeout is None else check_timeout(args.timeout, src, "--timeout")
    )
    memory = suite.memory_mb if args.memory is None else check_memory(args.memory, src, "--memory")
    if args.scheduler is not None and not _SCHEDULER.match(args.scheduler):
        raise SuiteError(
            "--scheduler", f"must look like tcp://HOST:PORT, got {args.scheduler!r}", src
        )
    least = 0 if args.scheduler else 1
    jobs = args.jobs if args.jobs is not None else least
    if not least <= jobs <= 1024:
        raise SuiteError("--jobs", f"must be in {least}..1024, got {jobs}", src)
    from tamp.planners.registry import get_planner

    algos = [
        algorithm_name(p, e) for p in planners for e in encodings if e in get_planner(p).encodings
    ]
    pair = _pair(args.scatter, algos, src) if args.scatter else None
    settings = Settings(
        suite=suite,
        planners=planners,
        encodings=encodings,
        timeout=timeout,
        memory_mb=memory,
        outdir=args.output,
        jobs=jobs,
        resume=args.resume,
        scheduler=args.scheduler,
        isolation=args.isolation,
        progress=not args.no_progress,
        force=args.force,
    )
    return settings, pair


def _pair(raw: str, algos: Sequence[str], src: str) -> tuple[str, str]:
    from tamp.bench.suite import SuiteError

    names = [s.strip() for s in raw.split(",") if s.strip()]
    if len(names) != 2:
        raise SuiteError("--scatter", f"must name two planners, got {raw!r}", src)
    out = []
    for name in names:
        hits = [a for a in algos if a == name or a.split(":")[0] == name]
        if len(hits) != 1:
            why = "is not among the runs" if not hits else f"is ambiguous ({', '.join(hits)})"
            raise SuiteError("--scatter", f"{name!r} {why}; choose from {', '.join(algos)}", src)
        out.append(hits[0])
    return out[0], out[1]


def run_compare(args: argparse.Namespace) -> int:
    """Run the experiment the arguments describe; returns the exit code."""
    from tamp.bench import report
    from tamp.bench.experiment import run_experiment

    settings, pair = settings_from_args(args)
    outcome = run_experiment(settings)  # checks the instances and OUTDIR before any run
    rep = report.write_all(
        outcome.records,
        outcome.manifest,
        settings.outdir,
        outcome.skipped,
        pair,
        outcome.wall_time_s if outcome.ran else None,
    )
    print(report.headline_text(rep))
    for planner, encoding, why in outcome.skipped:
        print(f"not run: {planner} on {encoding} ({why})")
    print(
        f"{outcome.ran} runs done, {outcome.reused} reused, in {outcome.wall_time_s:.1f} s; "
        f"report: {settings.outdir / 'report.md'} (and report.html, results.csv, properties)"
    )
    for line in rep.checks:
        print(line, file=sys.stderr)
    if outcome.lost:
        print(f"{len(outcome.lost)} runs could not execute; rerun with --resume:", file=sys.stderr)
        for line in outcome.lost[:10]:
            print(f"  {line}", file=sys.stderr)
        return EXIT_FAILED
    if args.strict and rep.checks:
        return EXIT_FAILED
    return EXIT_OK
