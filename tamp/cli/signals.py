"""Ctrl-C and SIGTERM from the first moment of a ``tamp`` command: exit 130 or 143, one line.

Two phases. While the CLI's own modules import (``exit_at_once``) nothing has started yet,
so a signal prints the line and exits at once. From the first line of ``main``
(``raising``) a signal is recorded and raised, KeyboardInterrupt for SIGINT and
``tamp.processes.Terminated`` for SIGTERM, so every ``finally`` on the way out runs (children
killed, temporary files removed); ``common.run_guarded`` then exits 130 or 143 whatever
the exception became on the way.

Two places must not see the exception, so a signal that lands there is delivered again a
moment later (``REDELIVER_S``) until it lands elsewhere (for at most ``DEFER_LIMIT_S``):
inside ``logging``, because Drake's C++ logging calls Python's from its sink and spdlog
drops any exception a sink throws (the signal would be lost and the episode run on); and
inside an import, because pydrake's initialisation turns it into ``ImportError``, leaves a
half-imported module, and makes the interpreter kill itself with SIGINT at exit.

An inherited SIG_IGN for SIGINT is kept (a background job of a non-interactive shell must
not stop on the terminal's Ctrl-C); SIGTERM is always caught. The interpreter's own start
(before any tamp code runs, about 0.1 s) keeps Python's defaults. This module imports only
what the interpreter has mostly loaded already, so the first phase starts at once.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from types import FrameType
from typing import Any

EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143
REDELIVER_S = 0.05
"""How long a signal that landed inside a log call or an import waits to be delivered again."""
DEFER_LIMIT_S = 10.0
"""Past this, a signal is raised wherever it lands (an import that never ends)."""

_LOGGING_DIR = os.path.join(os.path.dirname(os.__file__), "logging", "")
_IMPORT_FRAMES = ("<frozen importlib._bootstrap>", "<frozen importlib._bootstrap_external>")
_Handler = Callable[[int, FrameType | None], Any] | int | None


def exit_code(signum: int) -> int:
    return EXIT_TERMINATED if signum == signal.SIGTERM else EXIT_INTERRUPTED


def describe(signum: int) -> str:
    return "terminated" if signum == signal.SIGTERM else "interrupted"


def _handled() -> tuple[signal.Signals, ...]:
    """SIGTERM, and SIGINT unless this process inherited it ignored."""
    keep_ignored = signal.getsignal(signal.SIGINT) == signal.SIG_IGN
    return (signal.SIGTERM,) if keep_ignored else (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def _installed(handler: Callable[[int, FrameType | None], None]) -> Iterator[None]:
    """``handler`` for the signals of ``_handled`` within the block (main thread only)."""
    previous: dict[signal.Signals, _Handler] = {}
    try:
        for sig in _handled():
            previous[sig] = signal.signal(sig, handler)
    except ValueError:  # not the main thread: signals are not ours to handle
        pass
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def is_the_program() -> bool:
    """Whether this process runs the ``tamp`` command (its console script or ``python -m
    tamp``), not a program that merely imports the CLI (pytest, a notebook, a bench script)."""
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    return getattr(spec, "name", None) == "tamp.__main__" or (
        bool(sys.argv) and os.path.basename(sys.argv[0]) == "tamp"
    )


@contextlib.contextmanager
def exit_at_once(prog: str = "tamp") -> Iterator[None]:
    """Within the block a signal prints '<prog>: interrupted' (or terminated) and exits."""

    def handler(signum: int, frame: FrameType | None) -> None:
        with contextlib.suppress(OSError):
            os.write(2, f"{prog}: {describe(signum)}\n".encode())
        os._exit(exit_code(signum))

    with _installed(handler):
        yield


class Received:
    """The first signal a command received (``signum`` None: none yet)."""

    def __init__(self) -> None:
        self.signum: int | None = None
        self.first_s = 0.0  # time.monotonic() when it came
        self.deferred: list[threading.Timer] = []


def _must_defer(frame: FrameType | None) -> bool:
    """Whether ``frame`` runs inside a log call or an import."""
    while frame is not None:
        name = frame.f_code.co_filename
        if name in _IMPORT_FRAMES or name.startswith(_LOGGING_DIR):
            return True
        frame = frame.f_back
    return False


@contextlib.contextmanager
def raising() -> Iterator[Received]:
    """Within the block a signal is recorded and raised (see the module docstring)."""
    received = Received()
    terminated: list[type[BaseException]] = []

    def handler(signum: int, frame: FrameType | None) -> None:
        if received.signum is None:
            received.signum, received.first_s = signum, time.monotonic()
        waited = time.monotonic() - received.first_s
        if (waited < DEFER_LIMIT_S and _must_defer(frame)) or not terminated:
            timer = threading.Timer(REDELIVER_S, os.kill, (os.getpid(), signum))
            timer.daemon = True
            received.deferred.append(timer)
            timer.start()
            return
        raise terminated[0]() if signum == signal.SIGTERM else KeyboardInterrupt()

    try:
        with _installed(handler):
            # Imported with the handler in place: a signal during this import waits for it.
            from tamp.processes import Terminated

            terminated.append(Terminated)
            yield received
    finally:
        for timer in received.deferred:
            timer.cancel()
