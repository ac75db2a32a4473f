"""The ``tamp`` command: the top-level parser and ``main``.

Each command lives in a module of this package that adds its parser and names the
function that runs it; ``main`` runs that function inside ``common.run_guarded`` (one set of
exit codes, one error format). Building the parser imports no planner and no Drake.
"""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Sequence

from tamp.cli import calibrate, compare, episodes, planning, replay, robot, scene
from tamp.cli.common import EXIT_BAD_INPUT, Parser, UsageError, run_guarded, signalled
from tamp.cli.signals import raising


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="tamp",
        description="Belief-space task planning for a two-arm shape sorter.",
        epilog="Run 'tamp COMMAND --help' for the options of each command.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    planning.add_parsers(sub)
    scene.add_parsers(sub)
    robot.add_parsers(sub)
    episodes.add_parsers(sub)
    compare.add_parsers(sub)
    calibrate.add_parsers(sub)
    replay.add_parsers(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    with raising() as received:  # from the first line: Ctrl-C 130, SIGTERM 143
        try:
            try:
                args = build_parser().parse_args(argv)
            except UsageError as e:
                print(e, file=sys.stderr)
                return EXIT_BAD_INPUT
            return run_guarded(args.command, args.run, args, received)
        except KeyboardInterrupt:  # Terminated too: while the parser is built
            return signalled("", received.signum or signal.SIGINT)
