"""What every ``tamp`` command shares: exit codes, the error wrapper, common options.

Exit codes: 0 the work is done; 1 the work failed (no plan, a failed episode, runs that
could not execute); 2 bad input or usage (argparse's own code, and every ``TampError``:
one line naming the file, field and value); 130 interrupted by Ctrl-C; 143 by SIGTERM.

Option helpers import nothing heavy, so ``tamp --help`` stays fast: default values come
from the light modules (``tamp.domain.params``, ``tamp.domain.colours``,
``tamp.planners.registry``), and each command imports its machinery when it runs.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn

from tamp.cli.signals import EXIT_INTERRUPTED as EXIT_INTERRUPTED
from tamp.cli.signals import EXIT_TERMINATED as EXIT_TERMINATED
from tamp.cli.signals import Received, describe, exit_code
from tamp.errors import TampError, one_line

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_BAD_INPUT = 2

Command = Callable[[argparse.Namespace], int]
SubParsers = Any  # argparse._SubParsersAction, private in typeshed


class UsageError(TampError):
    """A bad command line: argparse's message, as one line."""


class Parser(argparse.ArgumentParser):
    """argparse, with a bad command line one error line (not usage and error) and exit 2
    returned by ``main`` like every other bad input."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{self.prog}: error: {one_line(message)} (see '{self.prog} --help')")


def run_guarded(name: str, command: Command, args: argparse.Namespace, received: Received) -> int:
    """Run one command: a ``TampError`` is one line on stderr and exit 2, Ctrl-C exit 130,
    SIGTERM exit 143 (``received`` says a signal came, whatever exception it became on the
    way out); on every way out, no process the command started survives it."""
    from tamp.processes import kill_descendants

    try:
        code = int(command(args))
    except BaseException as e:
        if received.signum is None and isinstance(e, KeyboardInterrupt):
            received.signum = signal.SIGINT  # raised by hand, or before the handler
        if received.signum is None:
            if not isinstance(e, TampError):
                raise
            print(f"tamp {name}: error: {one_line(str(e))}", file=sys.stderr)
            return EXIT_BAD_INPUT
        return signalled(name, received.signum)
    finally:
        kill_descendants()
    if received.signum == signal.SIGTERM:
        return signalled(name, received.signum)  # even if some library swallowed it
    return code  # a Ctrl-C a command takes as its normal stop (tamp view) keeps its code


def signalled(name: str, signum: int) -> int:
    """The one line and the exit code of a command ended by ``signum``."""
    print(f"{' '.join(('tamp', name)).strip()}: {describe(signum)}", file=sys.stderr)
    return exit_code(signum)


# ----------------------------------------------------------------------------- option types
# argparse ``type=`` functions: a bad value is argparse's one-line usage error, exit 2.

MIN_SECONDS, MAX_SECONDS = 0.1, 7 * 24 * 3600.0
MAX_SEED = 2**32 - 1  # numpy's seed range


def finite(text: str) -> float:
    """A finite number (argparse type): no nan, inf or overflow."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return x


def _integer(text: str) -> int:
    if len(text.strip()) > 20:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text[:30]!r}...")
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer, got {text!r}") from None


MIN_PORT = 1024  # Drake's Meshcat takes no privileged port


def port(text: str) -> int:
    """A TCP port Meshcat can listen on: 1024..65535."""
    return int_in(MIN_PORT, 65535)(text)


def duration(text: str) -> float:
    """A length of time from 0 up to a week (``seconds`` without the lower bound)."""
    x = finite(text)
    if not 0 <= x <= MAX_SECONDS:
        raise argparse.ArgumentTypeError(f"expected seconds in [0, {MAX_SECONDS:g}], got {text!r}")
    return x


def seconds(text: str) -> float:
    """A time limit: finite, at least 0.1 s, at most a week."""
    x = finite(text)
    if not MIN_SECONDS <= x <= MAX_SECONDS:
        raise argparse.ArgumentTypeError(
            f"expected seconds in [{MIN_SECONDS:g}, {MAX_SECONDS:g}], got {text!r}"
        )
    return x


def megabytes(text: str) -> int:
    """A memory limit in MB: an integer from 64."""
    x = _integer(text)
    if not 64 <= x <= 16 * 1024 * 1024:
        raise argparse.ArgumentTypeError(f"expected MB in 64..{16 * 1024 * 1024}, got {text!r}")
    return x


def int_in(lo: int, hi: int) -> Callable[[str], int]:
    """An integer in lo..hi."""

    def parse(text: str) -> int:
        x = _integer(text)
        if not lo <= x <= hi:
            raise argparse.ArgumentTypeError(f"expected an integer in {lo}..{hi}, got {text!r}")
        return x

    parse.__name__ = "integer"
    return parse


