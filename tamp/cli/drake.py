"""``tamp run --world drake``: one episode on the simulated WAMs, with a progress display."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING

from tamp.cli.ask import terminal_asker
from tamp.cli.common import EXIT_FAILED, EXIT_OK, output_path
from tamp.cli.pomdp import decision_budget
from tamp.errors import TampError

if TYPE_CHECKING:
    from tamp.domain.instance import Instance

DEFAULT_RECORD = Path("build/episode.html")
DEFAULT_LOG = Path("build/episode-log.json")
DRAKE_PLANNER = "tamp-htn"
"""The Drake world's default planner: optimal, and fast enough to plan ten pieces in a second."""


def add_drake_options(p: argparse.ArgumentParser) -> None:
    """The options only the Drake world reads."""
    p.add_argument(
        "--meshcat", action="store_true",
        help="drake world: serve Drake's Meshcat live on localhost (prints its address)",
    )  # fmt: skip
    p.add_argument(
        "--record", type=output_path, default=None,
        help=f"drake world: write the self-contained HTML replay here (default {DEFAULT_RECORD})",
    )  # fmt: skip
    p.add_argument(
        "--ask", action="store_true",
        help="drake world: a person at the terminal answers receive_feedback",
    )  # fmt: skip


_ABSTRACT_ONLY = (
    ("--noise", "noise"),
    ("--grasp-failure-rate", "grasp_failure_rate"),
    ("--poor-grasp-rate", "poor_grasp_rate"),
    ("--pose-errors", "pose_errors"),
    ("--pose-softness", "pose_softness"),
    ("--colours", "colours"),
)
"""The run options the Drake world has no use for (its grasps and perception fail by
physics and pixels): given with --world drake they are refused, as tamp evaluate does."""


def check_drake_run(args: argparse.Namespace, defaults: argparse.Namespace) -> None:
    """What a Drake episode refuses before pydrake loads: options only the abstract world
    reads (set away from their ``defaults``), and outputs that cannot be written."""
    from tamp.io import check_writable

    given = [flag for flag, key in _ABSTRACT_ONLY if getattr(args, key) != getattr(defaults, key)]
    if given:
        raise TampError(
            f"{', '.join(given)}: the Drake world fails by physics and pixels; "
            "these apply to --world abstract only"
        )
    for path in (args.log or DEFAULT_LOG, args.record or DEFAULT_RECORD):
        check_writable(path)  # before the episode, not after it


def run_drake(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from tamp.bench.episodes import default_encoding
    from tamp.cli.calibrate import model_params
    from tamp.domain.params import Params
    from tamp.executive.clock import ClockedWorld
    from tamp.executive.loop import ExecutiveConfig, Replanning, run_episode, solve_with
    from tamp.executive.timeline import format_summary, format_timeline
    from tamp.planners.results import PlanResult
    from tamp.replay.page import write_page
    from tamp.worlds.drake import Disturbances, DrakeConfig, DrakeWorld, ProgressWorld

    if args.instance is not None:
        raise TampError(
            "--world drake builds its instance from pixels: give --pieces, not --instance"
        )
    planner = args.planner or DRAKE_PLANNER
    encoding = args.encoding or default_encoding(planner)
    log = args.log or DEFAULT_LOG
    record = args.record or DEFAULT_RECORD
    config = DrakeConfig(
        pieces=args.pieces or 10,
        seed=args.seed,
        wrong_answer_rate=args.wrong_answer_rate,
        meshcat=args.meshcat,
        record=record,
        params=model_params(args.noise_model, Params()),
        disturbances=Disturbances(args.disturbance / 1000, args.disturbance_rate),
    )
    executive = ExecutiveConfig(
        planner=planner,
        encoding=encoding,
        timeout_s=args.timeout,
        max_replans=args.max_replans,
        forced_failures=args.forced_failures,
        budget=decision_budget(args),
        seed=args.seed,
    )
    start = time.perf_counter()
    ask = terminal_asker() if args.ask else None
    with DrakeWorld(config, ask=ask) as world:
        if world.meshcat is not None and args.meshcat:
            print(f"Meshcat: {world.meshcat.web_url()}")
        with tqdm(total=0, unit="action", file=sys.stderr, disable=args.quiet) as bar:

            def solve_counted(problem: Instance, planning: Replanning) -> PlanResult:
                # The bar's total is the actions done plus the new plan's: "k of n" that
                # grows on a replan, since the world sees actions, never the plan.
                result = solve_with(problem, planning)
                bar.total = bar.n + len(result.plan)
                bar.refresh()
                return result

            clocked = ClockedWorld(ProgressWorld(world, bar), lambda: world.sim.time)
            episode = run_episode(clocked, executive, solve_counted)
    wall = time.perf_counter() - start
    episode.write(log)
    if Path(record).is_file():  # the world wrote the recording on closing: add the panel
        write_page(record, episode.to_json(), record, source=str(log))
    if not args.quiet:
        print(format_timeline(episode))
        print()
    print(format_summary(episode.summary))
    s = world.sim.stats
    print(
        f"drake world: {wall:.1f} s wall, {s.sim_time:.1f} s simulated "
        f"(simulation {s.wall_time:.1f} s, {s.realtime_factor:.2f}x real time), motion "
        f"{world.stats.motion_s:.1f} s, perception {world.stats.perception_s:.1f} s"
    )
    print(f"wrote {log} and {record}")
    return EXIT_OK if episode.summary.success else EXIT_FAILED
