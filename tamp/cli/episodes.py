"""``tamp run`` (one episode) and ``tamp evaluate`` (many seeded episodes)."""

from __future__ import annotations

import argparse
import itertools
import shlex
import sys
from pathlib import Path

from tamp.cli.calibrate import add_noise_model_option, model_params, noise_model, with_model
from tamp.cli.common import (
    EXIT_FAILED,
    EXIT_OK,
    MAX_SEED,
    SubParsers,
    add_colours,
    add_executors,
    add_noise,
    add_planner,
    int_in,
    millimetres_in,
    names,
    output_path,
    positive,
    probabilities,
    probability,
    seconds,
    seed,
)
from tamp.cli.drake import DRAKE_PLANNER
from tamp.cli.pomdp import add_budget, decision_budget
from tamp.errors import TampError
from tamp.io import check_writable
from tamp.worlds.disturbances import (
    DEFAULT_DISTURBANCE,
    DEFAULT_DISTURBANCE_RATE,
    MAX_DISTURBANCE,
)

ABSTRACT_PLANNER = "fast-downward"
"""The abstract world's default planner: satisficing, the thesis's choice for its experiments."""


def _add_common(p: argparse.ArgumentParser, many: bool) -> None:
    """Options shared by run and evaluate; ``many``: rates take comma-separated lists."""
    add_colours(p)
    add_noise(p, "std of the perception noise on similarities, at generation and at every show")
    add_noise_model_option(p)
    kind = probabilities if many else probability
    plural = " (comma-separated list: one setting each)" if many else ""
    p.add_argument(
        "--wrong-answer-rate", type=kind, default=[0.0] if many else 0.0,
        help=f"chance the user names a wrong shape of the blob's colour{plural} (default 0)",
    )  # fmt: skip
    p.add_argument(
        "--grasp-failure-rate", type=kind, default=[0.0] if many else 0.0,
        help=f"chance a pick misses the piece{plural} (default 0)",
    )  # fmt: skip
    p.add_argument(
        "--poor-grasp-rate", type=kind, default=[0.0] if many else 0.0,
        help=f"chance a pick holds the piece poorly, scaling its show similarities by "
        f"0.5-0.8{plural} (default 0)",
    )  # fmt: skip
    p.add_argument(
        "--timeout", type=seconds, default=60.0, help="seconds per planning call (default 60)"
    )
    p.add_argument(
        "--max-replans", type=int_in(0, 1000), default=20,
        help="replanning budget; the episode fails past it (default 20)",
    )  # fmt: skip
    p.add_argument(
        "--forced-failures", choices=("thesis", "rise", "off"), default="thesis",
        help="thesis: insert fails when eta >= (1+zeta)/2 and receive_feedback when eta < "
        "(1+zeta)/2 (unless b_min forces it), each taught to the replan; rise: insert fails "
        "only when eta rose past the threshold since planning; off: none (default thesis)",
    )  # fmt: skip
    p.add_argument(
        "--pose-errors", action="store_true",
        help="the world fails insertions with a chance growing with the position and "
        "rotation error left in the belief (docs/domain-rules.md; default off)",
    )  # fmt: skip
    p.add_argument(
        "--pose-softness", type=positive, default=0.1,
        help="width of the pose-error model's rise around the tolerance (default 0.1)",
    )  # fmt: skip
    p.add_argument(
        "--disturbance", type=millimetres_in(1000 * MAX_DISTURBANCE), default=0.0, metavar="MM",
        help="Drake world only: after an action, with chance --disturbance-rate, push one "
        "piece on the table by up to MM millimetres in a random direction (the thesis's "
        f"small displacements; {1000 * DEFAULT_DISTURBANCE:g} is the documented level; "
        "default 0: none)",
    )  # fmt: skip
    p.add_argument(
        "--disturbance-rate", type=probability, default=DEFAULT_DISTURBANCE_RATE,
        help=f"chance of a push after each action (default {DEFAULT_DISTURBANCE_RATE:g})",
    )  # fmt: skip
    add_budget(p)


def add_parsers(sub: SubParsers) -> None:
    add_run_parser(sub)
    add_evaluate_parser(sub)


