"""A live status line for long commands, shown only when stdout is a terminal.

``live_status("pyperplan on classical, limit 60 s")`` redraws ``  12 s  pyperplan ...``
on stderr once a second from a daemon thread and erases it when the block ends, so
piped or logged output never holds it. ``verdict`` says what a planning run came to
in words, for the final line.
"""

from __future__ import annotations

import contextlib
import sys
import threading
import time
from collections.abc import Iterator
from typing import TextIO

from tamp.planners.results import PlanResult, Status

_WORDS = {
    Status.OPTIMAL: "an optimal plan",
    Status.SOLVED: "a plan (not proven optimal)",
    Status.UNSOLVABLE: "no plan: the planner proved the instance unsolvable",
    Status.TIMEOUT: "no plan within the time limit",
    Status.MEMOUT: "no plan: the planner ran out of memory",
    Status.CRASH: "no plan: the planner crashed",
    Status.UNSUPPORTED: "no plan: the planner does not support this problem",
    Status.INVALID_PLAN: "no plan: the planner's plan failed validation",
}


def verdict(r: PlanResult, limit_s: float) -> str:
    """One sentence: what the run came to, how long it took, against which limit."""
    what = _WORDS.get(r.status, r.status.value)
    return f"{what}, from {r.planner} ({r.encoding}) in {r.wall_time_s:.1f} s of {limit_s:g} s"


@contextlib.contextmanager
def live_status(what: str, out: TextIO | None = None, every_s: float = 1.0) -> Iterator[None]:
    """Redraw ``elapsed  what`` on ``out`` (stderr) while the block runs, on a terminal."""
    stream = out or sys.stderr
    if not (sys.stdout.isatty() and stream.isatty()):
        yield
        return
    start = time.monotonic()
    stop = threading.Event()

    def draw() -> None:
        while not stop.wait(every_s):
            line = f"  {time.monotonic() - start:5.0f} s  {what}"
            stream.write("\r" + line[:200] + "\033[K")
            stream.flush()

    thread = threading.Thread(target=draw, daemon=True, name="tamp-status")
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()
        stream.write("\r\033[K")
        stream.flush()