def seed(text: str) -> int:
    """A random seed: an integer in 0..2**32-1."""
    return int_in(0, MAX_SEED)(text)


def positive(text: str) -> float:
    """A finite number above 0 (a width, a scale)."""
    x = finite(text)
    if not 0 < x <= 1e6:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1e6], got {text!r}")
    return x


def millimetres_in(hi: float) -> Callable[[str], float]:
    """A length in millimetres in [0, hi]."""

    def parse(text: str) -> float:
        x = finite(text)
        if not 0 <= x <= hi:
            raise argparse.ArgumentTypeError(f"expected millimetres in [0, {hi:g}], got {text!r}")
        return x

    parse.__name__ = "millimetres"
    return parse


def probability(text: str) -> float:
    """A number in [0, 1] (a rate, a noise std on similarities in [0, 1])."""
    x = finite(text)
    if not 0 <= x <= 1:
        raise argparse.ArgumentTypeError(f"expected a number in [0, 1], got {text!r}")
    return x


def probabilities(text: str) -> list[float]:
    """A comma-separated list of numbers in [0, 1]."""
    values = [probability(x) for x in text.split(",") if x.strip()]
    if not values:
        raise argparse.ArgumentTypeError("expected at least one number")
    return values


def words(text: str) -> list[str]:
    """A comma-separated list of names."""
    return [x.strip() for x in text.split(",") if x.strip()]


def floats(text: str) -> list[float]:
    """A comma-separated list of numbers."""
    try:
        values = [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers, got {text!r}"
        ) from None
    if not values:
        raise argparse.ArgumentTypeError("expected at least one number")
    return values


def output_path(text: str) -> Path:
    """A file or folder to write (argparse type): not empty (that would be the current
    folder), of a sane length. Whether it can be written is checked before the work
    (``tamp.io.check_writable``)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("expected a path, got an empty one")
    if len(os.fsencode(text)) > 4096:
        raise argparse.ArgumentTypeError(f"a path of {len(text)} characters is too long")
    return Path(text)


def names(text: str) -> list[str]:
    """A comma-separated list of at least one name."""
    values = words(text)
    if not values:
        raise argparse.ArgumentTypeError(f"expected at least one name, got {text!r}")
    return values


def add_colours(p: argparse.ArgumentParser) -> None:
    from tamp.domain.colours import COLOURS

    p.add_argument(
        "--colours", type=words, default=None,
        help=f"comma-separated colours to draw shapes from (of {','.join(COLOURS)}; default all)",
    )  # fmt: skip


def add_noise(p: argparse.ArgumentParser, help_text: str) -> None:
    from tamp.domain.params import DEFAULT_NOISE

    p.add_argument(
        "--noise", type=probability, default=DEFAULT_NOISE,
        help=f"{help_text} (default {DEFAULT_NOISE})",
    )  # fmt: skip


def add_planner(
    p: argparse.ArgumentParser, default: str | None, default_text: str | None = None
) -> None:
    """``--planner NAME``, required when there is no default. With ``default_text`` the
    default depends on other options: the value stays None and the help names the rule."""
    from tamp.planners.registry import PLANNERS

    names = ", ".join(PLANNERS)
    if default_text is not None:
        p.add_argument(
            "--planner", default=None, choices=list(PLANNERS), metavar="NAME",
            help=f"planner name (default {default_text}): {names}",
        )  # fmt: skip
    elif default is None:
        p.add_argument(
            "--planner", required=True, choices=list(PLANNERS), metavar="NAME",
            help="planner name: " + names,
        )  # fmt: skip
    else:
        p.add_argument(
            "--planner", default=default, choices=list(PLANNERS), metavar="NAME",
            help=f"planner name (default {default}): {names}",
        )  # fmt: skip


def add_timeout(p: argparse.ArgumentParser, what: str = "seconds") -> None:
    p.add_argument("--timeout", type=seconds, default=60.0, help=f"{what} (default 60)")


def add_executors(p: argparse.ArgumentParser) -> None:
    """``--jobs`` and ``--scheduler``: where the runs execute."""
    p.add_argument(
        "--jobs", type=int_in(1, 1024), default=1, help="parallel local workers (default 1)"
    )
    p.add_argument(
        "--scheduler", default=None,
        help="tcp://HOST:PORT of a Dask scheduler to run on instead of local workers "
        "(start its workers with --nthreads 1)",
    )  # fmt: skip