def add_run_parser(subparsers: SubParsers) -> argparse.ArgumentParser:
    from tamp.planners.registry import ENCODINGS

    r: argparse.ArgumentParser = subparsers.add_parser(
        "run",
        help="run one episode of interleaved planning and execution",
        description="Plan from the belief, execute action by action in a world, update the "
        "belief from what it observes and replan on any failure or surprise (thesis "
        "Algorithms 2 and 3). Prints the timeline and a summary. Exit code 0: every piece "
        "inserted; 1: the episode failed; 2: bad input.",
    )
    r.add_argument(
        "--world", choices=("abstract", "drake"), default="abstract",
        help="abstract: samples the spec's stochastic model from the instance's truth; "
        "drake: two simulated WAMs seen through the simulated Kinect, the instance built "
        "from pixels (default --pieces 10, planner tamp-htn) (default abstract)",
    )  # fmt: skip
    r.add_argument(
        "--instance", type=Path, default=None,
        help="a truth-bearing instance JSON to run instead of generating one",
    )  # fmt: skip
    r.add_argument(
        "--pieces",
        type=int_in(1, 10),
        default=None,
        help="generate an instance of N pieces (1..10)",
    )
    r.add_argument(
        "--seed", type=seed, default=0,
        help="seeds the generated instance and the world's randomness (default 0)",
    )  # fmt: skip
    add_planner(r, None, f"{ABSTRACT_PLANNER}; {DRAKE_PLANNER} with --world drake")
    r.add_argument(
        "--encoding", choices=ENCODINGS, default=None,
        help="classical or htn (default: classical where the planner takes it, else htn)",
    )  # fmt: skip
    r.add_argument(
        "--feedback-guess", choices=("ml", "any"), default=None,
        help="which answer the planner assumes the user gives (default: the instance's, ml)",
    )  # fmt: skip
    _add_common(r, many=False)
    r.add_argument(
        "--log", type=output_path, default=None, help="write the event log to this JSON file"
    )
    from tamp.cli.drake import add_drake_options

    add_drake_options(r)
    r.add_argument("--quiet", action="store_true", help="print the summary only")
    r.set_defaults(run=run_run)
    r.set_defaults(defaults=r.parse_args([]))  # what the Drake world checks options against
    return r


def run_run(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from tamp.bench.episodes import default_encoding
    from tamp.domain.generate import generate
    from tamp.domain.instance import load
    from tamp.executive.loop import ExecutiveConfig, run_episode
    from tamp.executive.timeline import format_summary, format_timeline
    from tamp.worlds.abstract import AbstractWorld, FaultConfig

    if args.world == "drake":
        from tamp.cli.drake import check_drake_run, run_drake

        check_drake_run(args, args.defaults)
        return run_drake(args)
    if (args.instance is None) == (args.pieces is None):
        raise TampError("give exactly one of --pieces N and --instance FILE")
    if args.disturbance > 0:
        raise TampError(
            "--disturbance applies to --world drake only (the abstract world has no table)"
        )
    if args.log is not None:
        check_writable(args.log)  # before the episode, not after it
    if args.instance is not None:
        inst = with_model(load(args.instance), args.noise_model)
    else:
        model = noise_model(args.noise_model)
        inst = generate(
            args.pieces, args.seed, args.colours, args.noise, noise_model=model or "synthetic"
        )
    if args.feedback_guess:
        inst = inst.replace(params=replace(inst.params, feedback_guess=args.feedback_guess))
    faults = FaultConfig(
        perception_noise=args.noise,
        wrong_answer_rate=args.wrong_answer_rate,
        grasp_failure_rate=args.grasp_failure_rate,
        poor_grasp_rate=args.poor_grasp_rate,
        pose_failures=args.pose_errors,
        pose_softness=args.pose_softness,
    )
    planner = args.planner or ABSTRACT_PLANNER
    encoding = args.encoding or default_encoding(planner)
    config = ExecutiveConfig(
        planner=planner,
        encoding=encoding,
        timeout_s=args.timeout,
        max_replans=args.max_replans,
        forced_failures=args.forced_failures,
        budget=decision_budget(args),
        seed=args.seed,
    )
    from tamp.cli.status import live_status

    what = f"episode of {inst.n} pieces, {planner}, limit {args.timeout:g} s per plan"
    with live_status(what):
        episode = run_episode(AbstractWorld(inst, args.seed, faults), config)
    if not args.quiet:
        print(format_timeline(episode))
        print()
    print(format_summary(episode.summary))
    if args.log is not None:
        episode.write(args.log)
        print(f"wrote {args.log}")
    return EXIT_OK if episode.summary.success else EXIT_FAILED


def add_evaluate_parser(subparsers: SubParsers) -> argparse.ArgumentParser:
    e: argparse.ArgumentParser = subparsers.add_parser(
        "evaluate",
        help="Monte Carlo evaluation of the executive over many seeded episodes",
        description="Run seeded episodes in a world (abstract or drake) for every planner, fault "
        "setting and feedback guess (the cartesian product of the lists given), in "
        "parallel. Each episode is appended to OUTDIR/episodes.jsonl as it finishes (as "
        "tamp compare's runs.jsonl), so a killed evaluation goes on with --resume; then "
        "report.md (Markdown tables) and summary.png are written into OUTDIR. Episode seeds "
        "are SEED..SEED+E-1, the same for every setting. Exit code 0: done (failed "
        "episodes are results); 1: some episodes could not execute (rerun with --resume); "
        "2: bad input.",
    )
    e.add_argument("--pieces", type=int_in(1, 10), required=True, help="pieces per episode (1..10)")
    e.add_argument(
        "--world", choices=("abstract", "drake"), default="abstract",
        help="abstract: the spec's stochastic model sampled from generated instances; drake: "
        "the two simulated WAMs and the Kinect, each episode's instance built from pixels "
        "(minutes per episode; only --wrong-answer-rate of the fault options applies) "
        "(default abstract)",
    )  # fmt: skip
    e.add_argument(
        "--episodes", type=int_in(1, 100_000), default=20, help="episodes per setting (default 20)"
    )
    e.add_argument("--seed", type=seed, default=0, help="first episode seed (default 0)")
    e.add_argument(
        "--one-per-colour", action="store_true",
        help="keep one random piece of each colour (--pieces is then ignored)",
    )  # fmt: skip
    e.add_argument(
        "--planners", type=names, default=["fast-downward"],
        help="comma-separated planners, each NAME or NAME:ENCODING (default fast-downward)",
    )  # fmt: skip
    e.add_argument(
        "--feedback-guess", type=names, default=["ml"],
        help="comma-separated feedback guesses to compare, of ml,any (default ml)",
    )  # fmt: skip
    _add_common(e, many=True)
    add_executors(e)
    e.add_argument("--title", default=None, help="report title (default: derived)")
    e.add_argument(
        "-o", "--output", type=output_path, required=True,
        help="output directory (created; must be empty unless --resume or --force)",
    )  # fmt: skip
    e.add_argument(
        "--resume", action="store_true",
        help="keep OUTDIR/episodes.jsonl and run only the episodes it lacks",
    )  # fmt: skip
    e.add_argument(
        "--force", action="store_true",
        help="start over in a non-empty OUTDIR (its episodes.jsonl is discarded)",
    )  # fmt: skip
    e.add_argument("--no-progress", action="store_true", help="no progress bar")
    e.set_defaults(run=run_evaluate)
    return e


def _planners(items: list[str]) -> list[tuple[str, str]]:
    """``NAME[:ENCODING]`` items as (planner, encoding), each checked against the registry."""
    from tamp.bench.episodes import default_encoding
    from tamp.planners.registry import get_planner

    out = []
    for item in items:
        name, _, encoding = item.partition(":")
        get_planner(name).check(encoding or default_encoding(name))
        out.append((name, encoding or default_encoding(name)))
    return out


def run_evaluate(args: argparse.Namespace) -> int:
    from tamp.bench.episode_report import stats_table, summarise, write_report
    from tamp.bench.episodes import EPISODES_FILE, EpisodeSpec, run_episodes
    from tamp.domain.params import Params
    from tamp.worlds.abstract import FaultConfig

    if args.episodes < 1:
        raise TampError(f"--episodes must be at least 1, got {args.episodes}")
    if args.seed + args.episodes - 1 > MAX_SEED:
        raise TampError(f"--seed {args.seed} + --episodes {args.episodes} pass seed {MAX_SEED}")
    planners = _planners(args.planners)
    for guess in args.feedback_guess:
        if guess not in ("ml", "any"):
            raise TampError(f"--feedback-guess: expected ml or any, got {guess!r}")
    faults = [
        FaultConfig(
            args.noise, w, g, p, pose_failures=args.pose_errors, pose_softness=args.pose_softness
        )
        for w, g, p in itertools.product(
            args.wrong_answer_rate, args.grasp_failure_rate, args.poor_grasp_rate
        )
    ]
    params = model_params(args.noise_model, Params())
    specs = [
        EpisodeSpec(
            pieces=args.pieces,
            seed=seed,
            planner=name,
            encoding=encoding,
            faults=f,
            feedback_guess=guess,
            colours=tuple(args.colours) if args.colours else None,
            one_per_colour=args.one_per_colour,
            timeout_s=args.timeout,
            max_replans=args.max_replans,
            forced_failures=args.forced_failures,
            world=args.world,
            params=params,
            simulations=args.simulations,
            decision_s=args.decision_seconds,
            disturbance=args.disturbance / 1000,
            disturbance_rate=args.disturbance_rate,
        )
        for (name, encoding), f, guess in itertools.product(planners, faults, args.feedback_guess)
        for seed in range(args.seed, args.seed + args.episodes)
    ]
    if args.resume and args.force:
        raise TampError("give --resume or --force, not both")
    run = run_episodes(
        specs,
        args.output,
        args.jobs,
        args.scheduler,
        resume=args.resume,
        force=args.force,
        progress=not args.no_progress,
    )
    records, wall = run.records, run.total_wall_time_s
    what = "one piece per colour" if args.one_per_colour else f"{args.pieces} pieces"
    title = args.title or f"Evaluation: {what}, {args.episodes} episodes per setting"
    from_cli = bool(sys.argv) and Path(sys.argv[0]).name == "tamp"
    command = "tamp " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if from_cli else None
    paths = write_report(records, args.output, title, wall, command)
    print(stats_table(summarise(records)))
    print(
        f"\n{run.ran} episodes done, {run.reused} reused, in {run.wall_time_s:.1f} s "
        f"({len(records)} episodes, {wall:.1f} s in all)"
    )
    for path in (args.output / EPISODES_FILE, *paths):
        print(f"wrote {path}")
    if run.lost:
        print(f"{len(run.lost)} episodes could not execute; rerun with --resume:", file=sys.stderr)
        for line in run.lost[:10]:
            print(f"  {line}", file=sys.stderr)
        return EXIT_FAILED
    return EXIT_OK  # failed episodes are results, reported above
